/* solve.h: one entry point for every solver of the security game. */
#ifndef NG_SOLVE_H
#define NG_SOLVE_H

#include "base/error.h"
#include "game/game.h"
#include "solve/solution.h"

/* Solves g with p. auto: compact LP for separable and signed impacts; matrix LP for joint when
 * the matrix fits p->matrix_limit_bytes, else fictitious play. Every returned answer carries its
 * certificate; fictitious play on a joint game without a stored matrix certifies with the exact
 * best-response payoffs it accumulated (no second pass over the payoffs). On error s is empty and
 * safe to free.
 *
 * Errors name one of the two structs given (core/base/error.h), never a request path: invalid
 * options at NG_BASE_SOLVER ("/method", "/tolerance", "/time_limit_s", "/max_iterations"); a
 * method that cannot solve g at NG_BASE_SOLVER "/method" (compact-lp on a joint game,
 * NG_EUNSUPPORTED; a matrix LP asked for a matrix over the limit, or any game too large to list
 * for the method that lists it, NG_ETOOBIG, the message naming compact-lp); a game whose payoffs
 * outgrew double precision at NG_BASE_GAME "/window_s" (ng_game_check_table, also a joint damage
 * met while solving); the deadline (p->time_limit_s from the start, or p->deadline_s when
 * earlier) passing without an answer, NG_ETIMEOUT at NG_BASE_DEADLINE, the message naming the
 * step; a numerical or allocation failure at NG_BASE_NONE. */
int ng_solve(const ng_game *g, const ng_solver_params *p, ng_solution *s, ng_error *err);

#endif
