# ng_io: readers of the standard network files of each field (MATPOWER, PSS/E dyr, Matgas,
# EPANET) into plain structs, and their translation into component networks.
add_library(ng_io STATIC text.c)
target_link_libraries(ng_io PUBLIC ng_model)
ng_target_defaults(ng_io)
target_sources(ng_io PRIVATE epanet.c)
