/* import.c: the result of an import (owned network arrays, derived quantities, sources, warnings,
 * operating points) and its defaults. */
#include "io/import.h"

#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/alloc.h"
#include "io/partition.h"

void ng_import_params_init(ng_import_params *p) {
  memset(p, 0, sizeof *p);
  p->power.by = NG_SUBSYSTEMS_AREA;
  p->gas.by = NG_SUBSYSTEMS_ONE;
  p->water.by = NG_SUBSYSTEMS_ONE;
  p->power.parts = p->gas.parts = p->water.parts = 1;
  p->frequency_hz = 60.0;
  p->inertia_h_s = 5.0;
  p->damping_pu = 2.0;
  p->transient_reactance_pu = 0.3;
  p->water_efficiency = 0.75;
}

void ng_import_init(ng_import *im) {
  memset(im, 0, sizeof *im);
}

void ng_import_free(ng_import *im) {
  if (!im)
    return;
  ng_network_free(&im->net);
  free(im->derived);
  free(im->sources);
  free(im->warnings);
  free(im->gen_pg_mw);
  free(im->bus_angles);
  free(im->branch_flows);
  free(im->gas_pressures);
  free(im->water_heads);
  free(im->water_flows);
  memset(im, 0, sizeof *im);
}

/* Makes room for one more element of size bytes in *items (n used, *cap allocated), zeroing it;
 * returns it, or NULL when out of memory (the list unchanged). */
static void *grow(void **items, size_t *n, size_t *cap, size_t size) {
  if (*n == *cap) {
    size_t next = *cap ? 2 * *cap : 16, bytes;
    if (!ng_size_mul(next, size, &bytes))
      return NULL;
    void *p = realloc(*items, bytes);
    if (!p)
      return NULL;
    *items = p;
    *cap = next;
  }
  char *slot = (char *)*items + *n * size;
  memset(slot, 0, size);
  (*n)++;
  return slot;
}

static void *add(void **items, size_t *n, size_t *cap, size_t size, ng_error *err, const char *what,
                 size_t *index) {
  void *slot = grow(items, n, cap, size);
  if (!slot) {
    ng_error_set(err, NG_ENOMEM, "", "out of memory for the imported %s", what);
    return NULL;
  }
  if (index)
    *index = *n - 1;
  return slot;
}

int ng_import_derive(ng_import *im, ng_error *err, const char *path, double value,
                     const char *rule_fmt, ...) {
  ng_import_derived *d = add((void **)&im->derived, &im->n_derived, &im->cap_derived, sizeof *d,
                             err, "derived quantities", NULL);
  if (!d)
    return NG_ENOMEM;
  snprintf(d->path, sizeof d->path, "%s", path);
  d->value = value;
  va_list ap;
  va_start(ap, rule_fmt);
  vsnprintf(d->rule, sizeof d->rule, rule_fmt, ap);
  va_end(ap);
  return NG_OK;
}

int ng_import_source_add(ng_import *im, ng_error *err, const char *component, const char *file,
                         const char *table, const char *id, long line) {
  ng_import_source *s =
      add((void **)&im->sources, &im->n_sources, &im->cap_sources, sizeof *s, err, "sources", NULL);
  if (!s)
    return NG_ENOMEM;
  snprintf(s->component, sizeof s->component, "%s", component);
  snprintf(s->file, sizeof s->file, "%s", file);
  snprintf(s->table, sizeof s->table, "%s", table);
  snprintf(s->id, sizeof s->id, "%s", id);
  s->line = line;
  return NG_OK;
}

/* Appends a warning from a va_list (the message formatted into place). */
#if defined(__GNUC__)
__attribute__((format(printf, 5, 0)))
#endif
static int
warn_v(ng_import *im, ng_error *err, const char *file, long line, const char *fmt, va_list ap) {
  if (im->n_warnings >= NG_IO_WARNINGS_KEPT) {
    ng_import_warning *last = &im->warnings[im->n_warnings - 1];
    snprintf(last->message, sizeof last->message, "further warnings were dropped (more than %d)",
             NG_IO_WARNINGS_KEPT - 1);
    last->line = 0;
    return NG_OK;
  }
  ng_import_warning *w = add((void **)&im->warnings, &im->n_warnings, &im->cap_warnings, sizeof *w,
                             err, "warnings", NULL);
  if (!w)
    return NG_ENOMEM;
  snprintf(w->file, sizeof w->file, "%s", file);
  w->line = line;
  vsnprintf(w->message, sizeof w->message, fmt, ap);
  return NG_OK;
}

int ng_import_warn(ng_import *im, ng_error *err, const char *file, long line, const char *fmt,
                   ...) {
  va_list ap;
  va_start(ap, fmt);
  int rc = warn_v(im, err, file, line, fmt, ap);
  va_end(ap);
  return rc;
}

int ng_import_take_warnings(ng_import *im, ng_error *err, const char *file,
                            const ng_io_warnings *w) {
  for (size_t i = 0; i < w->n; i++) {
    int rc = ng_import_warn(im, err, file, w->items[i].line, "%s", w->items[i].message);
    if (rc != NG_OK)
      return rc;
  }
  return NG_OK;
}

#define NG_IMPORT_ADDER(type, fn, list, count, cap, what)                                          \
  type *fn(ng_import *im, ng_error *err, size_t *index) {                                          \
    return add((void **)&im->net.list, &im->net.count, &im->cap, sizeof(type), err, what, index);  \
  }

NG_IMPORT_ADDER(ng_net_bus, ng_import_add_bus, buses, n_buses, cap_buses, "buses")
NG_IMPORT_ADDER(ng_net_generator, ng_import_add_generator, generators, n_generators, cap_generators,
                "generators")
NG_IMPORT_ADDER(ng_net_line, ng_import_add_line, lines, n_lines, cap_lines, "lines")
NG_IMPORT_ADDER(ng_net_node, ng_import_add_gas_node, gas_nodes, n_gas_nodes, cap_gas_nodes,
                "gas nodes")
NG_IMPORT_ADDER(ng_net_pipe, ng_import_add_gas_pipe, gas_pipes, n_gas_pipes, cap_gas_pipes,
                "gas pipes")
NG_IMPORT_ADDER(ng_net_compressor, ng_import_add_compressor, compressors, n_compressors,
                cap_compressors, "compressors")
NG_IMPORT_ADDER(ng_net_node, ng_import_add_water_node, water_nodes, n_water_nodes, cap_water_nodes,
                "water nodes")
NG_IMPORT_ADDER(ng_net_pipe, ng_import_add_water_pipe, water_pipes, n_water_pipes, cap_water_pipes,
                "water pipes")
NG_IMPORT_ADDER(ng_net_plant, ng_import_add_plant, plants, n_plants, cap_plants, "treatment plants")

/* Index in im->net of the bus (power) or node with that id, or SIZE_MAX. */
static size_t node_index(const ng_import *im, ng_infra infra, const char *id) {
  const ng_network *net = &im->net;
  if (infra == NG_INFRA_POWER) {
    for (size_t i = 0; i < net->n_buses; i++)
      if (strcmp(net->buses[i].id, id) == 0)
        return i;
    return SIZE_MAX;
  }
  const ng_net_node *nodes = infra == NG_INFRA_GAS ? net->gas_nodes : net->water_nodes;
  size_t n = infra == NG_INFRA_GAS ? net->n_gas_nodes : net->n_water_nodes;
  for (size_t i = 0; i < n; i++)
    if (strcmp(nodes[i].id, id) == 0)
      return i;
  return SIZE_MAX;
}

int ng_import_partition(ng_import *im, ng_infra infra, size_t parts, ng_error *err) {
  ng_network *net = &im->net;
  size_t n = infra == NG_INFRA_POWER ? net->n_buses
             : infra == NG_INFRA_GAS ? net->n_gas_nodes
                                     : net->n_water_nodes;
  if (n == 0)
    return NG_OK;
  if (parts > n)
    return ng_error_set(err, NG_EINVAL, "/parts", "%zu parts asked of a %s network of %zu nodes",
                        parts, ng_infra_name(infra), n);
  size_t m = infra == NG_INFRA_POWER ? net->n_lines
             : infra == NG_INFRA_GAS ? net->n_gas_pipes + net->n_compressors
                                     : net->n_water_pipes;
  size_t *edges = ng_calloc(2 * (m ? m : 1), sizeof *edges);
  size_t *part = ng_calloc(n, sizeof *part);
  int rc = NG_OK;
  if (!edges || !part) {
    rc = ng_error_set(err, NG_ENOMEM, "", "out of memory partitioning %zu nodes", n);
    goto done;
  }
  size_t k = 0;
  for (size_t e = 0; e < m; e++) {
    const char *from, *to;
    if (infra == NG_INFRA_POWER) {
      from = net->lines[e].from;
      to = net->lines[e].to;
    } else if (infra == NG_INFRA_GAS && e < net->n_gas_pipes) {
      from = net->gas_pipes[e].from;
      to = net->gas_pipes[e].to;
    } else if (infra == NG_INFRA_GAS) {
      from = net->compressors[e - net->n_gas_pipes].from;
      to = net->compressors[e - net->n_gas_pipes].to;
    } else {
      from = net->water_pipes[e].from;
      to = net->water_pipes[e].to;
    }
    size_t a = node_index(im, infra, from), b = node_index(im, infra, to);
    if (a == SIZE_MAX || b == SIZE_MAX)
      continue;
    edges[2 * k] = a;
    edges[2 * k + 1] = b;
    k++;
  }
  ng_partition_params pp;
  ng_partition_params_init(&pp);
  long long cut;
  rc = ng_partition_graph(n, edges, k, NULL, parts, &pp, part, &cut, err);
  if (rc != NG_OK)
    goto done;
  for (size_t i = 0; i < n; i++) {
    char *sub = infra == NG_INFRA_POWER ? net->buses[i].subsystem
                : infra == NG_INFRA_GAS ? net->gas_nodes[i].subsystem
                                        : net->water_nodes[i].subsystem;
    snprintf(sub, NG_NAME_MAX, "%s-part-%zu", ng_infra_name(infra), part[i] + 1);
  }
done:
  free(edges);
  free(part);
  return rc;
}
NG_IMPORT_ADDER(ng_net_pump, ng_import_add_pump, pumps, n_pumps, cap_pumps, "pumps")
