/* encode.h: shared encoders of solve answers (counts, strategies, certificate, baselines). */
#ifndef NG_ENCODE_H
#define NG_ENCODE_H

#include <jansson.h>

#include "api/api.h"
#include "api/problem.h"
#include "game/game.h"
#include "model/descriptor.h"
#include "solve/baseline.h"
#include "solve/solve.h"

/* A strategy count: a JSON integer when exact and at most 2^53 (exactly representable in every
 * client's doubles), else the exact decimal string. New reference or NULL. */
json_t *ng_api_encode_count(const ng_count *c);

/* {lower, upper, gap, exact} of s. New reference or NULL. */
json_t *ng_api_encode_certificate(const ng_solution *s);

/* {strategies: [{states: [names], probability}], marginals: [{state, probability}]}: attack sets
 * sorted by probability (descending, ties in solver order), each set's states in model order;
 * marginals in target (model) order. New reference or NULL. */
json_t *ng_api_encode_attacker(const ng_descriptor *d, const ng_game *g, const ng_solution *s);

/* {strategies: [{allocation: {subsystem: connections}, probability}], expected_connections:
 * [{subsystem, connections}]}, strategies sorted by probability (descending). New or NULL. */
json_t *ng_api_encode_defender(const ng_descriptor *d, const ng_game *g, const ng_solution *s);

/* {attacker_equilibrium, attacker_best_response, best_response_states: [names]}. New or NULL. */
json_t *ng_api_encode_equal_baseline(const ng_descriptor *d, const ng_game *g,
                                     const ng_equal_baseline *b);

#endif
