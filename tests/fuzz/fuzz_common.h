/* fuzz_common.h: the endpoints as byte-input calls, the fuzzing limits and the well-formedness
 * check shared by the libFuzzer harnesses and the regression replay. */
#ifndef NG_FUZZ_COMMON_H
#define NG_FUZZ_COMMON_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "api/api.h"

/* Limits that keep every input cheap: 1 MiB matrices, 0.05 s solver time limits, 4 sweep values. */
void ng_fuzz_config_init(ng_api_config *cfg);

/* True when endpoint is one of "solve", "matrix", "assemble", "simulate", "sweeps", "examples",
 * "nfg". */
bool ng_fuzz_endpoint_known(const char *endpoint);

/* Feeds data (size bytes) to endpoint as the daemon would: the POST endpoints through
 * ng_api_handle_body; "examples" takes the bytes up to the first NUL as the name of
 * GET /v1/examples/{name}, and the empty input as GET /v1/examples; "nfg" sends the bytes as the
 * .nfg text of {"nfg": text} to the matrix endpoint. Fills out (the caller clears it). Returns
 * false, leaving out empty, when the endpoint is unknown, an nfg input is not UTF-8, or memory for
 * a copy runs out. */
bool ng_fuzz_call(const char *endpoint, const uint8_t *data, size_t size, const ng_api_config *cfg,
                  ng_api_response *out);

/* Checks that a response is well-formed: status 200-599, a JSON object body that serialises, the
 * problem flag set exactly for problem bodies (type, title strings and an integer status equal
 * to the response status) and for statuses of 400 and above. Returns false and writes the first
 * defect to why (n bytes) otherwise. */
bool ng_fuzz_check(const ng_api_response *resp, char *why, size_t n);

#endif
