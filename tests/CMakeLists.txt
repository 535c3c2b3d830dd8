# Unit tests (cmocka) and end-to-end tests, all under CTest.

# ng_add_unit_test(name source... [LIBS lib...]): a cmocka test executable registered with CTest.
function(ng_add_unit_test name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ng_core PkgConfig::CMOCKA ${T_LIBS})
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
