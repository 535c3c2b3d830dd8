# compact sources: best-response oracles and the column-generation solver.
target_sources(ng_core PRIVATE oracle.c compact.c)
