/* epanet.c: the EPANET 2.2 .inp reader. One pass over the lines fills records that keep names and
 * the file's values; then ids are sorted once, references resolved and units converted. */
#include "io/epanet.h"

#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/alloc.h"

#define ID_SIZE (NG_EPANET_ID_MAX + 1)
#define SHOW_MAX 40 /* characters of a token quoted in a message */

/* ---------------------------------------------------------------------------------------------
 * Growing arrays of records */

typedef struct vec {
  void *items;
  size_t n, cap, size;
} vec;

/* A zeroed new last element, or NULL when out of memory (the vector is unchanged). */
static void *vec_push(vec *v) {
  if (v->n == v->cap) {
    size_t cap = 8, bytes;
    if (v->cap && !ng_size_mul(v->cap, 2, &cap))
      return NULL;
    if (!ng_size_mul(cap, v->size, &bytes))
      return NULL;
    void *items = realloc(v->items, bytes);
    if (!items)
      return NULL;
    v->items = items;
    v->cap = cap;
  }
  void *slot = (char *)v->items + v->n * v->size;
  v->n++;
  memset(slot, 0, v->size);
  return slot;
}

#define AT(v, type, i) (&((type *)(v).items)[i])

/* ---------------------------------------------------------------------------------------------
 * Tokens */

typedef struct token {
  const char *s;
  size_t len;
} token;

typedef struct tokens {
  token t[NG_EPANET_TOKENS_MAX];
  size_t n;
  bool overflow; /* more than NG_EPANET_TOKENS_MAX items */
  token comment; /* text after ';', blanks trimmed */
} tokens;

static bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

static char upper(char c) {
  return (c >= 'a' && c <= 'z') ? (char)(c - 'a' + 'A') : c;
}

static token trim(const char *s, const char *e) {
  while (s < e && is_blank(*s))
    s++;
  while (e > s && is_blank(e[-1]))
    e--;
  token t = {s, (size_t)(e - s)};
  return t;
}

/* Splits a line as EPANET's gettokens does: the comment starts at the first ';'; tokens are
 * separated by blanks; a token opening with '"' runs to the next '"' (or the line's end). */
static void tokenize(const char *s, const char *e, tokens *out) {
  out->n = 0;
  out->overflow = false;
  out->comment.s = e;
  out->comment.len = 0;
  const char *semi = memchr(s, ';', (size_t)(e - s));
  if (semi) {
    out->comment = trim(semi + 1, e);
    e = semi;
  }
  while (s < e) {
    if (is_blank(*s)) {
      s++;
      continue;
    }
    const char *start = s;
    if (*s == '"') {
      start = ++s;
      while (s < e && *s != '"')
        s++;
    } else {
      while (s < e && !is_blank(*s))
        s++;
    }
    if (out->n == NG_EPANET_TOKENS_MAX) {
      out->overflow = true;
      return;
    }
    out->t[out->n].s = start;
    out->t[out->n].len = (size_t)(s - start);
    out->n++;
    if (s < e && *s == '"')
      s++;
  }
}

/* EPANET's match(): the token begins with the keyword, case-insensitively. */
static bool kw(token t, const char *word) {
  size_t n = strlen(word);
  if (t.len < n)
    return false;
  for (size_t i = 0; i < n; i++)
    if (upper(t.s[i]) != upper(word[i]))
      return false;
  return true;
}

/* A token quoted in a message: printable ASCII, at most SHOW_MAX characters. */
typedef struct shown {
  char s[SHOW_MAX + 4];
} shown;

static shown show(token t) {
  shown out;
  size_t n = t.len > SHOW_MAX ? SHOW_MAX : t.len, i;
  for (i = 0; i < n; i++) {
    unsigned char c = (unsigned char)t.s[i];
    out.s[i] = (c >= 0x20 && c < 0x7f) ? (char)c : '?';
  }
  if (t.len > SHOW_MAX) {
    memcpy(out.s + i, "...", 3);
    i += 3;
  }
  out.s[i] = '\0';
  return out;
}

static shown show_str(const char *s) {
  token t = {s, strlen(s)};
  return show(t);
}

/* ---------------------------------------------------------------------------------------------
 * Sections */

typedef enum section {
  S_NONE = -1,
  S_TITLE,
  S_JUNCTIONS,
  S_RESERVOIRS,
  S_TANKS,
  S_PIPES,
  S_PUMPS,
  S_VALVES,
  S_CONTROLS,
  S_RULES,
  S_DEMANDS,
  S_SOURCES,
  S_EMITTERS,
  S_PATTERNS,
  S_CURVES,
  S_QUALITY,
  S_STATUS,
  S_ROUGHNESS,
  S_ENERGY,
  S_REACTIONS,
  S_MIXING,
  S_REPORT,
  S_TIMES,
  S_OPTIONS,
  S_COORDINATES,
  S_VERTICES,
  S_LABELS,
  S_BACKDROP,
  S_TAGS,
  S_LEAKAGE,
  S_END
} section;

enum { READ, SKIP_WARN, SKIP_SILENT };

static const struct {
  const char *name;
  int handling;
  const char *why; /* for SKIP_WARN */
} sections[] = {
    {"[TITLE]", READ, NULL},
    {"[JUNCTIONS]", READ, NULL},
    {"[RESERVOIRS]", READ, NULL},
    {"[TANKS]", READ, NULL},
    {"[PIPES]", READ, NULL},
    {"[PUMPS]", READ, NULL},
    {"[VALVES]", READ, NULL},
    {"[CONTROLS]", READ, NULL},
    {"[RULES]", SKIP_WARN, "its rules can change link status and settings"},
    {"[DEMANDS]", READ, NULL},
    {"[SOURCES]", SKIP_SILENT, NULL},
    {"[EMITTERS]", SKIP_WARN, "emitters add pressure-dependent outflows"},
    {"[PATTERNS]", READ, NULL},
    {"[CURVES]", READ, NULL},
    {"[QUALITY]", SKIP_SILENT, NULL},
    {"[STATUS]", READ, NULL},
    {"[ROUGHNESS]", SKIP_SILENT, NULL},
    {"[ENERGY]", SKIP_SILENT, NULL},
    {"[REACTIONS]", SKIP_SILENT, NULL},
    {"[MIXING]", SKIP_SILENT, NULL},
    {"[REPORT]", SKIP_SILENT, NULL},
    {"[TIMES]", READ, NULL},
    {"[OPTIONS]", READ, NULL},
    {"[COORDINATES]", READ, NULL},
    {"[VERTICES]", SKIP_SILENT, NULL},
    {"[LABELS]", SKIP_SILENT, NULL},
    {"[BACKDROP]", SKIP_SILENT, NULL},
    {"[TAGS]", SKIP_SILENT, NULL},
    {"[LEAKAGE]", SKIP_WARN, "pipe leakage adds pressure-dependent outflows"},
    {"[END]", READ, NULL},
};

/* ---------------------------------------------------------------------------------------------
 * Records of the first pass: names as written, values in the file's units */

typedef struct junction_rec {
  char id[ID_SIZE];
  double elevation, demand;
  char pattern[ID_SIZE];
  long line;
} junction_rec;

typedef struct reservoir_rec {
  char id[ID_SIZE];
  double head;
  char pattern[ID_SIZE];
  long line;
} reservoir_rec;

typedef struct tank_rec {
  char id[ID_SIZE];
  double elevation, init, min, max, diameter, min_volume;
  char curve[ID_SIZE];
  long line;
} tank_rec;

typedef struct pipe_rec {
  char id[ID_SIZE], n1[ID_SIZE], n2[ID_SIZE];
  double length, diameter, roughness, minor_loss;
  ng_epanet_status status;
  long line;
} pipe_rec;

typedef struct pump_rec {
  char id[ID_SIZE], n1[ID_SIZE], n2[ID_SIZE];
  char curve[ID_SIZE], pattern[ID_SIZE];
  bool has_curve, has_power, power_wins;
  double power, speed;
  ng_epanet_status status;
  long line;
} pump_rec;

typedef struct valve_rec {
  char id[ID_SIZE], n1[ID_SIZE], n2[ID_SIZE], curve[ID_SIZE];
  ng_epanet_valve_type type;
  double diameter, setting, minor_loss;
  ng_epanet_status status;
  long line;
} valve_rec;

typedef struct demand_rec {
  char node[ID_SIZE], pattern[ID_SIZE], category[ID_SIZE];
  double base;
  long line;
  size_t junction; /* resolved */
} demand_rec;

typedef struct pattern_rec {
  char id[ID_SIZE];
  size_t first, n; /* in the multiplier pool */
  long line;
} pattern_rec;

typedef struct point_rec {
  char id[ID_SIZE];
  double x, y;
  long line;
} point_rec;

enum { ST_OPEN, ST_CLOSED, ST_VALUE };

typedef struct status_rec {
  char link[ID_SIZE];
  int what;
  double value;
  long line;
} status_rec;

typedef struct xy_rec {
  char node[ID_SIZE];
  double x, y;
  long line;
} xy_rec;

typedef struct reader {
  ng_epanet_network *net;
  ng_io_warnings *warnings;
  ng_error *err;
  bool oom;
  vec junctions, reservoirs, tanks, pipes, pumps, valves, demands, patterns, mult, points, statuses,
      xys, controls;
  bool default_pattern_given;
  long default_pattern_line;
  /* the earliest error found once the file is read (references, duplicates) */
  long pending_line;
  char pending[NG_MESSAGE_MAX];
} reader;

static int fail(reader *r, long line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

static int fail(reader *r, long line, const char *fmt, ...) {
  char msg[NG_MESSAGE_MAX];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return ng_error_set_line(r->err, NG_EINVAL, "", line, "%s", msg);
}

static int oom(reader *r) {
  r->oom = true;
  return ng_error_set(r->err, NG_ENOMEM, "", "out of memory reading the EPANET file");
}

static void pend(reader *r, long line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Keeps the error of the earliest line among those found after reading. */
static void pend(reader *r, long line, const char *fmt, ...) {
  if (r->pending_line > 0 && r->pending_line <= line)
    return;
  r->pending_line = line;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(r->pending, sizeof r->pending, fmt, ap);
  va_end(ap);
}

static void warn(reader *r, long line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

static void warn(reader *r, long line, const char *fmt, ...) {
  if (!r->warnings)
    return;
  char msg[NG_IO_WARNING_MAX];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  if (!ng_io_warn(r->warnings, line, "%s", msg))
    r->oom = true;
}

/* Copies an id token; fails when it is longer than EPANET's 31 characters. */
static int get_id(reader *r, long line, token t, const char *what, char out[ID_SIZE]) {
  if (t.len == 0)
    return fail(r, line, "%s: empty id", what);
  if (t.len > NG_EPANET_ID_MAX)
    return fail(r, line, "%s '%s' is longer than %d characters", what, show(t).s, NG_EPANET_ID_MAX);
  memcpy(out, t.s, t.len);
  out[t.len] = '\0';
  return NG_OK;
}

static int get_num(reader *r, long line, token t, const char *what, double *out) {
  if (!ng_io_parse_double(t.s, t.len, out))
    return fail(r, line, "%s: '%s' is not a number", what, show(t).s);
  return NG_OK;
}

/* ---------------------------------------------------------------------------------------------
 * One line of each section */

static int read_junction(reader *r, long line, const tokens *tk) {
  if (tk->n < 2)
    return fail(r, line, "[JUNCTIONS]: a junction needs an id and an elevation");
  junction_rec *j = vec_push(&r->junctions);
  if (!j)
    return oom(r);
  j->line = line;
  int rc = get_id(r, line, tk->t[0], "junction id", j->id);
  if (!rc)
    rc = get_num(r, line, tk->t[1], "junction elevation", &j->elevation);
  if (!rc && tk->n > 2)
    rc = get_num(r, line, tk->t[2], "junction demand", &j->demand);
  if (!rc && tk->n > 3)
    rc = get_id(r, line, tk->t[3], "junction pattern", j->pattern);
  return rc;
}

/* [RESERVOIRS] and [TANKS] share EPANET's tankdata(): three items or fewer make a reservoir
 * (id, head, pattern), more make a tank of at least six items. */
static int read_tank_or_reservoir(reader *r, long line, const tokens *tk, section sect) {
  if (tk->n < 2)
    return fail(r, line, "%s: a node needs an id and an elevation", sections[sect].name);
  if (tk->n <= 3) {
    if (sect == S_TANKS)
      warn(r, line, "[TANKS]: a line of %zu items is a reservoir, as EPANET reads it", tk->n);
    reservoir_rec *v = vec_push(&r->reservoirs);
    if (!v)
      return oom(r);
    v->line = line;
    int rc = get_id(r, line, tk->t[0], "reservoir id", v->id);
    if (!rc)
      rc = get_num(r, line, tk->t[1], "reservoir head", &v->head);
    if (!rc && tk->n == 3)
      rc = get_id(r, line, tk->t[2], "reservoir pattern", v->pattern);
    return rc;
  }
  if (tk->n < 6)
    return fail(r, line,
                "%s: a tank needs id, elevation, initial, minimum and maximum level and "
                "diameter (%zu items)",
                sections[sect].name, tk->n);
  if (sect == S_RESERVOIRS)
    warn(r, line, "[RESERVOIRS]: a line of %zu items is a tank, as EPANET reads it", tk->n);
  tank_rec *t = vec_push(&r->tanks);
  if (!t)
    return oom(r);
  t->line = line;
  int rc = get_id(r, line, tk->t[0], "tank id", t->id);
  if (!rc)
    rc = get_num(r, line, tk->t[1], "tank elevation", &t->elevation);
  double *vals[] = {&t->init, &t->min, &t->max, &t->diameter, &t->min_volume};
  const char *names[] = {"tank initial level", "tank minimum level", "tank maximum level",
                         "tank diameter", "tank minimum volume"};
  for (size_t i = 0; !rc && i < 5 && 2 + i < tk->n; i++) {
    rc = get_num(r, line, tk->t[2 + i], names[i], vals[i]);
    if (!rc && *vals[i] < 0.0)
      rc = fail(r, line, "%s %g is negative", names[i], *vals[i]);
  }
  if (!rc && tk->n > 7 && !(tk->t[7].len == 1 && tk->t[7].s[0] == '*'))
    rc = get_id(r, line, tk->t[7], "tank volume curve", t->curve);
  return rc;
}

static int get_link_head(reader *r, long line, const tokens *tk, const char *what, char *id,
                         char *n1, char *n2) {
  int rc = get_id(r, line, tk->t[0], what, id);
  if (!rc)
    rc = get_id(r, line, tk->t[1], "start node", n1);
  if (!rc)
    rc = get_id(r, line, tk->t[2], "end node", n2);
  if (!rc && strcmp(n1, n2) == 0)
    rc = fail(r, line, "%s '%s' joins node '%s' to itself", what, show_str(id).s, show_str(n1).s);
  return rc;
}

static bool status_word(token t, ng_epanet_status *out) {
  if (kw(t, "CV"))
    *out = NG_EPANET_CV;
  else if (kw(t, "CLOSED"))
    *out = NG_EPANET_CLOSED;
  else if (kw(t, "OPEN"))
    *out = NG_EPANET_OPEN;
  else
    return false;
  return true;
}

static int read_pipe(reader *r, long line, const tokens *tk) {
  if (tk->n < 6)
    return fail(r, line,
                "[PIPES]: a pipe needs id, nodes, length, diameter and roughness (%zu items)",
                tk->n);
  pipe_rec *p = vec_push(&r->pipes);
  if (!p)
    return oom(r);
  p->line = line;
  p->status = NG_EPANET_OPEN;
  int rc = get_link_head(r, line, tk, "pipe", p->id, p->n1, p->n2);
  double *vals[] = {&p->length, &p->diameter, &p->roughness};
  const char *names[] = {"pipe length", "pipe diameter", "pipe roughness"};
  for (size_t i = 0; !rc && i < 3; i++) {
    rc = get_num(r, line, tk->t[3 + i], names[i], vals[i]);
    if (!rc && !(*vals[i] > 0.0))
      rc = fail(r, line, "%s %g is not positive", names[i], *vals[i]);
  }
  if (rc)
    return rc;
  /* seven items: a minor loss or a status; eight: both */
  if (tk->n == 7 && status_word(tk->t[6], &p->status))
    return NG_OK;
  if (tk->n >= 7) {
    rc = get_num(r, line, tk->t[6], "pipe minor loss", &p->minor_loss);
    if (!rc && p->minor_loss < 0.0)
      rc = fail(r, line, "pipe minor loss %g is negative", p->minor_loss);
  }
  if (!rc && tk->n >= 8 && !status_word(tk->t[7], &p->status))
    rc = fail(r, line, "pipe status '%s' is none of OPEN, CLOSED, CV", show(tk->t[7]).s);
  return rc;
}

static int read_pump(reader *r, long line, const tokens *tk) {
  if (tk->n < 3)
    return fail(r, line, "[PUMPS]: a pump needs an id and two nodes");
  pump_rec *p = vec_push(&r->pumps);
  if (!p)
    return oom(r);
  p->line = line;
  p->speed = 1.0;
  p->status = NG_EPANET_OPEN;
  int rc = get_link_head(r, line, tk, "pump", p->id, p->n1, p->n2);
  for (size_t m = 3; !rc && m < tk->n; m += 2) {
    token key = tk->t[m];
    if (m + 1 == tk->n)
      return fail(r, line, "pump keyword '%s' has no value", show(key).s);
    token val = tk->t[m + 1];
    if (kw(key, "POWER")) {
      rc = get_num(r, line, val, "pump power", &p->power);
      if (!rc && !(p->power > 0.0))
        rc = fail(r, line, "pump power %g is not positive", p->power);
      p->has_power = true;
      p->power_wins = true;
    } else if (kw(key, "HEAD")) {
      rc = get_id(r, line, val, "pump head curve", p->curve);
      p->has_curve = true;
      p->power_wins = false;
    } else if (kw(key, "PATT")) {
      rc = get_id(r, line, val, "pump speed pattern", p->pattern);
    } else if (kw(key, "SPEE")) {
      rc = get_num(r, line, val, "pump speed", &p->speed);
      if (!rc && p->speed < 0.0)
        rc = fail(r, line, "pump speed %g is negative", p->speed);
    } else {
      rc = fail(r, line, "pump keyword '%s' is none of HEAD, POWER, SPEED, PATTERN", show(key).s);
    }
  }
  if (!rc && !p->has_curve && !p->has_power)
    rc = fail(r, line, "pump '%s' has neither a HEAD curve nor a POWER rating", show_str(p->id).s);
  return rc;
}

static int read_valve(reader *r, long line, const tokens *tk) {
  if (tk->n < 6)
    return fail(r, line,
                "[VALVES]: a valve needs id, nodes, diameter, type and setting (%zu items)", tk->n);
  valve_rec *v = vec_push(&r->valves);
  if (!v)
    return oom(r);
  v->line = line;
  v->status = NG_EPANET_ACTIVE;
  int rc = get_link_head(r, line, tk, "valve", v->id, v->n1, v->n2);
  if (!rc) {
    rc = get_num(r, line, tk->t[3], "valve diameter", &v->diameter);
    if (!rc && !(v->diameter > 0.0))
      rc = fail(r, line, "valve diameter %g is not positive", v->diameter);
  }
  if (rc)
    return rc;
  static const char *types[] = {"PRV", "PSV", "PBV", "FCV", "TCV", "GPV"};
  size_t k = 0;
  while (k < 6 && !kw(tk->t[4], types[k]))
    k++;
  if (k == 6)
    return fail(r, line, "valve type '%s' is none of PRV, PSV, PBV, FCV, TCV, GPV",
                show(tk->t[4]).s);
  v->type = (ng_epanet_valve_type)k;
  if (v->type == NG_EPANET_GPV) {
    rc = get_id(r, line, tk->t[5], "GPV head loss curve", v->curve);
    v->status = NG_EPANET_OPEN; /* EPANET starts a GPV open */
  } else {
    rc = get_num(r, line, tk->t[5], "valve setting", &v->setting);
  }
  if (!rc && tk->n > 6) {
    rc = get_num(r, line, tk->t[6], "valve minor loss", &v->minor_loss);
    if (!rc && v->minor_loss < 0.0)
      rc = fail(r, line, "valve minor loss %g is negative", v->minor_loss);
  }
  return rc;
}

static int read_demand(reader *r, long line, const tokens *tk) {
  if (tk->n < 2)
    return fail(r, line, "[DEMANDS]: a demand needs a junction and a base demand");
  demand_rec *d = vec_push(&r->demands);
  if (!d)
    return oom(r);
  d->line = line;
  int rc = get_id(r, line, tk->t[0], "demand junction", d->node);
  if (!rc)
    rc = get_num(r, line, tk->t[1], "base demand", &d->base);
  if (!rc && tk->n > 2)
    rc = get_id(r, line, tk->t[2], "demand pattern", d->pattern);
  if (!rc) { /* EPANET names the category by the line's comment, cut to an id's length */
    size_t n = tk->comment.len > NG_EPANET_ID_MAX ? NG_EPANET_ID_MAX : tk->comment.len;
    memcpy(d->category, tk->comment.s, n);
    d->category[n] = '\0';
  }
  return rc;
}

static int read_pattern(reader *r, long line, const tokens *tk) {
  if (tk->n < 2)
    return fail(r, line, "[PATTERNS]: a pattern line needs an id and multipliers");
  pattern_rec *p = vec_push(&r->patterns);
  if (!p)
    return oom(r);
  p->line = line;
  p->first = r->mult.n;
  p->n = tk->n - 1;
  int rc = get_id(r, line, tk->t[0], "pattern id", p->id);
  for (size_t i = 1; !rc && i < tk->n; i++) {
    double *m = vec_push(&r->mult);
    if (!m)
      return oom(r);
    rc = get_num(r, line, tk->t[i], "pattern multiplier", m);
  }
  return rc;
}

static int read_curve(reader *r, long line, const tokens *tk) {
  if (tk->n < 3)
    return fail(r, line, "[CURVES]: a curve point needs an id, x and y");
  point_rec *p = vec_push(&r->points);
  if (!p)
    return oom(r);
  p->line = line;
  int rc = get_id(r, line, tk->t[0], "curve id", p->id);
  if (!rc)
    rc = get_num(r, line, tk->t[1], "curve x", &p->x);
  if (!rc)
    rc = get_num(r, line, tk->t[2], "curve y", &p->y);
  return rc;
}

static int read_status(reader *r, long line, const tokens *tk) {
  if (tk->n < 2)
    return fail(r, line, "[STATUS]: a line needs a link and a status or setting");
  if (tk->n > 2)
    return fail(r, line, "[STATUS]: a range of links ('%s' to '%s') is not supported",
                show(tk->t[0]).s, show(tk->t[1]).s);
  status_rec *s = vec_push(&r->statuses);
  if (!s)
    return oom(r);
  s->line = line;
  int rc = get_id(r, line, tk->t[0], "status link", s->link);
  if (rc)
    return rc;
  token v = tk->t[1];
  if (kw(v, "OPEN")) {
    s->what = ST_OPEN;
  } else if (kw(v, "CLOSED")) {
    s->what = ST_CLOSED;
  } else {
    s->what = ST_VALUE;
    rc = get_num(r, line, v, "status setting", &s->value);
    if (!rc && s->value < 0.0)
      rc = fail(r, line, "status setting %g is negative", s->value);
  }
  return rc;
}

static int read_coordinate(reader *r, long line, const tokens *tk) {
  /* EPANET ignores bad coordinates (they enter no computation): so do we, with a warning */
  double x, y;
  if (tk->n < 3 || tk->t[0].len > NG_EPANET_ID_MAX ||
      !ng_io_parse_double(tk->t[1].s, tk->t[1].len, &x) ||
      !ng_io_parse_double(tk->t[2].s, tk->t[2].len, &y)) {
    warn(r, line, "[COORDINATES]: line ignored (it needs a node id, x and y)");
    return NG_OK;
  }
  xy_rec *c = vec_push(&r->xys);
  if (!c)
    return oom(r);
  c->line = line;
  memcpy(c->node, tk->t[0].s, tk->t[0].len);
  c->node[tk->t[0].len] = '\0';
  c->x = x;
  c->y = y;
  return NG_OK;
}

static int read_control(reader *r, long line, const char *s, const char *e) {
  const char *semi = memchr(s, ';', (size_t)(e - s));
  token t = trim(s, semi ? semi : e);
  ng_epanet_control *c = vec_push(&r->controls);
  if (!c)
    return oom(r);
  c->line = line;
  c->text = malloc(t.len + 1);
  if (!c->text)
    return oom(r);
  memcpy(c->text, t.s, t.len);
  c->text[t.len] = '\0';
  return NG_OK;
}

static void read_title(reader *r, const char *s, const char *e) {
  ng_epanet_network *net = r->net;
  if (net->n_title == NG_EPANET_TITLE_LINES)
    return;
  token t = trim(s, e);
  size_t n = t.len > NG_EPANET_TITLE_MAX ? NG_EPANET_TITLE_MAX : t.len;
  memcpy(net->title[net->n_title], t.s, n);
  net->title[net->n_title][n] = '\0';
  net->n_title++;
}

/* EPANET's hour(): "h", "h:m" or "h:m:s" with an optional unit (SEC, MIN, HOU, DAY, AM, PM).
 * Returns hours, or -1 when the tokens are no time. */
static double hours(token t, token unit) {
  double y[3] = {0.0, 0.0, 0.0};
  size_t n = 0;
  const char *p = t.s, *end = t.s + t.len;
  for (;;) {
    const char *colon = memchr(p, ':', (size_t)(end - p));
    size_t len = (size_t)((colon ? colon : end) - p);
    if (n == 3 || !ng_io_parse_double(p, len, &y[n]))
      return -1.0;
    n++;
    if (!colon)
      break;
    p = colon + 1;
  }
  if (n == 1 && unit.len > 0) {
    if (kw(unit, "SEC"))
      return y[0] / 3600.0;
    if (kw(unit, "MIN"))
      return y[0] / 60.0;
    if (kw(unit, "HOU"))
      return y[0];
    if (kw(unit, "DAY"))
      return y[0] * 24.0;
  }
  if (n > 1)
    y[0] = y[0] + y[1] / 60.0 + y[2] / 3600.0;
  if (unit.len == 0)
    return y[0];
  if (kw(unit, "AM")) {
    if (y[0] >= 13.0)
      return -1.0;
    return y[0] >= 12.0 ? y[0] - 12.0 : y[0];
  }
  if (kw(unit, "PM")) {
    if (y[0] >= 13.0)
      return -1.0;
    return y[0] >= 12.0 ? y[0] : y[0] + 12.0;
  }
  return -1.0;
}

static int read_time(reader *r, long line, const tokens *tk) {
  ng_epanet_network *net = r->net;
  if (tk->n < 2)
    return fail(r, line, "[TIMES]: '%s' has no value", show(tk->t[0]).s);
  if (kw(tk->t[0], "STAT"))
    return NG_OK; /* reporting statistic */
  size_t n = tk->n - 1;
  token none = {tk->t[n].s, 0};
  double y;
  if (!ng_io_parse_double(tk->t[n].s, tk->t[n].len, &y) && (y = hours(tk->t[n], none)) < 0.0 &&
      (y = hours(tk->t[n - 1], tk->t[n])) < 0.0)
    return fail(r, line, "[TIMES]: '%s' is no time", show(tk->t[n]).s);
  /* EPANET's bound: twice the seconds must fit a long */
  if (!(y >= 0.0 && y < (double)LONG_MAX / 7200.0))
    return fail(r, line, "[TIMES]: time %g h is negative or too large", y);
  long t = (long)(3600.0 * y + 0.5);
  token k = tk->t[0];
  if (kw(k, "DURA")) {
    net->duration_s = t;
  } else if (kw(k, "HYDR")) {
    net->hydraulic_step_s = t;
  } else if (kw(k, "QUAL") || kw(k, "RULE") || kw(k, "MINI")) {
    /* water quality and rule steps: no bearing on the hydraulics at time 0 */
  } else if (kw(k, "PATT") || kw(k, "REPO")) {
    bool step = tk->n > 2 && kw(tk->t[1], "TIME"), start = tk->n > 2 && kw(tk->t[1], "STAR");
    if (!step && !start)
      return fail(r, line, "[TIMES]: '%s' is neither TIMESTEP nor START",
                  tk->n > 2 ? show(tk->t[1]).s : "");
    if (kw(k, "PATT") && step)
      net->pattern_step_s = t;
    else if (kw(k, "PATT"))
      net->pattern_start_s = t;
  } else if (kw(k, "STAR")) {
    net->start_clock_s = t % 86400;
  } else {
    warn(r, line, "[TIMES]: '%s' is not read", show(k).s);
  }
  return NG_OK;
}

static int read_option(reader *r, long line, const tokens *tk) {
  ng_epanet_network *net = r->net;
  token k = tk->t[0];
  size_t n = tk->n - 1; /* index of the last token */
  if (kw(k, "UNIT")) {
    if (n < 1)
      return NG_OK;
    static const struct {
      const char *word;
      ng_epanet_flow_units u;
    } units[] = {{"CFS", NG_EPANET_CFS}, {"GPM", NG_EPANET_GPM},   {"AFD", NG_EPANET_AFD},
                 {"MGD", NG_EPANET_MGD}, {"IMGD", NG_EPANET_IMGD}, {"LPS", NG_EPANET_LPS},
                 {"LPM", NG_EPANET_LPM}, {"CMH", NG_EPANET_CMH},   {"CMD", NG_EPANET_CMD},
                 {"MLD", NG_EPANET_MLD}, {"SI", NG_EPANET_LPS}};
    for (size_t i = 0; i < sizeof units / sizeof *units; i++)
      if (kw(tk->t[1], units[i].word)) {
        net->flow_units = units[i].u;
        return NG_OK;
      }
    return fail(r, line, "[OPTIONS]: flow units '%s' are none of EPANET 2.2's", show(tk->t[1]).s);
  }
  if (kw(k, "PRESSURE") && n >= 1 && !kw(tk->t[1], "EXP")) {
    if (kw(tk->t[1], "PSI"))
      net->pressure_units = NG_EPANET_PSI;
    else if (kw(tk->t[1], "KPA"))
      net->pressure_units = NG_EPANET_KPA;
    else if (kw(tk->t[1], "METERS"))
      net->pressure_units = NG_EPANET_METERS;
    else
      return fail(r, line, "[OPTIONS]: pressure units '%s' are none of PSI, KPA, METERS",
                  show(tk->t[1]).s);
    return NG_OK;
  }
  if (kw(k, "HEADL")) {
    if (n < 1)
      return NG_OK;
    if (kw(tk->t[1], "H-W"))
      net->headloss = NG_EPANET_HW;
    else if (kw(tk->t[1], "D-W"))
      net->headloss = NG_EPANET_DW;
    else if (kw(tk->t[1], "C-M"))
      net->headloss = NG_EPANET_CM;
    else
      return fail(r, line, "[OPTIONS]: head loss formula '%s' is none of H-W, D-W, C-M",
                  show(tk->t[1]).s);
    return NG_OK;
  }
  if (kw(k, "HYDR")) {
    warn(r, line, "[OPTIONS]: HYDRAULICS USE/SAVE (a hydraulics file) is not read");
    return NG_OK;
  }
  if (kw(k, "QUAL") || kw(k, "MAP") || kw(k, "VERI") || kw(k, "UNBA"))
    return NG_OK;
  if (kw(k, "PATT")) {
    if (n < 1)
      return NG_OK;
    r->default_pattern_given = true;
    r->default_pattern_line = line;
    return get_id(r, line, tk->t[1], "default pattern", net->default_pattern_id);
  }
  if (kw(k, "DEMAND") && n >= 1 && kw(tk->t[1], "MODEL")) {
    if (n >= 2 && kw(tk->t[2], "PDA"))
      warn(r, line, "[OPTIONS]: DEMAND MODEL PDA is not read: demands are demand-driven");
    return NG_OK;
  }
  if (kw(k, "BACK") || kw(k, "SEGM"))
    return NG_OK;

  /* numerical options: the value is the second token, the third after a two-word name */
  static const char *kept[] = {"VISC", "SPEC", "TRIAL", "ACCU", "DEMAND"};
  /* solver tuning, water quality and pressure-driven demand parameters: not kept */
  static const char *ignored[] = {"TOLER", "DIFF",      "DAMPLIMIT", "FLOWCHANGE", "HEADERROR",
                                  "MINI",  "REQ",       "PRESSURE",  "HTOL",       "QTOL",
                                  "RQTOL", "CHECKFREQ", "MAXCHECK",  "EMIT"};
  size_t which = 0;
  while (which < sizeof kept / sizeof *kept && !kw(k, kept[which]))
    which++;
  if (which == sizeof kept / sizeof *kept) {
    for (size_t i = 0; i < sizeof ignored / sizeof *ignored; i++)
      if (kw(k, ignored[i]))
        return NG_OK;
    warn(r, line, "[OPTIONS]: '%s' is not read", show(k).s);
    return NG_OK;
  }
  size_t at = (kw(k, "SPEC") || kw(k, "DEMAND")) ? 2 : 1;
  if (n < at)
    return NG_OK;
  double y;
  int rc = get_num(r, line, tk->t[at], show(k).s, &y);
  if (rc)
    return rc;
  if (!(y > 0.0))
    return fail(r, line, "[OPTIONS]: '%s' %g is not positive", show(k).s, y);
  switch (which) {
  case 0:
    net->viscosity = y;
    break;
  case 1:
    net->specific_gravity = y;
    break;
  case 2:
    if (y < 1.0 || y > INT_MAX)
      return fail(r, line, "[OPTIONS]: TRIALS %g is out of [1, %d]", y, INT_MAX);
    net->trials = (long)y;
    break;
  case 3:
    net->accuracy = y < 1e-5 ? 1e-5 : y > 0.1 ? 0.1 : y;
    break;
  default:
    net->demand_multiplier = y;
  }
  return NG_OK;
}

/* ---------------------------------------------------------------------------------------------
 * Id indexes: sorted once, searched by bisection */

typedef struct entry {
  const char *id;
  long line;
  int kind;
  size_t index;
} entry;

typedef struct id_index {
  entry *e;
  size_t n;
} id_index;

static int entry_cmp(const void *a, const void *b) {
  const entry *x = a, *y = b;
  int c = strcmp(x->id, y->id);
  if (c)
    return c;
  return (x->line > y->line) - (x->line < y->line);
}

/* The first entry of that id, or NULL. */
static const entry *index_find(const id_index *ix, const char *id) {
  size_t lo = 0, hi = ix->n;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (strcmp(ix->e[mid].id, id) < 0)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo < ix->n && strcmp(ix->e[lo].id, id) == 0 ? &ix->e[lo] : NULL;
}

static void index_sort(id_index *ix) {
  if (ix->n > 1)
    qsort(ix->e, ix->n, sizeof *ix->e, entry_cmp);
}

/* Flags every id given twice, at the later line. */
static void index_duplicates(reader *r, const id_index *ix, const char *what) {
  for (size_t i = 1; i < ix->n; i++)
    if (strcmp(ix->e[i - 1].id, ix->e[i].id) == 0)
      pend(r, ix->e[i].line, "%s id '%s' is already used at line %ld", what,
           show_str(ix->e[i].id).s, ix->e[i - 1].line);
}

/* ---------------------------------------------------------------------------------------------
 * Units */

static double flow_per_cfs(ng_epanet_flow_units u) {
  static const double per_cfs[] = {1.0,
                                   NG_EPANET_GPM_PER_CFS,
                                   NG_EPANET_MGD_PER_CFS,
                                   NG_EPANET_IMGD_PER_CFS,
                                   NG_EPANET_AFD_PER_CFS,
                                   NG_EPANET_LPS_PER_CFS,
                                   NG_EPANET_LPM_PER_CFS,
                                   NG_EPANET_MLD_PER_CFS,
                                   NG_EPANET_CMH_PER_CFS,
                                   NG_EPANET_CMD_PER_CFS};
  return (unsigned)u < sizeof per_cfs / sizeof *per_cfs ? per_cfs[u] : 1.0;
}

double ng_epanet_flow_per_m3s(ng_epanet_flow_units u) {
  return flow_per_cfs(u) / NG_EPANET_M3_PER_FT3;
}

const char *ng_epanet_flow_units_name(ng_epanet_flow_units u) {
  static const char *names[] = {"CFS", "GPM", "MGD", "IMGD", "AFD",
                                "LPS", "LPM", "MLD", "CMH",  "CMD"};
  return (unsigned)u < sizeof names / sizeof *names ? names[u] : "?";
}

typedef struct units {
  bool si;
  double qcf; /* flow units per cfs */
  double pcf; /* pressure units per ft of head */
} units;

static double u_flow(const units *u, double q) {
  return q / u->qcf * NG_EPANET_M3_PER_FT3;
}

static double u_length(const units *u, double x) {
  return u->si ? x : x * NG_EPANET_M_PER_FT;
}

static double u_diameter(const units *u, double d) {
  return u->si ? d / 1000.0 : d / 12.0 * NG_EPANET_M_PER_FT;
}

static double u_volume(const units *u, double v) {
  return u->si ? v : v * (NG_EPANET_M_PER_FT * NG_EPANET_M_PER_FT * NG_EPANET_M_PER_FT);
}

static double u_pressure_head(const units *u, double p) {
  return p / u->pcf * NG_EPANET_M_PER_FT;
}

/* ---------------------------------------------------------------------------------------------
 * After the file: resolution and conversion */

static long find_pattern(reader *r, const id_index *pats, const char *name, long line,
                         const char *what) {
  if (!name[0])
    return -1;
  const entry *e = index_find(pats, name);
  if (!e) {
    pend(r, line, "%s pattern '%s' is not in [PATTERNS]", what, show_str(name).s);
    return -1;
  }
  return (long)e->index;
}

static long find_curve(reader *r, const id_index *curves, const char *name, long line,
                       const char *what) {
  const entry *e = index_find(curves, name);
  if (!e) {
    pend(r, line, "%s curve '%s' is not in [CURVES]", what, show_str(name).s);
    return -1;
  }
  return (long)e->index;
}

/* Resolves a link's node and marks a junction as joined; false (an error pending) when the node
 * is unknown. */
static bool find_node(reader *r, const id_index *nodes, const char *name, long line,
                      const char *what, ng_epanet_node_ref *ref, bool *linked) {
  const entry *e = index_find(nodes, name);
  if (!e) {
    pend(r, line, "%s node '%s' is not a junction, reservoir or tank", what, show_str(name).s);
    return false;
  }
  ref->kind = (ng_epanet_node_kind)e->kind;
  ref->index = e->index;
  if (ref->kind == NG_EPANET_JUNCTION)
    linked[ref->index] = true;
  return true;
}

/* Records of one id (pattern lines, curve points) grouped: e[] holds the records sorted by (id,
 * line), group g spans e[start[g] .. start[g + 1]), and by_line lists the groups in order of
 * their first line (the order EPANET numbers patterns and curves in). */
typedef struct first_line {
  long line;
  size_t group;
} first_line;

typedef struct group_index {
  entry *e;
  size_t *start;
  first_line *by_line;
  size_t n, groups;
} group_index;

static int first_line_cmp(const void *a, const void *b) {
  const first_line *x = a, *y = b;
  return (x->line > y->line) - (x->line < y->line);
}

static int group_build(group_index *g, vec *records, size_t id_offset, size_t line_offset) {
  memset(g, 0, sizeof *g);
  g->n = records->n;
  g->e = ng_calloc(g->n, sizeof *g->e);
  g->start = ng_calloc(g->n + 1, sizeof *g->start);
  g->by_line = ng_calloc(g->n, sizeof *g->by_line);
  if (!g->e || !g->start || !g->by_line)
    return NG_ENOMEM;
  for (size_t i = 0; i < g->n; i++) {
    const char *rec = (const char *)records->items + i * records->size;
    g->e[i].id = rec + id_offset;
    memcpy(&g->e[i].line, rec + line_offset, sizeof g->e[i].line);
    g->e[i].index = i;
  }
  if (g->n > 1)
    qsort(g->e, g->n, sizeof *g->e, entry_cmp);
  for (size_t i = 0; i < g->n; i++)
    if (i == 0 || strcmp(g->e[i - 1].id, g->e[i].id) != 0)
      g->start[g->groups++] = i;
  g->start[g->groups] = g->n;
  for (size_t k = 0; k < g->groups; k++) {
    g->by_line[k].line = g->e[g->start[k]].line;
    g->by_line[k].group = k;
  }
  if (g->groups > 1)
    qsort(g->by_line, g->groups, sizeof *g->by_line, first_line_cmp);
  return NG_OK;
}

static void group_free(group_index *g) {
  free(g->e);
  free(g->start);
  free(g->by_line);
  memset(g, 0, sizeof *g);
}

static int build_patterns(reader *r, id_index *pats) {
  ng_epanet_network *net = r->net;
  group_index g;
  int rc = group_build(&g, &r->patterns, offsetof(pattern_rec, id), offsetof(pattern_rec, line));
  if (rc)
    goto fail;
  net->patterns = ng_calloc(g.groups, sizeof *net->patterns);
  pats->e = ng_calloc(g.groups, sizeof *pats->e);
  if (!net->patterns || !pats->e) {
    rc = NG_ENOMEM;
    goto fail;
  }
  for (size_t k = 0; k < g.groups; k++) {
    size_t grp = g.by_line[k].group;
    ng_epanet_pattern *p = &net->patterns[net->n_patterns++];
    size_t total = 0;
    for (size_t i = g.start[grp]; i < g.start[grp + 1]; i++)
      total += AT(r->patterns, pattern_rec, g.e[i].index)->n; /* <= the pool's size */
    const pattern_rec *first = AT(r->patterns, pattern_rec, g.e[g.start[grp]].index);
    memcpy(p->id, first->id, ID_SIZE);
    p->line = first->line;
    p->multipliers = ng_calloc(total, sizeof *p->multipliers);
    if (!p->multipliers) {
      rc = NG_ENOMEM;
      goto fail;
    }
    for (size_t i = g.start[grp]; i < g.start[grp + 1]; i++) {
      const pattern_rec *pr = AT(r->patterns, pattern_rec, g.e[i].index);
      memcpy(p->multipliers + p->n, AT(r->mult, double, pr->first), pr->n * sizeof(double));
      p->n += pr->n;
    }
    pats->e[k].id = p->id;
    pats->e[k].line = p->line;
    pats->e[k].index = k;
  }
  pats->n = net->n_patterns;
  index_sort(pats);
  group_free(&g);
  return NG_OK;
fail:
  group_free(&g);
  return rc;
}

static int build_curves(reader *r, id_index *curves) {
  ng_epanet_network *net = r->net;
  group_index g;
  int rc = group_build(&g, &r->points, offsetof(point_rec, id), offsetof(point_rec, line));
  if (rc)
    goto fail;
  net->curves = ng_calloc(g.groups, sizeof *net->curves);
  curves->e = ng_calloc(g.groups, sizeof *curves->e);
  if (!net->curves || !curves->e) {
    rc = NG_ENOMEM;
    goto fail;
  }
  for (size_t k = 0; k < g.groups; k++) {
    size_t grp = g.by_line[k].group, n = g.start[grp + 1] - g.start[grp];
    ng_epanet_curve *c = &net->curves[net->n_curves++];
    const point_rec *first = AT(r->points, point_rec, g.e[g.start[grp]].index);
    memcpy(c->id, first->id, ID_SIZE);
    c->line = first->line;
    c->x = ng_calloc(n, sizeof *c->x);
    c->y = ng_calloc(n, sizeof *c->y);
    c->x_si = ng_calloc(n, sizeof *c->x_si);
    c->y_si = ng_calloc(n, sizeof *c->y_si);
    if (!c->x || !c->y || !c->x_si || !c->y_si) {
      rc = NG_ENOMEM;
      goto fail;
    }
    for (size_t i = 0; i < n; i++) {
      const point_rec *p = AT(r->points, point_rec, g.e[g.start[grp] + i].index);
      c->x[i] = c->x_si[i] = p->x;
      c->y[i] = c->y_si[i] = p->y;
      if (i > 0 && !(p->x > c->x[i - 1]))
        pend(r, p->line, "curve '%s': x %g does not exceed the previous point's %g",
             show_str(c->id).s, p->x, c->x[i - 1]);
    }
    c->n = n;
    curves->e[k].id = c->id;
    curves->e[k].line = c->line;
    curves->e[k].index = k;
  }
  curves->n = net->n_curves;
  index_sort(curves);
  group_free(&g);
  return NG_OK;
fail:
  group_free(&g);
  return rc;
}

static void use_curve(reader *r, long c, ng_epanet_curve_use use, long line) {
  if (c < 0)
    return;
  ng_epanet_curve *cv = &r->net->curves[c];
  if (cv->use != NG_EPANET_CURVE_UNUSED && cv->use != use) {
    warn(r, line, "curve '%s' serves two purposes: its points keep the units of the first",
         show_str(cv->id).s);
    return;
  }
  cv->use = use;
}

/* Converts each used curve's points to SI by their use. */
static void convert_curves(ng_epanet_network *net, const units *u) {
  for (size_t k = 0; k < net->n_curves; k++) {
    ng_epanet_curve *c = &net->curves[k];
    for (size_t i = 0; i < c->n; i++) {
      switch (c->use) {
      case NG_EPANET_CURVE_PUMP:
      case NG_EPANET_CURVE_HEADLOSS:
        c->x_si[i] = u_flow(u, c->x[i]);
        c->y_si[i] = u_length(u, c->y[i]);
        break;
      case NG_EPANET_CURVE_VOLUME:
        c->x_si[i] = u_length(u, c->x[i]);
        c->y_si[i] = u_volume(u, c->y[i]);
        break;
      case NG_EPANET_CURVE_UNUSED:
        break;
      }
    }
  }
}

static int build_nodes(reader *r, const id_index *pats, const id_index *curves, id_index *nodes) {
  ng_epanet_network *net = r->net;
  size_t nj = r->junctions.n, nr = r->reservoirs.n, nt = r->tanks.n, total;
  if (!ng_size_add(nj, nr, &total) || !ng_size_add(total, nt, &total))
    return NG_ENOMEM;
  net->junctions = ng_calloc(nj, sizeof *net->junctions);
  net->reservoirs = ng_calloc(nr, sizeof *net->reservoirs);
  net->tanks = ng_calloc(nt, sizeof *net->tanks);
  nodes->e = ng_calloc(total, sizeof *nodes->e);
  if (!net->junctions || !net->reservoirs || !net->tanks || !nodes->e)
    return NG_ENOMEM;
  for (size_t i = 0; i < nj; i++) {
    const junction_rec *j = AT(r->junctions, junction_rec, i);
    memcpy(net->junctions[i].id, j->id, ID_SIZE);
    net->junctions[i].line = j->line;
    nodes->e[nodes->n++] = (entry){j->id, j->line, NG_EPANET_JUNCTION, i};
  }
  for (size_t i = 0; i < nr; i++) {
    const reservoir_rec *v = AT(r->reservoirs, reservoir_rec, i);
    ng_epanet_reservoir *o = &net->reservoirs[i];
    memcpy(o->id, v->id, ID_SIZE);
    o->line = v->line;
    o->pattern = find_pattern(r, pats, v->pattern, v->line, "reservoir");
    nodes->e[nodes->n++] = (entry){v->id, v->line, NG_EPANET_RESERVOIR, i};
  }
  for (size_t i = 0; i < nt; i++) {
    const tank_rec *t = AT(r->tanks, tank_rec, i);
    ng_epanet_tank *o = &net->tanks[i];
    memcpy(o->id, t->id, ID_SIZE);
    o->line = t->line;
    o->volume_curve = t->curve[0] ? find_curve(r, curves, t->curve, t->line, "tank volume") : -1;
    use_curve(r, o->volume_curve, NG_EPANET_CURVE_VOLUME, t->line);
    if (!(t->init <= t->max && t->min <= t->max && t->init >= t->min))
      pend(r, t->line, "tank '%s': initial level %g is not within [%g, %g]", show_str(t->id).s,
           t->init, t->min, t->max);
    if (t->diameter == 0.0)
      pend(r, t->line, "tank '%s' has diameter 0 (EPANET would make it a reservoir)",
           show_str(t->id).s);
    if (o->volume_curve >= 0) {
      const ng_epanet_curve *c = &net->curves[o->volume_curve];
      if (t->min < c->x[0] || t->max > c->x[c->n - 1])
        pend(r, t->line, "tank '%s': levels [%g, %g] leave its volume curve '%s'",
             show_str(t->id).s, t->min, t->max, show_str(c->id).s);
    }
    nodes->e[nodes->n++] = (entry){t->id, t->line, NG_EPANET_TANK, i};
  }
  net->n_junctions = nj;
  net->n_reservoirs = nr;
  net->n_tanks = nt;
  index_sort(nodes);
  index_duplicates(r, nodes, "node");
  return NG_OK;
}

static int build_links(reader *r, const id_index *nodes, const id_index *pats,
                       const id_index *curves, id_index *links, bool *linked) {
  ng_epanet_network *net = r->net;
  size_t np = r->pipes.n, nu = r->pumps.n, nv = r->valves.n, total;
  if (!ng_size_add(np, nu, &total) || !ng_size_add(total, nv, &total))
    return NG_ENOMEM;
  net->pipes = ng_calloc(np, sizeof *net->pipes);
  net->pumps = ng_calloc(nu, sizeof *net->pumps);
  net->valves = ng_calloc(nv, sizeof *net->valves);
  links->e = ng_calloc(total, sizeof *links->e);
  if (!net->pipes || !net->pumps || !net->valves || !links->e)
    return NG_ENOMEM;
  for (size_t i = 0; i < np; i++) {
    const pipe_rec *p = AT(r->pipes, pipe_rec, i);
    ng_epanet_pipe *o = &net->pipes[i];
    memcpy(o->id, p->id, ID_SIZE);
    o->line = p->line;
    find_node(r, nodes, p->n1, p->line, "pipe start", &o->node1, linked);
    find_node(r, nodes, p->n2, p->line, "pipe end", &o->node2, linked);
    links->e[links->n++] = (entry){p->id, p->line, NG_EPANET_PIPE, i};
  }
  for (size_t i = 0; i < nu; i++) {
    const pump_rec *p = AT(r->pumps, pump_rec, i);
    ng_epanet_pump *o = &net->pumps[i];
    memcpy(o->id, p->id, ID_SIZE);
    o->line = p->line;
    find_node(r, nodes, p->n1, p->line, "pump start", &o->node1, linked);
    find_node(r, nodes, p->n2, p->line, "pump end", &o->node2, linked);
    long c = p->has_curve ? find_curve(r, curves, p->curve, p->line, "pump head") : -1;
    o->head_curve = p->power_wins ? -1 : c;
    use_curve(r, o->head_curve, NG_EPANET_CURVE_PUMP, p->line);
    o->pattern = find_pattern(r, pats, p->pattern, p->line, "pump speed");
    links->e[links->n++] = (entry){p->id, p->line, NG_EPANET_PUMP, i};
  }
  for (size_t i = 0; i < nv; i++) {
    const valve_rec *v = AT(r->valves, valve_rec, i);
    ng_epanet_valve *o = &net->valves[i];
    memcpy(o->id, v->id, ID_SIZE);
    o->line = v->line;
    bool known = find_node(r, nodes, v->n1, v->line, "valve start", &o->node1, linked);
    known = find_node(r, nodes, v->n2, v->line, "valve end", &o->node2, linked) && known;
    o->curve = v->type == NG_EPANET_GPV ? find_curve(r, curves, v->curve, v->line, "GPV") : -1;
    use_curve(r, o->curve, NG_EPANET_CURVE_HEADLOSS, v->line);
    if ((v->type == NG_EPANET_PRV || v->type == NG_EPANET_PSV || v->type == NG_EPANET_FCV) &&
        known && (o->node1.kind != NG_EPANET_JUNCTION || o->node2.kind != NG_EPANET_JUNCTION))
      pend(r, v->line, "valve '%s': a PRV, PSV or FCV cannot join a tank or reservoir",
           show_str(v->id).s);
    links->e[links->n++] = (entry){v->id, v->line, NG_EPANET_VALVE, i};
  }
  net->n_pipes = np;
  net->n_pumps = nu;
  net->n_valves = nv;
  index_sort(links);
  index_duplicates(r, links, "link");
  return NG_OK;
}

/* [STATUS] lines in file order, as EPANET's changestatus(). */
static void apply_statuses(reader *r, const id_index *links) {
  for (size_t i = 0; i < r->statuses.n; i++) {
    const status_rec *s = AT(r->statuses, status_rec, i);
    const entry *e = index_find(links, s->link);
    if (!e) {
      pend(r, s->line, "[STATUS]: link '%s' is not a pipe, pump or valve", show_str(s->link).s);
      continue;
    }
    if (e->kind == NG_EPANET_PIPE) {
      pipe_rec *p = AT(r->pipes, pipe_rec, e->index);
      if (p->status == NG_EPANET_CV)
        pend(r, s->line, "[STATUS]: pipe '%s' has a check valve, whose status is fixed",
             show_str(s->link).s);
      else if (s->what != ST_VALUE)
        p->status = s->what == ST_OPEN ? NG_EPANET_OPEN : NG_EPANET_CLOSED;
    } else if (e->kind == NG_EPANET_PUMP) {
      pump_rec *p = AT(r->pumps, pump_rec, e->index);
      p->speed = s->what == ST_VALUE ? s->value : s->what == ST_OPEN ? 1.0 : 0.0;
      p->status = p->speed == 0.0 ? NG_EPANET_CLOSED : NG_EPANET_OPEN;
    } else {
      valve_rec *v = AT(r->valves, valve_rec, e->index);
      if (s->what == ST_VALUE) {
        if (v->type == NG_EPANET_GPV) {
          pend(r, s->line, "[STATUS]: GPV '%s' takes no setting", show_str(s->link).s);
          continue;
        }
        v->setting = s->value;
        v->status = NG_EPANET_ACTIVE;
      } else {
        v->status = s->what == ST_OPEN ? NG_EPANET_OPEN : NG_EPANET_CLOSED;
      }
    }
  }
}

static int build_demands(reader *r, const id_index *nodes, const id_index *pats) {
  ng_epanet_network *net = r->net;
  size_t nj = net->n_junctions, total = 0;
  size_t *count = ng_calloc(nj, sizeof *count);
  if (!count)
    return NG_ENOMEM;
  for (size_t i = 0; i < r->demands.n; i++) {
    demand_rec *d = AT(r->demands, demand_rec, i);
    const entry *e = index_find(nodes, d->node);
    d->junction = SIZE_MAX;
    if (!e) {
      pend(r, d->line, "[DEMANDS]: node '%s' is not a junction, reservoir or tank",
           show_str(d->node).s);
    } else if (e->kind != NG_EPANET_JUNCTION) {
      warn(r, d->line, "[DEMANDS]: node '%s' is no junction: ignored, as EPANET does",
           show_str(d->node).s);
    } else {
      d->junction = e->index;
      count[e->index]++;
    }
  }
  for (size_t j = 0; j < nj; j++)
    total += count[j] ? count[j] : 1; /* <= records, no overflow */
  net->demands = ng_calloc(total, sizeof *net->demands);
  if (!net->demands) {
    free(count);
    return NG_ENOMEM;
  }
  size_t at = 0;
  for (size_t j = 0; j < nj; j++) {
    net->junctions[j].first_demand = at;
    net->junctions[j].n_demands = count[j] ? count[j] : 1;
    if (!count[j]) { /* the [JUNCTIONS] demand */
      const junction_rec *jr = AT(r->junctions, junction_rec, j);
      ng_epanet_demand *o = &net->demands[at];
      o->base_m3s = jr->demand;
      o->pattern = find_pattern(r, pats, jr->pattern, jr->line, "junction");
      o->line = jr->line;
    }
    at += net->junctions[j].n_demands;
    count[j] = 0; /* reused as the fill position */
  }
  for (size_t i = 0; i < r->demands.n; i++) {
    const demand_rec *d = AT(r->demands, demand_rec, i);
    if (d->junction == SIZE_MAX)
      continue;
    ng_epanet_junction *j = &net->junctions[d->junction];
    ng_epanet_demand *o = &net->demands[j->first_demand + count[d->junction]++];
    o->base_m3s = d->base;
    o->pattern = find_pattern(r, pats, d->pattern, d->line, "demand");
    memcpy(o->category, d->category, ID_SIZE);
    o->line = d->line;
  }
  net->n_demands = total;
  free(count);
  return NG_OK;
}

static void apply_coordinates(reader *r, const id_index *nodes) {
  ng_epanet_network *net = r->net;
  for (size_t i = 0; i < r->xys.n; i++) {
    const xy_rec *c = AT(r->xys, xy_rec, i);
    const entry *e = index_find(nodes, c->node);
    if (!e) {
      warn(r, c->line, "[COORDINATES]: node '%s' is unknown: ignored", show_str(c->node).s);
      continue;
    }
    bool *has;
    double *x, *y;
    if (e->kind == NG_EPANET_JUNCTION) {
      has = &net->junctions[e->index].has_xy;
      x = &net->junctions[e->index].x;
      y = &net->junctions[e->index].y;
    } else if (e->kind == NG_EPANET_RESERVOIR) {
      has = &net->reservoirs[e->index].has_xy;
      x = &net->reservoirs[e->index].x;
      y = &net->reservoirs[e->index].y;
    } else {
      has = &net->tanks[e->index].has_xy;
      x = &net->tanks[e->index].x;
      y = &net->tanks[e->index].y;
    }
    if (!*has)
      net->n_coordinates++;
    *has = true;
    *x = c->x;
    *y = c->y;
  }
}

/* Fills the network's values in SI from the records, once the options are known. */
static void convert(reader *r) {
  ng_epanet_network *net = r->net;
  units u;
  u.si = net->flow_units >= NG_EPANET_LPS;
  net->si = u.si;
  if (!u.si)
    net->pressure_units = NG_EPANET_PSI;
  else if (net->pressure_units == NG_EPANET_PSI)
    net->pressure_units = NG_EPANET_METERS;
  u.qcf = flow_per_cfs(net->flow_units);
  double sg = net->specific_gravity;
  if (!u.si)
    u.pcf = NG_EPANET_PSI_PER_FT * sg;
  else if (net->pressure_units == NG_EPANET_METERS)
    u.pcf = NG_EPANET_M_PER_FT * sg;
  else
    u.pcf = NG_EPANET_KPA_PER_PSI * NG_EPANET_PSI_PER_FT * sg;

  /* EPANET reads a viscosity above 1e-3 as a multiple of water's, a smaller one as the value */
  double visc = net->viscosity, ft2 = NG_EPANET_M_PER_FT * NG_EPANET_M_PER_FT;
  if (visc > 1e-3)
    net->viscosity_m2s = visc * NG_EPANET_VISCOSITY_FT2_S * ft2;
  else
    net->viscosity_m2s = u.si ? visc : visc * ft2;

  for (size_t i = 0; i < net->n_junctions; i++)
    net->junctions[i].elevation_m = u_length(&u, AT(r->junctions, junction_rec, i)->elevation);
  for (size_t i = 0; i < net->n_demands; i++)
    net->demands[i].base_m3s = u_flow(&u, net->demands[i].base_m3s);
  for (size_t i = 0; i < net->n_reservoirs; i++)
    net->reservoirs[i].head_m = u_length(&u, AT(r->reservoirs, reservoir_rec, i)->head);
  for (size_t i = 0; i < net->n_tanks; i++) {
    const tank_rec *t = AT(r->tanks, tank_rec, i);
    ng_epanet_tank *o = &net->tanks[i];
    o->elevation_m = u_length(&u, t->elevation);
    o->init_level_m = u_length(&u, t->init);
    o->min_level_m = u_length(&u, t->min);
    o->max_level_m = u_length(&u, t->max);
    o->diameter_m = u_length(&u, t->diameter);
    o->min_volume_m3 = u_volume(&u, t->min_volume);
  }
  for (size_t i = 0; i < net->n_pipes; i++) {
    const pipe_rec *p = AT(r->pipes, pipe_rec, i);
    ng_epanet_pipe *o = &net->pipes[i];
    o->length = p->length;
    o->diameter = p->diameter;
    o->length_m = u_length(&u, p->length);
    o->diameter_m = u_diameter(&u, p->diameter);
    o->roughness = p->roughness;
    o->minor_loss = p->minor_loss;
    o->status = p->status;
  }
  for (size_t i = 0; i < net->n_pumps; i++) {
    const pump_rec *p = AT(r->pumps, pump_rec, i);
    ng_epanet_pump *o = &net->pumps[i];
    o->power_w =
        p->power_wins ? (u.si ? p->power * 1000.0 : p->power * NG_EPANET_KW_PER_HP * 1000.0) : 0.0;
    o->speed = p->speed;
    o->status = p->status;
  }
  for (size_t i = 0; i < net->n_valves; i++) {
    const valve_rec *v = AT(r->valves, valve_rec, i);
    ng_epanet_valve *o = &net->valves[i];
    o->type = v->type;
    o->diameter_m = u_diameter(&u, v->diameter);
    o->setting = v->setting;
    o->minor_loss = v->minor_loss;
    o->status = v->status;
    switch (v->type) {
    case NG_EPANET_PRV:
    case NG_EPANET_PSV:
    case NG_EPANET_PBV:
      o->setting_si = u_pressure_head(&u, v->setting);
      break;
    case NG_EPANET_FCV:
      o->setting_si = u_flow(&u, v->setting);
      break;
    case NG_EPANET_TCV:
      o->setting_si = v->setting;
      break;
    case NG_EPANET_GPV:
      o->setting_si = 0.0;
      break;
    }
  }
  convert_curves(net, &u);
}

static int finish(reader *r) {
  ng_epanet_network *net = r->net;
  id_index pats = {0}, curves = {0}, nodes = {0}, links = {0};
  bool *linked = NULL;
  int rc = build_patterns(r, &pats);
  if (!rc)
    rc = build_curves(r, &curves);
  if (!rc)
    rc = build_nodes(r, &pats, &curves, &nodes);
  if (!rc) {
    linked = ng_calloc(net->n_junctions, sizeof *linked);
    rc = linked ? NG_OK : NG_ENOMEM;
  }
  if (!rc)
    rc = build_links(r, &nodes, &pats, &curves, &links, linked);
  if (!rc) {
    apply_statuses(r, &links);
    rc = build_demands(r, &nodes, &pats);
  }
  if (rc) {
    oom(r);
    goto done;
  }
  apply_coordinates(r, &nodes);
  for (size_t i = 0; i < net->n_junctions; i++)
    if (!linked[i])
      pend(r, net->junctions[i].line, "junction '%s' is joined by no link",
           show_str(net->junctions[i].id).s);
  const entry *dp = index_find(&pats, net->default_pattern_id);
  net->default_pattern = dp ? (long)dp->index : -1;
  if (!dp && r->default_pattern_given)
    warn(r, r->default_pattern_line,
         "[OPTIONS]: default pattern '%s' is not in [PATTERNS]: demands without a pattern "
         "stay constant",
         show_str(net->default_pattern_id).s);
  if (net->pattern_step_s <= 0)
    net->pattern_step_s = 3600;
  if (r->pending_line > 0) {
    rc = ng_error_set_line(r->err, NG_EINVAL, "", r->pending_line, "%s", r->pending);
    goto done;
  }
  if (net->n_reservoirs + net->n_tanks == 0) {
    rc = ng_error_set_line(r->err, NG_EINVAL, "", 0,
                           "the network has no reservoir or tank to fix its heads");
    goto done;
  }
  convert(r);
  net->n_controls = r->controls.n;
  net->controls = r->controls.items; /* ownership moves to the network */
  r->controls.items = NULL;
  r->controls.n = r->controls.cap = 0;
done:
  free(pats.e);
  free(curves.e);
  free(nodes.e);
  free(links.e);
  free(linked);
  return rc;
}

/* ---------------------------------------------------------------------------------------------
 * The line loop */

static void defaults(ng_epanet_network *net) {
  memset(net, 0, sizeof *net);
  net->flow_units = NG_EPANET_GPM;
  net->headloss = NG_EPANET_HW;
  net->pressure_units = NG_EPANET_PSI;
  memcpy(net->default_pattern_id, "1", 2);
  net->default_pattern = -1;
  net->demand_multiplier = 1.0;
  net->viscosity = 1.0;
  net->specific_gravity = 1.0;
  net->trials = 200;
  net->accuracy = 0.001;
  net->hydraulic_step_s = 3600;
  net->pattern_step_s = 3600;
}

static int read_line(reader *r, section *sect, bool *warned, long line, const char *s,
                     const char *e) {
  if (memchr(s, '\0', (size_t)(e - s)))
    return fail(r, line, "a NUL character in the text");
  if ((size_t)(e - s) > NG_EPANET_LINE_MAX)
    return fail(r, line, "a line of %zu characters: EPANET 2.2 reads at most %d", (size_t)(e - s),
                NG_EPANET_LINE_MAX);
  tokens tk;
  tokenize(s, e, &tk);
  if (tk.n == 0)
    return NG_OK;
  if (tk.t[0].len > 0 && tk.t[0].s[0] == '[') {
    for (size_t k = 0; k < sizeof sections / sizeof *sections; k++)
      if (kw(tk.t[0], sections[k].name)) {
        *sect = (section)k;
        *warned = false;
        return NG_OK;
      }
    if (!memchr(tk.t[0].s, ']', tk.t[0].len))
      return fail(r, line, "section header '%s' lacks its closing ']'", show(tk.t[0]).s);
    return fail(r, line, "'%s' is no EPANET 2.2 section header", show(tk.t[0]).s);
  }
  if (*sect == S_NONE)
    return fail(r, line, "data before any section header");
  if (sections[*sect].handling != READ) {
    if (sections[*sect].handling == SKIP_WARN && !*warned) {
      warn(r, line, "%s is not read: %s", sections[*sect].name, sections[*sect].why);
      *warned = true;
    }
    return NG_OK;
  }
  if (*sect == S_TITLE) {
    read_title(r, s, e);
    return NG_OK;
  }
  if (tk.overflow)
    return fail(r, line, "%s: more than %d items on a line (EPANET would drop the rest)",
                sections[*sect].name, NG_EPANET_TOKENS_MAX);
  switch (*sect) {
  case S_JUNCTIONS:
    return read_junction(r, line, &tk);
  case S_RESERVOIRS:
  case S_TANKS:
    return read_tank_or_reservoir(r, line, &tk, *sect);
  case S_PIPES:
    return read_pipe(r, line, &tk);
  case S_PUMPS:
    return read_pump(r, line, &tk);
  case S_VALVES:
    return read_valve(r, line, &tk);
  case S_DEMANDS:
    return read_demand(r, line, &tk);
  case S_PATTERNS:
    return read_pattern(r, line, &tk);
  case S_CURVES:
    return read_curve(r, line, &tk);
  case S_STATUS:
    return read_status(r, line, &tk);
  case S_COORDINATES:
    return read_coordinate(r, line, &tk);
  case S_CONTROLS:
    return read_control(r, line, s, e);
  case S_TIMES:
    return read_time(r, line, &tk);
  case S_OPTIONS:
    return read_option(r, line, &tk);
  default:
    return NG_OK;
  }
}

static void reader_free(reader *r) {
  vec *all[] = {&r->junctions, &r->reservoirs, &r->tanks, &r->pipes,  &r->pumps,    &r->valves,
                &r->demands,   &r->patterns,   &r->mult,  &r->points, &r->statuses, &r->xys};
  for (size_t i = 0; i < sizeof all / sizeof *all; i++)
    free(all[i]->items);
  for (size_t i = 0; i < r->controls.n; i++)
    free(AT(r->controls, ng_epanet_control, i)->text);
  free(r->controls.items);
}

int ng_epanet_read(ng_epanet_network *net, const char *text, size_t len, ng_io_warnings *warnings,
                   ng_error *err) {
  if (!net)
    return ng_error_set(err, NG_EINVAL, "", "no network to read into");
  defaults(net);
  if (!text && len > 0)
    return ng_error_set(err, NG_EINVAL, "", "no text");
  if (!text)
    text = ""; /* no arithmetic on a null pointer */
  reader r;
  memset(&r, 0, sizeof r);
  r.net = net;
  r.warnings = warnings;
  r.err = err;
  r.junctions.size = sizeof(junction_rec);
  r.reservoirs.size = sizeof(reservoir_rec);
  r.tanks.size = sizeof(tank_rec);
  r.pipes.size = sizeof(pipe_rec);
  r.pumps.size = sizeof(pump_rec);
  r.valves.size = sizeof(valve_rec);
  r.demands.size = sizeof(demand_rec);
  r.patterns.size = sizeof(pattern_rec);
  r.mult.size = sizeof(double);
  r.points.size = sizeof(point_rec);
  r.statuses.size = sizeof(status_rec);
  r.xys.size = sizeof(xy_rec);
  r.controls.size = sizeof(ng_epanet_control);

  const char *p = text, *end = text + len;
  if (len >= 3 && memcmp(p, "\xEF\xBB\xBF", 3) == 0) /* a UTF-8 byte order mark */
    p += 3;
  section sect = S_NONE;
  bool warned = false;
  int rc = NG_OK;
  for (long line = 1; p < end && sect != S_END; line++) {
    const char *nl = memchr(p, '\n', (size_t)(end - p));
    const char *e = nl ? nl : end;
    rc = read_line(&r, &sect, &warned, line, p, e);
    if (rc)
      goto fail;
    p = nl ? nl + 1 : end;
  }
  rc = finish(&r);
  if (!rc && r.oom)
    rc = oom(&r);
  if (rc)
    goto fail;
  reader_free(&r);
  return NG_OK;
fail:
  reader_free(&r);
  ng_epanet_free(net);
  return rc;
}

static void network_release(ng_epanet_network *net) {
  for (size_t i = 0; i < net->n_patterns && net->patterns; i++)
    free(net->patterns[i].multipliers);
  for (size_t i = 0; i < net->n_curves && net->curves; i++) {
    free(net->curves[i].x);
    free(net->curves[i].y);
    free(net->curves[i].x_si);
    free(net->curves[i].y_si);
  }
  for (size_t i = 0; i < net->n_controls && net->controls; i++)
    free(net->controls[i].text);
  free(net->junctions);
  free(net->reservoirs);
  free(net->tanks);
  free(net->demands);
  free(net->pipes);
  free(net->pumps);
  free(net->valves);
  free(net->patterns);
  free(net->curves);
  free(net->controls);
}

void ng_epanet_free(ng_epanet_network *net) {
  if (!net)
    return;
  network_release(net);
  memset(net, 0, sizeof *net);
}

/* ---------------------------------------------------------------------------------------------
 * Time 0 */

size_t ng_epanet_pattern_period(const ng_epanet_network *net, long t_s, size_t n) {
  if (n == 0)
    return 0;
  long step = net->pattern_step_s > 0 ? net->pattern_step_s : 3600;
  long t = t_s > 0 ? t_s : 0, start = net->pattern_start_s > 0 ? net->pattern_start_s : 0;
  long period = (t > LONG_MAX - start ? LONG_MAX : t + start) / step;
  return (size_t)((unsigned long)period % n);
}

static double multiplier_at_zero(const ng_epanet_network *net, long pattern) {
  if (pattern < 0 || (size_t)pattern >= net->n_patterns)
    return 1.0;
  const ng_epanet_pattern *p = &net->patterns[pattern];
  return p->n ? p->multipliers[ng_epanet_pattern_period(net, 0, p->n)] : 1.0;
}

int ng_epanet_state_at_zero(const ng_epanet_network *net, double *demand_m3s,
                            double *reservoir_head_m, ng_error *err) {
  if (!net)
    return ng_error_set(err, NG_EINVAL, "", "no network");
  for (size_t i = 0; demand_m3s && i < net->n_junctions; i++) {
    const ng_epanet_junction *j = &net->junctions[i];
    double sum = 0.0;
    for (size_t k = 0; k < j->n_demands; k++) {
      const ng_epanet_demand *d = &net->demands[j->first_demand + k];
      long pat = d->pattern >= 0 ? d->pattern : net->default_pattern;
      sum += d->base_m3s * multiplier_at_zero(net, pat) * net->demand_multiplier;
    }
    demand_m3s[i] = sum;
  }
  for (size_t i = 0; reservoir_head_m && i < net->n_reservoirs; i++) {
    const ng_epanet_reservoir *v = &net->reservoirs[i];
    reservoir_head_m[i] = v->head_m * multiplier_at_zero(net, v->pattern);
  }
  return NG_OK;
}

/* ---------------------------------------------------------------------------------------------
 * Lookups */

/* The index of the element whose id (at offset `at` of each size-byte element) is id. */
static bool find_id(const void *items, size_t n, size_t size, size_t at, const char *id,
                    size_t *index) {
  for (size_t i = 0; i < n; i++)
    if (strcmp((const char *)items + i * size + at, id) == 0) {
      *index = i;
      return true;
    }
  return false;
}

bool ng_epanet_find_node(const ng_epanet_network *net, const char *id, ng_epanet_node_ref *out) {
  if (!net || !id)
    return false;
  size_t i;
  if (find_id(net->junctions, net->n_junctions, sizeof *net->junctions,
              offsetof(ng_epanet_junction, id), id, &i))
    *out = (ng_epanet_node_ref){NG_EPANET_JUNCTION, i};
  else if (find_id(net->reservoirs, net->n_reservoirs, sizeof *net->reservoirs,
                   offsetof(ng_epanet_reservoir, id), id, &i))
    *out = (ng_epanet_node_ref){NG_EPANET_RESERVOIR, i};
  else if (find_id(net->tanks, net->n_tanks, sizeof *net->tanks, offsetof(ng_epanet_tank, id), id,
                   &i))
    *out = (ng_epanet_node_ref){NG_EPANET_TANK, i};
  else
    return false;
  return true;
}

bool ng_epanet_find_link(const ng_epanet_network *net, const char *id, ng_epanet_link_kind *kind,
                         size_t *index) {
  if (!net || !id)
    return false;
  if (find_id(net->pipes, net->n_pipes, sizeof *net->pipes, offsetof(ng_epanet_pipe, id), id,
              index))
    *kind = NG_EPANET_PIPE;
  else if (find_id(net->pumps, net->n_pumps, sizeof *net->pumps, offsetof(ng_epanet_pump, id), id,
                   index))
    *kind = NG_EPANET_PUMP;
  else if (find_id(net->valves, net->n_valves, sizeof *net->valves, offsetof(ng_epanet_valve, id),
                   id, index))
    *kind = NG_EPANET_VALVE;
  else
    return false;
  return true;
}

/* ---------------------------------------------------------------------------------------------
 * Controls */

/* A token as a NUL-terminated id; false when it is longer than an id can be. */
static bool token_id(token t, char out[ID_SIZE]) {
  if (t.len > NG_EPANET_ID_MAX)
    return false;
  memcpy(out, t.s, t.len);
  out[t.len] = '\0';
  return true;
}

int ng_epanet_parse_control(const ng_epanet_network *net, const ng_epanet_control *c,
                            ng_epanet_control_action *out, ng_error *err) {
  memset(out, 0, sizeof *out);
  const char *text = c->text ? c->text : "";
  tokens tk;
  tokenize(text, text + strlen(text), &tk);
  long line = c->line;
  if (tk.n < 6)
    return ng_error_set_line(err, NG_EINVAL, "", line,
                             "[CONTROLS]: a control needs LINK id setting IF|AT ... (%zu items)",
                             tk.n);
  char id[ID_SIZE];
  if (!token_id(tk.t[1], id) || !ng_epanet_find_link(net, id, &out->link_kind, &out->link))
    return ng_error_set_line(err, NG_EINVAL, "", line, "[CONTROLS]: unknown link '%s'",
                             show(tk.t[1]).s);
  bool pump = out->link_kind == NG_EPANET_PUMP, pipe = out->link_kind == NG_EPANET_PIPE;
  bool gpv = out->link_kind == NG_EPANET_VALVE && net->valves[out->link].type == NG_EPANET_GPV;
  if (pipe && net->pipes[out->link].status == NG_EPANET_CV)
    return ng_error_set_line(err, NG_EINVAL, "", line,
                             "[CONTROLS]: pipe '%s' has a check valve, which no control may set",
                             show(tk.t[1]).s);
  token set = tk.t[2];
  if (kw(set, "OPEN") || kw(set, "CLOSED")) {
    bool open = kw(set, "OPEN");
    out->status = open ? NG_EPANET_OPEN : NG_EPANET_CLOSED;
    out->has_setting = pump;
    out->setting = pump && open ? 1.0 : 0.0;
  } else {
    double v;
    if (gpv || !ng_io_parse_double(set.s, set.len, &v))
      return ng_error_set_line(err, NG_EINVAL, "", line,
                               "[CONTROLS]: setting '%s' is not OPEN, CLOSED or %s", show(set).s,
                               gpv ? "(for a GPV) anything else" : "a number");
    if ((pump || pipe) && v < 0.0)
      return ng_error_set_line(err, NG_EINVAL, "", line, "[CONTROLS]: setting %g is negative", v);
    out->has_setting = !pipe;
    out->setting = v;
    out->status =
        (pump || pipe) ? (v == 0.0 ? NG_EPANET_CLOSED : NG_EPANET_OPEN) : NG_EPANET_ACTIVE;
  }
  if (kw(tk.t[4], "TIME") || kw(tk.t[4], "CLOCKTIME")) {
    out->kind = kw(tk.t[4], "TIME") ? NG_EPANET_CONTROL_TIMER : NG_EPANET_CONTROL_TIME_OF_DAY;
    token none = {tk.t[5].s, 0};
    double h = 0.0;
    if (tk.n == 6)
      h = hours(tk.t[5], none);
    else if (tk.n == 7)
      h = hours(tk.t[5], tk.t[6]);
    /* EPANET's bound on times (twice the seconds fit a long) */
    if (!(h >= 0.0 && h < (double)LONG_MAX / 7200.0))
      return ng_error_set_line(err, NG_EINVAL, "", line, "[CONTROLS]: '%s' is no time",
                               show(tk.t[5]).s);
    out->time_s = (long)(3600.0 * h);
    if (out->kind == NG_EPANET_CONTROL_TIME_OF_DAY)
      out->time_s %= 86400;
    return NG_OK;
  }
  if (tk.n < 8)
    return ng_error_set_line(err, NG_EINVAL, "", line,
                             "[CONTROLS]: a level control needs IF NODE id BELOW|ABOVE level");
  if (!token_id(tk.t[5], id) || !ng_epanet_find_node(net, id, &out->node))
    return ng_error_set_line(err, NG_EINVAL, "", line, "[CONTROLS]: unknown node '%s'",
                             show(tk.t[5]).s);
  if (kw(tk.t[6], "BELOW"))
    out->kind = NG_EPANET_CONTROL_LOW_LEVEL;
  else if (kw(tk.t[6], "ABOVE"))
    out->kind = NG_EPANET_CONTROL_HIGH_LEVEL;
  else
    return ng_error_set_line(err, NG_EINVAL, "", line,
                             "[CONTROLS]: condition '%s' is neither BELOW nor ABOVE",
                             show(tk.t[6]).s);
  if (!ng_io_parse_double(tk.t[7].s, tk.t[7].len, &out->level))
    return ng_error_set_line(err, NG_EINVAL, "", line, "[CONTROLS]: level '%s' is no number",
                             show(tk.t[7]).s);
  if (out->node.kind != NG_EPANET_JUNCTION)
    out->level_m = net->si ? out->level : out->level * NG_EPANET_M_PER_FT;
  return NG_OK;
}
