/* fuzz_api.c: the libFuzzer entry point for one endpoint, chosen at build time by NG_FUZZ_ENDPOINT
 * ("solve", "matrix", "assemble", "simulate", "sweeps", "examples" or "nfg", the .nfg text of a
 * matrix-game request). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "fuzz_common.h"

#ifndef NG_FUZZ_ENDPOINT
#error "NG_FUZZ_ENDPOINT must name the endpoint this harness drives"
#endif

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static ng_api_config config;

/* Fills the fuzzing limits once; aborts when the harness was built for an unknown endpoint. */
int LLVMFuzzerInitialize(int *argc, char ***argv) {
  (void)argc;
  (void)argv;
  if (!ng_fuzz_endpoint_known(NG_FUZZ_ENDPOINT)) {
    fprintf(stderr, "fuzz: unknown endpoint \"%s\"\n", NG_FUZZ_ENDPOINT);
    abort();
  }
  ng_fuzz_config_init(&config);
  return 0;
}

/* One input through decoding, validation, computation and encoding; an ill-formed response is
 * reported as a crash (abort) so that libFuzzer keeps the input. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  ng_api_response resp;
  if (!ng_fuzz_call(NG_FUZZ_ENDPOINT, data, size, &config, &resp))
    return 0; /* not run: an nfg input that is not UTF-8, or out of memory copying the input */
  char why[256];
  if (!ng_fuzz_check(&resp, why, sizeof why)) {
    char *text = resp.body ? json_dumps(resp.body, JSON_COMPACT) : NULL;
    fprintf(stderr, "fuzz: ill-formed %s response: %s\nbody: %s\n", NG_FUZZ_ENDPOINT, why,
            text ? text : "(none)");
    free(text);
    abort();
  }
  ng_api_response_clear(&resp);
  return 0;
}
