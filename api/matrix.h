/* matrix.h: POST /v1/matrix-games/solve, a zero-sum matrix game by the matrix-game LP. */
#ifndef NG_API_MATRIX_H
#define NG_API_MATRIX_H

#include <jansson.h>

#include "api/api.h"

/* POST /v1/matrix-games/solve: {"payoffs": [[...]]} (the row player maximises) or {"nfg": text}
 * (a Gambit strategic-form file) to {value, row_strategy, column_strategy, certificate, solver,
 * [row_labels, column_labels]}. Matrices beyond cfg->matrix_limit_bytes are refused (422). */
void ng_api_matrix_solve(json_t *request, const ng_api_config *cfg, ng_api_response *out);

#endif
