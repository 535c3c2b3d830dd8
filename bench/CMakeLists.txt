# Benchmarks that print figures (not timed tests). Each area lists its programs in its fragment.
include(numerics.cmake)
include(game.cmake)
include(lp.cmake)
include(compact.cmake)
include(service.cmake)
