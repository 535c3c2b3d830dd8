# libFuzzer harnesses, one per endpoint (configure with -DNG_FUZZ=ON and CC=clang; scripts/fuzz
# does both and adds -DNG_SANITIZE=ON for ASan+UBSan).
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "NG_FUZZ=ON needs clang (configure with CC=clang or -DCMAKE_C_COMPILER=clang)")
endif()

# Coverage feedback from the code under test, not only from the harness.
foreach(lib ng_core ng_api)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

set(NG_FUZZ_ENDPOINTS solve matrix assemble simulate sweeps examples nfg)
add_custom_target(ng_fuzzers)
foreach(endpoint IN LISTS NG_FUZZ_ENDPOINTS)
  add_executable(fuzz_${endpoint} fuzz_api.c fuzz_common.c)
  target_compile_definitions(fuzz_${endpoint} PRIVATE NG_FUZZ_ENDPOINT="${endpoint}")
  target_compile_options(fuzz_${endpoint} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${endpoint} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${endpoint} PRIVATE ng_api ng_core PkgConfig::JANSSON)
  ng_target_defaults(fuzz_${endpoint})
  add_dependencies(ng_fuzzers fuzz_${endpoint})
endforeach()
