# ng_model: descriptor models, component networks (validation in network.c, steady state in
# steady.c, assembly in assemble.c), reduction, matrix exponentials, responses and damage integrals
# (LAPACKE, UMFPACK).
add_library(ng_model STATIC descriptor.c network.c steady.c assemble.c model.c expm.c response.c
                            damage.c stability.c)
# BLAS (cblas) for the blocked products of the modal form and the damage table; UMFPACK for the
# sparse LU of the algebraic block.
target_link_libraries(ng_model PUBLIC ng_base PkgConfig::LAPACKE PkgConfig::BLAS ng_umfpack)
ng_target_defaults(ng_model)
