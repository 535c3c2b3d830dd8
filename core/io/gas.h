/* gas.h: a Matgas case (GasModels) translated into the gas part of a component network, with its
 * steady state as the operating point (docs/modelling.md §2.3, "Gas (Matgas)"). */
#ifndef NG_IO_GAS_H
#define NG_IO_GAS_H

#include "base/error.h"
#include "io/import.h"
#include "io/matgas.h"

/* Component ids: a gas node is "gas-<junction id>" (the smallest id of the junctions it joins), so
 * its state reads "head.gas-10093". */
#define NG_GAS_NODE_PREFIX "gas-"

/* Translates mg into im, in SI units (pressure Pa, mass flow kg/s, capacity kg/Pa, time s):
 * per-unit and 'usc' files are converted as GasModels converts them. Short pipes, open valves,
 * resistors and loss resistors join their junctions into one node (union-find, the smallest id
 * named); closed valves and components out of service (status 0) are left out with a warning. The
 * operating point is the steady state of the nominal flows (receipts inject injection_nominal,
 * deliveries and transfers withdraw withdrawal_nominal, storages 0), with slack junctions at
 * p_nominal, else the junction of the largest receipt as the pressure reference, compressors and
 * regulators at fixed ratios; it is solved by damped Newton and fills im->gas_pressures (every
 * junction in service, by its own id) and im->gas_max_residual. Pipes become Weymouth pipes,
 * compressors the isentropic law of paper eq. (4) fitted to their operating flow (no bus: gas
 * driven), regulators pipes fitted to theirs; every node but the references is a storage whose
 * capacity is its line pack (and the storage table's reservoir), with its operating pressure as
 * head and its nominal net withdrawal as demand, so the assembled model needs no steady-state
 * solve and its imbalances are the Newton residual. Every rule is in docs/modelling.md; every
 * derived value is listed in im->derived, every node's junctions and its receipts, deliveries,
 * transfers and storages in im->sources, pressures outside [p_min, p_max] in im->warnings.
 *
 * Errors (pointer "/gas", with the file's line where one is to blame): NG_EINVAL for a value the
 * translation cannot use (a pipe without a positive diameter, length or friction factor, a
 * per-unit file without base_pressure or base_length, a slack junction without a positive
 * p_nominal), a group of junctions without a receipt or slack junction, or a steady state that
 * fails (the message gives the residual); NG_ETOOBIG when the Newton system would exceed 6000
 * unknowns; NG_ETIMEOUT past p->deadline_s; NG_ENOMEM. On error im may hold part of the gas
 * network: the caller frees it with ng_import_free. */
int ng_import_gas(ng_import *im, const ng_matgas_case *mg, const ng_import_params *p,
                  ng_error *err);

#endif
