/* epanet.h: the reader of EPANET 2.2 input files (.inp) into plain structs in SI units, and the
 * demands and reservoir heads at time 0 that EPANET's first hydraulic period uses. */
#ifndef NG_IO_EPANET_H
#define NG_IO_EPANET_H

#include <stdbool.h>
#include <stddef.h>

#include "base/error.h"
#include "io/text.h"

/* EPANET's limits (types.h): ids of at most 31 characters, lines shorter than 1024 characters,
 * at most 40 items on a line, 3 title lines of at most 79 characters. */
#define NG_EPANET_ID_MAX 31
#define NG_EPANET_LINE_MAX 1023
#define NG_EPANET_TOKENS_MAX 40
#define NG_EPANET_TITLE_LINES 3
#define NG_EPANET_TITLE_MAX 79

/* EPANET's own conversion constants (types.h); every SI value of the struct is EPANET's internal
 * value (ft, cfs, ft of head) converted with them, so that it matches what the toolkit computes:
 *   length, head, elevation, level:  ft * NG_EPANET_M_PER_FT (SI files: m as written)
 *   pipe and valve diameter:         in * NG_EPANET_M_PER_FT / 12 (SI files: mm / 1000)
 *   flow, demand:                    Q / (units per cfs) * NG_EPANET_M3_PER_FT3 (every unit,
 *                                    so LPS gives Q * 0.001 up to rounding, CMH Q / 3599.96)
 *   volume:                          ft^3 * NG_EPANET_M_PER_FT^3 (SI files: m^3 as written)
 *   pressure setting to head:        P / (pressure units per ft * specific gravity) * M_PER_FT
 *   pump power:                      hp * NG_EPANET_KW_PER_HP * 1000 W (SI files: kW * 1000) */
#define NG_EPANET_GPM_PER_CFS 448.831
#define NG_EPANET_AFD_PER_CFS 1.9837
#define NG_EPANET_MGD_PER_CFS 0.64632
#define NG_EPANET_IMGD_PER_CFS 0.5382
#define NG_EPANET_LPS_PER_CFS 28.317
#define NG_EPANET_LPM_PER_CFS 1699.0
#define NG_EPANET_CMH_PER_CFS 101.94
#define NG_EPANET_CMD_PER_CFS 2446.6
#define NG_EPANET_MLD_PER_CFS 2.4466
#define NG_EPANET_M3_PER_FT3 0.028317
#define NG_EPANET_M_PER_FT 0.3048
#define NG_EPANET_PSI_PER_FT 0.4333
#define NG_EPANET_KPA_PER_PSI 6.895
#define NG_EPANET_KW_PER_HP 0.7457
#define NG_EPANET_VISCOSITY_FT2_S 1.1e-5 /* water at 20 C, EPANET's VISCOS */

/* Flow units, in EPANET's order (EN_FlowUnits): the first five are US customary (heads and
 * lengths in ft, pipe diameters in inches, pressures in psi), the others SI (m, mm, m or kPa). */
typedef enum ng_epanet_flow_units {
  NG_EPANET_CFS = 0,
  NG_EPANET_GPM,
  NG_EPANET_MGD,
  NG_EPANET_IMGD,
  NG_EPANET_AFD,
  NG_EPANET_LPS,
  NG_EPANET_LPM,
  NG_EPANET_MLD,
  NG_EPANET_CMH,
  NG_EPANET_CMD
} ng_epanet_flow_units;

/* Head loss formula, in EPANET's order (EN_HeadLossType). */
typedef enum ng_epanet_headloss {
  NG_EPANET_HW = 0, /* Hazen-Williams: roughness is the unitless C factor */
  NG_EPANET_DW,     /* Darcy-Weisbach: roughness in millifeet (US) or mm (SI) */
  NG_EPANET_CM      /* Chezy-Manning: roughness is Manning's n */
} ng_epanet_headloss;

/* Pressure units: PSI for US flow units always; SI files give METERS (default) or KPA. */
typedef enum ng_epanet_pressure_units {
  NG_EPANET_PSI = 0,
  NG_EPANET_KPA,
  NG_EPANET_METERS
} ng_epanet_pressure_units;

typedef enum ng_epanet_node_kind {
  NG_EPANET_JUNCTION = 0,
  NG_EPANET_RESERVOIR,
  NG_EPANET_TANK
} ng_epanet_node_kind;

/* A node named by a link: its kind and its index in that kind's array. */
typedef struct ng_epanet_node_ref {
  ng_epanet_node_kind kind;
  size_t index;
} ng_epanet_node_ref;

typedef enum ng_epanet_link_kind {
  NG_EPANET_PIPE = 0,
  NG_EPANET_PUMP,
  NG_EPANET_VALVE
} ng_epanet_link_kind;

/* Initial status of a link ([PIPES], [STATUS]). CV is a pipe with a check valve (its status
 * cannot be changed); ACTIVE is a valve controlling to its setting. */
typedef enum ng_epanet_status {
  NG_EPANET_OPEN = 0,
  NG_EPANET_CLOSED,
  NG_EPANET_CV,
  NG_EPANET_ACTIVE
} ng_epanet_status;

typedef enum ng_epanet_valve_type {
  NG_EPANET_PRV = 0, /* pressure reducing: setting is a pressure */
  NG_EPANET_PSV,     /* pressure sustaining: pressure */
  NG_EPANET_PBV,     /* pressure breaker: pressure drop */
  NG_EPANET_FCV,     /* flow control: flow */
  NG_EPANET_TCV,     /* throttle control: minor loss coefficient */
  NG_EPANET_GPV      /* general purpose: a head loss curve instead of a setting */
} ng_epanet_valve_type;

/* What a curve is used for, which fixes the units of its points (EPANET decides by use). */
typedef enum ng_epanet_curve_use {
  NG_EPANET_CURVE_UNUSED = 0, /* x_si, y_si equal x, y */
  NG_EPANET_CURVE_PUMP,       /* flow (m^3/s) -> head (m) */
  NG_EPANET_CURVE_VOLUME,     /* level (m) -> volume (m^3) */
  NG_EPANET_CURVE_HEADLOSS    /* flow (m^3/s) -> head loss (m), GPV */
} ng_epanet_curve_use;

/* A demand category: base demand (m^3/s, negative for an inflow) times its pattern. pattern is
 * an index into patterns, -1 when the line named none (the default pattern then applies). */
typedef struct ng_epanet_demand {
  double base_m3s;
  long pattern;
  char category[NG_EPANET_ID_MAX + 1]; /* the [DEMANDS] line's comment, "" when none */
  long line;
} ng_epanet_demand;

typedef struct ng_epanet_junction {
  char id[NG_EPANET_ID_MAX + 1];
  double elevation_m;
  /* Its demand categories: demands[first_demand .. first_demand + n_demands). The [JUNCTIONS]
   * demand is the only category unless [DEMANDS] lines name the junction, which replace it. */
  size_t first_demand, n_demands;
  bool has_xy;
  double x, y; /* [COORDINATES], map units as in the file */
  long line;
} ng_epanet_junction;

typedef struct ng_epanet_reservoir {
  char id[NG_EPANET_ID_MAX + 1];
  double head_m;
  long pattern; /* head pattern, -1 when none */
  bool has_xy;
  double x, y;
  long line;
} ng_epanet_reservoir;

typedef struct ng_epanet_tank {
  char id[NG_EPANET_ID_MAX + 1];
  double elevation_m;                            /* bottom */
  double init_level_m, min_level_m, max_level_m; /* above the bottom */
  double diameter_m;
  double min_volume_m3; /* as in the file; 0: EPANET takes the volume below the minimum level */
  long volume_curve;    /* -1 when none */
  bool has_xy;
  double x, y;
  long line;
} ng_epanet_tank;

typedef struct ng_epanet_pipe {
  char id[NG_EPANET_ID_MAX + 1];
  ng_epanet_node_ref node1, node2;
  double length_m, diameter_m;
  double length, diameter; /* as in the file: ft and inches, or m and mm */
  double roughness;        /* as in the file, for net->headloss (see ng_epanet_headloss) */
  double minor_loss;       /* unitless, on the velocity head */
  ng_epanet_status status; /* OPEN, CLOSED or CV */
  long line;
} ng_epanet_pipe;

typedef struct ng_epanet_pump {
  char id[NG_EPANET_ID_MAX + 1];
  ng_epanet_node_ref node1, node2; /* suction, discharge */
  long head_curve;                 /* HEAD curve, -1 when the pump has a POWER rating instead */
  double power_w;                  /* POWER, 0 when none */
  double speed;                    /* relative speed, 1 by default; 0 when closed by [STATUS] */
  long pattern;                    /* speed PATTERN, -1 when none */
  ng_epanet_status status;         /* OPEN or CLOSED */
  long line;
} ng_epanet_pump;

typedef struct ng_epanet_valve {
  char id[NG_EPANET_ID_MAX + 1];
  ng_epanet_node_ref node1, node2;
  ng_epanet_valve_type type;
  double diameter_m;
  double setting;    /* as in the file (or [STATUS]): pressure, flow or coefficient; GPV: 0 */
  double setting_si; /* PRV, PSV, PBV: m of head; FCV: m^3/s; TCV: as setting; GPV: 0 */
  long curve;        /* GPV head loss curve, -1 for the others */
  double minor_loss;
  ng_epanet_status status; /* ACTIVE, or OPEN/CLOSED when fixed by [STATUS] */
  long line;
} ng_epanet_valve;

typedef struct ng_epanet_pattern {
  char id[NG_EPANET_ID_MAX + 1];
  double *multipliers; /* owned; n >= 1, in file order over all the pattern's lines */
  size_t n;
  long line; /* the first line */
} ng_epanet_pattern;

typedef struct ng_epanet_curve {
  char id[NG_EPANET_ID_MAX + 1];
  double *x, *y;       /* owned; as in the file, x strictly increasing */
  double *x_si, *y_si; /* owned; converted by use (see ng_epanet_curve_use) */
  size_t n;
  ng_epanet_curve_use use;
  long line;
} ng_epanet_curve;

/* A [CONTROLS] line, kept for a later stage (ng_epanet_parse_control): its text without comment
 * and outer blanks. */
typedef struct ng_epanet_control {
  char *text; /* owned */
  long line;
} ng_epanet_control;

typedef struct ng_epanet_network {
  char title[NG_EPANET_TITLE_LINES][NG_EPANET_TITLE_MAX + 1];
  size_t n_title;

  /* [OPTIONS] */
  ng_epanet_flow_units flow_units;               /* GPM by default */
  bool si;                                       /* flow units LPS and after */
  ng_epanet_headloss headloss;                   /* H-W by default */
  ng_epanet_pressure_units pressure_units;       /* PSI (US) or METERS (SI) by default */
  char default_pattern_id[NG_EPANET_ID_MAX + 1]; /* PATTERN, "1" by default */
  long default_pattern;     /* index of that pattern, -1 when there is none (then a constant 1) */
  double demand_multiplier; /* 1 by default */
  double viscosity;         /* VISCOSITY as in the file (a multiple of water's when above 1e-3) */
  double viscosity_m2s;     /* the kinematic viscosity it stands for */
  double specific_gravity;  /* 1 by default */
  long trials;              /* 200 by default */
  double accuracy;          /* 0.001 by default, clamped to [1e-5, 0.1] as EPANET does */

  /* [TIMES], in seconds (EPANET rounds every time to the nearest second) */
  long duration_s, hydraulic_step_s;
  long pattern_step_s;  /* 3600 by default (and when 0) */
  long pattern_start_s; /* 0 by default */
  long start_clock_s;   /* START CLOCKTIME, seconds after midnight, 0 by default */

  ng_epanet_junction *junctions;
  size_t n_junctions;
  ng_epanet_reservoir *reservoirs;
  size_t n_reservoirs;
  ng_epanet_tank *tanks;
  size_t n_tanks;
  ng_epanet_demand *demands; /* every junction's categories, by junction */
  size_t n_demands;
  ng_epanet_pipe *pipes;
  size_t n_pipes;
  ng_epanet_pump *pumps;
  size_t n_pumps;
  ng_epanet_valve *valves;
  size_t n_valves;
  ng_epanet_pattern *patterns;
  size_t n_patterns;
  ng_epanet_curve *curves;
  size_t n_curves;
  ng_epanet_control *controls;
  size_t n_controls;
  size_t n_coordinates; /* nodes given [COORDINATES] */
} ng_epanet_network;

/* Reads an EPANET 2.2 input file, text[0..len) (need not be NUL-terminated), into *net (the
 * caller's struct, overwritten; free with ng_epanet_free, also after a failure).
 *
 * Read: [TITLE] [JUNCTIONS] [RESERVOIRS] [TANKS] [PIPES] [PUMPS] [VALVES] [DEMANDS] [PATTERNS]
 * [CURVES] [STATUS] [OPTIONS] [COORDINATES] [CONTROLS] [TIMES] [END] (nothing after [END] is
 * read). Skipped with a warning, once per section, when they hold data: [RULES] [EMITTERS]
 * [LEAKAGE], which change the hydraulics; skipped silently: [ENERGY] [QUALITY] [SOURCES]
 * [REACTIONS] [MIXING] [REPORT] [ROUGHNESS] [VERTICES] [LABELS] [BACKDROP] [TAGS]. Keywords
 * match as EPANET matches them: case-insensitive, a token matching when it begins with EPANET's
 * keyword ("Patt", "Spee", "CLOSED"...); ids are case-sensitive strings. ';' starts a comment; a
 * token beginning with '"' runs to the next '"'. Options that change the hydraulics and are not
 * kept (DEMAND MODEL, MINIMUM/REQUIRED PRESSURE, ...) and unknown options or times are warnings.
 *
 * Unlike EPANET, sections may come in any order: references are resolved once the whole file
 * is read, and [STATUS] lines apply after all the links, in file order.
 *
 * Errors (NG_EINVAL, with ng_error_set_line: pointer "", the 1-based line to blame): a data line
 * before any section header, an unknown or unterminated section header ("[PIPES"), a line of
 * more than NG_EPANET_LINE_MAX characters or NG_EPANET_TOKENS_MAX items (EPANET refuses the
 * first and drops the excess of the second), a NUL byte, a missing or malformed number, a value
 * out of EPANET's range (negative tank levels, non-positive lengths, diameters and roughness,
 * ...), an id longer than NG_EPANET_ID_MAX, a duplicate id (the later line), a link joining a
 * node to itself, an unknown node, link, pattern or curve (the line naming it; the earliest such
 * line), a pump with neither HEAD nor POWER, a PRV, PSV or FCV next to a tank or reservoir, a
 * [STATUS] change of a check valve or setting of a GPV, a [STATUS] range of links ("1 9 OPEN":
 * not supported), curve x values that do not increase, a tank whose initial level is outside
 * [min, max], whose diameter is 0 or whose levels leave its volume curve, a junction joined by
 * no link, and a network without a reservoir or tank (line 0: the file as a whole). NG_ENOMEM when
 * memory runs out. Time and memory are linear in len up to a log factor (ids are sorted, never
 * compared pairwise); warnings are bounded by ng_io_warn. warnings may be NULL. Returns NG_OK or
 * the error code. */
int ng_epanet_read(ng_epanet_network *net, const char *text, size_t len, ng_io_warnings *warnings,
                   ng_error *err);

/* Frees what ng_epanet_read allocated and zeroes *net; safe on a zeroed or failed struct. */
void ng_epanet_free(ng_epanet_network *net);

/* The index of the multiplier a pattern of n multipliers applies at time t_s (s after the start):
 * EPANET's ((t_s + pattern_start_s) / pattern_step_s) mod n, in whole seconds. */
size_t ng_epanet_pattern_period(const ng_epanet_network *net, long t_s, size_t n);

/* EPANET's state at time 0 (hydraul.c demands()): demand_m3s[i] (n_junctions entries) is the sum
 * over junction i's categories of base x the multiplier of its pattern at t = 0 (the default
 * pattern for a category that names none; 1 when there is no default pattern either) x the
 * demand multiplier; reservoir_head_m[i] (n_reservoirs entries) is the reservoir's head times
 * its head pattern's multiplier at t = 0. Either array may be NULL. Summed in category order as
 * EPANET sums; agrees with the toolkit's demands and heads to rounding (within 1e-12 relative on
 * Net1 and Net3). Returns NG_OK; NG_EINVAL when net is NULL. */
int ng_epanet_state_at_zero(const ng_epanet_network *net, double *demand_m3s,
                            double *reservoir_head_m, ng_error *err);

/* A simple control as EPANET's controldata() reads it:
 *   LINK id setting IF NODE id BELOW|ABOVE level
 *   LINK id setting AT TIME time [unit]          (hours, h:m[:s], or with SEC/MIN/HOU/DAY)
 *   LINK id setting AT CLOCKTIME time [AM|PM]
 * setting is OPEN, CLOSED or a number (a pump's speed, a pipe's status by its sign, a valve's
 * setting in the file's units). */
typedef enum ng_epanet_control_kind {
  NG_EPANET_CONTROL_LOW_LEVEL = 0, /* IF NODE n BELOW level */
  NG_EPANET_CONTROL_HIGH_LEVEL,    /* IF NODE n ABOVE level */
  NG_EPANET_CONTROL_TIMER,         /* AT TIME: time_s after the start of the simulation */
  NG_EPANET_CONTROL_TIME_OF_DAY    /* AT CLOCKTIME: time_s after midnight */
} ng_epanet_control_kind;

typedef struct ng_epanet_control_action {
  ng_epanet_control_kind kind;
  ng_epanet_link_kind link_kind;
  size_t link;             /* index in that kind's array */
  ng_epanet_status status; /* OPEN or CLOSED; ACTIVE for a valve given a number (not a GPV) */
  bool has_setting;        /* pumps always (1 for OPEN, 0 for CLOSED); valves given a number */
  double setting;          /* pump speed, or the valve setting as in the file */
  ng_epanet_node_ref node; /* level controls */
  double level;            /* as in the file: a tank's level above its bottom, a pressure */
  double level_m;          /* a tank's or reservoir's level in m (junctions: 0) */
  long time_s;             /* timer and time-of-day controls, EPANET's truncation to seconds */
} ng_epanet_control_action;

/* Parses control c of net into *out as EPANET does (keywords by their prefix, ids exact; a
 * timer or time-of-day line of eight or more items keeps time 0, as EPANET's controldata leaves
 * it). Errors (NG_EINVAL with ng_error_set_line at c->line, pointer ""), each one EPANET refuses
 * too: fewer than six items, an unknown link or node, a check-valve pipe, a setting that is no
 * number or is negative for a pump or pipe, a number for a GPV, a condition that is neither
 * BELOW nor ABOVE, a level that is no number, a time that is none. */
int ng_epanet_parse_control(const ng_epanet_network *net, const ng_epanet_control *c,
                            ng_epanet_control_action *out, ng_error *err);

/* Finds a node or a link by id (linear search); false when there is none. */
bool ng_epanet_find_node(const ng_epanet_network *net, const char *id, ng_epanet_node_ref *out);
bool ng_epanet_find_link(const ng_epanet_network *net, const char *id, ng_epanet_link_kind *kind,
                         size_t *index);

/* The name of a flow unit as EPANET writes it ("GPM"), "?" when out of range. */
const char *ng_epanet_flow_units_name(ng_epanet_flow_units u);

/* Flow in the file's units per m^3/s: (units per cfs) / NG_EPANET_M3_PER_FT3. */
double ng_epanet_flow_per_m3s(ng_epanet_flow_units u);

#endif
