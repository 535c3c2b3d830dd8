/* response.h: exact time responses of the reduced model to piecewise-constant attacks. */
#ifndef NG_RESPONSE_H
#define NG_RESPONSE_H

#include <stddef.h>

#include "base/error.h"
#include "model/model.h"

/* From rest (x(0-) = 0) the attack input u (length n) acts on [t_on_s, t_off_s) and is zero
 * otherwise. Writes x(t) for all n states at each of the nt times t_s (ascending, >= 0) into
 * x[k * n + i], exact up to rounding (matrix exponentials, no time stepping error). At a switching
 * time the value after the switch is given (algebraic states jump). */
int ng_response_sample(const ng_model *m, const double *u, double t_on_s, double t_off_s,
                       const double *t_s, size_t nt, double *x, ng_error *err);

#endif
