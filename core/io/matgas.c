/* matgas.c: GasModels' Matgas format into ng_matgas_case: named columns, ids and references. */
#include "io/matgas.h"

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/alloc.h"
#include "io/ids.h"
#include "io/mfile.h"

/* GasModels' default column order of each table (src/io/matgas.jl, _mg_<table>_columns), used
 * when the file has no %column_names% line. A leading '$' marks a text column, '?' a column of
 * text or numbers; the others are numeric. */
#define MAX_DEFAULTS 28
typedef struct schema {
  const char *name;
  enum { NONE, EDGE, ATTACHED } refs;
  const char *cols[MAX_DEFAULTS];
} schema;

static const schema schemas[NG_MATGAS_KINDS] = {
    [NG_MATGAS_JUNCTION] = {"junction",
                            NONE,
                            {"id", "p_min", "p_max", "p_nominal", "junction_type", "status",
                             "$pipeline_name", "?edi_id", "lat", "lon"}},
    [NG_MATGAS_PIPE] = {"pipe",
                        EDGE,
                        {"id", "fr_junction", "to_junction", "diameter", "length",
                         "friction_factor", "p_min", "p_max", "status", "is_bidirectional",
                         "$pipeline_name", "num_spatial_discretization_points"}},
    [NG_MATGAS_COMPRESSOR] = {"compressor",
                              EDGE,
                              {"id",
                               "fr_junction",
                               "to_junction",
                               "c_ratio_min",
                               "c_ratio_max",
                               "power_max",
                               "flow_min",
                               "flow_max",
                               "inlet_p_min",
                               "inlet_p_max",
                               "outlet_p_min",
                               "outlet_p_max",
                               "status",
                               "operating_cost",
                               "directionality",
                               "$compressor_station_name",
                               "$pipeline_name",
                               "total_installed_power",
                               "num_compressor_units",
                               "$compressor_type",
                               "design_suction_pressure",
                               "design_discharge_pressure",
                               "max_compressed_volume",
                               "design_fuel_required",
                               "design_electric_power_required",
                               "num_units_for_peak_service",
                               "peak_year"}},
    [NG_MATGAS_SHORT_PIPE] = {"short_pipe",
                              EDGE,
                              {"id", "fr_junction", "to_junction", "status", "is_bidirectional",
                               "$pipeline_name"}},
    [NG_MATGAS_RESISTOR] = {"resistor",
                            EDGE,
                            {"id", "fr_junction", "to_junction", "drag", "diameter", "status",
                             "is_bidirectional", "$pipeline_name"}},
    [NG_MATGAS_LOSS_RESISTOR] = {"loss_resistor",
                                 EDGE,
                                 {"id", "fr_junction", "to_junction", "p_loss", "status"}},
    [NG_MATGAS_REGULATOR] = {"regulator",
                             EDGE,
                             {"id", "fr_junction", "to_junction", "reduction_factor_min",
                              "reduction_factor_max", "flow_min", "flow_max", "status",
                              "directionality", "discharge_coefficient", "design_flow_rate",
                              "design_inlet_pressure", "design_outlet_pressure", "$pipeline_name"}},
    [NG_MATGAS_VALVE] = {"valve",
                         EDGE,
                         {"id", "fr_junction", "to_junction", "status", "flow_coefficient",
                          "$pipeline_name"}},
    [NG_MATGAS_RECEIPT] = {"receipt",
                           ATTACHED,
                           {"id", "junction_id", "injection_min", "injection_max",
                            "injection_nominal", "is_dispatchable", "status", "offer_price",
                            "$name", "$company_name", "daily_scheduled_flow", "design_capacity",
                            "operating_capacity", "is_firm", "?edi_id"}},
    [NG_MATGAS_DELIVERY] = {"delivery",
                            ATTACHED,
                            {"id", "junction_id", "withdrawal_min", "withdrawal_max",
                             "withdrawal_nominal", "is_dispatchable", "status", "bid_price",
                             "$name", "$company_name", "daily_scheduled_flow", "design_capacity",
                             "operating_capacity", "is_firm", "?edi_id"}},
    [NG_MATGAS_TRANSFER] = {"transfer",
                            ATTACHED,
                            {"id", "junction_id", "withdrawal_min", "withdrawal_max",
                             "withdrawal_nominal", "is_dispatchable", "status", "bid_price",
                             "offer_price", "$exchange_point_name", "$pipeline_name",
                             "$other_pipeline_name", "design_pressure", "meter_capacity",
                             "daily_scheduled_flow"}},
    [NG_MATGAS_STORAGE] = {"storage",
                           ATTACHED,
                           {"id",
                            "junction_id",
                            "well_diameter",
                            "well_depth",
                            "well_friction_factor",
                            "reservoir_p_max",
                            "base_gas_capacity",
                            "total_field_capacity",
                            "initial_field_capacity_percent",
                            "reduction_factor_max",
                            "c_ratio_max",
                            "status",
                            "flow_injection_rate_min",
                            "flow_injection_rate_max",
                            "flow_withdrawal_rate_min",
                            "flow_withdrawal_rate_max",
                            "$name",
                            "$owner_name",
                            "$storage_type",
                            "daily_withdrawal_max",
                            "seasonal_withdrawal_max",
                            "?edi_id"}},
};

/* The numeric global constants read into the case. */
static const struct {
  const char *name;
  size_t offset;
} constants[] = {
#define CONSTANT(f)                                                                                \
  { #f, offsetof(ng_matgas_case, f) }
    CONSTANT(gas_specific_gravity),
    CONSTANT(specific_heat_capacity_ratio),
    CONSTANT(temperature),
    CONSTANT(sound_speed),
    CONSTANT(R),
    CONSTANT(compressibility_factor),
    CONSTANT(gas_molar_mass),
    CONSTANT(standard_density),
    CONSTANT(base_pressure),
    CONSTANT(base_length),
    CONSTANT(base_flow),
    CONSTANT(base_mass),
    CONSTANT(base_velocity),
    CONSTANT(base_density),
    CONSTANT(base_volume),
    CONSTANT(base_time),
    CONSTANT(energy_factor),
    CONSTANT(economic_weighting),
#undef CONSTANT
};

typedef struct reader {
  const ng_mfile *m;
  ng_matgas_case *c;
  ng_io_warnings *w;
  ng_error *err;
} reader;

static int oom(reader *r) {
  return ng_error_set(r->err, NG_ENOMEM, "", "out of memory reading the Matgas case");
}

const char *ng_matgas_kind_name(ng_matgas_kind kind) {
  return kind < NG_MATGAS_KINDS ? schemas[kind].name : "?";
}

/* The type marker ('$', '?' or 'N') of a column name in the defaults of kind k; '?' when the
 * format does not know the name. */
static char column_type(ng_matgas_kind k, const char *name) {
  for (size_t j = 0; j < MAX_DEFAULTS && schemas[k].cols[j]; j++) {
    const char *d = schemas[k].cols[j];
    bool marked = d[0] == '$' || d[0] == '?';
    if (strcmp(d + marked, name) == 0)
      return marked ? d[0] : 'N';
  }
  return '?';
}

static size_t n_defaults(ng_matgas_kind k) {
  size_t n = 0;
  while (n < MAX_DEFAULTS && schemas[k].cols[n])
    n++;
  return n;
}

/* The name of column j of v: its %column_names% entry, else the default of kind k, else
 * col_<j+1>; a new string. */
static char *column_name(ng_matgas_kind k, const ng_mfile_value *v, size_t j) {
  if (v->n_column_names > 0)
    return strdup(v->column_names[j]);
  if (j < n_defaults(k)) {
    const char *d = schemas[k].cols[j];
    return strdup(d + (d[0] == '$' || d[0] == '?'));
  }
  char buf[32];
  snprintf(buf, sizeof buf, "col_%zu", j + 1);
  return strdup(buf);
}

const ng_matgas_column *ng_matgas_column_find(const ng_matgas_table *t, const char *name) {
  for (size_t j = 0; j < t->ncols; j++)
    if (strcmp(t->cols[j].name, name) == 0)
      return &t->cols[j];
  return NULL;
}

double ng_matgas_number(const ng_matgas_table *t, size_t row, const char *name) {
  const ng_matgas_column *col = ng_matgas_column_find(t, name);
  return col && row < t->rows ? col->number[row] : NAN;
}

/* Reads column j of v into col (named already), typed as column name of kind k. */
static int read_column(reader *r, ng_matgas_kind k, const ng_mfile_value *v, size_t j,
                       ng_matgas_column *col) {
  char type = column_type(k, col->name);
  col->number = ng_calloc(v->rows, sizeof *col->number);
  if (!col->number)
    return oom(r);
  for (size_t i = 0; i < v->rows; i++) {
    const ng_mfile_entry *e = ng_mfile_at(v, i, j);
    if (e->text && type != 'N') {
      if (!col->text && !(col->text = ng_calloc(v->rows, sizeof *col->text)))
        return oom(r);
      if (!(col->text[i] = strdup(e->text)))
        return oom(r);
      col->number[i] = NAN;
      continue;
    }
    int rc = ng_mfile_number(v, i, j, col->name, &col->number[i], r->err);
    if (rc != NG_OK)
      return rc;
  }
  return NG_OK;
}

static int cmp_names(const void *a, const void *b) {
  return strcmp(*(const char *const *)a, *(const char *const *)b);
}

/* *repeat = a column name that t has twice, NULL when none; sorts, so n log n. */
static int repeated_name(const ng_matgas_table *t, const char **repeat) {
  const char **names = ng_calloc(t->ncols, sizeof *names);
  if (!names)
    return NG_ENOMEM;
  for (size_t j = 0; j < t->ncols; j++)
    names[j] = t->cols[j].name;
  qsort(names, t->ncols, sizeof *names, cmp_names);
  *repeat = NULL;
  for (size_t j = 1; j < t->ncols && !*repeat; j++)
    if (strcmp(names[j - 1], names[j]) == 0)
      *repeat = names[j];
  free(names);
  return NG_OK;
}

/* Appends the columns of v to table t (of kind k): the table itself, or an extension of it. */
static int append_columns(reader *r, ng_matgas_kind k, ng_matgas_table *t,
                          const ng_mfile_value *v) {
  size_t ncols, bytes;
  if (!ng_size_add(t->ncols, v->cols, &ncols) || !ng_size_mul(ncols, sizeof *t->cols, &bytes))
    return oom(r);
  ng_matgas_column *cols = realloc(t->cols, bytes ? bytes : 1);
  if (!cols)
    return oom(r);
  t->cols = cols;
  if (v->n_column_names == 0 && v->cols > n_defaults(k))
    ng_mfile_warn(r->w, v->line,
                  "%s has more columns than GasModels' defaults for %s; the others are named "
                  "col_<k>",
                  v->name, schemas[k].name);
  size_t base = t->ncols;
  for (size_t j = 0; j < v->cols; j++) {
    ng_matgas_column *col = &t->cols[t->ncols];
    memset(col, 0, sizeof *col);
    if (!(col->name = column_name(k, v, j)))
      return oom(r);
    t->ncols++; /* owned by t from here on */
    int rc = read_column(r, k, v, j, col);
    if (rc != NG_OK)
      return rc;
  }
  if (base == 0)
    return NG_OK; /* the names of one %column_names% line are unique (ng_mfile_parse) */
  const char *repeat = NULL;
  if (repeated_name(t, &repeat) != NG_OK)
    return oom(r);
  if (repeat)
    return ng_mfile_fail(r->err, v->column_names_line,
                         "%s adds column %s, which mgc.%s has already", v->name, repeat,
                         schemas[k].name);
  return NG_OK;
}

/* The integer column called name (id, a reference) of table v, read into t, into out[rows]. */
static int id_column(reader *r, const ng_matgas_table *t, const ng_mfile_value *v, const char *name,
                     long **out) {
  size_t j = 0;
  while (j < v->cols && strcmp(t->cols[j].name, name) != 0)
    j++;
  if (j == v->cols)
    return ng_error_set_line(r->err, NG_EINVAL, "",
                             v->column_names_line ? v->column_names_line : v->line,
                             "%s has no column %s", v->name, name);
  *out = ng_calloc(v->rows, sizeof **out);
  if (!*out)
    return oom(r);
  for (size_t i = 0; i < v->rows; i++) {
    int rc = ng_mfile_long(v, i, j, name, &(*out)[i], r->err);
    if (rc != NG_OK)
      return rc;
  }
  return NG_OK;
}

static int read_table(reader *r, ng_matgas_kind k, const ng_mfile_value *v) {
  ng_matgas_table *t = &r->c->table[k];
  if (v->kind != NG_MFILE_MATRIX)
    return ng_mfile_fail(r->err, v->line, "%s is a %s, not a matrix", v->name,
                         ng_mfile_kind_name(v->kind));
  t->present = true;
  t->line = v->line;
  t->rows = v->rows;
  t->lines = ng_calloc(v->rows, sizeof *t->lines);
  if (!t->lines)
    return oom(r);
  for (size_t i = 0; i < v->rows; i++)
    t->lines[i] = v->row_lines[i];
  int rc = append_columns(r, k, t, v);
  if (rc != NG_OK)
    return rc;
  if (v->rows == 0) {
    /* every array has rows entries: allocate the empty ones all the same */
    t->id = ng_calloc(0, sizeof *t->id);
    return t->id ? NG_OK : oom(r);
  }
  if ((rc = id_column(r, t, v, "id", &t->id)) != NG_OK)
    return rc;
  if (schemas[k].refs == EDGE) {
    if ((rc = id_column(r, t, v, "fr_junction", &t->fr_junction)) != NG_OK ||
        (rc = id_column(r, t, v, "to_junction", &t->to_junction)) != NG_OK)
      return rc;
  } else if (schemas[k].refs == ATTACHED) {
    if ((rc = id_column(r, t, v, "junction_id", &t->junction)) != NG_OK)
      return rc;
  }
  return NG_OK;
}

/* mgc.<kind>_<suffix>: more columns for mgc.<kind>, named by %column_names%. */
static int extend_table(reader *r, ng_matgas_kind k, const ng_mfile_value *v) {
  ng_matgas_table *t = &r->c->table[k];
  if (v->kind != NG_MFILE_MATRIX || v->n_column_names == 0) {
    ng_mfile_warn(r->w, v->line,
                  "%s ignored: an extension of mgc.%s needs a matrix with %%column_names%%",
                  v->name, schemas[k].name);
    return NG_OK;
  }
  if (!t->present)
    return ng_mfile_fail(r->err, v->line, "%s extends mgc.%s, which is absent", v->name,
                         schemas[k].name);
  if (v->rows != t->rows)
    return ng_mfile_fail(r->err, v->line,
                         "%s has %zu rows, mgc.%s has %zu: an extension has one per row", v->name,
                         v->rows, schemas[k].name, t->rows);
  return append_columns(r, k, t, v);
}

/* The kind whose table name is field, or NG_MATGAS_KINDS. */
static ng_matgas_kind kind_of(const char *field) {
  for (int k = 0; k < NG_MATGAS_KINDS; k++)
    if (strcmp(field, schemas[k].name) == 0)
      return (ng_matgas_kind)k;
  return NG_MATGAS_KINDS;
}

/* The kind that field extends (field = "<kind>_<suffix>"), or NG_MATGAS_KINDS. */
static ng_matgas_kind extended_kind(const char *field) {
  ng_matgas_kind best = NG_MATGAS_KINDS;
  size_t best_len = 0;
  for (int k = 0; k < NG_MATGAS_KINDS; k++) {
    size_t n = strlen(schemas[k].name);
    if (n > best_len && strncmp(field, schemas[k].name, n) == 0 && field[n] == '_' &&
        field[n + 1] != '\0') {
      best = (ng_matgas_kind)k;
      best_len = n;
    }
  }
  return best;
}

static bool is_constant(const char *field) {
  if (strcmp(field, "units") == 0 || strcmp(field, "name") == 0 ||
      strcmp(field, "is_per_unit") == 0)
    return true;
  for (size_t i = 0; i < sizeof constants / sizeof *constants; i++)
    if (strcmp(field, constants[i].name) == 0)
      return true;
  return false;
}

/* A global constant (is_constant(field)) into the case. */
static int read_constant(reader *r, const ng_mfile_value *v, const char *field) {
  ng_matgas_case *c = r->c;
  if (strcmp(field, "units") == 0) {
    if (v->kind != NG_MFILE_STRING || (strcmp(v->text, "si") != 0 && strcmp(v->text, "usc") != 0))
      return ng_mfile_fail(r->err, v->line, "mgc.units must be 'si' or 'usc'");
    return (c->units = strdup(v->text)) ? NG_OK : oom(r);
  }
  if (strcmp(field, "name") == 0) {
    if (v->kind != NG_MFILE_STRING)
      return ng_mfile_fail(r->err, v->line, "mgc.name must be a string");
    free(c->name);
    return (c->name = strdup(v->text)) ? NG_OK : oom(r);
  }
  if (strcmp(field, "is_per_unit") == 0) {
    if (v->kind != NG_MFILE_NUMBER || (v->number != 0.0 && v->number != 1.0))
      return ng_mfile_fail(r->err, v->line, "mgc.is_per_unit must be 0 or 1");
    c->is_per_unit = (int)v->number;
    return NG_OK;
  }
  for (size_t i = 0; i < sizeof constants / sizeof *constants; i++) {
    if (strcmp(field, constants[i].name) != 0)
      continue;
    if (v->kind != NG_MFILE_NUMBER || !isfinite(v->number))
      return ng_mfile_fail(r->err, v->line, "%s must be a finite number", v->name);
    memcpy((char *)c + constants[i].offset, &v->number, sizeof v->number);
  }
  return NG_OK;
}

/* First pass: constants and the component tables; second: their extensions and warnings. */
static int read_values(reader *r) {
  for (int pass = 0; pass < 2; pass++) {
    for (size_t i = 0; i < r->m->n; i++) {
      const ng_mfile_value *v = &r->m->values[i];
      if (strncmp(v->name, "mgc.", 4) != 0) {
        if (pass == 1)
          ng_mfile_warn(r->w, v->line, "%s ignored: not a field of mgc", v->name);
        continue;
      }
      const char *field = v->name + 4;
      ng_matgas_kind k = kind_of(field), ext = extended_kind(field);
      int rc = NG_OK;
      if (k != NG_MATGAS_KINDS) {
        if (pass == 0)
          rc = read_table(r, k, v);
      } else if (strncmp(field, "ne_", 3) == 0) {
        if (pass == 1)
          ng_mfile_warn(r->w, v->line,
                        "%s ignored: network expansion data are not read by nashgrid", v->name);
      } else if (ext != NG_MATGAS_KINDS && v->kind == NG_MFILE_MATRIX) {
        if (pass == 1)
          rc = extend_table(r, ext, v);
      } else if (is_constant(field)) {
        if (pass == 0)
          rc = read_constant(r, v, field);
      } else if (pass == 1) {
        if (v->kind == NG_MFILE_MATRIX || v->kind == NG_MFILE_CELL)
          ng_mfile_warn(r->w, v->line, "%s ignored (%zu x %zu %s): not read by nashgrid", v->name,
                        v->rows, v->cols, ng_mfile_kind_name(v->kind));
        else
          ng_mfile_warn(r->w, v->line, "%s ignored: not read by nashgrid", v->name);
      }
      if (rc != NG_OK)
        return rc;
    }
  }
  return NG_OK;
}

/* Ids unique in every table; every junction reference names a junction. */
static int check_references(reader *r) {
  ng_matgas_case *c = r->c;
  for (int k = 0; k < NG_MATGAS_KINDS; k++) {
    ng_matgas_table *t = &c->table[k];
    ng_io_id *ids = ng_calloc(t->rows, sizeof *ids);
    if (!ids)
      return oom(r);
    for (size_t i = 0; i < t->rows; i++) {
      ids[i].id = t->id[i];
      ids[i].index = i;
    }
    ng_io_ids_sort(ids, t->rows);
    size_t q = ng_io_ids_repeat(ids, t->rows);
    if (q != SIZE_MAX) {
      size_t first = ids[q - 1].index, later = ids[q].index;
      free(ids);
      return ng_mfile_fail(r->err, t->lines[later],
                           "mgc.%s: id %ld appears twice (first at line %ld)", schemas[k].name,
                           t->id[later], t->lines[first]);
    }
    if (k == NG_MATGAS_JUNCTION)
      c->junction_ids = ids;
    else
      free(ids);
  }
  for (int k = 0; k < NG_MATGAS_KINDS; k++) {
    const ng_matgas_table *t = &c->table[k];
    const long *refs[3] = {t->fr_junction, t->to_junction, t->junction};
    const char *names[3] = {"fr_junction", "to_junction", "junction_id"};
    for (int a = 0; a < 3; a++)
      for (size_t i = 0; refs[a] && i < t->rows; i++)
        if (ng_matgas_junction_index(c, refs[a][i]) == SIZE_MAX)
          return ng_mfile_fail(r->err, t->lines[i],
                               "mgc.%s row %zu (id %ld): %s %ld is not a junction of "
                               "mgc.junction",
                               schemas[k].name, i + 1, t->id[i], names[a], refs[a][i]);
  }
  return NG_OK;
}

size_t ng_matgas_junction_index(const ng_matgas_case *c, long id) {
  return ng_io_ids_find(c->junction_ids, c->table[NG_MATGAS_JUNCTION].rows, id);
}

static int read_case(reader *r) {
  ng_matgas_case *c = r->c;
  c->is_per_unit = -1;
  for (size_t i = 0; i < sizeof constants / sizeof *constants; i++) {
    double nan = NAN;
    memcpy((char *)c + constants[i].offset, &nan, sizeof nan);
  }
  if (r->m->function_name && !(c->name = strdup(r->m->function_name)))
    return oom(r);
  int rc = read_values(r);
  if (rc != NG_OK)
    return rc;
  if (!c->units)
    return ng_mfile_fail(r->err, 0, "the case has no mgc.units ('si' or 'usc')");
  if (!c->table[NG_MATGAS_JUNCTION].present)
    return ng_mfile_fail(r->err, 0, "the case has no mgc.junction");
  if (!c->table[NG_MATGAS_PIPE].present)
    return ng_mfile_fail(r->err, 0, "the case has no mgc.pipe");
  return check_references(r);
}

int ng_matgas_parse(const char *text, size_t len, ng_matgas_case *out, ng_io_warnings *warnings,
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
    ng_matgas_free(out);
  return rc;
}

void ng_matgas_free(ng_matgas_case *c) {
  if (!c)
    return;
  for (int k = 0; k < NG_MATGAS_KINDS; k++) {
    ng_matgas_table *t = &c->table[k];
    for (size_t j = 0; j < t->ncols; j++) {
      free(t->cols[j].name);
      free(t->cols[j].number);
      for (size_t i = 0; t->cols[j].text && i < t->rows; i++)
        free(t->cols[j].text[i]);
      free(t->cols[j].text);
    }
    free(t->cols);
    free(t->id);
    free(t->lines);
    free(t->fr_junction);
    free(t->to_junction);
    free(t->junction);
  }
  free(c->name);
  free(c->units);
  free(c->junction_ids);
  memset(c, 0, sizeof *c);
}
