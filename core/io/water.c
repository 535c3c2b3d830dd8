/* water.c: an EPANET network to the water part of a component network, and EPANET's hydraulics
 * at time 0 solved with the translated network as its operating point. */
#include "io/water.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/alloc.h"
#include "base/clock.h"
#include "io/partition.h"

#define PTR(buf, ...) snprintf(buf, sizeof buf, __VA_ARGS__)

static const double pi = 3.14159265358979323846;

/* EPANET's internal units are ft and cfs; its laws are evaluated there, with its constants
 * (hydcoeffs.c), and converted to SI on the way out. */
#define HW_EXP 1.852       /* Hazen-Williams flow exponent */
#define HW_K_US 4.727      /* H-W resistance r = 4.727 L C^-1.852 d^-4.871, ft and cfs */
#define MINOR_K_US 0.02517 /* minor loss m = 0.02517 K / d^4: 8 / (g pi^2), ft and cfs */
#define DW_G_US 32.2       /* gravity in ft/s^2 of the D-W resistance L / (2 g d A^2) */
#define CM_K_US 1.49       /* Manning's constant in ft^(1/3)/s */
#define CSMALL_US 1e-6     /* the linear resistance of an open valve without minor loss, ft/cfs */
#define TINY_CURVE 1e-6    /* EPANET's TINY of powercurve() */

#define MAX_OUTER 60  /* status checks and refits of flow-dependent laws */
#define SETTLED 1e-10 /* relative flow change at which refitted laws have settled */

/* ---------------------------------------------------------------------------------------------
 * The network as the translation sees it */

/* How a link's head loss depends on its flow (pumps apart). */
typedef enum wlaw {
  LAW_HW = 0,    /* r q^1.852 (+ m q^2) */
  LAW_DW,        /* f(q) r q^2 + m q^2, laminar below Re 2000 */
  LAW_CM,        /* (r + m) q^2 */
  LAW_QUADRATIC, /* a valve: m q^2 */
  LAW_LINEAR,    /* an open valve without minor loss: CSMALL q */
  LAW_PUMP
} wlaw;

typedef struct wnode {
  const char *id;
  const char *table;
  long line;
  ng_epanet_node_kind kind;
  size_t index;    /* in en's array of that kind */
  double elev_m;   /* junction and tank elevation, reservoir head */
  double head;     /* fixed head, then the solved one */
  double demand;   /* junctions, m^3/s */
  double capacity; /* tanks, m^2 */
  bool fixed;      /* reservoir or tank */
  bool dropped;    /* a dead end or isolated junction: not in the component network */
  long comp;       /* index among the component water nodes, -1 */
} wnode;

typedef struct wlink {
  const char *id;
  const char *table;
  long line;
  ng_epanet_link_kind kind;
  size_t index; /* in en's array of that kind */
  size_t n1, n2;
  wlaw law;
  /* pipes and valves, EPANET's internal units */
  double r_us;      /* friction resistance */
  double km_us;     /* minor loss coefficient */
  double d_ft;      /* diameter */
  double rel_rough; /* D-W roughness / diameter */
  double visc_d;    /* D-W kinematic viscosity x diameter, ft^3/s */
  double k_file;    /* the minor loss (or TCV setting) as in the file */
  /* pumps */
  double speed;
  bool custom;    /* multi-point curve */
  double a, b, c; /* power fit gain a - b q^c at speed 1 (m, m^3/s) */
  double hmax;    /* shutoff head of the status check at speed 1, m */
  double q0;      /* EPANET's first flow at speed 1 (its Q0), m^3/s */
  const ng_epanet_curve *curve;
  /* state at time 0 */
  bool cv;          /* a check-valve pipe */
  bool closed;      /* by the file or a control: not in the network */
  bool temp_closed; /* by the status rules of the solve */
  const char *why;  /* the rule that closed it */
  bool dropped;     /* joins a dropped junction */
  double q;         /* m^3/s from n1 to n2 */
  /* the translated law at the operating point */
  double coef, expo;            /* pipes: Q = coef |dh|^expo */
  double shutoff, pcoef, pexpo; /* pumps */
  size_t seg;                   /* custom pumps: the curve segment [seg, seg + 1] */
  long comp;                    /* index among the component pipes or pumps, -1 */
} wlink;

typedef struct water {
  const ng_epanet_network *en;
  ng_import *im;
  wnode *nodes;
  size_t nn;
  wlink *links;
  size_t nl;
  /* the component network being solved (water part only) */
  ng_net_node *cn;
  size_t ncn;
  ng_net_pipe *cp;
  size_t ncp;
  ng_net_pump *cu;
  size_t ncu;
  size_t *order; /* dropped junctions in the order they were dropped */
  size_t n_order;
  long *via; /* by junction: the link a dead end hangs from, -1 for an isolated junction */
  size_t *adj_start, *adj; /* the links at each node */
} water;

static bool is_pipe_like(const wlink *l) {
  return l->law != LAW_PUMP;
}

static bool law_depends_on_flow(const wlink *l) {
  return (l->law == LAW_HW && l->km_us > 0) || l->law == LAW_DW ||
         (l->law == LAW_PUMP && l->custom);
}

static bool link_open(const wlink *l) {
  return !l->closed && !l->temp_closed && !l->dropped;
}

/* ---------------------------------------------------------------------------------------------
 * Head loss laws (EPANET's, in its internal units) */

/* EPANET's D-W friction factor at w = q / (nu d) = Re pi / 4 (Re >= 2000): Swamee and Jain's
 * approximation of Colebrook-White from Re 4000, Dunlop's cubic interpolation between. */
static double friction_factor(double w, double rel_rough) {
  double ln10 = log(10.0);
  double re = 4.0 * w / pi;
  if (re >= 4000.0) {
    double y = 0.25 / pow(log10(rel_rough / 3.7 + 5.74 / pow(re, 0.9)), 2);
    return y;
  }
  double y2 = rel_rough / 3.7 + 5.74 / pow(4000.0, 0.9);
  double y3 = -2.0 / ln10 * log(y2);
  double fa = 1.0 / (y3 * y3);
  double fb = (2.0 + (-3.6 / ln10) * (5.74 / pow(4000.0, 0.9)) / (y2 * y3)) * fa;
  double r = re / 2000.0;
  double x1 = 7.0 * fa - fb;
  double x2 = 0.128 - 17.0 * fa + 2.5 * fb;
  double x3 = -0.128 + 13.0 * fa - 2.0 * fb;
  double x4 = 0.032 - 3.0 * fa + 0.5 * fb;
  return x1 + r * (x2 + r * (x3 + r * x4));
}

/* Head loss in ft at flow q >= 0 cfs of a pipe-like link, by EPANET's law (without its
 * linearisation of vanishing flows, which only matters at zero flow). */
static double headloss_us(const wlink *l, double q) {
  switch (l->law) {
  case LAW_HW:
    return l->r_us * pow(q, HW_EXP) + l->km_us * q * q;
  case LAW_DW: {
    double w = q / l->visc_d;
    if (w <= 500.0 * pi) /* Re <= 2000: Hagen-Poiseuille, f = 64 / Re */
      return (16.0 * pi * l->visc_d * l->r_us + l->km_us * q) * q;
    return (friction_factor(w, l->rel_rough) * l->r_us + l->km_us) * q * q;
  }
  case LAW_CM:
    return (l->r_us + l->km_us) * q * q;
  case LAW_QUADRATIC:
    return l->km_us * q * q;
  case LAW_LINEAR:
    return CSMALL_US * q;
  case LAW_PUMP:
    break;
  }
  return 0.0;
}

/* The exponent e of the translated law Q = C |dh|^e. */
static double law_exponent(const wlink *l) {
  switch (l->law) {
  case LAW_HW:
    return 1.0 / HW_EXP;
  case LAW_LINEAR:
    return 1.0;
  default:
    return 0.5;
  }
}

/* Fits C of Q = C |dh|^e through EPANET's head loss at the flow q (m^3/s): C = q / h(q)^e. For a
 * law that is a power of the flow (H-W without minor loss, C-M, valves) any q gives the same C;
 * it is then evaluated at 1 cfs. */
static void fit_pipe(wlink *l) {
  l->expo = law_exponent(l);
  double q_us = law_depends_on_flow(l) ? fabs(l->q) / NG_EPANET_M3_PER_FT3 : 1.0;
  double h_m = headloss_us(l, q_us) * NG_EPANET_M_PER_FT;
  l->coef = q_us * NG_EPANET_M3_PER_FT3 / pow(h_m, l->expo);
}

/* EPANET's powercurve(): the gain a - b q^c through (0, h0), (q1, h1), (q2, h2), in the units
 * given; false when EPANET refuses the curve (its error 227). */
static bool power_fit(double h0, double h1, double h2, double q1, double q2, double *a, double *b,
                      double *c) {
  if (h0 < TINY_CURVE || h0 - h1 < TINY_CURVE || h1 - h2 < TINY_CURVE || q1 < TINY_CURVE ||
      q2 - q1 < TINY_CURVE)
    return false;
  *a = h0;
  *c = log((h0 - h2) / (h0 - h1)) / log(q2 / q1);
  if (!(*c > 0.0 && *c <= 20.0))
    return false;
  *b = (h0 - h1) / pow(q1, *c);
  return *b > 0.0 && isfinite(*b);
}

/* The pump's law at speed s and flow q (m^3/s): power-function pumps scale as EPANET's
 * pumpcoeff() does (shutoff s^2 a, coefficient b s^(2-c)); a multi-point curve gives the
 * segment that holds q / s (the first or last one beyond the curve), gain s^2 h0 + s r q. */
static void fit_pump(wlink *l) {
  double s = l->speed;
  if (!l->custom) {
    l->shutoff = s * s * l->a;
    l->pcoef = l->b * pow(s, 2.0 - l->c);
    l->pexpo = l->c;
    return;
  }
  const ng_epanet_curve *cv = l->curve;
  double q = fabs(l->q) / s;
  size_t k2 = 0;
  while (k2 < cv->n && cv->x_si[k2] < q)
    k2++;
  if (k2 == 0)
    k2 = 1;
  else if (k2 == cv->n)
    k2--;
  size_t k1 = k2 - 1;
  double slope = (cv->y_si[k2] - cv->y_si[k1]) / (cv->x_si[k2] - cv->x_si[k1]);
  double h0 = cv->y_si[k1] - slope * cv->x_si[k1];
  l->seg = k1;
  l->shutoff = s * s * h0;
  l->pcoef = -slope * s;
  l->pexpo = 1.0;
}

/* ---------------------------------------------------------------------------------------------
 * Reading the network: nodes, links, their state at time 0 */

/* A tank's capacity (m^2) into *area with its rule: the cross-section, or the slope of its volume
 * curve (m^3 per m of level) on the segment that holds the initial level. NG_EINVAL when that
 * slope is not positive (a curve of one point, or volumes that do not rise). */
static int tank_capacity(const ng_epanet_network *en, const ng_epanet_tank *t, double *area,
                         char *rule, size_t size, ng_error *err) {
  if (t->volume_curve < 0) {
    snprintf(rule, size, "pi D^2 / 4, the cross-section of a tank of diameter D = %.10g m; m^2",
             t->diameter_m);
    *area = pi * t->diameter_m * t->diameter_m / 4.0;
    return NG_OK;
  }
  const ng_epanet_curve *c = &en->curves[t->volume_curve];
  size_t k = 1;
  while (k + 1 < c->n && c->x_si[k] < t->init_level_m)
    k++;
  *area = c->n < 2 ? 0.0 : (c->y_si[k] - c->y_si[k - 1]) / (c->x_si[k] - c->x_si[k - 1]);
  if (!(*area > 0.0) || !isfinite(*area))
    return ng_error_set_line(err, NG_EINVAL, "/water", c->line,
                             "tank '%s': volume curve '%s' does not rise at the initial level "
                             "%g m, so the tank has no cross-section there",
                             t->id, c->id, t->init_level_m);
  snprintf(rule, size,
           "dV/dh of volume curve '%s' on its segment %zu-%zu, which holds the initial level %.10g "
           "m; m^2",
           c->id, k, k + 1, t->init_level_m);
  return NG_OK;
}

/* The next node of w, zeroed but for what every node has. */
static wnode *next_node(water *w, const char *id, const char *table, long line,
                        ng_epanet_node_kind kind, size_t index) {
  wnode *v = &w->nodes[w->nn++];
  memset(v, 0, sizeof *v);
  v->id = id;
  v->table = table;
  v->line = line;
  v->kind = kind;
  v->index = index;
  v->fixed = kind != NG_EPANET_JUNCTION;
  v->comp = -1;
  return v;
}

static int add_nodes(water *w, ng_error *err) {
  const ng_epanet_network *en = w->en;
  size_t nj = en->n_junctions, nr = en->n_reservoirs, nt = en->n_tanks;
  double *demand = ng_calloc(nj ? nj : 1, sizeof *demand);
  double *rhead = ng_calloc(nr ? nr : 1, sizeof *rhead);
  w->nodes = ng_calloc(nj + nr + nt, sizeof *w->nodes);
  w->via = ng_calloc(nj ? nj : 1, sizeof *w->via);
  w->order = ng_calloc(nj ? nj : 1, sizeof *w->order);
  int rc = NG_OK;
  if (!demand || !rhead || !w->nodes || !w->via || !w->order) {
    rc = ng_error_set(err, NG_ENOMEM, "/water", "out of memory for %zu water nodes", nj + nr + nt);
    goto done;
  }
  if ((rc = ng_epanet_state_at_zero(en, demand, rhead, err)) != NG_OK)
    goto done;
  for (size_t i = 0; i < nj; i++) {
    const ng_epanet_junction *j = &en->junctions[i];
    wnode *v = next_node(w, j->id, "JUNCTIONS", j->line, NG_EPANET_JUNCTION, i);
    v->elev_m = j->elevation_m;
    v->demand = demand[i];
  }
  for (size_t i = 0; i < nr; i++) {
    const ng_epanet_reservoir *r = &en->reservoirs[i];
    wnode *v = next_node(w, r->id, "RESERVOIRS", r->line, NG_EPANET_RESERVOIR, i);
    v->elev_m = v->head = rhead[i];
  }
  for (size_t i = 0; i < nt && rc == NG_OK; i++) {
    const ng_epanet_tank *t = &en->tanks[i];
    wnode *v = next_node(w, t->id, "TANKS", t->line, NG_EPANET_TANK, i);
    v->elev_m = t->elevation_m;
    v->head = t->elevation_m + t->init_level_m;
    char rule[NG_IMPORT_RULE_MAX];
    rc = tank_capacity(en, t, &v->capacity, rule, sizeof rule, err);
  }
done:
  free(demand);
  free(rhead);
  return rc;
}

/* The unified node number of an EPANET node reference. */
static size_t node_number(const ng_epanet_network *en, ng_epanet_node_ref r) {
  switch (r.kind) {
  case NG_EPANET_JUNCTION:
    return r.index;
  case NG_EPANET_RESERVOIR:
    return en->n_junctions + r.index;
  case NG_EPANET_TANK:
    break;
  }
  return en->n_junctions + en->n_reservoirs + r.index;
}

/* A pipe's law in EPANET's units from the file's values (resistcoeff(), convertunits()). */
static void pipe_law(const ng_epanet_network *en, const ng_epanet_pipe *p, wlink *l) {
  double len_ft = p->length_m / NG_EPANET_M_PER_FT, d_ft = p->diameter_m / NG_EPANET_M_PER_FT;
  l->d_ft = d_ft;
  l->k_file = p->minor_loss;
  l->km_us = MINOR_K_US * p->minor_loss / pow(d_ft, 4);
  switch (en->headloss) {
  case NG_EPANET_HW:
    l->law = LAW_HW;
    l->r_us = HW_K_US * len_ft / pow(p->roughness, HW_EXP) / pow(d_ft, 4.871);
    break;
  case NG_EPANET_DW: {
    l->law = LAW_DW;
    double area = pi * d_ft * d_ft / 4.0;
    l->r_us = len_ft / 2.0 / DW_G_US / d_ft / (area * area);
    /* roughness in millifeet (US files) or mm (SI files) */
    double rough_ft = en->si ? p->roughness / 1000.0 / NG_EPANET_M_PER_FT : p->roughness / 1000.0;
    l->rel_rough = rough_ft / d_ft;
    l->visc_d = en->viscosity_m2s / (NG_EPANET_M_PER_FT * NG_EPANET_M_PER_FT) * d_ft;
    break;
  }
  case NG_EPANET_CM: {
    l->law = LAW_CM;
    double k = 4.0 * p->roughness / (CM_K_US * pi * d_ft * d_ft);
    l->r_us = k * k * pow(d_ft / 4.0, -1.333) * len_ft;
    break;
  }
  }
  /* EPANET's first flow: 1 ft/s through the pipe */
  l->q = pi * d_ft * d_ft / 4.0 * NG_EPANET_M3_PER_FT3;
}

/* A pump's curve fitted as EPANET's updatepumpparams() fits it. */
static int pump_curve(const ng_epanet_network *en, const ng_epanet_pump *u, wlink *l,
                      ng_error *err) {
  if (u->head_curve < 0)
    return ng_error_set_line(
        err, NG_EUNSUPPORTED, "/water", u->line,
        "pump '%s' is rated by POWER (a constant power, head = P / (rho g Q)): "
        "not translated; give it a HEAD curve",
        u->id);
  const ng_epanet_curve *cv = &en->curves[u->head_curve];
  l->curve = cv;
  const double *x = cv->x, *y = cv->y;
  bool ok;
  if (cv->n == 1 || (cv->n == 3 && x[0] == 0.0)) {
    /* a single point (q1, h1) stands for (0, 1.33334 h1), (q1, h1), (2 q1, 0) */
    double a, b, c;
    if (cv->n == 1) {
      ok = power_fit(1.33334 * y[0], y[0], 0.0, x[0], 2.0 * x[0], &a, &b, &c) &&
           power_fit(1.33334 * cv->y_si[0], cv->y_si[0], 0.0, cv->x_si[0], 2.0 * cv->x_si[0], &l->a,
                     &l->b, &l->c);
    } else {
      ok = power_fit(y[0], y[1], y[2], x[1], x[2], &a, &b, &c) &&
           power_fit(cv->y_si[0], cv->y_si[1], cv->y_si[2], cv->x_si[1], cv->x_si[2], &l->a, &l->b,
                     &l->c);
    }
    l->hmax = l->a;
    l->q0 = cv->n == 1 ? cv->x_si[0] : cv->x_si[1];
  } else {
    l->custom = true;
    ok = cv->n >= 2;
    for (size_t k = 1; ok && k < cv->n; k++)
      ok = y[k] < y[k - 1];
    l->hmax = cv->y_si[0];
    l->q0 = (cv->x_si[0] + cv->x_si[cv->n - 1]) / 2.0;
  }
  if (!ok)
    return ng_error_set_line(err, NG_EINVAL, "/water", cv->line,
                             "pump '%s': curve '%s' is not a pump curve EPANET can use (its error "
                             "227: heads must fall with flow%s)",
                             u->id, cv->id,
                             l->custom ? "" : ", and fit h = a - b q^c with 0 < c <= 20");
  return NG_OK;
}

/* Valves: a TCV as the pipe of its setting's minor loss, a valve fixed open as the pipe of its
 * own minor loss, a closed one left out; the others are refused. */
static int valve_law(const ng_epanet_valve *v, ng_epanet_status status, double setting, wlink *l,
                     ng_error *err) {
  static const char *const names[] = {"PRV", "PSV", "PBV", "FCV", "TCV", "GPV"};
  double d_ft = v->diameter_m / NG_EPANET_M_PER_FT;
  l->d_ft = d_ft;
  l->closed = status == NG_EPANET_CLOSED;
  if (l->closed)
    return NG_OK;
  bool active = status == NG_EPANET_ACTIVE;
  if (v->type == NG_EPANET_GPV || (active && v->type != NG_EPANET_TCV))
    return ng_error_set_line(
        err, NG_EUNSUPPORTED, "/water", v->line,
        "%s '%s' %s: its law (%s) is not translated; only TCVs and valves "
        "fixed OPEN or CLOSED by [STATUS] are",
        names[v->type], v->id, v->type == NG_EPANET_GPV ? "is not closed" : "is active",
        v->type == NG_EPANET_GPV ? "a head loss curve" : "a controlled setting");
  l->k_file = active ? setting : v->minor_loss;
  l->km_us = MINOR_K_US * l->k_file / pow(d_ft, 4);
  l->law = l->km_us > 0 ? LAW_QUADRATIC : LAW_LINEAR;
  l->q = pi * d_ft * d_ft / 4.0 * NG_EPANET_M3_PER_FT3;
  return NG_OK;
}

/* The state of a link at time 0 before the controls: pumps by [STATUS] and their speed pattern
 * (demands() sets a patterned pump's speed and opens or closes it by it). */
static void pump_state(const ng_epanet_network *en, const ng_epanet_pump *u, wlink *l) {
  l->speed = u->speed;
  l->closed = u->status == NG_EPANET_CLOSED || u->speed == 0.0;
  if (u->pattern >= 0 && (size_t)u->pattern < en->n_patterns) {
    const ng_epanet_pattern *pt = &en->patterns[u->pattern];
    double v = pt->multipliers[ng_epanet_pattern_period(en, 0, pt->n)];
    l->speed = v;
    l->closed = !(v > 0.0);
  }
}

/* The valves' states, which controls may change before their laws are set. */
typedef struct valve_state {
  ng_epanet_status status;
  double setting;
} valve_state;

/* The next link of w, zeroed but for what every link has. */
static wlink *next_link(water *w, const char *id, const char *table, long line,
                        ng_epanet_link_kind kind, size_t index, ng_epanet_node_ref n1,
                        ng_epanet_node_ref n2) {
  wlink *l = &w->links[w->nl++];
  memset(l, 0, sizeof *l);
  l->id = id;
  l->table = table;
  l->line = line;
  l->kind = kind;
  l->index = index;
  l->n1 = node_number(w->en, n1);
  l->n2 = node_number(w->en, n2);
  l->comp = -1;
  return l;
}

static int add_links(water *w, valve_state *vs, ng_error *err) {
  const ng_epanet_network *en = w->en;
  size_t total = en->n_pipes + en->n_pumps + en->n_valves;
  w->links = ng_calloc(total ? total : 1, sizeof *w->links);
  if (!w->links)
    return ng_error_set(err, NG_ENOMEM, "/water", "out of memory for %zu water links", total);
  int rc = NG_OK;
  for (size_t i = 0; i < en->n_pipes; i++) {
    const ng_epanet_pipe *p = &en->pipes[i];
    wlink *l = next_link(w, p->id, "PIPES", p->line, NG_EPANET_PIPE, i, p->node1, p->node2);
    pipe_law(en, p, l);
    l->cv = p->status == NG_EPANET_CV;
    l->closed = p->status == NG_EPANET_CLOSED;
  }
  for (size_t i = 0; i < en->n_pumps && rc == NG_OK; i++) {
    const ng_epanet_pump *u = &en->pumps[i];
    wlink *l = next_link(w, u->id, "PUMPS", u->line, NG_EPANET_PUMP, i, u->node1, u->node2);
    l->law = LAW_PUMP;
    pump_state(en, u, l);
    rc = pump_curve(en, u, l, err);
  }
  for (size_t i = 0; i < en->n_valves; i++) {
    const ng_epanet_valve *v = &en->valves[i];
    next_link(w, v->id, "VALVES", v->line, NG_EPANET_VALVE, i, v->node1, v->node2);
    vs[i].status = v->status;
    vs[i].setting = v->setting;
  }
  return rc;
}

/* The link of kind and index among w->links (pipes, then pumps, then valves). */
static wlink *link_of(water *w, ng_epanet_link_kind kind, size_t index) {
  const ng_epanet_network *en = w->en;
  size_t at = index;
  if (kind != NG_EPANET_PIPE)
    at += en->n_pipes;
  if (kind == NG_EPANET_VALVE)
    at += en->n_pumps;
  return &w->links[at];
}

/* Applies the [CONTROLS] that act at time 0 as EPANET's controls() does before its first solve:
 * timers at time 0, clock times at the start clock, tank levels on the initial levels (a control
 * on a reservoir always fires: EPANET compares two equal volumes). Others are warned of. */
static int apply_controls(water *w, valve_state *vs, ng_error *err) {
  const ng_epanet_network *en = w->en;
  int rc = NG_OK;
  for (size_t i = 0; i < en->n_controls && rc == NG_OK; i++) {
    const ng_epanet_control *c = &en->controls[i];
    ng_epanet_control_action a;
    if ((rc = ng_epanet_parse_control(en, c, &a, err)) != NG_OK) {
      ng_error_prefix(err, "/water");
      return rc;
    }
    bool fires = false;
    const char *why = NULL;
    char buf[96];
    switch (a.kind) {
    case NG_EPANET_CONTROL_TIMER:
      fires = a.time_s == 0;
      snprintf(buf, sizeof buf, "acts at %ld s, not at time 0", a.time_s);
      why = buf;
      break;
    case NG_EPANET_CONTROL_TIME_OF_DAY:
      fires = en->start_clock_s % 86400 == a.time_s;
      snprintf(buf, sizeof buf, "acts at clock time %ld s, the simulation starts at %ld s",
               a.time_s, en->start_clock_s);
      why = buf;
      break;
    case NG_EPANET_CONTROL_LOW_LEVEL:
    case NG_EPANET_CONTROL_HIGH_LEVEL:
      if (a.node.kind == NG_EPANET_JUNCTION) {
        why = "is a pressure control, which EPANET applies within its solve: not applied";
      } else if (a.node.kind == NG_EPANET_RESERVOIR) {
        fires = true;
        rc = ng_import_warn(w->im, err, "water", c->line,
                            "control on reservoir '%s' fires at every step in EPANET (a "
                            "reservoir has no volume): applied",
                            en->reservoirs[a.node.index].id);
      } else {
        double level = en->tanks[a.node.index].init_level_m;
        fires = a.kind == NG_EPANET_CONTROL_LOW_LEVEL ? level <= a.level_m : level >= a.level_m;
      }
      break;
    }
    if (!fires) {
      if (why && rc == NG_OK)
        rc = ng_import_warn(w->im, err, "water", c->line, "control '%.120s' %s: ignored", c->text,
                            why);
      continue;
    }
    wlink *l = link_of(w, a.link_kind, a.link);
    if (a.link_kind == NG_EPANET_PIPE) {
      l->closed = a.status == NG_EPANET_CLOSED;
    } else if (a.link_kind == NG_EPANET_PUMP) {
      l->closed = a.status == NG_EPANET_CLOSED;
      l->speed = a.setting;
    } else {
      vs[a.link].status = a.status;
      if (a.has_setting)
        vs[a.link].setting = a.setting;
    }
  }
  return rc;
}

/* ---------------------------------------------------------------------------------------------
 * Dead ends and isolated junctions */

/* The links at each node (CSR: adj[adj_start[k] .. adj_start[k + 1]) of node k), for the walks
 * of drop_dead_ends. */
static int build_adjacency(water *w, ng_error *err) {
  size_t nn = w->nn, nl = w->nl, ends;
  w->adj_start = ng_calloc(nn + 1, sizeof *w->adj_start);
  w->adj = ng_size_mul(nl, 2, &ends) ? ng_calloc(ends ? ends : 1, sizeof *w->adj) : NULL;
  if (!w->adj_start || !w->adj)
    return ng_error_set(err, NG_ENOMEM, "/water", "out of memory for the water network's graph");
  for (size_t e = 0; e < nl; e++) {
    w->adj_start[w->links[e].n1 + 1]++;
    w->adj_start[w->links[e].n2 + 1]++;
  }
  for (size_t k = 0; k < nn; k++)
    w->adj_start[k + 1] += w->adj_start[k];
  size_t *fill = ng_calloc(nn ? nn : 1, sizeof *fill);
  if (!fill)
    return ng_error_set(err, NG_ENOMEM, "/water", "out of memory for the water network's graph");
  for (size_t e = 0; e < nl; e++) {
    size_t a = w->links[e].n1, b = w->links[e].n2;
    w->adj[w->adj_start[a] + fill[a]++] = e;
    w->adj[w->adj_start[b] + fill[b]++] = e;
  }
  free(fill);
  return NG_OK;
}

/* Drops, from the junctions joined by open links, every junction that no open path joins to a
 * reservoir or tank (an error when it has a demand), then every junction without demand that
 * hangs from the rest by one open link (a dead end, repeatedly): no flow reaches them, and a
 * head-loss law has no derivative at zero flow. O(nodes + links). */
static int drop_dead_ends(water *w, ng_error *err) {
  size_t nn = w->nn, nl = w->nl;
  int rc = NG_OK;
  size_t *degree = ng_calloc(nn ? nn : 1, sizeof *degree);
  size_t *stack = ng_calloc(nn ? nn : 1, sizeof *stack);
  bool *seen = ng_calloc(nn ? nn : 1, sizeof *seen);
  if (!degree || !stack || !seen) {
    rc = ng_error_set(err, NG_ENOMEM, "/water", "out of memory for the water network's graph");
    goto done;
  }
  for (size_t k = 0; k < nn; k++)
    w->nodes[k].dropped = false;
  for (size_t e = 0; e < nl; e++)
    w->links[e].dropped = false;
  w->n_order = 0;
  /* every node an open path joins to a fixed head (each pushed once) */
  size_t top = 0;
  for (size_t k = 0; k < nn; k++)
    if (w->nodes[k].fixed) {
      seen[k] = true;
      stack[top++] = k;
    }
  while (top > 0) {
    size_t k = stack[--top];
    for (size_t i = w->adj_start[k]; i < w->adj_start[k + 1]; i++) {
      const wlink *l = &w->links[w->adj[i]];
      size_t o = l->n1 == k ? l->n2 : l->n1;
      if (link_open(l) && !seen[o]) {
        seen[o] = true;
        stack[top++] = o;
      }
    }
  }
  for (size_t k = 0; k < nn; k++) {
    wnode *v = &w->nodes[k];
    if (seen[k])
      continue;
    if (v->demand != 0.0) {
      rc = ng_error_set_line(err, NG_EINVAL, "/water", v->line,
                             "junction '%s' has a demand of %g m^3/s at time 0 but no open link "
                             "joins it to a reservoir or tank",
                             v->id, v->demand);
      goto done;
    }
    v->dropped = true;
    w->via[v->index] = -1;
    w->order[w->n_order++] = k;
  }
  /* dead ends: degrees over the open links between the nodes kept so far */
  for (size_t e = 0; e < nl; e++) {
    wlink *l = &w->links[e];
    if (link_open(l) && (w->nodes[l->n1].dropped || w->nodes[l->n2].dropped))
      l->dropped = true;
    if (link_open(l)) {
      degree[l->n1]++;
      degree[l->n2]++;
    }
  }
  /* seen[k] now: k was queued as a dead end (each node at most once) */
  memset(seen, 0, nn * sizeof *seen);
  top = 0;
  for (size_t k = 0; k < nn; k++) {
    const wnode *v = &w->nodes[k];
    if (!v->fixed && !v->dropped && degree[k] <= 1 && v->demand == 0.0) {
      seen[k] = true;
      stack[top++] = k;
    }
  }
  while (top > 0) {
    size_t k = stack[--top];
    wnode *v = &w->nodes[k];
    v->dropped = true;
    w->via[v->index] = -1;
    w->order[w->n_order++] = k;
    for (size_t i = w->adj_start[k]; i < w->adj_start[k + 1]; i++) {
      wlink *l = &w->links[w->adj[i]];
      if (!link_open(l))
        continue;
      l->dropped = true;
      w->via[v->index] = (long)w->adj[i];
      size_t o = l->n1 == k ? l->n2 : l->n1;
      degree[o]--;
      if (!seen[o] && !w->nodes[o].fixed && degree[o] <= 1 && w->nodes[o].demand == 0.0) {
        seen[o] = true;
        stack[top++] = o;
      }
    }
  }
done:
  free(degree);
  free(stack);
  free(seen);
  return rc;
}

/* Heads of the dropped junctions, last dropped first: a dead end has the head of the node it
 * hangs from (across a pump, plus the pump's shutoff head at zero flow); an isolated junction,
 * which no flow reaches, its elevation (EPANET's own head there is not defined either). */
static void dropped_heads(water *w) {
  for (size_t i = w->n_order; i-- > 0;) {
    wnode *v = &w->nodes[w->order[i]];
    long e = w->via[v->index];
    if (e < 0) {
      v->head = v->elev_m;
      continue;
    }
    const wlink *l = &w->links[e];
    size_t me = (size_t)(v - w->nodes), o = l->n1 == me ? l->n2 : l->n1;
    double lift = 0.0;
    if (l->law == LAW_PUMP) {
      double s = l->speed * l->speed * l->hmax;
      lift = l->n2 == me ? s : -s;
    }
    v->head = w->nodes[o].head + lift;
  }
}

/* ---------------------------------------------------------------------------------------------
 * The component network and its solve */

static void comp_id(char *out, const char *id) {
  snprintf(out, NG_NAME_MAX, NG_WATER_PREFIX "%s", id);
}

/* Fills w->cn, cp, cu with the nodes and open links that are kept. For a solve (solve true)
 * each law is fitted at the link's current flow and junction heads are left unknown; otherwise
 * the laws of the last solve are kept and the junctions get their solved heads. */
static void build_network(water *w, bool solve) {
  w->ncn = w->ncp = w->ncu = 0;
  for (size_t k = 0; k < w->nn; k++) {
    wnode *v = &w->nodes[k];
    v->comp = -1;
    if (v->dropped)
      continue;
    ng_net_node *c = &w->cn[w->ncn];
    memset(c, 0, sizeof *c);
    v->comp = (long)w->ncn++;
    comp_id(c->id, v->id);
    snprintf(c->subsystem, sizeof c->subsystem, "water");
    c->kind = v->kind == NG_EPANET_JUNCTION ? NG_NODE_JUNCTION
              : v->kind == NG_EPANET_TANK   ? NG_NODE_STORAGE
                                            : NG_NODE_SOURCE;
    c->has_head = v->fixed || !solve;
    c->head = v->head;
    c->demand = v->demand;
    c->has_capacity = v->kind == NG_EPANET_TANK;
    c->capacity = v->capacity;
  }
  for (size_t e = 0; e < w->nl; e++) {
    wlink *l = &w->links[e];
    l->comp = -1;
    if (!link_open(l))
      continue;
    if (is_pipe_like(l)) {
      if (solve)
        fit_pipe(l);
      ng_net_pipe *c = &w->cp[w->ncp];
      memset(c, 0, sizeof *c);
      l->comp = (long)w->ncp++;
      comp_id(c->from, w->nodes[l->n1].id);
      comp_id(c->to, w->nodes[l->n2].id);
      c->coefficient = l->coef;
      c->exponent = l->expo;
    } else {
      if (solve)
        fit_pump(l);
      ng_net_pump *c = &w->cu[w->ncu];
      memset(c, 0, sizeof *c);
      l->comp = (long)w->ncu++;
      comp_id(c->id, l->id);
      comp_id(c->from, w->nodes[l->n1].id);
      comp_id(c->to, w->nodes[l->n2].id);
      c->shutoff_head = l->shutoff;
      c->coefficient = l->pcoef;
      c->exponent = l->pexpo;
    }
  }
}

/* The flow of every link at the current heads by its translated law (0 when it is not in the
 * network), the largest into *qmax; returns the largest change of a flow-dependent law's flow. */
static double update_flows(water *w, double *qmax) {
  double change = 0.0;
  *qmax = 0.0;
  for (size_t e = 0; e < w->nl; e++) {
    wlink *l = &w->links[e];
    double q = 0.0;
    if (l->comp >= 0) {
      double h1 = w->nodes[l->n1].head, h2 = w->nodes[l->n2].head;
      q = is_pipe_like(l) ? ng_water_pipe_flow(l->coef, l->expo, h1, h2, NULL, NULL)
                          : ng_pump_flow(l->shutoff, l->pcoef, l->pexpo, h1, h2, NULL, NULL);
      if (law_depends_on_flow(l) && fabs(q - l->q) > change)
        change = fabs(q - l->q);
    }
    l->q = q; /* 0 for a link closed, or dropped with a dead end */
    if (fabs(q) > *qmax)
      *qmax = fabs(q);
  }
  return change;
}

/* EPANET's cvstatus(): whether a check valve is open, from the head drop dh = h1 - h2, the flow
 * q from node 1 to node 2 and its previous state. */
static bool cv_open(bool was_open, double dh, double q) {
  if (fabs(dh) > NG_WATER_HTOL_M)
    return !(dh < -NG_WATER_HTOL_M || q < -NG_WATER_QTOL_M3S);
  return q < -NG_WATER_QTOL_M3S ? false : was_open;
}

/* EPANET's linkstatus() after a solve: check valves open only with their flow, pumps close
 * beyond their speed-scaled shutoff head, links into a full tank and out of an empty one close
 * (tanklinkstatus()). Temporarily closed links are reopened first and checked again. Returns
 * whether a status changed. */
static bool check_statuses(water *w) {
  bool changed = false;
  for (size_t e = 0; e < w->nl; e++) {
    wlink *l = &w->links[e];
    if (l->closed)
      continue;
    const wnode *v1 = &w->nodes[l->n1], *v2 = &w->nodes[l->n2];
    double dh = v1->head - v2->head;
    bool was_open = !l->temp_closed, open = true;
    const char *why = NULL;
    if (l->cv && !cv_open(was_open, dh, l->q)) {
      open = false;
      why = "a check valve against its flow";
    }
    if (l->law == LAW_PUMP && -dh > l->speed * l->speed * l->hmax + NG_WATER_HTOL_M) {
      open = false;
      why = "it cannot lift the head across it";
    }
    for (int end = 0; end < 2 && open; end++) {
      const wnode *t = end ? v2 : v1;
      if (t->kind != NG_EPANET_TANK)
        continue;
      const ng_epanet_tank *tk = &w->en->tanks[t->index];
      double h = end ? -dh : dh;         /* tank head minus the other end's */
      double q_out = end ? -l->q : l->q; /* flow out of the tank */
      bool full = tk->init_level_m >= tk->max_level_m - NG_WATER_HTOL_M;
      bool empty = tk->init_level_m <= tk->min_level_m + NG_WATER_HTOL_M;
      if (full && (l->law == LAW_PUMP ? end == 1 : !cv_open(true, h, q_out))) {
        open = false;
        why = "it would fill a full tank";
      }
      if (empty && (l->law == LAW_PUMP ? end == 0 : cv_open(false, h, q_out))) {
        open = false;
        why = "it would drain an empty tank";
      }
    }
    if (open != was_open)
      changed = true;
    l->temp_closed = !open;
    l->why = why;
  }
  return changed;
}

/* Solves the hydraulics at time 0: drop dead ends, build the network, solve its junction heads,
 * check the statuses and refit flow-dependent laws, until nothing changes. */
static int solve(water *w, const ng_import_params *p, ng_error *err) {
  ng_steady_params sp;
  ng_steady_params_init(&sp);
  /* Junction imbalances of 1e-9 (1 + max flow) m^3/s, well below EPANET's QTOL (2.8e-6): on Net3
   * the residual stalls near 2.5e-10 by rounding in short pipes of tiny head drop, so the
   * default 1e-12 is out of reach (Net3 takes 40 Newton steps from the averaged start). */
  sp.tolerance = 1e-9;
  for (int outer = 0;; outer++) {
    if (p->deadline_s > 0 && ng_clock_s() > p->deadline_s)
      return ng_error_timeout(err, "the deadline passed solving the water network at time 0");
    if (outer == MAX_OUTER)
      return ng_error_set(err, NG_ENUMERIC, "/water",
                          "the water network's link statuses (check valves, pumps, full or empty "
                          "tanks) or its flow-dependent laws did not settle in %d solves",
                          MAX_OUTER);
    int rc = drop_dead_ends(w, err);
    if (rc != NG_OK)
      return rc;
    build_network(w, true);
    ng_network net;
    memset(&net, 0, sizeof net);
    net.water_nodes = w->cn;
    net.n_water_nodes = w->ncn;
    net.water_pipes = w->cp;
    net.n_water_pipes = w->ncp;
    net.pumps = w->cu;
    net.n_pumps = w->ncu;
    ng_error local;
    ng_error_init(&local);
    if (ng_network_validate(&net, &local) != NG_OK)
      return ng_error_set(err, NG_EINVAL, "/water",
                          "the translated water network is not valid: %s (at %s)", local.message,
                          local.pointer);
    int it = 0;
    double res = 0.0;
    if (ng_network_steady_state(NG_INFRA_WATER, w->cn, w->ncn, w->cp, w->ncp, NULL, 0, w->cu,
                                w->ncu, &sp, &it, &res, &local) != NG_OK)
      return ng_error_set(err, NG_ENUMERIC, "/water",
                          "EPANET's hydraulics at time 0 could not be solved: %s", local.message);
    for (size_t k = 0; k < w->nn; k++)
      if (w->nodes[k].comp >= 0)
        w->nodes[k].head = w->cn[w->nodes[k].comp].head;
    dropped_heads(w);
    double qmax;
    double change = update_flows(w, &qmax);
    bool changed = check_statuses(w);
    if (!changed && change <= SETTLED * (qmax > 0 ? qmax : 1.0))
      return NG_OK;
  }
}

/* ---------------------------------------------------------------------------------------------
 * Handing the result over to im */

static int subsystems(water *w, const ng_import_params *p, ng_error *err) {
  if (p->water.by == NG_SUBSYSTEMS_AREA || p->water.by == NG_SUBSYSTEMS_ZONE)
    return ng_error_set(err, NG_EINVAL, "/water",
                        "water subsystems by area or zone: those are MATPOWER's fields; use parts "
                        "or one");
  if (p->water.by == NG_SUBSYSTEMS_ONE || w->ncn == 0)
    return NG_OK;
  size_t n_edges = w->ncp + w->ncu, *edges = ng_calloc(2 * (n_edges ? n_edges : 1), sizeof *edges);
  size_t *part = ng_calloc(w->ncn, sizeof *part);
  int rc = NG_OK;
  if (!edges || !part) {
    rc = ng_error_set(err, NG_ENOMEM, "/water", "out of memory partitioning the water network");
    goto done;
  }
  size_t k = 0;
  for (size_t e = 0; e < w->nl; e++) {
    const wlink *l = &w->links[e];
    if (l->comp < 0)
      continue;
    edges[2 * k] = (size_t)w->nodes[l->n1].comp;
    edges[2 * k + 1] = (size_t)w->nodes[l->n2].comp;
    k++;
  }
  ng_error local;
  ng_error_init(&local);
  if (p->water.parts < 1 || (size_t)p->water.parts > w->ncn) {
    rc = ng_error_set(err, NG_EINVAL, "/water",
                      "water subsystems: %d parts of %zu nodes (1 to the number of nodes)",
                      p->water.parts, w->ncn);
    goto done;
  }
  if (ng_partition_graph(w->ncn, edges, k, NULL, (size_t)p->water.parts, NULL, part, NULL,
                         &local) != NG_OK) {
    rc = ng_error_set(err, local.code, "/water", "partitioning the water network: %s",
                      local.message);
    goto done;
  }
  for (size_t i = 0; i < w->ncn; i++)
    snprintf(w->cn[i].subsystem, sizeof w->cn[i].subsystem, "water-part-%zu", part[i] + 1);
done:
  free(edges);
  free(part);
  return rc;
}

static int hand_nodes(water *w, ng_error *err) {
  ng_import *im = w->im;
  char ptr[NG_POINTER_MAX], rule[NG_IMPORT_RULE_MAX];
  int rc = NG_OK;
  for (size_t k = 0; k < w->nn && rc == NG_OK; k++) {
    const wnode *v = &w->nodes[k];
    if (v->comp < 0)
      continue;
    size_t idx;
    ng_net_node *c = ng_import_add_water_node(im, err, &idx);
    if (!c)
      return NG_ENOMEM;
    *c = w->cn[v->comp];
    c->has_head = true;
    PTR(ptr, "/water/nodes/%zu", idx);
    rc = ng_import_source_add(im, err, ptr, "water", v->table, v->id, v->line);
    PTR(ptr, "/water/nodes/%zu/head", idx);
    if (rc == NG_OK && v->kind == NG_EPANET_RESERVOIR)
      rc = ng_import_derive(im, err, ptr, c->head,
                            "[RESERVOIRS] head %.10g m times its head pattern at time 0; m",
                            w->en->reservoirs[v->index].head_m);
    else if (rc == NG_OK && v->kind == NG_EPANET_TANK)
      rc = ng_import_derive(im, err, ptr, c->head,
                            "elevation %.10g m + initial level %.10g m: EPANET holds a tank's "
                            "head at time 0; m",
                            v->elev_m, w->en->tanks[v->index].init_level_m);
    else if (rc == NG_OK)
      rc = ng_import_derive(im, err, ptr, c->head,
                            "solved: EPANET's hydraulics at time 0 with the translated laws, "
                            "tanks and reservoirs at fixed heads; m");
    if (rc == NG_OK && v->kind == NG_EPANET_TANK) {
      double area;
      tank_capacity(w->en, &w->en->tanks[v->index], &area, rule, sizeof rule, err);
      PTR(ptr, "/water/nodes/%zu/capacity", idx);
      rc = ng_import_derive(im, err, ptr, c->capacity, "%s", rule);
    }
    PTR(ptr, "/water/nodes/%zu/demand", idx);
    if (rc == NG_OK && v->kind == NG_EPANET_JUNCTION)
      rc = ng_import_derive(im, err, ptr, c->demand,
                            "sum of its demand categories x their patterns at time 0 x DEMAND "
                            "MULTIPLIER %.10g; m^3/s",
                            w->en->demand_multiplier);
  }
  return rc;
}

/* The rule of a pipe's coefficient, in at most NG_IMPORT_RULE_MAX characters. */
static void pipe_rule(const water *w, const wlink *l, char *rule, size_t size) {
  const ng_epanet_network *en = w->en;
  double d_m = l->d_ft * NG_EPANET_M_PER_FT;
  if (l->kind == NG_EPANET_VALVE) {
    if (l->law == LAW_LINEAR)
      snprintf(rule, size,
               "open valve without minor loss: EPANET's linear loss 1e-6 ft per cfs, C = %.6g; "
               "(m^3/s)/m",
               l->coef);
    else
      snprintf(rule, size,
               "valve as its minor loss K = %.10g: h = 0.02517 K Q^2 / d^4 (ft, cfs), d = %.10g m; "
               "C = 1 / sqrt(h(1)); (m^3/s)/m^0.5",
               l->k_file, d_m);
    return;
  }
  const ng_epanet_pipe *p = &en->pipes[l->index];
  switch (l->law) {
  case LAW_HW:
    if (l->km_us > 0)
      snprintf(rule, size,
               "H-W (L %.8g m, d %.8g m, C_HW %.8g) + minor loss %.8g, through EPANET's loss at "
               "the operating flow Q0 = %.8g: C = Q0 / h(Q0)^0.54; (m^3/s)/m^0.54",
               p->length_m, d_m, p->roughness, l->k_file, fabs(l->q));
    else
      snprintf(rule, size,
               "Hazen-Williams C = r^(-1/1.852), r = 10.67 L C_HW^-1.852 d^-4.871 (EPANET's 4.727 "
               "in ft, cfs), L %.8g m, d %.8g m, C_HW %.8g; (m^3/s)/m^0.54",
               p->length_m, d_m, p->roughness);
    break;
  case LAW_DW: {
    double q = fabs(l->q) / NG_EPANET_M3_PER_FT3, wre = q / l->visc_d;
    snprintf(rule, size,
             "Darcy-Weisbach at the operating flow Q0 = %.8g (Re %.6g, f %.6g), minor loss %.6g: "
             "C = Q0 / sqrt(h(Q0)); (m^3/s)/m^0.5",
             fabs(l->q), 4.0 * wre / pi,
             wre > 500.0 * pi ? friction_factor(wre, l->rel_rough) : 64.0 / (4.0 * wre / pi),
             l->k_file);
    break;
  }
  default:
    snprintf(rule, size,
             "Chezy-Manning C = 1 / sqrt(r + m), r = (4 n / (1.49 pi d^2))^2 (d/4)^-1.333 L (ft), "
             "n %.6g, L %.8g m, d %.8g m, minor loss %.6g; (m^3/s)/m^0.5",
             p->roughness, p->length_m, d_m, l->k_file);
  }
}

static int hand_links(water *w, ng_error *err) {
  ng_import *im = w->im;
  char ptr[NG_POINTER_MAX], rule[NG_IMPORT_RULE_MAX];
  int rc = NG_OK;
  for (size_t e = 0; e < w->nl && rc == NG_OK; e++) {
    const wlink *l = &w->links[e];
    if (l->comp < 0)
      continue;
    size_t idx;
    if (is_pipe_like(l)) {
      ng_net_pipe *c = ng_import_add_water_pipe(im, err, &idx);
      if (!c)
        return NG_ENOMEM;
      *c = w->cp[l->comp];
      PTR(ptr, "/water/pipes/%zu", idx);
      rc = ng_import_source_add(im, err, ptr, "water", l->table, l->id, l->line);
      pipe_rule(w, l, rule, sizeof rule);
      PTR(ptr, "/water/pipes/%zu/coefficient", idx);
      if (rc == NG_OK)
        rc = ng_import_derive(im, err, ptr, c->coefficient, "%s", rule);
      PTR(ptr, "/water/pipes/%zu/exponent", idx);
      if (rc == NG_OK)
        rc = ng_import_derive(im, err, ptr, c->exponent, "%s",
                              l->law == LAW_HW ? "1/1.852, EPANET's Hazen-Williams exponent; 1"
                              : l->law == LAW_LINEAR
                                  ? "1: EPANET's linear loss of an open valve without minor loss; 1"
                                  : "1/2: a head loss quadratic in the flow; 1");
      continue;
    }
    ng_net_pump *c = ng_import_add_pump(im, err, &idx);
    if (!c)
      return NG_ENOMEM;
    *c = w->cu[l->comp];
    PTR(ptr, "/water/pumps/%zu", idx);
    rc = ng_import_source_add(im, err, ptr, "water", l->table, l->id, l->line);
    const ng_epanet_curve *cv = l->curve;
    const char *shutoff = "shutoff s^2 a; m", *coef = "b s^(2-c); m/(m^3/s)^c", *expo = "c; 1";
    if (l->custom) {
      snprintf(rule, sizeof rule,
               "segment %zu-%zu of curve '%s', EPANET's piecewise-linear law at the operating "
               "flow, gain h0 - |slope| q at speed s = %.6g",
               l->seg + 1, l->seg + 2, cv->id, l->speed);
      shutoff = "s^2 h0; m";
      coef = "s |slope|; m/(m^3/s)";
      expo = "1; 1";
    } else if (cv->n == 1) {
      snprintf(rule, sizeof rule,
               "EPANET's fit of one-point curve '%s' (%.8g m^3/s, %.8g m) through (0, 1.33334 h1) "
               "and (2 q1, 0) as a - b q^c, at speed s = %.6g",
               cv->id, cv->x_si[0], cv->y_si[0], l->speed);
    } else {
      snprintf(rule, sizeof rule,
               "EPANET's fit of three-point curve '%s' as a - b q^c, c = ln((a-h2)/(a-h1)) / "
               "ln(q2/q1), at speed s = %.6g",
               cv->id, l->speed);
    }
    PTR(ptr, "/water/pumps/%zu/shutoff_head", idx);
    if (rc == NG_OK)
      rc = ng_import_derive(im, err, ptr, c->shutoff_head, "%.150s: %s", rule, shutoff);
    PTR(ptr, "/water/pumps/%zu/coefficient", idx);
    if (rc == NG_OK)
      rc = ng_import_derive(im, err, ptr, c->coefficient, "%.150s: %s", rule, coef);
    PTR(ptr, "/water/pumps/%zu/exponent", idx);
    if (rc == NG_OK)
      rc = ng_import_derive(im, err, ptr, c->exponent, "%.150s: %s", rule, expo);
  }
  return rc;
}

/* Warnings of what the network leaves out. */
static int warn_left_out(water *w, ng_error *err) {
  int rc = NG_OK;
  for (size_t e = 0; e < w->nl && rc == NG_OK; e++) {
    const wlink *l = &w->links[e];
    const char *what = l->kind == NG_EPANET_PIPE   ? (l->cv ? "check-valve pipe" : "pipe")
                       : l->kind == NG_EPANET_PUMP ? "pump"
                                                   : "valve";
    if (l->closed)
      rc = ng_import_warn(w->im, err, "water", l->line, "%s '%s' is closed at time 0: left out",
                          what, l->id);
    else if (l->temp_closed)
      rc = ng_import_warn(w->im, err, "water", l->line,
                          "%s '%s' is closed by EPANET's status rules at time 0 (%s): left out",
                          what, l->id, l->why ? l->why : "");
  }
  for (size_t i = 0; i < w->n_order && rc == NG_OK; i++) {
    const wnode *v = &w->nodes[w->order[i]];
    long e = w->via[v->index];
    if (e < 0)
      rc = ng_import_warn(w->im, err, "water", v->line,
                          "junction '%s' has no demand and no open link to a reservoir or tank at "
                          "time 0: left out (its head is reported as its elevation)",
                          v->id);
    else
      rc = ng_import_warn(w->im, err, "water", v->line,
                          "junction '%s' has no demand and hangs from the network by %s '%s', "
                          "which carries no flow at time 0: left out with it (a head loss law has "
                          "no derivative at zero flow); its head is its neighbour's",
                          v->id, w->links[e].kind == NG_EPANET_PUMP ? "pump" : "link",
                          w->links[e].id);
  }
  return rc;
}

static int operating_point(water *w, ng_error *err) {
  ng_import *im = w->im;
  im->water_heads = ng_calloc(w->nn ? w->nn : 1, sizeof *im->water_heads);
  im->water_flows = ng_calloc(w->nl ? w->nl : 1, sizeof *im->water_flows);
  if (!im->water_heads || !im->water_flows)
    return ng_error_set(err, NG_ENOMEM, "/water", "out of memory for the water operating point");
  for (size_t k = 0; k < w->nn; k++) {
    snprintf(im->water_heads[k].id, sizeof im->water_heads[k].id, "%s", w->nodes[k].id);
    im->water_heads[k].value = w->nodes[k].head;
  }
  im->n_water_heads = w->nn;
  for (size_t e = 0; e < w->nl; e++) {
    snprintf(im->water_flows[e].id, sizeof im->water_flows[e].id, "%s", w->links[e].id);
    im->water_flows[e].value = w->links[e].q;
  }
  im->n_water_flows = w->nl;
  /* the translated network's own imbalance at the solved heads */
  ng_network *net = &im->net;
  size_t n = net->n_water_nodes;
  double *h = ng_calloc(n ? n : 1, sizeof *h), *f = ng_calloc(n ? n : 1, sizeof *f);
  if (!h || !f) {
    free(h);
    free(f);
    return ng_error_set(err, NG_ENOMEM, "/water", "out of memory for the water imbalances");
  }
  for (size_t k = 0; k < n; k++)
    h[k] = net->water_nodes[k].head;
  ng_network_balances(NG_INFRA_WATER, net->water_nodes, n, net->water_pipes, net->n_water_pipes,
                      NULL, 0, net->pumps, net->n_pumps, h, f);
  im->water_max_residual = 0.0;
  for (size_t k = 0; k < n; k++)
    if (net->water_nodes[k].kind == NG_NODE_JUNCTION && fabs(f[k]) > im->water_max_residual)
      im->water_max_residual = fabs(f[k]);
  free(h);
  free(f);
  return NG_OK;
}

static void water_free(water *w) {
  free(w->nodes);
  free(w->links);
  free(w->cn);
  free(w->cp);
  free(w->cu);
  free(w->order);
  free(w->via);
  free(w->adj_start);
  free(w->adj);
}

int ng_import_water(ng_import *im, const ng_epanet_network *en, const ng_import_params *p,
                    ng_error *err) {
  water w;
  memset(&w, 0, sizeof w);
  w.en = en;
  w.im = im;
  im->has_water = true;
  valve_state *vs = ng_calloc(en->n_valves ? en->n_valves : 1, sizeof *vs);
  int rc = vs ? NG_OK : ng_error_set(err, NG_ENOMEM, "/water", "out of memory for the valves");
  if (rc == NG_OK)
    rc = add_nodes(&w, err);
  if (rc == NG_OK)
    rc = add_links(&w, vs, err);
  if (rc == NG_OK)
    rc = build_adjacency(&w, err);
  if (rc == NG_OK)
    rc = apply_controls(&w, vs, err);
  for (size_t i = 0; i < en->n_valves && rc == NG_OK; i++)
    rc = valve_law(&en->valves[i], vs[i].status, vs[i].setting, link_of(&w, NG_EPANET_VALVE, i),
                   err);
  /* EPANET's first pump flows: speed x Q0 (initlinkflow()) */
  for (size_t i = 0; i < en->n_pumps && rc == NG_OK; i++) {
    wlink *l = link_of(&w, NG_EPANET_PUMP, i);
    l->q = l->speed * l->q0;
  }
  if (rc == NG_OK) {
    w.cn = ng_calloc(w.nn ? w.nn : 1, sizeof *w.cn);
    w.cp = ng_calloc(w.nl ? w.nl : 1, sizeof *w.cp);
    w.cu = ng_calloc(w.nl ? w.nl : 1, sizeof *w.cu);
    if (!w.cn || !w.cp || !w.cu)
      rc = ng_error_set(err, NG_ENOMEM, "/water", "out of memory for the water network");
  }
  if (rc == NG_OK)
    rc = solve(&w, p, err);
  if (rc == NG_OK) {
    /* the network handed over: fitted at the operating flows, junctions at their heads */
    build_network(&w, false);
    rc = subsystems(&w, p, err);
  }
  if (rc == NG_OK)
    rc = hand_nodes(&w, err);
  if (rc == NG_OK)
    rc = hand_links(&w, err);
  if (rc == NG_OK)
    rc = warn_left_out(&w, err);
  if (rc == NG_OK)
    rc = operating_point(&w, err);
  free(vs);
  water_free(&w);
  return rc;
}
