/* problem.h: RFC 9457 problem details and strict, pointer-tracking JSON decoding helpers. */
#ifndef NG_PROBLEM_H
#define NG_PROBLEM_H

#include <stdbool.h>
#include <stddef.h>

#include <jansson.h>

#include "api/api.h"
#include "base/error.h"

/* A problem under construction: the first status set wins; errors accumulate (capped at 32). */
typedef struct ng_problem {
  int status; /* 0 while no error */
  char title[128];
  char detail[512];
  json_t *errors;  /* array of {pointer, message}, owned; NULL until the first error */
  char slug[48];   /* the problem type is "tag:nashgrid,2026:problem/" + slug */
  size_t n_errors; /* errors added, including those beyond the cap */
} ng_problem;

/* Empties p (no error). ng_problem_clear releases its errors and empties it again. */
void ng_problem_init(ng_problem *p);
void ng_problem_clear(ng_problem *p);
/* True once any error was added. */
bool ng_problem_failed(const ng_problem *p);

/* Adds one {pointer, message} error; sets status/title/detail when none is set yet. */
void ng_problem_add(ng_problem *p, int status, const char *pointer, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* Like ng_problem_add with a specific problem type slug (used when it is the first error). */
void ng_problem_add_typed(ng_problem *p, int status, const char *slug, const char *pointer,
                          const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

/* The request pointer of a core error, into buf (truncated, always terminated): the member of
 * the request that holds what err->pointer is relative to (err->base, core/base/error.h), then
 * err->pointer. The one table of those members: NG_BASE_INPUT is input, the member the caller
 * took the failing function's input from (NULL: the request itself); NG_BASE_GAME is /game;
 * NG_BASE_SOLVER is /solver; NG_BASE_DEADLINE is /solver/time_limit_s (the time limit sets every
 * deadline of a request); NG_BASE_NONE is the request itself. */
void ng_problem_pointer(char *buf, size_t size, const ng_error *err, const char *input);

/* Adds a core ng_error at its request pointer (ng_problem_pointer with input); nothing when err is
 * NG_OK. Status 422 for NG_EINVAL, NG_ESINGULAR, NG_ENOTFOUND, NG_ETOOBIG (its message names the
 * limit) and NG_EUNSUPPORTED; 504 for NG_ETIMEOUT; 500 for NG_ENOMEM, NG_ENUMERIC and unknown
 * codes. */
void ng_problem_from_error(ng_problem *p, const ng_error *err, const char *input);

/* The HTTP status ng_problem_from_error gives a core error code. */
int ng_problem_status_of(int code);

/* "an object", "an array", "a string", "an integer", "a number", "a boolean", "null" or "nothing"
 * (v NULL): the JSON type of v as a message says it. */
const char *ng_json_type_name(const json_t *v);

/* Moves the problem into out as an application/problem+json response and clears p. The detail is
 * the first error ("pointer: message") and how many more followed. A p without error answers 500.
 * Allocation failure leaves out->body NULL with the status set. */
void ng_problem_respond(ng_problem *p, ng_api_response *out);

/* Builds a JSON pointer: base + "/" + escaped token (RFC 6901: ~ -> ~0, / -> ~1); truncated (never
 * overflowing buf, always terminated) when it does not fit. */
void ng_ptr_key(char *buf, size_t size, const char *base, const char *key);
void ng_ptr_index(char *buf, size_t size, const char *base, size_t index);

/* Decoding helpers. Each checks type and range of one member of obj (pointer ptr of obj), adds a
 * 400/422 problem naming the member's pointer when it is wrong, and returns false then. A missing
 * optional member leaves *out at the default given and returns true (also on failure *out holds
 * the default). 400: obj not an object, member missing when required, wrong JSON type, an integer
 * that is not integral; 422: a value out of range, a non-finite number, an unknown enum choice.
 * Ranges are inclusive; lo = DBL_MIN for ng_dec_number means "greater than 0". Integers may be
 * written as 3 or 3.0. ng_dec_object checks obj is an object and that every member is in the
 * NULL-terminated allowed list (NULL allowed: any member); each unknown member is a 400 naming its
 * pointer and the allowed members. */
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

/* Copies at most 64 bytes of s (NULL: empty) into buf (size >= 68) for quoting a user-given name
 * in a message: cut at a UTF-8 character boundary, "..." when shortened, invalid bytes as '?'.
 * Returns buf. */
const char *ng_quote_name(char *buf, size_t size, const char *s);

#endif
