/* network.h: component networks (power, gas, water) linearised and assembled into a descriptor.
 *
 * Sections: the components; lookups and validation (network.c); the nonlinear laws and the
 * steady state (steady.c); assembly and its diagnostics (assemble.c). Every err->pointer is
 * relative to the ng_network (the components object: "/gas/pipes/2",
 * "/power/generators/0/inertia"). */
#ifndef NG_NETWORK_H
#define NG_NETWORK_H

#include <stdbool.h>
#include <stddef.h>

#include "base/error.h"
#include "model/descriptor.h"

/* Longest component id: the state names "delta.<id>", "omega.<id>", "theta.<id>" and "head.<id>"
 * must fit NG_NAME_MAX. */
#define NG_NETWORK_ID_MAX (NG_NAME_MAX - 7)

/* Default exponent of a water pipe (paper eq. 6: Q = sgn C |dh|^(1/1.85)). */
#define NG_WATER_EXPONENT_DEFAULT (1.0 / 1.85)

/* ---- the components ------------------------------------------------------------------------ */

/* A power bus; subsystem names the defender's monitoring unit. */
typedef struct ng_net_bus {
  char id[NG_NAME_MAX];
  char subsystem[NG_NAME_MAX];
} ng_net_bus;

/* A generator on a bus: swing dynamics M omega' = -D omega - (L phi)_g + dPm, joined to its bus by
 * susceptance 1/reactance. Optional couplings: fuel drawn at a gas node (consumer flow intake * dh,
 * dPm += heat_rate * intake * dh) and cooling water drawn at a water node (consumer flow
 * intake * dh, dPm += power_per_flow * intake * dh). */
typedef struct ng_net_generator {
  char id[NG_NAME_MAX];
  char bus[NG_NAME_MAX];
  double inertia;    /* M > 0 */
  double damping;    /* D >= 0 */
  double reactance;  /* > 0 */
  double cost_angle; /* cost weight of delta.<id> */
  double cost_speed; /* cost weight of omega.<id> */
  bool has_gas;
  char gas_node[NG_NAME_MAX];
  double gas_intake;    /* >= 0, flow per unit head deviation */
  double gas_heat_rate; /* >= 0, power per unit fuel flow */
  bool has_water;
  char water_node[NG_NAME_MAX];
  double water_intake;         /* >= 0 */
  double water_power_per_flow; /* >= 0 */
} ng_net_generator;

/* A transmission line between two buses. */
typedef struct ng_net_line {
  char from[NG_NAME_MAX];
  char to[NG_NAME_MAX];
  double susceptance; /* > 0 */
} ng_net_line;

/* A tie from a bus to the external grid (an infinite bus): adds its susceptance to the bus's
 * diagonal of the Laplacian. */
typedef struct ng_net_tie {
  char bus[NG_NAME_MAX];
  double susceptance; /* > 0 */
} ng_net_tie;

/* Node kinds. Gas: source / storage / junction; water: reservoir / tank / junction (the same roles:
 * fixed head without a state; differential head R h' = inflow - outflow; algebraic balance). */
typedef enum ng_node_kind {
  NG_NODE_SOURCE = 0,  /* gas source, water reservoir */
  NG_NODE_STORAGE = 1, /* gas storage, water tank */
  NG_NODE_JUNCTION = 2
} ng_node_kind;

/* A gas or water node. has_head false is allowed for junctions only: the head is then found by
 * the steady-state solve. demand is the static consumption at the operating point (junctions). */
typedef struct ng_net_node {
  char id[NG_NAME_MAX];
  char subsystem[NG_NAME_MAX];
  ng_node_kind kind;
  bool has_head;
  double head;
  bool has_capacity;
  double capacity; /* R > 0, storage/tank only */
  double demand;   /* junctions; 0 when absent */
} ng_net_node;

/* A pipe, flow positive from `from` to `to`. Gas: Q = sgn C sqrt|h_f^2 - h_t^2| (exponent unused).
 * Water: Q = sgn C |h_f - h_t|^exponent. */
typedef struct ng_net_pipe {
  char from[NG_NAME_MAX];
  char to[NG_NAME_MAX];
  double coefficient; /* C > 0 */
  double exponent;    /* water only, > 0; NG_WATER_EXPONENT_DEFAULT when absent */
} ng_net_pipe;

/* A gas compressor: Q = P / (k2 - k1 r^alpha), r = max(h)/min(h), flow positive from `from`
 * (suction) to `to` (discharge) whatever the heads; an electric load at its bus of
 * power_per_flow * dQ (default power_per_flow = k2 - k1 r0^alpha). An empty bus means a
 * gas-driven compressor: no electric load. */
typedef struct ng_net_compressor {
  char from[NG_NAME_MAX];
  char to[NG_NAME_MAX];
  double power;          /* P > 0 */
  double k1;             /* finite */
  double k2;             /* finite; k2 - k1 r^alpha > 0 at the operating ratio */
  double alpha;          /* > 0 */
  char bus[NG_NAME_MAX]; /* "" for none */
  bool has_power_per_flow;
  double power_per_flow;
} ng_net_compressor;

/* A water treatment plant at a water node, an electric load at its bus: consumer flow
 * intake * dh and dPload += power_per_flow * intake * dh. */
typedef struct ng_net_plant {
  char id[NG_NAME_MAX];
  char node[NG_NAME_MAX];
  char bus[NG_NAME_MAX];
  double intake;         /* >= 0 */
  double power_per_flow; /* >= 0 */
} ng_net_plant;

/* A water pump from `from` (suction) to `to` (discharge): the head gain
 * h_to - h_from = shutoff_head - coefficient * Q^exponent for its flow Q >= 0, so
 * Q = ((shutoff_head - (h_to - h_from)) / coefficient)^(1 / exponent) while the gain is below the
 * shutoff head and Q = 0 beyond it (the pump cannot lift more; it never runs backwards). With a
 * bus, an electric load there of power_per_flow * dQ (as a compressor's). */
typedef struct ng_net_pump {
  char id[NG_NAME_MAX];
  char from[NG_NAME_MAX];
  char to[NG_NAME_MAX];
  double shutoff_head; /* > 0, m */
  double coefficient;  /* > 0, m / (m^3/s)^exponent */
  double exponent;     /* > 0 */
  bool has_bus;
  char bus[NG_NAME_MAX];
  double power_per_flow; /* >= 0, p.u. / (m^3/s); only with a bus */
} ng_net_pump;

/* A component network; all arrays borrowed (the caller owns them). Heads are absolute values at
 * the operating point; everything assembled is a deviation from it. */
typedef struct ng_network {
  ng_net_bus *buses;
  size_t n_buses;
  ng_net_generator *generators;
  size_t n_generators;
  ng_net_line *lines;
  size_t n_lines;
  ng_net_tie *ties;
  size_t n_ties;
  ng_net_node *gas_nodes;
  size_t n_gas_nodes;
  ng_net_pipe *gas_pipes;
  size_t n_gas_pipes;
  ng_net_compressor *compressors;
  size_t n_compressors;
  ng_net_node *water_nodes;
  size_t n_water_nodes;
  ng_net_pipe *water_pipes;
  size_t n_water_pipes;
  ng_net_plant *plants;
  size_t n_plants;
  ng_net_pump *pumps;
  size_t n_pumps;
  double nominal_cost; /* 0 when unknown */
} ng_network;

/* Frees every array of a network whose arrays its owner allocated with malloc (the decoders of
 * api/, the imports of core/io) and zeroes it; net may be NULL. */
void ng_network_free(ng_network *net);

/* ---- lookups and validation (network.c) --------------------------------------------------- */

/* The index of the bus (or node among nodes[0..n-1]) with this id, -1 when there is none. */
long ng_network_bus_index(const ng_network *net, const char *id);
long ng_network_node_index(const ng_net_node *nodes, size_t n, const char *id);

/* Checks every value, id and reference of net: ids non-empty, at most NG_NETWORK_ID_MAX long and
 * unique (node ids across gas and water, pump ids among pumps), references to known buses and
 * nodes, physical values in range, a capacity exactly for storages and tanks, a pump's
 * power_per_flow only with a bus; then that every group of buses joined by lines has a generator
 * or a grid tie and every group of junctions (joined by pipes, compressors and pumps) an edge to
 * a fixed or stored head or a consumer (else the algebraic block is singular). NG_EINVAL for a
 * bad value, NG_ENOTFOUND for an unknown id, NG_ESINGULAR for a group without a reference
 * (pointer of its first bus or junction), NG_ENOMEM; the pointer names the component member to
 * blame. */
int ng_network_validate(const ng_network *net, ng_error *err);

/* ---- the nonlinear laws and the steady state (steady.c) ------------------------------------ */

/* Parameters of the steady-state solve; fill with ng_steady_params_init. */
typedef struct ng_steady_params {
  int max_iterations; /* Newton steps per network (default 100) */
  double tolerance;   /* converged when max |balance| <= tolerance * (1 + max |flow|), 1e-12 */
} ng_steady_params;

void ng_steady_params_init(ng_steady_params *p);

/* Solves the balances inflow - outflow - demand = 0 of the junctions of one network (gas when
 * infra is NG_INFRA_GAS, else water) whose has_head is false, by damped Newton on the nonlinear
 * pipe, compressor and pump laws (the Jacobian solved by LAPACKE dgesv, steps halved until the
 * residual decreases; a drop that vanishes, or a pump at its shutoff head, is regularised while
 * iterating). Pumps are water components: pass NULL, 0 for gas (and compressors NULL, 0 for
 * water). Writes the heads into nodes (has_head set) and the iterations into *iterations and the
 * final residual into *residual. Converges quadratically near a regular solution; NG_EINVAL with
 * pointer "/gas" or "/water" and a message naming the network when it fails within
 * max_iterations, no step reduces the imbalance or the Jacobian is singular (the demands cannot
 * be met: a property of the input). nodes must already be validated. */
int ng_network_steady_state(ng_infra infra, ng_net_node *nodes, size_t n_nodes,
                            const ng_net_pipe *pipes, size_t n_pipes,
                            const ng_net_compressor *compressors, size_t n_compressors,
                            const ng_net_pump *pumps, size_t n_pumps,
                            const ng_steady_params *params, int *iterations, double *residual,
                            ng_error *err);

/* The balance inflow - outflow - demand of every node (validated) of one network at heads
 * (n_nodes), into f (n_nodes), by the exact laws (pumps as for ng_network_steady_state). False
 * when a law is undefined at these heads (a non-positive gas head, a compressor beyond its
 * ratio): f is then only partly written. */
bool ng_network_balances(ng_infra infra, const ng_net_node *nodes, size_t n_nodes,
                         const ng_net_pipe *pipes, size_t n_pipes,
                         const ng_net_compressor *compressors, size_t n_compressors,
                         const ng_net_pump *pumps, size_t n_pumps, const double *heads, double *f);

/* The nonlinear laws and their derivatives (flow from `from` to `to` and d flow / d h_from,
 * d flow / d h_to; either pointer may be NULL). Gas pipe and water pipe derivatives are infinite
 * at zero drop: callers refuse those points. The compressor's flow is P / (k2 - k1 r^alpha) from
 * `from` to `to` at either sign of h_from - h_to (r = max(h)/min(h)); it requires positive heads
 * and k2 > k1 r^alpha (NAN otherwise), and at equal heads gives the derivatives of the branch
 * h_from >= h_to (the law has a kink there). */
double ng_gas_pipe_flow(double c, double h_from, double h_to, double *d_from, double *d_to);
double ng_water_pipe_flow(double c, double e, double h_from, double h_to, double *d_from,
                          double *d_to);
double ng_compressor_flow(double power, double k1, double k2, double alpha, double h_from,
                          double h_to, double *d_from, double *d_to);

/* The pump law (ng_net_pump): Q = ((s - (h_to - h_from)) / coefficient)^(1 / exponent) when the
 * margin s - (h_to - h_from) is positive, with d Q / d h_from = -d Q / d h_to =
 * Q / (exponent * margin); Q = 0 and both derivatives 0 when the margin is negative. At a zero
 * margin the derivative is infinite for exponent > 1 (callers refuse that point). */
double ng_pump_flow(double shutoff_head, double coefficient, double exponent, double h_from,
                    double h_to, double *d_from, double *d_to);

/* ---- assembly and its diagnostics (assemble.c) --------------------------------------------- */

/* Flow imbalance of one gas or water node at the operating point: inflow - outflow - demand
 * (junctions: should be 0 at a steady state; storages: R h', the drift of the operating point). */
typedef struct ng_net_imbalance {
  char node[NG_NAME_MAX];
  ng_infra infra;
  ng_node_kind kind;
  double head; /* at the operating point (solved when it was omitted) */
  bool solved; /* head found by the steady-state solve */
  double residual;
} ng_net_imbalance;

/* What assembly found besides the model. Fill with ng_network_diag_init, free with _free. */
typedef struct ng_network_diag {
  ng_net_imbalance *imbalances; /* one per storage and junction node, gas then water */
  size_t n_imbalances;
  double max_junction_imbalance; /* max |residual| over junctions */
  size_t solved_heads;           /* junction heads found by the steady-state solve */
  int newton_iterations_gas;     /* 0 when nothing was solved */
  int newton_iterations_water;
  double newton_residual; /* final max |balance| of the solved junctions (0 when none) */
} ng_network_diag;

void ng_network_diag_init(ng_network_diag *diag);
void ng_network_diag_free(ng_network_diag *diag);

/* Linearises net at its operating point and assembles E x' = A x exactly as docs/design.md §3
 * states.
 *
 * States, in this order: delta.<generator> for each generator, omega.<generator> for each
 * generator, theta.<bus> for each bus, head.<node> for each gas node that is not a source, then
 * each water node that is not a reservoir (input order within each group). delta and omega are
 * differential (E = 1 and E = inertia), theta and junction heads algebraic (E = 0), storage and
 * tank heads differential (E = capacity). A generator's states take its bus's subsystem and carry
 * cost_angle / cost_speed as cost weights; all other cost weights are 0. Differential states are
 * attackable, algebraic ones not. Subsystems are listed in order of first appearance over buses,
 * gas nodes, water nodes, keeping only those that own a state; a subsystem name belongs to one
 * infrastructure. A pump's linearised flow enters the balances of its two nodes as a pipe's does,
 * and its electric load (when it has a bus) the theta row of that bus as a compressor's does.
 *
 * Junctions without a head are solved first by ng_network_steady_state. On error (NG_EINVAL for a
 * bad value, a zero pressure drop or a pump at or beyond its shutoff head, NG_ENOTFOUND for an
 * unknown id, NG_ESINGULAR for a junction or bus group without a reference, NG_EINVAL at "/gas" or
 * "/water" when Newton fails, NG_ENOMEM) err->pointer is relative to the components object
 * ("/gas/pipes/2",
 * "/power/generators/0/inertia"), out is left empty and diag (may be NULL) is emptied. */
int ng_network_assemble(const ng_network *net, ng_descriptor *out, ng_network_diag *diag,
                        ng_error *err);

#endif
