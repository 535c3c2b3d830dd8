/* auth.h: optional bearer-token access control: where the token comes from, and its check. */
#ifndef NG_SERVER_AUTH_H
#define NG_SERVER_AUTH_H

#include <stdbool.h>
#include <stddef.h>

/* Longest token accepted, in bytes. */
#define NG_AUTH_TOKEN_MAX 4096

typedef struct ng_auth {
  char token[NG_AUTH_TOKEN_MAX + 1];
  size_t len;         /* 0: no token, every route is open */
  const char *source; /* "file", "environment" or "none", for the start-up log */
} ng_auth;

/* Sets a from token_file when it is non-empty (its first line; the file wins), else from
 * env_token when non-NULL and non-empty, else leaves authentication off. A token is 1 to
 * NG_AUTH_TOKEN_MAX visible ASCII characters (no spaces). Returns false with a one-line reason in
 * err when the file cannot be read or the token is empty, too long or holds other bytes; a is
 * then off. */
bool ng_auth_load(ng_auth *a, const char *token_file, const char *env_token, char *err,
                  size_t errsize);

/* True when a token is required. */
bool ng_auth_enabled(const ng_auth *a);

typedef enum {
  NG_AUTH_OK,      /* no token required, or the right one given */
  NG_AUTH_MISSING, /* no Authorization header, or not the Bearer scheme */
  NG_AUTH_INVALID  /* a Bearer token that is not the configured one */
} ng_auth_result;

/* Checks an Authorization header value (NULL when absent): "Bearer" (any case), spaces, the
 * token. The comparison takes time depending on the configured token's length only, never on
 * where the given token first differs. */
ng_auth_result ng_auth_check(const ng_auth *a, const char *authorization);

/* Overwrites the token in memory. */
void ng_auth_clear(ng_auth *a);

#endif
