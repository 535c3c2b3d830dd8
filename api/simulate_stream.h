/* simulate_stream.h: the answer of POST /v1/simulate written from its numeric series as it is
 * sent (api/stream.h): byte for byte the text ng_json_write gives for the answer's JSON tree
 * (members in the same order, the shortest round-trip reals of api/dtoa.h), holding only the
 * series (8 bytes a number) and the output names. */
#ifndef NG_API_SIMULATE_STREAM_H
#define NG_API_SIMULATE_STREAM_H

#include <stddef.h>

#include "api/stream.h"

/* A stream of {times_s, cost_deviation, cost_deviation_abs, [cost_deviation_percent,
 * nominal_cost], states: [{name, values}]} over series: (3 + n_outs) rows of nt doubles (times,
 * cost deviation, its absolute value, each output), taken over (freed with the stream, or here on
 * failure); names[o] (copied) names output o. The percent series, 100 * cost / nominal_cost, and
 * nominal_cost are written when nominal_cost > 0 (the caller checks they are finite). Returns
 * NULL when out of memory. */
ng_api_stream *ng_simulate_stream_new(double *series, size_t nt, size_t n_outs,
                                      const char *const *names, double nominal_cost);

#endif
