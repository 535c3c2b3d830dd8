# lp sources of ng_core: target_sources(ng_core PRIVATE ...)
target_sources(ng_core PRIVATE lp.c)
