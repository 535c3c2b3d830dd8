/* power.h: a MATPOWER case (and optionally its PSS/E dynamics) translated into the power part of a
 * component network, with the DC power flow as its operating point (docs/modelling.md §2.2). */
#ifndef NG_IO_POWER_H
#define NG_IO_POWER_H

#include "base/error.h"
#include "io/dyr.h"
#include "io/import.h"
#include "io/matpower.h"

/* Component ids: bus "bus-<BUS_I>", generator "gen-<row of mpc.gen>" (1-based, as PowerModels
 * and the linking document name them), so states read "theta.bus-5", "delta.gen-3". */
#define NG_POWER_BUS_PREFIX "bus-"
#define NG_POWER_GEN_PREFIX "gen-"

/* Translates mp (and dyr, may be NULL) into im: buses in service (type != 4), generators in
 * service on them, branches in service as lines of susceptance 1 / (x tap) per unit; machines
 * from dyr or p's defaults, converted to the system base (M = 2 H / omega_s, damping D / omega_s,
 * reactance X'd baseMVA / MBASE); cost weights from gencost at the dispatch point; subsystems by
 * p->power (area, zone, parts or one). Every derived or defaulted value is listed in
 * im->derived, every component's origin in im->sources. Fills im->bus_angles and
 * im->branch_flows with the DC power flow (slack: the reference bus at its VA). Errors
 * (ng_error, pointer relative to the import request: "/power" or "/dynamics" with the file's
 * line): NG_EINVAL for a reference bus out of service, a branch of zero reactance, an island of
 * buses without a generator, NG_ESINGULAR when the DC power flow is singular, NG_ENOMEM. */
int ng_import_power(ng_import *im, const ng_matpower_case *mp, const ng_dyr *dyr,
                    const ng_import_params *p, ng_error *err);

#endif
