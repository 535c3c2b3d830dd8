/* gap.c: the relative gap of a certificate. */
#include "gap.h"

#include <float.h>
#include <math.h>

double ng_gap_relative(double lower, double upper, double payoff_scale) {
  double scale = fmax(fmax(fabs(upper), fabs(lower)), NG_GAP_SCALE_FLOOR * fabs(payoff_scale));
  double gap = (upper - lower) / fmax(scale, DBL_MIN);
  return gap > 0.0 ? gap : 0.0;
}
