# network sources of ng_core: component networks, steady state, linearisation and assembly.
target_sources(ng_core PRIVATE network.c)
