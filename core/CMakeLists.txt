# core/: the mathematics, one static library per discipline. No JSON, no HTTP, no printing.
# The direction of dependency is base <- model <- game <- solve (and model <- io); each library
# states it in target_link_libraries, and every include is qualified by its library
# ("model/damage.h"), so a file's place in the layering shows in its includes.
add_subdirectory(base)
add_subdirectory(model)
add_subdirectory(game)
add_subdirectory(solve)
add_subdirectory(io)

# ng_core: everything of core/, for the programs that use all of it (tests, benchmarks, api/).
add_library(ng_core INTERFACE)
target_link_libraries(ng_core INTERFACE ng_solve)
