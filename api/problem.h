/* problem.h: RFC 9457 problem details and strict, pointer-tracking JSON decoding helpers. */
#ifndef NG_PROBLEM_H
#define NG_PROBLEM_H

#include <stdbool.h>
#include <stddef.h>

#include <jansson.h>

#include "api.h"
#include "error.h"

/* A problem under construction: the first status set wins; errors accumulate (capped at 32). */
typedef struct ng_problem {
  int status; /* 0 while no error */
  char title[128];
  char detail[512];
  json_t *errors; /* array of {pointer, message}, owned */
} ng_problem;

void ng_problem_init(ng_problem *p);
void ng_problem_clear(ng_problem *p);
bool ng_problem_failed(const ng_problem *p);

/* Adds one {pointer, message} error; sets status/title/detail when none is set yet. */
void ng_problem_add(ng_problem *p, int status, const char *pointer, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* Adds a core ng_error under a pointer prefix; status 422 for model errors, 413/422 for
 * NG_ETOOBIG, 504 for NG_ETIMEOUT, 500 for NG_ENOMEM/NG_ENUMERIC. */
void ng_problem_from_error(ng_problem *p, const ng_error *err, const char *prefix);

/* Moves the problem into out as an application/problem+json response and clears p. */
void ng_problem_respond(ng_problem *p, ng_api_response *out);

/* Builds a JSON pointer: base + "/" + escaped token (RFC 6901: ~ -> ~0, / -> ~1). */
void ng_ptr_key(char *buf, size_t size, const char *base, const char *key);
void ng_ptr_index(char *buf, size_t size, const char *base, size_t index);

/* Decoding helpers. Each checks type and range of one member of obj (pointer ptr of obj), adds a
 * 400/422 problem naming the member's pointer when it is wrong, and returns false then. A missing
 * optional member leaves *out at the default given and returns true. */
bool ng_dec_object(ng_problem *p, json_t *obj, const char *ptr, const char *const *allowed);
bool ng_dec_number(ng_problem *p, json_t *obj, const char *ptr, const char *key, bool required,
                   double lo, double hi, double def, double *out);
bool ng_dec_int(ng_problem *p, json_t *obj, const char *ptr, const char *key, bool required,
                long long lo, long long hi, long long def, long long *out);
bool ng_dec_bool(ng_problem *p, json_t *obj, const char *ptr, const char *key, bool required,
                 bool def, bool *out);
/* *out borrows the string of obj (valid while obj lives); def may be NULL. */
bool ng_dec_string(ng_problem *p, json_t *obj, const char *ptr, const char *key, bool required,
                   const char *def, const char **out);
/* Picks one of choices (NULL-terminated); *out is its index. */
bool ng_dec_enum(ng_problem *p, json_t *obj, const char *ptr, const char *key, bool required,
                 const char *const *choices, int def, int *out);
/* *out borrows the array member (NULL when absent and optional). */
bool ng_dec_array(ng_problem *p, json_t *obj, const char *ptr, const char *key, bool required,
                  size_t min_len, size_t max_len, json_t **out);

#endif
