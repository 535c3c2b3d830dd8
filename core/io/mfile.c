/* mfile.c: a one-pass scanner of the MATLAB subset of MATPOWER and Matgas case files. */
#include "io/mfile.h"

#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/alloc.h"

/* Storage of names and strings: blocks that never move, freed together. */
struct ng_mfile_block {
  struct ng_mfile_block *next;
  size_t used, cap;
  char data[];
};

#define BLOCK_MIN ((size_t)64 << 10)

static char *arena_alloc(ng_mfile *m, size_t n) {
  struct ng_mfile_block *b = m->arena;
  if (!b || b->cap - b->used < n) {
    size_t cap = n > BLOCK_MIN ? n : BLOCK_MIN, bytes;
    if (!ng_size_add(sizeof *b, cap, &bytes))
      return NULL;
    b = malloc(bytes);
    if (!b)
      return NULL;
    b->next = m->arena;
    b->used = 0;
    b->cap = cap;
    m->arena = b;
  }
  char *at = b->data + b->used;
  b->used += n;
  return at;
}

static char *arena_strndup(ng_mfile *m, const char *s, size_t n) {
  char *copy = n < SIZE_MAX ? arena_alloc(m, n + 1) : NULL;
  if (!copy)
    return NULL;
  memcpy(copy, s, n);
  copy[n] = '\0';
  return copy;
}

/* Grows *items (of *cap elements of size bytes) to hold at least need elements. */
static bool grow(void **items, size_t *cap, size_t need, size_t size) {
  if (need <= *cap)
    return true;
  size_t cap2 = *cap ? *cap : 16;
  while (cap2 < need) {
    if (!ng_size_mul(cap2, 2, &cap2))
      return false;
  }
  size_t bytes;
  if (!ng_size_mul(cap2, size, &bytes))
    return false;
  void *p = realloc(*items, bytes);
  if (!p)
    return false;
  *items = p;
  *cap = cap2;
  return true;
}

typedef struct parser {
  const char *s;
  size_t len, pos;
  long line;
  ng_mfile *m;
  ng_io_warnings *w;
  ng_error *err;
  /* the names of the last %column_names% line, waiting for their table */
  const char **pending;
  size_t n_pending, cap_pending;
  long pending_line;
} parser;

int ng_mfile_fail(ng_error *err, long line, const char *fmt, ...) {
  char msg[NG_MESSAGE_MAX];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return ng_error_set_line(err, NG_EINVAL, "", line, "%s", msg);
}

void ng_mfile_warn(ng_io_warnings *w, long line, const char *fmt, ...) {
  if (!w)
    return;
  char msg[NG_IO_WARNING_MAX];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  ng_io_warn(w, line, "%s", msg);
}

static int oom(parser *p) {
  return ng_error_set_line(p->err, NG_ENOMEM, "", p->line, "out of memory reading the file");
}

static bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

static bool is_ident_start(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}

static bool is_ident_char(char c) {
  return is_ident_start(c) || (c >= '0' && c <= '9');
}

static bool at_continuation(const parser *p) {
  return p->len - p->pos >= 3 && p->s[p->pos] == '.' && p->s[p->pos + 1] == '.' &&
         p->s[p->pos + 2] == '.';
}

/* Moves to the newline ending the current line (or the end of input), not past it. */
static void skip_to_eol(parser *p) {
  const char *nl = memchr(p->s + p->pos, '\n', p->len - p->pos);
  p->pos = nl ? (size_t)(nl - p->s) : p->len;
}

/* Skips blanks and `...` continuations (the rest of the line and its newline). */
static void skip_blanks(parser *p) {
  while (p->pos < p->len) {
    if (is_blank(p->s[p->pos])) {
      p->pos++;
    } else if (at_continuation(p)) {
      skip_to_eol(p);
      if (p->pos < p->len) {
        p->pos++;
        p->line++;
      }
    } else {
      break;
    }
  }
}

/* [*b, *e) is the line holding pos without its leading and trailing blanks. */
static void line_trimmed(const parser *p, size_t pos, size_t *b, size_t *e) {
  size_t start = pos, end = pos;
  while (start > 0 && p->s[start - 1] != '\n')
    start--;
  while (end < p->len && p->s[end] != '\n')
    end++;
  while (start < end && is_blank(p->s[start]))
    start++;
  while (end > start && is_blank(p->s[end - 1]))
    end--;
  *b = start;
  *e = end;
}

static bool line_is(const parser *p, size_t pos, const char *what) {
  size_t b, e, n = strlen(what);
  line_trimmed(p, pos, &b, &e);
  return e - b == n && memcmp(p->s + b, what, n) == 0;
}

/* A block comment: from a line "%{" to the matching line "%}" (nested), pos at the '%' of the
 * opening line; ends on the newline of the closing line. */
static int skip_block_comment(parser *p) {
  long open_line = p->line;
  size_t depth = 0;
  for (;;) {
    if (line_is(p, p->pos, "%{"))
      depth++;
    else if (line_is(p, p->pos, "%}"))
      depth--;
    skip_to_eol(p);
    if (depth == 0)
      return NG_OK;
    if (p->pos >= p->len)
      return ng_mfile_fail(p->err, open_line, "block comment %s is not closed", "%{");
    p->pos++;
    p->line++;
  }
}

static void drop_pending(parser *p, const char *why) {
  if (p->n_pending > 0)
    ng_mfile_warn(p->w, p->pending_line, "column names ignored: %s", why);
  p->n_pending = 0;
}

static int cmp_names(const void *a, const void *b) {
  return strcmp(*(const char *const *)a, *(const char *const *)b);
}

/* Reads the names of a %column_names% comment; pos at its '%', ends at the newline. */
static int read_column_names(parser *p) {
  drop_pending(p, "another %column_names% line follows before any table");
  p->pending_line = p->line;
  p->pos += strlen("%column_names%");
  for (;;) {
    while (p->pos < p->len && is_blank(p->s[p->pos]))
      p->pos++;
    if (p->pos >= p->len || p->s[p->pos] == '\n')
      break;
    size_t start = p->pos;
    while (p->pos < p->len && !is_blank(p->s[p->pos]) && p->s[p->pos] != '\n')
      p->pos++;
    size_t n = p->pos - start;
    if (n >= NG_MFILE_NAME_MAX)
      return ng_mfile_fail(p->err, p->line, "a column name is longer than %s characters", "127");
    if (!grow((void **)&p->pending, &p->cap_pending, p->n_pending + 1, sizeof *p->pending))
      return oom(p);
    const char *name = arena_strndup(p->m, p->s + start, n);
    if (!name)
      return oom(p);
    p->pending[p->n_pending++] = name;
  }
  if (p->n_pending == 0)
    return ng_mfile_fail(p->err, p->line, "%s line without names", "%column_names%");
  const char **sorted = ng_calloc(p->n_pending, sizeof *sorted);
  if (!sorted)
    return oom(p);
  memcpy(sorted, p->pending, p->n_pending * sizeof *sorted);
  qsort(sorted, p->n_pending, sizeof *sorted, cmp_names);
  int rc = NG_OK;
  for (size_t i = 1; i < p->n_pending && rc == NG_OK; i++)
    if (strcmp(sorted[i - 1], sorted[i]) == 0)
      rc = ng_mfile_fail(p->err, p->line, "column name \"%s\" appears twice", sorted[i]);
  free(sorted);
  return rc;
}

/* A comment at statement level, pos at '%': a block comment, a %column_names% line, or the
 * rest of the line. */
static int comment(parser *p) {
  if (line_is(p, p->pos, "%{"))
    return skip_block_comment(p);
  if (p->len - p->pos >= 14 && memcmp(p->s + p->pos, "%column_names%", 14) == 0)
    return read_column_names(p);
  skip_to_eol(p);
  return NG_OK;
}

/* A quoted string, pos at the quote (' or "); a doubled quote stands for itself. */
static int read_string(parser *p, const char **out) {
  char q = p->s[p->pos];
  size_t i = p->pos + 1, n = 0;
  for (;;) {
    if (i >= p->len || p->s[i] == '\n')
      return ng_mfile_fail(p->err, p->line, "string is not closed on its line (missing %s)",
                           q == '\'' ? "'" : "\"");
    if (p->s[i] == q) {
      if (i + 1 < p->len && p->s[i + 1] == q) {
        i += 2;
        n++;
        continue;
      }
      break;
    }
    i++;
    n++;
  }
  char *text = arena_alloc(p->m, n + 1);
  if (!text)
    return oom(p);
  size_t k = 0;
  for (size_t j = p->pos + 1; j < i; j++) {
    text[k++] = p->s[j];
    if (p->s[j] == q)
      j++;
  }
  text[k] = '\0';
  p->pos = i + 1;
  *out = text;
  return NG_OK;
}

static bool is_separator(const parser *p) {
  char c = p->s[p->pos];
  return is_blank(c) || c == '\n' || c == ',' || c == ';' || c == '%' || c == '[' || c == ']' ||
         c == '{' || c == '}' || c == '\'' || c == '"' || c == '=' || at_continuation(p);
}

static bool token_is(const char *t, size_t n, const char *what) {
  return n == strlen(what) && memcmp(t, what, n) == 0;
}

/* A number token: a decimal (ng_io_parse_double) or Inf/NaN with an optional sign. */
static int read_number(parser *p, double *out) {
  size_t start = p->pos;
  while (p->pos < p->len && !is_separator(p))
    p->pos++;
  const char *t = p->s + start;
  size_t n = p->pos - start;
  if (n == 0) {
    char what[2] = {p->pos < p->len ? p->s[p->pos] : ' ', '\0'};
    return ng_mfile_fail(p->err, p->line, "expected a value, found '%s'", what);
  }
  if (ng_io_parse_double(t, n, out))
    return NG_OK;
  double sign = 1.0;
  const char *u = t;
  size_t un = n;
  if (un > 1 && (u[0] == '-' || u[0] == '+')) {
    sign = u[0] == '-' ? -1.0 : 1.0;
    u++;
    un--;
  }
  if (token_is(u, un, "Inf") || token_is(u, un, "inf")) {
    *out = sign * INFINITY;
    return NG_OK;
  }
  if (token_is(u, un, "NaN") || token_is(u, un, "nan")) {
    *out = NAN;
    return NG_OK;
  }
  bool numeric = true;
  for (size_t i = 0; i < n; i++)
    if (!strchr("0123456789.eE+-", t[i]))
      numeric = false;
  char shown[48];
  size_t k = n < 40 ? n : 40;
  memcpy(shown, t, k);
  strcpy(shown + k, n > 40 ? "..." : "");
  if (numeric)
    return ng_mfile_fail(p->err, p->line,
                         "number '%s' is malformed, out of range or longer than 63 characters",
                         shown);
  return ng_mfile_fail(p->err, p->line, "'%s' is not a number", shown);
}

/* A matrix [...] or cell array {...}, pos at the opening bracket. */
static int read_table(parser *p, ng_mfile_value *v) {
  char open = p->s[p->pos], close = open == '[' ? ']' : '}';
  long open_line = p->line, row_line = 0;
  size_t cap = 0, cap_rows = 0, n = 0, in_row = 0, cols = 0, rows = 0;
  bool after_comma = false;
  ng_mfile_entry *entries = NULL;
  long *row_lines = NULL;
  int rc = NG_OK;
  p->pos++;
  for (;;) {
    if (p->pos >= p->len) {
      char what[2] = {open, '\0'};
      rc = ng_error_set_line(p->err, NG_EINVAL, "", open_line,
                             "%s opened at line %ld is not closed before the end of the file", what,
                             open_line);
      goto fail;
    }
    char c = p->s[p->pos];
    if (is_blank(c)) {
      p->pos++;
      continue;
    }
    if (at_continuation(p)) {
      skip_to_eol(p);
      if (p->pos < p->len) {
        p->pos++;
        p->line++;
      }
      continue;
    }
    if (c == '%') {
      skip_to_eol(p);
      continue;
    }
    if (c == '\n' || c == ';' || c == close) {
      if (in_row > 0) {
        if (rows == 0) {
          cols = in_row;
        } else if (in_row != cols) {
          rc = ng_error_set_line(p->err, NG_EINVAL, "", row_line,
                                 "ragged row: %zu entries where the rows above have %zu", in_row,
                                 cols);
          goto fail;
        }
        if (!grow((void **)&row_lines, &cap_rows, rows + 1, sizeof *row_lines)) {
          rc = oom(p);
          goto fail;
        }
        row_lines[rows++] = row_line;
      }
      in_row = 0;
      after_comma = false;
      p->pos++;
      if (c == '\n')
        p->line++;
      if (c == close)
        break;
      continue;
    }
    if (c == ',') {
      if (in_row == 0 || after_comma) {
        rc = ng_mfile_fail(p->err, p->line, "empty entry before '%s'", ",");
        goto fail;
      }
      after_comma = true;
      p->pos++;
      continue;
    }
    if (c == '[' || c == '{' || c == ']' || c == '}') {
      char what[2] = {c, '\0'};
      rc = ng_mfile_fail(p->err, p->line,
                         "unexpected '%s' in a matrix or cell array (nesting is not supported)",
                         what);
      goto fail;
    }
    if (!grow((void **)&entries, &cap, n + 1, sizeof *entries)) {
      rc = oom(p);
      goto fail;
    }
    ng_mfile_entry *e = &entries[n];
    e->number = 0.0;
    e->text = NULL;
    if (c == '\'' || c == '"')
      rc = read_string(p, &e->text);
    else
      rc = read_number(p, &e->number);
    if (rc != NG_OK)
      goto fail;
    if (in_row == 0)
      row_line = p->line;
    n++;
    in_row++;
    after_comma = false;
  }
  v->kind = open == '[' ? NG_MFILE_MATRIX : NG_MFILE_CELL;
  v->rows = rows;
  v->cols = rows > 0 ? cols : 0;
  v->entries = entries;
  v->row_lines = row_lines;
  return NG_OK;
fail:
  free(entries);
  free(row_lines);
  return rc;
}

/* After a value or keyword: only blanks, a comment or a statement end may follow. */
static int statement_end(parser *p, const char *name) {
  skip_blanks(p);
  if (p->pos >= p->len)
    return NG_OK;
  char c = p->s[p->pos];
  if (c == ';' || c == ',' || c == '\n' || c == '%')
    return NG_OK;
  return ng_mfile_fail(p->err, p->line, "unexpected text after %s (one value per assignment)",
                       name);
}

/* The header `function out = name`, pos after the keyword. */
static int header(parser *p, long line) {
  if (p->m->function_name)
    return ng_mfile_fail(p->err, line, "a second %s header", "function");
  if (p->m->n > 0)
    return ng_mfile_fail(p->err, line, "the %s header comes after assignments", "function");
  skip_blanks(p);
  size_t start = p->pos;
  if (p->pos < p->len && p->s[p->pos] == '[') {
    while (p->pos < p->len && p->s[p->pos] != ']' && p->s[p->pos] != '\n')
      p->pos++;
    if (p->pos >= p->len || p->s[p->pos] != ']')
      return ng_mfile_fail(p->err, line, "the outputs of the %s header are not closed by ']'",
                           "function");
    p->pos++;
  } else {
    while (p->pos < p->len && is_ident_char(p->s[p->pos]))
      p->pos++;
  }
  size_t out_end = p->pos;
  skip_blanks(p);
  if (out_end == start || p->pos >= p->len || p->s[p->pos] != '=')
    return ng_mfile_fail(p->err, line, "expected `function <output> = <name>`");
  if (out_end - start >= NG_MFILE_NAME_MAX)
    return ng_mfile_fail(p->err, line,
                         "the output of the function header is longer than %s characters", "127");
  p->m->output = arena_strndup(p->m, p->s + start, out_end - start);
  if (!p->m->output)
    return oom(p);
  p->pos++;
  skip_blanks(p);
  if (p->pos < p->len && (p->s[p->pos] == '\'' || p->s[p->pos] == '"')) {
    int rc = read_string(p, &p->m->function_name);
    if (rc != NG_OK)
      return rc;
  } else {
    size_t b = p->pos;
    while (p->pos < p->len && p->s[p->pos] != '\n' && p->s[p->pos] != '%' && p->s[p->pos] != ';')
      p->pos++;
    size_t e = p->pos;
    while (e > b && is_blank(p->s[e - 1]))
      e--;
    if (e == b)
      return ng_mfile_fail(p->err, line, "the function header names no %s", "function");
    p->m->function_name = arena_strndup(p->m, p->s + b, e - b);
    if (!p->m->function_name)
      return oom(p);
  }
  p->m->function_line = line;
  return statement_end(p, "the function header");
}

/* An assignment, pos after the name. */
static int assignment(parser *p, const char *name, long line) {
  skip_blanks(p);
  if (p->pos >= p->len || p->s[p->pos] != '=' || (p->pos + 1 < p->len && p->s[p->pos + 1] == '='))
    return ng_mfile_fail(p->err, line,
                         "expected '=' after %s (only assignments `name = value` are read)", name);
  p->pos++;
  skip_blanks(p);
  if (!grow((void **)&p->m->values, &p->m->cap, p->m->n + 1, sizeof *p->m->values))
    return oom(p);
  ng_mfile_value *v = &p->m->values[p->m->n];
  memset(v, 0, sizeof *v);
  v->name = name;
  v->line = line;
  int rc;
  char c = p->pos < p->len ? p->s[p->pos] : '\n';
  if (c == '[' || c == '{') {
    rc = read_table(p, v);
  } else if (c == '\'' || c == '"') {
    v->kind = NG_MFILE_STRING;
    rc = read_string(p, &v->text);
  } else if (c == '\n' || c == ';' || c == ',' || c == '%') {
    rc = ng_mfile_fail(p->err, line, "%s has no value", name);
  } else {
    v->kind = NG_MFILE_NUMBER;
    rc = read_number(p, &v->number);
  }
  if (rc != NG_OK)
    return rc;
  p->m->n++; /* owned by m from here on */
  if (p->n_pending > 0) {
    if (v->kind != NG_MFILE_MATRIX && v->kind != NG_MFILE_CELL) {
      drop_pending(p, "the next assignment is no table");
    } else if (v->rows > 0 && p->n_pending != v->cols) {
      return ng_error_set_line(p->err, NG_EINVAL, "", p->pending_line,
                               "%zu column names for %s, a table of %zu columns", p->n_pending,
                               name, v->cols);
    } else {
      v->column_names = p->pending;
      v->n_column_names = p->n_pending;
      v->column_names_line = p->pending_line;
      p->pending = NULL;
      p->n_pending = p->cap_pending = 0;
    }
  }
  return statement_end(p, name);
}

/* A statement starting with an identifier, pos at its first character. */
static int statement(parser *p) {
  long line = p->line;
  size_t start = p->pos;
  for (;;) {
    while (p->pos < p->len && is_ident_char(p->s[p->pos]))
      p->pos++;
    if (p->len - p->pos >= 2 && p->s[p->pos] == '.' && is_ident_start(p->s[p->pos + 1]))
      p->pos++;
    else
      break;
  }
  size_t n = p->pos - start;
  if (n >= NG_MFILE_NAME_MAX)
    return ng_mfile_fail(p->err, line, "a name is longer than %s characters", "127");
  const char *t = p->s + start;
  if (token_is(t, n, "function"))
    return header(p, line);
  if (token_is(t, n, "end") || token_is(t, n, "return"))
    return statement_end(p, "end");
  const char *name = arena_strndup(p->m, t, n);
  if (!name)
    return oom(p);
  return assignment(p, name, line);
}

static int cmp_values(const void *a, const void *b) {
  const ng_mfile_value *x = *(const ng_mfile_value *const *)a;
  const ng_mfile_value *y = *(const ng_mfile_value *const *)b;
  int c = strcmp(x->name, y->name);
  return c ? c : (x->line > y->line) - (x->line < y->line);
}

/* A name assigned twice is an error at its second assignment. */
static int check_repeats(parser *p) {
  ng_mfile *m = p->m;
  if (m->n < 2)
    return NG_OK;
  const ng_mfile_value **sorted = ng_calloc(m->n, sizeof *sorted);
  if (!sorted)
    return oom(p);
  for (size_t i = 0; i < m->n; i++)
    sorted[i] = &m->values[i];
  qsort(sorted, m->n, sizeof *sorted, cmp_values);
  int rc = NG_OK;
  for (size_t i = 1; i < m->n && rc == NG_OK; i++)
    if (strcmp(sorted[i - 1]->name, sorted[i]->name) == 0)
      rc = ng_error_set_line(p->err, NG_EINVAL, "", sorted[i]->line,
                             "%s is assigned twice (first at line %ld)", sorted[i]->name,
                             sorted[i - 1]->line);
  free(sorted);
  return rc;
}

static int parse(parser *p) {
  while (p->pos < p->len) {
    skip_blanks(p);
    if (p->pos >= p->len)
      break;
    char c = p->s[p->pos];
    int rc = NG_OK;
    if (c == '\n') {
      p->pos++;
      p->line++;
    } else if (c == ';' || c == ',') {
      p->pos++;
    } else if (c == '%') {
      rc = comment(p);
    } else if (is_ident_start(c)) {
      rc = statement(p);
    } else {
      char what[2] = {c, '\0'};
      if ((unsigned char)c < 0x20 || (unsigned char)c >= 0x7f)
        return ng_mfile_fail(p->err, p->line, "unexpected byte (not a printable character)");
      rc = ng_mfile_fail(p->err, p->line, "unexpected '%s' where a statement should start", what);
    }
    if (rc != NG_OK)
      return rc;
  }
  drop_pending(p, "no table follows them");
  return check_repeats(p);
}

int ng_mfile_parse(const char *text, size_t len, ng_mfile *out, ng_io_warnings *warnings,
                   ng_error *err) {
  memset(out, 0, sizeof *out);
  if (len > NG_MFILE_MAX_BYTES)
    return ng_error_set_line(err, NG_ETOOBIG, "", 0, "the file is larger than %zu bytes",
                             NG_MFILE_MAX_BYTES);
  if (len > 0 && !text)
    return ng_error_set_line(err, NG_EINVAL, "", 0, "no text");
  parser p = {.s = text, .len = len, .line = 1, .m = out, .w = warnings, .err = err};
  int rc = parse(&p);
  free(p.pending);
  if (rc != NG_OK)
    ng_mfile_free(out);
  return rc;
}

const ng_mfile_value *ng_mfile_find(const ng_mfile *m, const char *name) {
  for (size_t i = 0; i < m->n; i++)
    if (strcmp(m->values[i].name, name) == 0)
      return &m->values[i];
  return NULL;
}

const ng_mfile_entry *ng_mfile_at(const ng_mfile_value *v, size_t row, size_t col) {
  if ((v->kind != NG_MFILE_MATRIX && v->kind != NG_MFILE_CELL) || row >= v->rows || col >= v->cols)
    return NULL;
  return &v->entries[row * v->cols + col];
}

size_t ng_mfile_column(const ng_mfile_value *v, const char *name) {
  for (size_t j = 0; j < v->n_column_names; j++)
    if (strcmp(v->column_names[j], name) == 0)
      return j;
  return SIZE_MAX;
}

int ng_mfile_number(const ng_mfile_value *v, size_t row, size_t col, const char *what, double *out,
                    ng_error *err) {
  const ng_mfile_entry *e = ng_mfile_at(v, row, col);
  long line = row < v->rows ? v->row_lines[row] : v->line;
  if (!e)
    return ng_error_set_line(err, NG_EINVAL, "", line, "%s row %zu has no column %zu (%s)", v->name,
                             row + 1, col + 1, what);
  if (e->text)
    return ng_error_set_line(err, NG_EINVAL, "", line,
                             "%s row %zu, column %zu (%s): expected a number, found '%.40s'",
                             v->name, row + 1, col + 1, what, e->text);
  if (!isfinite(e->number))
    return ng_error_set_line(err, NG_EINVAL, "", line,
                             "%s row %zu, column %zu (%s): %s is not a finite number", v->name,
                             row + 1, col + 1, what, isnan(e->number) ? "NaN" : "Inf");
  *out = e->number;
  return NG_OK;
}

int ng_mfile_long(const ng_mfile_value *v, size_t row, size_t col, const char *what, long *out,
                  ng_error *err) {
  double x;
  int rc = ng_mfile_number(v, row, col, what, &x, err);
  if (rc != NG_OK)
    return rc;
  if (x != floor(x) || x < (double)LONG_MIN || x >= (double)LONG_MAX)
    return ng_error_set_line(err, NG_EINVAL, "", v->row_lines[row],
                             "%s row %zu, column %zu (%s): %.17g is not an integer", v->name,
                             row + 1, col + 1, what, x);
  *out = (long)x;
  return NG_OK;
}

const char *ng_mfile_kind_name(ng_mfile_kind kind) {
  switch (kind) {
  case NG_MFILE_NUMBER:
    return "number";
  case NG_MFILE_STRING:
    return "string";
  case NG_MFILE_MATRIX:
    return "matrix";
  case NG_MFILE_CELL:
    return "cell array";
  }
  return "value";
}

void ng_mfile_free(ng_mfile *m) {
  if (!m)
    return;
  for (size_t i = 0; i < m->n; i++) {
    free(m->values[i].entries);
    free(m->values[i].row_lines);
    free(m->values[i].column_names);
  }
  free(m->values);
  while (m->arena) {
    struct ng_mfile_block *next = m->arena->next;
    free(m->arena);
    m->arena = next;
  }
  memset(m, 0, sizeof *m);
}
