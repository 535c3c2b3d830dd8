/* import.h: the translation of the standard files of each field into one component network:
 * what every translator fills (the network, the derived quantities with their rules, warnings,
 * the operating points) and the parameters a request may set. The rules themselves are written,
 * with units, in docs/modelling.md; each translator lives in its own file (io/power.h,
 * io/gas.h, io/water.h, io/links.h). */
#ifndef NG_IO_IMPORT_H
#define NG_IO_IMPORT_H

#include <stdbool.h>
#include <stddef.h>

#include "base/error.h"
#include "io/text.h"
#include "model/network.h"

#define NG_IMPORT_RULE_MAX 200
#define NG_IMPORT_SOURCE_ID_MAX 40

/* How the states of one infrastructure are grouped into the defender's subsystems. */
typedef enum ng_subsystem_rule {
  NG_SUBSYSTEMS_AREA = 0,  /* MATPOWER bus area (power only) */
  NG_SUBSYSTEMS_ZONE = 1,  /* MATPOWER loss zone (power only) */
  NG_SUBSYSTEMS_PARTS = 2, /* `parts` parts of the network graph with the fewest cut edges */
  NG_SUBSYSTEMS_ONE = 3    /* one subsystem for the whole infrastructure */
} ng_subsystem_rule;

typedef struct ng_subsystem_spec {
  ng_subsystem_rule by;
  int parts; /* NG_SUBSYSTEMS_PARTS: >= 1 */
} ng_subsystem_spec;

/* Defaults of the translation (docs/modelling.md states each with its rule); fill with
 * ng_import_params_init. Units in the names; per-unit values on the machine base. */
typedef struct ng_import_params {
  ng_subsystem_spec power, gas, water;
  double frequency_hz;           /* system frequency, 60 */
  double inertia_h_s;            /* machine H without dynamics data, 5 s on the machine base */
  double damping_pu;             /* machine D without dynamics data, 2 pu on the machine base */
  double transient_reactance_pu; /* machine X'd without dynamics data, 0.3 pu */
  double water_efficiency;       /* wire-to-water efficiency of pumps without one, 0.75 */
  double deadline_s;             /* absolute deadline (base/clock.h), 0: none */
} ng_import_params;

void ng_import_params_init(ng_import_params *p);

/* A quantity the translation derived or defaulted: the JSON pointer of the component field it
 * became ("/power/generators/3/inertia"), its value and the rule, with units, that gave it. */
typedef struct ng_import_derived {
  char path[NG_POINTER_MAX];
  double value;
  char rule[NG_IMPORT_RULE_MAX];
} ng_import_derived;

/* Where a component came from: the file ("power", "dynamics", "gas", "water", "links"), its table
 * or section ("bus", "junction", "JUNCTIONS"), the file's own id and the 1-based line. */
typedef struct ng_import_source {
  char component[NG_POINTER_MAX]; /* "/power/buses/0" */
  char file[12];
  char table[24];
  char id[NG_IMPORT_SOURCE_ID_MAX];
  long line;
} ng_import_source;

/* A warning with the file it concerns. */
typedef struct ng_import_warning {
  char file[12];
  long line;
  char message[NG_IO_WARNING_MAX];
} ng_import_warning;

/* Operating point of the power system: the DC power flow (SI where a unit applies). */
typedef struct ng_import_bus_angle {
  char id[NG_IMPORT_SOURCE_ID_MAX];
  double angle_rad;
} ng_import_bus_angle;

typedef struct ng_import_branch_flow {
  char from[NG_IMPORT_SOURCE_ID_MAX], to[NG_IMPORT_SOURCE_ID_MAX];
  double flow_mw;
} ng_import_branch_flow;

/* A node value of the gas or water operating point (pressure in Pa, head in m). */
typedef struct ng_import_node_value {
  char id[NG_IMPORT_SOURCE_ID_MAX];
  double value;
} ng_import_node_value;

/* Everything an import produced. The network's arrays are owned here (ng_import_free), grown by
 * the ng_import_add_* helpers. Zero-initialise with ng_import_init. */
typedef struct ng_import {
  ng_network net;
  size_t cap_buses, cap_generators, cap_lines, cap_gas_nodes, cap_gas_pipes, cap_compressors,
      cap_water_nodes, cap_water_pipes, cap_plants, cap_pumps;
  ng_import_derived *derived;
  size_t n_derived, cap_derived;
  ng_import_source *sources;
  size_t n_sources, cap_sources;
  ng_import_warning *warnings;
  size_t n_warnings, cap_warnings;
  bool has_power, has_gas, has_water;
  double *gen_pg_mw; /* n_gen_pg: each mpc.gen row's output at the operating point (MW): PG, or
                       the dispatch of an undispatched case (io/power.h) */
  size_t n_gen_pg;
  ng_import_bus_angle *bus_angles;
  size_t n_bus_angles;
  ng_import_branch_flow *branch_flows;
  size_t n_branch_flows;
  ng_import_node_value *gas_pressures; /* Pa */
  size_t n_gas_pressures;
  double gas_max_residual;           /* kg/s */
  ng_import_node_value *water_heads; /* m */
  size_t n_water_heads;
  ng_import_node_value *water_flows; /* m^3/s, by link id */
  size_t n_water_flows;
  double water_max_residual; /* m^3/s */
} ng_import;

void ng_import_init(ng_import *im);
void ng_import_free(ng_import *im);

/* Appends one derived quantity (rule printf-style). NG_OK or NG_ENOMEM (set in err). */
int ng_import_derive(ng_import *im, ng_error *err, const char *path, double value,
                     const char *rule_fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

/* Appends where the component at pointer `component` came from. NG_OK or NG_ENOMEM. */
int ng_import_source_add(ng_import *im, ng_error *err, const char *component, const char *file,
                         const char *table, const char *id, long line);

/* Appends a warning of file (printf-style message). NG_OK or NG_ENOMEM. At most
 * NG_IO_WARNINGS_KEPT are kept; later ones are counted in the last one. */
int ng_import_warn(ng_import *im, ng_error *err, const char *file, long line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

/* Copies the warnings of one reader into im under file. NG_OK or NG_ENOMEM. */
int ng_import_take_warnings(ng_import *im, ng_error *err, const char *file,
                            const ng_io_warnings *w);

/* Groups the nodes of one infrastructure of im->net (power: buses joined by lines; gas: nodes
 * joined by pipes and compressors; water: nodes joined by pipes) into `parts` subsystems named
 * "<infra>-part-<k>" with the fewest links cut (METIS, io/partition.h, a fixed seed). Errors:
 * NG_EINVAL (pointer "/parts") for more parts than nodes, those of ng_partition_graph. */
int ng_import_partition(ng_import *im, ng_infra infra, size_t parts, ng_error *err);

/* Appends a zeroed component to one list of im->net and returns it (NULL and NG_ENOMEM in err
 * when out of memory); *index gets its position. */
ng_net_bus *ng_import_add_bus(ng_import *im, ng_error *err, size_t *index);
ng_net_generator *ng_import_add_generator(ng_import *im, ng_error *err, size_t *index);
ng_net_line *ng_import_add_line(ng_import *im, ng_error *err, size_t *index);
ng_net_node *ng_import_add_gas_node(ng_import *im, ng_error *err, size_t *index);
ng_net_pipe *ng_import_add_gas_pipe(ng_import *im, ng_error *err, size_t *index);
ng_net_compressor *ng_import_add_compressor(ng_import *im, ng_error *err, size_t *index);
ng_net_node *ng_import_add_water_node(ng_import *im, ng_error *err, size_t *index);
ng_net_pipe *ng_import_add_water_pipe(ng_import *im, ng_error *err, size_t *index);
ng_net_plant *ng_import_add_plant(ng_import *im, ng_error *err, size_t *index);
ng_net_pump *ng_import_add_pump(ng_import *im, ng_error *err, size_t *index);

#endif
