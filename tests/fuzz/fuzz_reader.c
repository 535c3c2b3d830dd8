/* fuzz_reader.c: the libFuzzer entry point for one reader of network files (core/io), chosen at
 * build time: NG_FUZZ_READER_MFILE (the MATLAB scanner), NG_FUZZ_READER_MATPOWER or
 * NG_FUZZ_READER_MATGAS. The input is the file's text. Besides the sanitizers' findings, a result
 * that breaks the reader's contract aborts: an error without its code, message or a line inside
 * the input, or a case whose rows, lines or references are inconsistent. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/matgas.h"
#include "io/matpower.h"
#include "io/mfile.h"

#if defined(NG_FUZZ_READER_MFILE) + defined(NG_FUZZ_READER_MATPOWER) +                             \
        defined(NG_FUZZ_READER_MATGAS) !=                                                          \
    1
#error "define exactly one of NG_FUZZ_READER_MFILE, NG_FUZZ_READER_MATPOWER, NG_FUZZ_READER_MATGAS"
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void broken(const char *what, long value) {
  fprintf(stderr, "fuzz_reader: %s (%ld)\n", what, value);
  abort();
}

static long count_lines(const char *text, size_t len) {
  long n = 1;
  for (size_t i = 0; i < len; i++)
    n += text[i] == '\n';
  return n;
}

static void check_line(long line, long lines, bool zero_ok) {
  if (line > lines || line < (zero_ok ? 0 : 1))
    broken("a line outside the input", line);
}

static void check_error(int rc, const ng_error *err, long lines) {
  if (err->code != rc || err->message[0] == '\0' || err->pointer[0] != '\0')
    broken("an error without its code, message or empty pointer", rc);
  check_line(err->line, lines, true);
}

#if defined(NG_FUZZ_READER_MFILE)
static void run(const char *text, size_t len, long lines, ng_io_warnings *w, ng_error *err) {
  ng_mfile m;
  int rc = ng_mfile_parse(text, len, &m, w, err);
  if (rc != NG_OK) {
    check_error(rc, err, lines);
    if (m.n != 0 || m.values)
      broken("values left after an error", (long)m.n);
    return;
  }
  for (size_t i = 0; i < m.n; i++) {
    const ng_mfile_value *v = &m.values[i];
    check_line(v->line, lines, false);
    if (ng_mfile_find(&m, v->name) != v)
      broken("a name found at another value", (long)i);
    if (v->kind == NG_MFILE_STRING && strlen(v->text) > len)
      broken("a string longer than the input", (long)i);
    if (v->kind != NG_MFILE_MATRIX && v->kind != NG_MFILE_CELL)
      continue;
    if ((v->rows == 0) != (v->cols == 0))
      broken("a table with rows but no columns", (long)v->rows);
    for (size_t r = 0; r < v->rows; r++) {
      check_line(v->row_lines[r], lines, false);
      if (r > 0 && v->row_lines[r] < v->row_lines[r - 1])
        broken("row lines going back", v->row_lines[r]);
      for (size_t c = 0; c < v->cols; c++) {
        const ng_mfile_entry *e = ng_mfile_at(v, r, c);
        if (!e || (e->text && strlen(e->text) > len))
          broken("an entry out of reach", (long)c);
      }
    }
    if (v->n_column_names > 0 && v->rows > 0 && v->n_column_names != v->cols)
      broken("column names that do not match the columns", (long)v->n_column_names);
  }
  ng_mfile_free(&m);
}
#elif defined(NG_FUZZ_READER_MATPOWER)
static void run(const char *text, size_t len, long lines, ng_io_warnings *w, ng_error *err) {
  ng_matpower_case c;
  int rc = ng_matpower_parse(text, len, &c, w, err);
  if (rc != NG_OK) {
    check_error(rc, err, lines);
    if (c.bus || c.n_bus)
      broken("buses left after an error", (long)c.n_bus);
    return;
  }
  if (c.n_bus == 0 || c.ref_bus >= c.n_bus || c.bus[c.ref_bus].type != NG_MATPOWER_REF)
    broken("no reference bus in a case read", (long)c.n_bus);
  for (size_t i = 0; i < c.n_bus; i++) {
    check_line(c.bus[i].line, lines, false);
    if (c.bus[i].id <= 0 || ng_matpower_bus_index(&c, c.bus[i].id) != i)
      broken("a bus id that does not find its bus", c.bus[i].id);
  }
  for (size_t i = 0; i < c.n_gen; i++)
    if (ng_matpower_bus_index(&c, c.gen[i].bus) == SIZE_MAX)
      broken("a generator on no bus", c.gen[i].bus);
  for (size_t i = 0; i < c.n_branch; i++) {
    check_line(c.branch[i].line, lines, false);
    if (ng_matpower_bus_index(&c, c.branch[i].f_bus) == SIZE_MAX ||
        ng_matpower_bus_index(&c, c.branch[i].t_bus) == SIZE_MAX)
      broken("a branch to no bus", (long)i);
  }
  if (c.n_gencost != 0 && c.n_gencost != c.n_gen)
    broken("gencost rows that do not match the generators", (long)c.n_gencost);
  ng_matpower_free(&c);
}
#else
static void run(const char *text, size_t len, long lines, ng_io_warnings *w, ng_error *err) {
  ng_matgas_case c;
  int rc = ng_matgas_parse(text, len, &c, w, err);
  if (rc != NG_OK) {
    check_error(rc, err, lines);
    if (c.table[NG_MATGAS_JUNCTION].present)
      broken("tables left after an error", 0);
    return;
  }
  for (int k = 0; k < NG_MATGAS_KINDS; k++) {
    const ng_matgas_table *t = &c.table[k];
    for (size_t i = 0; i < t->rows; i++) {
      check_line(t->lines[i], lines, false);
      const long *refs[3] = {t->fr_junction, t->to_junction, t->junction};
      for (int a = 0; a < 3; a++)
        if (refs[a] && ng_matgas_junction_index(&c, refs[a][i]) == SIZE_MAX)
          broken("a reference to no junction", refs[a][i]);
      for (size_t j = 0; j < t->ncols; j++)
        if (t->cols[j].text && t->cols[j].text[i] && strlen(t->cols[j].text[i]) > len)
          broken("a text entry longer than the input", (long)j);
    }
  }
  ng_matgas_free(&c);
}
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *text = (const char *)data;
  ng_io_warnings w;
  memset(&w, 0, sizeof w);
  ng_error err;
  ng_error_init(&err);
  long lines = count_lines(text, size);
  run(text, size, lines, &w, &err);
  for (size_t i = 0; i < w.n; i++)
    check_line(w.items[i].line, lines, true);
  ng_io_warnings_free(&w);
  return 0;
}
