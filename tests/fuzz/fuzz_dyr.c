/* fuzz_dyr.c: the libFuzzer harness of the PSS/E .dyr reader (core/io/dyr.c): arbitrary bytes in,
 * and what comes out must keep the reader's contract, or the input is reported (abort). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/dyr.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void broken(const char *why, long line) {
  fprintf(stderr, "fuzz_dyr: %s (line %ld)\n", why, line);
  abort();
}

/* Messages end up in JSON answers: printable ASCII, NUL-terminated within their buffer. */
static void check_text(const char *s, size_t size, const char *what) {
  size_t n = strnlen(s, size);
  if (n == size)
    broken(what, -1);
  for (size_t i = 0; i < n; i++)
    if ((unsigned char)s[i] < 0x20 || (unsigned char)s[i] > 0x7e)
      broken(what, -1);
}

static void check_machine(const ng_dyr_machine *m, long prev_line, long n_lines) {
  size_t id_len = strnlen(m->id, sizeof m->id);
  if (m->bus < 1 || id_len == 0 || id_len > NG_DYR_ID_MAX)
    broken("bus or id out of range", m->line);
  for (size_t i = 0; i < id_len; i++)
    if (m->id[i] < 0x21 || m->id[i] > 0x7e || (m->id[i] >= 'a' && m->id[i] <= 'z'))
      broken("id not printable upper-case ASCII", m->line);
  if (m->n_cons != ng_dyr_model_n_cons(m->model) || m->n_cons == 0)
    broken("constant count of the model", m->line);
  if (!(m->h_s >= 0.0) || !isfinite(m->h_s) || !isfinite(m->d_pu))
    broken("H or D", m->line);
  if (m->has_xd_transient != (m->model != NG_DYR_GENCLS))
    broken("X'd presence", m->line);
  for (size_t k = 0; k < m->n_cons; k++)
    if (!isfinite(m->cons[k]))
      broken("non-finite constant", m->line);
  if (m->line < 1 || m->line < prev_line || m->line > n_lines)
    broken("record line", m->line);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *s = (const char *)data;
  long n_lines = 1;
  for (size_t i = 0; i < size; i++)
    n_lines += s[i] == '\n';
  ng_dyr d;
  ng_io_warnings w = {0};
  ng_error err;
  ng_error_init(&err);
  int rc = ng_dyr_read(s, size, &d, &w, &err);
  if (rc == NG_OK) {
    if (err.code != NG_OK)
      broken("an error set on success", err.line);
    long prev = 1;
    for (size_t i = 0; i < d.n_machines; i++) {
      check_machine(&d.machines[i], prev, n_lines);
      prev = d.machines[i].line;
    }
  } else {
    if ((rc != NG_EINVAL && rc != NG_ENOMEM) || err.code != rc || err.pointer[0] != '\0')
      broken("error code or pointer", err.line);
    if (d.machines || d.n_machines)
      broken("machines left after an error", err.line);
    if (rc == NG_EINVAL && (err.line < 1 || err.line > n_lines))
      broken("error line", err.line);
    check_text(err.message, sizeof err.message, "error message");
  }
  if (w.n > NG_IO_WARNINGS_KEPT)
    broken("unbounded warnings", -1);
  for (size_t i = 0; i < w.n; i++) {
    if (w.items[i].line < 0 || w.items[i].line > n_lines)
      broken("warning line", w.items[i].line);
    check_text(w.items[i].message, sizeof w.items[i].message, "warning message");
  }
  ng_dyr_free(&d);
  ng_io_warnings_free(&w);
  return 0;
}
