# API tests: each area lists its own in its fragment.
include(api/common.cmake)
include(api/matrix.cmake)
include(api/network.cmake)
