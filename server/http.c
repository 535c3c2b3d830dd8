/* http.c: routing, bearer-token checks, chunked and compressed bodies with a size
 * limit, CORS, request ids, and solves handed to the worker pool on suspended connections so the
 * polling thread never computes. */
#include "http.h"

#include <arpa/inet.h>
#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <jansson.h>
#include <microhttpd.h>

#include "api/csv.h"
#include "api/wire.h"
#include "base/clock.h"
#include "base/progress.h"
#include "batch.h"
#include "body.h"
#include "cors.h"
#include "disconnect.h"
#include "door.h"
#include "flow.h"
#include "framing.h"
#include "guard.h"
#include "head.h"
#include "jobs.h"
#include "linger.h"
#include "log.h"
#include "metrics.h"
#include "send.h"
#include "sse.h"
#include "static.h"
#include "tls.h"

#ifndef NG_VERSION
#define NG_VERSION "unknown"
#endif

/* The OpenAPI contract as JSON, generated at build time from openapi/openapi.yaml. */
extern const char ng_openapi_json[];
extern const size_t ng_openapi_json_len;

/* Routes, also the metrics labels: the endpoints of the wire table first (route i is
 * ng_wire_endpoints()[i], labelled by its path), then the one named example (labelled by the item
 * path of NG_WIRE_EXAMPLES) and the routes only the daemon serves. */
enum {
  R_EXAMPLE = NG_WIRE_COUNT,
  R_HEALTHZ,
  R_READYZ,
  R_METRICS,
  R_OPENAPI,
  R_VERSION,
  R_JOBS,       /* GET (list) and POST (submit) /v1/jobs: server/jobs.h */
  R_JOB,        /* GET and DELETE /v1/jobs/{id} */
  R_JOB_EVENTS, /* GET /v1/jobs/{id}/events: server/sse.h */
  R_BATCH,      /* POST /v1/batch: server/batch.h */
  R_STATIC,     /* GET /ui/... and /docs/...: server/static.h */
  R_UNMATCHED,
  R_COUNT
};
static const char *const daemon_labels[R_COUNT - R_HEALTHZ] = {
    "/healthz",  "/readyz",  "/metrics",      "/openapi.json",
    "/version",  "/v1/jobs", "/v1/jobs/{id}", "/v1/jobs/{id}/events",
    "/v1/batch", "static",   "unmatched"};
/* Filled by init_route_labels (the same values every time) before any request. */
static const char *route_labels[R_COUNT];
#define ALLOW_POST "POST, OPTIONS"
#define ALLOW_GET "GET, HEAD, OPTIONS"
#define RETRY_AFTER_S "1"
/* A body refused while it streams in (over the limit, or corrupt) is discarded until this many
 * times the limit has been received before the connection is dropped: enough to answer 413 or
 * 400 to an honest client, bounded for a hostile one. */
#define DISCARD_FACTOR 16
/* A connection answered before its body was read lingers this long at most, reading and
 * discarding at most LINGER_BYTES (linger.h), so that the answer reaches a client still sending;
 * at most LINGER_SOCKETS linger at once. */
#define LINGER_S 2.0
#define LINGER_BYTES ((size_t)16 << 20)
#define LINGER_SOCKETS 256
/* The head deadline of a connection in the probe reserve: probes send their head at once. */
#define NG_RESERVE_HEAD_S 2.0
/* libmicrohttpd's memory per connection (its default is 32 KiB): a head of NG_HEAD_MAX_BYTES
 * (the most the door passes on) fits with room for reading the body and the answer's head. */
#define NG_MHD_MEMORY_BYTES ((size_t)64 << 10)

struct ng_http {
  ng_server_config cfg;
  ng_auth auth;
  ng_tls_pem tls; /* empty when serving plain HTTP */
  ng_pool *pool;
  ng_linger *linger;
  ng_guard *guard;
  ng_door *door;           /* plain HTTP: the listener, judging each first head (door.h) */
  atomic_long connections; /* open (in the door or libmicrohttpd), for the probe reserve */
  ng_jobs *jobs;
  struct MHD_Daemon *daemon;
  unsigned port;
  atomic_bool stopping;
  atomic_long active; /* requests received and not yet completed */
  /* Requests whose solve is queued or running, so that shutdown can answer them 503 when they
   * outlive the grace period; a request cut off stays on the list (never freed: its worker may
   * still write into it while the process exits). */
  pthread_mutex_t solving_lock;
  struct request *solving;
  size_t solving_count;
  uint32_t id_prefix;
  atomic_uint id_counter;
};

typedef enum { ST_NEW, ST_READING, ST_SOLVING, ST_SOLVED, ST_REJECTED, ST_ANSWERED } req_state;

/* One request, from its first header callback to MHD's completion notice. */
typedef struct request {
  ng_http *http;
  struct MHD_Connection *conn;
  size_t route;
  const ng_wire_endpoint *endpoint;
  char id[65];
  char method[12];
  struct timespec start;
  double arrival_s; /* base/clock.h, when its head was in: every deadline counts from here */
  req_state state;
  ng_body body;     /* the body of a POST to an endpoint, decoded */
  size_t discarded; /* body bytes of a request that takes none */
  bool has_body;    /* the head announces a body (a nonzero Content-Length or a transfer coding) */
  bool close_after; /* answered before its body was read: close (the door lingers, door.h) */
  /* Filled by the worker. */
  int result_status;
  char *result;
  size_t result_len;
  ng_api_stream *stream; /* the answer as a stream (api/stream.h) instead of result */
  const char *result_type;
  int status; /* the status queued, for the log line and metrics; 0 if none */
  /* On http->solving while ST_SOLVING; under http->solving_lock. */
  struct request *prev, *next;
  bool cut_off;                 /* answered 503 at shutdown while its solve went on */
  char item[NG_JOB_ID_LEN + 1]; /* the {id} of a job route */
  ng_format format; /* JSON or, for the tabular endpoints asked with Accept: text/csv, CSV */
} request;

static double seconds_since(const struct timespec *t0) {
  struct timespec now;
  clock_gettime(CLOCK_MONOTONIC, &now);
  return (double)(now.tv_sec - t0->tv_sec) + (double)(now.tv_nsec - t0->tv_nsec) * 1e-9;
}

/* An X-Request-Id is taken as given when it is 1..64 characters of [A-Za-z0-9._-]: safe to echo
 * in a header and a log line. */
static bool request_id_safe(const char *s) {
  size_t n = 0;
  for (; s[n]; n++) {
    unsigned char c = (unsigned char)s[n];
    if (n >= 64 || !(isalnum(c) || c == '.' || c == '_' || c == '-'))
      return false;
  }
  return n > 0;
}

/* Copies at most size-1 bytes of src, replacing anything but printable ASCII with '?', so that
 * client-chosen text (a URL, a method) is always valid UTF-8 in JSON and safe in a log line. */
static void ascii_copy(char *dst, size_t size, const char *src) {
  size_t i = 0;
  for (; src[i] && i + 1 < size; i++) {
    unsigned char c = (unsigned char)src[i];
    dst[i] = c >= 0x20 && c < 0x7f && c != '"' && c != '\\' ? (char)c : '?';
  }
  dst[i] = '\0';
}

/* Fills route_labels: the paths of the wire table, the item path of the examples, then the
 * daemon's own routes. */
static void init_route_labels(void) {
  size_t count;
  const ng_wire_endpoint *table = ng_wire_endpoints(&count);
  for (size_t r = 0; r < NG_WIRE_COUNT; r++)
    route_labels[r] = table[r].path;
  route_labels[R_EXAMPLE] = table[NG_WIRE_EXAMPLES].item_path;
  for (size_t r = R_HEALTHZ; r < R_COUNT; r++)
    route_labels[r] = daemon_labels[r - R_HEALTHZ];
}

/* Whether route is an endpoint of the wire table that takes its request as a POST body. */
static bool route_is_post(size_t route) {
  size_t count;
  return route < NG_WIRE_COUNT && strcmp(ng_wire_endpoints(&count)[route].method, "POST") == 0;
}

/* R_JOB for "/v1/jobs/<segment>", R_JOB_EVENTS for "/v1/jobs/<segment>/events", else
 * R_UNMATCHED. */
static size_t job_route(const char *url) {
  static const char prefix[] = "/v1/jobs/";
  if (strncmp(url, prefix, sizeof prefix - 1) != 0 || !url[sizeof prefix - 1])
    return R_UNMATCHED;
  const char *seg = url + sizeof prefix - 1, *slash = strchr(seg, '/');
  if (!slash)
    return R_JOB;
  return slash > seg && strcmp(slash, "/events") == 0 ? R_JOB_EVENTS : R_UNMATCHED;
}

/* The route of a URL path: a wire endpoint by its path, the named example by its item path, the
 * daemon's own routes by theirs, else R_UNMATCHED. */
static size_t route_of(const char *url) {
  size_t count;
  const char *item;
  const ng_wire_endpoint *e = ng_wire_find_path(url, &item);
  if (e && !item)
    return (size_t)(e - ng_wire_endpoints(&count));
  if (e)
    return e - ng_wire_endpoints(&count) == NG_WIRE_EXAMPLES ? R_EXAMPLE : R_UNMATCHED;
  if (ng_static_route(url))
    return R_STATIC;
  for (size_t r = R_HEALTHZ; r < R_UNMATCHED; r++)
    if (r != R_JOB && r != R_JOB_EVENTS && strcmp(url, daemon_labels[r - R_HEALTHZ]) == 0)
      return r;
  return job_route(url);
}

/* What nashgridd keeps per connection (MHD_OPTION_NOTIFY_CONNECTION): its deadlines (guard.h).
 * libmicrohttpd's socket is its end of the door's socketpair (door.h): the door lingers on the
 * client's socket when the connection closes. */
typedef struct conn_ctx {
  ng_guard_conn *guard; /* NULL: unguarded */
} conn_ctx;

static conn_ctx *ctx_of(struct MHD_Connection *conn) {
  const union MHD_ConnectionInfo *ci =
      MHD_get_connection_info(conn, MHD_CONNECTION_INFO_SOCKET_CONTEXT);
  return ci ? ci->socket_context : NULL;
}

static void on_connection(void *cls, struct MHD_Connection *conn, void **socket_context,
                          enum MHD_ConnectionNotificationCode code) {
  ng_http *http = cls;
  if (code == MHD_CONNECTION_NOTIFY_STARTED) {
    long open = atomic_fetch_add(&http->connections, 1) + 1;
    conn_ctx *c = malloc(sizeof *c);
    if (c) {
      const union MHD_ConnectionInfo *fi =
          MHD_get_connection_info(conn, MHD_CONNECTION_INFO_CONNECTION_FD);
      c->guard =
          fi ? ng_guard_open(http->guard, fi->connect_fd, open > (long)http->cfg.connection_limit)
             : NULL;
    }
    *socket_context = c;
    return;
  }
  atomic_fetch_sub(&http->connections, 1);
  conn_ctx *c = *socket_context;
  if (!c)
    return;
  int fd = ng_guard_close(http->guard, c->guard);
  if (fd >= 0)
    close(fd);
  free(c);
  *socket_context = NULL;
}

/* Moves conn's guard (if any) to phase. */
static void guard_phase(ng_http *http, struct MHD_Connection *conn, ng_guard_phase phase,
                        size_t route) {
  conn_ctx *c = ctx_of(conn);
  if (c && c->guard)
    ng_guard_enter(http->guard, c->guard, phase, route);
}

static enum MHD_Result queue_response(request *req, int status, struct MHD_Response *r);

/* The CORS headers of an answer under --cors-origin: Allow-Origin ("*", or the request's Origin
 * when it is on the allow-list, then with Allow-Credentials and Vary: Origin) and the headers a
 * script may read. */
static void add_cors(request *req, struct MHD_Response *r) {
  const char *list = req->http->cfg.cors_origins;
  const char *origin = MHD_lookup_connection_value(req->conn, MHD_HEADER_KIND, "Origin");
  bool credentials;
  const char *allow = ng_cors_allow(list, origin, &credentials);
  if (allow)
    MHD_add_response_header(r, "Access-Control-Allow-Origin", allow);
  if (credentials)
    MHD_add_response_header(r, "Access-Control-Allow-Credentials", "true");
  if (strcmp(list, "*") != 0)
    MHD_add_response_header(r, "Vary", "Origin");
  MHD_add_response_header(r, "Access-Control-Expose-Headers", NG_CORS_EXPOSE);
}

static enum MHD_Result respond_problem(request *req, int status, const char *detail,
                                       const char *extra_name, const char *extra_value);

/* 503 for an answer that would take the memory answers hold past --answer-memory. */
static enum MHD_Result respond_answer_memory(request *req) {
  char detail[200];
  snprintf(detail, sizeof detail,
           "the answers being read by clients hold %zu bytes, near the server's bound of %zu "
           "(--answer-memory); retry later",
           ng_send_in_flight(), req->http->cfg.answer_memory_bytes);
  return respond_problem(req, 503, detail, MHD_HTTP_HEADER_RETRY_AFTER, RETRY_AFTER_S);
}

/* Queues buf (malloc'ed, taken over; NULL means out of memory and answers an empty 500) with the
 * headers every answer carries: X-Request-Id, CORS, Content-Type, and Connection: close while
 * shutting down. */
static enum MHD_Result respond(request *req, int status, const char *type, char *buf, size_t len,
                               const char *extra_name, const char *extra_value) {
  if (!buf) {
    status = MHD_HTTP_INTERNAL_SERVER_ERROR;
    len = 0;
    type = NULL;
  }
  bool counted = buf && len > NG_SEND_BUFFERED_MAX, over = false;
  conn_ctx *ctx = counted ? ctx_of(req->conn) : NULL;
  struct MHD_Response *r =
      counted ? ng_send_buffer(buf, len, req->http->guard, ctx ? ctx->guard : NULL, &over)
      : buf   ? MHD_create_response_from_buffer(len, buf, MHD_RESPMEM_MUST_FREE)
              : MHD_create_response_from_buffer(0, (void *)"", MHD_RESPMEM_PERSISTENT);
  if (over)
    return respond_answer_memory(req);
  if (!r) {
    if (!counted)
      free(buf);
    return MHD_NO;
  }
  if (type)
    MHD_add_response_header(r, MHD_HTTP_HEADER_CONTENT_TYPE, type);
  if (extra_name)
    MHD_add_response_header(r, extra_name, extra_value);
  enum MHD_Result ok = queue_response(req, status, r);
  if (ok == MHD_YES && counted)
    guard_phase(req->http, req->conn, NG_GUARD_SEND, req->route);
  return ok;
}

/* Queues the streamed answer of a solve (taken over), 200, sent chunked as it is written. */
static enum MHD_Result respond_stream(request *req, ng_api_stream *s, const char *type) {
  conn_ctx *ctx = ctx_of(req->conn);
  bool over = false;
  struct MHD_Response *r = ng_send_stream(s, req->http->guard, ctx ? ctx->guard : NULL, &over);
  if (over)
    return respond_answer_memory(req);
  if (!r)
    return MHD_NO;
  MHD_add_response_header(r, MHD_HTTP_HEADER_CONTENT_TYPE, type);
  enum MHD_Result ok = queue_response(req, 200, r);
  if (ok == MHD_YES)
    guard_phase(req->http, req->conn, NG_GUARD_SEND, req->route);
  return ok;
}

/* Adds the headers every answer carries (X-Request-Id, CORS, Connection: close while shutting
 * down), queues r and releases it. */
static enum MHD_Result queue_response(request *req, int status, struct MHD_Response *r) {
  MHD_add_response_header(r, "X-Request-Id", req->id);
  add_cors(req, r);
  if (req->route < NG_WIRE_COUNT && ng_csv_supported((ng_wire_id)req->route))
    MHD_add_response_header(r, "Vary", "Accept");
  if (req->close_after || atomic_load(&req->http->stopping))
    MHD_add_response_header(r, MHD_HTTP_HEADER_CONNECTION, "close");
  enum MHD_Result ok = MHD_queue_response(req->conn, (unsigned)status, r);
  MHD_destroy_response(r);
  if (ok == MHD_YES) {
    req->status = status;
    req->state = ST_ANSWERED;
  }
  return ok;
}

/* Serialises an api/ response through the shared wire format and queues it. */
static enum MHD_Result respond_api(request *req, ng_api_response *resp, const char *extra_name,
                                   const char *extra_value) {
  size_t len = 0;
  char *buf = ng_wire_dump(resp->body, &len);
  const char *type = ng_wire_content_type(resp);
  int status = resp->status ? resp->status : 500;
  ng_api_response_clear(resp);
  return respond(req, status, type, buf, len, extra_name, extra_value);
}

static enum MHD_Result respond_problem(request *req, int status, const char *detail,
                                       const char *extra_name, const char *extra_value) {
  ng_api_response resp;
  ng_wire_problem(status, detail, &resp);
  return respond_api(req, &resp, extra_name, extra_value);
}

static enum MHD_Result respond_json(request *req, int status, json_t *body) {
  ng_api_response resp = {status, false, body};
  return respond_api(req, &resp, NULL, NULL);
}

/* The worker side of a solve: runs the endpoint on the body and serialises the answer;
 * solve_done then wakes the suspended connection, whose next callback queues it. */
static void solve_job(void *arg) {
  request *req = arg;
  struct timespec t0;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  ng_api_response resp;
  /* A client that closes its connection stops the solve at its next deadline check. */
  const union MHD_ConnectionInfo *ci =
      MHD_get_connection_info(req->conn, MHD_CONNECTION_INFO_CONNECTION_FD);
  ng_disconnect_watch watch;
  ng_disconnect_watch_init(&watch, ci ? (int)ci->connect_fd : -1);
  ng_progress ctx = {0};
  ctx.poll = ng_disconnect_poll;
  ctx.user = &watch;
  ng_progress_bind(&ctx);
  ng_api_config api = req->http->cfg.api;
  api.arrival_s = req->arrival_s;
  /* /v1/simulate's answer (up to 1e6 numbers) is written from its series as it is sent. */
  ng_api_stream *stream = NULL;
  if (req->route == NG_WIRE_SIMULATE && req->format != NG_FORMAT_CSV)
    api.stream = &stream;
  ng_wire_handle(req->endpoint, req->body.data, req->body.len, &api, &resp);
  ng_progress_bind(NULL);
  if (watch.gone)
    ng_log_event(NG_LOG_INFO, "client_gone",
                 json_pack("{s:s, s:s, s:f}", "id", req->id, "route", route_labels[req->route],
                           "after_ms", seconds_since(&t0) * 1e3));
  req->result_status = resp.status ? resp.status : 500;
  req->result_type = ng_wire_content_type(&resp);
  if (stream)
    req->stream = stream;
  else if (req->format == NG_FORMAT_CSV && req->result_status == 200) {
    req->result_type = NG_CSV_CONTENT_TYPE;
    req->result = ng_csv_encode((ng_wire_id)req->route, resp.body, &req->result_len);
  } else {
    req->result = ng_wire_dump(resp.body, &req->result_len);
  }
  ng_api_response_clear(&resp);
  ng_metrics_solve_time(req->route, seconds_since(&t0));
}

static void solving_unlink(ng_http *http, request *req) {
  if (req->prev)
    req->prev->next = req->next;
  else
    http->solving = req->next;
  if (req->next)
    req->next->prev = req->prev;
  req->prev = req->next = NULL;
  http->solving_count--;
}

/* Runs once the pool no longer counts the solve against its capacity: the answer goes out
 * (unless shutdown has already answered it 503). */
static void solve_done(void *arg) {
  request *req = arg;
  ng_http *http = req->http;
  pthread_mutex_lock(&http->solving_lock);
  bool cut_off = req->cut_off;
  if (!cut_off)
    solving_unlink(http, req);
  pthread_mutex_unlock(&http->solving_lock);
  if (cut_off)
    return;
  ng_metrics_in_flight_add(-1);
  req->state = ST_SOLVED;
  MHD_resume_connection(req->conn);
}

/* Accepts JSON and the defaults of curl -d and fetch(string); refuses bodies that are clearly
 * something else (forms with files, XML, binary). */
static bool content_type_ok(const char *ct) {
  if (!ct)
    return true;
  static const char *const ok[] = {"application/json", "text/plain",
                                   "application/x-www-form-urlencoded"};
  for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++) {
    size_t n = strlen(ok[i]);
    if (strncasecmp(ct, ok[i], n) == 0 && (ct[n] == '\0' || ct[n] == ';' || ct[n] == ' '))
      return true;
  }
  /* type/subtype+json (RFC 6839), both parts non-empty: not "+json" or "application/+json". */
  const char *semi = strchr(ct, ';');
  size_t n = semi ? (size_t)(semi - ct) : strlen(ct);
  const char *slash = memchr(ct, '/', n);
  return slash && slash > ct && n >= 5 && (size_t)(slash - ct) + 6 < n &&
         strncasecmp(ct + n - 5, "+json", 5) == 0;
}

/* Answers a GET of the dashboard or docs: the embedded file with its ETag (304 when the client
 * has it), revalidated on every use, under a Content-Security-Policy; 404 for a file that is not
 * there, saying why when the build had no bundle at all. */
static enum MHD_Result respond_static(request *req, const char *url) {
  const ng_static_asset *a = ng_static_find(url);
  if (!a && ng_static_missing[0]) {
    char detail[200];
    snprintf(detail, sizeof detail, "the dashboard is not in this build: %s", ng_static_missing);
    return respond_problem(req, 404, detail, NULL, NULL);
  }
  if (!a) {
    char shown[121], detail[160];
    ascii_copy(shown, sizeof shown, url);
    snprintf(detail, sizeof detail, "no file %s; the dashboard is at /ui", shown);
    return respond_problem(req, 404, detail, NULL, NULL);
  }
  const char *inm =
      MHD_lookup_connection_value(req->conn, MHD_HEADER_KIND, MHD_HTTP_HEADER_IF_NONE_MATCH);
  bool fresh = ng_static_not_modified(inm, a->etag);
  struct MHD_Response *r =
      MHD_create_response_from_buffer(fresh ? 0 : a->len, (void *)a->data, MHD_RESPMEM_PERSISTENT);
  if (!r)
    return MHD_NO;
  MHD_add_response_header(r, MHD_HTTP_HEADER_CONTENT_TYPE, a->type);
  MHD_add_response_header(r, MHD_HTTP_HEADER_ETAG, a->etag);
  MHD_add_response_header(r, MHD_HTTP_HEADER_CACHE_CONTROL, "no-cache");
  MHD_add_response_header(r, "Content-Security-Policy", NG_STATIC_CSP);
  MHD_add_response_header(r, "X-Content-Type-Options", "nosniff");
  return queue_response(req, fresh ? MHD_HTTP_NOT_MODIFIED : MHD_HTTP_OK, r);
}

/* Answers a GET route at once: these are cheap and must stay answered while solves run. */
static enum MHD_Result answer_get(request *req, const char *url) {
  ng_http *http = req->http;
  switch (req->route) {
  case R_HEALTHZ:
    return respond_json(req, 200, json_pack("{s:s}", "status", "ok"));
  case R_READYZ:
    if (atomic_load(&http->stopping)) {
      ng_api_response resp = {503, false, json_pack("{s:s}", "status", "draining")};
      return respond_api(req, &resp, MHD_HTTP_HEADER_RETRY_AFTER, RETRY_AFTER_S);
    }
    if (!ng_jobs_ready(http->jobs)) { /* a shared job store (--job-store) that cannot be reached */
      ng_api_response resp = {503, false, json_pack("{s:s}", "status", "job_store_unreachable")};
      return respond_api(req, &resp, MHD_HTTP_HEADER_RETRY_AFTER, RETRY_AFTER_S);
    }
    return respond_json(req, 200, json_pack("{s:s}", "status", "ready"));
  case R_METRICS: {
    size_t len = 0;
    char *text = ng_metrics_render(&len);
    if (text && !ng_jobs_metrics(http->jobs, &text, &len)) {
      free(text);
      text = NULL;
    }
    if (text)
      ng_send_metrics(&text, &len);
    return respond(req, 200, "text/plain; version=0.0.4; charset=utf-8", text, len, NULL, NULL);
  }
  case R_OPENAPI: {
    char *copy = malloc(ng_openapi_json_len + 1);
    if (copy)
      memcpy(copy, ng_openapi_json, ng_openapi_json_len + 1);
    return respond(req, 200, "application/json", copy, ng_openapi_json_len, NULL, NULL);
  }
  case R_VERSION:
    return respond_json(req, 200,
                        json_pack("{s:s, s:s, s:s, s:s}", "name", "nashgrid", "version", NG_VERSION,
                                  "libmicrohttpd", MHD_get_version(), "jansson", JANSSON_VERSION));
  case NG_WIRE_EXAMPLES:
  case R_EXAMPLE: {
    ng_api_response resp;
    const char *name;
    ng_wire_find_path(url, &name);
    ng_wire_examples(name, &resp);
    return respond_api(req, &resp, NULL, NULL);
  }
  case R_STATIC:
    return respond_static(req, url);
  default:
    return respond_problem(req, 500, "unroutable GET", NULL, NULL);
  }
}

/* POST /v1/jobs, on the polling thread: the request is decoded and validated here (no work is
 * done), so that a submission never waits for a worker. */
static enum MHD_Result answer_submit(request *req) {
  ng_api_response resp;
  char location[64];
  bool retry = false;
  ng_jobs_submit(req->http->jobs, req->body.data, req->body.len, &resp, location, sizeof location,
                 &retry);
  if (retry)
    return respond_api(req, &resp, MHD_HTTP_HEADER_RETRY_AFTER, RETRY_AFTER_S);
  return respond_api(req, &resp, location[0] ? MHD_HTTP_HEADER_LOCATION : NULL, location);
}

/* POST /v1/batch once its body is in: lanes on the pool (?concurrency=N, 1 to the number of
 * workers, which is the default) and the NDJSON stream of their answers. */
static enum MHD_Result answer_batch(request *req) {
  ng_http *http = req->http;
  unsigned concurrency = http->cfg.workers;
  const char *c = MHD_lookup_connection_value(req->conn, MHD_GET_ARGUMENT_KIND, "concurrency");
  if (c) {
    char *end;
    long v = strtol(c, &end, 10);
    if (!*c || *end || v < 1 || v > (long)http->cfg.workers) {
      char detail[120];
      snprintf(detail, sizeof detail, "concurrency must be an integer in [1, %u] (the workers)",
               http->cfg.workers);
      return respond_problem(req, 400, detail, NULL, NULL);
    }
    concurrency = (unsigned)v;
  }
  unsigned lanes = 0;
  /* a client reading at the minimum rate drains the unread bound within this */
  double wait_max_s =
      http->cfg.send_grace_s +
      (http->cfg.min_send_rate ? (double)NG_BATCH_UNREAD_MAX / http->cfg.min_send_rate : 86400.0);
  struct MHD_Response *r =
      ng_batch_start(req->body.data, req->body.len, concurrency, &http->cfg.api, wait_max_s,
                     http->pool, req->conn, &lanes);
  if (!r)
    return respond_problem(req, 503,
                           "every solver worker is busy and the queue is full; retry later",
                           MHD_HTTP_HEADER_RETRY_AFTER, RETRY_AFTER_S);
  MHD_add_response_header(r, MHD_HTTP_HEADER_CONTENT_TYPE, "application/x-ndjson");
  return queue_response(req, MHD_HTTP_OK, r);
}

/* Answers a CORS preflight (OPTIONS) of a route whose methods are allowed: 204 with the CORS
 * headers of --cors-origin, the methods and request headers a browser may use, and Allow. */
static enum MHD_Result answer_preflight(request *req, const char *allowed) {
  struct MHD_Response *r = MHD_create_response_from_buffer(0, (void *)"", MHD_RESPMEM_PERSISTENT);
  if (!r)
    return MHD_NO;
  MHD_add_response_header(r, "Access-Control-Allow-Methods", allowed);
  MHD_add_response_header(r, "Access-Control-Allow-Headers",
                          "Content-Type, Content-Encoding, Authorization, X-Request-Id, Accept");
  MHD_add_response_header(r, "Access-Control-Max-Age", "600");
  MHD_add_response_header(r, MHD_HTTP_HEADER_ALLOW, allowed);
  return queue_response(req, MHD_HTTP_NO_CONTENT, r);
}

/* Answers the job routes but POST /v1/jobs (which reads a body like an endpoint): the list,
 * one job, its cancellation, its event stream, their preflights and 405s. */
static enum MHD_Result answer_jobs(request *req, const char *url, const char *method) {
  ng_http *http = req->http;
  static const char *const allow[] = {"GET, HEAD, POST, OPTIONS", "GET, HEAD, DELETE, OPTIONS",
                                      "GET, OPTIONS", "POST, OPTIONS"};
  const char *allowed = allow[req->route - R_JOBS];
  bool get = strcmp(method, MHD_HTTP_METHOD_GET) == 0 || strcmp(method, MHD_HTTP_METHOD_HEAD) == 0;
  if (req->route == R_JOB || req->route == R_JOB_EVENTS) {
    const char *seg = url + strlen("/v1/jobs/"), *slash = strchr(seg, '/');
    size_t n = slash ? (size_t)(slash - seg) : strlen(seg);
    snprintf(req->item, sizeof req->item, "%.*s", n <= NG_JOB_ID_LEN ? (int)n : 0, seg);
  }
  if (strcmp(method, MHD_HTTP_METHOD_OPTIONS) == 0)
    return answer_preflight(req, allowed);
  ng_api_response resp;
  if (req->route == R_JOBS && get) {
    ng_jobs_list(http->jobs, MHD_lookup_connection_value(req->conn, MHD_GET_ARGUMENT_KIND, "limit"),
                 &resp);
    return respond_api(req, &resp, NULL, NULL);
  }
  if (req->route == R_JOB && get) {
    ng_jobs_get(http->jobs, req->item, &resp);
    return respond_api(req, &resp, NULL, NULL);
  }
  if (req->route == R_JOB && strcmp(method, MHD_HTTP_METHOD_DELETE) == 0) {
    ng_jobs_cancel(http->jobs, req->item, &resp);
    return respond_api(req, &resp, NULL, NULL);
  }
  if (req->route == R_JOB_EVENTS && get) {
    ng_job *job = ng_jobs_find(http->jobs, req->item);
    if (!job) {
      ng_jobs_get(http->jobs, req->item, &resp); /* the same 404 */
      return respond_api(req, &resp, NULL, NULL);
    }
    struct MHD_Response *r = ng_sse_response(http->jobs, job, req->conn);
    if (!r)
      return MHD_NO;
    MHD_add_response_header(r, MHD_HTTP_HEADER_CONTENT_TYPE, "text/event-stream");
    MHD_add_response_header(r, MHD_HTTP_HEADER_CACHE_CONTROL, "no-cache");
    return queue_response(req, MHD_HTTP_OK, r);
  }
  char detail[160];
  snprintf(detail, sizeof detail, "%s does not accept %s; use %s", route_labels[req->route],
           req->method, allowed);
  return respond_problem(req, 405, detail, MHD_HTTP_HEADER_ALLOW, allowed);
}

/* Answers a request that carries no body to solve, once it has been received completely (so the
 * connection stays alive): 404, CORS preflight, 405 and the GET routes. */
static enum MHD_Result answer_now(request *req, const char *url, const char *method) {
  if (req->route >= R_JOBS && req->route <= R_BATCH)
    return answer_jobs(req, url, method);
  bool is_post = route_is_post(req->route);
  bool is_options = strcmp(method, MHD_HTTP_METHOD_OPTIONS) == 0;
  if (req->route == R_UNMATCHED) {
    char shown[121], detail[160];
    ascii_copy(shown, sizeof shown, url);
    snprintf(detail, sizeof detail, "no route %s; see /openapi.json", shown);
    return respond_problem(req, 404, detail, NULL, NULL);
  }
  const char *allow = is_post ? ALLOW_POST : ALLOW_GET;
  if (is_options)
    return answer_preflight(req, allow);
  bool method_ok = is_post ? strcmp(method, MHD_HTTP_METHOD_POST) == 0
                           : (strcmp(method, MHD_HTTP_METHOD_GET) == 0 ||
                              strcmp(method, MHD_HTTP_METHOD_HEAD) == 0);
  if (!method_ok) {
    char detail[160];
    snprintf(detail, sizeof detail, "%s does not accept %s; use %s", route_labels[req->route],
             req->method, is_post ? "POST" : "GET");
    return respond_problem(req, 405, detail, MHD_HTTP_HEADER_ALLOW, allow);
  }
  if (!is_post)
    return answer_get(req, url);
  return respond_problem(req, 500, "unroutable POST", NULL, NULL);
}

/* Whether a request must carry the bearer token: when one is configured, every request except
 * the probes (/healthz, /readyz), the dashboard's and docs' files (/ui, /docs), CORS preflights
 * (browsers send them without credentials) and, with --metrics-public, /metrics. Unknown routes
 * need it too, so that they reveal nothing. */
static bool needs_token(const ng_http *http, size_t route, const char *method) {
  if (!ng_auth_enabled(&http->auth) || strcmp(method, MHD_HTTP_METHOD_OPTIONS) == 0)
    return false;
  /* The dashboard's files hold no data (a browser cannot send the token to load them); the API
   * calls they make carry it. */
  if (route == R_HEALTHZ || route == R_READYZ || route == R_STATIC)
    return false;
  return !(route == R_METRICS && http->cfg.metrics_public);
}

/* 401 with the RFC 6750 challenge: error="invalid_token" when a wrong token was given. */
static enum MHD_Result respond_unauthorized(request *req, ng_auth_result why) {
  bool wrong = why == NG_AUTH_INVALID;
  return respond_problem(req, 401,
                         wrong ? "the bearer token is not the one this server accepts"
                               : "this server requires 'Authorization: Bearer <token>'",
                         MHD_HTTP_HEADER_WWW_AUTHENTICATE,
                         wrong ? "Bearer realm=\"nashgrid\", error=\"invalid_token\""
                               : "Bearer realm=\"nashgrid\"");
}

/* Gathers the framing fields of a request (MHD_KeyValueIterator). */
static enum MHD_Result add_framing(void *cls, enum MHD_ValueKind kind, const char *key,
                                   const char *value) {
  (void)kind;
  ng_framing_add(cls, key, value);
  return MHD_YES;
}

/* Gathers every Content-Encoding field of a request (MHD_KeyValueIterator). */
static enum MHD_Result add_coding(void *cls, enum MHD_ValueKind kind, const char *key,
                                  const char *value) {
  if (key && value && strcasecmp(key, MHD_HTTP_HEADER_CONTENT_ENCODING) == 0)
    ng_body_coding_add(cls, value);
  return MHD_YES;
}

/* First callback of a request: headers only. Checks the token first (401 before any body is
 * read), then for a POST to an endpoint, refuses a non-JSON Content-Type, a content coding other
 * than gzip, deflate or identity (415 with Accept-Encoding) or a declared Content-Length over the
 * limit before reading any of the body, and prepares to read it; every other request is answered
 * by answer_now once received. */
static enum MHD_Result begin(request *req, const char *url, const char *method,
                             const char *version) {
  ng_http *http = req->http;
  req->route = route_of(url);
  bool is_post = route_is_post(req->route) || req->route == R_JOBS || req->route == R_BATCH;
  ng_framing framing;
  ng_framing_init(&framing);
  MHD_get_connection_values(req->conn, MHD_HEADER_KIND, add_framing, &framing);
  const char *cl =
      MHD_lookup_connection_value(req->conn, MHD_HEADER_KIND, MHD_HTTP_HEADER_CONTENT_LENGTH);
  req->has_body = framing.transfer_encodings || (cl && strcmp(cl, "0") != 0);
  /* Whatever is answered here is answered before the body: the connection closes after it. */
  req->close_after = req->has_body;
  /* The door (door.h) has judged the head and its framing; Host is judged here. */
  char why[200];
  int bad = ng_framing_check(&framing, strcmp(version, MHD_HTTP_VERSION_1_0) != 0, why, sizeof why);
  if (bad) {
    req->close_after = true;
    return respond_problem(req, bad, why, NULL, NULL);
  }
  conn_ctx *ctx = ctx_of(req->conn);
  if (ctx && ctx->guard && ctx->guard->reserve && req->route != R_HEALTHZ &&
      req->route != R_READYZ) {
    req->close_after = true;
    return respond_problem(req, 503,
                           "every connection is in use; the few kept over --max-connections "
                           "serve /healthz and /readyz only",
                           MHD_HTTP_HEADER_RETRY_AFTER, RETRY_AFTER_S);
  }
  if (needs_token(http, req->route, method)) {
    const char *given =
        MHD_lookup_connection_value(req->conn, MHD_HEADER_KIND, MHD_HTTP_HEADER_AUTHORIZATION);
    ng_auth_result a = ng_auth_check(&http->auth, given);
    if (a != NG_AUTH_OK)
      return respond_unauthorized(req, a);
  }
  if (cl) {
    char *end;
    unsigned long long n = strtoull(cl, &end, 10);
    if (*cl && !*end && n > http->cfg.max_body_bytes) {
      char detail[160];
      snprintf(detail, sizeof detail, "the body has %llu bytes; this server accepts at most %zu", n,
               http->cfg.max_body_bytes);
      return respond_problem(req, 413, detail, NULL, NULL);
    }
  }
  if (!is_post || strcmp(method, MHD_HTTP_METHOD_POST) != 0) {
    req->state = ST_NEW;
    req->close_after = false;
    return MHD_YES;
  }
  size_t count;
  req->endpoint = req->route < NG_WIRE_COUNT ? &ng_wire_endpoints(&count)[req->route] : NULL;
  const char *ct =
      MHD_lookup_connection_value(req->conn, MHD_HEADER_KIND, MHD_HTTP_HEADER_CONTENT_TYPE);
  bool ndjson = req->route == R_BATCH && ct && strncasecmp(ct, "application/x-ndjson", 20) == 0;
  if (!content_type_ok(ct) && !ndjson) {
    char shown[101], detail[200];
    ascii_copy(shown, sizeof shown, ct);
    snprintf(detail, sizeof detail,
             "the body must be JSON (Content-Type: application/json), not %s", shown);
    return respond_problem(req, 415, detail, NULL, NULL);
  }
  const char *accept =
      MHD_lookup_connection_value(req->conn, MHD_HEADER_KIND, MHD_HTTP_HEADER_ACCEPT);
  req->format = ng_accept_pick(accept, ng_csv_supported((ng_wire_id)req->route));
  if (req->format == NG_FORMAT_NONE) {
    char shown[101], detail[220];
    ascii_copy(shown, sizeof shown, accept);
    snprintf(detail, sizeof detail, "%s answers %s, not %s", route_labels[req->route],
             ng_csv_supported((ng_wire_id)req->route) ? "application/json or text/csv"
                                                      : "application/json",
             shown);
    return respond_problem(req, 406, detail, NULL, NULL);
  }
  ng_body_coding coding;
  ng_body_coding_init(&coding);
  MHD_get_connection_values(req->conn, MHD_HEADER_KIND, add_coding, &coding);
  if (ng_body_coding_result(&coding) == NG_CODING_UNSUPPORTED) {
    char detail[160];
    ng_body_coding_detail(&coding, detail, sizeof detail);
    return respond_problem(req, 415, detail, MHD_HTTP_HEADER_ACCEPT_ENCODING,
                           NG_BODY_ACCEPT_ENCODING);
  }
  if (!ng_body_init(&req->body, ng_body_coding_result(&coding), http->cfg.max_body_bytes))
    return MHD_NO;
  req->state = ST_READING;
  req->close_after = false;
  return MHD_YES;
}

/* Percent-decodes a URL path or argument in place (MHD_OPTION_UNESCAPE_CALLBACK), as
 * libmicrohttpd does, but leaves "%00" as it is: a decoded NUL would end the string early, and
 * /v1/examples/city%00.json would name the city. Returns the new length. */
static size_t unescape(void *cls, struct MHD_Connection *conn, char *s) {
  (void)cls;
  (void)conn;
  size_t w = 0;
  for (size_t r = 0; s[r];) {
    int hi = s[r] == '%' && s[r + 1] ? ng_flow_hex((unsigned char)s[r + 1]) : -1;
    int lo = hi >= 0 && s[r + 2] ? ng_flow_hex((unsigned char)s[r + 2]) : -1;
    if (lo >= 0 && (hi | lo) != 0) {
      s[w++] = (char)(hi * 16 + lo);
      r += 3;
    } else {
      s[w++] = s[r++];
    }
  }
  s[w] = '\0';
  return w;
}

/* The path of a request target: an absolute-form target (RFC 9112 §3.2.2,
 * "http://host:port/healthz") is served by its path ("/" when it has none). */
static const char *origin_form(const char *url) {
  size_t scheme = strncasecmp(url, "http://", 7) == 0    ? 7
                  : strncasecmp(url, "https://", 8) == 0 ? 8
                                                         : 0;
  if (!scheme)
    return url;
  const char *path = strchr(url + scheme, '/');
  return path ? path : "/";
}

/* Takes one chunk of body. Returns false when the connection should be dropped: out of memory,
 * or a refused body that goes on far past the limit. */
static bool append_body(request *req, const char *data, size_t n) {
  ng_body_status st = ng_body_append(&req->body, data, n);
  if (st == NG_BODY_NO_MEMORY)
    return false;
  return st == NG_BODY_OK || req->body.received / DISCARD_FACTOR <= req->http->cfg.max_body_bytes;
}

static enum MHD_Result on_request(void *cls, struct MHD_Connection *conn, const char *url,
                                  const char *method, const char *version, const char *upload_data,
                                  size_t *upload_data_size, void **con_cls) {
  ng_http *http = cls;
  request *req = *con_cls;
  url = origin_form(url);
  if (!req) {
    req = calloc(1, sizeof *req);
    if (!req)
      return MHD_NO;
    req->http = http;
    req->conn = conn;
    clock_gettime(CLOCK_MONOTONIC, &req->start);
    req->arrival_s = ng_clock_s();
    ascii_copy(req->method, sizeof req->method, method);
    const char *given = MHD_lookup_connection_value(conn, MHD_HEADER_KIND, "X-Request-Id");
    if (given && request_id_safe(given))
      snprintf(req->id, sizeof req->id, "%s", given);
    else
      snprintf(req->id, sizeof req->id, "%08x%08x", http->id_prefix,
               atomic_fetch_add(&http->id_counter, 1u));
    *con_cls = req;
    atomic_fetch_add(&http->active, 1);
    conn_ctx *ctx = ctx_of(conn);
    if (ctx && ctx->guard && ng_guard_expired(http->guard, ctx->guard))
      return MHD_NO; /* the guard answered 408 as the head completed */
    enum MHD_Result ok = begin(req, url, method, version);
    bool body_next = req->state == ST_READING || (req->state == ST_NEW && req->has_body);
    guard_phase(http, conn, body_next ? NG_GUARD_BODY : NG_GUARD_BUSY, req->route);
    return ok;
  }
  switch (req->state) {
  case ST_READING:
    if (*upload_data_size) {
      conn_ctx *ctx = ctx_of(conn);
      if (ctx && ctx->guard) {
        if (ng_guard_expired(http->guard, ctx->guard))
          return MHD_NO; /* too slow: answered 408 by the guard */
        ng_guard_body(http->guard, ctx->guard, *upload_data_size);
      }
      bool ok = append_body(req, upload_data, *upload_data_size);
      *upload_data_size = 0;
      return ok ? MHD_YES : MHD_NO;
    }
    guard_phase(http, conn, NG_GUARD_BUSY, req->route);
    switch (ng_body_finish(&req->body)) {
    case NG_BODY_OK:
      break;
    case NG_BODY_TOO_LARGE:
      return respond_problem(req, 413, req->body.detail, NULL, NULL);
    case NG_BODY_CORRUPT:
      return respond_problem(req, 400, req->body.detail, NULL, NULL);
    case NG_BODY_NO_MEMORY:
    default:
      return MHD_NO;
    }
    if (req->route == R_JOBS)
      return answer_submit(req);
    if (req->route == R_BATCH)
      return answer_batch(req);
    /* Suspend before handing over, so the worker's resume always finds a suspended
     * connection. */
    req->state = ST_SOLVING;
    MHD_suspend_connection(conn);
    ng_metrics_in_flight_add(1);
    pthread_mutex_lock(&http->solving_lock);
    req->next = http->solving;
    if (req->next)
      req->next->prev = req;
    http->solving = req;
    http->solving_count++;
    pthread_mutex_unlock(&http->solving_lock);
    if (!ng_pool_submit(http->pool, solve_job, solve_done, req)) {
      pthread_mutex_lock(&http->solving_lock);
      solving_unlink(http, req);
      pthread_mutex_unlock(&http->solving_lock);
      ng_metrics_in_flight_add(-1);
      req->state = ST_REJECTED;
      MHD_resume_connection(conn);
    }
    return MHD_YES;
  case ST_SOLVED: {
    if (req->stream) {
      ng_api_stream *st = req->stream;
      req->stream = NULL;
      return respond_stream(req, st, req->result_type);
    }
    char *buf = req->result;
    req->result = NULL;
    return respond(req, req->result_status, req->result_type, buf, req->result_len, NULL, NULL);
  }
  case ST_REJECTED:
    return respond_problem(req, 503,
                           "every solver worker is busy and the queue is full; retry later",
                           MHD_HTTP_HEADER_RETRY_AFTER, RETRY_AFTER_S);
  case ST_NEW:
    if (*upload_data_size) {
      /* A body nobody asked for (GET with a body, an unknown route): discarded, and answered
       * once it ends (libmicrohttpd queues no answer in the middle of a body); one going on far
       * past the limit drops the connection, as a refused POST body does. */
      conn_ctx *ctx = ctx_of(conn);
      if (ctx && ctx->guard) {
        if (ng_guard_expired(http->guard, ctx->guard))
          return MHD_NO;
        ng_guard_body(http->guard, ctx->guard, *upload_data_size);
      }
      req->discarded += *upload_data_size;
      *upload_data_size = 0;
      return req->discarded / DISCARD_FACTOR <= http->cfg.max_body_bytes ? MHD_YES : MHD_NO;
    }
    guard_phase(http, conn, NG_GUARD_BUSY, req->route);
    if (req->discarded > http->cfg.max_body_bytes) {
      char detail[160];
      snprintf(detail, sizeof detail, "the body has %zu bytes; this server accepts at most %zu",
               req->discarded, http->cfg.max_body_bytes);
      return respond_problem(req, 413, detail, NULL, NULL);
    }
    return answer_now(req, url, method);
  case ST_SOLVING: /* resumed while solving: only by ng_http_cut_off */
    if (req->cut_off) {
      req->close_after = true;
      return respond_problem(req, 503,
                             "the server is shutting down and this solve outlived its grace "
                             "period; retry on another instance",
                             MHD_HTTP_HEADER_RETRY_AFTER, RETRY_AFTER_S);
    }
    *upload_data_size = 0;
    return MHD_YES;
  case ST_ANSWERED:
  default:
    *upload_data_size = 0;
    return MHD_YES;
  }
}

/* MHD's completion notice: one log line and one count per request, then its memory goes. */
static void on_completed(void *cls, struct MHD_Connection *conn, void **con_cls,
                         enum MHD_RequestTerminationCode toe) {
  ng_http *http = cls;
  request *req = *con_cls;
  if (!req)
    return;
  double ms = seconds_since(&req->start) * 1e3;
  conn_ctx *ctx = ctx_of(conn);
  if (ctx && ctx->guard) {
    if (!req->status && ng_guard_expired(http->guard, ctx->guard))
      req->status = 408; /* written by the guard: its body came too slowly */
    ng_guard_enter(http->guard, ctx->guard, NG_GUARD_IDLE, R_UNMATCHED);
  }
  if (req->status)
    ng_metrics_request(req->route, req->status);
  ng_log_request(req->id, req->method, route_labels[req->route], req->status, ms);
  if (toe != MHD_REQUEST_TERMINATED_COMPLETED_OK && ng_log_enabled(NG_LOG_DEBUG))
    ng_log_event(NG_LOG_DEBUG, "request_aborted",
                 json_pack("{s:s, s:i}", "id", req->id, "reason", (int)toe));
  *con_cls = NULL;
  if (!req->cut_off) {
    ng_body_free(&req->body);
    free(req->result);
    ng_api_stream_free(req->stream);
    free(req);
  }
  atomic_fetch_sub(&http->active, 1);
}

/* libmicrohttpd's own messages: the format is the library's. */
#if defined(__GNUC__)
__attribute__((format(printf, 2, 0)))
#endif
static void
on_mhd_log(void *cls, const char *fmt, va_list ap) {
  /* libmicrohttpd's socket is its end of the door's socketpair (AF_UNIX), where the TCP options
   * it tries before and after each answer (0.9.75 cannot be told the socket is not TCP) fail:
   * their messages say nothing about the connection, whose TCP socket the door holds. */
  static const char *const socket_option_noise[] = {"Setting %s option to %s state failed",
                                                    "Failed to push the data from buffers",
                                                    "Zero-send failed"};
  for (size_t i = 0; i < sizeof socket_option_noise / sizeof *socket_option_noise; i++)
    if (strncmp(fmt, socket_option_noise[i], strlen(socket_option_noise[i])) == 0)
      return;
  char msg[512];
  vsnprintf(msg, sizeof msg, fmt, ap);
  size_t n = strlen(msg);
  while (n && (msg[n - 1] == '\n' || msg[n - 1] == '\r'))
    msg[--n] = '\0';
  ng_log_event(NG_LOG_WARN, "libmicrohttpd", json_pack("{s:s}", "message", msg));
  /* A request the library refuses itself never reaches the access handler, and 0.9.75 has no
   * hook to answer it instead. The door (door.h) refuses every such head and body first, so this
   * should not happen; should it, the answer is only known from this message, and it is logged
   * and counted here. */
  const char *code = strstr(msg, "HTTP response code is ");
  if (code) {
    ng_http *http = cls;
    unsigned long status = strtoul(code + strlen("HTTP response code is "), NULL, 10);
    if (status >= 400 && status <= 599) {
      char id[20];
      snprintf(id, sizeof id, "%08x%08x", http->id_prefix, atomic_fetch_add(&http->id_counter, 1u));
      ng_metrics_request(R_UNMATCHED, (int)status);
      ng_log_request(id, "-", route_labels[R_UNMATCHED], (int)status, 0.0);
    }
  }
}

/* MHD_OPTION_URI_LOG_CALLBACK: the request line is in, so its head is now on the clock. */
static void *on_uri(void *cls, const char *uri, struct MHD_Connection *conn) {
  guard_phase(cls, conn, NG_GUARD_HEAD, route_of(origin_form(uri)));
  return NULL;
}

/* Writes a whole problem answer of status, with Connection: close, into buf (cap bytes): for
 * answers libmicrohttpd cannot give (the connection is not, or no longer, its to write on).
 * Returns its length, 0 when it does not fit or memory runs out. */
static size_t format_problem(char *buf, size_t cap, int status, const char *id,
                             const char *detail) {
  ng_api_response resp;
  ng_wire_problem(status, detail, &resp);
  size_t len = 0;
  char *body = ng_wire_dump(resp.body, &len);
  ng_api_response_clear(&resp);
  if (!body)
    return 0;
  int n = snprintf(buf, cap,
                   "HTTP/1.1 %d %s\r\nConnection: close\r\nX-Request-Id: %s\r\n"
                   "Content-Type: application/problem+json\r\nContent-Length: %zu\r\n\r\n",
                   status, MHD_get_reason_phrase_for((unsigned)status), id, len);
  size_t total = n > 0 && (size_t)n < cap && len <= cap - (size_t)n ? (size_t)n + len : 0;
  if (total)
    memcpy(buf + n, body, len);
  free(body);
  return total;
}

/* Writes a problem answer straight to libmicrohttpd's socket fd (non-blocking; it fits in the
 * socket buffer), whence the door relays it: for an answer while libmicrohttpd reads a request,
 * when it writes nothing itself. */
static void send_problem(int fd, int status, const char *id, const char *detail) {
  char buf[2048];
  size_t n = format_problem(buf, sizeof buf, status, id, detail);
  if (n)
    (void)!send(fd, buf, n, MSG_NOSIGNAL);
}

/* The guard's answer to a body that came too slowly: a 408 problem written straight to the
 * socket (libmicrohttpd writes nothing while it reads a request), logged and counted. */
static void on_expired(void *cls, const ng_guard_conn *c, ng_guard_phase phase, double waited_s) {
  ng_http *http = cls;
  char id[20];
  snprintf(id, sizeof id, "%08x%08x", http->id_prefix, atomic_fetch_add(&http->id_counter, 1u));
  if (phase == NG_GUARD_SEND) {
    /* In the middle of an answer nothing more can be said: the connection closes (its request
     * is logged at its completion as aborted) and is counted. */
    ng_send_count_slow_reader();
    ng_log_event(NG_LOG_WARN, "slow_reader",
                 json_pack("{s:s, s:f, s:i}", "route", route_labels[c->route], "after_s", waited_s,
                           "min_send_rate", (int)http->cfg.min_send_rate));
    return;
  }
  char detail[200];
  if (phase == NG_GUARD_HEAD)
    snprintf(detail, sizeof detail,
             "the request's head did not arrive within %g s (--header-timeout)",
             c->reserve ? NG_RESERVE_HEAD_S : http->cfg.header_timeout_s);
  else
    snprintf(detail, sizeof detail,
             "the body arrived slower than %u bytes per second (--min-body-rate) after %g s",
             http->cfg.min_body_rate, http->cfg.header_timeout_s);
  send_problem(c->fd, 408, id, detail);
  /* A body's request is logged at its completion, with this status; a head has no request yet. */
  if (phase == NG_GUARD_HEAD) {
    ng_metrics_request(c->route, 408);
    ng_log_request(id, "-", route_labels[c->route], 408, waited_s * 1e3);
  }
}

/* The door's side (door.h): whether every slot and the probe reserve are taken. */
static bool door_full(void *cls) {
  ng_http *http = cls;
  return atomic_load(&http->connections) >=
         (long)(http->cfg.connection_limit + http->cfg.probe_reserve);
}

/* A new connection takes a slot, or is refused when every slot and
 * the probe reserve are taken; over the configured limit it is in the reserve. */
static bool door_arrive(void *cls, bool *reserve) {
  ng_http *http = cls;
  long open = atomic_fetch_add(&http->connections, 1) + 1;
  if (open > (long)(http->cfg.connection_limit + http->cfg.probe_reserve)) {
    atomic_fetch_sub(&http->connections, 1);
    return false;
  }
  *reserve = open > (long)http->cfg.connection_limit;
  return true;
}

/* A sound first head: libmicrohttpd takes the connection (on_connection counts it again). */
static bool door_admit(void *cls, int fd, const struct sockaddr *addr, socklen_t addrlen) {
  ng_http *http = cls;
  if (MHD_add_connection(http->daemon, fd, addr, addrlen) != MHD_YES) {
    ng_log_event(NG_LOG_WARN, "connection_not_added", json_pack("{s:s}", "error", strerror(errno)));
    return false; /* libmicrohttpd has closed fd */
  }
  atomic_fetch_sub(&http->connections, 1);
  return true;
}

/* A request refused by the door: answered, logged and counted like every answer (under the
 * route its target names). */
static size_t door_refuse(void *cls, int status, const ng_head *h, bool reserve, double waited_s,
                          char *buf, size_t cap) {
  ng_http *http = cls;
  char id[20];
  snprintf(id, sizeof id, "%08x%08x", http->id_prefix, atomic_fetch_add(&http->id_counter, 1u));
  char detail[240];
  if (status == 408)
    snprintf(detail, sizeof detail,
             "the request's head did not arrive within %g s (--header-timeout)",
             reserve ? NG_RESERVE_HEAD_S : http->cfg.header_timeout_s);
  else
    snprintf(detail, sizeof detail, "%s", h->detail);
  size_t n = format_problem(buf, cap, status, id, detail);
  char path[sizeof h->target];
  snprintf(path, sizeof path, "%s", origin_form(h->target));
  path[strcspn(path, "?")] = '\0';
  size_t route = h->line_complete ? route_of(path) : R_UNMATCHED;
  ng_metrics_request(route, status);
  ng_log_request(id, h->line_complete ? h->method : "-", route_labels[route], status,
                 waited_s * 1e3);
  return n;
}

static void door_gone(void *cls) {
  ng_http *http = cls;
  atomic_fetch_sub(&http->connections, 1);
}

/* A client's socket whose answers are written: closed lingering, so that a client still sending
 * gets them. */
static void door_finish(void *cls, int fd) {
  ng_http *http = cls;
  ng_linger_add(http->linger, fd);
}

static uint32_t random_prefix(void) {
  uint32_t v = 0;
  int fd = open("/dev/urandom", O_RDONLY);
  if (fd >= 0) {
    ssize_t n = read(fd, &v, sizeof v);
    close(fd);
    if (n == (ssize_t)sizeof v)
      return v;
  }
  struct timespec t;
  clock_gettime(CLOCK_REALTIME, &t);
  return (uint32_t)t.tv_nsec ^ (uint32_t)getpid() << 16;
}

ng_http *ng_http_start(const ng_server_config *cfg, const ng_auth *auth, ng_pool *pool, char *err,
                       size_t errsize) {
  struct sockaddr_in in4 = {0};
  struct sockaddr_in6 in6 = {0};
  struct sockaddr *addr;
  unsigned flags = MHD_USE_INTERNAL_POLLING_THREAD | MHD_USE_EPOLL | MHD_ALLOW_SUSPEND_RESUME |
                   MHD_USE_ERROR_LOG;
  if (inet_pton(AF_INET, cfg->bind, &in4.sin_addr) == 1) {
    in4.sin_family = AF_INET;
    in4.sin_port = htons((uint16_t)cfg->port);
    addr = (struct sockaddr *)&in4;
  } else if (inet_pton(AF_INET6, cfg->bind, &in6.sin6_addr) == 1) {
    in6.sin6_family = AF_INET6;
    in6.sin6_port = htons((uint16_t)cfg->port);
    addr = (struct sockaddr *)&in6;
    flags |= MHD_USE_IPv6;
  } else {
    snprintf(err, errsize, "--bind: '%s' is not an IPv4 or IPv6 address", cfg->bind);
    return NULL;
  }
  ng_http *http = calloc(1, sizeof *http);
  if (!http) {
    snprintf(err, errsize, "out of memory");
    return NULL;
  }
  http->cfg = *cfg;
  http->auth = *auth;
  http->pool = pool;
  http->id_prefix = random_prefix();
  atomic_init(&http->stopping, false);
  atomic_init(&http->active, 0);
  atomic_init(&http->id_counter, 0u);
  atomic_init(&http->connections, 0);
  pthread_mutex_init(&http->solving_lock, NULL);
  init_route_labels();
  ng_metrics_init(route_labels, R_COUNT);
  http->linger = ng_linger_start(LINGER_BYTES, LINGER_S, LINGER_SOCKETS);
  if (!http->linger) {
    snprintf(err, errsize, "cannot start the lingering-close thread");
    free(http);
    return NULL;
  }
  ng_guard_limits limits = {(double)cfg->connection_timeout_s,
                            cfg->header_timeout_s,
                            NG_RESERVE_HEAD_S,
                            cfg->header_timeout_s,
                            (double)cfg->min_body_rate,
                            cfg->send_grace_s,
                            (double)cfg->min_send_rate};
  ng_send_init(cfg->answer_memory_bytes);
  http->guard = ng_guard_start(&limits, on_expired, http);
  if (!http->guard) {
    snprintf(err, errsize, "cannot start the connection-deadline thread");
    ng_linger_stop(http->linger);
    free(http);
    return NULL;
  }
  http->jobs = ng_jobs_create(&cfg->jobs, &cfg->api, pool);
  if (!http->jobs) {
    snprintf(err, errsize, "out of memory");
    ng_guard_stop(http->guard);
    ng_linger_stop(http->linger);
    free(http);
    return NULL;
  }
  struct MHD_OptionItem options[] = {
      {MHD_OPTION_EXTERNAL_LOGGER, (intptr_t)on_mhd_log, http},
      /* Room for heads past nashgridd's own bounds (head.h): the door refuses larger ones before
       * libmicrohttpd reads them. */
      {MHD_OPTION_CONNECTION_MEMORY_LIMIT, (intptr_t)NG_MHD_MEMORY_BYTES, NULL},
      {MHD_OPTION_CONNECTION_TIMEOUT, (intptr_t)cfg->connection_timeout_s, NULL},
      {MHD_OPTION_CONNECTION_LIMIT, (intptr_t)(cfg->connection_limit + cfg->probe_reserve), NULL},
      {MHD_OPTION_NOTIFY_COMPLETED, (intptr_t)on_completed, http},
      {MHD_OPTION_NOTIFY_CONNECTION, (intptr_t)on_connection, http},
      {MHD_OPTION_UNESCAPE_CALLBACK, (intptr_t)unescape, NULL},
      {MHD_OPTION_URI_LOG_CALLBACK, (intptr_t)on_uri, http},
      {MHD_OPTION_END, 0, NULL},
  };
  if (cfg->tls_cert[0] && !ng_tls_load(cfg->tls_cert, cfg->tls_key, &http->tls, err, errsize)) {
    ng_jobs_destroy(http->jobs);
    ng_guard_stop(http->guard);
    ng_linger_stop(http->linger);
    free(http);
    return NULL;
  }
  /* The door (door.h) listens, terminates TLS, and relays each connection whose first head is
   * sound to libmicrohttpd, by MHD_add_connection from its own thread (which needs the
   * MHD_USE_ITC that MHD_ALLOW_SUSPEND_RESUME implies). */
  flags |= MHD_USE_NO_LISTEN_SOCKET;
  http->daemon = MHD_start_daemon(flags, (uint16_t)cfg->port, NULL, NULL, on_request, http,
                                  MHD_OPTION_ARRAY, options, MHD_OPTION_END);
  char why[200] = "libmicrohttpd could not start";
  if (http->daemon) {
    ng_door_limits dl = {(double)cfg->connection_timeout_s, cfg->header_timeout_s,
                         NG_RESERVE_HEAD_S};
    ng_door_calls calls = {door_full, door_arrive, door_admit, door_refuse, door_gone, door_finish};
    socklen_t addrlen = addr->sa_family == AF_INET6 ? sizeof in6 : sizeof in4;
    http->door = ng_door_start(addr, addrlen, &dl, &calls, http,
                               cfg->tls_cert[0] ? &http->tls : NULL, why, sizeof why);
    if (!http->door) {
      MHD_stop_daemon(http->daemon);
      http->daemon = NULL;
    }
  }
  if (!http->daemon) {
    snprintf(err, errsize, "cannot listen on %s port %u: %s", cfg->bind, cfg->port, why);
    ng_tls_pem_free(&http->tls);
    ng_auth_clear(&http->auth);
    ng_jobs_destroy(http->jobs);
    ng_guard_stop(http->guard);
    ng_linger_stop(http->linger);
    free(http);
    return NULL;
  }
  http->port = ng_door_port(http->door);
  return http;
}

unsigned ng_http_port(const ng_http *http) {
  return http->port;
}

void ng_http_quiesce(ng_http *http) {
  atomic_store(&http->stopping, true);
  ng_jobs_stop(http->jobs, 0.0); /* cancelled: their streams end, their workers come free */
  ng_door_quiesce(http->door);
}

size_t ng_http_cut_off(ng_http *http) {
  pthread_mutex_lock(&http->solving_lock);
  size_t n = 0;
  for (request *req = http->solving; req; req = req->next) {
    if (req->cut_off)
      continue;
    req->cut_off = true;
    MHD_resume_connection(req->conn);
    n++;
  }
  pthread_mutex_unlock(&http->solving_lock);
  return n;
}

void ng_http_status(ng_http *http, long *active, size_t *solving) {
  *active = atomic_load(&http->active);
  pthread_mutex_lock(&http->solving_lock);
  *solving = http->solving_count;
  pthread_mutex_unlock(&http->solving_lock);
}

bool ng_http_drain(ng_http *http, double timeout_s) {
  struct timespec t0;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  while (atomic_load(&http->active) > 0) {
    if (seconds_since(&t0) >= timeout_s)
      return false;
    struct timespec nap = {0, 10 * 1000 * 1000};
    nanosleep(&nap, NULL);
  }
  return true;
}

void ng_http_stop(ng_http *http) {
  if (!http)
    return;
  /* MHD must not be stopped with suspended connections: when solves outlived the grace period
   * the process exits around them instead. */
  if (!ng_jobs_stop(http->jobs, 1.0) || !ng_pool_drain(http->pool, 0.0)) {
    ng_log_event(NG_LOG_WARN, "shutdown_with_solves_running", NULL);
    return;
  }
  /* libmicrohttpd first: its connections close, and the door hands out their last bytes. */
  MHD_stop_daemon(http->daemon);
  ng_door_stop(http->door);
  ng_jobs_destroy(http->jobs);
  ng_guard_stop(http->guard);
  ng_linger_stop(http->linger);
  ng_tls_pem_free(&http->tls);
  ng_auth_clear(&http->auth);
  free(http);
}
