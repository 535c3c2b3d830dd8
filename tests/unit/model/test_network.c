/* test_network.c: linearisation, assembly, steady state and the city, against hand references. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "api/components.h"
#include "api/examples.h"
#include "api/simulate.h"
#include "model/model.h"
#include "model/network.h"
#include "model/response.h"

/* Central difference of a flow law in h_from or h_to; error O(eps^2 f''') ~ 1e-10 relative. */
typedef double (*flow_fn)(const double *par, double hf, double ht);

static double gas_fn(const double *par, double hf, double ht) {
  return ng_gas_pipe_flow(par[0], hf, ht, NULL, NULL);
}
static double water_fn(const double *par, double hf, double ht) {
  return ng_water_pipe_flow(par[0], par[1], hf, ht, NULL, NULL);
}
static double comp_fn(const double *par, double hf, double ht) {
  return ng_compressor_flow(par[0], par[1], par[2], par[3], hf, ht, NULL, NULL);
}

static void check_fd(flow_fn f, const double *par, double hf, double ht, double df, double dt) {
  double e = 1e-5 * fmax(fabs(hf), fabs(ht));
  double nf = (f(par, hf + e, ht) - f(par, hf - e, ht)) / (2 * e);
  double nt = (f(par, hf, ht + e) - f(par, hf, ht - e)) / (2 * e);
  assert_true(fabs(nf - df) <= 1e-7 * fabs(df));
  assert_true(fabs(nt - dt) <= 1e-7 * fabs(dt));
}

static void test_gas_pipe_derivatives_match_central_differences(void **state) {
  (void)state;
  const double par[] = {0.7};
  const double pts[][2] = {{70, 64}, {60, 65}, {12.5, 3.0}, {4.0, 9.0}};
  for (size_t i = 0; i < 4; i++) {
    double df, dt;
    double q = ng_gas_pipe_flow(par[0], pts[i][0], pts[i][1], &df, &dt);
    double d2 = pts[i][0] * pts[i][0] - pts[i][1] * pts[i][1];
    assert_true(fabs(q - copysign(0.7 * sqrt(fabs(d2)), d2)) <= 1e-14 * fabs(q));
    check_fd(gas_fn, par, pts[i][0], pts[i][1], df, dt);
  }
}

static void test_compressor_derivatives_match_central_differences(void **state) {
  (void)state;
  const double par[] = {2.0, 0.4, 3.0, 0.25};
  const double pts[][2] = {{55, 45}, {45, 55}, {80, 20}, {20, 21}};
  for (size_t i = 0; i < 4; i++) {
    double df, dt;
    double q = ng_compressor_flow(par[0], par[1], par[2], par[3], pts[i][0], pts[i][1], &df, &dt);
    double r = fmax(pts[i][0], pts[i][1]) / fmin(pts[i][0], pts[i][1]);
    double ref = 2.0 / (3.0 - 0.4 * pow(r, 0.25)); /* from `from` to `to` at either sign */
    assert_true(fabs(q - ref) <= 1e-14 * fabs(ref));
    check_fd(comp_fn, par, pts[i][0], pts[i][1], df, dt);
  }
  /* beyond the compressor's ratio the law is undefined */
  assert_true(isnan(ng_compressor_flow(2.0, 1.0, 1.1, 1.0, 100, 10, NULL, NULL)));
}

static void test_water_pipe_derivatives_match_central_differences(void **state) {
  (void)state;
  const double pts[][2] = {{40, 35}, {30, 36}, {10.0, 9.5}};
  const double exps[] = {NG_WATER_EXPONENT_DEFAULT, 0.5, 1.0};
  for (size_t k = 0; k < 3; k++)
    for (size_t i = 0; i < 3; i++) {
      const double par[] = {1.2, exps[k]};
      double df, dt;
      ng_water_pipe_flow(par[0], par[1], pts[i][0], pts[i][1], &df, &dt);
      assert_true(fabs(df + dt) == 0);
      check_fd(water_fn, par, pts[i][0], pts[i][1], df, dt);
    }
}

static void fill_id(char *dst, const char *src) {
  snprintf(dst, NG_NAME_MAX, "%s", src);
}

/* The compressor pushes gas from `from` (suction) to `to` (discharge) whatever the heads:
 * Q = P / (k2 - k1 r^alpha) with r = max(h)/min(h) is positive both when the discharge head is
 * the higher one (a compressor at work) and when it is the lower; k1 = k2 = -c (the isentropic
 * form of the gas importer) gives Q = P / (c (r^alpha - 1)). Assembled without a power network
 * (a gas-driven compressor has no bus): a source s at 40 feeds the compressor to junction j at 50,
 * whose pipe drains to a source t at 45; the balance of j gains the compressor's flow and its
 * row of A the derivatives of that flow in h_to and of the pipe's in h_from. */
static void test_compressor_flow_runs_from_suction_to_discharge_whatever_the_heads(void **state) {
  (void)state;
  double up = ng_compressor_flow(2.0, 0.4, 3.0, 0.25, 45, 55, NULL, NULL);
  double down = ng_compressor_flow(2.0, 0.4, 3.0, 0.25, 55, 45, NULL, NULL);
  double ref = 2.0 / (3.0 - 0.4 * pow(55.0 / 45.0, 0.25));
  assert_true(fabs(up - ref) <= 1e-15 * ref && fabs(down - ref) <= 1e-15 * ref);
  const double c = 2.5e5, alpha = 0.4 / 1.4, power = 3.0e6;
  double df, dt;
  double q = ng_compressor_flow(power, -c, -c, alpha, 40, 50, &df, &dt);
  double qref = power / (c * (pow(1.25, alpha) - 1));
  assert_true(q > 0 && fabs(q - qref) <= 1e-13 * qref);
  assert_true(df > 0 && dt < 0); /* a higher suction head raises the flow, a higher discharge
                                    head lowers it */
  const double par[] = {power, -c, -c, alpha};
  check_fd(comp_fn, par, 40, 50, df, dt);

  ng_net_node nodes[3];
  memset(nodes, 0, sizeof nodes);
  const char *ids[] = {"s", "j", "t"};
  const ng_node_kind kinds[] = {NG_NODE_SOURCE, NG_NODE_JUNCTION, NG_NODE_SOURCE};
  const double heads[] = {40, 50, 45};
  for (int i = 0; i < 3; i++) {
    fill_id(nodes[i].id, ids[i]);
    fill_id(nodes[i].subsystem, "NG");
    nodes[i].kind = kinds[i];
    nodes[i].has_head = true;
    nodes[i].head = heads[i];
  }
  ng_net_pipe pipe = {"j", "t", 0.2, 0};
  ng_net_compressor comp;
  memset(&comp, 0, sizeof comp); /* bus "": gas-driven */
  fill_id(comp.from, "s");
  fill_id(comp.to, "j");
  comp.power = power;
  comp.k1 = comp.k2 = -c;
  comp.alpha = alpha;
  ng_network net;
  memset(&net, 0, sizeof net);
  net.gas_nodes = nodes;
  net.n_gas_nodes = 3;
  net.gas_pipes = &pipe;
  net.n_gas_pipes = 1;
  net.compressors = &comp;
  net.n_compressors = 1;
  ng_descriptor d;
  ng_network_diag diag;
  ng_error err;
  ng_error_init(&err);
  if (ng_network_assemble(&net, &d, &diag, &err) != NG_OK)
    fail_msg("%s: %s", err.pointer, err.message);
  assert_int_equal(d.n, 1);
  assert_string_equal(d.states[0].name, "head.j");
  double pdf, pdt;
  double qp = ng_gas_pipe_flow(0.2, 50, 45, &pdf, &pdt);
  assert_int_equal(diag.n_imbalances, 1);
  assert_true(fabs(diag.imbalances[0].residual - (qref - qp)) <= 1e-12 * qref);
  assert_true(fabs(ng_descriptor_A_at(&d, 0, 0) - (dt - pdf)) <= 1e-12 * fabs(dt - pdf));
  ng_network_diag_free(&diag);
  ng_descriptor_free(&d);
}

/* Generator G1 (M 2, D 0.5, x 0.5) on b1, line b1-b2 (3), grid tie at b2 (4). */
static void test_two_bus_power_network_matches_hand_matrices(void **state) {
  (void)state;
  ng_net_bus buses[2];
  memset(buses, 0, sizeof buses);
  fill_id(buses[0].id, "b1");
  fill_id(buses[0].subsystem, "E1");
  fill_id(buses[1].id, "b2");
  fill_id(buses[1].subsystem, "E2");
  ng_net_generator gen;
  memset(&gen, 0, sizeof gen);
  fill_id(gen.id, "G1");
  fill_id(gen.bus, "b1");
  gen.inertia = 2;
  gen.damping = 0.5;
  gen.reactance = 0.5;
  gen.cost_angle = 0.7;
  gen.cost_speed = 1.1;
  ng_net_line line = {"b1", "b2", 3};
  ng_net_tie tie = {"b2", 4};
  ng_network net;
  memset(&net, 0, sizeof net);
  net.buses = buses;
  net.n_buses = 2;
  net.generators = &gen;
  net.n_generators = 1;
  net.lines = &line;
  net.n_lines = 1;
  net.ties = &tie;
  net.n_ties = 1;
  ng_descriptor d;
  ng_network_diag diag;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_network_assemble(&net, &d, &diag, &err), NG_OK);
  assert_int_equal(d.n, 4);
  const char *names[] = {"delta.G1", "omega.G1", "theta.b1", "theta.b2"};
  const double E[] = {1, 2, 0, 0};
  /* rows: delta' = omega; 2 omega' = -0.5 omega - 2 (delta - theta1);
   * 0 = -2 (theta1 - delta) - 3 (theta1 - theta2); 0 = -3 (theta2 - theta1) - 4 theta2 */
  const double A[4][4] = {{0, 1, 0, 0}, {-2, -0.5, 2, 0}, {2, 0, -5, 3}, {0, 0, 3, -7}};
  for (size_t i = 0; i < 4; i++) {
    assert_string_equal(d.states[i].name, names[i]);
    assert_true(d.E[i] == E[i]);
    assert_true(d.states[i].attackable == (E[i] != 0));
    assert_int_equal(d.states[i].infra, NG_INFRA_POWER);
    for (size_t j = 0; j < 4; j++)
      assert_true(fabs(ng_descriptor_A_at(&d, i, j) - A[i][j]) <= 1e-15);
  }
  assert_true(d.states[0].cost_weight == 0.7 && d.states[1].cost_weight == 1.1);
  assert_true(d.states[2].cost_weight == 0 && d.states[3].cost_weight == 0);
  assert_int_equal(d.n_subsystems, 2);
  assert_string_equal(d.subsystems[0].name, "E1");
  assert_int_equal(d.states[0].subsystem, 0);
  assert_int_equal(d.states[1].subsystem, 0);
  assert_int_equal(d.states[3].subsystem, 1);
  ng_descriptor_free(&d);
  ng_network_diag_free(&diag);
}

/* Source gw (10) -> storage gs (8, R 3) -> junction gj (6), a gas-fired generator at gj. */
static void test_three_node_gas_network_matches_hand_matrices(void **state) {
  (void)state;
  ng_net_bus bus;
  memset(&bus, 0, sizeof bus);
  fill_id(bus.id, "b");
  fill_id(bus.subsystem, "E");
  ng_net_generator gen;
  memset(&gen, 0, sizeof gen);
  fill_id(gen.id, "G");
  fill_id(gen.bus, "b");
  gen.inertia = 1;
  gen.damping = 1;
  gen.reactance = 1;
  gen.has_gas = true;
  fill_id(gen.gas_node, "gj");
  gen.gas_intake = 0.5;
  gen.gas_heat_rate = 2;
  ng_net_node nodes[3];
  memset(nodes, 0, sizeof nodes);
  const char *ids[] = {"gw", "gs", "gj"};
  const double heads[] = {10, 8, 6};
  for (int i = 0; i < 3; i++) {
    fill_id(nodes[i].id, ids[i]);
    fill_id(nodes[i].subsystem, "NG");
    nodes[i].kind = (ng_node_kind)i;
    nodes[i].has_head = true;
    nodes[i].head = heads[i];
  }
  nodes[1].has_capacity = true;
  nodes[1].capacity = 3;
  ng_net_pipe pipes[2] = {{"gw", "gs", 0.5, 0}, {"gs", "gj", 0.25, 0}};
  ng_network net;
  memset(&net, 0, sizeof net);
  net.buses = &bus;
  net.n_buses = 1;
  net.generators = &gen;
  net.n_generators = 1;
  net.gas_nodes = nodes;
  net.n_gas_nodes = 3;
  net.gas_pipes = pipes;
  net.n_gas_pipes = 2;
  ng_descriptor d;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_network_assemble(&net, &d, NULL, &err), NG_OK);
  assert_int_equal(d.n, 5); /* delta.G omega.G theta.b head.gs head.gj */
  assert_string_equal(d.states[3].name, "head.gs");
  assert_string_equal(d.states[4].name, "head.gj");
  /* pipe 1: dQ/dh_gs = -0.5 * 8 / 6; pipe 2: dQ/dh_gs = 0.25 * 8 / sqrt(28),
   * dQ/dh_gj = -0.25 * 6 / sqrt(28). Storage: in - out; junction: in - consumer. */
  double s28 = sqrt(28.0);
  double a_ss = -0.5 * 8 / 6 - 0.25 * 8 / s28, a_sj = 0.25 * 6 / s28;
  double a_js = 0.25 * 8 / s28, a_jj = -0.25 * 6 / s28 - 0.5;
  assert_true(d.E[3] == 3 && d.E[4] == 0);
  assert_true(fabs(ng_descriptor_A_at(&d, 3, 3) - a_ss) <= 1e-15);
  assert_true(fabs(ng_descriptor_A_at(&d, 3, 4) - a_sj) <= 1e-15);
  assert_true(fabs(ng_descriptor_A_at(&d, 4, 3) - a_js) <= 1e-15);
  assert_true(fabs(ng_descriptor_A_at(&d, 4, 4) - a_jj) <= 1e-15);
  /* the generator's mechanical power: heat_rate * intake = 1 per unit of junction head */
  assert_true(ng_descriptor_A_at(&d, 1, 4) == 1.0 && ng_descriptor_A_at(&d, 1, 3) == 0);
  /* no power -> gas entries */
  for (size_t j = 0; j < 3; j++)
    assert_true(ng_descriptor_A_at(&d, 3, j) == 0 && ng_descriptor_A_at(&d, 4, j) == 0);
  assert_int_equal(d.n_subsystems, 2);
  assert_string_equal(d.subsystems[1].name, "NG");
  assert_int_equal(d.subsystems[1].infra, NG_INFRA_GAS);
  assert_true(d.states[3].attackable && !d.states[4].attackable);
  ng_descriptor_free(&d);
}

/* Gas: source, storage, two junctions joined by a pipe and a compressor. Heads chosen, demands
 * computed from the nonlinear laws, heads dropped and recovered by the steady-state solve. */
static void test_newton_recovers_known_steady_state(void **state) {
  (void)state;
  ng_net_node nodes[5];
  memset(nodes, 0, sizeof nodes);
  const char *ids[] = {"w", "s", "j1", "j2", "j3"};
  const ng_node_kind kinds[] = {NG_NODE_SOURCE, NG_NODE_STORAGE, NG_NODE_JUNCTION, NG_NODE_JUNCTION,
                                NG_NODE_JUNCTION};
  const double heads[] = {70, 61, 57, 52, 44};
  for (int i = 0; i < 5; i++) {
    fill_id(nodes[i].id, ids[i]);
    fill_id(nodes[i].subsystem, "NG");
    nodes[i].kind = kinds[i];
    nodes[i].has_head = true;
    nodes[i].head = heads[i];
  }
  nodes[1].has_capacity = true;
  nodes[1].capacity = 1;
  ng_net_pipe pipes[4] = {
      {"w", "s", 0.3, 0}, {"s", "j1", 0.2, 0}, {"j1", "j2", 0.1, 0}, {"w", "j3", 0.05, 0}};
  ng_net_compressor comp;
  memset(&comp, 0, sizeof comp);
  fill_id(comp.from, "j2");
  fill_id(comp.to, "j3");
  fill_id(comp.bus, "b");
  comp.power = 1.5;
  comp.k1 = 0.5;
  comp.k2 = 3;
  comp.alpha = 0.3;
  /* demands = inflow - outflow at the chosen heads */
  double q[5];
  q[0] = ng_gas_pipe_flow(0.3, 70, 61, NULL, NULL);
  q[1] = ng_gas_pipe_flow(0.2, 61, 57, NULL, NULL);
  q[2] = ng_gas_pipe_flow(0.1, 57, 52, NULL, NULL);
  q[3] = ng_gas_pipe_flow(0.05, 70, 44, NULL, NULL);
  q[4] = ng_compressor_flow(1.5, 0.5, 3, 0.3, 52, 44, NULL, NULL);
  nodes[2].demand = q[1] - q[2];
  nodes[3].demand = q[2] - q[4];
  nodes[4].demand = q[3] + q[4];
  for (int i = 2; i < 5; i++)
    nodes[i].has_head = false;
  ng_steady_params sp;
  ng_steady_params_init(&sp);
  int it;
  double res;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_network_steady_state(NG_INFRA_GAS, nodes, 5, pipes, 4, &comp, 1, NULL, 0, &sp,
                                           &it, &res, &err),
                   NG_OK);
  for (int i = 2; i < 5; i++) {
    assert_true(nodes[i].has_head);
    assert_true(fabs(nodes[i].head - heads[i]) <= 1e-9 * heads[i]);
  }
  assert_true(it > 0 && it < 30);
  assert_true(res <= 1e-11);

  /* Water: reservoir -> junction -> junction -> tank, default exponent. */
  ng_net_node wn[4];
  memset(wn, 0, sizeof wn);
  const char *wids[] = {"r", "a", "b", "t"};
  const ng_node_kind wk[] = {NG_NODE_SOURCE, NG_NODE_JUNCTION, NG_NODE_JUNCTION, NG_NODE_STORAGE};
  const double wh[] = {40, 37.5, 33.25, 30};
  for (int i = 0; i < 4; i++) {
    fill_id(wn[i].id, wids[i]);
    fill_id(wn[i].subsystem, "W");
    wn[i].kind = wk[i];
    wn[i].head = wh[i];
  }
  const double e = NG_WATER_EXPONENT_DEFAULT;
  ng_net_pipe wp[3] = {{"r", "a", 1.0, e}, {"a", "b", 0.8, e}, {"b", "t", 1.5, e}};
  double f0 = ng_water_pipe_flow(1.0, e, 40, 37.5, NULL, NULL);
  double f1 = ng_water_pipe_flow(0.8, e, 37.5, 33.25, NULL, NULL);
  double f2 = ng_water_pipe_flow(1.5, e, 33.25, 30, NULL, NULL);
  wn[0].has_head = wn[3].has_head = true;
  wn[1].demand = f0 - f1;
  wn[2].demand = f1 - f2;
  ng_error_init(&err);
  assert_int_equal(
      ng_network_steady_state(NG_INFRA_WATER, wn, 4, wp, 3, NULL, 0, NULL, 0, &sp, &it, &res, &err),
      NG_OK);
  assert_true(fabs(wn[1].head - 37.5) <= 1e-9 * 37.5);
  assert_true(fabs(wn[2].head - 33.25) <= 1e-9 * 33.25);
}

static double pump_fn(const double *par, double hf, double ht) {
  return ng_pump_flow(par[0], par[1], par[2], hf, ht, NULL, NULL);
}

/* Q = ((s - (h_to - h_from)) / k)^(1/n) below the shutoff head, 0 beyond it. */
static void test_pump_law_and_derivatives_match_closed_form(void **state) {
  (void)state;
  const double par[] = {50.0, 5.0, 2.0};
  /* lifting 30 of 50: margin 20, Q = (20 / 5)^(1/2) = 2, dQ/dh_from = Q / (n margin) = 0.05 */
  double df, dt;
  double q = ng_pump_flow(50, 5, 2, 10, 40, &df, &dt);
  assert_true(fabs(q - 2.0) <= 1e-15);
  assert_true(fabs(df - 0.05) <= 1e-16 && dt == -df);
  const double pts[][2] = {{10, 40}, {40, 10}, {0, 49}};
  for (size_t i = 0; i < 3; i++) {
    ng_pump_flow(par[0], par[1], par[2], pts[i][0], pts[i][1], &df, &dt);
    check_fd(pump_fn, par, pts[i][0], pts[i][1], df, dt);
  }
  /* beyond the shutoff head: no flow, no slope; at it: an infinite slope for n > 1 */
  assert_true(ng_pump_flow(50, 5, 2, 0, 60, &df, &dt) == 0 && df == 0 && dt == 0);
  ng_pump_flow(50, 5, 2, 0, 50, &df, NULL);
  assert_true(isinf(df));
  ng_pump_flow(50, 5, 1, 0, 50, &df, NULL);
  assert_true(df == 0.2);
}

/* A water node of subsystem W with a given head. */
static void water_node(ng_net_node *v, const char *id, ng_node_kind kind, double head) {
  memset(v, 0, sizeof *v);
  fill_id(v->id, id);
  fill_id(v->subsystem, "W");
  v->kind = kind;
  v->has_head = true;
  v->head = head;
}

static ng_net_pump water_pump(const char *id, const char *from, const char *to, double shutoff,
                              double coefficient, double exponent) {
  ng_net_pump u;
  memset(&u, 0, sizeof u);
  fill_id(u.id, id);
  fill_id(u.from, from);
  fill_id(u.to, to);
  u.shutoff_head = shutoff;
  u.coefficient = coefficient;
  u.exponent = exponent;
  return u;
}

/* Reservoir r (head 10) -> pump -> junction j -> pipe -> reservoir t (head 30), the pump fed by
 * bus b (grid tie). At h_j = 40 the pump lifts 30: Q = 2; the demand is set so that h_j = 40 is
 * the steady state, which the solve recovers, and the assembled rows are the hand derivatives. */
static void test_pump_between_reservoirs_matches_hand_steady_state_and_matrices(void **state) {
  (void)state;
  ng_net_node wn[3];
  water_node(&wn[0], "r", NG_NODE_SOURCE, 10);
  water_node(&wn[1], "j", NG_NODE_JUNCTION, 0);
  water_node(&wn[2], "t", NG_NODE_SOURCE, 30);
  wn[1].has_head = false; /* to be solved */
  const double e = NG_WATER_EXPONENT_DEFAULT;
  ng_net_pipe pipe = {"j", "t", 0.3, e};
  ng_net_pump pump = water_pump("P1", "r", "j", 50, 5, 2);
  double qp = 2.0, qpipe = 0.3 * pow(10.0, e);
  wn[1].demand = qp - qpipe;
  ng_steady_params sp;
  ng_steady_params_init(&sp);
  int it;
  double res;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_network_steady_state(NG_INFRA_WATER, wn, 3, &pipe, 1, NULL, 0, &pump, 1, &sp,
                                           &it, &res, &err),
                   NG_OK);
  assert_true(fabs(wn[1].head - 40) <= 1e-9 * 40);
  assert_true(it > 0 && res <= 1e-12 * (1 + qp));

  /* assembled: states theta.b, head.j; the pump adds -dQ/dh_j = 0.05 / ... to row j */
  ng_net_bus bus;
  memset(&bus, 0, sizeof bus);
  fill_id(bus.id, "b");
  fill_id(bus.subsystem, "E");
  ng_net_tie tie = {"b", 2};
  pump.has_bus = true;
  fill_id(pump.bus, "b");
  pump.power_per_flow = 0.7;
  ng_network net;
  memset(&net, 0, sizeof net);
  net.buses = &bus;
  net.n_buses = 1;
  net.ties = &tie;
  net.n_ties = 1;
  net.water_nodes = wn;
  net.n_water_nodes = 3;
  net.water_pipes = &pipe;
  net.n_water_pipes = 1;
  net.pumps = &pump;
  net.n_pumps = 1;
  ng_descriptor d;
  ng_network_diag diag;
  ng_error_init(&err);
  assert_int_equal(ng_network_assemble(&net, &d, &diag, &err), NG_OK);
  assert_int_equal(d.n, 2);
  assert_string_equal(d.states[1].name, "head.j");
  double dpump = qp / (2 * 20);              /* dQ/dh_from = -dQ/dh_j */
  double dpipe = e * 0.3 * pow(10.0, e - 1); /* dQ_pipe/dh_j */
  assert_true(fabs(ng_descriptor_A_at(&d, 1, 1) - (-dpump - dpipe)) <= 1e-15);
  assert_true(fabs(ng_descriptor_A_at(&d, 0, 1) - 0.7 * dpump) <=
              1e-15); /* load -ppf dQ on theta.b */
  assert_true(ng_descriptor_A_at(&d, 0, 0) == -2);
  assert_true(fabs(diag.max_junction_imbalance) <= 1e-12);
  ng_descriptor_free(&d);
  ng_network_diag_free(&diag);

  /* the operating point must leave the pump a margin below its shutoff head */
  wn[1].head = 60;
  ng_error_init(&err);
  assert_int_equal(ng_network_assemble(&net, &d, NULL, &err), NG_EINVAL);
  assert_string_equal(err.pointer, "/water/pumps/0");
  wn[1].head = 40;
  /* a load without a bus, and an unknown bus, are refused */
  pump.has_bus = false;
  ng_error_init(&err);
  assert_int_equal(ng_network_validate(&net, &err), NG_EINVAL);
  assert_string_equal(err.pointer, "/water/pumps/0/power_per_flow");
  pump.has_bus = true;
  fill_id(pump.bus, "nowhere");
  ng_error_init(&err);
  assert_int_equal(ng_network_validate(&net, &err), NG_ENOTFOUND);
  assert_string_equal(err.pointer, "/water/pumps/0/bus");
}

/* A junction reached only through a pump still has a reference when the pump touches a
 * reservoir; two junctions joined only by a pump, neither touching one, do not. */
static void test_pump_joins_junction_groups(void **state) {
  (void)state;
  ng_net_node wn[3];
  water_node(&wn[0], "j1", NG_NODE_JUNCTION, 10);
  water_node(&wn[1], "j2", NG_NODE_JUNCTION, 11);
  water_node(&wn[2], "r", NG_NODE_SOURCE, 12);
  ng_net_pump pump = water_pump("P", "j1", "j2", 5, 1, 2);
  ng_network net;
  memset(&net, 0, sizeof net);
  net.water_nodes = wn;
  net.n_water_nodes = 3;
  net.pumps = &pump;
  net.n_pumps = 1;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_network_validate(&net, &err), NG_ESINGULAR);
  assert_string_equal(err.pointer, "/water/nodes/0");
  ng_net_pipe pipe = {"j2", "r", 1, 1};
  net.water_pipes = &pipe;
  net.n_water_pipes = 1;
  ng_error_init(&err);
  assert_int_equal(ng_network_validate(&net, &err), NG_OK);
}

/* Decodes the embedded city through the API decoder. */
static void load_city(ng_descriptor *d, json_t **diag, double *nominal) {
  json_t *net = ng_api_example_network("city");
  assert_non_null(net);
  ng_problem p;
  ng_problem_init(&p);
  bool ok = ng_api_decode_components(&p, json_object_get(net, "components"), "/components", d, diag,
                                     nominal);
  if (!ok)
    fprintf(stderr, "city: %s\n", p.detail);
  assert_true(ok);
  ng_problem_clear(&p);
  json_decref(net);
}

static void test_city_has_12_attackable_states_6_subsystems_and_is_stable(void **state) {
  (void)state;
  ng_descriptor d;
  json_t *diag;
  double nominal;
  load_city(&d, &diag, &nominal);
  size_t attackable = 0, power = 0;
  for (size_t i = 0; i < d.n; i++) {
    attackable += d.states[i].attackable;
    power += d.states[i].attackable && d.states[i].infra == NG_INFRA_POWER;
  }
  assert_int_equal(attackable, 12);
  assert_int_equal(power, 8);
  assert_int_equal(d.n_subsystems, 6);
  assert_true(nominal == 100.0);
  /* the junction heads left out of city.json are the round heads make_city.py balanced */
  json_t *im = json_object_get(diag, "imbalances");
  const char *jn[] = {"gj1", "gj2", "wj1", "wj2"};
  const double jh[] = {55, 45, 33, 31};
  size_t found = 0, i;
  json_t *e;
  json_array_foreach(im, i, e) {
    assert_true(fabs(json_real_value(json_object_get(e, "imbalance"))) <= 1e-10);
    for (size_t k = 0; k < 4; k++)
      if (strcmp(json_string_value(json_object_get(e, "node")), jn[k]) == 0) {
        assert_true(fabs(json_real_value(json_object_get(e, "head")) - jh[k]) <= 1e-9 * jh[k]);
        assert_true(json_is_true(json_object_get(e, "solved")));
        found++;
      }
  }
  assert_int_equal(found, 4);
  ng_model m;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_model_init(&m, &d, &err), NG_OK);
  assert_int_equal(m.nd, 12);
  assert_true(m.stable);
  assert_true(m.spectral_abscissa < -0.01);
  ng_model_free(&m);
  json_decref(diag);
  ng_descriptor_free(&d);
}

/* Runs the simulate endpoint on a request text. */
static json_t *simulate(const char *text, int *status) {
  json_t *req = json_loads(text, 0, NULL);
  assert_non_null(req);
  ng_api_config cfg;
  ng_api_config_init(&cfg);
  ng_api_response out;
  ng_api_simulate(req, &cfg, &out);
  json_decref(req);
  *status = out.status;
  return out.body;
}

static void test_simulate_matches_response_sample_on_city(void **state) {
  (void)state;
  int status;
  json_t *body = simulate("{\"network\": {\"example\": \"city\"}, \"attack\": {\"states\": "
                          "[\"head.gs1\", \"head.wt2\"], \"magnitudes\": [1.0, 0.5], \"start_s\": "
                          "1, \"end_s\": 4}, \"horizon_s\": 5, \"samples\": 11, \"outputs\": "
                          "[\"delta.G1\", \"head.gj1\"]}",
                          &status);
  assert_int_equal(status, 200);
  ng_descriptor d;
  load_city(&d, NULL, NULL);
  ng_model m;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_model_init(&m, &d, &err), NG_OK);
  double *u = calloc(d.n, sizeof *u);
  double t[11], *x = calloc(11 * d.n, sizeof *x);
  long gs1 = -1, wt2 = -1, g1 = -1, gj1 = -1;
  for (size_t i = 0; i < d.n; i++) {
    if (!strcmp(d.states[i].name, "head.gs1"))
      gs1 = (long)i;
    if (!strcmp(d.states[i].name, "head.wt2"))
      wt2 = (long)i;
    if (!strcmp(d.states[i].name, "delta.G1"))
      g1 = (long)i;
    if (!strcmp(d.states[i].name, "head.gj1"))
      gj1 = (long)i;
  }
  assert_true(gs1 >= 0 && wt2 >= 0 && g1 >= 0 && gj1 >= 0);
  u[gs1] = 1.0;
  u[wt2] = 0.5;
  for (int k = 0; k < 11; k++)
    t[k] = 0.5 * k;
  assert_int_equal(ng_response_sample(&m, u, 1, 4, t, 11, x, &err), NG_OK);
  json_t *times = json_object_get(body, "times_s");
  json_t *cost = json_object_get(body, "cost_deviation");
  json_t *pct = json_object_get(body, "cost_deviation_percent");
  json_t *states = json_object_get(body, "states");
  assert_int_equal(json_array_size(times), 11);
  double peak = 0;
  for (size_t k = 0; k < 11; k++) {
    double c = 0;
    for (size_t i = 0; i < d.n; i++)
      c += d.states[i].cost_weight * x[k * d.n + i];
    assert_true(fabs(json_real_value(json_array_get(times, k)) - t[k]) <= 1e-15);
    assert_true(fabs(json_real_value(json_array_get(cost, k)) - c) <= 1e-12 * (1 + fabs(c)));
    assert_true(fabs(json_real_value(json_array_get(pct, k)) - c) <= 1e-12 * (1 + fabs(c)));
    double dg =
        json_real_value(json_array_get(json_object_get(json_array_get(states, 0), "values"), k));
    double dj =
        json_real_value(json_array_get(json_object_get(json_array_get(states, 1), "values"), k));
    assert_true(fabs(dg - x[k * d.n + (size_t)g1]) <= 1e-12);
    assert_true(fabs(dj - x[k * d.n + (size_t)gj1]) <= 1e-12);
    if (fabs(c) > peak)
      peak = fabs(c);
  }
  /* the gas and water attacks move the power cost, nothing before the attack starts */
  assert_true(fabs(json_real_value(json_array_get(cost, 1))) <= 1e-12);
  assert_true(peak > 0.05);
  free(u);
  free(x);
  ng_model_free(&m);
  ng_descriptor_free(&d);
  json_decref(body);
}

/* One water tank between two reservoirs (linear pipes, e = 1): R h' = -(c1 + c2) h + v, so
 * h(t) = v / a (1 - exp(-a (t - t_on) / R)) on the attack, then decays as exp(-a (t - t_off) / R).
 */
static void test_simulate_scalar_tank_matches_closed_form(void **state) {
  (void)state;
  int status;
  json_t *body = simulate(
      "{\"network\": {\"components\": {\"power\": {\"buses\": [], \"generators\": []}, \"water\": "
      "{\"nodes\": [{\"id\": \"r1\", \"kind\": \"reservoir\", \"head\": 10, \"subsystem\": \"W\"}, "
      "{\"id\": \"t\", \"kind\": \"tank\", \"head\": 6, \"capacity\": 2, \"subsystem\": \"W\"}, "
      "{\"id\": \"r2\", \"kind\": \"reservoir\", \"head\": 1, \"subsystem\": \"W\"}], \"pipes\": "
      "[{\"from\": \"r1\", \"to\": \"t\", \"coefficient\": 0.5, \"exponent\": 1}, {\"from\": "
      "\"t\", \"to\": \"r2\", \"coefficient\": 0.25, \"exponent\": 1}]}}}, \"attack\": "
      "{\"states\": [\"head.t\"], \"magnitude\": 3, \"start_s\": 0.5, \"end_s\": 2}, "
      "\"horizon_s\": 4, \"step_s\": 0.25}",
      &status);
  assert_int_equal(status, 200);
  json_t *times = json_object_get(body, "times_s");
  json_t *vals = json_object_get(json_array_get(json_object_get(body, "states"), 0), "values");
  assert_int_equal(json_array_size(times), 17);
  double a = 0.75, R = 2, v = 3;
  for (size_t k = 0; k < 17; k++) {
    double t = 0.25 * (double)k, ref;
    if (t < 0.5)
      ref = 0;
    else if (t < 2)
      ref = v / a * (1 - exp(-a * (t - 0.5) / R));
    else
      ref = v / a * (1 - exp(-a * 1.5 / R)) * exp(-a * (t - 2) / R);
    double got = json_real_value(json_array_get(vals, k));
    assert_true(fabs(got - ref) <= 1e-12 * (1 + fabs(ref)));
  }
  /* no generator: the cost deviation is identically zero, and no nominal cost: no percent */
  assert_true(json_real_value(json_array_get(json_object_get(body, "cost_deviation"), 8)) == 0);
  assert_null(json_object_get(body, "cost_deviation_percent"));
  json_decref(body);
}

static void test_simulate_refuses_too_many_samples(void **state) {
  (void)state;
  int status;
  json_t *body = simulate("{\"network\": {\"example\": \"city\"}, \"attack\": {\"states\": "
                          "[\"head.gs1\"]}, \"horizon_s\": 100, \"step_s\": 1e-4}",
                          &status);
  assert_int_equal(status, 422);
  json_t *e = json_array_get(json_object_get(body, "errors"), 0);
  assert_string_equal(json_string_value(json_object_get(e, "pointer")), "/step_s");
  json_decref(body);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_gas_pipe_derivatives_match_central_differences),
      cmocka_unit_test(test_compressor_derivatives_match_central_differences),
      cmocka_unit_test(test_compressor_flow_runs_from_suction_to_discharge_whatever_the_heads),
      cmocka_unit_test(test_water_pipe_derivatives_match_central_differences),
      cmocka_unit_test(test_two_bus_power_network_matches_hand_matrices),
      cmocka_unit_test(test_three_node_gas_network_matches_hand_matrices),
      cmocka_unit_test(test_newton_recovers_known_steady_state),
      cmocka_unit_test(test_pump_law_and_derivatives_match_closed_form),
      cmocka_unit_test(test_pump_between_reservoirs_matches_hand_steady_state_and_matrices),
      cmocka_unit_test(test_pump_joins_junction_groups),
      cmocka_unit_test(test_city_has_12_attackable_states_6_subsystems_and_is_stable),
      cmocka_unit_test(test_simulate_matches_response_sample_on_city),
      cmocka_unit_test(test_simulate_scalar_tank_matches_closed_form),
      cmocka_unit_test(test_simulate_refuses_too_many_samples),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
