# numerics sources of ng_core: target_sources(ng_core PRIVATE ...)
