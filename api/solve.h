/* solve.h: POST /v1/solve, the security game on a network, and the solve pipeline /v1/sweeps
 * reuses. */
#ifndef NG_API_SOLVE_H
#define NG_API_SOLVE_H

#include <jansson.h>

#include "api/api.h"
#include "api/problem.h"

/* POST /v1/solve: {value, certificate, attacker, defender, baselines, game, solver, model,
 * [value_percent], [diagnostics]}, or a problem whose errors point into the request (400 wrong
 * types, 422 invalid values, 504 the time limit passed with nothing to show). */
void ng_api_solve(json_t *request, const ng_api_config *cfg, ng_api_response *out);

/* The whole /v1/solve computation on a parsed request (borrowed): decoding and validation,
 * model analysis, game, solve, baselines and encoding. Returns the answer (new reference) or NULL
 * after adding problems (pointers into request) to p. */
json_t *ng_api_solve_request(ng_problem *p, json_t *request, const ng_api_config *cfg);

#endif
