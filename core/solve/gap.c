/* gap.c: the relative gap of a certificate. */
#include "solve/gap.h"

#include <float.h>
#include <math.h>

double ng_gap_relative(double lower, double upper, double payoff_scale) {
  if (!isfinite(lower) || !isfinite(upper))
    return INFINITY;
  double floor_v = NG_GAP_SCALE_FLOOR * fabs(payoff_scale);
  if (!isfinite(floor_v))
    floor_v = 0.0;
  double scale = fmax(fmax(fabs(upper), fabs(lower)), floor_v);
  double gap = (upper - lower) / fmax(scale, DBL_MIN);
  if (isnan(gap))
    return INFINITY;
  return gap > 0.0 ? gap : 0.0;
}
