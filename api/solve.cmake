# solve sources of ng_api: target_sources(ng_api PRIVATE ...)
