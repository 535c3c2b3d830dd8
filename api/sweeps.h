/* sweeps.h: POST /v1/sweeps, one base solve request solved for each value of one field. */
#ifndef NG_API_SWEEPS_H
#define NG_API_SWEEPS_H

#include <jansson.h>

#include "api/api.h"

/* POST /v1/sweeps: {field, results: [{value_of_field, value, [value_percent], certificate,
 * [baselines]}]}. The values share one time limit (base.solver.time_limit_s, capped by cfg); an
 * entry's errors are reported at /vary/values/<i>, /vary/field or under /base. */
void ng_api_sweeps(json_t *request, const ng_api_config *cfg, ng_api_response *out);

#endif
