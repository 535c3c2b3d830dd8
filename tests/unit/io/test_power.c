/* test_power.c: the power translation of MATPOWER cases (with and without dynamics), each rule
 * against a hand computation from the file's numbers, and the DC power flow against Kirchhoff's
 * current law at every bus. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/clock.h"
#include "datafile.h"
#include "io/dyr.h"
#include "io/power.h"
#include "model/descriptor.h"
#include "model/network.h"

static const double pi = 3.14159265358979323846;

typedef struct fixture {
  ng_matpower_case mp;
  ng_dyr dyr;
  ng_import im;
  ng_import_params p;
} fixture;

static void load_case(fixture *f, const char *relpath) {
  size_t len;
  char *text = ng_test_read_data(relpath, &len);
  assert_non_null(text);
  ng_error err;
  ng_error_init(&err);
  memset(&f->mp, 0, sizeof f->mp);
  if (ng_matpower_parse(text, len, &f->mp, NULL, &err) != NG_OK)
    fail_msg("%s:%ld: %s", relpath, err.line, err.message);
  free(text);
}

static void load_dyr(fixture *f, const char *relpath) {
  size_t len;
  char *text = ng_test_read_data(relpath, &len);
  assert_non_null(text);
  ng_error err;
  ng_error_init(&err);
  if (ng_dyr_read(text, len, &f->dyr, NULL, &err) != NG_OK)
    fail_msg("%s:%ld: %s", relpath, err.line, err.message);
  free(text);
}

static void translate(fixture *f, bool with_dyr) {
  ng_error err;
  ng_error_init(&err);
  ng_import_init(&f->im);
  int rc = ng_import_power(&f->im, &f->mp, with_dyr ? &f->dyr : NULL, &f->p, &err);
  if (rc != NG_OK)
    fail_msg("ng_import_power: %s (line %ld)", err.message, err.line);
}

static void release(fixture *f) {
  ng_import_free(&f->im);
  ng_matpower_free(&f->mp);
  ng_dyr_free(&f->dyr);
}

static const ng_import_derived *derived(const ng_import *im, const char *path) {
  for (size_t i = 0; i < im->n_derived; i++)
    if (strcmp(im->derived[i].path, path) == 0)
      return &im->derived[i];
  return NULL;
}

/* case9 with its GENROU data: H = 23.64 s, X'd = 0.0608 pu for machine 1 on MBASE 100 = baseMVA
 * (case9.m line 43, case9.dyr); gencost row 1 is 0.11 P^2 + 5 P + 150 at PG = 72.3 MW. */
static void test_power_case9_machines_and_costs_follow_the_rules(void **state) {
  (void)state;
  fixture f;
  memset(&f, 0, sizeof f);
  ng_import_params_init(&f.p);
  load_case(&f, "networks/power/case9.m");
  load_dyr(&f, "networks/power/case9.dyr");
  translate(&f, true);
  const ng_network *net = &f.im.net;
  assert_int_equal(net->n_buses, 9);
  assert_int_equal(net->n_generators, 3);
  assert_int_equal(net->n_lines, 9);
  assert_string_equal(net->generators[0].id, "gen-1");
  assert_string_equal(net->generators[0].bus, "bus-1");
  double omega_s = 2 * pi * 60;
  assert_float_equal(net->generators[0].inertia, 2 * 23.64 / omega_s, 1e-15);
  assert_float_equal(net->generators[1].inertia, 2 * 6.40 / omega_s, 1e-15);
  assert_float_equal(net->generators[0].reactance, 0.0608, 1e-15);
  assert_float_equal(net->generators[2].reactance, 0.1813, 1e-15);
  assert_float_equal(net->generators[0].damping, 0.0, 0.0); /* D = 0 in case9.dyr */
  double mc1 = 2 * 0.11 * 72.3 + 5;
  assert_float_equal(net->generators[0].cost_angle, mc1 * 100 / 0.0608, 1e-9);
  double nominal = (0.11 * 72.3 * 72.3 + 5 * 72.3 + 150) + (0.085 * 163 * 163 + 1.2 * 163 + 600) +
                   (0.1225 * 85 * 85 + 1 * 85 + 335);
  assert_float_equal(net->nominal_cost, nominal, 1e-9 * nominal);
  /* Branch 1-4 of case9.m (line 50): x = 0.0576, no tap. */
  assert_string_equal(net->lines[0].from, "bus-1");
  assert_string_equal(net->lines[0].to, "bus-4");
  assert_float_equal(net->lines[0].susceptance, 1 / 0.0576, 1e-12);
  const ng_import_derived *d = derived(&f.im, "/power/generators/0/inertia");
  assert_non_null(d);
  assert_non_null(strstr(d->rule, "dynamics file"));
  /* every bus belongs to case9's one area */
  for (size_t i = 0; i < net->n_buses; i++)
    assert_string_equal(net->buses[i].subsystem, "power-area-1");
  release(&f);
}

/* Without dynamics the stated defaults apply, converted from the machine base. */
static void test_power_defaults_apply_on_the_machine_base(void **state) {
  (void)state;
  fixture f;
  memset(&f, 0, sizeof f);
  ng_import_params_init(&f.p);
  f.p.inertia_h_s = 4.0;
  f.p.transient_reactance_pu = 0.25;
  f.p.frequency_hz = 50.0;
  load_case(&f, "networks/power/case14.m");
  translate(&f, false);
  const ng_network *net = &f.im.net;
  /* case14 generator 1: MBASE 100 on baseMVA 100 */
  assert_float_equal(net->generators[0].inertia, 2 * 4.0 / (2 * pi * 50), 1e-15);
  assert_float_equal(net->generators[0].reactance, 0.25, 1e-15);
  const ng_import_derived *d = derived(&f.im, "/power/generators/0/inertia");
  assert_non_null(d);
  assert_non_null(strstr(d->rule, "by default"));
  release(&f);
}

/* The DC power flow: the reference bus at its VA, and at every bus the injection equals the sum
 * of the branch flows leaving it (Kirchhoff), on case9, case14 and case118. */
static void check_dc_power_flow(const char *relpath) {
  fixture f;
  memset(&f, 0, sizeof f);
  ng_import_params_init(&f.p);
  load_case(&f, relpath);
  translate(&f, false);
  const ng_matpower_case *mp = &f.mp;
  assert_int_equal(f.im.n_bus_angles, f.im.net.n_buses);
  double va_ref = mp->bus[mp->ref_bus].va * pi / 180;
  char id[32];
  snprintf(id, sizeof id, "%ld", mp->bus[mp->ref_bus].id);
  bool found = false;
  for (size_t i = 0; i < f.im.n_bus_angles; i++)
    if (strcmp(f.im.bus_angles[i].id, id) == 0) {
      assert_float_equal(f.im.bus_angles[i].angle_rad, va_ref, 1e-15);
      found = true;
    }
  assert_true(found);
  double total_load = 0;
  for (size_t i = 0; i < mp->n_bus; i++) {
    if (mp->bus[i].type == NG_MATPOWER_ISOLATED || i == mp->ref_bus)
      continue;
    double inj = -mp->bus[i].pd - mp->bus[i].gs;
    total_load += mp->bus[i].pd;
    for (size_t g = 0; g < mp->n_gen; g++)
      if (mp->gen[g].bus == mp->bus[i].id && mp->gen[g].status > 0)
        inj += mp->gen[g].pg;
    double out = 0;
    snprintf(id, sizeof id, "%ld", mp->bus[i].id);
    for (size_t l = 0; l < f.im.n_branch_flows; l++) {
      if (strcmp(f.im.branch_flows[l].from, id) == 0)
        out += f.im.branch_flows[l].flow_mw;
      if (strcmp(f.im.branch_flows[l].to, id) == 0)
        out -= f.im.branch_flows[l].flow_mw;
    }
    /* phase shifters inject b * shift at both ends; none in these cases */
    assert_float_equal(out, inj, 1e-9 * (1 + total_load));
  }
  release(&f);
}

static void test_power_dc_power_flow_meets_kirchhoff_at_every_bus(void **state) {
  (void)state;
  check_dc_power_flow("networks/power/case9.m");
  check_dc_power_flow("networks/power/case14.m");
  check_dc_power_flow("networks/power/case118.m");
}

/* The translated network assembles: 2 G + B states, the generators' delta and omega
 * attackable, and the model of case118 (54 generators, 118 buses) within today's limit. */
static void test_power_case118_assembles_to_its_state_count(void **state) {
  (void)state;
  fixture f;
  memset(&f, 0, sizeof f);
  ng_import_params_init(&f.p);
  load_case(&f, "networks/power/case118.m");
  translate(&f, false);
  ng_descriptor d;
  ng_error err;
  ng_error_init(&err);
  int rc = ng_network_assemble(&f.im.net, &d, NULL, &err);
  if (rc != NG_OK)
    fail_msg("assemble: %s at %s", err.message, err.pointer);
  assert_int_equal(d.n, 2 * 54 + 118);
  assert_string_equal(d.states[0].name, "delta.gen-1");
  assert_true(d.states[0].attackable);
  assert_false(d.states[2 * 54].attackable); /* theta.bus-1 */
  ng_descriptor_free(&d);
  release(&f);
}

/* ACTIVSg2000: 2000 buses in 8 areas; zones give 28 subsystems; the translation (with its dense
 * DC power flow) is timed. */
static void test_power_activsg2000_translates_by_area_and_zone(void **state) {
  (void)state;
  fixture f;
  memset(&f, 0, sizeof f);
  ng_import_params_init(&f.p);
  load_case(&f, "networks/power/case_ACTIVSg2000.m");
  double t0 = ng_clock_s();
  translate(&f, false);
  double t1 = ng_clock_s();
  assert_int_equal(f.im.net.n_buses, 2000);
  size_t areas = 0;
  for (size_t i = 0; i < f.im.net.n_buses; i++) {
    bool seen = false;
    for (size_t j = 0; j < i && !seen; j++)
      seen = strcmp(f.im.net.buses[j].subsystem, f.im.net.buses[i].subsystem) == 0;
    areas += !seen;
  }
  assert_int_equal(areas, 8);
  printf("ACTIVSg2000 power translation with DC power flow: %.3f s\n", t1 - t0);
  ng_import_free(&f.im);
  f.p.power.by = NG_SUBSYSTEMS_ZONE;
  translate(&f, false);
  size_t zones = 0;
  for (size_t i = 0; i < f.im.net.n_buses; i++) {
    bool seen = false;
    for (size_t j = 0; j < i && !seen; j++)
      seen = strcmp(f.im.net.buses[j].subsystem, f.im.net.buses[i].subsystem) == 0;
    zones += !seen;
  }
  assert_int_equal(zones, 28);
  release(&f);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_power_case9_machines_and_costs_follow_the_rules),
      cmocka_unit_test(test_power_defaults_apply_on_the_machine_base),
      cmocka_unit_test(test_power_dc_power_flow_meets_kirchhoff_at_every_bus),
      cmocka_unit_test(test_power_case118_assembles_to_its_state_count),
      cmocka_unit_test(test_power_activsg2000_translates_by_area_and_zone),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
