/* error.h: nashgrid's error codes and the ng_error that carries code, JSON pointer and message. */
#ifndef NG_ERROR_H
#define NG_ERROR_H

#include <stddef.h>

/* Error codes are negative; NG_OK is zero. ng_strerror() names each. */
enum {
  NG_OK = 0,
  NG_EINVAL = -1,      /* invalid input: a size, a number, a name */
  NG_ENOMEM = -2,      /* allocation failed or a size would overflow */
  NG_ESINGULAR = -3,   /* a matrix that must be invertible is (numerically) singular */
  NG_ETOOBIG = -4,     /* the problem exceeds a configured limit */
  NG_ENUMERIC = -5,    /* a numerical method failed (LAPACK, GLPK, no convergence) */
  NG_ETIMEOUT = -6,    /* the deadline passed before an answer was found */
  NG_ENOTFOUND = -7,   /* an unknown name or id */
  NG_EUNSUPPORTED = -8 /* a valid request this method cannot answer */
};

#define NG_POINTER_MAX 256
#define NG_MESSAGE_MAX 512

/* What an error's pointer is relative to. The rule of core/: a function writes pointers relative
 * to what it was given, never a path of a request, and says in base which of its arguments that
 * is. A function with one input (a descriptor, a component network, a payoff matrix, or the named
 * arrays and numbers of its arguments) leaves NG_BASE_INPUT; a function given several structs
 * (the game and the solver's options, say) names the one to blame. The kinds after NG_BASE_INPUT
 * mean the same struct at every level of core/, so a caller forwards them unchanged; an
 * NG_BASE_INPUT error of a callee is relative to the callee's input, which the caller built, so
 * the caller re-points it relative to its own arguments (ng_error_forward). Each header states
 * the base of the errors its functions set. Whoever holds those structs in a bigger document
 * (api/ holds them in a request) adds the prefix of each base in one place. */
typedef enum ng_error_base {
  NG_BASE_INPUT = 0, /* the function's input: "/A/2/3" of a descriptor, "/taus_s/3" of the
                        damage table's arguments, "" for the input as a whole */
  NG_BASE_NONE,      /* nothing the caller gave is to blame (an allocation or a numerical method
                        failed inside a multi-struct computation); the pointer is "" */
  NG_BASE_GAME,      /* the game: ng_game_params, or the ng_game built from them, its members
                        by their request names ("/window_s", "/connections"); "" for the game as
                        a whole */
  NG_BASE_SOLVER,    /* the solver's options: ng_solver_params, or the ng_lp_params derived from
                        them ("/method", "/time_limit_s") */
  NG_BASE_DEADLINE   /* the deadline or time limit the function was given (a number, however deep
                        it was passed); the pointer is "": what set the deadline is to blame */
} ng_error_base;

/* An error report. The pointer is a JSON pointer (RFC 6901) relative to base (above), empty when
 * base names the whole of it or nothing is to blame. */
typedef struct ng_error {
  int code;
  ng_error_base base;
  char pointer[NG_POINTER_MAX];
  long line; /* 1-based line of a text input (a network file) to blame; 0 when none */
  char message[NG_MESSAGE_MAX];
} ng_error;

/* Clears an error to NG_OK (base NG_BASE_INPUT, no pointer, no line, no message). */
void ng_error_init(ng_error *err);

/* Sets code, pointer (may be NULL) and printf-style message with base NG_BASE_INPUT, unless an
 * error is already set: the first error wins. err may be NULL. Returns code, so
 * `return ng_error_set(...)` reads well. */
int ng_error_set(ng_error *err, int code, const char *pointer, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* As ng_error_set with the base of the pointer given. */
int ng_error_set_at(ng_error *err, int code, ng_error_base base, const char *pointer,
                    const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

/* NG_ETIMEOUT at NG_BASE_DEADLINE (pointer ""): the deadline passed. As ng_error_set. */
int ng_error_timeout(ng_error *err, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Makes a callee's error (from, set; a local ng_error the callee filled) the caller's: copies code,
 * line and message into err with base and pointer (NULL: from's pointer) replaced, unless err is
 * already set. ng_error_copy keeps from's base and pointer too. Both return from->code. */
int ng_error_forward(ng_error *err, const ng_error *from, ng_error_base base, const char *pointer);
int ng_error_copy(ng_error *err, const ng_error *from);

/* As ng_error_set, and records the 1-based line of a text input that is to blame (readers of
 * network files: the pointer then names the file's member of the request, "" in core/io). */
int ng_error_set_line(ng_error *err, int code, const char *pointer, long line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

/* Prepends prefix to the pointer of a set error ("/network/descriptor" + "/A/2/3"); the base is
 * unchanged. */
void ng_error_prefix(ng_error *err, const char *prefix);

/* A short constant name for an error code ("invalid input"). */
const char *ng_strerror(int code);

#endif
