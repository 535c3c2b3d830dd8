/* matpower.c: MATPOWER case format version 2 into ng_matpower_case, checked row by row. */
#include "io/matpower.h"

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/alloc.h"
#include "io/ids.h"
#include "io/mfile.h"

/* The fields of mpc this reader takes; every other one is ignored with a warning. */
static const char *const known_fields[] = {"mpc.version", "mpc.baseMVA", "mpc.bus",
                                           "mpc.gen",     "mpc.branch",  "mpc.gencost",
                                           "mpc.genfuel", "mpc.bus_name"};

typedef struct reader {
  const ng_mfile *m;
  ng_matpower_case *c;
  ng_io_warnings *w;
  ng_error *err;
} reader;

static int oom(reader *r) {
  return ng_error_set(r->err, NG_ENOMEM, "", "out of memory reading the MATPOWER case");
}

static int refuse_version_1(reader *r, long line) {
  return ng_mfile_fail(
      r->err, line,
      "MATPOWER case format version 1 (%s) is not supported: save the case in version 2 "
      "(MATPOWER's savecase writes mpc.version = '2')",
      "plain variables baseMVA, bus, gen, ... instead of the struct mpc");
}

static int check_version(reader *r) {
  const ng_mfile *m = r->m;
  if (m->output && m->output[0] == '[')
    return refuse_version_1(r, m->function_line);
  const ng_mfile_value *v = ng_mfile_find(m, "mpc.version");
  if (!v) {
    const ng_mfile_value *bus = ng_mfile_find(m, "bus");
    if (bus || ng_mfile_find(m, "baseMVA"))
      return refuse_version_1(r, bus ? bus->line : 0);
    return ng_mfile_fail(r->err, 0,
                         "no mpc.version: a MATPOWER case (version 2) sets mpc.version = '2'");
  }
  const char *text = v->kind == NG_MFILE_STRING ? v->text : NULL;
  if (v->kind == NG_MFILE_NUMBER && (v->number == 1.0 || v->number == 2.0))
    text = v->number == 1.0 ? "1" : "2";
  if (text && strcmp(text, "1") == 0)
    return refuse_version_1(r, v->line);
  if (!text || strcmp(text, "2") != 0)
    return ng_mfile_fail(r->err, v->line,
                         "mpc.version must be '2' (MATPOWER case format version 2)");
  return NG_OK;
}

/* The matrix called name with at least min_cols columns (any number when it has no rows); NULL
 * without error when it is absent and optional. */
static int table(reader *r, const char *name, size_t min_cols, bool required,
                 const ng_mfile_value **out) {
  const ng_mfile_value *v = ng_mfile_find(r->m, name);
  *out = NULL;
  if (!v) {
    if (required)
      return ng_mfile_fail(r->err, 0, "the case has no %s", name);
    return NG_OK;
  }
  if (v->kind != NG_MFILE_MATRIX)
    return ng_mfile_fail(r->err, v->line, "%s is a %s, not a matrix", name,
                         ng_mfile_kind_name(v->kind));
  if (v->rows > 0 && v->cols < min_cols)
    return ng_mfile_fail(r->err, v->row_lines[0],
                         "%s has %zu columns; MATPOWER case format 2 has at least %zu", name,
                         v->cols, min_cols);
  *out = v;
  return NG_OK;
}

/* Reads columns [0, n) of a row as numbers into x, with the caseformat names for messages. */
static int row_numbers(reader *r, const ng_mfile_value *v, size_t row, const char *const *names,
                       size_t n, double *x) {
  for (size_t j = 0; j < n; j++) {
    int rc = ng_mfile_number(v, row, j, names[j], &x[j], r->err);
    if (rc != NG_OK)
      return rc;
  }
  return NG_OK;
}

static int row_long(reader *r, const ng_mfile_value *v, size_t row, size_t col, const char *what,
                    long *out) {
  return ng_mfile_long(v, row, col, what, out, r->err);
}

static const char *const bus_cols[] = {"BUS_I", "BUS_TYPE", "PD",  "QD", "GS",
                                       "BS",    "BUS_AREA", "VM",  "VA", "BASE_KV",
                                       "ZONE",  "VMAX",     "VMIN"};

static int read_buses(reader *r) {
  const ng_mfile_value *v;
  int rc = table(r, "mpc.bus", 13, true, &v);
  if (rc != NG_OK)
    return rc;
  if (v->rows == 0)
    return ng_mfile_fail(r->err, v->line, "mpc.bus has no rows");
  ng_matpower_case *c = r->c;
  c->bus = ng_calloc(v->rows, sizeof *c->bus);
  c->by_id = ng_calloc(v->rows, sizeof *c->by_id);
  if (!c->bus || !c->by_id)
    return oom(r);
  c->n_bus = v->rows;
  size_t n_ref = 0;
  for (size_t i = 0; i < v->rows; i++) {
    ng_matpower_bus *b = &c->bus[i];
    double x[13];
    long type;
    if ((rc = row_numbers(r, v, i, bus_cols, 13, x)) != NG_OK ||
        (rc = row_long(r, v, i, 0, "BUS_I", &b->id)) != NG_OK ||
        (rc = row_long(r, v, i, 1, "BUS_TYPE", &type)) != NG_OK ||
        (rc = row_long(r, v, i, 6, "BUS_AREA", &b->area)) != NG_OK ||
        (rc = row_long(r, v, i, 10, "ZONE", &b->zone)) != NG_OK)
      return rc;
    b->line = v->row_lines[i];
    if (b->id <= 0)
      return ng_mfile_fail(r->err, b->line, "mpc.bus row %zu: bus number %ld is not positive",
                           i + 1, b->id);
    if (type < 1 || type > 4)
      return ng_mfile_fail(r->err, b->line,
                           "mpc.bus row %zu: bus type %ld is not 1 (PQ), 2 (PV), 3 "
                           "(reference) or 4 (isolated)",
                           i + 1, type);
    b->type = (int)type;
    b->pd = x[2];
    b->qd = x[3];
    b->gs = x[4];
    b->bs = x[5];
    b->vm = x[7];
    b->va = x[8];
    b->base_kv = x[9];
    b->vmax = x[11];
    b->vmin = x[12];
    if (b->type == NG_MATPOWER_REF) {
      if (n_ref++ > 0)
        return ng_mfile_fail(r->err, b->line,
                             "mpc.bus row %zu: bus %ld is a second reference bus (type 3; "
                             "the first is bus %ld at line %ld)",
                             i + 1, b->id, c->bus[c->ref_bus].id, c->bus[c->ref_bus].line);
      c->ref_bus = i;
    }
    c->by_id[i].id = b->id;
    c->by_id[i].index = i;
  }
  if (n_ref == 0)
    return ng_mfile_fail(r->err, v->line,
                         "mpc.bus has no reference bus (type 3): exactly one is needed");
  ng_io_ids_sort(c->by_id, c->n_bus);
  size_t k = ng_io_ids_repeat(c->by_id, c->n_bus);
  if (k != SIZE_MAX) {
    const ng_matpower_bus *first = &c->bus[c->by_id[k - 1].index];
    const ng_matpower_bus *later = &c->bus[c->by_id[k].index];
    return ng_mfile_fail(r->err, later->line,
                         "mpc.bus: bus number %ld appears twice (first at line %ld)", later->id,
                         first->line);
  }
  return NG_OK;
}

size_t ng_matpower_bus_index(const ng_matpower_case *c, long id) {
  return ng_io_ids_find(c->by_id, c->n_bus, id);
}

/* Column col of row i of v must name an existing bus. */
static int bus_ref(reader *r, const ng_mfile_value *v, size_t i, size_t col, const char *what,
                   long *out) {
  int rc = row_long(r, v, i, col, what, out);
  if (rc != NG_OK)
    return rc;
  if (ng_matpower_bus_index(r->c, *out) == SIZE_MAX)
    return ng_mfile_fail(r->err, v->row_lines[i], "%s row %zu: %s %ld is not a bus of mpc.bus",
                         v->name, i + 1, what, *out);
  return NG_OK;
}

static const char *const gen_cols[] = {"GEN_BUS", "PG",    "QG",         "QMAX", "QMIN",
                                       "VG",      "MBASE", "GEN_STATUS", "PMAX", "PMIN"};

static int read_gens(reader *r) {
  const ng_mfile_value *v;
  int rc = table(r, "mpc.gen", 10, true, &v);
  if (rc != NG_OK)
    return rc;
  ng_matpower_case *c = r->c;
  c->gen = ng_calloc(v->rows, sizeof *c->gen);
  if (!c->gen)
    return oom(r);
  c->n_gen = v->rows;
  c->gen_cols = v->cols;
  for (size_t i = 0; i < v->rows; i++) {
    ng_matpower_gen *g = &c->gen[i];
    double x[10];
    if ((rc = row_numbers(r, v, i, gen_cols, 10, x)) != NG_OK ||
        (rc = bus_ref(r, v, i, 0, "GEN_BUS", &g->bus)) != NG_OK)
      return rc;
    g->pg = x[1];
    g->qg = x[2];
    g->qmax = x[3];
    g->qmin = x[4];
    g->vg = x[5];
    g->mbase = x[6];
    g->status = x[7];
    g->pmax = x[8];
    g->pmin = x[9];
    g->line = v->row_lines[i];
  }
  return NG_OK;
}

static const char *const branch_cols[] = {"F_BUS",     "T_BUS",  "BR_R",   "BR_X", "BR_B",
                                          "RATE_A",    "RATE_B", "RATE_C", "TAP",  "SHIFT",
                                          "BR_STATUS", "ANGMIN", "ANGMAX"};

static int read_branches(reader *r) {
  const ng_mfile_value *v;
  int rc = table(r, "mpc.branch", 13, true, &v);
  if (rc != NG_OK)
    return rc;
  ng_matpower_case *c = r->c;
  c->branch = ng_calloc(v->rows, sizeof *c->branch);
  if (!c->branch)
    return oom(r);
  c->n_branch = v->rows;
  for (size_t i = 0; i < v->rows; i++) {
    ng_matpower_branch *br = &c->branch[i];
    double x[13];
    if ((rc = row_numbers(r, v, i, branch_cols, 13, x)) != NG_OK ||
        (rc = bus_ref(r, v, i, 0, "F_BUS", &br->f_bus)) != NG_OK ||
        (rc = bus_ref(r, v, i, 1, "T_BUS", &br->t_bus)) != NG_OK)
      return rc;
    br->r = x[2];
    br->x = x[3];
    br->b = x[4];
    br->rate_a = x[5];
    br->rate_b = x[6];
    br->rate_c = x[7];
    br->tap = x[8];
    br->shift = x[9];
    br->status = x[10];
    br->angmin = x[11];
    br->angmax = x[12];
    br->line = v->row_lines[i];
  }
  return NG_OK;
}

static int read_gencost_row(reader *r, const ng_mfile_value *v, size_t i, ng_matpower_gencost *g) {
  long model, ncost;
  int rc;
  g->line = v->row_lines[i];
  if ((rc = row_long(r, v, i, 0, "MODEL", &model)) != NG_OK ||
      (rc = ng_mfile_number(v, i, 1, "STARTUP", &g->startup, r->err)) != NG_OK ||
      (rc = ng_mfile_number(v, i, 2, "SHUTDOWN", &g->shutdown, r->err)) != NG_OK ||
      (rc = row_long(r, v, i, 3, "NCOST", &ncost)) != NG_OK)
    return rc;
  if (model != NG_MATPOWER_PIECEWISE_LINEAR && model != NG_MATPOWER_POLYNOMIAL)
    return ng_mfile_fail(r->err, g->line,
                         "mpc.gencost row %zu: MODEL %ld is not 1 (piecewise linear) or 2 "
                         "(polynomial)",
                         i + 1, model);
  long min_n = model == NG_MATPOWER_PIECEWISE_LINEAR ? 2 : 1;
  size_t per = model == NG_MATPOWER_PIECEWISE_LINEAR ? 2 : 1;
  if (ncost < min_n || (size_t)ncost > (v->cols - 4) / per)
    return ng_mfile_fail(r->err, g->line,
                         "mpc.gencost row %zu: NCOST %ld needs %s; the row has %zu "
                         "coefficient columns",
                         i + 1, ncost,
                         model == NG_MATPOWER_PIECEWISE_LINEAR
                             ? "at least 2 points, 2 columns each"
                             : "at least 1 coefficient, 1 column each",
                         v->cols - 4);
  g->model = (int)model;
  g->ncost = (size_t)ncost;
  g->coef = ng_calloc(g->ncost * per, sizeof *g->coef);
  if (!g->coef)
    return oom(r);
  for (size_t k = 0; k < g->ncost * per; k++) {
    char what[32];
    snprintf(what, sizeof what, "COST+%zu", k);
    if ((rc = ng_mfile_number(v, i, 4 + k, what, &g->coef[k], r->err)) != NG_OK)
      return rc;
  }
  if (g->model == NG_MATPOWER_PIECEWISE_LINEAR)
    for (size_t k = 1; k < g->ncost; k++)
      if (!(g->coef[2 * k] > g->coef[2 * k - 2]))
        return ng_mfile_fail(r->err, g->line,
                             "mpc.gencost row %zu: piecewise linear points must have "
                             "increasing p (p%zu = %.17g after %.17g)",
                             i + 1, k, g->coef[2 * k], g->coef[2 * k - 2]);
  return NG_OK;
}

static int read_gencost(reader *r) {
  const ng_mfile_value *v;
  int rc = table(r, "mpc.gencost", 4, false, &v);
  if (rc != NG_OK || !v)
    return rc;
  ng_matpower_case *c = r->c;
  if (v->rows != c->n_gen && v->rows != 2 * c->n_gen)
    return ng_mfile_fail(r->err, v->line,
                         "mpc.gencost has %zu rows for %zu generators (one per generator, "
                         "or two with reactive costs)",
                         v->rows, c->n_gen);
  if (v->rows == 0)
    return NG_OK;
  c->gencost = ng_calloc(c->n_gen, sizeof *c->gencost);
  if (!c->gencost)
    return oom(r);
  c->n_gencost = c->n_gen;
  for (size_t i = 0; i < c->n_gen; i++)
    if ((rc = read_gencost_row(r, v, i, &c->gencost[i])) != NG_OK)
      return rc;
  if (v->rows == 2 * c->n_gen)
    ng_mfile_warn(r->w, v->row_lines[c->n_gen],
                  "mpc.gencost rows %zu-%zu (reactive power costs) ignored", c->n_gen + 1, v->rows);
  return NG_OK;
}

/* One string per row of a cell array or one-column string matrix with n rows (bus_name,
 * genfuel), copied into the field at offset of each of n structs of size bytes. */
static int read_names(reader *r, const char *name, void *items, size_t n, size_t size,
                      size_t offset) {
  const ng_mfile_value *v = ng_mfile_find(r->m, name);
  if (!v)
    return NG_OK;
  if ((v->kind != NG_MFILE_CELL && v->kind != NG_MFILE_MATRIX) || (v->rows > 0 && v->cols != 1))
    return ng_mfile_fail(r->err, v->line,
                         "%s must be a column of strings (one per row of the table)", name);
  if (v->rows != n)
    return ng_mfile_fail(r->err, v->line, "%s has %zu rows for %zu", name, v->rows, n);
  for (size_t i = 0; i < n; i++) {
    const ng_mfile_entry *e = ng_mfile_at(v, i, 0);
    if (!e->text)
      return ng_mfile_fail(r->err, v->row_lines[i], "%s row %zu is a number, not a string", name,
                           i + 1);
    char *copy = strdup(e->text);
    if (!copy)
      return oom(r);
    memcpy((char *)items + i * size + offset, &copy, sizeof copy);
  }
  return NG_OK;
}

static void warn_unknown(reader *r) {
  for (size_t i = 0; i < r->m->n; i++) {
    const ng_mfile_value *v = &r->m->values[i];
    bool known = false;
    for (size_t k = 0; k < sizeof known_fields / sizeof *known_fields; k++)
      if (strcmp(v->name, known_fields[k]) == 0)
        known = true;
    if (known)
      continue;
    if (strncmp(v->name, "mpc.", 4) != 0)
      ng_mfile_warn(r->w, v->line, "%s ignored: not a field of mpc", v->name);
    else if (v->kind == NG_MFILE_MATRIX || v->kind == NG_MFILE_CELL)
      ng_mfile_warn(r->w, v->line, "%s ignored (%zu x %zu %s): not read by nashgrid", v->name,
                    v->rows, v->cols, ng_mfile_kind_name(v->kind));
    else
      ng_mfile_warn(r->w, v->line, "%s ignored: not read by nashgrid", v->name);
  }
}

static int read_case(reader *r) {
  int rc;
  const ng_mfile_value *base;
  if ((rc = check_version(r)) != NG_OK)
    return rc;
  if (!(base = ng_mfile_find(r->m, "mpc.baseMVA")))
    return ng_mfile_fail(r->err, 0, "the case has no mpc.baseMVA");
  if (base->kind != NG_MFILE_NUMBER || !(base->number > 0) || base->number > 1e300)
    return ng_mfile_fail(r->err, base->line, "mpc.baseMVA must be a positive finite number");
  r->c->base_mva = base->number;
  if (r->m->function_name && !(r->c->name = strdup(r->m->function_name)))
    return oom(r);
  if ((rc = read_buses(r)) != NG_OK || (rc = read_gens(r)) != NG_OK ||
      (rc = read_branches(r)) != NG_OK || (rc = read_gencost(r)) != NG_OK ||
      (rc = read_names(r, "mpc.bus_name", r->c->bus, r->c->n_bus, sizeof *r->c->bus,
                       offsetof(ng_matpower_bus, name))) != NG_OK ||
      (rc = read_names(r, "mpc.genfuel", r->c->gen, r->c->n_gen, sizeof *r->c->gen,
                       offsetof(ng_matpower_gen, fuel))) != NG_OK)
    return rc;
  warn_unknown(r);
  return NG_OK;
}

int ng_matpower_parse(const char *text, size_t len, ng_matpower_case *out, ng_io_warnings *warnings,
                      ng_error *err) {
  memset(out, 0, sizeof *out);
  ng_mfile m;
  int rc = ng_mfile_parse(text, len, &m, warnings, err);
  if (rc != NG_OK)
    return rc;
  reader r = {.m = &m, .c = out, .w = warnings, .err = err};
  rc = read_case(&r);
  ng_mfile_free(&m);
  if (rc != NG_OK)
    ng_matpower_free(out);
  return rc;
}

void ng_matpower_free(ng_matpower_case *c) {
  if (!c)
    return;
  for (size_t i = 0; c->bus && i < c->n_bus; i++)
    free(c->bus[i].name);
  for (size_t i = 0; c->gen && i < c->n_gen; i++)
    free(c->gen[i].fuel);
  for (size_t i = 0; c->gencost && i < c->n_gencost; i++)
    free(c->gencost[i].coef);
  free(c->name);
  free(c->bus);
  free(c->gen);
  free(c->branch);
  free(c->gencost);
  free(c->by_id);
  memset(c, 0, sizeof *c);
}
