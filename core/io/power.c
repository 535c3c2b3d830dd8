/* power.c: MATPOWER (+ PSS/E dyr) to the power part of a component network, and the DC power
 * flow of the case as its operating point. */
#include "io/power.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <suitesparse/umfpack.h>

#include "base/alloc.h"

#define PTR(buf, ...) snprintf(buf, sizeof buf, __VA_ARGS__)

/* pi to double precision (pi is not ISO C). */
static const double pi = 3.14159265358979323846;

/* The piecewise-linear segment of a gencost row that holds p_mw (the first or last one outside
 * them): its end points (p0, f0), (p1, f1) in MW and $/h. */
static void segment_of(const ng_matpower_gencost *gc, double p_mw, double *p0, double *f0,
                       double *p1, double *f1) {
  size_t s = 0;
  while (s + 2 < gc->ncost && p_mw > gc->coef[2 * s + 2])
    s++;
  *p0 = gc->coef[2 * s];
  *f0 = gc->coef[2 * s + 1];
  *p1 = gc->coef[2 * s + 2];
  *f1 = gc->coef[2 * s + 3];
}

/* Marginal cost dC/dP in $/MWh of a gencost row at p_mw: the derivative of the polynomial, or the
 * slope of the piecewise-linear segment that holds p_mw (the first or last one outside them). */
static double marginal_cost(const ng_matpower_gencost *gc, double p_mw) {
  if (gc->model == NG_MATPOWER_POLYNOMIAL) {
    double d = 0.0;
    size_t n = gc->ncost;
    for (size_t k = 0; k + 1 < n; k++) {
      double order = (double)(n - 1 - k);
      d = d * p_mw + order * gc->coef[k];
    }
    return d;
  }
  double p0, f0, p1, f1;
  segment_of(gc, p_mw, &p0, &f0, &p1, &f1);
  return (f1 - f0) / (p1 - p0);
}

/* Cost in $/h of a gencost row at p_mw. */
static double cost_at(const ng_matpower_gencost *gc, double p_mw) {
  if (gc->model == NG_MATPOWER_POLYNOMIAL) {
    double c = 0.0;
    for (size_t k = 0; k < gc->ncost; k++)
      c = c * p_mw + gc->coef[k];
    return c;
  }
  double p0, f0, p1, f1;
  segment_of(gc, p_mw, &p0, &f0, &p1, &f1);
  return f0 + (p_mw - p0) * (f1 - f0) / (p1 - p0);
}

static bool bus_in_service(const ng_matpower_bus *b) {
  return b->type != NG_MATPOWER_ISOLATED;
}

static bool gen_in_service(const ng_matpower_case *mp, size_t g) {
  size_t b = ng_matpower_bus_index(mp, mp->gen[g].bus);
  return mp->gen[g].status > 0 && b != SIZE_MAX && bus_in_service(&mp->bus[b]);
}

static bool branch_in_service(const ng_matpower_case *mp, size_t l) {
  const ng_matpower_branch *br = &mp->branch[l];
  size_t f = ng_matpower_bus_index(mp, br->f_bus), t = ng_matpower_bus_index(mp, br->t_bus);
  return br->status != 0 && f != SIZE_MAX && t != SIZE_MAX && bus_in_service(&mp->bus[f]) &&
         bus_in_service(&mp->bus[t]);
}

/* The tap ratio of a branch (0 in the file means a line: 1). */
static double tap_of(const ng_matpower_branch *br) {
  return br->tap == 0.0 ? 1.0 : br->tap;
}

/* The machine record of generator row g (0-based): the record at its bus whose id is the
 * generator's 1-based rank among the rows at that bus ("1" for the first), else the only record
 * at a bus with one generator; NULL when none matches. */
static const ng_dyr_machine *machine_of(const ng_matpower_case *mp, const ng_dyr *dyr, size_t g) {
  if (!dyr)
    return NULL;
  long bus = mp->gen[g].bus;
  size_t rank = 1, at_bus = 0;
  for (size_t k = 0; k < mp->n_gen; k++)
    if (mp->gen[k].bus == bus) {
      at_bus++;
      if (k < g)
        rank++;
    }
  char want[8];
  snprintf(want, sizeof want, "%zu", rank);
  const ng_dyr_machine *only = NULL;
  size_t records = 0;
  for (size_t m = 0; m < dyr->n_machines; m++) {
    if (dyr->machines[m].bus != bus)
      continue;
    records++;
    only = &dyr->machines[m];
    if (strcmp(dyr->machines[m].id, want) == 0)
      return &dyr->machines[m];
  }
  return records == 1 && at_bus == 1 ? only : NULL;
}

/* The subsystem name of bus b under rule (area and zone numbers of the file; parts from part). */
static void subsystem_name(char *out, size_t size, const ng_matpower_bus *b,
                           const ng_subsystem_spec *spec, long part) {
  switch (spec->by) {
  case NG_SUBSYSTEMS_AREA:
    snprintf(out, size, "power-area-%ld", b->area);
    break;
  case NG_SUBSYSTEMS_ZONE:
    snprintf(out, size, "power-zone-%ld", b->zone);
    break;
  case NG_SUBSYSTEMS_PARTS:
    snprintf(out, size, "power-part-%ld", part + 1);
    break;
  case NG_SUBSYSTEMS_ONE:
    snprintf(out, size, "power");
    break;
  }
}

static int add_buses(ng_import *im, const ng_matpower_case *mp, const ng_import_params *p,
                     const long *part, size_t *bus_comp, ng_error *err) {
  char ptr[NG_POINTER_MAX], id[32];
  size_t loads = 0;
  for (size_t i = 0; i < mp->n_bus; i++) {
    const ng_matpower_bus *b = &mp->bus[i];
    bus_comp[i] = SIZE_MAX;
    bool has_load = b->pd != 0.0 || b->qd != 0.0;
    loads += has_load;
    if (!bus_in_service(b))
      continue;
    size_t k;
    ng_net_bus *nb = ng_import_add_bus(im, err, &k);
    if (!nb)
      return NG_ENOMEM;
    bus_comp[i] = k;
    snprintf(nb->id, sizeof nb->id, NG_POWER_BUS_PREFIX "%ld", b->id);
    subsystem_name(nb->subsystem, sizeof nb->subsystem, b, &p->power, part ? part[i] : 0);
    PTR(ptr, "/power/buses/%zu", k);
    snprintf(id, sizeof id, "%ld", b->id);
    if (ng_import_source_add(im, err, ptr, "power", "bus", id, b->line) != NG_OK)
      return NG_ENOMEM;
    /* PowerModels numbers the loads 1, 2, ... over the buses with PD or QD, in bus order: the
     * linking document's pump_load names them so. */
    if (has_load) {
      snprintf(id, sizeof id, "%zu", loads);
      if (ng_import_source_add(im, err, ptr, "power", "load", id, b->line) != NG_OK)
        return NG_ENOMEM;
    }
  }
  return NG_OK;
}

/* One generator: machine constants on the system base and cost weights, each derived value
 * listed with its rule. */
static int add_generator(ng_import *im, const ng_matpower_case *mp, const ng_dyr *dyr,
                         const ng_import_params *p, size_t g, const size_t *bus_comp,
                         ng_error *err) {
  const ng_matpower_gen *gen = &mp->gen[g];
  size_t k;
  ng_net_generator *ng = ng_import_add_generator(im, err, &k);
  if (!ng)
    return NG_ENOMEM;
  size_t b = ng_matpower_bus_index(mp, gen->bus);
  snprintf(ng->id, sizeof ng->id, NG_POWER_GEN_PREFIX "%zu", g + 1);
  snprintf(ng->bus, sizeof ng->bus, "%s", im->net.buses[bus_comp[b]].id);
  double omega_s = 2.0 * pi * p->frequency_hz;
  double mbase = gen->mbase > 0.0 ? gen->mbase : mp->base_mva;
  double to_sys = mbase / mp->base_mva;
  const ng_dyr_machine *m = machine_of(mp, dyr, g);
  double h = m && m->h_s > 0.0 ? m->h_s : p->inertia_h_s;
  double d = m ? m->d_pu : p->damping_pu;
  double xd = m && m->has_xd_transient && m->xd_transient_pu > 0.0 ? m->xd_transient_pu
                                                                   : p->transient_reactance_pu;
  const char *hsrc = m && m->h_s > 0.0 ? "H from the dynamics file" : "H by default";
  const char *dsrc = m ? "D from the dynamics file" : "D by default";
  const char *xsrc = m && m->has_xd_transient && m->xd_transient_pu > 0.0
                         ? "X'd from the dynamics file"
                         : "X'd by default";
  ng->inertia = 2.0 * h * to_sys / omega_s;
  ng->damping = d * to_sys / omega_s;
  ng->reactance = xd / to_sys;
  char ptr[NG_POINTER_MAX], id[24];
  int rc = NG_OK;
  PTR(ptr, "/power/generators/%zu/inertia", k);
  rc = ng_import_derive(im, err, ptr, ng->inertia,
                        "M = 2 H (MBASE / baseMVA) / omega_s: %s (%g s on %g MVA), omega_s = 2 pi "
                        "%g Hz; pu s^2/rad on %g MVA",
                        hsrc, h, mbase, p->frequency_hz, mp->base_mva);
  PTR(ptr, "/power/generators/%zu/damping", k);
  if (rc == NG_OK)
    rc = ng_import_derive(im, err, ptr, ng->damping,
                          "D (MBASE / baseMVA) / omega_s: %s (%g pu on %g MVA); pu s/rad", dsrc, d,
                          mbase);
  PTR(ptr, "/power/generators/%zu/reactance", k);
  if (rc == NG_OK)
    rc = ng_import_derive(im, err, ptr, ng->reactance,
                          "X'd (baseMVA / MBASE): %s (%g pu on %g MVA); pu on %g MVA", xsrc, xd,
                          mbase, mp->base_mva);
  /* Cost: marginal cost at the dispatch point times the change of electrical output. */
  double mc = 1.0;
  const char *csrc = "no gencost: 1 $/MWh, so costs are in MW of output";
  char cbuf[96];
  if (mp->n_gencost == mp->n_gen && mp->n_gencost > 0) {
    mc = marginal_cost(&mp->gencost[g], im->gen_pg_mw[g]);
    snprintf(cbuf, sizeof cbuf, "marginal cost %g $/MWh of gencost row %zu at PG = %g MW", mc,
             g + 1, im->gen_pg_mw[g]);
    csrc = cbuf;
  }
  ng->cost_angle = mc * mp->base_mva / ng->reactance;
  ng->cost_speed = mc * mp->base_mva * ng->damping;
  PTR(ptr, "/power/generators/%zu/cost_angle", k);
  if (rc == NG_OK)
    rc = ng_import_derive(im, err, ptr, ng->cost_angle,
                          "%s x baseMVA / reactance (output change per rad of rotor angle); $/h "
                          "per rad",
                          csrc);
  PTR(ptr, "/power/generators/%zu/cost_speed", k);
  if (rc == NG_OK)
    rc = ng_import_derive(im, err, ptr, ng->cost_speed,
                          "%s x baseMVA x damping (damping power per rad/s); $/h per rad/s", csrc);
  PTR(ptr, "/power/generators/%zu", k);
  snprintf(id, sizeof id, "%zu", g + 1);
  if (rc == NG_OK)
    rc = ng_import_source_add(im, err, ptr, "power", "gen", id, gen->line);
  if (rc == NG_OK && m) {
    snprintf(id, sizeof id, "%ld '%s'", m->bus, m->id);
    rc = ng_import_source_add(im, err, ptr, "dynamics", ng_dyr_model_name(m->model), id, m->line);
  }
  return rc;
}

static int add_lines(ng_import *im, const ng_matpower_case *mp, const size_t *bus_comp,
                     ng_error *err) {
  char ptr[NG_POINTER_MAX], id[48];
  for (size_t l = 0; l < mp->n_branch; l++) {
    const ng_matpower_branch *br = &mp->branch[l];
    if (!branch_in_service(mp, l))
      continue;
    if (!(br->x != 0.0) || !isfinite(br->x))
      return ng_error_set_line(err, NG_EINVAL, "/power/text", br->line,
                               "branch %ld-%ld has zero reactance: the DC model has no "
                               "susceptance for it",
                               br->f_bus, br->t_bus);
    double b = 1.0 / (br->x * tap_of(br));
    if (!(b > 0.0)) {
      if (ng_import_warn(im, err, "power", br->line,
                         "branch %ld-%ld has a negative series reactance (a series capacitor?): "
                         "left out of the dynamic model",
                         br->f_bus, br->t_bus) != NG_OK)
        return NG_ENOMEM;
      continue;
    }
    size_t k;
    ng_net_line *ln = ng_import_add_line(im, err, &k);
    if (!ln)
      return NG_ENOMEM;
    size_t f = ng_matpower_bus_index(mp, br->f_bus), t = ng_matpower_bus_index(mp, br->t_bus);
    snprintf(ln->from, sizeof ln->from, "%s", im->net.buses[bus_comp[f]].id);
    snprintf(ln->to, sizeof ln->to, "%s", im->net.buses[bus_comp[t]].id);
    ln->susceptance = b;
    PTR(ptr, "/power/lines/%zu/susceptance", k);
    if (ng_import_derive(im, err, ptr, b, "1 / (BR_X TAP) = 1 / (%g x %g); pu on %g MVA", br->x,
                         tap_of(br), mp->base_mva) != NG_OK)
      return NG_ENOMEM;
    PTR(ptr, "/power/lines/%zu", k);
    snprintf(id, sizeof id, "%zu", l + 1);
    if (ng_import_source_add(im, err, ptr, "power", "branch", id, br->line) != NG_OK)
      return NG_ENOMEM;
  }
  return NG_OK;
}

/* The DC power flow: B theta = P over the buses in service, theta of the reference bus fixed at
 * its VA; P = (sum PG - PD - GS) / baseMVA per bus, phase shifters as injections. Sparse LU
 * (UMFPACK, with its iterative refinement): memory 16 nnz(B) + the factors, O(buses) for a
 * grid's few branches per bus (the dense LU it replaced took 16 buses^2 bytes, 640 MiB at 6480
 * buses). Fills im->bus_angles and im->branch_flows. */
static int dc_power_flow(ng_import *im, const ng_matpower_case *mp, const size_t *bus_comp,
                         ng_error *err) {
  size_t nb = im->net.n_buses, cap;
  size_t ref = bus_comp[mp->ref_bus];
  if (ref == SIZE_MAX)
    return ng_error_set_line(err, NG_EINVAL, "/power/text", mp->bus[mp->ref_bus].line,
                             "the reference bus is out of service");
  if (!ng_size_mul(mp->n_branch, 4, &cap) || !ng_size_add(cap, 1, &cap) || cap > INT32_MAX ||
      nb > INT32_MAX)
    return ng_error_set(err, NG_ENOMEM, "/power", "too many buses for the DC power flow");
  /* B as triplets (duplicates summed by UMFPACK's conversion), then in compressed columns */
  int *ti = ng_calloc(cap, sizeof *ti), *tj = ng_calloc(cap, sizeof *tj);
  double *tx = ng_calloc(cap, sizeof *tx);
  int *Bp = ng_calloc(nb + 1, sizeof *Bp), *Bi = ng_calloc(cap, sizeof *Bi);
  double *Bx = ng_calloc(cap, sizeof *Bx), *P = ng_calloc(nb, sizeof *P),
         *theta = ng_calloc(nb, sizeof *theta);
  void *symbolic = NULL, *numeric = NULL;
  size_t nt = 0;
  int rc = NG_OK;
  im->bus_angles = ng_calloc(nb, sizeof *im->bus_angles);
  im->branch_flows = ng_calloc(mp->n_branch, sizeof *im->branch_flows);
  if (!ti || !tj || !tx || !Bp || !Bi || !Bx || !P || !theta || !im->bus_angles ||
      !im->branch_flows) {
    rc = ng_error_set(err, NG_ENOMEM, "/power", "out of memory for the DC power flow");
    goto fail;
  }
  double va_ref = mp->bus[mp->ref_bus].va * pi / 180.0;
  for (size_t i = 0; i < mp->n_bus; i++)
    if (bus_comp[i] != SIZE_MAX)
      P[bus_comp[i]] -= (mp->bus[i].pd + mp->bus[i].gs) / mp->base_mva;
  for (size_t g = 0; g < mp->n_gen; g++)
    if (gen_in_service(mp, g))
      P[bus_comp[ng_matpower_bus_index(mp, mp->gen[g].bus)]] += im->gen_pg_mw[g] / mp->base_mva;
  for (size_t l = 0; l < mp->n_branch; l++) {
    const ng_matpower_branch *br = &mp->branch[l];
    if (!branch_in_service(mp, l))
      continue;
    size_t f = bus_comp[ng_matpower_bus_index(mp, br->f_bus)];
    size_t t = bus_comp[ng_matpower_bus_index(mp, br->t_bus)];
    double b = 1.0 / (br->x * tap_of(br)), shift = br->shift * pi / 180.0;
    /* the reference row becomes theta_ref = VA_ref: its entries are left out */
    size_t r4[4] = {f, t, f, t}, c4[4] = {f, t, t, f};
    double v4[4] = {b, b, -b, -b};
    for (int k = 0; k < 4; k++)
      if (r4[k] != ref) {
        ti[nt] = (int)r4[k];
        tj[nt] = (int)c4[k];
        tx[nt++] = v4[k];
      }
    P[f] += b * shift;
    P[t] -= b * shift;
  }
  ti[nt] = tj[nt] = (int)ref;
  tx[nt++] = 1.0;
  P[ref] = va_ref;
  double info[UMFPACK_INFO];
  int st = umfpack_di_triplet_to_col((int)nb, (int)nb, (int)nt, ti, tj, tx, Bp, Bi, Bx, NULL);
  if (st == UMFPACK_OK)
    st = umfpack_di_symbolic((int)nb, (int)nb, Bp, Bi, Bx, &symbolic, NULL, info);
  if (st == UMFPACK_OK)
    st = umfpack_di_numeric(Bp, Bi, Bx, symbolic, &numeric, NULL, info);
  if (st == UMFPACK_OK)
    st = umfpack_di_solve(UMFPACK_A, Bp, Bi, Bx, theta, P, numeric, NULL, info);
  if (st == UMFPACK_ERROR_out_of_memory) {
    rc = ng_error_set(err, NG_ENOMEM, "/power", "out of memory for the DC power flow");
    goto fail;
  }
  if (st != UMFPACK_OK) {
    rc = ng_error_set(err, NG_ESINGULAR, "/power",
                      "the DC power flow is singular: a group of buses is not connected to the "
                      "reference bus");
    goto fail;
  }
  memcpy(P, theta, nb * sizeof *P);
  for (size_t i = 0; i < mp->n_bus; i++)
    if (bus_comp[i] != SIZE_MAX) {
      ng_import_bus_angle *a = &im->bus_angles[bus_comp[i]];
      snprintf(a->id, sizeof a->id, "%ld", mp->bus[i].id);
      a->angle_rad = P[bus_comp[i]];
    }
  im->n_bus_angles = nb;
  for (size_t l = 0; l < mp->n_branch; l++) {
    const ng_matpower_branch *br = &mp->branch[l];
    if (!branch_in_service(mp, l))
      continue;
    size_t f = bus_comp[ng_matpower_bus_index(mp, br->f_bus)];
    size_t t = bus_comp[ng_matpower_bus_index(mp, br->t_bus)];
    ng_import_branch_flow *fl = &im->branch_flows[im->n_branch_flows++];
    snprintf(fl->from, sizeof fl->from, "%ld", br->f_bus);
    snprintf(fl->to, sizeof fl->to, "%ld", br->t_bus);
    fl->flow_mw = (P[f] - P[t] - br->shift * pi / 180.0) / (br->x * tap_of(br)) * mp->base_mva;
  }
fail:
  umfpack_di_free_symbolic(&symbolic);
  umfpack_di_free_numeric(&numeric);
  free(ti);
  free(tj);
  free(tx);
  free(Bp);
  free(Bi);
  free(Bx);
  free(P);
  free(theta);
  return rc;
}

/* Each generator's output at the operating point: its PG; but a case that is not dispatched
 * (every PG of the generators in service 0, as optimal power flow inputs are) while it has load
 * is dispatched in proportion to PMAX so that the generators meet the load, PG = PMAX x
 * (sum PD + GS) / (sum PMAX), with a warning and a derived entry per generator. */
static int dispatch(ng_import *im, const ng_matpower_case *mp, ng_error *err) {
  im->gen_pg_mw = ng_calloc(mp->n_gen, sizeof *im->gen_pg_mw);
  if (!im->gen_pg_mw)
    return ng_error_set(err, NG_ENOMEM, "/power", "out of memory for %zu generators", mp->n_gen);
  im->n_gen_pg = mp->n_gen;
  double pg = 0.0, pmax = 0.0, load = 0.0;
  for (size_t g = 0; g < mp->n_gen; g++) {
    im->gen_pg_mw[g] = mp->gen[g].pg;
    if (gen_in_service(mp, g)) {
      pg += fabs(mp->gen[g].pg);
      pmax += fmax(mp->gen[g].pmax, 0.0);
    }
  }
  for (size_t i = 0; i < mp->n_bus; i++)
    if (bus_in_service(&mp->bus[i]))
      load += mp->bus[i].pd + mp->bus[i].gs;
  if (pg != 0.0 || !(load > 0.0) || !(pmax > 0.0))
    return NG_OK;
  int rc = ng_import_warn(im, err, "power", 0,
                          "the case is not dispatched (every PG is 0): its generators are "
                          "dispatched in proportion to PMAX to meet the load of %g MW",
                          load);
  size_t k = 0;
  char ptr[NG_POINTER_MAX];
  for (size_t g = 0; g < mp->n_gen && rc == NG_OK; g++) {
    if (!gen_in_service(mp, g))
      continue;
    im->gen_pg_mw[g] = fmax(mp->gen[g].pmax, 0.0) * load / pmax;
    PTR(ptr, "/power/generators/%zu", k++);
    rc = ng_import_derive(im, err, ptr, im->gen_pg_mw[g],
                          "operating output PG = PMAX x load / sum PMAX = %g x %g / %g; MW",
                          mp->gen[g].pmax, load, pmax);
  }
  return rc;
}

int ng_import_power(ng_import *im, const ng_matpower_case *mp, const ng_dyr *dyr,
                    const ng_import_params *p, ng_error *err) {
  size_t *bus_comp = ng_calloc(mp->n_bus, sizeof *bus_comp);
  if (!bus_comp)
    return ng_error_set(err, NG_ENOMEM, "/power", "out of memory for %zu buses", mp->n_bus);
  im->has_power = true;
  int rc = dispatch(im, mp, err);
  if (rc == NG_OK)
    rc = add_buses(im, mp, p, NULL, bus_comp, err);
  double nominal = 0.0;
  for (size_t g = 0; g < mp->n_gen && rc == NG_OK; g++) {
    if (!gen_in_service(mp, g))
      continue;
    rc = add_generator(im, mp, dyr, p, g, bus_comp, err);
    if (mp->n_gencost == mp->n_gen && mp->n_gencost > 0)
      nominal += cost_at(&mp->gencost[g], im->gen_pg_mw[g]);
  }
  if (rc == NG_OK)
    rc = add_lines(im, mp, bus_comp, err);
  if (rc == NG_OK && mp->n_gencost == mp->n_gen && mp->n_gencost > 0) {
    im->net.nominal_cost = nominal;
    rc = ng_import_derive(im, err, "/nominal_cost", nominal,
                          "sum of gencost at each generator's PG; $/h");
  }
  if (rc == NG_OK)
    rc = dc_power_flow(im, mp, bus_comp, err);
  free(bus_comp);
  return rc;
}
