/* rng.h: the deterministic uniform generators of the tests and benchmarks (independent of rand()).
 */
#ifndef NG_TEST_RNG_H
#define NG_TEST_RNG_H

#include <stdint.h>

/* Uniform in [0, 1) with 53 random bits from a 64-bit LCG stepped in *s. Never fails; the same
 * seed gives the same sequence on every platform. */
static inline double ng_test_lcg_uniform(uint64_t *s) {
  *s = *s * 6364136223846793005ull + 1442695040888963407ull;
  return (double)(*s >> 11) / 9007199254740992.0;
}

/* Uniform in [0, 1) with 53 random bits from Marsaglia's xorshift64 (13, 7, 17) stepped in *s;
 * *s must not be 0 (0 stays 0). */
static inline double ng_test_xorshift_uniform(uint64_t *s) {
  *s ^= *s << 13;
  *s ^= *s >> 7;
  *s ^= *s << 17;
  return (double)(*s >> 11) / 9007199254740992.0;
}

#endif
