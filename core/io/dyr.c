/* dyr.c: the PSS/E .dyr reader: a bounded tokenizer, one record at a time, machines kept. */
#include "io/dyr.h"

#include <ctype.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "base/alloc.h"

/* Where H, D and X'd sit among a model's constants (0-based; -1: the model has none). */
typedef struct model_info {
  const char *name;
  size_t n_cons;
  int h, d, xd_transient;
  const char *layout;
} model_info;

static const model_info models[] = {
    [NG_DYR_GENCLS] = {"GENCLS", 2, 0, 1, -1, "H D"},
    [NG_DYR_GENROU] = {"GENROU", 14, 4, 5, 8,
                       "T'do T''do T'qo T''qo H D Xd Xq X'd X'q X''d Xl S(1.0) S(1.2)"},
    [NG_DYR_GENSAL] = {"GENSAL", 12, 3, 4, 7,
                       "T'do T''do T''qo H D Xd Xq X'd X''d Xl S(1.0) S(1.2)"},
};
#define N_MODELS (sizeof models / sizeof *models)

const char *ng_dyr_model_name(ng_dyr_model model) {
  return (size_t)model < N_MODELS ? models[model].name : "?";
}

size_t ng_dyr_model_n_cons(ng_dyr_model model) {
  return (size_t)model < N_MODELS ? models[model].n_cons : 0;
}

void ng_dyr_free(ng_dyr *d) {
  if (!d)
    return;
  free(d->machines);
  memset(d, 0, sizeof *d);
}

/* ---- tokens ---- */

typedef enum tok_kind { TOK_END, TOK_WORD, TOK_STRING, TOK_SLASH } tok_kind;

typedef struct tok {
  tok_kind kind;
  const char *p; /* WORD, STRING: the characters, quotes excluded */
  size_t len;
  long line;
} tok;

typedef struct lexer {
  const char *s;
  size_t len, pos;
  long line;
} lexer;

static bool is_separator(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v' || c == ',';
}

static void skip_to_end_of_line(lexer *lx) {
  while (lx->pos < lx->len && lx->s[lx->pos] != '\n')
    lx->pos++;
}

/* Writes a printable rendering of a token into buf (at most 32 characters, bytes outside
 * printable ASCII as '?', "..." when cut), so that messages stay short and valid UTF-8. */
static const char *printable(const char *p, size_t len, char *buf, size_t size) {
  size_t keep = len < 32 ? len : 32, o = 0;
  for (size_t i = 0; i < keep && o + 1 < size; i++) {
    unsigned char c = (unsigned char)p[i];
    buf[o++] = c >= 0x20 && c < 0x7f ? (char)c : '?';
  }
  for (size_t i = 0; keep < len && i < 3 && o + 1 < size; i++)
    buf[o++] = '.';
  buf[o] = '\0';
  return buf;
}

/* The next token: separators, `@!` comments and the rest of a line after `/` are skipped.
 * NG_EINVAL for a string not closed on its line or a token over NG_DYR_TOKEN_MAX. */
static int lex_next(lexer *lx, tok *t, ng_error *err) {
  while (lx->pos < lx->len) {
    char c = lx->s[lx->pos];
    if (c == '\n') {
      lx->line++;
      lx->pos++;
    } else if (is_separator(c)) {
      lx->pos++;
    } else if (c == '@' && lx->pos + 1 < lx->len && lx->s[lx->pos + 1] == '!') {
      skip_to_end_of_line(lx);
    } else {
      break;
    }
  }
  t->line = lx->line;
  t->p = NULL;
  t->len = 0;
  if (lx->pos >= lx->len) {
    t->kind = TOK_END;
    return NG_OK;
  }
  char c = lx->s[lx->pos];
  if (c == '/') {
    t->kind = TOK_SLASH;
    lx->pos++;
    skip_to_end_of_line(lx);
    return NG_OK;
  }
  size_t start;
  if (c == '\'' || c == '"') {
    start = ++lx->pos;
    while (lx->pos < lx->len && lx->s[lx->pos] != c && lx->s[lx->pos] != '\n')
      lx->pos++;
    if (lx->pos >= lx->len || lx->s[lx->pos] != c)
      return ng_error_set_line(err, NG_EINVAL, "", t->line,
                               "a quoted string is not closed on its line");
    t->kind = TOK_STRING;
    t->p = lx->s + start;
    t->len = lx->pos - start;
    lx->pos++;
  } else {
    start = lx->pos;
    while (lx->pos < lx->len) {
      char d = lx->s[lx->pos];
      if (is_separator(d) || d == '/' || d == '\'' || d == '"')
        break;
      lx->pos++;
    }
    t->kind = TOK_WORD;
    t->p = lx->s + start;
    t->len = lx->pos - start;
  }
  if (t->len > NG_DYR_TOKEN_MAX) {
    char buf[40];
    return ng_error_set_line(err, NG_EINVAL, "", t->line,
                             "a field of %zu characters ('%s'), more than %d", t->len,
                             printable(t->p, t->len, buf, sizeof buf), NG_DYR_TOKEN_MAX);
  }
  return NG_OK;
}

/* ---- the (bus, id) pairs seen: open addressing over indices into the machine array ---- */

typedef struct machine_set {
  size_t *slot; /* index + 1 of a machine; 0: empty */
  size_t cap;   /* a power of two, more than twice the machines held */
} machine_set;

static size_t machine_hash(long bus, const char *id) {
  uint64_t h = 1469598103934665603u; /* FNV-1a */
  unsigned long long b = (unsigned long long)bus;
  for (int i = 0; i < 8; i++) {
    h = (h ^ ((b >> (8 * i)) & 0xffu)) * 1099511628211u;
  }
  for (const char *c = id; *c; c++)
    h = (h ^ (unsigned char)*c) * 1099511628211u;
  return (size_t)h;
}

/* The slot of (bus, id): the one holding it, or the empty one where it would go. */
static size_t set_probe(const machine_set *set, const ng_dyr_machine *ms, long bus,
                        const char *id) {
  size_t mask = set->cap - 1, i = machine_hash(bus, id) & mask;
  while (set->slot[i]) {
    const ng_dyr_machine *m = &ms[set->slot[i] - 1];
    if (m->bus == bus && strcmp(m->id, id) == 0)
      break;
    i = (i + 1) & mask;
  }
  return i;
}

/* Makes room for n machines (the table stays under half full), rehashing ms[0..n - 1). */
static int set_reserve(machine_set *set, const ng_dyr_machine *ms, size_t n) {
  size_t need;
  if (!ng_size_mul(n, 2, &need))
    return NG_ENOMEM;
  if (set->cap > need)
    return NG_OK;
  size_t cap = set->cap ? set->cap : 16;
  while (cap <= need) {
    if (!ng_size_mul(cap, 2, &cap))
      return NG_ENOMEM;
  }
  size_t *slot = ng_calloc(cap, sizeof *slot);
  if (!slot)
    return NG_ENOMEM;
  free(set->slot);
  set->slot = slot;
  set->cap = cap;
  for (size_t k = 0; k + 1 < n; k++)
    set->slot[set_probe(set, ms, ms[k].bus, ms[k].id)] = k + 1;
  return NG_OK;
}

/* ---- records ---- */

static int missing_slash(ng_error *err, long line) {
  return ng_error_set_line(err, NG_EINVAL, "", line,
                           "the record starting on this line has no '/' before the end");
}

/* Skips the fields of a record of another model up to its '/'. */
static int skip_record(lexer *lx, long line, ng_error *err) {
  for (size_t fields = 0;; fields++) {
    tok t;
    int rc = lex_next(lx, &t, err);
    if (rc)
      return rc;
    if (t.kind == TOK_END)
      return missing_slash(err, line);
    if (t.kind == TOK_SLASH)
      return NG_OK;
    if (fields >= NG_DYR_RECORD_FIELDS_MAX)
      return ng_error_set_line(err, NG_EINVAL, "", line, "the record has more than %d fields",
                               NG_DYR_RECORD_FIELDS_MAX);
  }
}

/* The next token of a record that must go on: NG_EINVAL at its end ('/' or the text's), naming
 * the missing field. */
static int next_field(lexer *lx, long line, const char *missing, tok *t, ng_error *err) {
  int rc = lex_next(lx, t, err);
  if (rc)
    return rc;
  if (t->kind == TOK_END)
    return missing_slash(err, line);
  if (t->kind == TOK_SLASH)
    return ng_error_set_line(err, NG_EINVAL, "", line, "the record ends before its %s", missing);
  return NG_OK;
}

/* The model named by the token, or -1. */
static int find_model(const tok *t) {
  for (size_t k = 0; k < N_MODELS; k++) {
    const char *name = models[k].name;
    size_t i = 0;
    while (i < t->len && name[i] && toupper((unsigned char)t->p[i]) == name[i])
      i++;
    if (i == t->len && name[i] == '\0')
      return (int)k;
  }
  return -1;
}

/* Copies the machine id of the token into id: blanks trimmed, letters upper-cased. */
static int read_id(const tok *t, long line, char id[NG_DYR_ID_MAX + 1], ng_error *err) {
  const char *p = t->p;
  size_t len = t->len;
  while (len && p[0] == ' ') {
    p++;
    len--;
  }
  while (len && p[len - 1] == ' ')
    len--;
  char buf[40];
  if (len == 0 || len > NG_DYR_ID_MAX)
    return ng_error_set_line(err, NG_EINVAL, "", line,
                             "machine id '%s' is not of 1 to %d characters",
                             printable(t->p, t->len, buf, sizeof buf), NG_DYR_ID_MAX);
  for (size_t i = 0; i < len; i++) {
    unsigned char c = (unsigned char)p[i];
    if (c < 0x21 || c > 0x7e)
      return ng_error_set_line(err, NG_EINVAL, "", line, "machine id '%s' is not printable ASCII",
                               printable(t->p, t->len, buf, sizeof buf));
    id[i] = (char)toupper(c);
  }
  id[len] = '\0';
  return NG_OK;
}

/* Reads the id and constants of a machine record of model `model` into m, up to its '/'. */
static int read_machine(lexer *lx, ng_dyr_model model, ng_dyr_machine *m, ng_error *err) {
  const model_info *mi = &models[model];
  tok t;
  int rc = next_field(lx, m->line, "machine id", &t, err);
  if (rc || (rc = read_id(&t, t.line, m->id, err)))
    return rc;
  size_t n = 0;
  for (;;) {
    if ((rc = lex_next(lx, &t, err)))
      return rc;
    if (t.kind == TOK_END)
      return missing_slash(err, m->line);
    if (t.kind == TOK_SLASH)
      break;
    if (n + 1 >= NG_DYR_RECORD_FIELDS_MAX) /* the id is one of the fields */
      return ng_error_set_line(err, NG_EINVAL, "", m->line, "the record has more than %d fields",
                               NG_DYR_RECORD_FIELDS_MAX);
    double v;
    if (t.kind != TOK_WORD || !ng_io_parse_double(t.p, t.len, &v)) {
      char buf[40];
      return ng_error_set_line(err, NG_EINVAL, "", t.line,
                               "constant %zu of the %s record, '%s', is not a number", n + 1,
                               mi->name, printable(t.p, t.len, buf, sizeof buf));
    }
    if (n < NG_DYR_CONS_MAX)
      m->cons[n] = v;
    n++;
  }
  if (n != mi->n_cons)
    return ng_error_set_line(err, NG_EINVAL, "", m->line,
                             "a %s record has %zu constants (%s), this one %zu", mi->name,
                             mi->n_cons, mi->layout, n);
  m->n_cons = n;
  m->h_s = m->cons[mi->h];
  m->d_pu = m->cons[mi->d];
  m->has_xd_transient = mi->xd_transient >= 0;
  m->xd_transient_pu = m->has_xd_transient ? m->cons[mi->xd_transient] : 0.0;
  if (!(m->h_s >= 0.0) || !isfinite(m->h_s))
    return ng_error_set_line(err, NG_EINVAL, "", m->line, "H = %g s of the %s record is negative",
                             m->h_s, mi->name);
  return NG_OK;
}

/* The growing result of a read. */
typedef struct reading {
  ng_dyr_machine *ms;
  size_t n, cap;
  machine_set seen;
  ng_io_warnings *warnings;
} reading;

/* A zeroed slot at the end of the machines, not yet counted in r->n. */
static ng_dyr_machine *next_slot(reading *r, ng_error *err) {
  if (r->n == r->cap) {
    size_t cap = r->cap ? r->cap : 16, bytes;
    if ((r->cap && !ng_size_mul(r->cap, 2, &cap)) || !ng_size_mul(cap, sizeof *r->ms, &bytes)) {
      ng_error_set(err, NG_ENOMEM, "", "too many machines");
      return NULL;
    }
    ng_dyr_machine *grown = realloc(r->ms, bytes);
    if (!grown) {
      ng_error_set(err, NG_ENOMEM, "", "out of memory for %zu machines", cap);
      return NULL;
    }
    r->ms = grown;
    r->cap = cap;
  }
  ng_dyr_machine *m = &r->ms[r->n];
  memset(m, 0, sizeof *m);
  return m;
}

/* Counts the machine just read into r->ms[r->n] unless its (bus, id) was seen before. */
static int keep_machine(reading *r, ng_error *err) {
  if (set_reserve(&r->seen, r->ms, r->n + 1))
    return ng_error_set(err, NG_ENOMEM, "", "out of memory for %zu machines", r->n + 1);
  const ng_dyr_machine *m = &r->ms[r->n];
  size_t slot = set_probe(&r->seen, r->ms, m->bus, m->id);
  if (r->seen.slot[slot]) {
    const ng_dyr_machine *first = &r->ms[r->seen.slot[slot] - 1];
    return ng_error_set_line(err, NG_EINVAL, "", m->line,
                             "a second machine record for bus %ld, id '%s' (the first is on line "
                             "%ld)",
                             m->bus, m->id, first->line);
  }
  r->seen.slot[slot] = ++r->n;
  return NG_OK;
}

/* One record from its first token (a bus number) to its '/'. */
static int read_record(lexer *lx, const tok *first, reading *r, ng_error *err) {
  char buf[40];
  long line = first->line, bus;
  if (first->kind != TOK_WORD || !ng_io_parse_long(first->p, first->len, &bus))
    return ng_error_set_line(err, NG_EINVAL, "", line,
                             "a record starts with its bus number, not '%s'",
                             printable(first->p, first->len, buf, sizeof buf));
  tok t;
  int rc = next_field(lx, line, "model name", &t, err);
  if (rc)
    return rc;
  int model = find_model(&t);
  if (model < 0) {
    printable(t.p, t.len, buf, sizeof buf);
    if ((rc = skip_record(lx, line, err)))
      return rc;
    if (r->warnings &&
        !ng_io_warn(r->warnings, line, "a record of model %s skipped (not a machine model)", buf))
      return ng_error_set(err, NG_ENOMEM, "", "out of memory for a warning");
    return NG_OK;
  }
  if (bus < 1)
    return ng_error_set_line(err, NG_EINVAL, "", line,
                             "bus number %ld of a %s record is not positive", bus,
                             models[model].name);
  ng_dyr_machine *m = next_slot(r, err);
  if (!m)
    return NG_ENOMEM;
  m->bus = bus;
  m->model = (ng_dyr_model)model;
  m->line = line;
  if ((rc = read_machine(lx, m->model, m, err)))
    return rc;
  return keep_machine(r, err);
}

int ng_dyr_read(const char *s, size_t len, ng_dyr *out, ng_io_warnings *warnings, ng_error *err) {
  memset(out, 0, sizeof *out);
  lexer lx = {s, len, 0, 1};
  reading r = {NULL, 0, 0, {NULL, 0}, warnings};
  int rc;
  for (;;) {
    tok t;
    if ((rc = lex_next(&lx, &t, err)))
      goto fail;
    if (t.kind == TOK_END)
      break;
    if (t.kind == TOK_SLASH) {
      if (warnings && !ng_io_warn(warnings, t.line, "an empty record ('/' alone) ignored"))
        goto oom;
      continue;
    }
    if ((rc = read_record(&lx, &t, &r, err)))
      goto fail;
  }
  if (r.n == 0 && warnings && !ng_io_warn(warnings, 0, "no GENCLS, GENROU or GENSAL record"))
    goto oom;
  free(r.seen.slot);
  out->machines = r.ms;
  out->n_machines = r.n;
  return NG_OK;
oom:
  rc = ng_error_set(err, NG_ENOMEM, "", "out of memory for a warning");
fail:
  free(r.seen.slot);
  free(r.ms);
  return rc;
}
