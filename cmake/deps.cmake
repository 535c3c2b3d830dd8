# The Debian packages nashgrid builds on (scripts/bootstrap installs them).
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)
pkg_check_modules(MHD REQUIRED IMPORTED_TARGET libmicrohttpd)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
# The BLAS the alternatives select (OpenBLAS, scripts/packages), with its cblas interface.
pkg_check_modules(BLAS REQUIRED IMPORTED_TARGET blas)
# zlib decodes gzip and deflate request bodies (server/body.c).
pkg_check_modules(ZLIB REQUIRED IMPORTED_TARGET zlib)
# SHA-256 of the cache's content addresses (api/digest.c); GnuTLS depends on it already.
pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET nettle)
# hiredis: the shared job store of nashgridd (--job-store redis://, server/jobs_redis.c).
pkg_check_modules(HIREDIS REQUIRED IMPORTED_TARGET hiredis)

# GLPK ships no pkg-config file on Debian.
find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
find_library(GLPK_LIBRARY glpk REQUIRED)
add_library(ng_glpk INTERFACE)
target_include_directories(ng_glpk INTERFACE ${GLPK_INCLUDE_DIR})
target_link_libraries(ng_glpk INTERFACE ${GLPK_LIBRARY})

# GMP: exact rational equilibria (core/solve/rational.c); libgmp-dev has a pkg-config file only
# from bookworm on, so it is found by hand like GLPK.
find_path(GMP_INCLUDE_DIR gmp.h REQUIRED)
find_library(GMP_LIBRARY gmp REQUIRED)
add_library(ng_gmp INTERFACE)
target_include_directories(ng_gmp INTERFACE ${GMP_INCLUDE_DIR})
target_link_libraries(ng_gmp INTERFACE ${GMP_LIBRARY})

# METIS (graph partitioning, core/io/partition.c) ships no pkg-config file on Debian either.
find_path(METIS_INCLUDE_DIR metis.h REQUIRED)
find_library(METIS_LIBRARY metis REQUIRED)
add_library(ng_metis INTERFACE)
target_include_directories(ng_metis INTERFACE ${METIS_INCLUDE_DIR})
target_link_libraries(ng_metis INTERFACE ${METIS_LIBRARY})

# UMFPACK (SuiteSparse): the sparse LU of the model's algebraic block (core/model/model.c);
# libsuitesparse-dev ships no pkg-config file on Debian bullseye either.
find_path(UMFPACK_INCLUDE_DIR suitesparse/umfpack.h REQUIRED)
find_library(UMFPACK_LIBRARY umfpack REQUIRED)
find_library(AMD_LIBRARY amd REQUIRED)
add_library(ng_umfpack INTERFACE)
target_include_directories(ng_umfpack INTERFACE ${UMFPACK_INCLUDE_DIR})
target_link_libraries(ng_umfpack INTERFACE ${UMFPACK_LIBRARY} ${AMD_LIBRARY})

if(NG_BUILD_TESTS)
  pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
endif()
