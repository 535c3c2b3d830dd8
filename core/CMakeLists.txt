# ng_core: the mathematics. No JSON, no HTTP, no printing.
add_library(ng_core STATIC error.c descriptor.c gap.c clock.c)
# Each area lists its own sources explicitly in its fragment.
include(numerics.cmake)
include(game.cmake)
include(lp.cmake)
include(network.cmake)
include(compact.cmake)
target_include_directories(ng_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ng_core PUBLIC PkgConfig::LAPACKE ng_glpk m Threads::Threads)
ng_target_defaults(ng_core)
