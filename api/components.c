/* components.c: strict decoding of network.components into core/network structs and assembly. */
#include "api/components.h"

#include <float.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/model_json.h"
#include "model/network.h"

/* Most entries any one component list may have (the assembled model is bounded separately). */
#define NG_COMPONENTS_MAX_LIST 100000

/* Copies string member key of obj into buf (size NG_NAME_MAX), refusing longer than max_len. */
static bool dec_name(ng_problem *p, json_t *obj, const char *ptr, const char *key, bool required,
                     size_t max_len, char *buf) {
  const char *s = NULL;
  buf[0] = '\0';
  if (!ng_dec_string(p, obj, ptr, key, required, NULL, &s))
    return false;
  if (!s)
    return true;
  char mp[NG_POINTER_MAX + 64];
  ng_ptr_key(mp, sizeof mp, ptr, key);
  size_t len = strlen(s);
  if (len == 0 || len > max_len) {
    ng_problem_add(p, 422, mp, "must be a non-empty string of at most %zu characters", max_len);
    return false;
  }
  memcpy(buf, s, len + 1);
  return true;
}

static bool dec_id(ng_problem *p, json_t *obj, const char *ptr, const char *key, char *buf) {
  return dec_name(p, obj, ptr, key, true, NG_NETWORK_ID_MAX, buf);
}

/* Fetches the array key of obj (optional unless required) and allocates *items of its length. */
static bool dec_list(ng_problem *p, json_t *obj, const char *ptr, const char *key, bool required,
                     size_t item_size, void **items, size_t *count, json_t **arr, char *aptr,
                     size_t aptr_size) {
  *items = NULL;
  *count = 0;
  ng_ptr_key(aptr, aptr_size, ptr, key);
  if (!ng_dec_array(p, obj, ptr, key, required, 0, NG_COMPONENTS_MAX_LIST, arr))
    return false;
  if (!*arr || json_array_size(*arr) == 0)
    return true;
  *items = calloc(json_array_size(*arr), item_size);
  if (!*items) {
    ng_problem_add(p, 500, aptr, "out of memory for %zu entries", json_array_size(*arr));
    return false;
  }
  *count = json_array_size(*arr);
  return true;
}

static bool dec_power(ng_problem *p, json_t *power, const char *ptr, ng_network *net) {
  static const char *const allowed[] = {"buses", "generators", "lines", "grid_ties", NULL};
  if (!ng_dec_object(p, power, ptr, allowed))
    return false;
  char ap[NG_POINTER_MAX], ip[NG_POINTER_MAX + 32], cp[NG_POINTER_MAX + 64];
  json_t *arr, *it;
  size_t i;
  bool ok = true;

  if (!dec_list(p, power, ptr, "buses", true, sizeof *net->buses, (void **)&net->buses,
                &net->n_buses, &arr, ap, sizeof ap))
    return false;
  json_array_foreach(arr, i, it) {
    static const char *const bk[] = {"id", "subsystem", NULL};
    ng_ptr_index(ip, sizeof ip, ap, i);
    ok = ng_dec_object(p, it, ip, bk) && dec_id(p, it, ip, "id", net->buses[i].id) &&
         dec_name(p, it, ip, "subsystem", true, NG_NAME_MAX - 1, net->buses[i].subsystem) && ok;
  }

  if (!dec_list(p, power, ptr, "generators", true, sizeof *net->generators,
                (void **)&net->generators, &net->n_generators, &arr, ap, sizeof ap))
    return false;
  json_array_foreach(arr, i, it) {
    static const char *const gk[] = {"id",         "bus",        "inertia", "damping", "reactance",
                                     "cost_angle", "cost_speed", "gas",     "water",   NULL};
    static const char *const gask[] = {"node", "intake", "heat_rate", NULL};
    static const char *const watk[] = {"node", "intake", "power_per_flow", NULL};
    ng_net_generator *g = &net->generators[i];
    ng_ptr_index(ip, sizeof ip, ap, i);
    if (!ng_dec_object(p, it, ip, gk)) {
      ok = false;
      continue;
    }
    ok = dec_id(p, it, ip, "id", g->id) && ok;
    ok = dec_id(p, it, ip, "bus", g->bus) && ok;
    ok = ng_dec_number(p, it, ip, "inertia", true, -DBL_MAX, DBL_MAX, 0, &g->inertia) && ok;
    ok = ng_dec_number(p, it, ip, "damping", true, -DBL_MAX, DBL_MAX, 0, &g->damping) && ok;
    ok = ng_dec_number(p, it, ip, "reactance", true, -DBL_MAX, DBL_MAX, 0, &g->reactance) && ok;
    ok = ng_dec_number(p, it, ip, "cost_angle", true, -DBL_MAX, DBL_MAX, 0, &g->cost_angle) && ok;
    ok = ng_dec_number(p, it, ip, "cost_speed", true, -DBL_MAX, DBL_MAX, 0, &g->cost_speed) && ok;
    json_t *c = json_object_get(it, "gas");
    if (c) {
      ng_ptr_key(cp, sizeof cp, ip, "gas");
      g->has_gas = true;
      ok = ng_dec_object(p, c, cp, gask) && dec_id(p, c, cp, "node", g->gas_node) &&
           ng_dec_number(p, c, cp, "intake", true, -DBL_MAX, DBL_MAX, 0, &g->gas_intake) &&
           ng_dec_number(p, c, cp, "heat_rate", true, -DBL_MAX, DBL_MAX, 0, &g->gas_heat_rate) &&
           ok;
    }
    c = json_object_get(it, "water");
    if (c) {
      ng_ptr_key(cp, sizeof cp, ip, "water");
      g->has_water = true;
      ok = ng_dec_object(p, c, cp, watk) && dec_id(p, c, cp, "node", g->water_node) &&
           ng_dec_number(p, c, cp, "intake", true, -DBL_MAX, DBL_MAX, 0, &g->water_intake) &&
           ng_dec_number(p, c, cp, "power_per_flow", true, -DBL_MAX, DBL_MAX, 0,
                         &g->water_power_per_flow) &&
           ok;
    }
  }

  if (!dec_list(p, power, ptr, "lines", false, sizeof *net->lines, (void **)&net->lines,
                &net->n_lines, &arr, ap, sizeof ap))
    return false;
  json_array_foreach(arr, i, it) {
    static const char *const lk[] = {"from", "to", "susceptance", NULL};
    ng_net_line *l = &net->lines[i];
    ng_ptr_index(ip, sizeof ip, ap, i);
    ok = ng_dec_object(p, it, ip, lk) && dec_id(p, it, ip, "from", l->from) &&
         dec_id(p, it, ip, "to", l->to) &&
         ng_dec_number(p, it, ip, "susceptance", true, -DBL_MAX, DBL_MAX, 0, &l->susceptance) && ok;
  }

  if (!dec_list(p, power, ptr, "grid_ties", false, sizeof *net->ties, (void **)&net->ties,
                &net->n_ties, &arr, ap, sizeof ap))
    return false;
  json_array_foreach(arr, i, it) {
    static const char *const tk[] = {"bus", "susceptance", NULL};
    ng_net_tie *t = &net->ties[i];
    ng_ptr_index(ip, sizeof ip, ap, i);
    ok = ng_dec_object(p, it, ip, tk) && dec_id(p, it, ip, "bus", t->bus) &&
         ng_dec_number(p, it, ip, "susceptance", true, -DBL_MAX, DBL_MAX, 0, &t->susceptance) && ok;
  }
  return ok;
}

static bool dec_nodes(ng_problem *p, json_t *obj, const char *ptr, bool gas, ng_net_node **nodes,
                      size_t *count) {
  static const char *const gas_kinds[] = {"source", "storage", "junction", NULL};
  static const char *const water_kinds[] = {"reservoir", "tank", "junction", NULL};
  static const char *const nk[] = {"id", "kind", "head", "capacity", "subsystem", "demand", NULL};
  char ap[NG_POINTER_MAX], ip[NG_POINTER_MAX + 32];
  json_t *arr, *it;
  size_t i;
  bool ok = true;
  if (!dec_list(p, obj, ptr, "nodes", true, sizeof **nodes, (void **)nodes, count, &arr, ap,
                sizeof ap))
    return false;
  json_array_foreach(arr, i, it) {
    ng_net_node *v = &(*nodes)[i];
    int kind = 0;
    ng_ptr_index(ip, sizeof ip, ap, i);
    if (!ng_dec_object(p, it, ip, nk)) {
      ok = false;
      continue;
    }
    ok = dec_id(p, it, ip, "id", v->id) && ok;
    ok = dec_name(p, it, ip, "subsystem", true, NG_NAME_MAX - 1, v->subsystem) && ok;
    ok = ng_dec_enum(p, it, ip, "kind", true, gas ? gas_kinds : water_kinds, 0, &kind) && ok;
    v->kind = (ng_node_kind)kind;
    v->has_head = json_object_get(it, "head") != NULL;
    ok = ng_dec_number(p, it, ip, "head", false, -DBL_MAX, DBL_MAX, 0, &v->head) && ok;
    v->has_capacity = json_object_get(it, "capacity") != NULL;
    ok = ng_dec_number(p, it, ip, "capacity", false, -DBL_MAX, DBL_MAX, 0, &v->capacity) && ok;
    ok = ng_dec_number(p, it, ip, "demand", false, -DBL_MAX, DBL_MAX, 0, &v->demand) && ok;
  }
  return ok;
}

static bool dec_pipes(ng_problem *p, json_t *obj, const char *ptr, bool gas, ng_net_pipe **pipes,
                      size_t *count) {
  static const char *const gk[] = {"from", "to", "coefficient", NULL};
  static const char *const wk[] = {"from", "to", "coefficient", "exponent", NULL};
  char ap[NG_POINTER_MAX], ip[NG_POINTER_MAX + 32];
  json_t *arr, *it;
  size_t i;
  bool ok = true;
  if (!dec_list(p, obj, ptr, "pipes", false, sizeof **pipes, (void **)pipes, count, &arr, ap,
                sizeof ap))
    return false;
  json_array_foreach(arr, i, it) {
    ng_net_pipe *e = &(*pipes)[i];
    ng_ptr_index(ip, sizeof ip, ap, i);
    ok = ng_dec_object(p, it, ip, gas ? gk : wk) && dec_id(p, it, ip, "from", e->from) &&
         dec_id(p, it, ip, "to", e->to) &&
         ng_dec_number(p, it, ip, "coefficient", true, -DBL_MAX, DBL_MAX, 0, &e->coefficient) && ok;
    if (!gas)
      ok = ng_dec_number(p, it, ip, "exponent", false, -DBL_MAX, DBL_MAX, NG_WATER_EXPONENT_DEFAULT,
                         &e->exponent) &&
           ok;
  }
  return ok;
}

static bool dec_gas(ng_problem *p, json_t *gas, const char *ptr, ng_network *net) {
  static const char *const allowed[] = {"nodes", "pipes", "compressors", NULL};
  if (!ng_dec_object(p, gas, ptr, allowed))
    return false;
  if (!dec_nodes(p, gas, ptr, true, &net->gas_nodes, &net->n_gas_nodes) ||
      !dec_pipes(p, gas, ptr, true, &net->gas_pipes, &net->n_gas_pipes))
    return false;
  char ap[NG_POINTER_MAX], ip[NG_POINTER_MAX + 32];
  json_t *arr, *it;
  size_t i;
  bool ok = true;
  if (!dec_list(p, gas, ptr, "compressors", false, sizeof *net->compressors,
                (void **)&net->compressors, &net->n_compressors, &arr, ap, sizeof ap))
    return false;
  json_array_foreach(arr, i, it) {
    static const char *const ck[] = {"from",  "to",  "power",          "k1", "k2",
                                     "alpha", "bus", "power_per_flow", NULL};
    ng_net_compressor *c = &net->compressors[i];
    ng_ptr_index(ip, sizeof ip, ap, i);
    if (!ng_dec_object(p, it, ip, ck)) {
      ok = false;
      continue;
    }
    ok = dec_id(p, it, ip, "from", c->from) && ok;
    ok = dec_id(p, it, ip, "to", c->to) && ok;
    /* optional: a gas-driven compressor is no electric load */
    ok = dec_name(p, it, ip, "bus", false, NG_NETWORK_ID_MAX, c->bus) && ok;
    ok = ng_dec_number(p, it, ip, "power", true, -DBL_MAX, DBL_MAX, 0, &c->power) && ok;
    ok = ng_dec_number(p, it, ip, "k1", true, -DBL_MAX, DBL_MAX, 0, &c->k1) && ok;
    ok = ng_dec_number(p, it, ip, "k2", true, -DBL_MAX, DBL_MAX, 0, &c->k2) && ok;
    ok = ng_dec_number(p, it, ip, "alpha", true, -DBL_MAX, DBL_MAX, 0, &c->alpha) && ok;
    c->has_power_per_flow = json_object_get(it, "power_per_flow") != NULL;
    ok = ng_dec_number(p, it, ip, "power_per_flow", false, -DBL_MAX, DBL_MAX, 0,
                       &c->power_per_flow) &&
         ok;
  }
  return ok;
}

/* water.pumps[]: id, from, to, the gain law, and an optional bus with its power_per_flow. */
static bool dec_pumps(ng_problem *p, json_t *water, const char *ptr, ng_network *net) {
  static const char *const uk[] = {
      "id", "from", "to", "shutoff_head", "coefficient", "exponent", "bus", "power_per_flow", NULL};
  char ap[NG_POINTER_MAX], ip[NG_POINTER_MAX + 32];
  json_t *arr, *it;
  size_t i;
  bool ok = true;
  if (!dec_list(p, water, ptr, "pumps", false, sizeof *net->pumps, (void **)&net->pumps,
                &net->n_pumps, &arr, ap, sizeof ap))
    return false;
  json_array_foreach(arr, i, it) {
    ng_net_pump *u = &net->pumps[i];
    ng_ptr_index(ip, sizeof ip, ap, i);
    if (!ng_dec_object(p, it, ip, uk)) {
      ok = false;
      continue;
    }
    ok = dec_id(p, it, ip, "id", u->id) && ok;
    ok = dec_id(p, it, ip, "from", u->from) && ok;
    ok = dec_id(p, it, ip, "to", u->to) && ok;
    ok = ng_dec_number(p, it, ip, "shutoff_head", true, -DBL_MAX, DBL_MAX, 0, &u->shutoff_head) &&
         ok;
    ok = ng_dec_number(p, it, ip, "coefficient", true, -DBL_MAX, DBL_MAX, 0, &u->coefficient) && ok;
    ok = ng_dec_number(p, it, ip, "exponent", true, -DBL_MAX, DBL_MAX, 0, &u->exponent) && ok;
    u->has_bus = json_object_get(it, "bus") != NULL;
    if (u->has_bus)
      ok = dec_id(p, it, ip, "bus", u->bus) && ok;
    ok = ng_dec_number(p, it, ip, "power_per_flow", false, -DBL_MAX, DBL_MAX, 0,
                       &u->power_per_flow) &&
         ok;
  }
  return ok;
}

static bool dec_water(ng_problem *p, json_t *water, const char *ptr, ng_network *net) {
  static const char *const allowed[] = {"nodes", "pipes", "treatment_plants", "pumps", NULL};
  if (!ng_dec_object(p, water, ptr, allowed))
    return false;
  if (!dec_nodes(p, water, ptr, false, &net->water_nodes, &net->n_water_nodes) ||
      !dec_pipes(p, water, ptr, false, &net->water_pipes, &net->n_water_pipes))
    return false;
  char ap[NG_POINTER_MAX], ip[NG_POINTER_MAX + 32];
  json_t *arr, *it;
  size_t i;
  bool ok = true;
  if (!dec_list(p, water, ptr, "treatment_plants", false, sizeof *net->plants,
                (void **)&net->plants, &net->n_plants, &arr, ap, sizeof ap))
    return false;
  json_array_foreach(arr, i, it) {
    static const char *const tk[] = {"id", "node", "intake", "bus", "power_per_flow", NULL};
    ng_net_plant *t = &net->plants[i];
    ng_ptr_index(ip, sizeof ip, ap, i);
    ok = ng_dec_object(p, it, ip, tk) && dec_id(p, it, ip, "id", t->id) &&
         dec_id(p, it, ip, "node", t->node) && dec_id(p, it, ip, "bus", t->bus) &&
         ng_dec_number(p, it, ip, "intake", true, -DBL_MAX, DBL_MAX, 0, &t->intake) &&
         ng_dec_number(p, it, ip, "power_per_flow", true, -DBL_MAX, DBL_MAX, 0,
                       &t->power_per_flow) &&
         ok;
  }
  return dec_pumps(p, water, ptr, net) && ok;
}

void ng_api_network_free(ng_network *net) {
  ng_network_free(net);
}

static const char *kind_name(ng_infra infra, ng_node_kind kind) {
  if (kind == NG_NODE_JUNCTION)
    return "junction";
  if (infra == NG_INFRA_GAS)
    return kind == NG_NODE_SOURCE ? "source" : "storage";
  return kind == NG_NODE_SOURCE ? "reservoir" : "tank";
}

/* The diagnostics object: per-node imbalances and heads, and the steady-state solve. */
static json_t *encode_diag(const ng_network_diag *diag) {
  json_t *list = json_array();
  for (size_t i = 0; list && i < diag->n_imbalances; i++) {
    const ng_net_imbalance *im = &diag->imbalances[i];
    json_t *e = json_pack("{s:s, s:s, s:s, s:f, s:b, s:f}", "node", im->node, "infrastructure",
                          ng_infra_name(im->infra), "kind", kind_name(im->infra, im->kind), "head",
                          im->head, "solved", im->solved, "imbalance", im->residual);
    if (!e || json_array_append_new(list, e) != 0) {
      json_decref(list);
      return NULL;
    }
  }
  if (!list)
    return NULL;
  return json_pack("{s:o, s:f, s:{s:I, s:{s:i, s:i}, s:f}}", "imbalances", list,
                   "max_junction_imbalance", diag->max_junction_imbalance, "steady_state",
                   "solved_heads", (json_int_t)diag->solved_heads, "newton_iterations", "gas",
                   diag->newton_iterations_gas, "water", diag->newton_iterations_water, "residual",
                   diag->newton_residual);
}

bool ng_api_decode_network_components(ng_problem *p, json_t *components, const char *ptr,
                                      ng_network *net) {
  static const char *const allowed[] = {"power", "gas", "water", "nominal_cost", NULL};
  memset(net, 0, sizeof *net);
  if (!ng_dec_object(p, components, ptr, allowed))
    return false;
  char sp[NG_POINTER_MAX + 32];
  bool ok = true;
  json_t *power = json_object_get(components, "power");
  ng_ptr_key(sp, sizeof sp, ptr, "power");
  if (!power) {
    ng_problem_add(p, 400, sp, "missing required member \"power\"");
    ok = false;
  } else {
    ok = dec_power(p, power, sp, net) && ok;
  }
  json_t *gas = json_object_get(components, "gas");
  if (gas) {
    ng_ptr_key(sp, sizeof sp, ptr, "gas");
    ok = dec_gas(p, gas, sp, net) && ok;
  }
  json_t *water = json_object_get(components, "water");
  if (water) {
    ng_ptr_key(sp, sizeof sp, ptr, "water");
    ok = dec_water(p, water, sp, net) && ok;
  }
  ok = ng_dec_number(p, components, ptr, "nominal_cost", false, DBL_MIN, DBL_MAX, 0,
                     &net->nominal_cost) &&
       ok;
  if (!ok)
    ng_api_network_free(net);
  return ok;
}

size_t ng_api_network_states(const ng_network *net) {
  return 2 * net->n_generators + net->n_buses + net->n_gas_nodes + net->n_water_nodes;
}

bool ng_api_assemble_components(ng_problem *p, const ng_network *net, const char *ptr,
                                ng_descriptor *out, json_t **diagnostics) {
  ng_network_diag diag;
  memset(&diag, 0, sizeof diag);
  memset(out, 0, sizeof *out);
  if (diagnostics)
    *diagnostics = NULL;
  size_t states = ng_api_network_states(net);
  if (states > NG_API_MAX_STATES) {
    ng_problem_add(p, 422, ptr, "the network would have up to %zu states; at most %d are accepted",
                   states, NG_API_MAX_STATES);
    goto fail;
  }
  ng_error err;
  ng_error_init(&err);
  if (ng_network_assemble(net, out, &diag, &err) != NG_OK) {
    ng_problem_from_error(p, &err, ptr);
    goto fail;
  }
  if (diagnostics) {
    *diagnostics = encode_diag(&diag);
    if (!*diagnostics) {
      ng_problem_add(p, 500, ptr, "out of memory encoding the diagnostics");
      goto fail;
    }
  }
  ng_network_diag_free(&diag);
  return true;
fail:
  ng_network_diag_free(&diag);
  ng_descriptor_free(out);
  return false;
}

bool ng_api_decode_components(ng_problem *p, json_t *components, const char *ptr,
                              ng_descriptor *out, json_t **diagnostics, double *nominal_cost) {
  ng_network net;
  memset(out, 0, sizeof *out);
  if (diagnostics)
    *diagnostics = NULL;
  if (nominal_cost)
    *nominal_cost = 0;
  if (!ng_api_decode_network_components(p, components, ptr, &net))
    return false;
  bool ok = ng_api_assemble_components(p, &net, ptr, out, diagnostics);
  if (ok && nominal_cost)
    *nominal_cost = net.nominal_cost;
  ng_api_network_free(&net);
  return ok;
}

/* ---- encoding: the exact inverse of the decoder ------------------------------------------ */

/* The helpers steal what they are given: jansson releases a value it could not store. */

/* Sets obj[key] to the new value v; false when v is NULL or out of memory. */
static bool put(json_t *obj, const char *key, json_t *v) {
  return v && json_object_set_new(obj, key, v) == 0;
}

/* Sets obj[key] to the real v; false when out of memory or v is not finite. */
static bool put_real(json_t *obj, const char *key, double v) {
  return put(obj, key, json_real(v));
}

/* Appends the new value item to list; false when item is NULL or out of memory. */
static bool append(json_t *list, json_t *item) {
  return item && json_array_append_new(list, item) == 0;
}

/* A new array stored at obj[key] (borrowed from obj), or NULL. */
static json_t *put_list(json_t *obj, const char *key) {
  json_t *a = json_array();
  return put(obj, key, a) ? a : NULL;
}

static json_t *enc_generator(const ng_net_generator *g) {
  json_t *o = json_pack("{s:s, s:s, s:f, s:f, s:f, s:f, s:f}", "id", g->id, "bus", g->bus,
                        "inertia", g->inertia, "damping", g->damping, "reactance", g->reactance,
                        "cost_angle", g->cost_angle, "cost_speed", g->cost_speed);
  bool ok = o != NULL;
  if (ok && g->has_gas)
    ok = put(o, "gas",
             json_pack("{s:s, s:f, s:f}", "node", g->gas_node, "intake", g->gas_intake, "heat_rate",
                       g->gas_heat_rate));
  if (ok && g->has_water)
    ok = put(o, "water",
             json_pack("{s:s, s:f, s:f}", "node", g->water_node, "intake", g->water_intake,
                       "power_per_flow", g->water_power_per_flow));
  if (!ok) {
    json_decref(o);
    return NULL;
  }
  return o;
}

static bool enc_power(json_t *power, const ng_network *net) {
  json_t *buses = put_list(power, "buses"), *gens = put_list(power, "generators");
  bool ok = buses && gens;
  for (size_t i = 0; ok && i < net->n_buses; i++)
    ok = append(buses, json_pack("{s:s, s:s}", "id", net->buses[i].id, "subsystem",
                                 net->buses[i].subsystem));
  for (size_t i = 0; ok && i < net->n_generators; i++)
    ok = append(gens, enc_generator(&net->generators[i]));
  json_t *lines = ok && net->n_lines ? put_list(power, "lines") : NULL;
  ok = ok && (net->n_lines == 0 || lines);
  for (size_t i = 0; ok && i < net->n_lines; i++)
    ok = append(lines, json_pack("{s:s, s:s, s:f}", "from", net->lines[i].from, "to",
                                 net->lines[i].to, "susceptance", net->lines[i].susceptance));
  json_t *ties = ok && net->n_ties ? put_list(power, "grid_ties") : NULL;
  ok = ok && (net->n_ties == 0 || ties);
  for (size_t i = 0; ok && i < net->n_ties; i++)
    ok = append(ties, json_pack("{s:s, s:f}", "bus", net->ties[i].bus, "susceptance",
                                net->ties[i].susceptance));
  return ok;
}

static json_t *enc_node(ng_infra infra, const ng_net_node *v) {
  json_t *o = json_pack("{s:s, s:s, s:s, s:f}", "id", v->id, "kind", kind_name(infra, v->kind),
                        "subsystem", v->subsystem, "demand", v->demand);
  bool ok = o != NULL;
  if (ok && v->has_head)
    ok = put_real(o, "head", v->head);
  if (ok && v->has_capacity)
    ok = put_real(o, "capacity", v->capacity);
  if (!ok) {
    json_decref(o);
    return NULL;
  }
  return o;
}

/* nodes (always) and pipes (when there are some) of one network into obj. */
static bool enc_nodes_pipes(json_t *obj, ng_infra infra, const ng_net_node *nodes, size_t nn,
                            const ng_net_pipe *pipes, size_t np) {
  json_t *list = put_list(obj, "nodes");
  bool ok = list != NULL;
  for (size_t i = 0; ok && i < nn; i++)
    ok = append(list, enc_node(infra, &nodes[i]));
  list = ok && np ? put_list(obj, "pipes") : NULL;
  ok = ok && (np == 0 || list);
  for (size_t i = 0; ok && i < np; i++) {
    const ng_net_pipe *e = &pipes[i];
    ok = append(list, infra == NG_INFRA_GAS
                          ? json_pack("{s:s, s:s, s:f}", "from", e->from, "to", e->to,
                                      "coefficient", e->coefficient)
                          : json_pack("{s:s, s:s, s:f, s:f}", "from", e->from, "to", e->to,
                                      "coefficient", e->coefficient, "exponent", e->exponent));
  }
  return ok;
}

static bool enc_gas(json_t *gas, const ng_network *net) {
  bool ok = enc_nodes_pipes(gas, NG_INFRA_GAS, net->gas_nodes, net->n_gas_nodes, net->gas_pipes,
                            net->n_gas_pipes);
  json_t *list = ok && net->n_compressors ? put_list(gas, "compressors") : NULL;
  ok = ok && (net->n_compressors == 0 || list);
  for (size_t i = 0; ok && i < net->n_compressors; i++) {
    const ng_net_compressor *c = &net->compressors[i];
    json_t *o = json_pack("{s:s, s:s, s:f, s:f, s:f, s:f}", "from", c->from, "to", c->to, "power",
                          c->power, "k1", c->k1, "k2", c->k2, "alpha", c->alpha);
    /* a gas-driven compressor (empty bus) has no bus member, as the decoder reads it */
    ok = append(list, o) && (!c->bus[0] || put(o, "bus", json_string(c->bus))) &&
         (!c->has_power_per_flow || put_real(o, "power_per_flow", c->power_per_flow));
  }
  return ok;
}

static bool enc_water(json_t *water, const ng_network *net) {
  bool ok = enc_nodes_pipes(water, NG_INFRA_WATER, net->water_nodes, net->n_water_nodes,
                            net->water_pipes, net->n_water_pipes);
  json_t *list = ok && net->n_plants ? put_list(water, "treatment_plants") : NULL;
  ok = ok && (net->n_plants == 0 || list);
  for (size_t i = 0; ok && i < net->n_plants; i++) {
    const ng_net_plant *t = &net->plants[i];
    ok = append(list, json_pack("{s:s, s:s, s:f, s:s, s:f}", "id", t->id, "node", t->node, "intake",
                                t->intake, "bus", t->bus, "power_per_flow", t->power_per_flow));
  }
  list = ok && net->n_pumps ? put_list(water, "pumps") : NULL;
  ok = ok && (net->n_pumps == 0 || list);
  for (size_t i = 0; ok && i < net->n_pumps; i++) {
    const ng_net_pump *u = &net->pumps[i];
    json_t *o = json_pack("{s:s, s:s, s:s, s:f, s:f, s:f}", "id", u->id, "from", u->from, "to",
                          u->to, "shutoff_head", u->shutoff_head, "coefficient", u->coefficient,
                          "exponent", u->exponent);
    ok = append(list, o);
    if (ok && u->has_bus)
      ok = put(o, "bus", json_string(u->bus));
    if (ok && (u->has_bus || u->power_per_flow != 0))
      ok = put_real(o, "power_per_flow", u->power_per_flow);
  }
  return ok;
}

json_t *ng_api_encode_components(const ng_network *net) {
  json_t *o = json_object(), *part;
  bool ok = o && (part = json_object()) != NULL && put(o, "power", part) && enc_power(part, net);
  if (ok && (net->n_gas_nodes || net->n_gas_pipes || net->n_compressors))
    ok = (part = json_object()) != NULL && put(o, "gas", part) && enc_gas(part, net);
  if (ok && (net->n_water_nodes || net->n_water_pipes || net->n_plants || net->n_pumps))
    ok = (part = json_object()) != NULL && put(o, "water", part) && enc_water(part, net);
  if (ok && net->nominal_cost != 0)
    ok = put_real(o, "nominal_cost", net->nominal_cost);
  if (!ok) {
    json_decref(o);
    return NULL;
  }
  return o;
}
