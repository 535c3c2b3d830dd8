# The fuzzing harnesses of the request decoding. Always: fuzz_replay (the normal build), which
# feeds the seed corpus and the regressions to their endpoints. With -DNG_FUZZ=ON (clang;
# scripts/fuzz): one libFuzzer harness per endpoint.
if(NG_BUILD_TESTS)
  # fuzz replay (normal build): fuzz_corpus rebuilds the seed corpus from examples/ and
  # tests/api/cases/ (tests/fuzz/corpus.cmake), then fuzz_replay feeds every seed and every
  # tests/fuzz/regressions/<endpoint>-*.json input to its endpoint and checks the responses.
  set(ng_fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})
  add_executable(fuzz_replay ${ng_fuzz_dir}/replay.c ${ng_fuzz_dir}/fuzz_common.c)
  target_include_directories(fuzz_replay PRIVATE ${ng_fuzz_dir})
  target_link_libraries(fuzz_replay PRIVATE ng_api PkgConfig::CMOCKA PkgConfig::JANSSON)
  ng_target_defaults(fuzz_replay)

  add_test(NAME fuzz_corpus
           COMMAND ${CMAKE_COMMAND} -DNG_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DNG_CORPUS_OUT=${CMAKE_CURRENT_BINARY_DIR}/fuzz-corpus -P ${ng_fuzz_dir}/corpus.cmake)
  set_tests_properties(fuzz_corpus PROPERTIES FIXTURES_SETUP ng_fuzz_corpus)
  add_test(NAME fuzz_replay COMMAND fuzz_replay ${CMAKE_CURRENT_BINARY_DIR}/fuzz-corpus
                                    ${ng_fuzz_dir}/regressions)
  set_tests_properties(fuzz_replay PROPERTIES FIXTURES_REQUIRED ng_fuzz_corpus)
  # The corpus builder's merge patch (merge_patch.cmake) against RFC 7396 Appendix A.
  add_test(NAME fuzz_corpus_merge_patch
           COMMAND ${CMAKE_COMMAND} -DNG_SOURCE_DIR=${PROJECT_SOURCE_DIR} -P
                   ${ng_fuzz_dir}/merge_patch_test.cmake)
endif()

if(NOT NG_FUZZ)
  return()
endif()
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "NG_FUZZ=ON needs clang (configure with CC=clang or -DCMAKE_C_COMPILER=clang)")
endif()

# Coverage feedback from the code under test, not only from the harness.
foreach(lib ng_base ng_model ng_game ng_solve ng_api)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

set(NG_FUZZ_ENDPOINTS solve matrix assemble simulate sweeps examples nfg import)
add_custom_target(ng_fuzzers)
foreach(endpoint IN LISTS NG_FUZZ_ENDPOINTS)
  add_executable(fuzz_${endpoint} fuzz_api.c fuzz_common.c)
  target_compile_definitions(fuzz_${endpoint} PRIVATE NG_FUZZ_ENDPOINT="${endpoint}")
  target_compile_options(fuzz_${endpoint} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${endpoint} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${endpoint} PRIVATE ng_api PkgConfig::JANSSON)
  ng_target_defaults(fuzz_${endpoint})
  add_dependencies(ng_fuzzers fuzz_${endpoint})
endforeach()

# The readers of network files (core/io): fuzz_mfile, fuzz_matpower and fuzz_matgas take the file
# text; seeds are the files of tests/data/networks, tokens in tests/fuzz/mfile.dict.
target_compile_options(ng_io PRIVATE -fsanitize=fuzzer-no-link)
foreach(reader mfile matpower matgas)
  string(TOUPPER ${reader} reader_upper)
  add_executable(fuzz_${reader} fuzz_reader.c)
  target_compile_definitions(fuzz_${reader} PRIVATE NG_FUZZ_READER_${reader_upper})
  target_compile_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${reader} PRIVATE ng_io)
  ng_target_defaults(fuzz_${reader})
  add_dependencies(ng_fuzzers fuzz_${reader})
endforeach()
# fuzz_dyr: the PSS/E .dyr reader (core/io/dyr.c) on arbitrary bytes, with coverage of ng_io.
add_executable(fuzz_dyr fuzz_dyr.c)
target_compile_options(fuzz_dyr PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_dyr PRIVATE -fsanitize=fuzzer)
target_link_libraries(fuzz_dyr PRIVATE ng_io)
ng_target_defaults(fuzz_dyr)
add_dependencies(ng_fuzzers fuzz_dyr)
# The EPANET .inp reader (core/io/epanet.c): any bytes in, the struct's invariants checked
# (tests/fuzz/epanet.dict is its dictionary; tests/data/networks/water/*.inp its seeds).
target_compile_options(ng_io PRIVATE -fsanitize=fuzzer-no-link)
add_executable(fuzz_epanet fuzz_epanet.c)
target_compile_options(fuzz_epanet PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_epanet PRIVATE -fsanitize=fuzzer)
target_link_libraries(fuzz_epanet PRIVATE ng_io)
ng_target_defaults(fuzz_epanet)
add_dependencies(ng_fuzzers fuzz_epanet)
# fuzz_head: the front door's judge of request heads (server/head.c); seeds in tests/fuzz/heads,
# whose verdicts test_head checks in the normal build.
add_executable(fuzz_head fuzz_head.c ${PROJECT_SOURCE_DIR}/server/head.c
                         ${PROJECT_SOURCE_DIR}/server/framing.c)
target_include_directories(fuzz_head PRIVATE ${PROJECT_SOURCE_DIR}/server)
target_compile_options(fuzz_head PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_head PRIVATE -fsanitize=fuzzer)
ng_target_defaults(fuzz_head)
add_dependencies(ng_fuzzers fuzz_head)
# fuzz_flow: the front door's scanners of chunked request bodies and of answers (server/flow.c),
# each fed its input whole and split; seeds in tests/fuzz/flow, which test_flow replays (with every
# split) in the normal build.
add_executable(fuzz_flow fuzz_flow.c ${PROJECT_SOURCE_DIR}/server/flow.c)
target_include_directories(fuzz_flow PRIVATE ${PROJECT_SOURCE_DIR}/server)
target_compile_options(fuzz_flow PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_flow PRIVATE -fsanitize=fuzzer)
ng_target_defaults(fuzz_flow)
add_dependencies(ng_fuzzers fuzz_flow)
