/* matpower.h: MATPOWER case files (case format version 2) read into plain structs, with the line
 * of every row so that later checks can blame the file. */
#ifndef NG_IO_MATPOWER_H
#define NG_IO_MATPOWER_H

#include <stddef.h>

#include "base/error.h"
#include "io/text.h"

/* Bus types of column BUS_TYPE. */
enum { NG_MATPOWER_PQ = 1, NG_MATPOWER_PV = 2, NG_MATPOWER_REF = 3, NG_MATPOWER_ISOLATED = 4 };

/* Cost models of gencost column MODEL. */
enum { NG_MATPOWER_PIECEWISE_LINEAR = 1, NG_MATPOWER_POLYNOMIAL = 2 };

/* A row of mpc.bus (columns 1-13 of MATPOWER's caseformat; further columns, such as the results
 * of a solved case, are ignored). Powers in MW and MVAr, voltages in per unit, angles in
 * degrees. */
typedef struct ng_matpower_bus {
  long id;   /* BUS_I, positive, unique */
  int type;  /* BUS_TYPE, 1..4 */
  double pd; /* PD, MW */
  double qd; /* QD, MVAr */
  double gs; /* GS, MW at V = 1 p.u. */
  double bs; /* BS, MVAr at V = 1 p.u. */
  long area; /* BUS_AREA */
  double vm; /* VM, p.u. */
  double va; /* VA, degrees */
  double base_kv;
  long zone;
  double vmax, vmin; /* p.u. */
  char *name;        /* from mpc.bus_name; NULL when the file has none */
  long line;         /* line of the row */
} ng_matpower_bus;

/* A row of mpc.gen (columns 1-10; the capability-curve, ramp and APF columns 11-21 and any
 * later ones are ignored, their number kept in ng_matpower_case.gen_cols). Generators are
 * referred to by their 1-based row in mpc.gen (index + 1). */
typedef struct ng_matpower_gen {
  long bus;          /* GEN_BUS, an existing bus id */
  double pg, qg;     /* MW, MVAr */
  double qmax, qmin; /* MVAr */
  double vg;         /* p.u. */
  double mbase;      /* MVA */
  double status;     /* GEN_STATUS: > 0 in service */
  double pmax, pmin; /* MW */
  char *fuel;        /* from mpc.genfuel; NULL when the file has none */
  long line;
} ng_matpower_gen;

/* A row of mpc.branch (columns 1-13; later columns ignored). Impedances in per unit on baseMVA. */
typedef struct ng_matpower_branch {
  long f_bus, t_bus;             /* existing bus ids */
  double r, x, b;                /* BR_R, BR_X, BR_B, p.u. */
  double rate_a, rate_b, rate_c; /* MVA, 0 for unlimited */
  double tap;                    /* TAP, 0 for a line */
  double shift;                  /* SHIFT, degrees */
  double status;                 /* BR_STATUS: 1 in service, 0 out */
  double angmin, angmax;         /* degrees */
  long line;
} ng_matpower_branch;

/* A row of mpc.gencost for the active power of one generator. Polynomial: ncost coefficients
 * c(n-1) ... c0, highest order first, cost = sum c_k p^k in $/h with p in MW. Piecewise linear:
 * ncost points, coef = p0, f0, p1, f1, ... with p0 < p1 < ... (MW, $/h). */
typedef struct ng_matpower_gencost {
  int model;                /* NG_MATPOWER_PIECEWISE_LINEAR or NG_MATPOWER_POLYNOMIAL */
  double startup, shutdown; /* $ */
  size_t ncost;
  double *coef; /* ncost (polynomial) or 2 ncost (piecewise linear) values */
  long line;
} ng_matpower_gencost;

/* A MATPOWER case. Zero-initialise before ng_matpower_parse; free with ng_matpower_free. */
typedef struct ng_matpower_case {
  char *name;      /* the function name of the header ("case9"), NULL without a header */
  double base_mva; /* mpc.baseMVA, > 0 */
  ng_matpower_bus *bus;
  size_t n_bus;
  ng_matpower_gen *gen;
  size_t n_gen;
  size_t gen_cols; /* columns of mpc.gen in the file (10 or more) */
  ng_matpower_branch *branch;
  size_t n_branch;
  ng_matpower_gencost *gencost; /* n_gencost = n_gen, or 0 when the file has no mpc.gencost */
  size_t n_gencost;
  size_t ref_bus;         /* index in bus of the reference bus (type 3) */
  struct ng_io_id *by_id; /* private: (id, index) of the buses sorted by id */
} ng_matpower_case;

/* Reads a MATPOWER case (version 2) from text[0..len). mpc.version must be '2': a version 1 file
 * (plain variables baseMVA, bus, ... instead of the struct mpc) is refused with an error saying
 * so. Requires baseMVA (finite, > 0), bus (13+ columns), gen (10+), branch (13+); gencost is
 * optional, genfuel and bus_name (cell arrays or one-column string matrices, one row per
 * generator or bus) too. A second gencost block of reactive costs (2 n_gen rows) is ignored with
 * a warning, as are mpc.areas and every other field. Checks, each an NG_EINVAL error at the line
 * of the offending row (pointer ""): columns present; numbers finite; integer columns integral;
 * bus ids positive and unique; bus types 1..4 and exactly one reference bus; every generator and
 * branch bus exists; gencost rows match the generators, MODEL 1 or 2, NCOST >= 1 (2 points for
 * piecewise linear, increasing) with its coefficients present. Syntax errors are those of
 * ng_mfile_parse. On error out is left empty. warnings may be NULL. */
int ng_matpower_parse(const char *text, size_t len, ng_matpower_case *out, ng_io_warnings *warnings,
                      ng_error *err);

/* Index in c->bus of the bus with that id, or SIZE_MAX; O(log n_bus). */
size_t ng_matpower_bus_index(const ng_matpower_case *c, long id);

/* Frees everything c owns and zeroes it; c may be NULL. */
void ng_matpower_free(ng_matpower_case *c);

#endif
