/* assemble.c: component networks linearised at their operating point and assembled into a
 * descriptor model E x' = A x (docs/design.md §3), with the diagnostics of the operating point. */
#include "model/network.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/alloc.h"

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
 * node -> state index (-1 for fixed heads). Compressor loads go to the theta rows of their bus
 * (none for a gas-driven compressor, whose bus is empty).
 * Refuses a zero drop (pointer of the component). */
static int add_flows(const ng_network *net, ng_infra infra, const ng_net_node *nodes,
                     const long *sidx, size_t theta0, ng_triplets *tr, ng_error *err) {
  const char *base = infra == NG_INFRA_GAS ? "/gas" : "/water";
  size_t nn = infra == NG_INFRA_GAS ? net->n_gas_nodes : net->n_water_nodes;
  const ng_net_pipe *pipes = infra == NG_INFRA_GAS ? net->gas_pipes : net->water_pipes;
  size_t np = infra == NG_INFRA_GAS ? net->n_gas_pipes : net->n_water_pipes;
  size_t nc = infra == NG_INFRA_GAS ? net->n_compressors : 0;
  char p[NG_POINTER_MAX];
  for (size_t e = 0; e < np + nc; e++) {
    const char *fs = e < np ? pipes[e].from : net->compressors[e - np].from;
    const char *ts = e < np ? pipes[e].to : net->compressors[e - np].to;
    size_t a = (size_t)ng_network_node_index(nodes, nn, fs),
           b = (size_t)ng_network_node_index(nodes, nn, ts);
    double da, db;
    if (e < np)
      snprintf(p, sizeof p, "%s/pipes/%zu", base, e);
    else
      snprintf(p, sizeof p, "/gas/compressors/%zu", e - np);
    if (nodes[a].head == nodes[b].head)
      return ng_error_set(err, NG_EINVAL, p,
                          "zero pressure drop between \"%s\" and \"%s\" at the operating point "
                          "(head %g): the flow law has no derivative there; change a head",
                          fs, ts, nodes[a].head);
    if (e >= np) {
      const ng_net_compressor *c = &net->compressors[e - np];
      double q = ng_compressor_flow(c->power, c->k1, c->k2, c->alpha, nodes[a].head, nodes[b].head,
                                    &da, &db);
      if (!isfinite(q))
        return ng_error_set(
            err, NG_EINVAL, p, "k2 - k1 r^alpha must be positive at the operating ratio r = %g",
            fmax(nodes[a].head, nodes[b].head) / fmin(nodes[a].head, nodes[b].head));
      double r = fmax(nodes[a].head, nodes[b].head) / fmin(nodes[a].head, nodes[b].head);
      double ppf = c->has_power_per_flow ? c->power_per_flow : c->k2 - c->k1 * pow(r, c->alpha);
      if (c->bus[0] != '\0') { /* a gas-driven compressor is no electric load */
        size_t tb = theta0 + (size_t)ng_network_bus_index(net, c->bus);
        if (sidx[a] >= 0)
          ng_triplets_add(tr, tb, (size_t)sidx[a], -(ppf * da));
        if (sidx[b] >= 0)
          ng_triplets_add(tr, tb, (size_t)sidx[b], -(ppf * db));
      }
    } else if (infra == NG_INFRA_GAS) {
      ng_gas_pipe_flow(pipes[e].coefficient, nodes[a].head, nodes[b].head, &da, &db);
    } else {
      ng_water_pipe_flow(pipes[e].coefficient, pipes[e].exponent, nodes[a].head, nodes[b].head, &da,
                         &db);
    }
    if (sidx[a] >= 0) {
      size_t r = (size_t)sidx[a];
      ng_triplets_add(tr, r, r, -da);
      if (sidx[b] >= 0)
        ng_triplets_add(tr, r, (size_t)sidx[b], -db);
    }
    if (sidx[b] >= 0) {
      size_t r = (size_t)sidx[b];
      ng_triplets_add(tr, r, r, db);
      if (sidx[a] >= 0)
        ng_triplets_add(tr, r, (size_t)sidx[a], da);
    }
  }
  return NG_OK;
}

/* Adds the linearised pump flows to the balances of their water nodes (widx: node -> state, -1
 * for reservoirs) and each pump's electric load power_per_flow * dQ to the theta row of its bus.
 * Refuses a pump at or beyond its shutoff head (pointer of the pump): its flow is 0 there and
 * has no derivative. */
static int add_pump_flows(const ng_network *net, const ng_net_node *nodes, const long *widx,
                          size_t theta0, ng_triplets *tr, ng_error *err) {
  size_t nn = net->n_water_nodes;
  char p[NG_POINTER_MAX];
  for (size_t e = 0; e < net->n_pumps; e++) {
    const ng_net_pump *u = &net->pumps[e];
    size_t a = (size_t)ng_network_node_index(nodes, nn, u->from),
           b = (size_t)ng_network_node_index(nodes, nn, u->to);
    double da, db;
    ng_pump_flow(u->shutoff_head, u->coefficient, u->exponent, nodes[a].head, nodes[b].head, &da,
                 &db);
    double gain = nodes[b].head - nodes[a].head;
    if (!(gain < u->shutoff_head)) {
      snprintf(p, sizeof p, "/water/pumps/%zu", e);
      return ng_error_set(err, NG_EINVAL, p,
                          "pump \"%s\" lifts %g at the operating point, at or beyond its shutoff "
                          "head %g: it delivers no flow and its law has no derivative there",
                          u->id, gain, u->shutoff_head);
    }
    long sa = widx[a], sb = widx[b];
    if (sa >= 0) {
      ng_triplets_add(tr, (size_t)sa, (size_t)sa, -da);
      if (sb >= 0)
        ng_triplets_add(tr, (size_t)sa, (size_t)sb, -db);
    }
    if (sb >= 0) {
      ng_triplets_add(tr, (size_t)sb, (size_t)sb, db);
      if (sa >= 0)
        ng_triplets_add(tr, (size_t)sb, (size_t)sa, da);
    }
    if (u->has_bus) {
      size_t tb = theta0 + (size_t)ng_network_bus_index(net, u->bus);
      if (sa >= 0)
        ng_triplets_add(tr, tb, (size_t)sa, -(u->power_per_flow * da));
      if (sb >= 0)
        ng_triplets_add(tr, tb, (size_t)sb, -(u->power_per_flow * db));
    }
  }
  return NG_OK;
}

/* Adds one edge of susceptance b between graph nodes u and v (row, column of each) to -L phi. */
static void add_edge(ng_triplets *tr, size_t ru, size_t cu, size_t rv, size_t cv, double b) {
  ng_triplets_add(tr, ru, cu, -b);
  ng_triplets_add(tr, ru, cv, b);
  ng_triplets_add(tr, rv, cv, -b);
  ng_triplets_add(tr, rv, cu, b);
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
      ng_network_balances(infra, nodes, nn, w ? net->water_pipes : net->gas_pipes,
                          w ? net->n_water_pipes : net->n_gas_pipes, net->compressors,
                          w ? 0 : net->n_compressors, net->pumps, w ? net->n_pumps : 0, h, f);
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

/* What assembly works on besides the network: its nodes with the solved heads, and the state of
 * every node (-1 for a source or reservoir, whose head is fixed). */
typedef struct assembly {
  ng_net_node *gas, *water; /* working copies of the network's nodes */
  long *gidx, *widx;        /* state index of each gas and water node */
  size_t theta0;            /* first theta state: 2 G */
} assembly;

static void assembly_free(assembly *a) {
  free(a->gas);
  free(a->water);
  free(a->gidx);
  free(a->widx);
}

/* Copies the nodes into a and solves the heads its junctions omit (ng_network_steady_state of
 * the gas, then the water network), recording the solve in diag. */
static int solve_heads(const ng_network *net, assembly *a, ng_network_diag *diag, ng_error *err) {
  size_t ng = net->n_gas_nodes, nw = net->n_water_nodes;
  a->gas = ng_calloc(ng, sizeof *a->gas);
  a->water = ng_calloc(nw, sizeof *a->water);
  a->gidx = ng_calloc(ng, sizeof *a->gidx);
  a->widx = ng_calloc(nw, sizeof *a->widx);
  if (!a->gas || !a->water || !a->gidx || !a->widx)
    return ng_error_set(err, NG_ENOMEM, "", "out of memory assembling the network");
  if (ng)
    memcpy(a->gas, net->gas_nodes, ng * sizeof *a->gas);
  if (nw)
    memcpy(a->water, net->water_nodes, nw * sizeof *a->water);
  ng_steady_params sp;
  ng_steady_params_init(&sp);
  for (size_t k = 0; k < ng; k++)
    diag->solved_heads += !a->gas[k].has_head;
  for (size_t k = 0; k < nw; k++)
    diag->solved_heads += !a->water[k].has_head;
  double res;
  int rc = ng_network_steady_state(NG_INFRA_GAS, a->gas, ng, net->gas_pipes, net->n_gas_pipes,
                                   net->compressors, net->n_compressors, NULL, 0, &sp,
                                   &diag->newton_iterations_gas, &res, err);
  diag->newton_residual = res;
  if (rc == NG_OK)
    rc = ng_network_steady_state(NG_INFRA_WATER, a->water, nw, net->water_pipes, net->n_water_pipes,
                                 NULL, 0, net->pumps, net->n_pumps, &sp,
                                 &diag->newton_iterations_water, &res, err);
  if (res > diag->newton_residual)
    diag->newton_residual = res;
  return rc;
}

/* Numbers the states (delta, omega, theta, then the heads of gas and of water nodes that are
 * not sources) into a's node indices; returns their count. */
static size_t number_states(const ng_network *net, assembly *a) {
  size_t n = 2 * net->n_generators + net->n_buses;
  a->theta0 = 2 * net->n_generators;
  for (size_t k = 0; k < net->n_gas_nodes; k++)
    a->gidx[k] = a->gas[k].kind == NG_NODE_SOURCE ? -1 : (long)n++;
  for (size_t k = 0; k < net->n_water_nodes; k++)
    a->widx[k] = a->water[k].kind == NG_NODE_SOURCE ? -1 : (long)n++;
  return n;
}

/* Names the theta and head states and lists the subsystems in order of first appearance over
 * buses, gas nodes and water nodes (those with a state); refuses a subsystem shared by two
 * infrastructures at the component naming it. */
static int name_node_states(const ng_network *net, const assembly *a, ng_descriptor *out,
                            ng_error *err) {
  size_t ns = 0;
  char p[NG_POINTER_MAX];
  int rc = NG_OK;
  for (size_t b = 0; b < net->n_buses && rc == NG_OK; b++) {
    size_t s;
    snprintf(p, sizeof p, "/power/buses/%zu/subsystem", b);
    rc = subsystem_of(out, &ns, net->buses[b].subsystem, NG_INFRA_POWER, p, &s, err);
    if (rc == NG_OK)
      set_state(out, a->theta0 + b, "theta", net->buses[b].id, s, NG_INFRA_POWER, 0, 0);
  }
  for (int w = 0; w < 2 && rc == NG_OK; w++) {
    const ng_net_node *nodes = w ? a->water : a->gas;
    const long *idx = w ? a->widx : a->gidx;
    ng_infra infra = w ? NG_INFRA_WATER : NG_INFRA_GAS;
    for (size_t k = 0; k < (w ? net->n_water_nodes : net->n_gas_nodes) && rc == NG_OK; k++) {
      if (idx[k] < 0)
        continue;
      size_t s;
      snprintf(p, sizeof p, "%s/nodes/%zu/subsystem", w ? "/water" : "/gas", k);
      rc = subsystem_of(out, &ns, nodes[k].subsystem, infra, p, &s, err);
      if (rc == NG_OK)
        set_state(out, (size_t)idx[k], "head", nodes[k].id, s, infra,
                  nodes[k].kind == NG_NODE_STORAGE ? nodes[k].capacity : 0, 0);
    }
  }
  out->n_subsystems = ns;
  return rc;
}

/* Power: the generators' swing equations (their states take their bus's subsystem) and the
 * Laplacian of the lines and grid ties. */
static void add_power(const ng_network *net, const assembly *a, ng_descriptor *out,
                      ng_triplets *tr) {
  size_t G = net->n_generators, theta0 = a->theta0;
  for (size_t g = 0; g < G; g++) {
    const ng_net_generator *gen = &net->generators[g];
    size_t b = (size_t)ng_network_bus_index(net, gen->bus);
    size_t sub = out->states[theta0 + b].subsystem;
    set_state(out, g, "delta", gen->id, sub, NG_INFRA_POWER, 1, gen->cost_angle);
    set_state(out, G + g, "omega", gen->id, sub, NG_INFRA_POWER, gen->inertia, gen->cost_speed);
    ng_triplets_add(tr, g, G + g, 1);
    ng_triplets_add(tr, (G + g), G + g, -gen->damping);
    /* internal node: row omega_g, column delta_g; bus: row and column theta_b */
    add_edge(tr, G + g, g, theta0 + b, theta0 + b, 1 / gen->reactance);
  }
  for (size_t l = 0; l < net->n_lines; l++) {
    size_t u = theta0 + (size_t)ng_network_bus_index(net, net->lines[l].from);
    size_t v = theta0 + (size_t)ng_network_bus_index(net, net->lines[l].to);
    add_edge(tr, u, u, v, v, net->lines[l].susceptance);
  }
  for (size_t t = 0; t < net->n_ties; t++) {
    size_t b = theta0 + (size_t)ng_network_bus_index(net, net->ties[t].bus);
    ng_triplets_add(tr, b, b, -(net->ties[t].susceptance));
  }
}

/* Couplings: generators drawing fuel and cooling water at nodes (consumers there, and their
 * power gains), treatment plants drawing water (a consumer and an electric load at their bus). */
static void add_couplings(const ng_network *net, const assembly *a, ng_triplets *tr) {
  size_t G = net->n_generators, ng = net->n_gas_nodes, nw = net->n_water_nodes;
  for (size_t g = 0; g < G; g++) {
    const ng_net_generator *gen = &net->generators[g];
    if (gen->has_gas) {
      long s = a->gidx[ng_network_node_index(a->gas, ng, gen->gas_node)];
      if (s >= 0) {
        ng_triplets_add(tr, (size_t)s, (size_t)s, -(gen->gas_intake));
        ng_triplets_add(tr, (G + g), (size_t)s, gen->gas_heat_rate * gen->gas_intake);
      }
    }
    if (gen->has_water) {
      long s = a->widx[ng_network_node_index(a->water, nw, gen->water_node)];
      if (s >= 0) {
        ng_triplets_add(tr, (size_t)s, (size_t)s, -(gen->water_intake));
        ng_triplets_add(tr, (G + g), (size_t)s, gen->water_power_per_flow * gen->water_intake);
      }
    }
  }
  for (size_t t = 0; t < net->n_plants; t++) {
    const ng_net_plant *pl = &net->plants[t];
    long s = a->widx[ng_network_node_index(a->water, nw, pl->node)];
    size_t tb = a->theta0 + (size_t)ng_network_bus_index(net, pl->bus);
    if (s >= 0) {
      ng_triplets_add(tr, (size_t)s, (size_t)s, -(pl->intake));
      ng_triplets_add(tr, tb, (size_t)s, -(pl->power_per_flow * pl->intake));
    }
  }
}

int ng_network_assemble(const ng_network *net, ng_descriptor *out, ng_network_diag *diag,
                        ng_error *err) {
  ng_network_diag local;
  ng_network_diag_init(&local);
  memset(out, 0, sizeof *out);
  if (diag)
    ng_network_diag_init(diag);
  assembly a;
  memset(&a, 0, sizeof a);
  ng_triplets tr;
  ng_triplets_init(&tr);
  int rc = ng_network_validate(net, err);
  if (rc != NG_OK || (rc = solve_heads(net, &a, &local, err)) != NG_OK)
    goto fail;
  size_t n = number_states(net, &a);
  if (n == 0) {
    rc = ng_error_set(err, NG_EINVAL, "", "the network has no state (no generator, bus or node)");
    goto fail;
  }
  if ((rc = ng_descriptor_alloc(out, n, n, err)) != NG_OK ||
      (rc = name_node_states(net, &a, out, err)) != NG_OK)
    goto fail;
  add_power(net, &a, out, &tr);
  if ((rc = add_flows(net, NG_INFRA_GAS, a.gas, a.gidx, a.theta0, &tr, err)) != NG_OK ||
      (rc = add_flows(net, NG_INFRA_WATER, a.water, a.widx, a.theta0, &tr, err)) != NG_OK ||
      (rc = add_pump_flows(net, a.water, a.widx, a.theta0, &tr, err)) != NG_OK)
    goto fail;
  add_couplings(net, &a, &tr);
  if ((rc = ng_descriptor_set_A(out, &tr, err)) != NG_OK)
    goto fail;
  if ((rc = fill_imbalances(net, a.gas, a.water, &local, err)) != NG_OK)
    goto fail;
  if (diag) {
    *diag = local;
    ng_network_diag_init(&local);
  }
  goto done;
fail:
  ng_descriptor_free(out);
done:
  ng_network_diag_free(&local);
  assembly_free(&a);
  ng_triplets_free(&tr);
  return rc;
}
