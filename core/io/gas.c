/* gas.c: a Matgas case to the gas part of a component network: units to SI, short pipes and open
 * valves joined, the operating point by damped Newton, line pack as storage capacity. */
#include "io/gas.h"

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include "base/alloc.h"
#include "base/clock.h"
#include "io/partition.h"

#define PTR(buf, ...) snprintf(buf, sizeof buf, __VA_ARGS__)

/* pi to double precision (pi is not ISO C). */
static const double pi = 3.14159265358979323846;

/* GasModels' conversions (src/core/unit_converters.jl): psi, miles and inches to SI, and the
 * molar mass of air of its MMSCFD-to-kg/s factor and default gas molar mass. */
static const double psi_pa = 6894.75729, mile_m = 1609.64, inch_m = 0.0254;
static const double air_molar_mass = 0.02896; /* kg/mol */

/* The volume a compressor or regulator adds to the line pack of its two nodes: GasModels'
 * transient model treats a compressor as a pipe of 250 m and 1 m diameter. */
static const double station_length_m = 250.0, station_diameter_m = 1.0;

/* The largest Newton system: a Jacobian of 32 MB, an LU of about 5e9 flops per step. */
#define GAS_MAX_UNKNOWNS 2000
#define GAS_NEWTON_MAX 100
/* Solves of the operating point when ratio edges turn out to run backwards. */
#define GAS_ROUNDS_MAX 20
/* A flow at most this fraction of the throughput is no flow at the operating point. */
#define GAS_ZERO_FLOW 1e-6
/* Pressure-bound warnings given one by one before the rest are counted in one. */
#define GAS_BOUND_WARNINGS 50

/* The file's gas properties (SI) and the SI value of one unit of each quantity of the file. */
typedef struct gas_props {
  double c;            /* sound speed, m/s */
  double kappa, alpha; /* specific heat capacity ratio, (kappa - 1) / kappa */
  double cs;           /* Z R T / (M alpha), J/kg */
  double Z, R, T, M, G;
  double u_p, u_l, u_d, u_f, u_m; /* Pa, m, m, kg/s, kg per unit of the file */
  bool per_unit, usc;
} gas_props;

/* A row of mgc.junction with what is attached to it. */
typedef struct gas_junction {
  long id, line;
  double p_min, p_max, p_nominal;                 /* Pa; NAN when absent */
  int type;                                       /* junction_type: 1 slack */
  bool on;                                        /* in service */
  double receipt, withdraw_nominal, withdraw_mid; /* kg/s */
  double storage_capacity;                        /* kg/Pa */
  bool attached;                                  /* a receipt, delivery, transfer or storage */
  size_t parent;                                  /* union-find */
} gas_junction;

typedef enum gas_role {
  ROLE_OUT,   /* not in the network */
  ROLE_MERGE, /* joins its junctions into one node */
  ROLE_PIPE,  /* Weymouth pipe */
  ROLE_RATIO  /* compressor or regulator at a fixed ratio p_to = ratio p_from */
} gas_role;

/* A row of an edge table. */
typedef struct gas_edge {
  ng_matgas_kind kind;
  size_t row;
  long id, line;
  size_t f, t; /* junction indices */
  gas_role role;
  bool hardware;             /* in service: its volume counts in the line pack */
  double coefficient;        /* pipe: Weymouth C, (kg/s)/Pa */
  double d, len, lambda;     /* pipe: diameter m, length m, friction factor */
  double ratio;              /* ROLE_RATIO: p_to / p_from */
  double ratio_lo, ratio_hi; /* compressor: the admissible range the ratio is the midpoint of */
  double volume;             /* m^3 */
  double flow;               /* kg/s at the operating point, from `f` to `t` */
  size_t act;                /* its unknown flow in the Newton system (SIZE_MAX: none) */
} gas_edge;

/* A node: one or more junctions joined. */
typedef struct gas_node {
  size_t root;   /* junction index with the smallest id */
  double inject; /* kg/s, injections - withdrawals */
  bool ref;      /* pressure reference (a source) */
  bool dropped;  /* an isolated junction left out */
  bool edges;    /* has an edge of the Newton system */
  double pi;     /* squared pressure, Pa^2 */
  char ref_rule[120];
} gas_node;

/* An unknown flow of the Newton system: a pipe, or a group of parallel ratio edges. */
typedef struct gas_act {
  size_t f, t;  /* nodes */
  bool ratio;   /* else a pipe */
  double w;     /* pipe: F0^2 / (C^2 P0^2) */
  double r2;    /* ratio^2 */
  size_t count; /* ratio edges in the group */
} gas_act;

/* A translated pipe or compressor: its index in the network's list and its two nodes' indices
 * in net.gas_nodes. */
typedef struct gas_link {
  bool compressor;
  size_t index, from, to;
} gas_link;

typedef struct gas_ctx {
  ng_import *im;
  const ng_matgas_case *mg;
  const ng_import_params *p;
  ng_error *err;
  gas_props k;
  gas_junction *j;
  size_t nj;
  gas_edge *e;
  size_t ne;
  size_t *node_of; /* junction -> node, SIZE_MAX when out */
  gas_node *n;
  size_t nn;
  bool use_mid;          /* withdrawals at the midpoints of their ranges (no nominal withdrawal) */
  double P0, F0;         /* scales: Pa, kg/s */
  int iterations;        /* Newton steps over all rounds */
  double merit;          /* final scaled residual */
  size_t bound_warnings; /* pressure-bound warnings given */
  gas_link *links;       /* the pipes and compressors translated, in the order added */
  size_t n_links;
} gas_ctx;

static int oom(gas_ctx *x) {
  return ng_error_set(x->err, NG_ENOMEM, "/gas", "out of memory translating the gas network");
}

static int warn(gas_ctx *x, long line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

static int warn(gas_ctx *x, long line, const char *fmt, ...) {
  char msg[NG_IO_WARNING_MAX];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return ng_import_warn(x->im, x->err, "gas", line, "%s", msg);
}

static const char *table_name(ng_matgas_kind k) {
  return k == NG_MATGAS_SHORT_PIPE      ? "short pipe"
         : k == NG_MATGAS_LOSS_RESISTOR ? "loss resistor"
                                        : ng_matgas_kind_name(k);
}

static bool status_on(const ng_matgas_table *t, size_t r) {
  double s = ng_matgas_number(t, r, "status");
  return isnan(s) || s != 0;
}

/* ---- constants and units --------------------------------------------------------------------- */

/* A global constant: v when set (it must then be positive), else dflt with a warning. */
static int constant(gas_ctx *x, double v, double dflt, const char *name, const char *unit,
                    const char *why, double *out) {
  if (isnan(v)) {
    *out = dflt;
    return warn(x, 0, "mgc.%s absent: %g %s (%s)", name, dflt, unit, why);
  }
  if (!(v > 0))
    return ng_error_set(x->err, NG_EINVAL, "/gas", "mgc.%s must be positive (got %g)", name, v);
  *out = v;
  return NG_OK;
}

static int read_props(gas_ctx *x) {
  const ng_matgas_case *mg = x->mg;
  gas_props *k = &x->k;
  int rc = constant(x, mg->gas_specific_gravity, 0.6, "gas_specific_gravity", "",
                    "GasModels' default", &k->G);
  if (rc == NG_OK)
    rc = constant(x, mg->specific_heat_capacity_ratio, 1.4, "specific_heat_capacity_ratio", "",
                  "GasModels' default", &k->kappa);
  if (rc == NG_OK)
    rc = constant(x, mg->temperature, 288.706, "temperature", "K", "GasModels' default", &k->T);
  if (rc == NG_OK)
    rc = constant(x, mg->R, 8.314, "R", "J/(mol K)", "GasModels' default", &k->R);
  if (rc == NG_OK)
    rc = constant(x, mg->compressibility_factor, 1.0, "compressibility_factor", "", "an ideal gas",
                  &k->Z);
  if (rc == NG_OK)
    rc = constant(x, mg->gas_molar_mass, air_molar_mass * k->G, "gas_molar_mass", "kg/mol",
                  "0.02896 kg/mol of air x gas_specific_gravity, as GasModels", &k->M);
  if (rc == NG_OK)
    rc = constant(x, mg->sound_speed, sqrt(k->Z * k->R * k->T / k->M), "sound_speed", "m/s",
                  "sqrt(Z R T / M)", &k->c);
  if (rc != NG_OK)
    return rc;
  if (!(k->kappa > 1))
    return ng_error_set(x->err, NG_EINVAL, "/gas",
                        "mgc.specific_heat_capacity_ratio must exceed 1 (got %g)", k->kappa);
  k->alpha = (k->kappa - 1) / k->kappa;
  k->cs = k->Z * k->R * k->T / (k->M * k->alpha);
  k->usc = mg->units && strcmp(mg->units, "usc") == 0;
  k->per_unit = mg->is_per_unit == 1;
  k->u_p = k->u_l = k->u_d = k->u_f = k->u_m = 1;
  if (k->per_unit) {
    if (!(mg->base_pressure > 0) || !(mg->base_length > 0))
      return ng_error_set(x->err, NG_EINVAL, "/gas",
                          "a per-unit file (mgc.is_per_unit = 1) needs positive "
                          "mgc.base_pressure and mgc.base_length");
    double base_flow = mg->base_flow;
    if (!(base_flow > 0)) {
      base_flow = mg->base_pressure / k->c;
      if ((rc = warn(x, 0, "mgc.base_flow absent: base_pressure / sound_speed = %g (GasModels)",
                     base_flow)) != NG_OK)
        return rc;
    }
    if (k->usc && (rc = warn(x, 0,
                             "per-unit values are scaled by the bases taken in SI units, "
                             "as GasModels converts per-unit data")) != NG_OK)
      return rc;
    /* GasModels: base_time = base_length / sound_speed, a mass is base_flow x base_time */
    k->u_p = mg->base_pressure;
    k->u_l = mg->base_length;
    k->u_f = base_flow;
    k->u_m = base_flow * mg->base_length / k->c;
  } else if (k->usc) {
    /* 1 MMSCFD: 28320 m^3 of gas at 1 atm and T per day, density 101325 G M_air / (R T) */
    double mmscfd =
        1000.0 * 0.02832 / 86400.0 * (101.325 / (k->R * k->T) * 1e6) * k->G * air_molar_mass;
    k->u_p = psi_pa;
    k->u_l = mile_m;
    k->u_d = inch_m;
    k->u_f = mmscfd;
    k->u_m = mmscfd * 86400.0;
  }
  return NG_OK;
}

/* ---- the tables ------------------------------------------------------------------------------ */

static int read_junctions(gas_ctx *x) {
  const ng_matgas_table *t = &x->mg->table[NG_MATGAS_JUNCTION];
  x->nj = t->rows;
  x->j = ng_calloc(t->rows ? t->rows : 1, sizeof *x->j);
  x->node_of = ng_calloc(t->rows ? t->rows : 1, sizeof *x->node_of);
  if (!x->j || !x->node_of)
    return oom(x);
  for (size_t r = 0; r < t->rows; r++) {
    gas_junction *j = &x->j[r];
    j->id = t->id[r];
    j->line = t->lines[r];
    j->p_min = ng_matgas_number(t, r, "p_min") * x->k.u_p;
    j->p_max = ng_matgas_number(t, r, "p_max") * x->k.u_p;
    j->p_nominal = ng_matgas_number(t, r, "p_nominal") * x->k.u_p;
    double type = ng_matgas_number(t, r, "junction_type");
    j->type = type == 1 ? 1 : 0;
    j->on = status_on(t, r);
    j->parent = r;
    if (!j->on) {
      int rc = warn(x, j->line, "junction %ld is out of service (status 0): left out", j->id);
      if (rc != NG_OK)
        return rc;
    }
  }
  return NG_OK;
}

/* The compressor's fixed ratio: the geometric midpoint of [max(c_ratio_min, 1), min(c_ratio_max,
 * p_max(discharge) / p_min(suction))], the bounds of the junctions narrowed by the compressor's
 * inlet_p_min and outlet_p_max. */
static void compressor_ratio(gas_ctx *x, gas_edge *e, const ng_matgas_table *t) {
  double cmin = ng_matgas_number(t, e->row, "c_ratio_min");
  double cmax = ng_matgas_number(t, e->row, "c_ratio_max");
  double lo = isfinite(cmin) && cmin > 1 ? cmin : 1;
  double hi = cmax;
  double pmax = x->j[e->t].p_max, pmin = x->j[e->f].p_min;
  double outlet = ng_matgas_number(t, e->row, "outlet_p_max") * x->k.u_p;
  double inlet = ng_matgas_number(t, e->row, "inlet_p_min") * x->k.u_p;
  if (outlet > 0 && (!(pmax > 0) || outlet < pmax))
    pmax = outlet;
  if (inlet > 0 && (!(pmin > 0) || inlet > pmin))
    pmin = inlet;
  if (pmin > 0 && pmax > 0 && pmax / pmin < hi)
    hi = pmax / pmin;
  if (hi < lo)
    hi = lo;
  e->ratio_lo = lo;
  e->ratio_hi = hi;
  e->ratio = sqrt(lo * hi);
}

/* One edge row: its role, and the values of its law. */
static int read_edge(gas_ctx *x, gas_edge *e, const ng_matgas_table *t) {
  const char *what = table_name(e->kind);
  bool on = status_on(t, e->row);
  int rc = NG_OK;
  e->act = SIZE_MAX;
  e->role = ROLE_OUT;
  if (!on)
    return e->kind == NG_MATGAS_VALVE
               ? warn(x, e->line, "valve %ld is closed (status 0): left out", e->id)
               : warn(x, e->line, "%s %ld is out of service (status 0): left out", what, e->id);
  if (!x->j[e->f].on || !x->j[e->t].on)
    return warn(x, e->line, "%s %ld joins a junction out of service: left out", what, e->id);
  if (e->f == e->t)
    return warn(x, e->line, "%s %ld joins junction %ld to itself: left out", what, e->id,
                x->j[e->f].id);
  switch (e->kind) {
  case NG_MATGAS_PIPE:
    e->d = ng_matgas_number(t, e->row, "diameter") * x->k.u_d;
    e->len = ng_matgas_number(t, e->row, "length") * x->k.u_l;
    e->lambda = ng_matgas_number(t, e->row, "friction_factor");
    if (!(e->d > 0) || !(e->len > 0) || !(e->lambda > 0) || !isfinite(e->d * e->len * e->lambda))
      return ng_error_set_line(x->err, NG_EINVAL, "/gas", e->line,
                               "pipe %ld needs a positive diameter, length and friction_factor "
                               "(got %g m, %g m, %g)",
                               e->id, e->d, e->len, e->lambda);
    e->role = ROLE_PIPE;
    e->volume = pi * e->d * e->d / 4 * e->len;
    e->coefficient = pi * e->d * e->d / 4 / x->k.c * sqrt(e->d / (e->lambda * e->len));
    break;
  case NG_MATGAS_COMPRESSOR: {
    double cmax = ng_matgas_number(t, e->row, "c_ratio_max");
    if (!(cmax >= 1) || !isfinite(cmax))
      return ng_error_set_line(x->err, NG_EINVAL, "/gas", e->line,
                               "compressor %ld needs c_ratio_max >= 1 (got %g)", e->id, cmax);
    e->volume = pi * station_diameter_m * station_diameter_m / 4 * station_length_m;
    compressor_ratio(x, e, t);
    if (e->ratio <= 1 + 1e-12) {
      e->role = ROLE_MERGE;
      rc = warn(x, e->line,
                "compressor %ld has no ratio above 1 (c_ratio_max or its pressure bounds): joined "
                "as an open bypass",
                e->id);
    } else {
      e->role = ROLE_RATIO;
    }
    break;
  }
  case NG_MATGAS_REGULATOR: {
    double fmax = ng_matgas_number(t, e->row, "reduction_factor_max");
    e->volume = pi * station_diameter_m * station_diameter_m / 4 * station_length_m;
    e->ratio = isnan(fmax) || fmax > 1 ? 1 : fmax;
    if (!(e->ratio > 0))
      return ng_error_set_line(x->err, NG_EINVAL, "/gas", e->line,
                               "regulator %ld needs a positive reduction_factor_max (got %g)",
                               e->id, fmax);
    e->role = e->ratio == 1 ? ROLE_MERGE : ROLE_RATIO;
    break;
  }
  case NG_MATGAS_RESISTOR:
  case NG_MATGAS_LOSS_RESISTOR:
    rc = warn(x, e->line, "%s %ld is joined as a short pipe: its pressure drop is neglected", what,
              e->id);
    e->role = ROLE_MERGE;
    break;
  default: /* short pipe, open valve */
    e->role = ROLE_MERGE;
    break;
  }
  e->hardware = e->kind == NG_MATGAS_PIPE || e->kind == NG_MATGAS_COMPRESSOR ||
                e->kind == NG_MATGAS_REGULATOR;
  return rc;
}

static const ng_matgas_kind edge_kinds[] = {
    NG_MATGAS_PIPE,  NG_MATGAS_COMPRESSOR, NG_MATGAS_REGULATOR,    NG_MATGAS_SHORT_PIPE,
    NG_MATGAS_VALVE, NG_MATGAS_RESISTOR,   NG_MATGAS_LOSS_RESISTOR};
#define N_EDGE_KINDS (sizeof edge_kinds / sizeof edge_kinds[0])

static int read_edges(gas_ctx *x) {
  size_t total = 0;
  for (size_t k = 0; k < N_EDGE_KINDS; k++)
    if (!ng_size_add(total, x->mg->table[edge_kinds[k]].rows, &total))
      return oom(x);
  x->e = ng_calloc(total ? total : 1, sizeof *x->e);
  if (!x->e)
    return oom(x);
  for (size_t k = 0; k < N_EDGE_KINDS; k++) {
    const ng_matgas_table *t = &x->mg->table[edge_kinds[k]];
    for (size_t r = 0; r < t->rows; r++) {
      gas_edge *e = &x->e[x->ne++];
      e->kind = edge_kinds[k];
      e->row = r;
      e->id = t->id[r];
      e->line = t->lines[r];
      e->f = ng_matgas_junction_index(x->mg, t->fr_junction[r]);
      e->t = ng_matgas_junction_index(x->mg, t->to_junction[r]);
      int rc = read_edge(x, e, t);
      if (rc != NG_OK)
        return rc;
    }
  }
  return NG_OK;
}

static const ng_matgas_kind attached_kinds[] = {NG_MATGAS_RECEIPT, NG_MATGAS_DELIVERY,
                                                NG_MATGAS_TRANSFER, NG_MATGAS_STORAGE};

/* A finite number of the row, 0 when absent. */
static double number0(const ng_matgas_table *t, size_t r, const char *name) {
  double v = ng_matgas_number(t, r, name);
  return isfinite(v) ? v : 0;
}

/* Receipts, deliveries, transfers and storages onto their junctions. Without any nominal
 * withdrawal in the file, deliveries and transfers withdraw the midpoints of their
 * [withdrawal_min, withdrawal_max]. */
static int read_attached(gas_ctx *x) {
  double nominal = 0, midpoints = 0;
  int rc = NG_OK;
  for (size_t k = 0; k < 4 && rc == NG_OK; k++) {
    ng_matgas_kind kind = attached_kinds[k];
    const ng_matgas_table *t = &x->mg->table[kind];
    for (size_t r = 0; r < t->rows && rc == NG_OK; r++) {
      gas_junction *j = &x->j[ng_matgas_junction_index(x->mg, t->junction[r])];
      if (!status_on(t, r)) {
        rc = warn(x, t->lines[r], "%s %ld is out of service (status 0): left out", table_name(kind),
                  t->id[r]);
        continue;
      }
      if (!j->on) {
        rc = warn(x, t->lines[r], "%s %ld is at junction %ld, out of service: left out",
                  table_name(kind), t->id[r], j->id);
        continue;
      }
      j->attached = true;
      if (kind == NG_MATGAS_RECEIPT) {
        j->receipt += number0(t, r, "injection_nominal") * x->k.u_f;
      } else if (kind == NG_MATGAS_STORAGE) {
        double tfc = ng_matgas_number(t, r, "total_field_capacity") * x->k.u_m;
        double pres = ng_matgas_number(t, r, "reservoir_p_max") * x->k.u_p;
        if (tfc > 0 && pres > 0 && isfinite(tfc / pres))
          j->storage_capacity += tfc / pres;
        else
          rc = warn(x, t->lines[r],
                    "storage %ld has no positive total_field_capacity and reservoir_p_max: it "
                    "adds no capacity",
                    t->id[r]);
      } else {
        double wn = number0(t, r, "withdrawal_nominal") * x->k.u_f;
        double wm =
            (number0(t, r, "withdrawal_min") + number0(t, r, "withdrawal_max")) / 2 * x->k.u_f;
        j->withdraw_nominal += wn;
        j->withdraw_mid += wm;
        nominal += fabs(wn);
        midpoints += fabs(wm);
      }
    }
  }
  if (rc == NG_OK && nominal == 0 && midpoints > 0) {
    x->use_mid = true;
    rc = warn(x, 0,
              "no delivery or transfer has a nominal withdrawal: the operating point withdraws "
              "the midpoints of their [withdrawal_min, withdrawal_max] (%g kg/s in all)",
              midpoints);
  }
  return rc;
}

static double junction_inject(const gas_ctx *x, const gas_junction *j) {
  return j->receipt - (x->use_mid ? j->withdraw_mid : j->withdraw_nominal);
}

/* ---- nodes ----------------------------------------------------------------------------------- */

static size_t uf_find(gas_junction *j, size_t i) {
  while (j[i].parent != i) {
    j[i].parent = j[j[i].parent].parent;
    i = j[i].parent;
  }
  return i;
}

/* Joins two sets, the one with the smaller junction id as the root. */
static void uf_join(gas_junction *j, size_t a, size_t b) {
  a = uf_find(j, a);
  b = uf_find(j, b);
  if (a == b)
    return;
  if (j[b].id < j[a].id) {
    size_t s = a;
    a = b;
    b = s;
  }
  j[b].parent = a;
}

/* Joins the junctions of every ROLE_MERGE edge and numbers the nodes in the file's order of their
 * roots; fills x->n (inject, root) and x->node_of. The previous nodes are freed. */
static int build_nodes(gas_ctx *x) {
  for (size_t i = 0; i < x->nj; i++)
    x->j[i].parent = i;
  for (size_t i = 0; i < x->ne; i++)
    if (x->e[i].role == ROLE_MERGE)
      uf_join(x->j, x->e[i].f, x->e[i].t);
  free(x->n);
  x->nn = 0;
  x->n = ng_calloc(x->nj ? x->nj : 1, sizeof *x->n);
  if (!x->n)
    return oom(x);
  for (size_t i = 0; i < x->nj; i++) {
    x->node_of[i] = SIZE_MAX;
    if (x->j[i].on && uf_find(x->j, i) == i) {
      x->n[x->nn].root = i;
      x->node_of[i] = x->nn++;
    }
  }
  for (size_t i = 0; i < x->nj; i++)
    if (x->j[i].on) {
      x->node_of[i] = x->node_of[uf_find(x->j, i)];
      x->n[x->node_of[i]].inject += junction_inject(x, &x->j[i]);
    }
  return NG_OK;
}

/* The pressure of the reference at the junction of the largest receipt: p_nominal when the file
 * sets it inside (p_min, p_max] (files that do not know it copy p_min), else p_max. */
static double receipt_reference(const gas_junction *j, const char **how) {
  if (j->p_nominal > 0 && isfinite(j->p_nominal) && !(j->p_nominal <= j->p_min) &&
      !(j->p_nominal > j->p_max)) {
    *how = "p_nominal";
    return j->p_nominal;
  }
  if (j->p_max > 0 && isfinite(j->p_max)) {
    *how = "p_max";
    return j->p_max;
  }
  *how = NULL;
  return NAN;
}

/* Chooses the pressure reference of every group of nodes joined by pipes and ratio edges: its
 * slack junctions (junction_type 1) at p_nominal, else the junction of its largest receipt. A
 * lone junction with nothing attached and no edge is dropped; any other group without a
 * reference is refused. Sets x->P0 (the largest reference pressure) and the nodes' pi. */
static int choose_references(gas_ctx *x) {
  size_t nn = x->nn;
  size_t *grp = ng_calloc(nn ? nn : 1, sizeof *grp);
  size_t *best = ng_calloc(nn ? nn : 1, sizeof *best); /* per group: row of its best receipt */
  double *best_q = ng_calloc(nn ? nn : 1, sizeof *best_q);
  bool *has_ref = ng_calloc(nn ? nn : 1, sizeof *has_ref);
  size_t *members = ng_calloc(nn ? nn : 1, sizeof *members); /* per group: nodes */
  bool *attached = ng_calloc(nn ? nn : 1, sizeof *attached); /* per group: anything attached */
  int rc = NG_OK;
  if (!grp || !best || !best_q || !has_ref || !members || !attached) {
    rc = oom(x);
    goto done;
  }
  for (size_t k = 0; k < nn; k++) {
    grp[k] = k;
    best[k] = SIZE_MAX;
    x->n[k].ref = x->n[k].dropped = x->n[k].edges = false;
  }
  for (size_t i = 0; i < x->ne; i++) {
    const gas_edge *e = &x->e[i];
    if (e->role != ROLE_PIPE && e->role != ROLE_RATIO)
      continue;
    size_t a = x->node_of[e->f], b = x->node_of[e->t];
    if (a == b)
      continue;
    x->n[a].edges = x->n[b].edges = true;
    while (grp[a] != a)
      a = grp[a] = grp[grp[a]];
    while (grp[b] != b)
      b = grp[b] = grp[grp[b]];
    if (a != b)
      grp[a < b ? b : a] = a < b ? a : b;
  }
  for (size_t k = 0; k < nn; k++) {
    size_t g = k;
    while (grp[g] != g)
      g = grp[g];
    grp[k] = g;
    members[g]++;
  }
  for (size_t i = 0; i < x->nj; i++)
    if (x->node_of[i] != SIZE_MAX && x->j[i].attached)
      attached[grp[x->node_of[i]]] = true;
  x->P0 = 0;
  /* slack junctions */
  for (size_t i = 0; i < x->nj && rc == NG_OK; i++) {
    const gas_junction *j = &x->j[i];
    if (!j->on || j->type != 1)
      continue;
    gas_node *nd = &x->n[x->node_of[i]];
    if (!(j->p_nominal > 0) || !isfinite(j->p_nominal)) {
      rc = ng_error_set_line(x->err, NG_EINVAL, "/gas", j->line,
                             "slack junction %ld (junction_type 1) needs a positive p_nominal",
                             j->id);
      break;
    }
    has_ref[grp[x->node_of[i]]] = true;
    double pi2 = j->p_nominal * j->p_nominal;
    if (nd->ref) {
      if (fabs(nd->pi - pi2) > 1e-12 * pi2)
        rc = warn(x, j->line,
                  "slack junction %ld is joined to another slack junction of a different "
                  "p_nominal: the first one's is kept",
                  j->id);
      continue;
    }
    nd->ref = true;
    nd->pi = pi2;
    snprintf(nd->ref_rule, sizeof nd->ref_rule, "slack junction %ld at p_nominal", j->id);
  }
  /* otherwise the largest receipt of the group (the first of equals in the file) */
  const ng_matgas_table *rt = &x->mg->table[NG_MATGAS_RECEIPT];
  for (size_t r = 0; r < rt->rows && rc == NG_OK; r++) {
    size_t ji = ng_matgas_junction_index(x->mg, rt->junction[r]);
    if (!status_on(rt, r) || !x->j[ji].on)
      continue;
    double q = number0(rt, r, "injection_nominal");
    size_t g = grp[x->node_of[ji]];
    if (best[g] == SIZE_MAX || q > best_q[g]) {
      best[g] = r;
      best_q[g] = q;
    }
  }
  for (size_t g = 0; g < nn && rc == NG_OK; g++) {
    if (grp[g] != g || has_ref[g])
      continue;
    if (best[g] == SIZE_MAX) {
      const gas_junction *j = &x->j[x->n[g].root];
      if (members[g] == 1 && !x->n[g].edges && !attached[g]) {
        x->n[g].dropped = true;
        rc = warn(x, j->line, "junction %ld is connected to nothing in service: left out", j->id);
        continue;
      }
      rc = ng_error_set_line(x->err, NG_EINVAL, "/gas", j->line,
                             "the %zu node(s) joined to junction %ld have no receipt and no "
                             "slack junction (junction_type 1): their pressures are undetermined",
                             members[g], j->id);
      break;
    }
    size_t ji = ng_matgas_junction_index(x->mg, rt->junction[best[g]]);
    const char *how;
    double p = receipt_reference(&x->j[ji], &how);
    if (!how) {
      rc = ng_error_set_line(x->err, NG_EINVAL, "/gas", x->j[ji].line,
                             "junction %ld of the largest receipt %ld needs a positive p_max or "
                             "p_nominal to be the pressure reference",
                             x->j[ji].id, rt->id[best[g]]);
      break;
    }
    gas_node *nd = &x->n[x->node_of[ji]];
    nd->ref = true;
    nd->pi = p * p;
    snprintf(nd->ref_rule, sizeof nd->ref_rule,
             "junction %ld of the largest receipt (%ld, %g kg/s) at %s", x->j[ji].id,
             rt->id[best[g]], best_q[g] * x->k.u_f, how);
  }
  for (size_t k = 0; k < nn; k++)
    if (x->n[k].ref && sqrt(x->n[k].pi) > x->P0)
      x->P0 = sqrt(x->n[k].pi);
  if (rc == NG_OK && !(x->P0 > 0))
    rc = ng_error_set(x->err, NG_EINVAL, "/gas",
                      "the gas network has no junction in service connected to anything");
done:
  free(grp);
  free(best);
  free(best_q);
  free(has_ref);
  free(members);
  free(attached);
  return rc;
}

/* ---- the operating point --------------------------------------------------------------------- */

/* The unknown flows: every pipe, and every group of parallel ratio edges (equal flows in one
 * group); ratio edges between two references, in a loop or against another between the same
 * nodes are left out. *out gets the list (malloc'd), *count its length. */
static int build_acts(gas_ctx *x, gas_act **out, size_t *count) {
  /* bound the system first: the search for parallel ratio edges below is quadratic in it */
  size_t bound = 0;
  for (size_t k = 0; k < x->nn; k++)
    bound += !x->n[k].ref && !x->n[k].dropped;
  for (size_t i = 0; i < x->ne; i++)
    bound += (x->e[i].role == ROLE_PIPE || x->e[i].role == ROLE_RATIO) &&
             x->node_of[x->e[i].f] != x->node_of[x->e[i].t];
  if (bound > GAS_MAX_UNKNOWNS)
    return ng_error_set(x->err, NG_ETOOBIG, "/gas",
                        "the gas network's steady state would have %zu unknowns, more than %d",
                        bound, GAS_MAX_UNKNOWNS);
  gas_act *a = ng_calloc(x->ne ? x->ne : 1, sizeof *a);
  size_t na = 0;
  int rc = NG_OK;
  if (!a)
    return oom(x);
  for (size_t i = 0; i < x->ne && rc == NG_OK; i++) {
    gas_edge *e = &x->e[i];
    e->act = SIZE_MAX;
    if (e->role != ROLE_PIPE && e->role != ROLE_RATIO)
      continue;
    size_t f = x->node_of[e->f], t = x->node_of[e->t];
    const char *what = table_name(e->kind);
    if (f == t) {
      rc = e->role == ROLE_PIPE
               ? warn(x, e->line,
                      "pipe %ld joins junctions that are one node (a short pipe or open valve in "
                      "parallel): it carries no flow",
                      e->id)
               : warn(x, e->line,
                      "%s %ld joins junctions that are one node: left out at the operating point",
                      what, e->id);
      e->role = ROLE_OUT; /* its volume still counts (hardware) */
      continue;
    }
    if (e->role == ROLE_PIPE) {
      double s = x->F0 / (e->coefficient * x->P0);
      a[na] = (gas_act){f, t, false, s * s, 0, 1};
      e->act = na++;
      continue;
    }
    if (x->n[f].ref && x->n[t].ref) {
      e->role = ROLE_OUT;
      rc = warn(x, e->line, "%s %ld joins two pressure references: left out", what, e->id);
      continue;
    }
    size_t g = SIZE_MAX;
    bool against = false;
    for (size_t q = 0; q < na; q++)
      if (a[q].ratio && ((a[q].f == f && a[q].t == t) || (a[q].f == t && a[q].t == f))) {
        g = q;
        against = a[q].f == t;
        break;
      }
    if (g == SIZE_MAX) {
      a[na] = (gas_act){f, t, true, 0, e->ratio * e->ratio, 1};
      e->act = na++;
    } else if (against) {
      e->role = ROLE_OUT;
      rc = warn(x, e->line,
                "%s %ld runs against another one between the same junctions: left out at the "
                "operating point",
                what, e->id);
    } else {
      if (fabs(a[g].r2 - e->ratio * e->ratio) > 1e-12 * a[g].r2)
        rc = warn(x, e->line,
                  "%s %ld is in parallel with another one of a different ratio: both run at the "
                  "first one's (%g)",
                  what, e->id, sqrt(a[g].r2));
      a[g].count++;
      e->act = g;
    }
  }
  if (rc != NG_OK) {
    free(a);
    return rc;
  }
  *out = a;
  *count = na;
  return NG_OK;
}

/* Residual of the scaled Newton system at (xp, xf): rows [0, nu) the balances of the unknown
 * nodes (inject + inflow - outflow, / F0), rows [nu, nu + na) the laws (pipes:
 * pi_f - pi_t - w f|f|, ratio: pi_t - r^2 pi_f, / P0^2). col maps a node to its unknown, -1 for
 * a reference. With J not NULL, the Jacobian (column-major, n x n); |f| is floored at 1e-8 in
 * its pipe entries, so that a pipe without flow keeps the system regular. */
static double residual(const gas_ctx *x, const gas_act *a, size_t na, const long *col, size_t nu,
                       const double *xp, const double *xf, double *res, double *J) {
  size_t n = nu + na;
  if (J)
    memset(J, 0, n * n * sizeof *J);
  for (size_t k = 0; k < x->nn; k++)
    if (col[k] >= 0)
      res[col[k]] = x->n[k].inject / x->F0;
  for (size_t q = 0; q < na; q++) {
    size_t row = nu + q;
    long cf = col[a[q].f], ct = col[a[q].t];
    if (cf >= 0)
      res[cf] -= xf[q];
    if (ct >= 0)
      res[ct] += xf[q];
    if (J) {
      if (cf >= 0)
        J[row * n + (size_t)cf] -= 1;
      if (ct >= 0)
        J[row * n + (size_t)ct] += 1;
    }
    if (a[q].ratio) {
      res[row] = xp[a[q].t] - a[q].r2 * xp[a[q].f];
      if (J) {
        if (ct >= 0)
          J[(size_t)ct * n + row] += 1;
        if (cf >= 0)
          J[(size_t)cf * n + row] -= a[q].r2;
      }
    } else {
      res[row] = xp[a[q].f] - xp[a[q].t] - a[q].w * xf[q] * fabs(xf[q]);
      if (J) {
        if (cf >= 0)
          J[(size_t)cf * n + row] += 1;
        if (ct >= 0)
          J[(size_t)ct * n + row] -= 1;
        J[row * n + row] -= 2 * a[q].w * fmax(fabs(xf[q]), 1e-8);
      }
    }
  }
  double m = 0;
  for (size_t i = 0; i < n; i++)
    if (fabs(res[i]) > m || isnan(res[i]))
      m = isnan(res[i]) ? INFINITY : fmax(m, fabs(res[i]));
  return m;
}

/* The largest node imbalance at (xp, xf), kg/s (res is overwritten). */
static double worst_balance(const gas_ctx *x, const gas_act *a, size_t na, const long *col,
                            size_t nu, const double *xp, const double *xf, double *res) {
  residual(x, a, na, col, nu, xp, xf, res, NULL);
  double m = 0;
  for (size_t i = 0; i < nu; i++)
    m = fmax(m, fabs(res[i]));
  return m * x->F0;
}

/* Initial squared pressures: every node takes its reference's, carried across ratio edges by
 * their ratio (breadth first from the references, over the adjacency lists of the acts), flows
 * 0. queue and seen have nn entries, start nn + 1, adj 2 na. */
static void initial_guess(const gas_ctx *x, const gas_act *a, size_t na, double *xp, double *xf,
                          size_t *queue, bool *seen, size_t *start, size_t *adj) {
  size_t nn = x->nn, head = 0, tail = 0;
  memset(start, 0, (nn + 1) * sizeof *start);
  for (size_t q = 0; q < na; q++) {
    start[a[q].f + 1]++;
    start[a[q].t + 1]++;
  }
  for (size_t k = 0; k < nn; k++)
    start[k + 1] += start[k];
  for (size_t k = 0; k < nn; k++) /* queue holds each node's next free slot while filling */
    queue[k] = start[k];
  for (size_t q = 0; q < na; q++) {
    adj[queue[a[q].f]++] = q;
    adj[queue[a[q].t]++] = q;
  }
  for (size_t k = 0; k < nn; k++) {
    seen[k] = x->n[k].ref;
    xp[k] = x->n[k].ref ? x->n[k].pi / (x->P0 * x->P0) : 1;
    if (x->n[k].ref)
      queue[tail++] = k;
  }
  for (size_t q = 0; q < na; q++)
    xf[q] = 0;
  while (head < tail) {
    size_t k = queue[head++];
    for (size_t m = start[k]; m < start[k + 1]; m++) {
      const gas_act *e = &a[adj[m]];
      size_t o = e->f == k ? e->t : e->f;
      if (seen[o])
        continue;
      double v = !e->ratio ? xp[k] : e->f == k ? xp[k] * e->r2 : xp[k] / e->r2;
      seen[o] = true;
      xp[o] = v;
      queue[tail++] = o;
    }
  }
}

/* Damped Newton on the scaled system (LAPACKE dgesv, steps halved until the residual decreases
 * and every squared pressure stays positive). Converged at a scaled residual of 1e-13, or when no
 * step improves one below 1e-9 (rounding). Fills the nodes' pi and the acts' flows (kg/s). */
static int newton(gas_ctx *x, gas_act *a, size_t na, double *flow) {
  size_t nu = 0;
  for (size_t k = 0; k < x->nn; k++)
    nu += !x->n[k].ref && !x->n[k].dropped;
  size_t n = nu + na;
  if (n > GAS_MAX_UNKNOWNS)
    return ng_error_set(x->err, NG_ETOOBIG, "/gas",
                        "the gas network's steady state has %zu unknowns, more than %d", n,
                        GAS_MAX_UNKNOWNS);
  long *col = ng_calloc(x->nn ? x->nn : 1, sizeof *col);
  double *xp = ng_calloc(x->nn ? x->nn : 1, sizeof *xp);
  double *tp = ng_calloc(x->nn ? x->nn : 1, sizeof *tp);
  double *xf = ng_calloc(na ? na : 1, sizeof *xf), *tf = ng_calloc(na ? na : 1, sizeof *tf);
  double *res = ng_calloc(n ? n : 1, sizeof *res), *dx = ng_calloc(n ? n : 1, sizeof *dx);
  double *J = ng_calloc2(n ? n : 1, n ? n : 1, sizeof *J);
  lapack_int *ipiv = ng_calloc(n ? n : 1, sizeof *ipiv);
  size_t *queue = ng_calloc(x->nn ? x->nn : 1, sizeof *queue);
  bool *seen = ng_calloc(x->nn ? x->nn : 1, sizeof *seen);
  size_t *start = ng_calloc(x->nn + 1, sizeof *start), *adj = ng_calloc(2 * na + 1, sizeof *adj);
  int rc = NG_OK;
  if (!col || !xp || !tp || !xf || !tf || !res || !dx || !J || !ipiv || !queue || !seen || !start ||
      !adj) {
    rc = oom(x);
    goto done;
  }
  size_t u = 0;
  for (size_t k = 0; k < x->nn; k++)
    col[k] = x->n[k].ref || x->n[k].dropped ? -1 : (long)u++;
  initial_guess(x, a, na, xp, xf, queue, seen, start, adj);
  double m = residual(x, a, na, col, nu, xp, xf, res, J);
  int it = 0;
  while (m > 1e-13) {
    if (it >= GAS_NEWTON_MAX) {
      rc = ng_error_set(x->err, NG_EINVAL, "/gas",
                        "the steady state of the gas network did not converge in %d Newton steps: "
                        "largest imbalance %.3g kg/s (scaled residual %.3g)",
                        it, worst_balance(x, a, na, col, nu, xp, xf, res), m);
      goto done;
    }
    if (x->p->deadline_s > 0 && ng_clock_s() > x->p->deadline_s) {
      rc = ng_error_set(x->err, NG_ETIMEOUT, "/gas",
                        "the deadline passed while solving the gas network's steady state");
      goto done;
    }
    it++;
    for (size_t i = 0; i < n; i++)
      dx[i] = -res[i];
    lapack_int info = LAPACKE_dgesv(LAPACK_COL_MAJOR, (lapack_int)n, 1, J, (lapack_int)n, ipiv, dx,
                                    (lapack_int)n);
    if (info != 0) {
      rc = ng_error_set(x->err, NG_EINVAL, "/gas",
                        "the steady state of the gas network failed: singular Jacobian at Newton "
                        "step %d (a loop of compressors and regulators at fixed ratios?), largest "
                        "imbalance %.3g kg/s",
                        it, worst_balance(x, a, na, col, nu, xp, xf, res));
      goto done;
    }
    double t = 1, mt = INFINITY;
    bool accepted = false;
    for (int half = 0; half < 40 && !accepted; half++, t *= 0.5) {
      bool positive = true;
      for (size_t k = 0; k < x->nn; k++) {
        tp[k] = col[k] >= 0 ? xp[k] + t * dx[col[k]] : xp[k];
        positive = positive && (col[k] < 0 || tp[k] > 0);
      }
      if (!positive)
        continue;
      for (size_t q = 0; q < na; q++)
        tf[q] = xf[q] + t * dx[nu + q];
      mt = residual(x, a, na, col, nu, tp, tf, res, NULL);
      accepted = mt < m;
    }
    if (!accepted) {
      if (m <= 1e-9)
        break; /* stalled at rounding */
      rc = ng_error_set(x->err, NG_EINVAL, "/gas",
                        "the steady state of the gas network failed: no Newton step reduces the "
                        "residual (largest imbalance %.3g kg/s, scaled residual %.3g, step %d): "
                        "the nominal flows cannot be carried at these pressures and ratios",
                        worst_balance(x, a, na, col, nu, xp, xf, res), m, it);
      goto done;
    }
    memcpy(xp, tp, x->nn * sizeof *xp);
    memcpy(xf, tf, na * sizeof *xf);
    m = residual(x, a, na, col, nu, xp, xf, res, J);
  }
  for (size_t k = 0; k < x->nn; k++)
    x->n[k].pi = xp[k] * x->P0 * x->P0;
  for (size_t q = 0; q < na; q++)
    flow[q] = xf[q] * x->F0;
  x->iterations += it;
  x->merit = m;
done:
  free(col);
  free(xp);
  free(tp);
  free(xf);
  free(tf);
  free(res);
  free(dx);
  free(J);
  free(ipiv);
  free(queue);
  free(seen);
  free(start);
  free(adj);
  return rc;
}

/* Solves the operating point; the ratio edges found running backwards become open bypasses and
 * the point is solved again (at most GAS_ROUNDS_MAX solves). Fills every edge's flow. */
static int operating_point(gas_ctx *x) {
  int rc = NG_OK;
  for (size_t round = 0; rc == NG_OK; round++) {
    gas_act *a = NULL;
    size_t na = 0;
    double *flow = NULL;
    if ((rc = build_nodes(x)) != NG_OK || (rc = choose_references(x)) != NG_OK)
      return rc;
    double total = 0;
    for (size_t k = 0; k < x->nn; k++)
      total += fabs(x->n[k].inject);
    x->F0 = total > 0 ? total / 2 : 1;
    if ((rc = build_acts(x, &a, &na)) != NG_OK)
      return rc;
    flow = ng_calloc(na ? na : 1, sizeof *flow);
    if (!flow) {
      free(a);
      return oom(x);
    }
    rc = newton(x, a, na, flow);
    bool again = false;
    for (size_t i = 0; i < x->ne && rc == NG_OK; i++) {
      gas_edge *e = &x->e[i];
      if (e->act == SIZE_MAX)
        continue;
      e->flow = flow[e->act] / (double)a[e->act].count;
      if (e->role == ROLE_RATIO && flow[e->act] < -GAS_ZERO_FLOW * x->F0) {
        e->role = ROLE_MERGE;
        again = true;
        rc = warn(x, e->line,
                  "%s %ld would carry %g kg/s backwards at ratio %g: joined as an open bypass",
                  table_name(e->kind), e->id, -e->flow, e->ratio);
      }
    }
    free(a);
    free(flow);
    if (rc != NG_OK || !again)
      return rc;
    if (round + 1 >= GAS_ROUNDS_MAX)
      return ng_error_set(x->err, NG_EINVAL, "/gas",
                          "the gas network's operating point does not settle: compressors or "
                          "regulators still run backwards after %d solves",
                          GAS_ROUNDS_MAX);
  }
  return rc;
}

/* After the solve: ratio edges without flow are left out (their power would be 0) and pipes
 * without flow join their junctions (the limit of their linearised law); the nodes are rebuilt
 * with the solved pressures. */
static int settle(gas_ctx *x) {
  size_t nn = x->nn;
  double *pi_old = ng_calloc(nn ? nn : 1, sizeof *pi_old);
  bool *ref_old = ng_calloc(nn ? nn : 1, sizeof *ref_old);
  size_t *node_old = ng_calloc(x->nj ? x->nj : 1, sizeof *node_old);
  char(*rule_old)[120] = ng_calloc(nn ? nn : 1, sizeof *rule_old);
  bool *dropped = ng_calloc(nn ? nn : 1, sizeof *dropped);
  int rc = NG_OK;
  if (!pi_old || !ref_old || !node_old || !rule_old || !dropped) {
    rc = oom(x);
    goto done;
  }
  for (size_t k = 0; k < nn; k++) {
    pi_old[k] = x->n[k].pi;
    ref_old[k] = x->n[k].ref;
    memcpy(rule_old[k], x->n[k].ref_rule, sizeof rule_old[k]);
  }
  memcpy(node_old, x->node_of, x->nj * sizeof *node_old);
  for (size_t k = 0; k < nn; k++)
    dropped[k] = x->n[k].dropped;
  double zero = GAS_ZERO_FLOW * x->F0;
  for (size_t i = 0; i < x->ne && rc == NG_OK; i++) {
    gas_edge *e = &x->e[i];
    if (e->act == SIZE_MAX || fabs(e->flow) > zero)
      continue;
    if (e->role == ROLE_RATIO) {
      e->role = ROLE_OUT;
      rc = warn(x, e->line, "%s %ld carries no flow at the operating point: left out",
                table_name(e->kind), e->id);
    } else if (e->role == ROLE_PIPE) {
      e->role = ROLE_MERGE;
      rc = warn(x, e->line,
                "pipe %ld carries no flow at the operating point: its junctions are joined", e->id);
    }
  }
  if (rc == NG_OK)
    rc = build_nodes(x);
  for (size_t k = 0; k < x->nn && rc == NG_OK; k++) {
    gas_node *nd = &x->n[k];
    size_t root_old = node_old[nd->root];
    nd->pi = pi_old[root_old];
    nd->dropped = dropped[root_old];
    nd->ref = false;
  }
  /* a node holding a former reference is that reference, at its pressure */
  for (size_t i = 0; i < x->nj && rc == NG_OK; i++) {
    if (x->node_of[i] == SIZE_MAX || !ref_old[node_old[i]] || x->n[x->node_of[i]].ref)
      continue;
    gas_node *nd = &x->n[x->node_of[i]];
    nd->ref = true;
    nd->pi = pi_old[node_old[i]];
    memcpy(nd->ref_rule, rule_old[node_old[i]], sizeof nd->ref_rule);
  }
done:
  free(dropped);
  free(pi_old);
  free(ref_old);
  free(node_old);
  free(rule_old);
  return rc;
}

/* ---- the component network ------------------------------------------------------------------- */

static double node_pressure(const gas_node *nd) {
  return sqrt(nd->pi);
}

/* The subsystem of every translated node (from n0 on): "gas", or "gas-part-<k>" of a partition of
 * the graph of its pipes and compressors. */
static int subsystem_names(gas_ctx *x, size_t n0) {
  ng_network *net = &x->im->net;
  size_t nn = net->n_gas_nodes - n0;
  const ng_subsystem_spec *s = &x->p->gas;
  if (s->by == NG_SUBSYSTEMS_ONE) {
    for (size_t k = n0; k < net->n_gas_nodes; k++)
      snprintf(net->gas_nodes[k].subsystem, NG_NAME_MAX, "gas");
    return NG_OK;
  }
  if (s->by != NG_SUBSYSTEMS_PARTS)
    return ng_error_set(x->err, NG_EINVAL, "/gas",
                        "gas subsystems are by parts of the network or one; areas and zones are "
                        "MATPOWER's");
  if (s->parts < 1)
    return ng_error_set(x->err, NG_EINVAL, "/gas", "the number of gas parts must be positive");
  size_t *edges = ng_calloc(x->n_links ? 2 * x->n_links : 1, sizeof *edges);
  size_t *part = ng_calloc(nn ? nn : 1, sizeof *part);
  int rc = NG_OK;
  if (!edges || !part) {
    rc = oom(x);
    goto done;
  }
  for (size_t m = 0; m < x->n_links; m++) {
    edges[2 * m] = x->links[m].from - n0;
    edges[2 * m + 1] = x->links[m].to - n0;
  }
  rc = ng_partition_graph(nn, edges, x->n_links, NULL, (size_t)s->parts, NULL, part, NULL, x->err);
  if (rc != NG_OK) {
    ng_error_prefix(x->err, "/gas");
    goto done;
  }
  for (size_t k = 0; k < nn; k++)
    snprintf(net->gas_nodes[n0 + k].subsystem, NG_NAME_MAX, "gas-part-%zu", part[k] + 1);
done:
  free(edges);
  free(part);
  return rc;
}

/* The nodes: references as sources, the others as storages of their line pack; sources and
 * derived values of each. out_index maps a node to its component index. */
static int add_nodes(gas_ctx *x, const double *capacity, size_t *out_index) {
  char ptr[NG_POINTER_MAX], id[32];
  /* the junctions of each node as lists in file order: first[k], then next[i] */
  size_t *first = ng_calloc(x->nn ? x->nn : 1, sizeof *first);
  size_t *next = ng_calloc(x->nj ? x->nj : 1, sizeof *next);
  int rc = NG_OK;
  if (!first || !next) {
    rc = oom(x);
    goto done;
  }
  for (size_t k = 0; k < x->nn; k++)
    first[k] = SIZE_MAX;
  for (size_t i = x->nj; i-- > 0;)
    if (x->node_of[i] != SIZE_MAX) {
      next[i] = first[x->node_of[i]];
      first[x->node_of[i]] = i;
    }
  for (size_t k = 0; k < x->nn && rc == NG_OK; k++) {
    gas_node *nd = &x->n[k];
    out_index[k] = SIZE_MAX;
    if (nd->dropped)
      continue;
    size_t c;
    ng_net_node *v = ng_import_add_gas_node(x->im, x->err, &c);
    if (!v) {
      rc = NG_ENOMEM;
      break;
    }
    out_index[k] = c;
    const gas_junction *root = &x->j[nd->root];
    snprintf(v->id, sizeof v->id, NG_GAS_NODE_PREFIX "%ld", root->id);
    v->kind = nd->ref ? NG_NODE_SOURCE : NG_NODE_STORAGE;
    v->has_head = true;
    v->head = node_pressure(nd);
    v->demand = -nd->inject;
    double rec = 0, wd = 0;
    size_t members = 0;
    for (size_t i = first[k]; i != SIZE_MAX; i = next[i]) {
      members++;
      rec += x->j[i].receipt;
      wd += x->use_mid ? x->j[i].withdraw_mid : x->j[i].withdraw_nominal;
    }
    PTR(ptr, "/gas/nodes/%zu/head", c);
    if (nd->ref)
      rc = ng_import_derive(x->im, x->err, ptr, v->head,
                            "pressure reference: %s; damped Newton for the others (%d steps, "
                            "scaled residual %.2g); Pa",
                            nd->ref_rule, x->iterations, x->merit);
    else
      rc = ng_import_derive(x->im, x->err, ptr, v->head,
                            "operating pressure: steady state of the nominal flows by damped "
                            "Newton (%d steps), %zu junction(s) joined; Pa",
                            x->iterations, members);
    if (rc == NG_OK && !nd->ref) {
      v->has_capacity = true;
      v->capacity = capacity[k];
      PTR(ptr, "/gas/nodes/%zu/capacity", c);
      rc = ng_import_derive(x->im, x->err, ptr, v->capacity,
                            "line pack: half the volume / c^2 of each pipe, compressor and "
                            "regulator (c = %g m/s), + storage total_field_capacity / "
                            "reservoir_p_max; kg/Pa",
                            x->k.c);
    }
    PTR(ptr, "/gas/nodes/%zu/demand", c);
    if (rc == NG_OK)
      rc = ng_import_derive(
          x->im, x->err, ptr, v->demand, "withdrawals %g - receipts %g at %s (storages 0); kg/s",
          wd, rec, x->use_mid ? "the midpoints of [withdrawal_min, withdrawal_max]" : "nominal");
    PTR(ptr, "/gas/nodes/%zu", c);
    for (size_t i = first[k]; i != SIZE_MAX && rc == NG_OK; i = next[i]) {
      snprintf(id, sizeof id, "%ld", x->j[i].id);
      rc = ng_import_source_add(x->im, x->err, ptr, "gas", "junction", id, x->j[i].line);
    }
  }
  /* receipts, deliveries, transfers and storages name the node of their junction */
  for (size_t q = 0; q < 4 && rc == NG_OK; q++) {
    const ng_matgas_table *t = &x->mg->table[attached_kinds[q]];
    for (size_t r = 0; r < t->rows && rc == NG_OK; r++) {
      size_t ji = ng_matgas_junction_index(x->mg, t->junction[r]);
      size_t k = x->node_of[ji];
      if (!status_on(t, r) || k == SIZE_MAX || out_index[k] == SIZE_MAX)
        continue;
      PTR(ptr, "/gas/nodes/%zu", out_index[k]);
      snprintf(id, sizeof id, "%ld", t->id[r]);
      rc = ng_import_source_add(x->im, x->err, ptr, "gas", ng_matgas_kind_name(attached_kinds[q]),
                                id, t->lines[r]);
    }
  }
done:
  free(first);
  free(next);
  return rc;
}

/* Pipes (Weymouth), regulators (a pipe fitted to their operating flow) and compressors (the
 * isentropic law fitted to theirs). */
static int add_edges(gas_ctx *x, const size_t *out_index) {
  ng_network *net = &x->im->net;
  char ptr[NG_POINTER_MAX], id[32];
  int rc = NG_OK;
  if (!(x->links = ng_calloc(x->ne ? x->ne : 1, sizeof *x->links)))
    return oom(x);
  for (size_t i = 0; i < x->ne && rc == NG_OK; i++) {
    gas_edge *e = &x->e[i];
    if (e->role != ROLE_PIPE && e->role != ROLE_RATIO)
      continue;
    size_t f = x->node_of[e->f], t = x->node_of[e->t];
    if (f == t)
      continue;
    const char *from = net->gas_nodes[out_index[f]].id, *to = net->gas_nodes[out_index[t]].id;
    double pf = node_pressure(&x->n[f]), pt = node_pressure(&x->n[t]);
    gas_link *link = &x->links[x->n_links++];
    link->from = out_index[f];
    link->to = out_index[t];
    snprintf(id, sizeof id, "%ld", e->id);
    if (e->kind == NG_MATGAS_COMPRESSOR) {
      size_t c;
      ng_net_compressor *cp = ng_import_add_compressor(x->im, x->err, &c);
      if (!cp)
        return NG_ENOMEM;
      link->compressor = true;
      link->index = c;
      snprintf(cp->from, sizeof cp->from, "%s", from);
      snprintf(cp->to, sizeof cp->to, "%s", to);
      double r = pt / pf;
      cp->alpha = x->k.alpha;
      cp->k1 = cp->k2 = -x->k.cs;
      cp->power = e->flow * x->k.cs * (pow(r, x->k.alpha) - 1);
      PTR(ptr, "/gas/compressors/%zu/power", c);
      rc = ng_import_derive(x->im, x->err, ptr, cp->power,
                            "P = f0 c_s (r0^alpha - 1): f0 = %g kg/s, r0 = %g (geometric midpoint "
                            "of [%g, %g]), c_s = %g J/kg; W",
                            e->flow, r, e->ratio_lo, e->ratio_hi, x->k.cs);
      PTR(ptr, "/gas/compressors/%zu/k1", c);
      if (rc == NG_OK)
        rc = ng_import_derive(x->im, x->err, ptr, cp->k1,
                              "-c_s, c_s = Z R T / (M alpha) = %g x %g x %g / (%g x %g); J/kg",
                              x->k.Z, x->k.R, x->k.T, x->k.M, x->k.alpha);
      PTR(ptr, "/gas/compressors/%zu/k2", c);
      if (rc == NG_OK)
        rc = ng_import_derive(x->im, x->err, ptr, cp->k2, "-c_s, as k1; J/kg");
      PTR(ptr, "/gas/compressors/%zu/alpha", c);
      if (rc == NG_OK)
        rc = ng_import_derive(x->im, x->err, ptr, cp->alpha,
                              "(kappa - 1) / kappa, kappa = specific_heat_capacity_ratio %g",
                              x->k.kappa);
      PTR(ptr, "/gas/compressors/%zu", c);
      if (rc == NG_OK)
        rc = ng_import_source_add(x->im, x->err, ptr, "gas", "compressor", id, e->line);
      continue;
    }
    size_t c;
    ng_net_pipe *pp = ng_import_add_gas_pipe(x->im, x->err, &c);
    if (!pp)
      return NG_ENOMEM;
    link->index = c;
    snprintf(pp->from, sizeof pp->from, "%s", from);
    snprintf(pp->to, sizeof pp->to, "%s", to);
    PTR(ptr, "/gas/pipes/%zu/coefficient", c);
    if (e->kind == NG_MATGAS_PIPE) {
      pp->coefficient = e->coefficient;
      rc = ng_import_derive(x->im, x->err, ptr, pp->coefficient,
                            "Weymouth C = (pi D^2 / 4) / c sqrt(D / (lambda L)), D = %g m, L = %g "
                            "m, lambda = %g, c = %g m/s; (kg/s)/Pa",
                            e->d, e->len, e->lambda, x->k.c);
    } else {
      pp->coefficient = e->flow / sqrt(pf * pf - pt * pt);
      rc = ng_import_derive(x->im, x->err, ptr, pp->coefficient,
                            "regulator at reduction factor %g: the pipe law fitted to its "
                            "operating flow, C = f0 / sqrt(p_f^2 - p_t^2), f0 = %g kg/s; (kg/s)/Pa",
                            e->ratio, e->flow);
    }
    PTR(ptr, "/gas/pipes/%zu", c);
    if (rc == NG_OK)
      rc = ng_import_source_add(x->im, x->err, ptr, "gas", ng_matgas_kind_name(e->kind), id,
                                e->line);
  }
  return rc;
}

/* Pressures of every junction in service, by its own id, and one warning per junction outside
 * its bounds (the first GAS_BOUND_WARNINGS, then one for the rest). */
static int add_pressures(gas_ctx *x) {
  x->im->gas_pressures = ng_calloc(x->nj ? x->nj : 1, sizeof *x->im->gas_pressures);
  if (!x->im->gas_pressures)
    return oom(x);
  size_t beyond = 0;
  int rc = NG_OK;
  for (size_t i = 0; i < x->nj && rc == NG_OK; i++) {
    const gas_junction *j = &x->j[i];
    size_t k = x->node_of[i];
    if (k == SIZE_MAX || x->n[k].dropped)
      continue;
    double p = node_pressure(&x->n[k]);
    ng_import_node_value *v = &x->im->gas_pressures[x->im->n_gas_pressures++];
    snprintf(v->id, sizeof v->id, "%ld", j->id);
    v->value = p;
    bool low = j->p_min > 0 && p < j->p_min * (1 - 1e-9);
    bool high = j->p_max > 0 && p > j->p_max * (1 + 1e-9);
    if (!low && !high)
      continue;
    if (x->bound_warnings++ < GAS_BOUND_WARNINGS)
      rc = warn(x, j->line, "junction %ld is at %.6g Pa at the operating point, %s its %s %.6g Pa",
                j->id, p, low ? "below" : "above", low ? "p_min" : "p_max",
                low ? j->p_min : j->p_max);
    else
      beyond++;
  }
  if (rc == NG_OK && beyond > 0)
    rc = warn(x, 0, "%zu more junctions are outside [p_min, p_max] at the operating point", beyond);
  return rc;
}

/* The line pack of each node: half the volume of each in-service pipe, compressor and regulator
 * at either end, over c^2 (mass = p V / c^2), and the storages' capacities. */
static int line_pack(gas_ctx *x, double **out) {
  double *cap = ng_calloc(x->nn ? x->nn : 1, sizeof *cap);
  if (!cap)
    return oom(x);
  double c2 = x->k.c * x->k.c;
  for (size_t i = 0; i < x->ne; i++) {
    const gas_edge *e = &x->e[i];
    if (!e->hardware || !x->j[e->f].on || !x->j[e->t].on || e->f == e->t)
      continue;
    if (!status_on(&x->mg->table[e->kind], e->row))
      continue;
    cap[x->node_of[e->f]] += e->volume / (2 * c2);
    cap[x->node_of[e->t]] += e->volume / (2 * c2);
  }
  for (size_t i = 0; i < x->nj; i++)
    if (x->node_of[i] != SIZE_MAX)
      cap[x->node_of[i]] += x->j[i].storage_capacity;
  *out = cap;
  return NG_OK;
}

/* The largest |inflow - outflow - demand| over the translated storages by the network's own laws
 * at their heads (what assembly reports as their imbalances), into im->gas_max_residual, kg/s. */
static int max_residual(gas_ctx *x, size_t n0) {
  ng_network *net = &x->im->net;
  size_t nn = net->n_gas_nodes - n0;
  double *f = ng_calloc(nn ? nn : 1, sizeof *f);
  if (!f)
    return oom(x);
  for (size_t k = 0; k < nn; k++)
    f[k] = -net->gas_nodes[n0 + k].demand;
  for (size_t m = 0; m < x->n_links; m++) {
    const gas_link *l = &x->links[m];
    double hf = net->gas_nodes[l->from].head, ht = net->gas_nodes[l->to].head, q;
    if (l->compressor) {
      const ng_net_compressor *c = &net->compressors[l->index];
      q = ng_compressor_flow(c->power, c->k1, c->k2, c->alpha, hf, ht, NULL, NULL);
    } else {
      q = ng_gas_pipe_flow(net->gas_pipes[l->index].coefficient, hf, ht, NULL, NULL);
    }
    f[l->from - n0] -= q;
    f[l->to - n0] += q;
  }
  double worst = 0;
  for (size_t k = 0; k < nn; k++)
    if (net->gas_nodes[n0 + k].kind != NG_NODE_SOURCE && !(fabs(f[k]) <= worst))
      worst = fabs(f[k]); /* a NAN (a law undefined) makes it NAN */
  x->im->gas_max_residual = worst;
  free(f);
  if (!(worst <= 1e-6 * x->F0))
    return ng_error_set(x->err, NG_EINVAL, "/gas",
                        "the translated gas network does not balance at its operating point "
                        "(largest imbalance %.3g kg/s)",
                        worst);
  return NG_OK;
}

int ng_import_gas(ng_import *im, const ng_matgas_case *mg, const ng_import_params *p,
                  ng_error *err) {
  gas_ctx x;
  memset(&x, 0, sizeof x);
  x.im = im;
  x.mg = mg;
  x.p = p;
  x.err = err;
  double *capacity = NULL;
  size_t *out_index = NULL;
  size_t n0 = im->net.n_gas_nodes;
  im->has_gas = true;
  int rc = read_props(&x);
  if (rc == NG_OK)
    rc = read_junctions(&x);
  if (rc == NG_OK)
    rc = read_edges(&x);
  if (rc == NG_OK)
    rc = read_attached(&x);
  if (rc == NG_OK)
    rc = operating_point(&x);
  if (rc == NG_OK)
    rc = settle(&x);
  if (rc == NG_OK)
    rc = line_pack(&x, &capacity);
  if (rc == NG_OK && !(out_index = ng_calloc(x.nn ? x.nn : 1, sizeof *out_index)))
    rc = oom(&x);
  if (rc == NG_OK)
    rc = add_nodes(&x, capacity, out_index);
  if (rc == NG_OK)
    rc = add_edges(&x, out_index);
  if (rc == NG_OK)
    rc = subsystem_names(&x, n0);
  if (rc == NG_OK)
    rc = add_pressures(&x);
  if (rc == NG_OK)
    rc = max_residual(&x, n0);
  free(capacity);
  free(out_index);
  free(x.j);
  free(x.e);
  free(x.node_of);
  free(x.n);
  free(x.links);
  return rc;
}
