/* auth.c: the bearer token from a file or the environment, and its constant-time comparison. */
#include "auth.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

/* Stores the token s (n bytes) in a after checking it; false with a reason otherwise. */
static bool store(ng_auth *a, const char *s, size_t n, const char *source, char *err,
                  size_t errsize) {
  if (n == 0) {
    snprintf(err, errsize, "%s: the token is empty", source);
    return false;
  }
  if (n > NG_AUTH_TOKEN_MAX) {
    snprintf(err, errsize, "%s: the token is longer than %d bytes", source, NG_AUTH_TOKEN_MAX);
    return false;
  }
  for (size_t i = 0; i < n; i++) {
    unsigned char c = (unsigned char)s[i];
    if (c < 0x21 || c > 0x7e) {
      snprintf(err, errsize,
               "%s: the token may hold only visible ASCII characters (byte %zu is 0x%02x)", source,
               i + 1, c);
      return false;
    }
  }
  memcpy(a->token, s, n);
  a->token[n] = '\0';
  a->len = n;
  return true;
}

bool ng_auth_load(ng_auth *a, const char *token_file, const char *env_token, char *err,
                  size_t errsize) {
  ng_auth_clear(a);
  a->source = "none";
  if (token_file && *token_file) {
    FILE *f = fopen(token_file, "rb");
    if (!f) {
      snprintf(err, errsize, "--token-file %s: %s", token_file, strerror(errno));
      return false;
    }
    /* One byte more than the limit (plus a line end) tells an over-long token apart. */
    char buf[NG_AUTH_TOKEN_MAX + 3];
    size_t n = fread(buf, 1, sizeof buf, f);
    bool failed = ferror(f) != 0;
    fclose(f);
    if (failed) {
      snprintf(err, errsize, "--token-file %s: read error", token_file);
      return false;
    }
    size_t line = 0;
    while (line < n && buf[line] != '\n' && buf[line] != '\r')
      line++;
    if (line == n && n == sizeof buf)
      line = NG_AUTH_TOKEN_MAX + 1; /* no line end within reach: too long */
    while (line && line <= NG_AUTH_TOKEN_MAX && (buf[line - 1] == ' ' || buf[line - 1] == '\t'))
      line--;
    bool ok = store(a, buf, line, "--token-file", err, errsize);
    memset(buf, 0, sizeof buf);
    if (ok)
      a->source = "file";
    return ok;
  }
  if (env_token && *env_token) {
    if (!store(a, env_token, strlen(env_token), "NASHGRID_TOKEN", err, errsize))
      return false;
    a->source = "environment";
  }
  return true;
}

bool ng_auth_enabled(const ng_auth *a) {
  return a->len > 0;
}

ng_auth_result ng_auth_check(const ng_auth *a, const char *authorization) {
  if (a->len == 0)
    return NG_AUTH_OK;
  if (!authorization)
    return NG_AUTH_MISSING;
  const char *s = authorization;
  while (*s == ' ' || *s == '\t')
    s++;
  if (strncasecmp(s, "Bearer", 6) != 0 || (s[6] != ' ' && s[6] != '\t'))
    return NG_AUTH_MISSING;
  s += 6;
  while (*s == ' ' || *s == '\t')
    s++;
  size_t n = strlen(s);
  while (n && (s[n - 1] == ' ' || s[n - 1] == '\t'))
    n--;
  /* Every byte of the configured token is visited whatever the given one holds; a length
   * mismatch is folded into the same accumulator. */
  unsigned char diff = (unsigned char)(n != a->len);
  for (size_t i = 0; i < a->len; i++) {
    unsigned char g = i < n ? (unsigned char)s[i] : 0;
    diff |= (unsigned char)(g ^ (unsigned char)a->token[i]);
  }
  return diff == 0 ? NG_AUTH_OK : NG_AUTH_INVALID;
}

void ng_auth_clear(ng_auth *a) {
  volatile char *p = a->token;
  for (size_t i = 0; i < sizeof a->token; i++)
    p[i] = 0;
  a->len = 0;
}
