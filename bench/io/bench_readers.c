/* bench_readers.c: parse times of the largest shared MATPOWER and Matgas files (the scanner
 * alone, then the whole reader), median and minimum of REPS runs after 5 warm-up runs. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/clock.h"
#include "datafile.h"
#include "io/matgas.h"
#include "io/matpower.h"
#include "io/mfile.h"

#define REPS 51

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

typedef enum { SCAN, MATPOWER, MATGAS } what;

/* One parse of text by the scanner or a reader; false on error (printed). */
static bool parse_once(what w, const char *text, size_t len) {
  ng_error err;
  ng_error_init(&err);
  int rc;
  if (w == SCAN) {
    ng_mfile m;
    rc = ng_mfile_parse(text, len, &m, NULL, &err);
    ng_mfile_free(&m);
  } else if (w == MATPOWER) {
    ng_matpower_case c;
    rc = ng_matpower_parse(text, len, &c, NULL, &err);
    ng_matpower_free(&c);
  } else {
    ng_matgas_case c;
    rc = ng_matgas_parse(text, len, &c, NULL, &err);
    ng_matgas_free(&c);
  }
  if (rc != NG_OK)
    fprintf(stderr, "line %ld: %s\n", err.line, err.message);
  return rc == NG_OK;
}

static bool bench(const char *relpath, what reader, const char *label) {
  size_t len;
  char *text = ng_test_read_data(relpath, &len);
  if (!text)
    return false;
  const what kinds[2] = {SCAN, reader};
  for (int k = 0; k < 2; k++) {
    double ms[REPS];
    /* warm-up runs: the first parses pay for fresh heap pages (glibc raises its mmap threshold
     * after the first large free), which the later ones do not */
    for (int i = 0; i < 5; i++)
      if (!parse_once(kinds[k], text, len)) {
        free(text);
        return false;
      }
    for (int i = 0; i < REPS; i++) {
      double t0 = ng_clock_s();
      if (!parse_once(kinds[k], text, len)) {
        free(text);
        return false;
      }
      ms[i] = (ng_clock_s() - t0) * 1e3;
    }
    qsort(ms, REPS, sizeof *ms, cmp_double);
    printf("%-26s %-9s %8zu bytes  median %7.2f ms  min %7.2f ms  (%.0f MB/s)\n", relpath,
           k == 0 ? "mfile" : label, len, ms[REPS / 2], ms[0], len / ms[REPS / 2] / 1e3);
  }
  free(text);
  return true;
}

int main(void) {
  bool ok = bench("power/case_ACTIVSg2000.m", MATPOWER, "matpower") &&
            bench("gas/gaslib-582-G.m", MATGAS, "matgas");
  return ok ? 0 : 1;
}
