# ng_io: readers of the standard network files of each field (MATPOWER, PSS/E dyr, Matgas,
# EPANET) into plain structs, and their translation into component networks.
add_library(ng_io STATIC text.c import.c)
target_link_libraries(ng_io PUBLIC ng_model)
ng_target_defaults(ng_io)
# The PSS/E .dyr reader, and graph partitioning with METIS.
target_sources(ng_io PRIVATE dyr.c partition.c)
target_link_libraries(ng_io PRIVATE ng_metis)
# MATPOWER and Matgas case files: one scanner of their MATLAB subset (mfile), one reader each.
target_sources(ng_io PRIVATE mfile.c ids.c matpower.c matgas.c)
# The translation of the files into a component network (io/import.h): power.
target_sources(ng_io PRIVATE power.c links.c)
# LAPACKE for the gas reader; UMFPACK for the DC power flow (a sparse LU)
target_link_libraries(ng_io PUBLIC PkgConfig::LAPACKE ng_umfpack)
target_sources(ng_io PRIVATE epanet.c)
target_sources(ng_io PRIVATE gas.c) # Matgas into the gas part of a component network
target_sources(ng_io PRIVATE water.c)
