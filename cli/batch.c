/* batch.c: the batch command: worker threads take lines in turn and run them, locally through
 * the endpoint table or over HTTP/1.1 (one keep-alive connection per thread) against --url. */
#include "batch.h"

#include <errno.h>
#include <netdb.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <jansson.h>

#include "api/batch.h"
#include "api/jobs.h"
#include "api/wire.h"
#include "base/clock.h"

#define MAX_THREADS 64
#define RESPONSE_LIMIT ((size_t)1 << 28)
#define RETRIES_503 10

typedef struct target {
  char host[256], port[8], prefix[256]; /* prefix: a path the service is mounted under, "" none */
} target;

typedef struct shared {
  const char *buf;
  size_t len;
  pthread_mutex_t lock;
  size_t pos, line_no; /* under the lock */
  bool csv;
  const target *url; /* NULL: solve locally */
  const char *token; /* NASHGRID_TOKEN, or NULL */
  ng_api_config cfg;
  atomic_size_t done, total;
  atomic_int worst; /* 0 all 2xx, 2 some 4xx, 1 a 5xx or a failure */
} shared;

/* Splits http://HOST[:PORT][/PREFIX]; false for anything else (https is not spoken here). */
static bool parse_url(const char *url, target *t) {
  memset(t, 0, sizeof *t);
  if (strncmp(url, "http://", 7) != 0)
    return false;
  const char *h = url + 7, *slash = strchr(h, '/'), *end = slash ? slash : h + strlen(h);
  const char *colon = memchr(h, ':', (size_t)(end - h));
  size_t hl = (size_t)((colon ? colon : end) - h);
  if (hl == 0 || hl >= sizeof t->host)
    return false;
  memcpy(t->host, h, hl);
  if (colon) {
    size_t pl = (size_t)(end - colon - 1);
    if (pl == 0 || pl >= sizeof t->port)
      return false;
    memcpy(t->port, colon + 1, pl);
  } else
    snprintf(t->port, sizeof t->port, "80");
  if (slash && strlen(slash) < sizeof t->prefix)
    snprintf(t->prefix, sizeof t->prefix, "%s", slash);
  size_t n = strlen(t->prefix);
  while (n && t->prefix[n - 1] == '/')
    t->prefix[--n] = '\0';
  return true;
}

static int connect_to(const target *t) {
  struct addrinfo hints = {0}, *res = NULL;
  hints.ai_socktype = SOCK_STREAM;
  if (getaddrinfo(t->host, t->port, &hints, &res) != 0)
    return -1;
  int fd = -1;
  for (struct addrinfo *a = res; a && fd < 0; a = a->ai_next) {
    fd = socket(a->ai_family, a->ai_socktype, a->ai_protocol);
    if (fd >= 0 && connect(fd, a->ai_addr, a->ai_addrlen) != 0) {
      close(fd);
      fd = -1;
    }
  }
  freeaddrinfo(res);
  return fd;
}

/* The value of header name in the head [head, end) (after "name:" and blanks), or NULL. */
static const char *header(const char *head, const char *end, const char *name) {
  size_t n = strlen(name);
  for (const char *p = strstr(head, "\r\n"); p && p < end; p = strstr(p + 2, "\r\n")) {
    const char *h = p + 2;
    if (h + n < end && strncasecmp(h, name, n) == 0 && h[n] == ':') {
      h += n + 1;
      while (*h == ' ' || *h == '\t')
        h++;
      return h;
    }
  }
  return NULL;
}

static bool send_all(int fd, const char *p, size_t n) {
  while (n) {
    ssize_t w = send(fd, p, n, MSG_NOSIGNAL);
    if (w < 0 && errno == EINTR)
      continue;
    if (w <= 0)
      return false;
    p += w;
    n -= (size_t)w;
  }
  return true;
}

/* One HTTP exchange on *fd (connected on demand, reconnected once when a kept-alive connection
 * was closed): method path with body (len bytes; none for len 0). Fills *status and the body
 * (malloc'ed, NUL-terminated, length in *out_len). False when no answer came. */
static bool http_call(shared *s, int *fd, const char *method, const char *path, const char *body,
                      size_t len, int *status, char **out, size_t *out_len) {
  for (int attempt = 0; attempt < 2; attempt++) {
    if (*fd < 0 && (*fd = connect_to(s->url)) < 0)
      return false;
    char head[1024];
    int hn = snprintf(head, sizeof head,
                      "%s %s%s HTTP/1.1\r\nHost: %s:%s\r\nContent-Type: application/json\r\n"
                      "Content-Length: %zu\r\n%s%s%s\r\n",
                      method, s->url->prefix, path, s->url->host, s->url->port, len,
                      s->token ? "Authorization: Bearer " : "", s->token ? s->token : "",
                      s->token ? "\r\n" : "");
    if (hn < 0 || (size_t)hn >= sizeof head)
      return false;
    char *buf = NULL;
    size_t cap = 0, n = 0, header_end = 0, want = 0;
    bool ok = send_all(*fd, head, (size_t)hn) && send_all(*fd, body, len), close_after = false;
    while (ok) {
      if (n + 4096 > cap) {
        size_t nc = cap ? cap * 2 : 8192;
        char *g = nc <= RESPONSE_LIMIT ? realloc(buf, nc + 1) : NULL;
        if (!g) {
          ok = false;
          break;
        }
        buf = g;
        cap = nc;
      }
      ssize_t r = recv(*fd, buf + n, cap - n, 0);
      if (r < 0 && errno == EINTR)
        continue;
      if (r <= 0) {
        ok = false;
        break;
      }
      n += (size_t)r;
      buf[n] = '\0';
      if (!header_end) {
        char *e = strstr(buf, "\r\n\r\n");
        if (!e)
          continue;
        header_end = (size_t)(e - buf) + 4;
        if (sscanf(buf, "HTTP/1.%*d %d", status) != 1) {
          ok = false;
          break;
        }
        const char *cl = header(buf, e, "Content-Length");
        if (!cl) {
          ok = false;
          break;
        }
        want = strtoull(cl, NULL, 10);
        const char *conn = header(buf, e, "Connection");
        close_after = conn && strncasecmp(conn, "close", 5) == 0;
        if (want > RESPONSE_LIMIT) {
          ok = false;
          break;
        }
      }
      if (header_end && n >= header_end + want)
        break;
    }
    if (ok) {
      *out = malloc(want + 1);
      if (!*out) {
        free(buf);
        return false;
      }
      memcpy(*out, buf + header_end, want);
      (*out)[want] = '\0';
      *out_len = want;
      free(buf);
      if (close_after) {
        close(*fd);
        *fd = -1;
      }
      return true;
    }
    free(buf);
    close(*fd);
    *fd = -1; /* a kept-alive connection the server closed: once more on a new one */
  }
  return false;
}

/* Runs one line against the service: decoded here (a bad line is answered as the service would),
 * its request posted to its endpoint, a 503 retried after a second. */
static char *remote_line(shared *s, int *fd, const char *line, size_t len, size_t line_no,
                         int *status, size_t *out_len) {
  ng_api_batch_item item;
  ng_api_response resp = {0, false, NULL};
  bool decoded = ng_api_batch_decode(line, len, &item, &resp);
  if (decoded) {
    char *body = json_dumps(item.request, JSON_COMPACT);
    char *text = NULL;
    size_t tl = 0;
    int st = 0;
    bool ok = body != NULL;
    for (int tries = 0; ok; tries++) {
      free(text);
      text = NULL;
      ok = http_call(s, fd, "POST", item.endpoint->path, body, strlen(body), &st, &text, &tl);
      if (!ok || st != 503 || tries >= RETRIES_503)
        break;
      struct timespec nap = {1, 0};
      nanosleep(&nap, NULL);
    }
    free(body);
    if (ok) {
      json_error_t jerr;
      resp.body = json_loadb(text, tl, 0, &jerr);
      resp.status = st;
    }
    free(text);
    if (!resp.body) {
      char detail[600];
      snprintf(detail, sizeof detail, "no answer from http://%s:%s%s%s", s->url->host, s->url->port,
               s->url->prefix, item.endpoint->path);
      ng_wire_problem(502, detail, &resp);
    } else if (resp.status >= 400)
      ng_api_prefix_pointers(resp.body, "/request");
  }
  *status = resp.status ? resp.status : 500;
  char *out = ng_api_batch_line(item.id, line_no, *status, resp.body, out_len);
  ng_api_batch_item_free(&item);
  ng_api_response_clear(&resp);
  return out;
}

/* Writes s as one CSV field (quoted when it holds a comma, quote or line break). */
static void csv_field(FILE *f, const char *s) {
  if (!s)
    return;
  if (!strpbrk(s, ",\"\r\n")) {
    fputs(s, f);
    return;
  }
  fputc('"', f);
  for (; *s; s++) {
    if (*s == '"')
      fputc('"', f);
    fputc(*s, f);
  }
  fputc('"', f);
}

static void csv_number(FILE *f, json_t *v) {
  if (json_is_number(v))
    fprintf(f, "%.17g", json_number_value(v));
}

/* One answer line as a CSV row: id, line, status, value, lower, upper, gap, exact, detail. */
static void write_csv(const char *answer) {
  json_t *o = json_loads(answer, 0, NULL);
  json_t *id = json_object_get(o, "id"), *res = json_object_get(o, "result");
  json_t *cert = json_object_get(res, "certificate");
  char idbuf[160] = "";
  if (json_is_string(id))
    snprintf(idbuf, sizeof idbuf, "%s", json_string_value(id));
  else if (json_is_integer(id))
    snprintf(idbuf, sizeof idbuf, "%lld", (long long)json_integer_value(id));
  csv_field(stdout, idbuf);
  printf(",%lld,%lld,", (long long)json_integer_value(json_object_get(o, "line")),
         (long long)json_integer_value(json_object_get(o, "status")));
  csv_number(stdout, json_object_get(res, "value"));
  fputc(',', stdout);
  csv_number(stdout, json_object_get(cert, "lower"));
  fputc(',', stdout);
  csv_number(stdout, json_object_get(cert, "upper"));
  fputc(',', stdout);
  csv_number(stdout, json_object_get(cert, "gap"));
  fputc(',', stdout);
  json_t *exact = json_object_get(cert, "exact");
  if (json_is_boolean(exact))
    fputs(json_is_true(exact) ? "true" : "false", stdout);
  fputc(',', stdout);
  csv_field(stdout, json_string_value(json_object_get(json_object_get(o, "problem"), "detail")));
  fputc('\n', stdout);
  json_decref(o);
}

static void *worker(void *arg) {
  shared *s = arg;
  int fd = -1;
  for (;;) {
    const char *line = NULL;
    size_t line_len = 0, line_no;
    pthread_mutex_lock(&s->lock);
    bool more = ng_api_batch_next(s->buf, s->len, &s->pos, &s->line_no, &line, &line_len);
    line_no = s->line_no;
    pthread_mutex_unlock(&s->lock);
    if (!more)
      break;
    int status = 0;
    size_t n = 0;
    char *answer = s->url ? remote_line(s, &fd, line, line_len, line_no, &status, &n)
                          : ng_api_batch_run(line, line_len, line_no, &s->cfg, &status, &n);
    int bad = !answer || status >= 500 || status < 200 ? 1 : status >= 400 ? 2 : 0;
    int worst = atomic_load(&s->worst);
    while (bad && (worst == 0 || (worst == 2 && bad == 1)) &&
           !atomic_compare_exchange_weak(&s->worst, &worst, bad))
      ;
    pthread_mutex_lock(&s->lock);
    if (!answer)
      fprintf(stderr, "nashgrid: line %zu: out of memory\n", line_no);
    else if (s->csv)
      write_csv(answer);
    else
      fwrite(answer, 1, n, stdout);
    fflush(stdout);
    pthread_mutex_unlock(&s->lock);
    free(answer);
    atomic_fetch_add(&s->done, 1);
  }
  if (fd >= 0)
    close(fd);
  ng_api_thread_release();
  return NULL;
}

/* The progress bar: done of total, the rate and the time left, on one rewritten stderr line. */
static void draw(size_t done, size_t total, double elapsed_s, bool last) {
  double rate = elapsed_s > 0 ? (double)done / elapsed_s : 0.0;
  int width = 30, filled = total ? (int)((double)width * (double)done / (double)total) : width;
  char bar[31];
  for (int i = 0; i < width; i++)
    bar[i] = i < filled ? '#' : '.';
  bar[width] = '\0';
  double eta = rate > 0 ? (double)(total - done) / rate : 0.0;
  fprintf(stderr, "\r[%s] %zu/%zu  %.1f/s  ETA %.0fs ", bar, done, total, rate, eta);
  if (last)
    fputc('\n', stderr);
  fflush(stderr);
}

int ng_cli_batch(int argc, char **argv) {
  const char *file = NULL, *url = NULL;
  long concurrency = 4;
  int progress = -1; /* -1: when stderr is a terminal */
  bool csv = false;
  for (int i = 2; i < argc; i++) {
    const char *a = argv[i];
    if (strcmp(a, "--url") == 0 && i + 1 < argc)
      url = argv[++i];
    else if (strcmp(a, "--concurrency") == 0 && i + 1 < argc) {
      char *end;
      concurrency = strtol(argv[++i], &end, 10);
      if (*end || concurrency < 1 || concurrency > MAX_THREADS) {
        fprintf(stderr, "nashgrid: --concurrency wants 1 to %d\n", MAX_THREADS);
        return 2;
      }
    } else if (strcmp(a, "--csv") == 0 || (strcmp(a, "--format") == 0 && i + 1 < argc &&
                                           strcmp(argv[i + 1], "csv") == 0 && ++i))
      csv = true;
    else if (strcmp(a, "--format") == 0 && i + 1 < argc && strcmp(argv[i + 1], "ndjson") == 0)
      i++;
    else if (strcmp(a, "--progress") == 0)
      progress = 1;
    else if (strcmp(a, "--quiet") == 0)
      progress = 0;
    else if (!file && (a[0] != '-' || strcmp(a, "-") == 0))
      file = a;
    else {
      fprintf(stderr, "usage: nashgrid batch FILE|- [--url http://HOST:PORT] [--concurrency N] "
                      "[--format ndjson|csv] [--progress|--quiet]\n");
      return 2;
    }
  }
  if (!file) {
    fprintf(stderr, "nashgrid batch: FILE (NDJSON, one request a line) is required\n");
    return 2;
  }
  target t;
  if (url && !parse_url(url, &t)) {
    fprintf(stderr, "nashgrid batch: --url wants http://HOST[:PORT][/PATH], got '%s'\n", url);
    return 2;
  }
  FILE *f = strcmp(file, "-") == 0 ? stdin : fopen(file, "rb");
  if (!f) {
    fprintf(stderr, "nashgrid: %s: %s\n", file, strerror(errno));
    return 1;
  }
  char *buf = NULL;
  size_t len = 0, cap = 0;
  for (;;) {
    if (len + 65536 > cap) {
      cap = cap ? cap * 2 : 1 << 20;
      char *g = cap <= ((size_t)1 << 32) ? realloc(buf, cap) : NULL;
      if (!g) {
        fprintf(stderr, "nashgrid: %s: too large or out of memory\n", file);
        free(buf);
        if (f != stdin)
          fclose(f);
        return 1;
      }
      buf = g;
    }
    size_t got = fread(buf + len, 1, cap - len, f);
    len += got;
    if (got == 0)
      break;
  }
  if (f != stdin)
    fclose(f);
  shared s;
  memset(&s, 0, sizeof s);
  s.buf = buf;
  s.len = len;
  s.csv = csv;
  s.url = url ? &t : NULL;
  s.token = getenv("NASHGRID_TOKEN");
  ng_api_config_init(&s.cfg);
  pthread_mutex_init(&s.lock, NULL);
  size_t total = 0, pos = 0, no = 0;
  const char *l;
  size_t ll;
  while (ng_api_batch_next(buf, len, &pos, &no, &l, &ll))
    total++;
  atomic_init(&s.done, 0);
  atomic_init(&s.total, total);
  atomic_init(&s.worst, 0);
  if (csv)
    puts("id,line,status,value,lower,upper,gap,exact,detail");
  if (progress < 0)
    progress = isatty(STDERR_FILENO);
  pthread_t th[MAX_THREADS];
  long started = 0;
  for (; started < concurrency; started++)
    if (pthread_create(&th[started], NULL, worker, &s) != 0)
      break;
  double t0 = ng_clock_s();
  if (started == 0)
    worker(&s);
  while (progress && atomic_load(&s.done) < total) {
    draw(atomic_load(&s.done), total, ng_clock_s() - t0, false);
    struct timespec nap = {0, 100 * 1000 * 1000};
    nanosleep(&nap, NULL);
  }
  for (long i = 0; i < started; i++)
    pthread_join(th[i], NULL);
  if (progress)
    draw(atomic_load(&s.done), total, ng_clock_s() - t0, true);
  pthread_mutex_destroy(&s.lock);
  free(buf);
  if (fflush(stdout) != 0)
    return 1;
  return atomic_load(&s.worst);
}

int ng_cli_solve_job(int argc, char **argv) {
  const char *file = NULL, *url = NULL;
  int progress = -1;
  for (int i = 2; i < argc; i++) {
    if (strcmp(argv[i], "--job") == 0)
      continue;
    if (strcmp(argv[i], "--url") == 0 && i + 1 < argc)
      url = argv[++i];
    else if (strcmp(argv[i], "--progress") == 0)
      progress = 1;
    else if (strcmp(argv[i], "--quiet") == 0)
      progress = 0;
    else if (!file)
      file = argv[i];
    else
      file = NULL, i = argc;
  }
  target t;
  if (!file || !url || !parse_url(url, &t)) {
    fprintf(stderr,
            "usage: nashgrid solve FILE|- --job --url http://HOST:PORT [--progress|--quiet]\n");
    return 2;
  }
  json_error_t jerr;
  json_t *req = strcmp(file, "-") == 0 ? json_loadf(stdin, JSON_REJECT_DUPLICATES, &jerr)
                                       : json_load_file(file, JSON_REJECT_DUPLICATES, &jerr);
  if (!req) {
    fprintf(stderr, "nashgrid: %s:%d: %s\n", file, jerr.line, jerr.text);
    return 2;
  }
  json_t *wrapped = json_pack("{s:s, s:o}", "kind", "solve", "request", req);
  char *body = wrapped ? json_dumps(wrapped, JSON_COMPACT) : NULL;
  json_decref(wrapped);
  shared s;
  memset(&s, 0, sizeof s);
  s.url = &t;
  s.token = getenv("NASHGRID_TOKEN");
  if (progress < 0)
    progress = isatty(STDERR_FILENO);
  int fd = -1, status = 0, rc = 1;
  char *text = NULL;
  size_t tl = 0;
  json_t *job = NULL;
  if (!body || !http_call(&s, &fd, "POST", "/v1/jobs", body, strlen(body), &status, &text, &tl)) {
    fprintf(stderr, "nashgrid: no answer from %s\n", url);
    goto done;
  }
  job = json_loadb(text, tl, 0, &jerr);
  if (status != 202 || !job) {
    fprintf(stderr, "nashgrid: %d: %s\n", status,
            json_string_value(json_object_get(job, "detail"))
                ? json_string_value(json_object_get(job, "detail"))
                : "refused");
    if (job)
      puts(text);
    rc = status >= 400 && status < 500 ? 2 : 1;
    goto done;
  }
  const char *where = json_string_value(json_object_get(job, "href"));
  if (!where || where[0] != '/') {
    fprintf(stderr, "nashgrid: the service answered 202 without the job's href\n");
    goto done;
  }
  char href[128];
  snprintf(href, sizeof href, "%s", where);
  double t0 = ng_clock_s();
  for (;;) {
    const char *st = json_string_value(json_object_get(job, "status"));
    if (st && strcmp(st, "queued") != 0 && strcmp(st, "running") != 0)
      break;
    struct timespec nap = {0, 200 * 1000 * 1000};
    nanosleep(&nap, NULL);
    free(text);
    text = NULL;
    if (!http_call(&s, &fd, "GET", href, "", 0, &status, &text, &tl) || status != 200) {
      fprintf(stderr, "nashgrid: lost the job %s (%d)\n", href, status);
      goto done;
    }
    json_decref(job);
    job = json_loadb(text, tl, 0, &jerr);
    if (!job) {
      fprintf(stderr, "nashgrid: the job %s is no JSON: %s\n", href, jerr.text);
      goto done;
    }
    json_t *pr = json_object_get(job, "progress");
    if (progress && pr) {
      double f = json_number_value(json_object_get(pr, "fraction"));
      json_t *eta = json_object_get(pr, "eta_s");
      int filled = (int)(30.0 * f);
      char bar[31];
      for (int i = 0; i < 30; i++)
        bar[i] = i < filled ? '#' : '.';
      bar[30] = '\0';
      fprintf(stderr, "\r[%s] %3.0f%%  %-12s %6.1fs  ETA %s%.0fs ", bar, 100.0 * f,
              json_string_value(json_object_get(pr, "phase"))
                  ? json_string_value(json_object_get(pr, "phase"))
                  : "",
              ng_clock_s() - t0, json_is_number(eta) ? "" : "~",
              json_is_number(eta) ? json_number_value(eta) : 0.0);
      fflush(stderr);
    }
  }
  if (progress)
    fputc('\n', stderr);
  const char *st = json_string_value(json_object_get(job, "status"));
  json_t *out = json_object_get(job, strcmp(st, "succeeded") == 0 ? "result" : "problem");
  size_t printed_len = 0;
  char *printed = out ? ng_wire_dump(out, &printed_len) : NULL;
  if (printed)
    puts(printed);
  free(printed);
  rc = strcmp(st, "succeeded") == 0 ? 0 : 2;
  if (rc)
    fprintf(stderr, "nashgrid: job %s\n", st);
done:
  if (fd >= 0)
    close(fd);
  json_decref(job);
  free(text);
  free(body);
  return rc;
}
