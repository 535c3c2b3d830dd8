# Unit tests (cmocka) and end-to-end tests, all under CTest.

# The shared unit-test fixtures (unit/fixtures.h, unit/rng.h), linked into every unit test.
add_library(ng_test_fixtures STATIC unit/fixtures.c)
target_include_directories(ng_test_fixtures PUBLIC unit)
target_link_libraries(ng_test_fixtures PUBLIC ng_core PkgConfig::CMOCKA)
ng_target_defaults(ng_test_fixtures)

# ng_add_unit_test(name source... [LIBS lib...]): a cmocka test executable registered with CTest.
function(ng_add_unit_test name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ng_core PkgConfig::CMOCKA ng_test_fixtures ${T_LIBS})
  ng_target_defaults(${name})
  add_test(NAME ${name} COMMAND ${name})
endfunction()

include(unit/numerics.cmake)
include(unit/game.cmake)
include(unit/lp.cmake)
include(unit/network.cmake)
include(unit/compact.cmake)
include(openapi/openapi.cmake)
include(api/api.cmake)
include(e2e/e2e.cmake)
include(deploy/deploy.cmake)
include(fuzz/replay.cmake)
include(report/report.cmake)
