# numerics sources of ng_core: descriptor validation and reduction, expm, responses, damage.
target_sources(ng_core PRIVATE model.c linalg.c expm.c response.c damage.c)
