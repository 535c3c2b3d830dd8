# ng_api: JSON <-> core structs (jansson), shared by the daemon and the CLI.
add_library(ng_api STATIC)
include(common.cmake)
include(solve.cmake)
include(matrix.cmake)
include(network.cmake)
target_include_directories(ng_api PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ng_api PUBLIC ng_core PkgConfig::JANSSON)
ng_target_defaults(ng_api)
