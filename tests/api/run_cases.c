/* run_cases.c: the data-driven API cases: every tests/api/cases/<name>.json file is one request and
 * its expected answer, checked against the handlers of api.h (one cmocka test per case).
 *
 * A case: {"endpoint": "solve"|"matrix"|"assemble"|"simulate"|"sweeps"|"examples",
 *          "request": {...} | "request_text": "raw body", "status": N,
 *          "expect": {a subset of the answer}, "pointer": "/p" (one of errors[].pointer),
 *          "content": "problem" (optional), "tolerance": t (optional, default 1e-9),
 *          "description": "..." (ignored)}.
 * "request" is handed to the handler as parsed; "request_text" goes through ng_api_handle_body
 * (strict parsing). For "examples", request {"name": "city"} gets one example, none the list.
 *
 * Instead of "request", a case may name a base: {"base": "<name>", "patch": {...}, ...}. Its
 * request is the request of the case <name>.json in the same folder (itself resolved the same
 * way, bases at most CASE_BASE_DEPTH deep), with "patch" applied as a JSON merge patch (RFC 7396,
 * merge_patch.h): a member replaces the base's, objects merge member by member, null removes a
 * member, and an array is replaced whole (to change one entry, state the array). Only the request
 * is inherited; status, expect and pointer are the case's own, and the endpoints may differ. A
 * base is a case, not an examples/ file: examples/city.json is a network, not a request, and the
 * example requests name the embedded city ({"example": "city"}), whose components no patch can
 * reach. Editing a case changes the requests of the cases based on it. tests/e2e/harness.mjs
 * (loadCases) and tests/fuzz/corpus.cmake resolve bases alike, so the e2e tests and the fuzzing
 * seeds see the complete requests.
 *
 * In "expect", objects match members present in the answer recursively, arrays match element by
 * element with equal length, numbers match to |a - e| <= t |e| + 1e-15, and an object whose keys
 * all start with "$" is a matcher: $contains (substring), $approx + tolerance, $range [lo, hi],
 * $length (array entries or object members), $each (pattern for every element), $decreasing /
 * $increasing / $nonincreasing (member name, or "" for the elements themselves, of an array). */
#include <dirent.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "api/wire.h"
#include "merge_patch.h"

/* The handler of the endpoint named endpoint in the table of api/wire.h (for "examples", the
 * request is {"name": n} or nothing), or NULL. */
static ng_api_handler handler_of(const char *endpoint) {
  const ng_wire_endpoint *e = ng_wire_find(endpoint);
  return e ? e->handler : NULL;
}

typedef struct test_case {
  char name[256];
  char path[4096];
} test_case;

/* Where a mismatch was found: the pointer into the answer and what differed. */
typedef struct mismatch {
  char where[512];
  char what[512];
} mismatch;

static bool failf(mismatch *m, const char *where, const char *fmt, ...) {
  snprintf(m->where, sizeof m->where, "%s", where[0] ? where : "(root)");
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(m->what, sizeof m->what, fmt, ap);
  va_end(ap);
  return false;
}

static bool match(json_t *exp, json_t *act, const char *where, double tol, mismatch *m);

static bool is_matcher(json_t *exp) {
  if (!json_is_object(exp) || json_object_size(exp) == 0)
    return false;
  const char *key;
  json_t *v;
  json_object_foreach(exp, key, v) {
    (void)v;
    if (key[0] != '$' && strcmp(key, "tolerance") != 0)
      return false;
  }
  return json_object_get(exp, "tolerance") == NULL || json_object_size(exp) > 1;
}

static bool close_to(double e, double a, double tol) {
  return fabs(a - e) <= tol * fabs(e) + 1e-15;
}

/* The number to order array element i by: the element or its member. */
static bool order_key(json_t *arr, size_t i, const char *member, double *out) {
  json_t *v = json_array_get(arr, i);
  if (member[0])
    v = json_object_get(v, member);
  if (!json_is_number(v))
    return false;
  *out = json_number_value(v);
  return true;
}

static bool match_matcher(json_t *exp, json_t *act, const char *where, double tol, mismatch *m) {
  json_t *v;
  if ((v = json_object_get(exp, "$contains"))) {
    if (!json_is_string(act) || !strstr(json_string_value(act), json_string_value(v)))
      return failf(m, where, "expected a string containing \"%s\", got %s", json_string_value(v),
                   json_is_string(act) ? json_string_value(act) : "a non-string");
  }
  if ((v = json_object_get(exp, "$approx"))) {
    double t = json_is_number(json_object_get(exp, "tolerance"))
                   ? json_number_value(json_object_get(exp, "tolerance"))
                   : tol;
    if (!json_is_number(act) || !close_to(json_number_value(v), json_number_value(act), t))
      return failf(m, where, "expected %.17g (tolerance %g), got %.17g", json_number_value(v), t,
                   json_number_value(act));
  }
  if ((v = json_object_get(exp, "$range"))) {
    double lo = json_number_value(json_array_get(v, 0)),
           hi = json_number_value(json_array_get(v, 1));
    double a = json_number_value(act);
    if (!json_is_number(act) || a < lo || a > hi)
      return failf(m, where, "expected a number in [%.17g, %.17g], got %.17g", lo, hi, a);
  }
  if ((v = json_object_get(exp, "$length"))) {
    size_t len = json_is_object(act) ? json_object_size(act) : json_array_size(act);
    if ((!json_is_array(act) && !json_is_object(act)) || len != (size_t)json_integer_value(v))
      return failf(m, where, "expected %lld entries, got %zu", (long long)json_integer_value(v),
                   len);
  }
  if ((v = json_object_get(exp, "$each"))) {
    if (!json_is_array(act))
      return failf(m, where, "expected an array");
    for (size_t i = 0; i < json_array_size(act); i++) {
      char w[512];
      snprintf(w, sizeof w, "%s/%zu", where, i);
      if (!match(v, json_array_get(act, i), w, tol, m))
        return false;
    }
  }
  static const char *const orders[] = {"$decreasing", "$increasing", "$nonincreasing"};
  for (int o = 0; o < 3; o++) {
    if (!(v = json_object_get(exp, orders[o])))
      continue;
    const char *member = json_string_value(v) ? json_string_value(v) : "";
    if (!json_is_array(act))
      return failf(m, where, "expected an array to be %s", orders[o] + 1);
    for (size_t i = 1; i < json_array_size(act); i++) {
      double a, b;
      if (!order_key(act, i - 1, member, &a) || !order_key(act, i, member, &b))
        return failf(m, where, "entry %zu has no number \"%s\"", i, member);
      bool ok = o == 0 ? b < a : o == 1 ? b > a : b <= a;
      if (!ok)
        return failf(m, where, "not %s: entry %zu is %.17g after %.17g", orders[o] + 1, i, b, a);
    }
  }
  return true;
}

static bool match(json_t *exp, json_t *act, const char *where, double tol, mismatch *m) {
  if (is_matcher(exp))
    return match_matcher(exp, act, where, tol, m);
  if (!act)
    return failf(m, where, "missing from the answer");
  if (json_is_number(exp)) {
    if (!json_is_number(act))
      return failf(m, where, "expected a number, got another type");
    if (!close_to(json_number_value(exp), json_number_value(act), tol))
      return failf(m, where, "expected %.17g, got %.17g", json_number_value(exp),
                   json_number_value(act));
    return true;
  }
  if (json_is_object(exp)) {
    if (!json_is_object(act))
      return failf(m, where, "expected an object");
    const char *key;
    json_t *v;
    json_object_foreach(exp, key, v) {
      char w[512];
      snprintf(w, sizeof w, "%s/%s", where, key);
      if (!match(v, json_object_get(act, key), w, tol, m))
        return false;
    }
    return true;
  }
  if (json_is_array(exp)) {
    if (!json_is_array(act) || json_array_size(act) != json_array_size(exp))
      return failf(m, where, "expected an array of %zu entries, got %zu", json_array_size(exp),
                   json_array_size(act));
    for (size_t i = 0; i < json_array_size(exp); i++) {
      char w[512];
      snprintf(w, sizeof w, "%s/%zu", where, i);
      if (!match(json_array_get(exp, i), json_array_get(act, i), w, tol, m))
        return false;
    }
    return true;
  }
  if (!json_equal(exp, act)) {
    char *e = json_dumps(exp, JSON_ENCODE_ANY), *a = json_dumps(act, JSON_ENCODE_ANY);
    failf(m, where, "expected %s, got %s", e ? e : "?", a ? a : "?");
    free(e);
    free(a);
    return false;
  }
  return true;
}

/* Checks the RFC 9457 shape of a problem answer. */
static bool check_problem(json_t *body, int status, mismatch *m) {
  const char *type = json_string_value(json_object_get(body, "type"));
  if (!type || strncmp(type, "tag:nashgrid,2026:problem/", 26) != 0)
    return failf(m, "/type", "not a nashgrid problem type");
  if (!json_is_string(json_object_get(body, "title")) ||
      !json_is_string(json_object_get(body, "detail")))
    return failf(m, "", "a problem needs a title and a detail");
  if (json_integer_value(json_object_get(body, "status")) != status)
    return failf(m, "/status", "problem status differs from the HTTP status %d", status);
  json_t *errors = json_object_get(body, "errors");
  if (!json_is_array(errors))
    return failf(m, "/errors", "a problem needs an errors list");
  for (size_t i = 0; i < json_array_size(errors); i++) {
    json_t *e = json_array_get(errors, i);
    if (!json_is_string(json_object_get(e, "pointer")) ||
        !json_is_string(json_object_get(e, "message")))
      return failf(m, "/errors", "entry %zu lacks pointer or message", i);
  }
  return true;
}

/* How deep bases may chain (a case's base's base ...); deeper is taken for a loop. */
#define CASE_BASE_DEPTH 8

/* The request of case c, read from the file at path: its "request" (a new reference; NULL when it
 * has none), or for a case with a "base" the request of <base>.json in path's folder, resolved
 * the same way at depth + 1, with the case's "patch" merged in. Returns false, with the reason in
 * why (why_size bytes), for a base that is not a plain file name, cannot be read or is nested
 * beyond CASE_BASE_DEPTH, for a case with a base and a request or without a patch, and when
 * memory runs out. */
static bool case_request(const char *path, json_t *c, int depth, json_t **request, char *why,
                         size_t why_size) {
  *request = NULL;
  json_t *base = json_object_get(c, "base"), *patch = json_object_get(c, "patch");
  if (!base) {
    *request = json_incref(json_object_get(c, "request"));
    return true;
  }
  const char *name = json_string_value(base);
  if (!name || !name[0] || name[0] == '.' || strchr(name, '/') || strlen(name) > 200) {
    snprintf(why, why_size, "\"base\" must name a case file of the same folder, without .json");
    return false;
  }
  if (json_object_get(c, "request") || json_object_get(c, "request_text") || !patch) {
    snprintf(why, why_size, "a case with a base has a \"patch\" and no request");
    return false;
  }
  if (depth >= CASE_BASE_DEPTH) {
    snprintf(why, why_size, "bases nested deeper than %d (a loop?) at %s", CASE_BASE_DEPTH, name);
    return false;
  }
  const char *slash = strrchr(path, '/');
  int dir_len = slash ? (int)(slash - path) : 1;
  char base_path[4096];
  int n = snprintf(base_path, sizeof base_path, "%.*s/%s.json", dir_len, slash ? path : ".", name);
  if (n < 0 || (size_t)n >= sizeof base_path) {
    snprintf(why, why_size, "the path of base %s is too long", name);
    return false;
  }
  json_error_t jerr;
  json_t *bc = json_load_file(base_path, JSON_REJECT_DUPLICATES, &jerr);
  if (!bc) {
    if (jerr.line > 0)
      snprintf(why, why_size, "base %s: line %d: %s", name, jerr.line, jerr.text);
    else
      snprintf(why, why_size, "base %s: %s", name, jerr.text);
    return false;
  }
  json_t *base_request = NULL;
  bool ok = case_request(base_path, bc, depth + 1, &base_request, why, why_size);
  if (ok && !(*request = ng_test_merge_patch(base_request, patch))) {
    snprintf(why, why_size, "out of memory patching base %s", name);
    ok = false;
  }
  json_decref(base_request);
  json_decref(bc);
  return ok;
}

static void run_case(void **state) {
  const test_case *tc = *state;
  json_error_t jerr;
  json_t *c = json_load_file(tc->path, JSON_REJECT_DUPLICATES, &jerr);
  if (!c)
    fail_msg("%s: cannot parse the case file: line %d: %s", tc->name, jerr.line, jerr.text);
  const char *endpoint = json_string_value(json_object_get(c, "endpoint"));
  if (!endpoint)
    fail_msg("%s: the case has no endpoint", tc->name);
  ng_api_handler handler = handler_of(endpoint);
  if (!handler) {
    char shown[64];
    snprintf(shown, sizeof shown, "%s", endpoint);
    json_decref(c);
    fail_msg("%s: unknown endpoint \"%s\" (solve, matrix, assemble, simulate, sweeps, examples)",
             tc->name, shown);
  }
  ng_api_config cfg;
  ng_api_config_init(&cfg);
  ng_api_response out = {0, false, NULL};
  json_t *text = json_object_get(c, "request_text");
  if (json_is_string(text))
    ng_api_handle_body(handler, json_string_value(text), json_string_length(text), &cfg, &out);
  else {
    json_t *request;
    char why[512];
    if (!case_request(tc->path, c, 0, &request, why, sizeof why)) {
      json_decref(c);
      fail_msg("%s: %s", tc->name, why);
    }
    handler(request, &cfg, &out);
    json_decref(request);
  }

  int status = (int)json_integer_value(json_object_get(c, "status"));
  double tol = json_is_number(json_object_get(c, "tolerance"))
                   ? json_number_value(json_object_get(c, "tolerance"))
                   : 1e-9;
  const char *content = json_string_value(json_object_get(c, "content"));
  const char *pointer = json_string_value(json_object_get(c, "pointer"));
  mismatch m = {"", ""};
  bool ok = true;
  char *dump = out.body ? json_dumps(out.body, JSON_COMPACT) : NULL;
  if (out.status != status) {
    ok = failf(&m, "", "status %d, expected %d", out.status, status);
  } else if (!out.body) {
    ok = failf(&m, "", "no body");
  } else if ((status >= 400 || (content && strcmp(content, "problem") == 0)) &&
             (!out.problem || !check_problem(out.body, status, &m))) {
    if (!out.problem)
      failf(&m, "", "expected a problem+json answer");
    ok = false;
  } else if (pointer) {
    json_t *errors = json_object_get(out.body, "errors");
    bool found = false;
    for (size_t i = 0; i < json_array_size(errors) && !found; i++) {
      const char *ep = json_string_value(json_object_get(json_array_get(errors, i), "pointer"));
      found = ep && strcmp(ep, pointer) == 0;
    }
    if (!found)
      ok = failf(&m, "/errors", "no error with pointer \"%s\"", pointer);
  }
  json_t *expect = json_object_get(c, "expect");
  if (ok && expect)
    ok = match(expect, out.body, "", tol, &m);
  if (ok) {
    printf("ok   %s\n", tc->name);
  } else {
    printf("FAIL %s: at %s: %s\n     answer: %.2000s\n", tc->name, m.where, m.what,
           dump ? dump : "(none)");
  }
  free(dump);
  ng_api_response_clear(&out);
  json_decref(c);
  if (!ok)
    fail_msg("case %s failed", tc->name);
}

static int name_cmp(const void *a, const void *b) {
  return strcmp(((const test_case *)a)->name, ((const test_case *)b)->name);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: %s CASES_DIR\n", argv[0]);
    return 2;
  }
  DIR *dir = opendir(argv[1]);
  if (!dir) {
    fprintf(stderr, "%s: cannot open %s\n", argv[0], argv[1]);
    return 2;
  }
  size_t n = 0, cap = 0;
  test_case *cases = NULL;
  struct dirent *e;
  while ((e = readdir(dir))) {
    size_t len = strlen(e->d_name);
    if (len < 6 || strcmp(e->d_name + len - 5, ".json") != 0 || len - 5 >= sizeof cases->name)
      continue;
    if (n == cap) {
      cap = cap ? 2 * cap : 64;
      test_case *grown = realloc(cases, cap * sizeof *cases);
      if (!grown) {
        fprintf(stderr, "out of memory\n");
        return 2;
      }
      cases = grown;
    }
    snprintf(cases[n].name, sizeof cases[n].name, "%.*s", (int)(len - 5), e->d_name);
    snprintf(cases[n].path, sizeof cases[n].path, "%s/%s", argv[1], e->d_name);
    n++;
  }
  closedir(dir);
  if (n == 0) {
    fprintf(stderr, "%s: no cases in %s\n", argv[0], argv[1]);
    return 2;
  }
  qsort(cases, n, sizeof *cases, name_cmp);
  struct CMUnitTest *tests = calloc(n, sizeof *tests);
  if (!tests)
    return 2;
  for (size_t i = 0; i < n; i++) {
    tests[i].name = cases[i].name;
    tests[i].test_func = run_case;
    tests[i].initial_state = &cases[i];
  }
  int rc = _cmocka_run_group_tests("api_cases", tests, n, NULL, NULL);
  free(tests);
  free(cases);
  return rc;
}
