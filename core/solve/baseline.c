/* baseline.c: the paper's comparisons: equal allocation and the restricted games (Sec. V). */
#include "solve/baseline.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "base/alloc.h"
#include "game/enumerate.h"
#include "game/oracle.h"

/* Makes a callee's error (from) the equal-allocation baseline's: the deadline and the game's
 * members (a damage that overflowed is the window's) as they are, anything else the baseline's
 * as a whole (NG_BASE_INPUT ""). */
static int equal_error(ng_error *err, const ng_error *from) {
  ng_error own;
  ng_error_init(&own);
  ng_game_damage_error(&own, from);
  if (own.base == NG_BASE_DEADLINE || own.base == NG_BASE_GAME)
    return ng_error_copy(err, &own);
  return ng_error_forward(err, &own, NG_BASE_INPUT, "");
}

/* Makes an error of a restricted game (built, then solved) the restricted baseline's: its deadline
 * is the caller's, anything else is about a game the caller never gave, so it is the baseline's as
 * a whole (NG_BASE_INPUT ""). */
static int restricted_error(ng_error *err, const ng_error *from) {
  if (from->base == NG_BASE_DEADLINE)
    return ng_error_copy(err, from);
  return ng_error_forward(err, from, NG_BASE_INPUT, "");
}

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
    return ng_error_timeout(err,
                            "the time limit passed while computing the equal-allocation "
                            "baseline (a joint damage per attack set); raise "
                            "solver.time_limit_s or leave the baseline out (report.baselines)");
  if (rc != NG_OK)
    equal_error(err, &inner);
  return rc;
}

/* The equal allocation of a separable or signed game: its damages at tau (g->equal_damage, or
 * one table evaluation for a game built without it) against the mixture of s, and the top-K
 * positive ones as the attacker's best response. */
static int equal_separable(const ng_game *g, const ng_solution *s, double tau, ng_equal_baseline *b,
                           ng_error *err) {
  size_t n = g->n_targets;
  double *d = ng_calloc(n, sizeof *d);
  if (!d)
    return ng_error_set(err, NG_ENOMEM, "", "out of memory for the baseline");
  int rc = NG_OK;
  ng_error inner;
  ng_error_init(&inner);
  if (g->equal_damage)
    memcpy(d, g->equal_damage, n * sizeof *d);
  else if ((rc = ng_damage_table_until(g->model, g->impact, g->target_state, g->magnitude, n, &tau,
                                       1, g->deadline_s, d, &inner)) != NG_OK) {
    equal_error(err, &inner);
    goto done;
  }
  double v = 0.0;
  for (size_t a = 0; a < s->n_attacks; a++) {
    double x = 0.0;
    for (size_t r = 0; r < s->attack_size[a]; r++)
      x += d[s->attack_set[a * s->K + r]];
    v += s->attack_prob[a] * x;
  }
  b->vs_equilibrium = v;
  b->vs_best_response = ng_oracle_attacker(g, d, b->best_response, &b->best_response_size);
done:
  free(d);
  return rc;
}

/* The equal allocation of a joint game: one joint damage per attack set of the mixture of s, then
 * per attack set of g (the best response, by enumeration). */
static int equal_joint(const ng_game *g, const ng_solution *s, double tau, ng_equal_baseline *b,
                       ng_error *err) {
  size_t K = g->K;
  size_t *states = ng_calloc(K, sizeof *states);
  double *mag = ng_calloc(K, sizeof *mag), *taus = ng_calloc(K, sizeof *taus);
  ng_attack_list rows;
  memset(&rows, 0, sizeof rows);
  int rc = NG_OK;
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
  ng_error inner;
  ng_error_init(&inner);
  if ((rc = ng_enumerate_attacks(g, &rows, &inner)) != NG_OK) {
    equal_error(err, &inner);
    goto done;
  }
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

/* Separable/signed: the damages at tau = T N / B (the game's equal_damage, evaluated with its
 * table; a game without it gets one table evaluation); the best response is the top-K positive
 * damages. Joint: ng_damage_joint for the mixture's sets and for every attack set (the best
 * response is found by enumeration: NG_ETOOBIG when the sets cannot be counted in size_t,
 * NG_ENOMEM when they cannot be listed, so g->deadline_s is what bounds a large joint game).
 * Damage evaluated after g->deadline_s gives NG_ETIMEOUT. */
int ng_baseline_equal(const ng_game *g, const ng_solution *s, ng_equal_baseline *b, ng_error *err) {
  memset(b, 0, sizeof *b);
  if (!g->model)
    return ng_error_set(err, NG_EINVAL, "", "the equal-allocation baseline needs the game's model");
  if (g->K > sizeof b->best_response / sizeof b->best_response[0])
    return ng_error_set_at(err, NG_EUNSUPPORTED, NG_BASE_GAME, "/max_attacked_states",
                           "the equal-allocation report holds attack sets of at most 64 states");
  if (s->n_targets != g->n_targets || s->K != g->K)
    return ng_error_set(err, NG_EINVAL, "", "the solution does not belong to this game");
  double tau = g->window_s * (double)g->n_subsystems / (double)g->B;
  if (g->impact != NG_IMPACT_JOINT)
    return equal_separable(g, s, tau, b, err);
  return equal_joint(g, s, tau, b, err);
}

/* Zeroed flags for restriction r: one per subsystem (defend power only) or per state (attack power
 * only) of d; NULL after setting err (NG_ENOMEM). */
static bool *restriction_flags(const ng_descriptor *d, ng_restriction r, ng_error *err) {
  bool *flags =
      ng_calloc(r == NG_RESTRICT_DEFEND_POWER_ONLY ? d->n_subsystems : d->n, sizeof(bool));
  if (!flags)
    ng_error_set(err, NG_ENOMEM, "", "out of memory for the restricted game");
  return flags;
}

/* The attack-power-only game of a model without an attackable power state. */
static int no_power_target(ng_error *err) {
  return ng_error_set(err, NG_EINVAL, "",
                      "no power state is attackable: the attack-power-only game is empty");
}

/* Solves the restricted game sub into *value and *exact; errors as restricted_error makes them. */
static int solve_restricted(const ng_game *sub, const ng_solver_params *sp, double *value,
                            bool *exact, ng_error *err) {
  ng_solution s;
  ng_error inner;
  ng_error_init(&inner);
  int rc = ng_solve(sub, sp, &s, &inner);
  if (rc == NG_OK) {
    *value = s.value;
    *exact = s.exact;
  } else {
    restricted_error(err, &inner);
  }
  ng_solution_free(&s);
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
  bool *flags = restriction_flags(d, r, err);
  if (!flags)
    return NG_ENOMEM;
  ng_game_params p = *gp;
  int rc = NG_OK;
  if (r == NG_RESTRICT_DEFEND_POWER_ONLY) {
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
      rc = no_power_target(err);
      goto done;
    }
    p.attackable = flags;
  }
  ng_game g;
  ng_error built;
  ng_error_init(&built);
  if ((rc = ng_game_init(&g, m, &p, &built)) == NG_OK)
    rc = solve_restricted(&g, sp, value, exact, err);
  else
    restricted_error(err, &built);
  ng_game_free(&g);
done:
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
  bool *flags = restriction_flags(d, r, err);
  if (!flags)
    return NG_ENOMEM;
  ng_game sub;
  memset(&sub, 0, sizeof sub);
  ng_error built;
  ng_error_init(&built);
  int rc;
  if (r == NG_RESTRICT_DEFEND_POWER_ONLY) {
    for (size_t i = 0; i < d->n_subsystems; i++)
      flags[i] = d->subsystems[i].infra == NG_INFRA_POWER;
    rc = ng_game_init_restricted(&sub, g, NULL, flags, &built);
  } else {
    size_t any = 0;
    for (size_t t = 0; t < g->n_targets; t++) {
      size_t i = g->target_state[t];
      flags[i] = d->states[i].infra == NG_INFRA_POWER;
      any += flags[i];
    }
    if (!any) {
      rc = no_power_target(err);
      goto done;
    }
    rc = ng_game_init_restricted(&sub, g, flags, NULL, &built);
  }
  if (rc == NG_OK)
    rc = solve_restricted(&sub, sp, value, exact, err);
  else
    restricted_error(err, &built);
done:
  ng_game_free(&sub);
  free(flags);
  return rc;
}
