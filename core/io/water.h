/* water.h: an EPANET network translated into the water part of a component network, with
 * EPANET's hydraulics at time 0 as its operating point (docs/modelling.md §2.4). */
#ifndef NG_IO_WATER_H
#define NG_IO_WATER_H

#include "base/error.h"
#include "io/epanet.h"
#include "io/import.h"

/* Component ids: node "water-<EPANET id>" (states read "head.water-River"), pump
 * "water-<EPANET pump id>". im->sources names every node, pipe and pump by its EPANET id. */
#define NG_WATER_PREFIX "water-"

/* EPANET's status tolerances (types.h HTOL, QTOL: 0.0005 ft and 0.0001 cfs) in SI. */
#define NG_WATER_HTOL_M (0.0005 * NG_EPANET_M_PER_FT)
#define NG_WATER_QTOL_M3S (0.0001 * NG_EPANET_M3_PER_FT3)

/* Translates en (read by ng_epanet_read) into im's water network, in SI (heads m, flows m^3/s,
 * tank capacities m^2, time s), by the rules of docs/modelling.md §2.4:
 *  - reservoirs at their head at time 0, tanks at elevation + initial level with capacity
 *    pi D^2 / 4 (the slope of the volume curve at the initial level when there is one),
 *    junctions with their demand at time 0 (ng_epanet_state_at_zero);
 *  - pipes as Q = C |dh|^e: Hazen-Williams e = 1/1.852 with EPANET's resistance, Darcy-Weisbach
 *    and Chezy-Manning e = 1/2; a law that is not a power of the flow (minor losses with H-W,
 *    the D-W friction factor) has C fitted through EPANET's head loss at the operating flow;
 *  - pumps as shutoff - coefficient Q^exponent (EPANET's power fit of single- and three-point
 *    curves, the segment of a multi-point curve that holds the operating flow), scaled to their
 *    speed by the affinity laws; TCVs and fixed-open valves as pipes of their minor loss;
 *  - links closed at time 0 (by [PIPES], [STATUS], a speed pattern or a control that acts at
 *    time 0) left out with a warning; controls acting later ignored with a warning each;
 *  - the hydraulics at time 0 solved with the translated network (ng_network_steady_state),
 *    check valves, pumps beyond their shutoff head and links into full or out of empty tanks
 *    closed by EPANET's status rules, flow-dependent coefficients refitted until they settle
 *    (relative flow change below 1e-10); junctions without demand reached only through links
 *    without flow (dead ends) left out with a warning, their heads those of their neighbours.
 * The component nodes get their solved heads (assembly needs no steady-state solve);
 * im->water_heads (every EPANET node), im->water_flows (every link, 0 when closed; from node1
 * to node2) and im->water_max_residual (the largest junction imbalance of the translated
 * network, m^3/s) give the operating point; it agrees with EPANET's own solution to EPANET's
 * accuracy (docs/modelling.md §2.4 states the differences measured on Net1 and Net3). Every
 * derived value is in im->derived with its rule, every component's line in im->sources; the
 * water subsystems follow p->water (one, or parts of the network graph; area and zone are
 * power rules).
 *
 * Errors (ng_error, pointer "/water", with the file's line where one is to blame):
 * NG_EUNSUPPORTED for a pump rated by POWER, a PRV, PSV, PBV or FCV that is active or a GPV that
 * is not closed (the pump or valve and its line named); NG_EINVAL for a pump curve EPANET cannot
 * fit (its error 227), a tank volume curve that does not rise at the initial level, a malformed
 * control, a junction with demand that no open link joins to a reservoir or tank, p->water by
 * area or zone or with parts outside [1, nodes]; NG_ENUMERIC when the hydraulics do not converge
 * or the link statuses do not settle; NG_ETIMEOUT (base NG_BASE_DEADLINE) past p->deadline_s;
 * NG_ENOMEM. im then holds what was translated so far (free it with ng_import_free). Dense: the
 * solve is O(n^3) in the junctions per Newton step, a few seconds at about a thousand junctions.
 * Ids are copied as bytes: the JSON encoder needs them in UTF-8. */
int ng_import_water(ng_import *im, const ng_epanet_network *en, const ng_import_params *p,
                    ng_error *err);

#endif
