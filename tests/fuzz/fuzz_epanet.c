/* fuzz_epanet.c: the libFuzzer entry point for the EPANET .inp reader (core/io/epanet.c) and its
 * translation into water components (core/io/water.c): any bytes are read; a success must give
 * a struct whose every index is in range, and a failure an error with a message and a zeroed
 * struct; a network read is translated, which must give an operating point for every node and
 * link and a valid network, or an error with its message. A violation aborts so that libFuzzer
 * keeps the input. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/epanet.h"
#include "io/water.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void violated(const char *what) {
  fprintf(stderr, "fuzz_epanet: %s\n", what);
  abort();
}

static void check_node(const ng_epanet_network *net, ng_epanet_node_ref ref) {
  size_t n = ref.kind == NG_EPANET_JUNCTION    ? net->n_junctions
             : ref.kind == NG_EPANET_RESERVOIR ? net->n_reservoirs
             : ref.kind == NG_EPANET_TANK      ? net->n_tanks
                                               : 0;
  if (ref.index >= n)
    violated("a link names a node out of range");
}

static void check_index(long i, size_t n, const char *what) {
  if (i < -1 || (i >= 0 && (size_t)i >= n))
    violated(what);
}

static void check_network(const ng_epanet_network *net) {
  size_t demands = 0;
  for (size_t i = 0; i < net->n_junctions; i++) {
    const ng_epanet_junction *j = &net->junctions[i];
    if (j->first_demand != demands || j->n_demands == 0)
      violated("demand categories do not partition by junction");
    demands += j->n_demands;
    if (strlen(j->id) == 0 || strlen(j->id) > NG_EPANET_ID_MAX)
      violated("junction id length");
  }
  if (demands != net->n_demands)
    violated("demand count");
  for (size_t i = 0; i < net->n_demands; i++)
    check_index(net->demands[i].pattern, net->n_patterns, "demand pattern out of range");
  for (size_t i = 0; i < net->n_reservoirs; i++)
    check_index(net->reservoirs[i].pattern, net->n_patterns, "reservoir pattern out of range");
  for (size_t i = 0; i < net->n_tanks; i++)
    check_index(net->tanks[i].volume_curve, net->n_curves, "tank curve out of range");
  for (size_t i = 0; i < net->n_pipes; i++) {
    check_node(net, net->pipes[i].node1);
    check_node(net, net->pipes[i].node2);
    if (!(net->pipes[i].length_m > 0.0 && net->pipes[i].diameter_m > 0.0))
      violated("pipe length or diameter not positive");
  }
  for (size_t i = 0; i < net->n_pumps; i++) {
    check_node(net, net->pumps[i].node1);
    check_node(net, net->pumps[i].node2);
    check_index(net->pumps[i].head_curve, net->n_curves, "pump curve out of range");
    check_index(net->pumps[i].pattern, net->n_patterns, "pump pattern out of range");
    if (net->pumps[i].head_curve < 0 && !(net->pumps[i].power_w > 0.0))
      violated("a pump with neither curve nor power");
  }
  for (size_t i = 0; i < net->n_valves; i++) {
    check_node(net, net->valves[i].node1);
    check_node(net, net->valves[i].node2);
    check_index(net->valves[i].curve, net->n_curves, "valve curve out of range");
    if ((net->valves[i].type == NG_EPANET_GPV) != (net->valves[i].curve >= 0))
      violated("a GPV without its curve, or another valve with one");
  }
  for (size_t i = 0; i < net->n_patterns; i++)
    if (net->patterns[i].n == 0)
      violated("an empty pattern");
  for (size_t i = 0; i < net->n_curves; i++)
    for (size_t k = 1; k < net->curves[i].n; k++)
      if (!(net->curves[i].x[k] > net->curves[i].x[k - 1]))
        violated("curve x not increasing");
  check_index(net->default_pattern, net->n_patterns, "default pattern out of range");
  if (net->pattern_step_s <= 0)
    violated("pattern step not positive");
  if (net->n_reservoirs + net->n_tanks == 0)
    violated("no fixed-head node");

  double *demand = calloc(net->n_junctions + 1, sizeof *demand);
  double *head = calloc(net->n_reservoirs + 1, sizeof *head);
  if (demand && head && ng_epanet_state_at_zero(net, demand, head, NULL) != NG_OK)
    violated("state at zero failed on a network read");
  free(demand);
  free(head);
}

/* The translation of a network read: its operating point covers every node and link, its
 * network is valid, and a failure carries its message. */
static void check_translation(const ng_epanet_network *net) {
  ng_import im;
  ng_import_init(&im);
  ng_import_params p;
  ng_import_params_init(&p);
  ng_error err;
  ng_error_init(&err);
  int rc = ng_import_water(&im, net, &p, &err);
  if (rc == NG_OK) {
    if (im.n_water_heads != net->n_junctions + net->n_reservoirs + net->n_tanks ||
        im.n_water_flows != net->n_pipes + net->n_pumps + net->n_valves)
      violated("an operating point without every node and link");
    for (size_t i = 0; i < im.n_water_heads; i++)
      if (!isfinite(im.water_heads[i].value))
        violated("a head that is not finite");
    for (size_t i = 0; i < im.n_water_flows; i++)
      if (!isfinite(im.water_flows[i].value))
        violated("a flow that is not finite");
    ng_error verr;
    ng_error_init(&verr);
    if (ng_network_validate(&im.net, &verr) != NG_OK)
      violated("a translated network that is not valid");
  } else if (err.code != rc || err.message[0] == '\0') {
    violated("a failed translation without its error");
  }
  ng_import_free(&im);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  ng_epanet_network net;
  ng_io_warnings warnings = {0};
  ng_error err;
  ng_error_init(&err);
  int rc = ng_epanet_read(&net, (const char *)data, size, &warnings, &err);
  if (rc == NG_OK) {
    if (err.code != NG_OK)
      violated("success with an error set");
    check_network(&net);
    check_translation(&net);
  } else {
    if (err.code != rc || err.message[0] == '\0')
      violated("a failure without its error");
    if (rc == NG_EINVAL && (err.line < 0 || (size_t)err.line > size + 1))
      violated("an error line beyond the text");
    if (net.n_junctions || net.junctions || net.n_pipes || net.pipes || net.controls)
      violated("a failed read left memory in the struct");
  }
  for (size_t i = 0; i < warnings.n; i++)
    if (warnings.items[i].line < 0 || (size_t)warnings.items[i].line > size + 1)
      violated("a warning line beyond the text");
  ng_epanet_free(&net);
  ng_io_warnings_free(&warnings);
  return 0;
}
