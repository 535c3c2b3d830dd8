/* clock.c: the monotonic clock of core/clock.h. */
#include "base/clock.h"

#include <time.h>

double ng_clock_s(void) {
  struct timespec ts = {0, 0};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
