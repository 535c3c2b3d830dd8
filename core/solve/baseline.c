/* baseline.c: the paper's comparisons: equal allocation and the restricted games (Sec. V). */
#include "solve/baseline.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "base/alloc.h"
#include "game/enumerate.h"
#include "game/oracle.h"

/* Joint damage of attack set (k targets) when every attack is detected after tau_s, bounded by
 * the game's deadline (NG_ETIMEOUT naming the baseline). */
static int joint_equal(const ng_game *g, const size_t *set, size_t k, double tau_s, size_t *states,
                       double *mag, double *taus, double *out, ng_error *err) {
  *out = 0.0;
  if (k == 0)
    return NG_OK;
  for (size_t r = 0; r < k; r++) {
    states[r] = g->target_state[set[r]];
    mag[r] = g->magnitude[set[r]];
    taus[r] = tau_s;
  }
  ng_error inner;
  ng_error_init(&inner);
  int rc = ng_damage_joint_until(g->model, states, mag, taus, k, g->window_s, g->deadline_s, out,
                                 &inner);
  if (rc == NG_ETIMEOUT)
    return ng_error_set(err, rc, "/solver/time_limit_s",
                        "the time limit passed while computing the equal-allocation baseline "
                        "(a joint damage per attack set); raise solver.time_limit_s or leave "
                        "the baseline out (report.baselines)");
  if (rc != NG_OK)
    ng_error_set(err, inner.code, inner.pointer, "%s", inner.message);
  return rc;
}

/* Separable/signed: the damages at tau = T N / B (the game's equal_damage, evaluated with its
 * table; a game without it gets one table evaluation); the best response is the top-K positive
 * damages. Joint: ng_damage_joint for the mixture's sets and for every attack set (the best
 * response is found by enumeration: NG_ETOOBIG when the sets cannot be counted in size_t,
 * NG_ENOMEM when they cannot be listed, so g->deadline_s is what bounds a large joint game).
 * Damage evaluated after g->deadline_s gives NG_ETIMEOUT (pointer "/solver/time_limit_s"). */
int ng_baseline_equal(const ng_game *g, const ng_solution *s, ng_equal_baseline *b, ng_error *err) {
  memset(b, 0, sizeof *b);
  if (!g->model)
    return ng_error_set(err, NG_EINVAL, "", "the equal-allocation baseline needs the game's model");
  if (g->K > sizeof b->best_response / sizeof b->best_response[0])
    return ng_error_set(err, NG_EUNSUPPORTED, "/max_attacked_states",
                        "the equal-allocation report holds attack sets of at most 64 states");
  if (s->n_targets != g->n_targets || s->K != g->K)
    return ng_error_set(err, NG_EINVAL, "", "the solution does not belong to this game");
  double tau = g->window_s * (double)g->n_subsystems / (double)g->B;
  size_t n = g->n_targets, K = g->K;
  int rc = NG_OK;
  if (g->impact != NG_IMPACT_JOINT) {
    double *d = ng_calloc(n, sizeof *d);
    double *taus = &tau;
    if (!d)
      return ng_error_set(err, NG_ENOMEM, "", "out of memory for the baseline");
    if (g->equal_damage)
      memcpy(d, g->equal_damage, n * sizeof *d);
    else
      rc = ng_damage_table_until(g->model, g->impact, g->target_state, g->magnitude, n, taus, 1,
                                 g->deadline_s, d, err);
    if (rc == NG_OK) {
      double v = 0.0;
      for (size_t a = 0; a < s->n_attacks; a++) {
        double x = 0.0;
        for (size_t r = 0; r < s->attack_size[a]; r++)
          x += d[s->attack_set[a * s->K + r]];
        v += s->attack_prob[a] * x;
      }
      b->vs_equilibrium = v;
      b->vs_best_response = ng_oracle_attacker(g, d, b->best_response, &b->best_response_size);
    }
    free(d);
    return rc;
  }
  size_t *states = ng_calloc(K, sizeof *states);
  double *mag = ng_calloc(K, sizeof *mag), *taus = ng_calloc(K, sizeof *taus);
  ng_attack_list rows;
  memset(&rows, 0, sizeof rows);
  if (!states || !mag || !taus) {
    rc = ng_error_set(err, NG_ENOMEM, "", "out of memory for the baseline");
    goto done;
  }
  double v = 0.0;
  for (size_t a = 0; a < s->n_attacks && rc == NG_OK; a++) {
    double x;
    rc = joint_equal(g, s->attack_set + a * s->K, s->attack_size[a], tau, states, mag, taus, &x,
                     err);
    v += s->attack_prob[a] * x;
  }
  if (rc != NG_OK)
    goto done;
  b->vs_equilibrium = v;
  if ((rc = ng_enumerate_attacks(g, &rows, err)) != NG_OK)
    goto done;
  double best = 0.0; /* the empty set */
  for (size_t r = 1; r < rows.n && rc == NG_OK; r++) {
    double x;
    rc = joint_equal(g, rows.set + r * rows.K, rows.size[r], tau, states, mag, taus, &x, err);
    if (rc == NG_OK && x > best) {
      best = x;
      b->best_response_size = rows.size[r];
      memcpy(b->best_response, rows.set + r * rows.K, rows.size[r] * sizeof *rows.set);
    }
  }
  b->vs_best_response = best;
done:
  ng_attack_list_free(&rows);
  free(states);
  free(mag);
  free(taus);
  return rc;
}

int ng_baseline_restricted(const ng_model *m, const ng_game_params *gp, ng_restriction r,
                           const ng_solver_params *sp, double *value, bool *exact, ng_error *err) {
  *value = 0.0;
  *exact = false;
  if (!m || !m->d)
    return ng_error_set(err, NG_EINVAL, "", "the restricted game needs an analysed model");
  if (r != NG_RESTRICT_DEFEND_POWER_ONLY && r != NG_RESTRICT_ATTACK_POWER_ONLY)
    return ng_error_set(err, NG_EINVAL, "", "unknown restriction %d", (int)r);
  const ng_descriptor *d = m->d;
  ng_game_params p = *gp;
  ng_game g;
  ng_solution s;
  memset(&g, 0, sizeof g);
  memset(&s, 0, sizeof s);
  bool defend = r == NG_RESTRICT_DEFEND_POWER_ONLY;
  bool *flags = ng_calloc(defend ? d->n_subsystems : d->n, sizeof *flags);
  int rc = NG_OK;
  if (!flags) {
    rc = ng_error_set(err, NG_ENOMEM, "", "out of memory for the restricted game");
    goto done;
  }
  if (defend) {
    for (size_t i = 0; i < d->n_subsystems; i++)
      flags[i] =
          (gp->defended ? gp->defended[i] : true) && d->subsystems[i].infra == NG_INFRA_POWER;
    p.defended = flags;
  } else {
    size_t any = 0;
    for (size_t i = 0; i < d->n; i++) {
      flags[i] = (gp->attackable ? gp->attackable[i] : d->states[i].attackable) &&
                 d->states[i].infra == NG_INFRA_POWER;
      any += flags[i];
    }
    if (!any) {
      rc = ng_error_set(err, NG_EINVAL, "/attackable_states",
                        "no power state is attackable: the attack-power-only game is empty");
      goto done;
    }
    p.attackable = flags;
  }
  if ((rc = ng_game_init(&g, m, &p, err)) != NG_OK || (rc = ng_solve(&g, sp, &s, err)) != NG_OK)
    goto done;
  *value = s.value;
  *exact = s.exact;
done:
  ng_solution_free(&s);
  ng_game_free(&g);
  free(flags);
  return rc;
}

int ng_baseline_restricted_game(const ng_game *g, ng_restriction r, const ng_solver_params *sp,
                                double *value, bool *exact, ng_error *err) {
  *value = 0.0;
  *exact = false;
  if (!g || !g->model || !g->model->d)
    return ng_error_set(err, NG_EINVAL, "", "the restricted game needs a game with its model");
  if (r != NG_RESTRICT_DEFEND_POWER_ONLY && r != NG_RESTRICT_ATTACK_POWER_ONLY)
    return ng_error_set(err, NG_EINVAL, "", "unknown restriction %d", (int)r);
  const ng_descriptor *d = g->model->d;
  ng_game sub;
  ng_solution s;
  memset(&sub, 0, sizeof sub);
  memset(&s, 0, sizeof s);
  bool defend = r == NG_RESTRICT_DEFEND_POWER_ONLY;
  bool *flags = ng_calloc(defend ? d->n_subsystems : d->n, sizeof *flags);
  int rc = NG_OK;
  if (!flags) {
    rc = ng_error_set(err, NG_ENOMEM, "", "out of memory for the restricted game");
    goto done;
  }
  if (defend) {
    for (size_t i = 0; i < d->n_subsystems; i++)
      flags[i] = d->subsystems[i].infra == NG_INFRA_POWER;
    rc = ng_game_init_restricted(&sub, g, NULL, flags, err);
  } else {
    size_t any = 0;
    for (size_t t = 0; t < g->n_targets; t++) {
      size_t i = g->target_state[t];
      flags[i] = d->states[i].infra == NG_INFRA_POWER;
      any += flags[i];
    }
    if (!any) {
      rc = ng_error_set(err, NG_EINVAL, "/attackable_states",
                        "no power state is attackable: the attack-power-only game is empty");
      goto done;
    }
    rc = ng_game_init_restricted(&sub, g, flags, NULL, err);
  }
  if (rc != NG_OK || (rc = ng_solve(&sub, sp, &s, err)) != NG_OK)
    goto done;
  *value = s.value;
  *exact = s.exact;
done:
  ng_solution_free(&s);
  ng_game_free(&sub);
  free(flags);
  return rc;
}
