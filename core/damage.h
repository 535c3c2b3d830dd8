/* damage.h: the attack damage of DESIGN 2.3 for the three impact models. */
#ifndef NG_DAMAGE_H
#define NG_DAMAGE_H

#include <stddef.h>

#include "error.h"
#include "model.h"

typedef enum ng_impact {
  NG_IMPACT_SEPARABLE = 0, /* D_j(tau) = int_0^tau sum_i c_i |x_i^(j)(t)| dt */
  NG_IMPACT_SIGNED = 1,    /* D_j(tau) = int_0^tau c^T x^(j)(t) dt */
  NG_IMPACT_JOINT = 2      /* int_0^T sum_i c_i |x_i(t)| dt, all attacks together */
} ng_impact;

/* The damage table of single-state attacks: for each listed state states[s] attacked alone with
 * magnitude magnitude[s] from t = 0 and stopped (detected) at tau, out[s * n_taus + k] =
 * D_{states[s]}(taus_s[k]). impact is NG_IMPACT_SEPARABLE (relative accuracy 1e-9: the sign
 * changes of each weighted state are bracketed and refined, each piece integrated exactly) or
 * NG_IMPACT_SIGNED (closed form). taus_s may be in any order, each >= 0 and finite; one pass over
 * time per state serves all of them. */
int ng_damage_table(const ng_model *m, ng_impact impact, const size_t *states,
                    const double *magnitude, size_t n_states, const double *taus_s, size_t n_taus,
                    double *out, ng_error *err);

/* Joint damage over the window: the states states[0..k-1] are attacked together from t = 0 with
 * their magnitudes, attack r stops at min(taus_s[r], window_s), the system then relaxes by itself;
 * *out = int_0^window sum_i c_i |x_i(t)| dt, relative accuracy 1e-9. */
int ng_damage_joint(const ng_model *m, const size_t *states, const double *magnitude,
                    const double *taus_s, size_t k, double window_s, double *out, ng_error *err);

#endif
