/* replay.c: feeds every fuzzing seed and every kept fuzz regression input to its endpoint, as the
 * harnesses do, and checks each response is well-formed (one cmocka test per input).
 *
 * Usage: fuzz_replay CORPUS_DIR REGRESSIONS_DIR. CORPUS_DIR holds one directory per endpoint
 * (built by tests/fuzz/corpus.cmake); REGRESSIONS_DIR holds <endpoint>-<name>.json files.
 * Regressions named <endpoint>-deadline-<name>.json are requests whose work once outran the
 * fuzzing time limit (0.05 s): each must also be answered within DEADLINE_MAX_S, with 504
 * (deadline exceeded), 422 limit-exceeded (work refused up front), or 200 carrying an inexact
 * certificate (fictitious play cut short), never a late exact answer. */
#include <dirent.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cmocka.h>

#include "fuzz_common.h"

typedef struct input {
  char name[320];    /* <endpoint>/<file>, the test's name */
  char endpoint[32]; /* the endpoint the input is fed to */
  char path[4096];
} input;

typedef struct input_list {
  input *items;
  size_t n, cap;
} input_list;

static const char *const endpoints[] = {"solve",  "matrix",   "assemble", "simulate",
                                        "sweeps", "examples", "nfg",      "import"};
#define N_ENDPOINTS (sizeof endpoints / sizeof endpoints[0])

/* Reads a whole file into a new buffer (*len bytes); NULL when it cannot be read or allocated. */
static uint8_t *read_file(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  if (!f)
    return NULL;
  uint8_t *buf = NULL;
  size_t n = 0, cap = 0;
  for (;;) {
    if (n == cap) {
      if (cap > SIZE_MAX / 2 - 4096)
        break;
      size_t grown_cap = cap ? 2 * cap : 4096;
      uint8_t *grown = realloc(buf, grown_cap);
      if (!grown)
        break;
      buf = grown;
      cap = grown_cap;
    }
    size_t got = fread(buf + n, 1, cap - n, f);
    n += got;
    if (got == 0) {
      if (ferror(f) || !feof(f)) {
        free(buf);
        buf = NULL;
      }
      fclose(f);
      *len = n;
      return buf ? buf : NULL;
    }
  }
  free(buf);
  fclose(f);
  return NULL;
}

/* Wall-clock bound of a -deadline- input: 40 times the fuzzing limit, loose enough for a loaded
 * machine and the sanitizer build, far below the seconds these inputs took unbounded. */
#define DEADLINE_MAX_S 2.0

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* True when a certificate in body (its own, or one of a sweep's results) is inexact. */
static bool has_inexact_certificate(json_t *body) {
  json_t *c = json_object_get(body, "certificate");
  if (c && json_is_false(json_object_get(c, "exact")))
    return true;
  json_t *results = json_object_get(body, "results");
  for (size_t i = 0; i < json_array_size(results); i++)
    if (has_inexact_certificate(json_array_get(results, i)))
      return true;
  return false;
}

/* Why a -deadline- input's answer is wrong (into why, n bytes), or false when it is bounded. */
static bool deadline_defect(const ng_api_response *resp, double elapsed_s, char *why, size_t n) {
  const char *type = json_string_value(json_object_get(resp->body, "type"));
  if (elapsed_s > DEADLINE_MAX_S)
    snprintf(why, n, "answered after %.2f s (at most %.1f s for a 0.05 s limit)", elapsed_s,
             DEADLINE_MAX_S);
  else if (resp->status == 504 || (resp->status == 422 && type && strstr(type, "limit-exceeded")))
    return false;
  else if (resp->status == 200 && has_inexact_certificate(resp->body))
    return false;
  else
    snprintf(why, n, "status %d is not 504, 422 limit-exceeded or an inexact 200", resp->status);
  return true;
}

/* An input whose response is not well-formed fails with the defect and the answer's body. */
static void replay_input(void **state) {
  const input *in = *state;
  size_t len = 0;
  uint8_t *data = read_file(in->path, &len);
  if (!data)
    fail_msg("cannot read %s", in->path);
  ng_api_config cfg;
  ng_fuzz_config_init(&cfg);
  ng_api_response resp;
  double t0 = now_s();
  bool ran = ng_fuzz_call(in->endpoint, data, len, &cfg, &resp);
  double elapsed_s = now_s() - t0;
  free(data);
  if (!ran && strcmp(in->endpoint, "nfg") == 0)
    skip(); /* not UTF-8: cannot be the text of a JSON string */
  if (!ran)
    fail_msg("%s: endpoint \"%s\" not run", in->path, in->endpoint);
  char why[256];
  char report[3400] = "";
  bool ok = ng_fuzz_check(&resp, why, sizeof why);
  const char *dash = strchr(in->name, '/');
  if (ok && dash && strncmp(strchr(dash, '-') ? strchr(dash, '-') : "", "-deadline-", 10) == 0)
    ok = !deadline_defect(&resp, elapsed_s, why, sizeof why);
  if (!ok) {
    char *text = resp.body ? json_dumps(resp.body, JSON_COMPACT) : NULL;
    snprintf(report, sizeof report, "%.1024s: %.255s; body: %.2000s", in->path, why,
             text ? text : "(none)");
    free(text);
  }
  if (elapsed_s > 1.0)
    print_message("note: %s took %.2f s\n", in->name, elapsed_s);
  ng_api_response_clear(&resp);
  if (!ok)
    fail_msg("%s", report);
}

static bool add_input(input_list *l, const char *endpoint, const char *dir, const char *file) {
  if (l->n == l->cap) {
    size_t cap = l->cap ? 2 * l->cap : 128;
    input *grown = realloc(l->items, cap * sizeof *grown);
    if (!grown)
      return false;
    l->items = grown;
    l->cap = cap;
  }
  input *in = &l->items[l->n++];
  snprintf(in->name, sizeof in->name, "%s/%s", endpoint, file);
  snprintf(in->endpoint, sizeof in->endpoint, "%s", endpoint);
  snprintf(in->path, sizeof in->path, "%s/%s", dir, file);
  return true;
}

/* Lists dir's regular entries; with endpoint NULL, takes each *.json file's endpoint from its name
 * (<endpoint>-...), otherwise every file is for endpoint. Returns false on a read or memory
 * failure or a regression file naming no known endpoint. */
static bool scan(input_list *l, const char *dir, const char *endpoint) {
  DIR *d = opendir(dir);
  if (!d) {
    fprintf(stderr, "fuzz_replay: cannot open %s\n", dir);
    return false;
  }
  bool ok = true;
  struct dirent *e;
  while (ok && (e = readdir(d))) {
    const char *file = e->d_name;
    if (file[0] == '.')
      continue;
    if (endpoint) {
      ok = add_input(l, endpoint, dir, file);
      continue;
    }
    size_t len = strlen(file);
    if (len < 6 || strcmp(file + len - 5, ".json") != 0)
      continue;
    const char *dash = strchr(file, '-');
    size_t elen = dash ? (size_t)(dash - file) : 0;
    const char *known = NULL;
    for (size_t i = 0; i < N_ENDPOINTS; i++)
      if (strlen(endpoints[i]) == elen && strncmp(file, endpoints[i], elen) == 0)
        known = endpoints[i];
    if (!known) {
      fprintf(stderr, "fuzz_replay: %s/%s does not start with an endpoint name\n", dir, file);
      ok = false;
      break;
    }
    ok = add_input(l, known, dir, file);
  }
  closedir(d);
  return ok;
}

static int name_cmp(const void *a, const void *b) {
  return strcmp(((const input *)a)->name, ((const input *)b)->name);
}

int main(int argc, char **argv) {
  if (argc != 3) {
    fprintf(stderr, "usage: %s CORPUS_DIR REGRESSIONS_DIR\n", argv[0]);
    return 2;
  }
  input_list seeds = {0}, regressions = {0};
  char dir[4096];
  for (size_t i = 0; i < N_ENDPOINTS; i++) {
    snprintf(dir, sizeof dir, "%s/%s", argv[1], endpoints[i]);
    if (!scan(&seeds, dir, endpoints[i]))
      return 2;
  }
  if (!scan(&regressions, argv[2], NULL))
    return 2;
  if (seeds.n == 0) {
    fprintf(stderr, "fuzz_replay: no seeds in %s\n", argv[1]);
    return 2;
  }
  qsort(seeds.items, seeds.n, sizeof *seeds.items, name_cmp);
  if (regressions.n)
    qsort(regressions.items, regressions.n, sizeof *regressions.items, name_cmp);
  int rc = 0;
  input_list *groups[] = {&regressions, &seeds};
  const char *group_names[] = {"fuzz_regressions", "fuzz_seeds"};
  for (size_t g = 0; g < 2; g++) {
    input_list *l = groups[g];
    if (l->n == 0)
      continue;
    struct CMUnitTest *tests = calloc(l->n, sizeof *tests);
    if (!tests)
      return 2;
    for (size_t i = 0; i < l->n; i++) {
      tests[i].name = l->items[i].name;
      tests[i].test_func = replay_input;
      tests[i].initial_state = &l->items[i];
    }
    rc |= _cmocka_run_group_tests(group_names[g], tests, l->n, NULL, NULL);
    free(tests);
  }
  free(seeds.items);
  free(regressions.items);
  return rc ? 1 : 0;
}
