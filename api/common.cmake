target_sources(ng_api PRIVATE api.c)
