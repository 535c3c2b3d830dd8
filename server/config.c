/* config.c: flags and NASHGRID_* environment variables for nashgridd (flags win). */
#include "config.h"

#include "cors.h"
#include "redis.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void ng_server_config_init(ng_server_config *cfg) {
  memset(cfg, 0, sizeof *cfg);
  cfg->port = 8080;
  snprintf(cfg->bind, sizeof cfg->bind, "%s", "0.0.0.0");
  cfg->workers = 2;
  cfg->queue = 64;
  cfg->max_body_bytes = (size_t)8 << 20;
  cfg->connection_timeout_s = 30;
  cfg->connection_limit = 1024;
  cfg->header_timeout_s = 10.0;
  cfg->min_body_rate = 1024;
  cfg->probe_reserve = 8;
  cfg->send_grace_s = 10.0;
  cfg->min_send_rate = 1024;
  cfg->answer_memory_bytes = (size_t)512 << 20;
  cfg->shutdown_grace_s = 30.0;
  cfg->log_level = NG_LOG_INFO;
  ng_api_config_init(&cfg->api);
  cfg->healthcheck = false;
  cfg->metrics_public = false;
  ng_jobs_config_init(&cfg->jobs);
  cfg->cache_mb = 256;
  snprintf(cfg->cors_origins, sizeof cfg->cors_origins, "%s", "*");
}

/* One setting: its flag, its environment variable and how its value is stored. */
typedef enum {
  OPT_UINT,
  OPT_SIZE,
  OPT_SECONDS,
  OPT_STRING,
  OPT_LEVEL,
  OPT_PATH,
  OPT_BOOL,
  OPT_ORIGINS,
  OPT_STORE
} opt_kind;
typedef struct {
  const char *flag;
  const char *env;
  opt_kind kind;
  unsigned long long lo, hi; /* range for OPT_UINT and OPT_SIZE */
  const char *help;
} opt_spec;

static const opt_spec specs[] = {
    {"--port", "NASHGRID_PORT", OPT_UINT, 0, 65535, "TCP port, 0 picks a free one (8080)"},
    {"--bind", "NASHGRID_BIND", OPT_STRING, 0, 0, "address to listen on (0.0.0.0)"},
    {"--workers", "NASHGRID_WORKERS", OPT_UINT, 1, 256, "solver threads (2)"},
    {"--queue", "NASHGRID_QUEUE", OPT_UINT, 0, 65536,
     "solves waiting for a worker before 503 (64)"},
    {"--max-body", "NASHGRID_MAX_BODY", OPT_SIZE, 1, (unsigned long long)1 << 32,
     "largest request body in bytes, as sent and once decompressed (8388608)"},
    {"--matrix-limit", "NASHGRID_MATRIX_LIMIT", OPT_SIZE, 1, SIZE_MAX,
     "largest payoff matrix in bytes (268435456)"},
    {"--default-time-limit", "NASHGRID_DEFAULT_TIME_LIMIT", OPT_SECONDS, 0, 0,
     "solver.time_limit_s when a request gives none (10)"},
    {"--max-time-limit", "NASHGRID_MAX_TIME_LIMIT", OPT_SECONDS, 0, 0,
     "cap on solver.time_limit_s (60)"},
    {"--connection-timeout", "NASHGRID_CONNECTION_TIMEOUT", OPT_UINT, 1, 3600,
     "seconds before an idle connection is closed (30)"},
    {"--max-connections", "NASHGRID_MAX_CONNECTIONS", OPT_UINT, 1, 65536,
     "simultaneous connections (1024)"},
    {"--probe-reserve", "NASHGRID_PROBE_RESERVE", OPT_UINT, 0, 1024,
     "connections over --max-connections that serve only /healthz and /readyz (8)"},
    {"--header-timeout", "NASHGRID_HEADER_TIMEOUT", OPT_SECONDS, 0, 0,
     "seconds a request's head may take after its request line, else 408 (10)"},
    {"--min-body-rate", "NASHGRID_MIN_BODY_RATE", OPT_UINT, 0, 1u << 30,
     "bytes per second a body must average once --header-timeout has passed, else 408; 0 none "
     "(1024)"},
    {"--send-grace", "NASHGRID_SEND_GRACE", OPT_SECONDS, 0, 0,
     "seconds an answer may take to be read before --min-send-rate applies (10)"},
    {"--min-send-rate", "NASHGRID_MIN_SEND_RATE", OPT_UINT, 0, 1u << 30,
     "bytes per second a client must read an answer at, on average once --send-grace has "
     "passed, else the connection closes; 0 none (1024)"},
    {"--answer-memory", "NASHGRID_ANSWER_MEMORY", OPT_SIZE, 1 << 20, SIZE_MAX,
     "bytes of answers held for their clients at once (buffered text, streamed series); over "
     "it, 503 with Retry-After (536870912)"},
    {"--shutdown-grace", "NASHGRID_SHUTDOWN_GRACE", OPT_SECONDS, 0, 0,
     "seconds SIGTERM waits for in-flight requests (30)"},
    {"--log-level", "NASHGRID_LOG_LEVEL", OPT_LEVEL, 0, 0,
     "debug, info, warn, error or off (info)"},
    {"--token-file", "NASHGRID_TOKEN_FILE", OPT_PATH, 0, 0,
     "require 'Authorization: Bearer <token>' (the file's first line) on every route but "
     "/healthz and /readyz; wins over NASHGRID_TOKEN"},
    {"--metrics-public", "NASHGRID_METRICS_PUBLIC", OPT_BOOL, 0, 0,
     "serve /metrics without the token (off: protected when a token is set)"},
    {"--tls-cert", "NASHGRID_TLS_CERT", OPT_PATH, 0, 0,
     "PEM certificate (chain): serve HTTPS; needs --tls-key"},
    {"--tls-key", "NASHGRID_TLS_KEY", OPT_PATH, 0, 0, "PEM private key of --tls-cert"},
    {"--max-job-time", "NASHGRID_MAX_JOB_TIME", OPT_SECONDS, 0, 0,
     "time limit of one job of /v1/jobs, apart from --max-time-limit (600)"},
    {"--job-retention", "NASHGRID_JOB_RETENTION", OPT_SECONDS, 0, 0,
     "seconds a finished job is kept (3600)"},
    {"--max-jobs", "NASHGRID_MAX_JOBS", OPT_UINT, 1, 1000000,
     "jobs kept at once, finished or not; 503 when all are unfinished (1000)"},
    {"--job-store-bytes", "NASHGRID_JOB_STORE_BYTES", OPT_SIZE, 1024, SIZE_MAX,
     "requests and answers the job store keeps, serialised (268435456)"},
    {"--job-store", "NASHGRID_JOB_STORE", OPT_STORE, 0, 0,
     "where jobs live: memory (this process only) or redis://HOST[:PORT][/DB] (a queue and "
     "results shared by every replica naming it) (memory)"},
    {"--job-claim-timeout", "NASHGRID_JOB_CLAIM_TIMEOUT", OPT_SECONDS, 0, 0,
     "with a redis:// store: seconds after which a job whose replica stopped refreshing its "
     "claim is run again by another (30)"},
    {"--cache-mb", "NASHGRID_CACHE_MB", OPT_UINT, 0, 1048576,
     "MiB of analysed networks and damage tables kept for later requests, 0 disables (256)"},
    {"--cors-origin", "NASHGRID_CORS_ORIGIN", OPT_ORIGINS, 0, 0,
     "origins browsers may call from: * (any, without credentials) or a comma-separated list "
     "(echoed, credentials allowed) (*)"},
};
#define SPEC_COUNT (sizeof specs / sizeof specs[0])

static bool parse_ull(const char *s, unsigned long long lo, unsigned long long hi,
                      unsigned long long *out) {
  if (!*s || *s == '-' || *s == '+')
    return false;
  errno = 0;
  char *end;
  unsigned long long v = strtoull(s, &end, 10);
  if (errno || *end || v < lo || v > hi)
    return false;
  *out = v;
  return true;
}

/* Stores value for spec i; false (with a reason in err) when it does not parse or is out of
 * range. source names the flag or variable for the message. */
static bool apply(ng_server_config *cfg, size_t i, const char *value, const char *source, char *err,
                  size_t errsize) {
  const opt_spec *s = &specs[i];
  unsigned long long u = 0;
  double d = 0;
  switch (s->kind) {
  case OPT_UINT:
  case OPT_SIZE:
    if (!parse_ull(value, s->lo, s->hi, &u)) {
      snprintf(err, errsize, "%s: expected an integer in [%llu, %llu], got '%s'", source, s->lo,
               s->hi, value);
      return false;
    }
    break;
  case OPT_SECONDS: {
    char *end;
    errno = 0;
    d = strtod(value, &end);
    if (errno || !*value || *end || !isfinite(d) || d <= 0 || d > 86400) {
      snprintf(err, errsize, "%s: expected seconds in (0, 86400], got '%s'", source, value);
      return false;
    }
    break;
  }
  case OPT_PATH: {
    char *dst = strcmp(s->flag, "--token-file") == 0 ? cfg->token_file
                : strcmp(s->flag, "--tls-cert") == 0 ? cfg->tls_cert
                                                     : cfg->tls_key;
    if (!*value || strlen(value) >= NG_CONFIG_PATH_MAX) {
      snprintf(err, errsize, "%s: expected a file path of 1 to %d bytes", source,
               NG_CONFIG_PATH_MAX - 1);
      return false;
    }
    snprintf(dst, NG_CONFIG_PATH_MAX, "%s", value);
    return true;
  }
  case OPT_BOOL: {
    static const char *const yes[] = {"1", "true", "yes", "on"};
    static const char *const no[] = {"0", "false", "no", "off"};
    for (size_t k = 0; k < 4; k++) {
      if (strcmp(value, yes[k]) == 0 || strcmp(value, no[k]) == 0) {
        cfg->metrics_public = strcmp(value, yes[k]) == 0;
        return true;
      }
    }
    snprintf(err, errsize, "%s: expected true or false (1/0, yes/no, on/off), got '%s'", source,
             value);
    return false;
  }
  case OPT_STRING:
    if (strlen(value) >= sizeof cfg->bind || !*value) {
      snprintf(err, errsize, "%s: expected an IP address, got '%s'", source, value);
      return false;
    }
    break;
  case OPT_ORIGINS:
    if (!ng_cors_list_valid(value) || strlen(value) >= sizeof cfg->cors_origins) {
      snprintf(err, errsize,
               "%s: expected * or a comma-separated list of origins like https://host:port, "
               "got '%s'",
               source, value);
      return false;
    }
    snprintf(cfg->cors_origins, sizeof cfg->cors_origins, "%s", value);
    return true;
  case OPT_STORE: {
    if (strcmp(value, "memory") == 0) {
      cfg->jobs.store[0] = '\0';
      return true;
    }
    ng_redis_url url;
    char why[200];
    if (strlen(value) >= sizeof cfg->jobs.store ||
        !ng_redis_url_parse(value, &url, why, sizeof why)) {
      snprintf(err, errsize, "%s: expected memory or redis://HOST[:PORT][/DB], got '%s'%s%s",
               source, value, strlen(value) < sizeof cfg->jobs.store ? ": " : "",
               strlen(value) < sizeof cfg->jobs.store ? why : "");
      return false;
    }
    snprintf(cfg->jobs.store, sizeof cfg->jobs.store, "%s", value);
    return true;
  }
  case OPT_LEVEL: {
    ng_log_level level;
    if (!ng_log_level_parse(value, &level)) {
      snprintf(err, errsize, "%s: expected debug, info, warn, error or off, got '%s'", source,
               value);
      return false;
    }
    cfg->log_level = level;
    return true;
  }
  }
  const char *f = s->flag;
  if (strcmp(f, "--port") == 0)
    cfg->port = (unsigned)u;
  else if (strcmp(f, "--bind") == 0)
    snprintf(cfg->bind, sizeof cfg->bind, "%s", value);
  else if (strcmp(f, "--workers") == 0)
    cfg->workers = (unsigned)u;
  else if (strcmp(f, "--queue") == 0)
    cfg->queue = (unsigned)u;
  else if (strcmp(f, "--max-body") == 0)
    cfg->max_body_bytes = (size_t)u;
  else if (strcmp(f, "--matrix-limit") == 0)
    cfg->api.matrix_limit_bytes = (size_t)u;
  else if (strcmp(f, "--default-time-limit") == 0)
    cfg->api.default_time_limit_s = d;
  else if (strcmp(f, "--max-time-limit") == 0)
    cfg->api.max_time_limit_s = d;
  else if (strcmp(f, "--connection-timeout") == 0)
    cfg->connection_timeout_s = (unsigned)u;
  else if (strcmp(f, "--max-connections") == 0)
    cfg->connection_limit = (unsigned)u;
  else if (strcmp(f, "--probe-reserve") == 0)
    cfg->probe_reserve = (unsigned)u;
  else if (strcmp(f, "--header-timeout") == 0)
    cfg->header_timeout_s = d;
  else if (strcmp(f, "--min-body-rate") == 0)
    cfg->min_body_rate = (unsigned)u;
  else if (strcmp(f, "--send-grace") == 0)
    cfg->send_grace_s = d;
  else if (strcmp(f, "--min-send-rate") == 0)
    cfg->min_send_rate = (unsigned)u;
  else if (strcmp(f, "--answer-memory") == 0)
    cfg->answer_memory_bytes = (size_t)u;
  else if (strcmp(f, "--shutdown-grace") == 0)
    cfg->shutdown_grace_s = d;
  else if (strcmp(f, "--max-job-time") == 0)
    cfg->jobs.max_job_time_s = d;
  else if (strcmp(f, "--job-retention") == 0)
    cfg->jobs.retention_s = d;
  else if (strcmp(f, "--max-jobs") == 0)
    cfg->jobs.max_jobs = (unsigned)u;
  else if (strcmp(f, "--job-store-bytes") == 0)
    cfg->jobs.max_bytes = (size_t)u;
  else if (strcmp(f, "--job-claim-timeout") == 0)
    cfg->jobs.claim_timeout_s = d;
  else if (strcmp(f, "--cache-mb") == 0)
    cfg->cache_mb = (unsigned)u;
  return true;
}

ng_config_action ng_server_config_parse(ng_server_config *cfg, int argc, char **argv, char *err,
                                        size_t errsize) {
  for (size_t i = 0; i < SPEC_COUNT; i++) {
    const char *v = getenv(specs[i].env);
    if (v && !*v && specs[i].kind == OPT_PATH) {
      /* NASHGRID_TOKEN_FILE="" would otherwise run unauthenticated without a word. */
      snprintf(err, errsize, "%s is set but empty: name a file or unset it", specs[i].env);
      return NG_CONFIG_ERROR;
    }
    if (v && *v && !apply(cfg, i, v, specs[i].env, err, errsize))
      return NG_CONFIG_ERROR;
  }
  for (int a = 1; a < argc; a++) {
    const char *arg = argv[a];
    if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0)
      return NG_CONFIG_HELP;
    if (strcmp(arg, "--version") == 0)
      return NG_CONFIG_VERSION;
    if (strcmp(arg, "--healthcheck") == 0) {
      cfg->healthcheck = true;
      continue;
    }
    /* --flag VALUE or --flag=VALUE */
    const char *eq = strchr(arg, '=');
    size_t name_len = eq ? (size_t)(eq - arg) : strlen(arg);
    size_t i = 0;
    while (i < SPEC_COUNT &&
           !(strlen(specs[i].flag) == name_len && strncmp(specs[i].flag, arg, name_len) == 0))
      i++;
    if (i == SPEC_COUNT) {
      snprintf(err, errsize, "unknown option '%s' (see --help)", arg);
      return NG_CONFIG_ERROR;
    }
    const char *value = eq ? eq + 1 : NULL;
    if (!value && specs[i].kind == OPT_BOOL)
      value = "true"; /* a bare switch */
    if (!value) {
      if (a + 1 >= argc) {
        snprintf(err, errsize, "%s needs a value", specs[i].flag);
        return NG_CONFIG_ERROR;
      }
      value = argv[++a];
    }
    if (!apply(cfg, i, value, specs[i].flag, err, errsize))
      return NG_CONFIG_ERROR;
  }
  cfg->jobs.consumers = cfg->workers; /* a replica takes as many jobs as it has workers */
  if (cfg->api.default_time_limit_s > cfg->api.max_time_limit_s)
    cfg->api.default_time_limit_s = cfg->api.max_time_limit_s;
  if (!cfg->tls_cert[0] != !cfg->tls_key[0]) {
    snprintf(err, errsize, "%s is given without %s: HTTPS needs both the certificate and its key",
             cfg->tls_cert[0] ? "--tls-cert" : "--tls-key",
             cfg->tls_cert[0] ? "--tls-key" : "--tls-cert");
    return NG_CONFIG_ERROR;
  }
  return NG_CONFIG_RUN;
}

const char *ng_server_config_usage(void) {
  static char text[8192];
  if (!text[0]) {
    size_t n = (size_t)snprintf(text, sizeof text,
                                "usage: nashgridd [options]\n"
                                "       nashgridd --healthcheck [--port N]\n"
                                "Serves the nashgrid API over HTTP. Each option can also be set "
                                "by its environment variable (the flag wins).\n");
    for (size_t i = 0; i < SPEC_COUNT && n < sizeof text; i++)
      n += (size_t)snprintf(text + n, sizeof text - n, "  %-22s %-30s %s\n", specs[i].flag,
                            specs[i].env, specs[i].help);
    if (n < sizeof text)
      snprintf(text + n, sizeof text - n,
               "  NASHGRID_TOKEN         the bearer token itself (environment only, so it "
               "stays out of ps; --token-file wins)\n"
               "  --healthcheck          GET /healthz on 127.0.0.1:PORT, exit 0 when it answers "
               "200; with --tls-cert it speaks TLS and does not verify the certificate "
               "(a liveness probe of the local process)\n"
               "  --help, --version\n");
  }
  return text;
}
