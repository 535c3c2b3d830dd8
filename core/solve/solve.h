/* solve.h: one entry point for every solver of the security game. */
#ifndef NG_SOLVE_H
#define NG_SOLVE_H

#include "base/error.h"
#include "game/game.h"
#include "solve/solution.h"

/* Solves g with p. auto: compact LP for separable and signed impacts; matrix LP for joint when
 * the matrix fits p->matrix_limit_bytes, else fictitious play. A matrix LP asked for a matrix over
 * the limit is NG_ETOOBIG (pointer "/solver/method", message naming compact-lp). compact-lp on a
 * joint game is NG_EUNSUPPORTED. On deadline (p->time_limit_s from the start, or p->deadline_s
 * when earlier) without an answer: NG_ETIMEOUT (pointer "/solver/time_limit_s", the message
 * naming the step). Every returned answer carries its certificate; fictitious play on a joint
 * game without a stored matrix certifies with the exact best-response payoffs it accumulated
 * (no second pass over the payoffs). On error s is empty and safe to free. */
int ng_solve(const ng_game *g, const ng_solver_params *p, ng_solution *s, ng_error *err);

#endif
