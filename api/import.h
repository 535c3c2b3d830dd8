/* import.h: POST /v1/models/import, the standard files of each field translated into a component
 * network, and the "import" member accepted wherever a request gives a network. */
#ifndef NG_API_IMPORT_H
#define NG_API_IMPORT_H

#include <stdbool.h>

#include <jansson.h>

#include "api/api.h"
#include "api/problem.h"
#include "io/import.h"

/* Decodes an import object at ptr ({power, dynamics, gas, water, links, subsystems, defaults};
 * each file {format, text}) and runs the readers and translators into out (ng_import_init'ed
 * here; free with ng_import_free also on failure). A file's error is a 422 at
 * "<ptr>/<file>/text" with its line (the problem's error entry gains "line"), a link's at its
 * pointer under "<ptr>/links". False on error. deadline_s: absolute (base/clock.h), 0 none. */
bool ng_api_import_decode(ng_problem *p, json_t *obj, const char *ptr, double deadline_s,
                          ng_import *out);

/* POST /v1/models/import: {components, derived, warnings, sources, operating_point, model}. The
 * model is assembled and analysed when it has at most NG_API_MAX_STATES states; otherwise model
 * says how many it has and that the limit refuses it for solving (the import itself succeeds). */
void ng_api_models_import(json_t *request, const ng_api_config *cfg, ng_api_response *out);

#endif
