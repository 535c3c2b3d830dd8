# matrix sources of ng_api: target_sources(ng_api PRIVATE ...)
target_sources(ng_api PRIVATE matrix.c nfg.c)
