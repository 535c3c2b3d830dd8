/* config.h: nashgridd's settings from command-line flags and NASHGRID_* environment variables. */
#ifndef NG_SERVER_CONFIG_H
#define NG_SERVER_CONFIG_H

#include <stdbool.h>
#include <stddef.h>

#include "api/api.h"
#include "jobs.h"
#include "log.h"

/* Longest file path a setting may name, terminating NUL included. */
#define NG_CONFIG_PATH_MAX 1024

typedef struct ng_server_config {
  unsigned port;                 /* 0 picks a free port */
  char bind[64];                 /* IPv4 or IPv6 literal */
  unsigned workers;              /* solver threads */
  unsigned queue;                /* solves waiting for a worker before 503 */
  size_t max_body_bytes;         /* larger bodies, as sent or decompressed, answer 413 */
  unsigned connection_timeout_s; /* idle connections are closed after this */
  unsigned connection_limit;     /* simultaneous connections */
  double header_timeout_s;       /* a request's head must be in this long after its request line */
  unsigned min_body_rate;        /* bytes/s a body must average after header_timeout_s; 0: none */
  unsigned probe_reserve;        /* connections over the limit kept for /healthz and /readyz */
  double send_grace_s;           /* an answer is read at any rate for this long, then ... */
  unsigned min_send_rate;     /* ... at least this many bytes/s on average, else closed; 0: none */
  size_t answer_memory_bytes; /* answers held for their clients at once; over it 503 */
  double shutdown_grace_s;    /* how long SIGTERM waits for in-flight requests */
  ng_log_level log_level;
  ng_api_config api;                   /* matrix limit and time limits passed to every handler */
  bool healthcheck;                    /* --healthcheck: probe 127.0.0.1:port/healthz and exit */
  char token_file[NG_CONFIG_PATH_MAX]; /* bearer token file ("" none; wins over NASHGRID_TOKEN) */
  bool metrics_public;                 /* /metrics open even when a token is required */
  char tls_cert[NG_CONFIG_PATH_MAX];   /* PEM certificate (chain) file; "" serves plain HTTP */
  char tls_key[NG_CONFIG_PATH_MAX];    /* PEM private key file; given together with tls_cert */
  ng_jobs_config jobs;                 /* /v1/jobs: job time limit, retention and store bounds */
  unsigned cache_mb; /* bound of the network and damage-table cache in MiB; 0 disables it */
  /* --cors-origin: "*" (any origin, never with credentials) or a comma-separated allow-list of
   * origins ("https://ops.example.org,http://localhost:3000") echoed with credentials allowed. */
  char cors_origins[NG_CONFIG_PATH_MAX];
} ng_server_config;

/* Defaults: port 8080 on 0.0.0.0, 2 workers, queue 64, 8 MiB bodies, 30 s connection timeout,
 * 1024 connections (and 8 more for probes), a 10 s head deadline, bodies of at least 1024 bytes/s
 * after it, answers read at 1024 bytes/s after 10 s, 512 MiB of answers held, 30 s shutdown grace,
 * log level info, ng_api_config_init() limits, no token, no TLS, /metrics protected when a token is
 * set, ng_jobs_config_init() job limits, a cache of 256 MiB, CORS for any origin ("*"). */
void ng_server_config_init(ng_server_config *cfg);

/* What ng_server_config_parse asks its caller to do. */
typedef enum { NG_CONFIG_RUN, NG_CONFIG_HELP, NG_CONFIG_VERSION, NG_CONFIG_ERROR } ng_config_action;

/* Applies NASHGRID_* environment variables, then argv flags (flags win). On a bad value, an
 * unknown flag, or only one of --tls-cert and --tls-key, returns NG_CONFIG_ERROR with a one-line
 * reason in err (size errsize). Files named are not read here (see auth.h and tls.h). */
ng_config_action ng_server_config_parse(ng_server_config *cfg, int argc, char **argv, char *err,
                                        size_t errsize);

/* The --help text. */
const char *ng_server_config_usage(void);

#endif
