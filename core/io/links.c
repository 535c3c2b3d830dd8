/* links.c: the interdependency links applied to the couplings of an imported component network
 * (docs/modelling.md §2.5). */
#include "io/links.h"

#include "base/alloc.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PTR(buf, ...) snprintf(buf, sizeof buf, __VA_ARGS__)

void ng_links_free(ng_links *l) {
  if (!l)
    return;
  free(l->items);
  memset(l, 0, sizeof *l);
}

static const char *table_of(ng_link_kind k) {
  switch (k) {
  case NG_LINK_DELIVERY_GEN:
    return "dep/delivery_gen";
  case NG_LINK_PUMP_LOAD:
    return "dep/pump_load";
  case NG_LINK_GEN_COOLING:
    return "nashgrid/gen_cooling";
  case NG_LINK_TREATMENT:
    return "nashgrid/treatment_plant";
  case NG_LINK_COMPRESSOR_BUS:
    return "nashgrid/compressor_bus";
  }
  return "?";
}

/* The component pointer ("/gas/nodes/4") that im->sources records for (file, table, id), or
 * NULL. */
static const char *component_of(const ng_import *im, const char *file, const char *table,
                                const char *id) {
  for (size_t i = 0; i < im->n_sources; i++) {
    const ng_import_source *s = &im->sources[i];
    if (strcmp(s->file, file) == 0 && strcmp(s->table, table) == 0 && strcmp(s->id, id) == 0)
      return s->component;
  }
  return NULL;
}

/* The index k of a component pointer "<prefix><k>" (prefix "/power/generators/"), or -1. */
static long index_in(const char *component, const char *prefix) {
  size_t n = strlen(prefix);
  if (!component || strncmp(component, prefix, n) != 0)
    return -1;
  char *end;
  long k = strtol(component + n, &end, 10);
  return *end == '\0' && k >= 0 ? k : -1;
}

/* The operating output (MW) of the generator of mpc.gen row id ("54"); 0 for no such row. */
static double pg_of(const ng_import *im, const ng_matpower_case *mp, const char *id) {
  char *end;
  long row = strtol(id, &end, 10);
  if (*end != '\0' || row < 1 || (size_t)row > mp->n_gen)
    return 0.0;
  return (size_t)row <= im->n_gen_pg ? im->gen_pg_mw[row - 1] : mp->gen[row - 1].pg;
}

static double pu_base(const ng_matpower_case *mp) {
  return mp ? mp->base_mva : 100.0;
}

static const ng_import_node_value *value_of(const ng_import_node_value *v, size_t n,
                                            const char *id) {
  for (size_t i = 0; i < n; i++)
    if (strcmp(v[i].id, id) == 0)
      return &v[i];
  return NULL;
}

/* Fills buf with the link's pointer in the request ("/links/it/dep/delivery_gen/1"), the name
 * escaped as RFC 6901 wants ("a/b" as "a~1b"), as the decoder's pointers to the same link are. */
static void link_ptr(char *buf, size_t size, const ng_link *l) {
  int head = snprintf(buf, size, "/links/it/%s/", table_of(l->kind));
  if (head < 0 || (size_t)head >= size)
    return;
  size_t len = (size_t)head;
  for (const char *c = l->key; *c && len + 2 < size; c++) {
    if (*c == '~' || *c == '/') {
      buf[len++] = '~';
      buf[len++] = *c == '~' ? '0' : '1';
    } else
      buf[len++] = *c;
  }
  buf[len] = '\0';
}

/* The generator of an mpc.gen row id ("54"), or an error at ptr/gen. */
static long generator_of(const ng_import *im, const ng_link *l, const char *id, const char *ptr,
                         const char *member, ng_error *err) {
  long g = index_in(component_of(im, "power", "gen", id), "/power/generators/");
  if (g < 0)
    ng_error_set(err, NG_ENOTFOUND, ptr,
                 "%s \"%s\" of link %s is no in-service generator of the power file (mpc.gen row)",
                 member, id, l->key);
  return g;
}

/* Elevation (m) of an EPANET junction or tank with that id, or NAN (a reservoir or unknown). */
static double water_elevation(const ng_epanet_network *en, const char *id) {
  if (!en)
    return NAN;
  for (size_t i = 0; i < en->n_junctions; i++)
    if (strcmp(en->junctions[i].id, id) == 0)
      return en->junctions[i].elevation_m;
  for (size_t i = 0; i < en->n_tanks; i++)
    if (strcmp(en->tanks[i].id, id) == 0)
      return en->tanks[i].elevation_m;
  return NAN;
}

/* The water node of an EPANET id and its linearised draw: a withdrawal w0 (m^3/s) through an
 * orifice, q = k sqrt(h - z), so dq/dh = w0 / (2 (h0 - z)) (m^2/s). */
static int water_draw(const ng_import *im, const ng_epanet_network *en, const ng_link *l,
                      const char *ptr, long *node, double *intake, ng_error *err) {
  const char *comp = component_of(im, "water", "JUNCTIONS", l->a);
  if (!comp)
    comp = component_of(im, "water", "TANKS", l->a);
  *node = index_in(comp, "/water/nodes/");
  const ng_import_node_value *h = value_of(im->water_heads, im->n_water_heads, l->a);
  double z = water_elevation(en, l->a);
  if (*node < 0 || !h || isnan(z))
    return ng_error_set(err, NG_ENOTFOUND, ptr,
                        "node \"%s\" of link %s is no junction or tank of the water file", l->a,
                        l->key);
  if (!(h->value - z > 0.0))
    return ng_error_set(err, NG_EINVAL, ptr,
                        "node \"%s\" of link %s has no pressure at the operating point (head %g "
                        "m at elevation %g m): it cannot supply a withdrawal",
                        l->a, l->key, h->value, z);
  if (!(l->withdrawal_m3s > 0.0) || !isfinite(l->withdrawal_m3s))
    return ng_error_set(err, NG_EINVAL, ptr, "withdrawal_m3s of link %s must be positive", l->key);
  *intake = l->withdrawal_m3s / (2.0 * (h->value - z));
  return NG_OK;
}

/* The error of a link whose networks are not all in the request. */
static int needs_files(ng_error *err, const char *ptr, const ng_link *l, const char *joins,
                       const char *files) {
  return ng_error_set(err, NG_EINVAL, ptr, "link %s joins %s: it needs both %s", l->key, joins,
                      files);
}

/* The heat-rate energy E(PG) = a PG^2 + b PG + c (J/s) of a delivery_gen link's generator. */
static double energy_of(const ng_import *im, const ng_matpower_case *mp, const ng_link *l) {
  double P = pg_of(im, mp, l->b);
  return l->heat_rate[0] * P * P + l->heat_rate[1] * P + l->heat_rate[2];
}

/* An active delivery_gen link by its delivery id, for summing the energies by delivery. */
typedef struct by_id {
  const char *delivery;
  size_t k;
} by_id;

static int by_delivery(const void *x, const void *y) {
  return strcmp(((const by_id *)x)->delivery, ((const by_id *)y)->delivery);
}

/* total[k] = the heat-rate energy of every active delivery_gen link fed by link k's delivery
 * (0 for other links): one sort, so a document of many links costs n log n, not n^2. */
static int delivery_totals(const ng_import *im, const ng_links *links, const ng_matpower_case *mp,
                           double *total, ng_error *err) {
  by_id *idx = ng_calloc(links->n, sizeof *idx);
  size_t m = 0;
  if (!idx)
    return ng_error_set(err, NG_ENOMEM, "/links", "out of memory for %zu links", links->n);
  for (size_t k = 0; k < links->n; k++)
    if (links->items[k].kind == NG_LINK_DELIVERY_GEN && links->items[k].active)
      idx[m++] = (by_id){links->items[k].a, k};
  qsort(idx, m, sizeof *idx, by_delivery);
  for (size_t r = 0; r < m;) {
    size_t e = r;
    double sum = 0.0;
    for (; e < m && strcmp(idx[e].delivery, idx[r].delivery) == 0; e++)
      sum += mp ? energy_of(im, mp, &links->items[idx[e].k]) : 0.0;
    for (; r < e; r++)
      total[idx[r].k] = sum;
  }
  free(idx);
  return NG_OK;
}

/* A gas delivery fuels generator gen: the delivery's withdrawal at the operating point, shared
 * among the generators it fuels in proportion to their heat-rate energy E(PG), is drawn in
 * proportion to the junction's pressure (intake = f / p0), and the mechanical power follows the
 * fuel through the curve's incremental rate (heat_rate = E(PG) / (f E'(PG)), MW per kg/s, in pu).
 */
static int apply_delivery_gen(ng_import *im, const ng_link *l, double total,
                              const ng_matpower_case *mp, const ng_matgas_case *mg, ng_error *err) {
  char ptr[NG_POINTER_MAX], at[NG_POINTER_MAX + 16];
  link_ptr(ptr, sizeof ptr, l);
  if (!mp || !mg)
    return needs_files(err, ptr, l, "a gas delivery and a generator", "the power and the gas file");
  PTR(at, "%s/gen/id", ptr);
  long g = generator_of(im, l, l->b, at, "generator", err);
  if (g < 0)
    return err->code;
  PTR(at, "%s/delivery/id", ptr);
  long node = index_in(component_of(im, "gas", "delivery", l->a), "/gas/nodes/");
  long row = -1;
  char *end;
  long did = strtol(l->a, &end, 10);
  const ng_matgas_table *t = &mg->table[NG_MATGAS_DELIVERY];
  for (size_t r = 0; *end == '\0' && r < t->rows; r++)
    if (t->id[r] == did)
      row = (long)r;
  if (node < 0 || row < 0)
    return ng_error_set(err, NG_ENOTFOUND, at, "delivery \"%s\" is not in the gas file", l->a);
  char jid[32];
  snprintf(jid, sizeof jid, "%ld", t->junction[row]);
  const ng_import_node_value *p0 = value_of(im->gas_pressures, im->n_gas_pressures, jid);
  double f = ng_matgas_number(t, (size_t)row, "withdrawal_nominal");
  if (mg->is_per_unit == 1 && mg->base_flow > 0.0)
    f *= mg->base_flow;
  /* The delivery's flow is shared by the generators it fuels, by their heat-rate energy. */
  double P = pg_of(im, mp, l->b);
  double E = energy_of(im, mp, l);
  double dE = 2.0 * l->heat_rate[0] * P + l->heat_rate[1];
  if (f == 0.0)
    return ng_import_warn(im, err, "links", 0,
                          "link %s: delivery %s withdraws nothing at the gas operating point, so "
                          "generator %s draws no fuel there and the link has no linear effect; "
                          "left out",
                          l->key, l->a, l->b);
  if (!p0 || !(p0->value > 0.0) || !(f > 0.0) || !(E > 0.0) || !(dE > 0.0) || !(total > 0.0))
    return ng_error_set(err, NG_EINVAL, ptr,
                        "link %s cannot be linearised: it needs a positive delivery withdrawal "
                        "(%g kg/s), junction pressure and heat-rate energy and slope at PG = %g MW",
                        l->key, f, P);
  double share = f * E / total;
  ng_net_generator *ng = &im->net.generators[g];
  ng->has_gas = true;
  snprintf(ng->gas_node, sizeof ng->gas_node, "%s", im->net.gas_nodes[node].id);
  ng->gas_intake = share / p0->value;
  ng->gas_heat_rate = E / (share * dE) / pu_base(mp);
  char gp[NG_POINTER_MAX];
  PTR(gp, "/power/generators/%ld/gas/intake", g);
  int rc = ng_import_derive(im, err, gp, ng->gas_intake,
                            "fuel %g kg/s (delivery %s's withdrawal %g kg/s shared by heat-rate "
                            "energy) drawn in proportion to the pressure %g Pa; kg/s per Pa",
                            share, l->a, f, p0->value);
  PTR(gp, "/power/generators/%ld/gas/heat_rate", g);
  if (rc == NG_OK)
    rc = ng_import_derive(im, err, gp, ng->gas_heat_rate,
                          "E(PG) / (fuel E'(PG)) / baseMVA with E = %g P^2 + %g P + %g J/s at PG "
                          "= %g MW; pu per kg/s",
                          l->heat_rate[0], l->heat_rate[1], l->heat_rate[2], P);
  return rc;
}

/* The in-service bus named by link l's b, or -1 with the error at <ptr>/bus/id. */
static long bus_of(const ng_import *im, const ng_link *l, const char *ptr, ng_error *err) {
  long bus = index_in(component_of(im, "power", "bus", l->b), "/power/buses/");
  if (bus < 0) {
    char at[NG_POINTER_MAX + 16];
    PTR(at, "%s/bus/id", ptr);
    ng_error_set(err, NG_ENOTFOUND, at, "bus \"%s\" of link %s is no in-service bus", l->b, l->key);
  }
  return bus;
}

/* Records how the two derived values of a component that uses water were found: its orifice
 * intake at <at>/intake and its power per flow, power_mw over the withdrawal, at
 * <at>/power_per_flow, described by what (the words before the figures). */
static int derive_water_use(ng_import *im, const ng_link *l, const char *at, double intake,
                            double power_per_flow, const char *what, double power_mw,
                            ng_error *err) {
  char ptr[NG_POINTER_MAX + 24];
  PTR(ptr, "%s/intake", at);
  int rc = ng_import_derive(im, err, ptr, intake,
                            "withdrawal %g m^3/s through an orifice, dq/dh = w0 / (2 (h0 - z)); "
                            "m^3/s per m",
                            l->withdrawal_m3s);
  PTR(ptr, "%s/power_per_flow", at);
  if (rc == NG_OK)
    rc = ng_import_derive(im, err, ptr, power_per_flow,
                          "%s = %g MW / %g m^3/s / baseMVA; pu per m^3/s", what, power_mw,
                          l->withdrawal_m3s);
  return rc;
}

/* A generator draws cooling water: its output follows the water it gets (power_per_flow =
 * PG / w0, in pu per m^3/s). */
static int apply_gen_cooling(ng_import *im, const ng_link *l, const ng_matpower_case *mp,
                             const ng_epanet_network *en, ng_error *err) {
  char ptr[NG_POINTER_MAX], at[NG_POINTER_MAX + 16];
  link_ptr(ptr, sizeof ptr, l);
  if (!mp || !en)
    return needs_files(err, ptr, l, "a generator and a water node", "the power and the water file");
  PTR(at, "%s/gen/id", ptr);
  long g = generator_of(im, l, l->b, at, "generator", err);
  if (g < 0)
    return err->code;
  PTR(at, "%s/node/id", ptr);
  long node;
  double intake;
  int rc = water_draw(im, en, l, at, &node, &intake, err);
  if (rc != NG_OK)
    return rc;
  double P = pg_of(im, mp, l->b);
  ng_net_generator *ng = &im->net.generators[g];
  ng->has_water = true;
  snprintf(ng->water_node, sizeof ng->water_node, "%s", im->net.water_nodes[node].id);
  ng->water_intake = intake;
  ng->water_power_per_flow = P / l->withdrawal_m3s / pu_base(mp);
  char gp[NG_POINTER_MAX];
  PTR(gp, "/power/generators/%ld/water", g);
  return derive_water_use(im, l, gp, intake, ng->water_power_per_flow,
                          "output in proportion to its cooling water: PG / w0", P, err);
}

/* A treatment plant: an orifice draw at its water node and a load in proportion to the water
 * it treats (power_per_flow = power / w0, pu per m^3/s) at its bus. */
static int apply_treatment(ng_import *im, const ng_link *l, const ng_matpower_case *mp,
                           const ng_epanet_network *en, ng_error *err) {
  char ptr[NG_POINTER_MAX], at[NG_POINTER_MAX + 16];
  link_ptr(ptr, sizeof ptr, l);
  if (!mp || !en)
    return needs_files(err, ptr, l, "a water node and a bus", "the power and the water file");
  long bus = bus_of(im, l, ptr, err);
  if (bus < 0)
    return err->code;
  PTR(at, "%s/node/id", ptr);
  long node;
  double intake;
  int rc = water_draw(im, en, l, at, &node, &intake, err);
  if (rc != NG_OK)
    return rc;
  if (!(l->power_mw >= 0.0) || !isfinite(l->power_mw))
    return ng_error_set(err, NG_EINVAL, ptr, "power_mw of link %s must be >= 0", l->key);
  size_t k;
  ng_net_plant *pl = ng_import_add_plant(im, err, &k);
  if (!pl)
    return NG_ENOMEM;
  snprintf(pl->id, sizeof pl->id, "plant-%.40s", l->key);
  snprintf(pl->node, sizeof pl->node, "%s", im->net.water_nodes[node].id);
  snprintf(pl->bus, sizeof pl->bus, "%s", im->net.buses[bus].id);
  pl->intake = intake;
  pl->power_per_flow = l->power_mw / l->withdrawal_m3s / pu_base(mp);
  char pp[NG_POINTER_MAX];
  PTR(pp, "/water/treatment_plants/%zu", k);
  rc = derive_water_use(im, l, pp, intake, pl->power_per_flow,
                        "load in proportion to the water treated: power / w0", l->power_mw, err);
  if (rc == NG_OK)
    rc = ng_import_source_add(im, err, pp, "links", "treatment_plant", l->key, 0);
  return rc;
}

/* The head of component node id among nodes, or NAN. */
static double head_of(const ng_net_node *nodes, size_t n, const char *id) {
  for (size_t i = 0; i < n; i++)
    if (strcmp(nodes[i].id, id) == 0)
      return nodes[i].head;
  return NAN;
}

/* An electrically driven compressor: a load at the bus of its shaft power per flow at the
 * operating point, (k2 - k1 r0^alpha) J/kg, over the drive efficiency, in pu per kg/s. */
static int apply_compressor_bus(ng_import *im, const ng_link *l, const ng_matpower_case *mp,
                                ng_error *err) {
  char ptr[NG_POINTER_MAX];
  link_ptr(ptr, sizeof ptr, l);
  if (!mp || !im->has_gas)
    return needs_files(err, ptr, l, "a compressor and a bus", "the power and the gas file");
  long bus = bus_of(im, l, ptr, err);
  if (bus < 0)
    return err->code;
  long c = index_in(component_of(im, "gas", "compressor", l->a), "/gas/compressors/");
  if (c < 0)
    return ng_import_warn(im, err, "links", 0,
                          "link %s: compressor %s is no compressor of the translated network (out "
                          "of service, a bypass or idle at the operating point); left out",
                          l->key, l->a);
  ng_net_compressor *cp = &im->net.compressors[c];
  double hf = head_of(im->net.gas_nodes, im->net.n_gas_nodes, cp->from);
  double ht = head_of(im->net.gas_nodes, im->net.n_gas_nodes, cp->to);
  double r = fmax(hf, ht) / fmin(hf, ht);
  double eta = l->efficiency > 0.0 ? l->efficiency : 0.85;
  double work = cp->k2 - cp->k1 * pow(r, cp->alpha);
  if (!isfinite(work) || !(work > 0.0))
    return ng_error_set(err, NG_EINVAL, ptr,
                        "link %s: compressor %s has no positive work per flow at the operating "
                        "ratio %g",
                        l->key, l->a, r);
  snprintf(cp->bus, sizeof cp->bus, "%s", im->net.buses[bus].id);
  cp->has_power_per_flow = true;
  cp->power_per_flow = work / eta / (1e6 * pu_base(mp));
  char cpp[NG_POINTER_MAX];
  PTR(cpp, "/gas/compressors/%ld/power_per_flow", c);
  return ng_import_derive(im, err, cpp, cp->power_per_flow,
                          "shaft work %g J/kg at the operating ratio %g over the drive efficiency "
                          "%g, / (10^6 baseMVA); pu per kg/s",
                          work, r, eta);
}

/* A pump is an electric load: rho g H0 / eta per unit flow at its operating head gain H0, in pu
 * per m^3/s, at the bus of PowerModels' load number l->b. */
static int apply_pump_load(ng_import *im, const ng_link *l, const ng_matpower_case *mp,
                           const ng_import_params *p, ng_error *err) {
  char ptr[NG_POINTER_MAX], at[NG_POINTER_MAX + 16];
  link_ptr(ptr, sizeof ptr, l);
  if (!mp || !im->has_water)
    return needs_files(err, ptr, l, "a pump and a load", "the power and the water file");
  PTR(at, "%s/load/id", ptr);
  long bus = index_in(component_of(im, "power", "load", l->b), "/power/buses/");
  if (bus < 0)
    return ng_error_set(err, NG_ENOTFOUND, at,
                        "load \"%s\" of link %s is not a load of the power file (loads are "
                        "numbered over the buses with PD or QD, in bus order)",
                        l->b, l->key);
  long k = index_in(component_of(im, "water", "PUMPS", l->a), "/water/pumps/");
  if (k < 0)
    return ng_import_warn(im, err, "links", 0,
                          "link %s: pump %s is no pump of the translated network (closed or "
                          "unknown at time 0); left out",
                          l->key, l->a);
  ng_net_pump *pu = &im->net.pumps[k];
  double hf = head_of(im->net.water_nodes, im->net.n_water_nodes, pu->from);
  double ht = head_of(im->net.water_nodes, im->net.n_water_nodes, pu->to);
  double gain = ht - hf;
  if (!isfinite(gain) || !(gain > 0.0))
    return ng_import_warn(im, err, "links", 0,
                          "link %s: pump %s adds no head at the operating point; left out", l->key,
                          l->a);
  double eta = p->water_efficiency;
  pu->has_bus = true;
  snprintf(pu->bus, sizeof pu->bus, "%s", im->net.buses[bus].id);
  pu->power_per_flow = 1000.0 * 9.80665 * gain / eta / (1e6 * pu_base(mp));
  char pp[NG_POINTER_MAX];
  PTR(pp, "/water/pumps/%ld/power_per_flow", k);
  return ng_import_derive(im, err, pp, pu->power_per_flow,
                          "rho g H0 / eta = 1000 x 9.80665 x %g m / %g, / (10^6 baseMVA); pu per "
                          "m^3/s",
                          gain, eta);
}

int ng_import_links(ng_import *im, const ng_links *links, const ng_matpower_case *mp,
                    const ng_matgas_case *mg, const ng_epanet_network *en,
                    const ng_import_params *p, ng_error *err) {
  double *total = ng_calloc(links->n, sizeof *total);
  if (!total)
    return ng_error_set(err, NG_ENOMEM, "/links", "out of memory for %zu links", links->n);
  int rc = delivery_totals(im, links, mp, total, err);
  for (size_t i = 0; i < links->n && rc == NG_OK; i++) {
    const ng_link *l = &links->items[i];
    if (!l->active)
      continue;
    switch (l->kind) {
    case NG_LINK_DELIVERY_GEN:
      rc = apply_delivery_gen(im, l, total[i], mp, mg, err);
      break;
    case NG_LINK_GEN_COOLING:
      rc = apply_gen_cooling(im, l, mp, en, err);
      break;
    case NG_LINK_TREATMENT:
      rc = apply_treatment(im, l, mp, en, err);
      break;
    case NG_LINK_PUMP_LOAD:
      rc = apply_pump_load(im, l, mp, p, err);
      break;
    case NG_LINK_COMPRESSOR_BUS:
      rc = apply_compressor_bus(im, l, mp, err);
      break;
    }
  }
  free(total);
  return rc;
}
