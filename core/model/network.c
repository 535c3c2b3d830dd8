/* network.c: validation, steady state, linearisation and assembly of component networks. */
#include "model/network.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include "base/alloc.h"

/* ---- nonlinear laws ------------------------------------------------------------------------ */

/* Gas pipe law with its derivatives; eps2 > 0 floors |h_f^2 - h_t^2| in the derivatives (Newton
 * iterates only), eps2 = 0 gives the exact derivatives (infinite at zero drop). */
static double gas_pipe(double c, double hf, double ht, double eps2, double *df, double *dt) {
  double d2 = hf * hf - ht * ht;
  double a = fabs(d2);
  double q = (d2 >= 0 ? 1.0 : -1.0) * c * sqrt(a);
  double den = sqrt(a > eps2 ? a : eps2);
  if (den == 0) {
    *df = INFINITY;
    *dt = -INFINITY;
  } else {
    *df = c * hf / den;
    *dt = -c * ht / den;
  }
  return q;
}

static double water_pipe(double c, double e, double hf, double ht, double eps, double *df,
                         double *dt) {
  double d = hf - ht;
  double a = fabs(d);
  double q = (d >= 0 ? 1.0 : -1.0) * c * pow(a, e);
  double af = a > eps ? a : eps;
  if (af == 0) {
    *df = e < 1 ? INFINITY : (e == 1 ? c : 0.0);
  } else {
    *df = e * c * pow(af, e - 1);
  }
  *dt = -*df;
  return q;
}

/* Compressor law; returns NAN when a head is not positive or k2 - k1 r^alpha <= 0. At equal heads
 * the flow jumps (sign change): the derivatives given are those of the branch h_f >= h_t. */
static double compressor(double p, double k1, double k2, double alpha, double hf, double ht,
                         double *df, double *dt) {
  if (!(hf > 0) || !(ht > 0)) {
    *df = *dt = NAN;
    return NAN;
  }
  double s, r, dr_f, dr_t;
  if (hf >= ht) {
    s = 1;
    r = hf / ht;
    dr_f = 1 / ht;
    dr_t = -hf / (ht * ht);
  } else {
    s = -1;
    r = ht / hf;
    dr_t = 1 / hf;
    dr_f = -ht / (hf * hf);
  }
  double ra = pow(r, alpha);
  double den = k2 - k1 * ra;
  if (!(den > 0)) {
    *df = *dt = NAN;
    return NAN;
  }
  double dq_dr = s * p * k1 * alpha * ra / r / (den * den);
  *df = dq_dr * dr_f;
  *dt = dq_dr * dr_t;
  return s * p / den;
}

double ng_gas_pipe_flow(double c, double h_from, double h_to, double *d_from, double *d_to) {
  double a, b;
  double q = gas_pipe(c, h_from, h_to, 0, &a, &b);
  if (d_from)
    *d_from = a;
  if (d_to)
    *d_to = b;
  return q;
}

double ng_water_pipe_flow(double c, double e, double h_from, double h_to, double *d_from,
                          double *d_to) {
  double a, b;
  double q = water_pipe(c, e, h_from, h_to, 0, &a, &b);
  if (d_from)
    *d_from = a;
  if (d_to)
    *d_to = b;
  return q;
}

double ng_compressor_flow(double power, double k1, double k2, double alpha, double h_from,
                          double h_to, double *d_from, double *d_to) {
  double a, b;
  double q = compressor(power, k1, k2, alpha, h_from, h_to, &a, &b);
  if (d_from)
    *d_from = a;
  if (d_to)
    *d_to = b;
  return q;
}

/* ---- lookups and validation ---------------------------------------------------------------- */

static const char *infra_word(ng_infra infra) {
  return infra == NG_INFRA_GAS ? "gas" : "water";
}

static long find_bus(const ng_network *net, const char *id) {
  for (size_t i = 0; i < net->n_buses; i++)
    if (strcmp(net->buses[i].id, id) == 0)
      return (long)i;
  return -1;
}

static long find_node(const ng_net_node *nodes, size_t n, const char *id) {
  for (size_t i = 0; i < n; i++)
    if (strcmp(nodes[i].id, id) == 0)
      return (long)i;
  return -1;
}

/* An id must be non-empty and short enough for its state name. */
static int check_id(const char *id, const char *ptr, ng_error *err) {
  size_t len = strnlen(id, NG_NAME_MAX);
  if (len == 0)
    return ng_error_set(err, NG_EINVAL, ptr, "an id must not be empty");
  if (len > NG_NETWORK_ID_MAX)
    return ng_error_set(err, NG_EINVAL, ptr, "id is longer than %d characters", NG_NETWORK_ID_MAX);
  return NG_OK;
}

/* value must be finite and > 0 (strict) or >= 0 (!strict). */
static int check_pos(double v, bool strict, const char *ptr, const char *what, ng_error *err) {
  if (!isfinite(v) || (strict ? !(v > 0) : !(v >= 0)))
    return ng_error_set(err, NG_EINVAL, ptr, "%s must be %s (got %g)", what,
                        strict ? "positive" : "non-negative", v);
  return NG_OK;
}

static int check_finite(double v, const char *ptr, const char *what, ng_error *err) {
  if (!isfinite(v))
    return ng_error_set(err, NG_EINVAL, ptr, "%s must be a finite number", what);
  return NG_OK;
}

#define PTR(buf, ...) snprintf(buf, sizeof buf, __VA_ARGS__)

static int validate_power(const ng_network *net, ng_error *err) {
  char p[NG_POINTER_MAX];
  int rc = NG_OK;
  for (size_t i = 0; i < net->n_buses && rc == NG_OK; i++) {
    PTR(p, "/power/buses/%zu/id", i);
    rc = check_id(net->buses[i].id, p, err);
    PTR(p, "/power/buses/%zu/subsystem", i);
    if (rc == NG_OK && net->buses[i].subsystem[0] == '\0')
      rc = ng_error_set(err, NG_EINVAL, p, "a subsystem name must not be empty");
    for (size_t j = 0; j < i && rc == NG_OK; j++)
      if (strcmp(net->buses[j].id, net->buses[i].id) == 0) {
        PTR(p, "/power/buses/%zu/id", i);
        rc = ng_error_set(err, NG_EINVAL, p, "duplicate bus id \"%s\" (also /power/buses/%zu)",
                          net->buses[i].id, j);
      }
  }
  for (size_t i = 0; i < net->n_generators && rc == NG_OK; i++) {
    const ng_net_generator *g = &net->generators[i];
    PTR(p, "/power/generators/%zu/id", i);
    rc = check_id(g->id, p, err);
    for (size_t j = 0; j < i && rc == NG_OK; j++)
      if (strcmp(net->generators[j].id, g->id) == 0)
        rc = ng_error_set(err, NG_EINVAL, p,
                          "duplicate generator id \"%s\" (also /power/generators/%zu)", g->id, j);
    PTR(p, "/power/generators/%zu/bus", i);
    if (rc == NG_OK && find_bus(net, g->bus) < 0)
      rc = ng_error_set(err, NG_ENOTFOUND, p, "unknown bus \"%s\"", g->bus);
    PTR(p, "/power/generators/%zu/inertia", i);
    if (rc == NG_OK)
      rc = check_pos(g->inertia, true, p, "inertia", err);
    PTR(p, "/power/generators/%zu/damping", i);
    if (rc == NG_OK)
      rc = check_pos(g->damping, false, p, "damping", err);
    PTR(p, "/power/generators/%zu/reactance", i);
    if (rc == NG_OK)
      rc = check_pos(g->reactance, true, p, "reactance", err);
    PTR(p, "/power/generators/%zu/cost_angle", i);
    if (rc == NG_OK)
      rc = check_finite(g->cost_angle, p, "cost_angle", err);
    PTR(p, "/power/generators/%zu/cost_speed", i);
    if (rc == NG_OK)
      rc = check_finite(g->cost_speed, p, "cost_speed", err);
    if (g->has_gas && rc == NG_OK) {
      PTR(p, "/power/generators/%zu/gas/node", i);
      if (find_node(net->gas_nodes, net->n_gas_nodes, g->gas_node) < 0)
        rc = ng_error_set(err, NG_ENOTFOUND, p, "unknown gas node \"%s\"", g->gas_node);
      PTR(p, "/power/generators/%zu/gas/intake", i);
      if (rc == NG_OK)
        rc = check_pos(g->gas_intake, false, p, "intake", err);
      PTR(p, "/power/generators/%zu/gas/heat_rate", i);
      if (rc == NG_OK)
        rc = check_pos(g->gas_heat_rate, false, p, "heat_rate", err);
    }
    if (g->has_water && rc == NG_OK) {
      PTR(p, "/power/generators/%zu/water/node", i);
      if (find_node(net->water_nodes, net->n_water_nodes, g->water_node) < 0)
        rc = ng_error_set(err, NG_ENOTFOUND, p, "unknown water node \"%s\"", g->water_node);
      PTR(p, "/power/generators/%zu/water/intake", i);
      if (rc == NG_OK)
        rc = check_pos(g->water_intake, false, p, "intake", err);
      PTR(p, "/power/generators/%zu/water/power_per_flow", i);
      if (rc == NG_OK)
        rc = check_pos(g->water_power_per_flow, false, p, "power_per_flow", err);
    }
  }
  for (size_t i = 0; i < net->n_lines && rc == NG_OK; i++) {
    const ng_net_line *l = &net->lines[i];
    PTR(p, "/power/lines/%zu/from", i);
    if (find_bus(net, l->from) < 0)
      rc = ng_error_set(err, NG_ENOTFOUND, p, "unknown bus \"%s\"", l->from);
    PTR(p, "/power/lines/%zu/to", i);
    if (rc == NG_OK && find_bus(net, l->to) < 0)
      rc = ng_error_set(err, NG_ENOTFOUND, p, "unknown bus \"%s\"", l->to);
    if (rc == NG_OK && strcmp(l->from, l->to) == 0)
      rc = ng_error_set(err, NG_EINVAL, p, "a line must join two different buses");
    PTR(p, "/power/lines/%zu/susceptance", i);
    if (rc == NG_OK)
      rc = check_pos(l->susceptance, true, p, "susceptance", err);
  }
  for (size_t i = 0; i < net->n_ties && rc == NG_OK; i++) {
    PTR(p, "/power/grid_ties/%zu/bus", i);
    if (find_bus(net, net->ties[i].bus) < 0)
      rc = ng_error_set(err, NG_ENOTFOUND, p, "unknown bus \"%s\"", net->ties[i].bus);
    PTR(p, "/power/grid_ties/%zu/susceptance", i);
    if (rc == NG_OK)
      rc = check_pos(net->ties[i].susceptance, true, p, "susceptance", err);
  }
  return rc;
}

/* Nodes of one network (base "/gas" or "/water"); ids are checked unique across both networks
 * because both name their states head.<id>. */
static int validate_nodes(const ng_network *net, ng_infra infra, ng_error *err) {
  const char *base = infra == NG_INFRA_GAS ? "/gas" : "/water";
  const ng_net_node *nodes = infra == NG_INFRA_GAS ? net->gas_nodes : net->water_nodes;
  size_t n = infra == NG_INFRA_GAS ? net->n_gas_nodes : net->n_water_nodes;
  char p[NG_POINTER_MAX];
  int rc = NG_OK;
  for (size_t i = 0; i < n && rc == NG_OK; i++) {
    const ng_net_node *v = &nodes[i];
    PTR(p, "%s/nodes/%zu/id", base, i);
    rc = check_id(v->id, p, err);
    for (size_t j = 0; j < i && rc == NG_OK; j++)
      if (strcmp(nodes[j].id, v->id) == 0)
        rc = ng_error_set(err, NG_EINVAL, p, "duplicate node id \"%s\" (also %s/nodes/%zu)", v->id,
                          base, j);
    if (infra == NG_INFRA_WATER && rc == NG_OK) {
      long k = find_node(net->gas_nodes, net->n_gas_nodes, v->id);
      if (k >= 0)
        rc = ng_error_set(err, NG_EINVAL, p, "node id \"%s\" is also used by /gas/nodes/%ld", v->id,
                          k);
    }
    PTR(p, "%s/nodes/%zu/subsystem", base, i);
    if (rc == NG_OK && v->subsystem[0] == '\0')
      rc = ng_error_set(err, NG_EINVAL, p, "a subsystem name must not be empty");
    PTR(p, "%s/nodes/%zu/head", base, i);
    if (rc == NG_OK && !v->has_head && v->kind != NG_NODE_JUNCTION)
      rc = ng_error_set(err, NG_EINVAL, p, "only a junction may omit its head");
    if (rc == NG_OK && v->has_head) {
      if (infra == NG_INFRA_GAS)
        rc = check_pos(v->head, true, p, "a gas head", err);
      else
        rc = check_finite(v->head, p, "head", err);
    }
    PTR(p, "%s/nodes/%zu/capacity", base, i);
    if (rc == NG_OK && v->kind == NG_NODE_STORAGE) {
      if (!v->has_capacity)
        rc = ng_error_set(err, NG_EINVAL, p, "a %s node needs a capacity",
                          infra == NG_INFRA_GAS ? "storage" : "tank");
      else
        rc = check_pos(v->capacity, true, p, "capacity", err);
    } else if (rc == NG_OK && v->has_capacity) {
      rc = ng_error_set(err, NG_EINVAL, p, "only a %s node has a capacity",
                        infra == NG_INFRA_GAS ? "storage" : "tank");
    }
    PTR(p, "%s/nodes/%zu/demand", base, i);
    if (rc == NG_OK)
      rc = check_finite(v->demand, p, "demand", err);
  }
  return rc;
}

static int validate_edges(const ng_network *net, ng_infra infra, ng_error *err) {
  const char *base = infra == NG_INFRA_GAS ? "/gas" : "/water";
  const ng_net_node *nodes = infra == NG_INFRA_GAS ? net->gas_nodes : net->water_nodes;
  size_t nn = infra == NG_INFRA_GAS ? net->n_gas_nodes : net->n_water_nodes;
  const ng_net_pipe *pipes = infra == NG_INFRA_GAS ? net->gas_pipes : net->water_pipes;
  size_t np = infra == NG_INFRA_GAS ? net->n_gas_pipes : net->n_water_pipes;
  char p[NG_POINTER_MAX];
  int rc = NG_OK;
  for (size_t i = 0; i < np && rc == NG_OK; i++) {
    PTR(p, "%s/pipes/%zu/from", base, i);
    if (find_node(nodes, nn, pipes[i].from) < 0)
      rc = ng_error_set(err, NG_ENOTFOUND, p, "unknown %s node \"%s\"", infra_word(infra),
                        pipes[i].from);
    PTR(p, "%s/pipes/%zu/to", base, i);
    if (rc == NG_OK && find_node(nodes, nn, pipes[i].to) < 0)
      rc = ng_error_set(err, NG_ENOTFOUND, p, "unknown %s node \"%s\"", infra_word(infra),
                        pipes[i].to);
    if (rc == NG_OK && strcmp(pipes[i].from, pipes[i].to) == 0)
      rc = ng_error_set(err, NG_EINVAL, p, "a pipe must join two different nodes");
    PTR(p, "%s/pipes/%zu/coefficient", base, i);
    if (rc == NG_OK)
      rc = check_pos(pipes[i].coefficient, true, p, "coefficient", err);
    PTR(p, "%s/pipes/%zu/exponent", base, i);
    if (rc == NG_OK && infra == NG_INFRA_WATER)
      rc = check_pos(pipes[i].exponent, true, p, "exponent", err);
  }
  if (infra == NG_INFRA_GAS) {
    for (size_t i = 0; i < net->n_compressors && rc == NG_OK; i++) {
      const ng_net_compressor *c = &net->compressors[i];
      PTR(p, "/gas/compressors/%zu/from", i);
      if (find_node(nodes, nn, c->from) < 0)
        rc = ng_error_set(err, NG_ENOTFOUND, p, "unknown gas node \"%s\"", c->from);
      PTR(p, "/gas/compressors/%zu/to", i);
      if (rc == NG_OK && find_node(nodes, nn, c->to) < 0)
        rc = ng_error_set(err, NG_ENOTFOUND, p, "unknown gas node \"%s\"", c->to);
      if (rc == NG_OK && strcmp(c->from, c->to) == 0)
        rc = ng_error_set(err, NG_EINVAL, p, "a compressor must join two different nodes");
      PTR(p, "/gas/compressors/%zu/bus", i);
      if (rc == NG_OK && find_bus(net, c->bus) < 0)
        rc = ng_error_set(err, NG_ENOTFOUND, p, "unknown bus \"%s\"", c->bus);
      PTR(p, "/gas/compressors/%zu/power", i);
      if (rc == NG_OK)
        rc = check_pos(c->power, true, p, "power", err);
      PTR(p, "/gas/compressors/%zu/k1", i);
      if (rc == NG_OK)
        rc = check_pos(c->k1, false, p, "k1", err);
      PTR(p, "/gas/compressors/%zu/k2", i);
      if (rc == NG_OK)
        rc = check_pos(c->k2, true, p, "k2", err);
      PTR(p, "/gas/compressors/%zu/alpha", i);
      if (rc == NG_OK)
        rc = check_pos(c->alpha, true, p, "alpha", err);
      PTR(p, "/gas/compressors/%zu/power_per_flow", i);
      if (rc == NG_OK && c->has_power_per_flow)
        rc = check_pos(c->power_per_flow, false, p, "power_per_flow", err);
    }
  } else {
    for (size_t i = 0; i < net->n_plants && rc == NG_OK; i++) {
      const ng_net_plant *t = &net->plants[i];
      PTR(p, "/water/treatment_plants/%zu/id", i);
      rc = check_id(t->id, p, err);
      for (size_t j = 0; j < i && rc == NG_OK; j++)
        if (strcmp(net->plants[j].id, t->id) == 0)
          rc = ng_error_set(err, NG_EINVAL, p, "duplicate treatment plant id \"%s\"", t->id);
      PTR(p, "/water/treatment_plants/%zu/node", i);
      if (rc == NG_OK && find_node(nodes, nn, t->node) < 0)
        rc = ng_error_set(err, NG_ENOTFOUND, p, "unknown water node \"%s\"", t->node);
      PTR(p, "/water/treatment_plants/%zu/bus", i);
      if (rc == NG_OK && find_bus(net, t->bus) < 0)
        rc = ng_error_set(err, NG_ENOTFOUND, p, "unknown bus \"%s\"", t->bus);
      PTR(p, "/water/treatment_plants/%zu/intake", i);
      if (rc == NG_OK)
        rc = check_pos(t->intake, false, p, "intake", err);
      PTR(p, "/water/treatment_plants/%zu/power_per_flow", i);
      if (rc == NG_OK)
        rc = check_pos(t->power_per_flow, false, p, "power_per_flow", err);
    }
  }
  return rc;
}

/* ---- union-find for the reference checks --------------------------------------------------- */

static size_t uf_find(size_t *parent, size_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

static void uf_join(size_t *parent, size_t a, size_t b) {
  a = uf_find(parent, a);
  b = uf_find(parent, b);
  if (a != b)
    parent[a < b ? b : a] = a < b ? a : b;
}

/* Every group of buses joined by lines needs a generator or a grid tie, else its angles are
 * undetermined and A_aa is singular. */
static int check_bus_groups(const ng_network *net, ng_error *err) {
  size_t nb = net->n_buses;
  if (nb == 0)
    return NG_OK;
  size_t *parent = ng_calloc(nb, sizeof *parent);
  bool *ref = ng_calloc(nb, sizeof *ref);
  int rc = NG_OK;
  if (!parent || !ref) {
    rc = ng_error_set(err, NG_ENOMEM, "", "out of memory checking %zu buses", nb);
    goto done;
  }
  for (size_t i = 0; i < nb; i++)
    parent[i] = i;
  for (size_t i = 0; i < net->n_lines; i++)
    uf_join(parent, (size_t)find_bus(net, net->lines[i].from),
            (size_t)find_bus(net, net->lines[i].to));
  for (size_t i = 0; i < net->n_generators; i++)
    ref[uf_find(parent, (size_t)find_bus(net, net->generators[i].bus))] = true;
  for (size_t i = 0; i < net->n_ties; i++)
    ref[uf_find(parent, (size_t)find_bus(net, net->ties[i].bus))] = true;
  for (size_t i = 0; i < nb; i++)
    if (!ref[uf_find(parent, i)]) {
      char p[NG_POINTER_MAX];
      PTR(p, "/power/buses/%zu", i);
      rc = ng_error_set(err, NG_ESINGULAR, p,
                        "bus \"%s\" is in a group of buses with no generator and no grid tie: its "
                        "angle is undetermined (singular algebraic block); connect it",
                        net->buses[i].id);
      break;
    }
done:
  free(parent);
  free(ref);
  return rc;
}

/* Every group of junctions joined by pipes or compressors needs an edge to a source or storage
 * node, or a consumer with positive intake; otherwise the group's rows of A_aa have zero column
 * sums and A_aa is singular. */
static int check_junction_groups(const ng_network *net, ng_infra infra, ng_error *err) {
  const char *base = infra == NG_INFRA_GAS ? "/gas" : "/water";
  const ng_net_node *nodes = infra == NG_INFRA_GAS ? net->gas_nodes : net->water_nodes;
  size_t nn = infra == NG_INFRA_GAS ? net->n_gas_nodes : net->n_water_nodes;
  const ng_net_pipe *pipes = infra == NG_INFRA_GAS ? net->gas_pipes : net->water_pipes;
  size_t np = infra == NG_INFRA_GAS ? net->n_gas_pipes : net->n_water_pipes;
  size_t nc = infra == NG_INFRA_GAS ? net->n_compressors : 0;
  if (nn == 0)
    return NG_OK;
  size_t *parent = ng_calloc(nn, sizeof *parent);
  bool *ref = ng_calloc(nn, sizeof *ref);
  int rc = NG_OK;
  if (!parent || !ref) {
    rc = ng_error_set(err, NG_ENOMEM, "", "out of memory checking %zu nodes", nn);
    goto done;
  }
  for (size_t i = 0; i < nn; i++)
    parent[i] = i;
  /* pass 1: join junction-junction edges */
  for (size_t e = 0; e < np + nc; e++) {
    const char *f = e < np ? pipes[e].from : net->compressors[e - np].from;
    const char *t = e < np ? pipes[e].to : net->compressors[e - np].to;
    size_t a = (size_t)find_node(nodes, nn, f), b = (size_t)find_node(nodes, nn, t);
    if (nodes[a].kind == NG_NODE_JUNCTION && nodes[b].kind == NG_NODE_JUNCTION)
      uf_join(parent, a, b);
  }
  /* pass 2: references */
  for (size_t e = 0; e < np + nc; e++) {
    const char *f = e < np ? pipes[e].from : net->compressors[e - np].from;
    const char *t = e < np ? pipes[e].to : net->compressors[e - np].to;
    size_t a = (size_t)find_node(nodes, nn, f), b = (size_t)find_node(nodes, nn, t);
    if (nodes[a].kind != NG_NODE_JUNCTION || nodes[b].kind != NG_NODE_JUNCTION) {
      ref[uf_find(parent, a)] = true;
      ref[uf_find(parent, b)] = true;
    }
  }
  for (size_t i = 0; i < net->n_generators; i++) {
    const ng_net_generator *g = &net->generators[i];
    if (infra == NG_INFRA_GAS && g->has_gas && g->gas_intake > 0)
      ref[uf_find(parent, (size_t)find_node(nodes, nn, g->gas_node))] = true;
    if (infra == NG_INFRA_WATER && g->has_water && g->water_intake > 0)
      ref[uf_find(parent, (size_t)find_node(nodes, nn, g->water_node))] = true;
  }
  if (infra == NG_INFRA_WATER)
    for (size_t i = 0; i < net->n_plants; i++)
      if (net->plants[i].intake > 0)
        ref[uf_find(parent, (size_t)find_node(nodes, nn, net->plants[i].node))] = true;
  for (size_t i = 0; i < nn; i++)
    if (nodes[i].kind == NG_NODE_JUNCTION && !ref[uf_find(parent, i)]) {
      char p[NG_POINTER_MAX];
      PTR(p, "%s/nodes/%zu", base, i);
      rc = ng_error_set(err, NG_ESINGULAR, p,
                        "%s junction \"%s\" is in a group of junctions connected to no %s, no %s "
                        "and no consumer: its head is undetermined (singular algebraic block)",
                        infra_word(infra), nodes[i].id,
                        infra == NG_INFRA_GAS ? "source" : "reservoir",
                        infra == NG_INFRA_GAS ? "storage" : "tank");
      break;
    }
done:
  free(parent);
  free(ref);
  return rc;
}

/* ---- steady state -------------------------------------------------------------------------- */

void ng_steady_params_init(ng_steady_params *p) {
  p->max_iterations = 100;
  p->tolerance = 1e-12;
}

/* Balance inflow - outflow - demand of every node at heads h (length n_nodes) into f, with the
 * Jacobian columns of the unknowns (col[k] >= 0) into J (nu x nu, column-major) when J is not
 * NULL; rows only for unknowns (row index col[k]). eps regularises zero drops. Returns false when
 * a law is undefined at h (non-positive gas head, compressor beyond its ratio). *max_flow gets the
 * largest |flow|. */
static bool balances(ng_infra infra, const ng_net_node *nodes, size_t nn, const ng_net_pipe *pipes,
                     size_t np, const ng_net_compressor *comps, size_t nc, const double *h,
                     const long *col, size_t nu, double eps, double *f, double *J,
                     double *max_flow) {
  double mf = 0;
  for (size_t k = 0; k < nn; k++)
    f[k] = -nodes[k].demand;
  if (J)
    memset(J, 0, nu * nu * sizeof *J);
  for (size_t e = 0; e < np + nc; e++) {
    const char *fs = e < np ? pipes[e].from : comps[e - np].from;
    const char *ts = e < np ? pipes[e].to : comps[e - np].to;
    size_t a = (size_t)find_node(nodes, nn, fs), b = (size_t)find_node(nodes, nn, ts);
    double q, da, db;
    if (e >= np) {
      const ng_net_compressor *c = &comps[e - np];
      q = compressor(c->power, c->k1, c->k2, c->alpha, h[a], h[b], &da, &db);
      if (!isfinite(q))
        return false;
    } else if (infra == NG_INFRA_GAS) {
      if (!(h[a] > 0) || !(h[b] > 0))
        return false;
      q = gas_pipe(pipes[e].coefficient, h[a], h[b], eps * eps, &da, &db);
    } else {
      q = water_pipe(pipes[e].coefficient, pipes[e].exponent, h[a], h[b], eps, &da, &db);
    }
    if (fabs(q) > mf)
      mf = fabs(q);
    f[a] -= q;
    f[b] += q;
    if (J) {
      if (col[a] >= 0) {
        J[(size_t)col[a] * nu + (size_t)col[a]] -= da; /* column-major: J[col*nu + row] */
        if (col[b] >= 0)
          J[(size_t)col[b] * nu + (size_t)col[a]] -= db;
      }
      if (col[b] >= 0) {
        J[(size_t)col[b] * nu + (size_t)col[b]] += db;
        if (col[a] >= 0)
          J[(size_t)col[a] * nu + (size_t)col[b]] += da;
      }
    }
  }
  if (max_flow)
    *max_flow = mf;
  return true;
}

static double unknown_norm(const double *f, const long *col, size_t nn) {
  double m = 0;
  for (size_t k = 0; k < nn; k++)
    if (col[k] >= 0 && fabs(f[k]) > m)
      m = fabs(f[k]);
  return m;
}

int ng_network_steady_state(ng_infra infra, ng_net_node *nodes, size_t nn, const ng_net_pipe *pipes,
                            size_t np, const ng_net_compressor *comps, size_t nc,
                            const ng_steady_params *params, int *iterations, double *residual,
                            ng_error *err) {
  const char *net_name = infra_word(infra);
  size_t nu = 0;
  *iterations = 0;
  *residual = 0;
  for (size_t k = 0; k < nn; k++)
    if (!nodes[k].has_head)
      nu++;
  if (nu == 0)
    return NG_OK;
  size_t bytes;
  if (!ng_size_mul3(nu, nu, sizeof(double), &bytes))
    return ng_error_set(err, NG_ENOMEM, "", "the %s network is too large", net_name);
  long *col = ng_calloc(nn, sizeof *col);
  double *h = ng_calloc(nn, sizeof *h);
  double *ht = ng_calloc(nn, sizeof *ht);
  double *f = ng_calloc(nn, sizeof *f);
  double *ft = ng_calloc(nn, sizeof *ft);
  double *J = ng_calloc2(nu, nu, sizeof *J);
  double *dx = ng_calloc(nu, sizeof *dx);
  lapack_int *ipiv = ng_calloc(nu, sizeof *ipiv);
  int rc = NG_OK;
  if (!col || !h || !ht || !f || !ft || !J || !dx || !ipiv) {
    rc = ng_error_set(err, NG_ENOMEM, "", "out of memory solving the %s steady state", net_name);
    goto done;
  }
  /* Initial guess: heads averaged over neighbours (weights = coefficients), from the mean of the
   * given heads, which places unknown heads between their neighbours. */
  double mean = 0, scale = 0;
  size_t given = 0;
  for (size_t k = 0; k < nn; k++) {
    col[k] = -1;
    if (nodes[k].has_head) {
      mean += nodes[k].head;
      given++;
      if (fabs(nodes[k].head) > scale)
        scale = fabs(nodes[k].head);
    }
  }
  if (given == 0) {
    rc = ng_error_set(err, NG_EINVAL, infra == NG_INFRA_GAS ? "/gas/nodes" : "/water/nodes",
                      "the %s network has no node with a given head: its steady state is "
                      "undetermined",
                      net_name);
    goto done;
  }
  mean /= (double)given;
  size_t u = 0;
  for (size_t k = 0; k < nn; k++) {
    h[k] = nodes[k].has_head ? nodes[k].head : mean;
    if (!nodes[k].has_head)
      col[k] = (long)u++;
  }
  for (int sweep = 0; sweep < 50; sweep++)
    for (size_t k = 0; k < nn; k++) {
      if (col[k] < 0)
        continue;
      double wsum = 0, hsum = 0;
      for (size_t e = 0; e < np + nc; e++) {
        const char *fs = e < np ? pipes[e].from : comps[e - np].from;
        const char *ts = e < np ? pipes[e].to : comps[e - np].to;
        double w = e < np ? pipes[e].coefficient : 1.0;
        long a = find_node(nodes, nn, fs), b = find_node(nodes, nn, ts);
        if ((size_t)a == k) {
          wsum += w;
          hsum += w * h[b];
        } else if ((size_t)b == k) {
          wsum += w;
          hsum += w * h[a];
        }
      }
      if (wsum > 0)
        h[k] = hsum / wsum;
    }
  /* Nudge equal heads apart so that no law starts at its singular point. */
  for (size_t k = 0; k < nn; k++)
    if (col[k] >= 0)
      h[k] *= 1 - 1e-6 * (double)(col[k] + 1) / (double)(nu + 1);
  double eps = 1e-9 * (scale > 1 ? scale : 1);
  double mf = 0;
  if (!balances(infra, nodes, nn, pipes, np, comps, nc, h, col, nu, eps, f, J, &mf)) {
    rc = ng_error_set(err, NG_EINVAL, infra == NG_INFRA_GAS ? "/gas" : "/water",
                      "the %s network's steady state could not be started: a law is undefined at "
                      "the initial heads",
                      net_name);
    goto done;
  }
  double norm = unknown_norm(f, col, nn);
  int it = 0;
  while (norm > params->tolerance * (1 + mf)) {
    if (it >= params->max_iterations) {
      rc = ng_error_set(err, NG_EINVAL, infra == NG_INFRA_GAS ? "/gas" : "/water",
                        "the steady state of the %s network did not converge in %d Newton steps "
                        "(junction imbalance %.3g): give the junction heads or check demands",
                        net_name, it, norm);
      goto done;
    }
    it++;
    for (size_t k = 0; k < nn; k++)
      if (col[k] >= 0)
        dx[col[k]] = -f[k];
    lapack_int info = LAPACKE_dgesv(LAPACK_COL_MAJOR, (lapack_int)nu, 1, J, (lapack_int)nu, ipiv,
                                    dx, (lapack_int)nu);
    if (info != 0) {
      rc = ng_error_set(err, NG_EINVAL, infra == NG_INFRA_GAS ? "/gas" : "/water",
                        "the steady state of the %s network failed: singular Jacobian at Newton "
                        "step %d (a junction group without a fixed head?)",
                        net_name, it);
      goto done;
    }
    double t = 1;
    bool accepted = false;
    for (int half = 0; half < 40 && !accepted; half++, t *= 0.5) {
      for (size_t k = 0; k < nn; k++)
        ht[k] = col[k] >= 0 ? h[k] + t * dx[col[k]] : h[k];
      double mft;
      if (!balances(infra, nodes, nn, pipes, np, comps, nc, ht, col, nu, eps, ft, NULL, &mft))
        continue;
      double nt = unknown_norm(ft, col, nn);
      if (nt < norm || nt <= params->tolerance * (1 + mft))
        accepted = true;
    }
    if (!accepted) {
      rc = ng_error_set(err, NG_EINVAL, infra == NG_INFRA_GAS ? "/gas" : "/water",
                        "the steady state of the %s network failed: no Newton step reduces the "
                        "junction imbalance %.3g (step %d): the demands cannot be met; check them "
                        "or give the junction heads",
                        net_name, norm, it);
      goto done;
    }
    memcpy(h, ht, nn * sizeof *h);
    balances(infra, nodes, nn, pipes, np, comps, nc, h, col, nu, eps, f, J, &mf);
    norm = unknown_norm(f, col, nn);
  }
  for (size_t k = 0; k < nn; k++)
    if (col[k] >= 0) {
      nodes[k].head = h[k];
      nodes[k].has_head = true;
    }
  *iterations = it;
  *residual = norm;
done:
  free(col);
  free(h);
  free(ht);
  free(f);
  free(ft);
  free(J);
  free(dx);
  free(ipiv);
  return rc;
}

/* ---- assembly ------------------------------------------------------------------------------ */

void ng_network_diag_init(ng_network_diag *diag) {
  memset(diag, 0, sizeof *diag);
}

void ng_network_diag_free(ng_network_diag *diag) {
  if (!diag)
    return;
  free(diag->imbalances);
  memset(diag, 0, sizeof *diag);
}

/* Finds or appends a subsystem; refuses a name already used by another infrastructure. */
static int subsystem_of(ng_descriptor *d, size_t *count, const char *name, ng_infra infra,
                        const char *ptr, size_t *out, ng_error *err) {
  for (size_t s = 0; s < *count; s++)
    if (strcmp(d->subsystems[s].name, name) == 0) {
      if (d->subsystems[s].infra != infra)
        return ng_error_set(err, NG_EINVAL, ptr,
                            "subsystem \"%s\" is already a %s subsystem; a subsystem belongs to "
                            "one infrastructure",
                            name, ng_infra_name(d->subsystems[s].infra));
      *out = s;
      return NG_OK;
    }
  snprintf(d->subsystems[*count].name, NG_NAME_MAX, "%s", name);
  d->subsystems[*count].infra = infra;
  *out = (*count)++;
  return NG_OK;
}

static void set_state(ng_descriptor *d, size_t i, const char *prefix, const char *id, size_t sub,
                      ng_infra infra, double e, double cost) {
  /* ids are at most NG_NETWORK_ID_MAX long and prefixes at most 5: the name always fits */
  size_t lp = strlen(prefix), li = strnlen(id, NG_NETWORK_ID_MAX);
  memcpy(d->states[i].name, prefix, lp);
  d->states[i].name[lp] = '.';
  memcpy(d->states[i].name + lp + 1, id, li);
  d->states[i].name[lp + 1 + li] = '\0';
  d->states[i].subsystem = sub;
  d->states[i].infra = infra;
  d->states[i].cost_weight = cost;
  d->states[i].attackable = e != 0;
  d->E[i] = e;
}

/* Adds the linearised pipe/compressor flows and the node balances of one network to A. sidx maps
 * node -> state index (-1 for fixed heads). Compressor loads go to the theta rows of their bus.
 * Refuses a zero drop (pointer of the component). */
static int add_flows(const ng_network *net, ng_infra infra, const ng_net_node *nodes,
                     const long *sidx, size_t theta0, ng_descriptor *d, ng_error *err) {
  const char *base = infra == NG_INFRA_GAS ? "/gas" : "/water";
  size_t nn = infra == NG_INFRA_GAS ? net->n_gas_nodes : net->n_water_nodes;
  const ng_net_pipe *pipes = infra == NG_INFRA_GAS ? net->gas_pipes : net->water_pipes;
  size_t np = infra == NG_INFRA_GAS ? net->n_gas_pipes : net->n_water_pipes;
  size_t nc = infra == NG_INFRA_GAS ? net->n_compressors : 0;
  size_t n = d->n;
  char p[NG_POINTER_MAX];
  for (size_t e = 0; e < np + nc; e++) {
    const char *fs = e < np ? pipes[e].from : net->compressors[e - np].from;
    const char *ts = e < np ? pipes[e].to : net->compressors[e - np].to;
    size_t a = (size_t)find_node(nodes, nn, fs), b = (size_t)find_node(nodes, nn, ts);
    double da, db;
    if (e < np)
      PTR(p, "%s/pipes/%zu", base, e);
    else
      PTR(p, "/gas/compressors/%zu", e - np);
    if (nodes[a].head == nodes[b].head)
      return ng_error_set(err, NG_EINVAL, p,
                          "zero pressure drop between \"%s\" and \"%s\" at the operating point "
                          "(head %g): the flow law has no derivative there; change a head",
                          fs, ts, nodes[a].head);
    if (e >= np) {
      const ng_net_compressor *c = &net->compressors[e - np];
      double q =
          compressor(c->power, c->k1, c->k2, c->alpha, nodes[a].head, nodes[b].head, &da, &db);
      if (!isfinite(q))
        return ng_error_set(
            err, NG_EINVAL, p, "k2 - k1 r^alpha must be positive at the operating ratio r = %g",
            fmax(nodes[a].head, nodes[b].head) / fmin(nodes[a].head, nodes[b].head));
      double r = fmax(nodes[a].head, nodes[b].head) / fmin(nodes[a].head, nodes[b].head);
      double ppf = c->has_power_per_flow ? c->power_per_flow : c->k2 - c->k1 * pow(r, c->alpha);
      size_t tb = theta0 + (size_t)find_bus(net, c->bus);
      if (sidx[a] >= 0)
        d->A[tb * n + (size_t)sidx[a]] -= ppf * da;
      if (sidx[b] >= 0)
        d->A[tb * n + (size_t)sidx[b]] -= ppf * db;
    } else if (infra == NG_INFRA_GAS) {
      gas_pipe(pipes[e].coefficient, nodes[a].head, nodes[b].head, 0, &da, &db);
    } else {
      water_pipe(pipes[e].coefficient, pipes[e].exponent, nodes[a].head, nodes[b].head, 0, &da,
                 &db);
    }
    if (sidx[a] >= 0) {
      size_t r = (size_t)sidx[a];
      d->A[r * n + r] -= da;
      if (sidx[b] >= 0)
        d->A[r * n + (size_t)sidx[b]] -= db;
    }
    if (sidx[b] >= 0) {
      size_t r = (size_t)sidx[b];
      d->A[r * n + r] += db;
      if (sidx[a] >= 0)
        d->A[r * n + (size_t)sidx[a]] += da;
    }
  }
  return NG_OK;
}

/* Adds one edge of susceptance b between graph nodes u and v (row, column of each) to -L phi. */
static void add_edge(ng_descriptor *d, size_t ru, size_t cu, size_t rv, size_t cv, double b) {
  size_t n = d->n;
  d->A[ru * n + cu] -= b;
  d->A[ru * n + cv] += b;
  d->A[rv * n + cv] -= b;
  d->A[rv * n + cu] += b;
}

static int fill_imbalances(const ng_network *net, const ng_net_node *gas, const ng_net_node *water,
                           ng_network_diag *diag, ng_error *err) {
  size_t cnt = 0;
  for (size_t k = 0; k < net->n_gas_nodes; k++)
    cnt += gas[k].kind != NG_NODE_SOURCE;
  for (size_t k = 0; k < net->n_water_nodes; k++)
    cnt += water[k].kind != NG_NODE_SOURCE;
  size_t nmax = net->n_gas_nodes > net->n_water_nodes ? net->n_gas_nodes : net->n_water_nodes;
  double *f = ng_calloc(nmax, sizeof *f), *h = ng_calloc(nmax, sizeof *h);
  diag->imbalances = ng_calloc(cnt, sizeof *diag->imbalances);
  int rc = NG_OK;
  if (!f || !h || !diag->imbalances) {
    rc = ng_error_set(err, NG_ENOMEM, "", "out of memory for the diagnostics");
    goto done;
  }
  for (int w = 0; w < 2; w++) {
    ng_infra infra = w ? NG_INFRA_WATER : NG_INFRA_GAS;
    const ng_net_node *nodes = w ? water : gas;
    size_t nn = w ? net->n_water_nodes : net->n_gas_nodes;
    for (size_t k = 0; k < nn; k++)
      h[k] = nodes[k].head;
    if (nn > 0)
      balances(infra, nodes, nn, w ? net->water_pipes : net->gas_pipes,
               w ? net->n_water_pipes : net->n_gas_pipes, net->compressors,
               w ? 0 : net->n_compressors, h, NULL, 0, 0, f, NULL, NULL);
    for (size_t k = 0; k < nn; k++) {
      if (nodes[k].kind == NG_NODE_SOURCE)
        continue;
      ng_net_imbalance *im = &diag->imbalances[diag->n_imbalances++];
      snprintf(im->node, NG_NAME_MAX, "%s", nodes[k].id);
      im->infra = infra;
      im->kind = nodes[k].kind;
      im->head = nodes[k].head;
      im->solved = !(w ? net->water_nodes : net->gas_nodes)[k].has_head;
      im->residual = f[k];
      if (nodes[k].kind == NG_NODE_JUNCTION && fabs(f[k]) > diag->max_junction_imbalance)
        diag->max_junction_imbalance = fabs(f[k]);
    }
  }
done:
  free(f);
  free(h);
  return rc;
}

int ng_network_assemble(const ng_network *net, ng_descriptor *out, ng_network_diag *diag,
                        ng_error *err) {
  ng_network_diag local;
  ng_network_diag_init(&local);
  memset(out, 0, sizeof *out);
  if (diag)
    ng_network_diag_init(diag);
  ng_net_node *gas = NULL, *water = NULL;
  long *gidx = NULL, *widx = NULL;
  int rc = validate_power(net, err);
  if (rc == NG_OK)
    rc = validate_nodes(net, NG_INFRA_GAS, err);
  if (rc == NG_OK)
    rc = validate_nodes(net, NG_INFRA_WATER, err);
  if (rc == NG_OK)
    rc = validate_edges(net, NG_INFRA_GAS, err);
  if (rc == NG_OK)
    rc = validate_edges(net, NG_INFRA_WATER, err);
  if (rc == NG_OK)
    rc = check_bus_groups(net, err);
  if (rc == NG_OK)
    rc = check_junction_groups(net, NG_INFRA_GAS, err);
  if (rc == NG_OK)
    rc = check_junction_groups(net, NG_INFRA_WATER, err);
  if (rc != NG_OK)
    goto fail;

  /* Working copies of the nodes: the steady state fills omitted junction heads. */
  size_t ng = net->n_gas_nodes, nw = net->n_water_nodes;
  gas = ng_calloc(ng, sizeof *gas);
  water = ng_calloc(nw, sizeof *water);
  gidx = ng_calloc(ng, sizeof *gidx);
  widx = ng_calloc(nw, sizeof *widx);
  if (!gas || !water || !gidx || !widx) {
    rc = ng_error_set(err, NG_ENOMEM, "", "out of memory assembling the network");
    goto fail;
  }
  if (ng)
    memcpy(gas, net->gas_nodes, ng * sizeof *gas);
  if (nw)
    memcpy(water, net->water_nodes, nw * sizeof *water);
  ng_steady_params sp;
  ng_steady_params_init(&sp);
  for (size_t k = 0; k < ng; k++)
    local.solved_heads += !gas[k].has_head;
  for (size_t k = 0; k < nw; k++)
    local.solved_heads += !water[k].has_head;
  double res;
  rc = ng_network_steady_state(NG_INFRA_GAS, gas, ng, net->gas_pipes, net->n_gas_pipes,
                               net->compressors, net->n_compressors, &sp,
                               &local.newton_iterations_gas, &res, err);
  local.newton_residual = res;
  if (rc == NG_OK)
    rc = ng_network_steady_state(NG_INFRA_WATER, water, nw, net->water_pipes, net->n_water_pipes,
                                 NULL, 0, &sp, &local.newton_iterations_water, &res, err);
  if (res > local.newton_residual)
    local.newton_residual = res;
  if (rc != NG_OK)
    goto fail;

  /* State indices. */
  size_t G = net->n_generators, B = net->n_buses;
  size_t n = 2 * G + B;
  for (size_t k = 0; k < ng; k++)
    gidx[k] = gas[k].kind == NG_NODE_SOURCE ? -1 : (long)n++;
  for (size_t k = 0; k < nw; k++)
    widx[k] = water[k].kind == NG_NODE_SOURCE ? -1 : (long)n++;
  if (n == 0) {
    rc = ng_error_set(err, NG_EINVAL, "", "the network has no state (no generator, bus or node)");
    goto fail;
  }
  rc = ng_descriptor_alloc(out, n, n, err);
  if (rc != NG_OK)
    goto fail;
  size_t theta0 = 2 * G;

  /* Subsystems in order of first appearance over buses, gas nodes, water nodes (with a state). */
  size_t ns = 0;
  char p[NG_POINTER_MAX];
  for (size_t b = 0; b < B && rc == NG_OK; b++) {
    size_t s;
    PTR(p, "/power/buses/%zu/subsystem", b);
    rc = subsystem_of(out, &ns, net->buses[b].subsystem, NG_INFRA_POWER, p, &s, err);
    if (rc == NG_OK)
      set_state(out, theta0 + b, "theta", net->buses[b].id, s, NG_INFRA_POWER, 0, 0);
  }
  for (int w = 0; w < 2 && rc == NG_OK; w++) {
    const ng_net_node *nodes = w ? water : gas;
    const long *idx = w ? widx : gidx;
    ng_infra infra = w ? NG_INFRA_WATER : NG_INFRA_GAS;
    for (size_t k = 0; k < (w ? nw : ng) && rc == NG_OK; k++) {
      if (idx[k] < 0)
        continue;
      size_t s;
      PTR(p, "%s/nodes/%zu/subsystem", w ? "/water" : "/gas", k);
      rc = subsystem_of(out, &ns, nodes[k].subsystem, infra, p, &s, err);
      if (rc == NG_OK)
        set_state(out, (size_t)idx[k], "head", nodes[k].id, s, infra,
                  nodes[k].kind == NG_NODE_STORAGE ? nodes[k].capacity : 0, 0);
    }
  }
  if (rc != NG_OK)
    goto fail;
  out->n_subsystems = ns;

  /* Power: swing equations and the Laplacian. */
  for (size_t g = 0; g < G; g++) {
    const ng_net_generator *gen = &net->generators[g];
    size_t b = (size_t)find_bus(net, gen->bus);
    size_t sub = out->states[theta0 + b].subsystem;
    set_state(out, g, "delta", gen->id, sub, NG_INFRA_POWER, 1, gen->cost_angle);
    set_state(out, G + g, "omega", gen->id, sub, NG_INFRA_POWER, gen->inertia, gen->cost_speed);
    out->A[g * n + G + g] = 1;
    out->A[(G + g) * n + G + g] = -gen->damping;
    /* internal node: row omega_g, column delta_g; bus: row and column theta_b */
    add_edge(out, G + g, g, theta0 + b, theta0 + b, 1 / gen->reactance);
  }
  for (size_t l = 0; l < net->n_lines; l++) {
    size_t a = theta0 + (size_t)find_bus(net, net->lines[l].from);
    size_t b = theta0 + (size_t)find_bus(net, net->lines[l].to);
    add_edge(out, a, a, b, b, net->lines[l].susceptance);
  }
  for (size_t t = 0; t < net->n_ties; t++) {
    size_t b = theta0 + (size_t)find_bus(net, net->ties[t].bus);
    out->A[b * n + b] -= net->ties[t].susceptance;
  }

  /* Gas and water flows, compressor loads. */
  rc = add_flows(net, NG_INFRA_GAS, gas, gidx, theta0, out, err);
  if (rc == NG_OK)
    rc = add_flows(net, NG_INFRA_WATER, water, widx, theta0, out, err);
  if (rc != NG_OK)
    goto fail;

  /* Couplings: consumers at nodes and their power gains. */
  for (size_t g = 0; g < G; g++) {
    const ng_net_generator *gen = &net->generators[g];
    if (gen->has_gas) {
      long s = gidx[find_node(gas, ng, gen->gas_node)];
      if (s >= 0) {
        out->A[(size_t)s * n + (size_t)s] -= gen->gas_intake;
        out->A[(G + g) * n + (size_t)s] += gen->gas_heat_rate * gen->gas_intake;
      }
    }
    if (gen->has_water) {
      long s = widx[find_node(water, nw, gen->water_node)];
      if (s >= 0) {
        out->A[(size_t)s * n + (size_t)s] -= gen->water_intake;
        out->A[(G + g) * n + (size_t)s] += gen->water_power_per_flow * gen->water_intake;
      }
    }
  }
  for (size_t t = 0; t < net->n_plants; t++) {
    const ng_net_plant *pl = &net->plants[t];
    long s = widx[find_node(water, nw, pl->node)];
    size_t tb = theta0 + (size_t)find_bus(net, pl->bus);
    if (s >= 0) {
      out->A[(size_t)s * n + (size_t)s] -= pl->intake;
      out->A[tb * n + (size_t)s] -= pl->power_per_flow * pl->intake;
    }
  }

  rc = fill_imbalances(net, gas, water, &local, err);
  if (rc != NG_OK)
    goto fail;
  free(gas);
  free(water);
  free(gidx);
  free(widx);
  if (diag)
    *diag = local;
  else
    ng_network_diag_free(&local);
  return NG_OK;

fail:
  free(gas);
  free(water);
  free(gidx);
  free(widx);
  ng_network_diag_free(&local);
  ng_descriptor_free(out);
  return rc;
}
