# Unit tests (cmocka) mirroring core/ and api/, and the end-to-end tests, all under CTest.

# The shared unit-test fixtures (unit/fixtures.h, unit/rng.h), linked into every unit test.
add_library(ng_test_fixtures STATIC unit/fixtures.c)
target_include_directories(ng_test_fixtures PUBLIC unit)
target_link_libraries(ng_test_fixtures PUBLIC ng_solve PkgConfig::CMOCKA)
ng_target_defaults(ng_test_fixtures)

# ng_add_unit_test(name source... [LIBS lib...]): a cmocka test executable registered with CTest.
function(ng_add_unit_test name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ng_solve PkgConfig::CMOCKA ng_test_fixtures ${T_LIBS})
  ng_target_defaults(${name})
  add_test(NAME ${name} COMMAND ${name})
endfunction()

# The npm tools of the OpenAPI checks, shared by tests/openapi and tests/e2e.
set(NG_NPM_OPENAPI_DIR ${CMAKE_BINARY_DIR}/npm-openapi)

add_subdirectory(unit/base)
add_subdirectory(unit/model)
add_subdirectory(unit/game)
add_subdirectory(unit/solve)
add_subdirectory(unit/io)
add_subdirectory(unit/server)
add_subdirectory(api)
add_subdirectory(openapi)
add_subdirectory(e2e)
add_subdirectory(ui)
add_subdirectory(deploy)
add_subdirectory(report)
add_subdirectory(clients)
