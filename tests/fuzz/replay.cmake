# fuzz replay (normal build): fuzz_corpus rebuilds the seed corpus from examples/ and
# tests/api/cases/ (tests/fuzz/corpus.cmake), then fuzz_replay feeds every seed and every
# tests/fuzz/regressions/<endpoint>-*.json input to its endpoint and checks the responses.
# Included from tests/CMakeLists.txt: include(fuzz/replay.cmake).
set(ng_fuzz_dir ${CMAKE_CURRENT_LIST_DIR})
add_executable(fuzz_replay ${ng_fuzz_dir}/replay.c ${ng_fuzz_dir}/fuzz_common.c)
target_include_directories(fuzz_replay PRIVATE ${ng_fuzz_dir})
target_link_libraries(fuzz_replay PRIVATE ng_api ng_core PkgConfig::CMOCKA PkgConfig::JANSSON)
ng_target_defaults(fuzz_replay)

add_test(NAME fuzz_corpus
         COMMAND ${CMAKE_COMMAND} -DNG_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DNG_CORPUS_OUT=${CMAKE_CURRENT_BINARY_DIR}/fuzz-corpus -P ${ng_fuzz_dir}/corpus.cmake)
set_tests_properties(fuzz_corpus PROPERTIES FIXTURES_SETUP ng_fuzz_corpus)
add_test(NAME fuzz_replay COMMAND fuzz_replay ${CMAKE_CURRENT_BINARY_DIR}/fuzz-corpus
                                  ${ng_fuzz_dir}/regressions)
set_tests_properties(fuzz_replay PROPERTIES FIXTURES_REQUIRED ng_fuzz_corpus)
