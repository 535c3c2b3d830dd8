/* enumerate.h: explicit strategy spaces of the security game and its payoff matrix.
 *
 * Errors: a game too large to list (a count or a size that overflows, a matrix over the limit) is
 * refused at NG_BASE_INPUT with pointer "": the game given, as a whole (a caller that chose to list
 * it re-points this at its own reason, ng_solve at the method); an allocation that fails is
 * NG_ENOMEM at NG_BASE_NONE; a deadline NG_ETIMEOUT at NG_BASE_DEADLINE; the errors of joint
 * damages as ng_game_damage_error makes them (core/game.h). */
#ifndef NG_ENUMERATE_H
#define NG_ENUMERATE_H

#include <stddef.h>

#include "base/clock.h"
#include "base/error.h"
#include "game/game.h"

/* All attack sets of size 0..K in lexicographic order of their ascending index sequences (a
 * prefix before its extensions: {}, {0}, {0,1}, ..., {0,2}, ...). parent[r] is the row of the set
 * without its last element (SIZE_MAX for the empty set), so payoffs can be built incrementally. */
typedef struct ng_attack_list {
  size_t n, K;
  size_t *size;   /* n */
  size_t *set;    /* n x K target indices, first size[r] used */
  size_t *parent; /* n */
} ng_attack_list;

/* All allocations in lexicographic order (first subsystem most significant): m_i = (1 + a_i) q,
 * a_i = 0 on undefended subsystems, sum m_i <= B. */
typedef struct ng_alloc_list {
  size_t n, n_subsystems;
  long *alloc; /* n x n_subsystems connections */
} ng_alloc_list;

/* The payoff matrix: rows = attack sets, cols = allocations, P[r * cols + c], row-major. The
 * attacker (rows) maximises. */
typedef struct ng_payoff_matrix {
  ng_attack_list rows;
  ng_alloc_list cols;
  double *P;
} ng_payoff_matrix;

/* Bytes the explicit game needs (the two lists, the matrix and the build's scratch), or NG_ETOOBIG
 * (NG_BASE_INPUT "") when a count or the byte total overflows. *rows and *cols get the
 * strategy counts when they fit in size_t. */
int ng_payoff_matrix_bytes(const ng_game *g, size_t *rows, size_t *cols, size_t *bytes,
                           ng_error *err);

/* Enumerates the attack sets of g: NG_ETOOBIG (their count) or NG_ENOMEM (their size) at
 * NG_BASE_INPUT "" when they overflow size_t, NG_ENOMEM at NG_BASE_NONE on allocation failure. On
 * error a is empty. */
int ng_enumerate_attacks(const ng_game *g, ng_attack_list *a, ng_error *err);

/* Enumerates the allocations of g, errors as ng_enumerate_attacks. On error l is empty. */
int ng_enumerate_allocations(const ng_game *g, ng_alloc_list *l, ng_error *err);

void ng_attack_list_free(ng_attack_list *a);
void ng_alloc_list_free(ng_alloc_list *l);

/* Enumerates both spaces and builds the matrix. Separable/signed: in one pass from the damage
 * table (a row is its parent row plus one target's damages, so entries equal ng_game_payoff
 * bit for bit). Joint: ng_damage_joint once per distinct (set, detection-time tuple), cached
 * within a row. Refuses above limit_bytes with NG_ETOOBIG (NG_BASE_INPUT "", message naming the
 * limit and the compact-lp method); NG_ETIMEOUT (NG_BASE_DEADLINE) when time_limit_s (> 0; <= 0
 * means no limit) or the game's deadline_s passes during the build, also inside one joint damage.
 * On error pm is empty and safe to free. */
int ng_payoff_matrix_build(const ng_game *g, size_t limit_bytes, double time_limit_s,
                           ng_payoff_matrix *pm, ng_error *err);

void ng_payoff_matrix_free(ng_payoff_matrix *pm);

/* The largest absolute entry of pm->P (0 when the matrix is not built): the payoff scale of a
 * certificate over listed strategies. */
double ng_payoff_matrix_scale(const ng_payoff_matrix *pm);

#endif
