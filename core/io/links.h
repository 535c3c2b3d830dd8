/* links.h: the interdependencies between the imported networks, as the InfrastructureModels
 * linking document states them (`it.dep.delivery_gen`, `it.dep.pump_load`) and as nashgrid's own
 * entries in the same document add them (`it.nashgrid.gen_cooling`, `.treatment_plant`,
 * `.compressor_bus`), applied to the couplings of the component network (docs/modelling.md §2.5).
 * The JSON is decoded in api/; this is the plain form. */
#ifndef NG_IO_LINKS_H
#define NG_IO_LINKS_H

#include <stdbool.h>
#include <stddef.h>

#include "base/error.h"
#include "io/epanet.h"
#include "io/import.h"
#include "io/matgas.h"
#include "io/matpower.h"

#define NG_LINK_ID_MAX 40

/* One link. key is the entry's name in its table ("1"), used in pointers
 * ("/links/it/dep/delivery_gen/1"); ids are the files' own, as strings. */
typedef enum ng_link_kind {
  NG_LINK_DELIVERY_GEN = 0,  /* a gas delivery fuels a generator (heat-rate curve) */
  NG_LINK_PUMP_LOAD = 1,     /* a water pump is an electric load (a MATPOWER load) */
  NG_LINK_GEN_COOLING = 2,   /* a generator draws cooling water at a water node */
  NG_LINK_TREATMENT = 3,     /* a treatment plant at a water node is an electric load at a bus */
  NG_LINK_COMPRESSOR_BUS = 4 /* an electrically driven compressor is a load at a bus */
} ng_link_kind;

typedef struct ng_link {
  ng_link_kind kind;
  char key[NG_LINK_ID_MAX];
  bool active;            /* status 1 (0: the link is listed but out of service) */
  char a[NG_LINK_ID_MAX]; /* delivery, pump, gen, water node, compressor */
  char b[NG_LINK_ID_MAX]; /* gen, load, water node, bus, bus */
  double heat_rate[3];    /* delivery_gen: quadratic, linear, constant terms, J/s of P in MW */
  double withdrawal_m3s;  /* gen_cooling, treatment_plant: water drawn at the operating point */
  double power_mw;        /* treatment_plant: its electric load at the operating point */
  double efficiency;      /* compressor_bus and pump_load: drive efficiency (0: default) */
} ng_link;

typedef struct ng_links {
  ng_link *items;
  size_t n;
  bool synthetic; /* it.nashgrid.synthetic: the document says it is made up */
} ng_links;

/* Applies links to im, whose power, gas and water parts are already translated (each part may
 * be missing: a link that needs it is an error). Components are found through im->sources
 * (a generator by its mpc.gen row, a delivery by its id, a bus by its id, a load by its
 * PowerModels number: the k-th bus with PD or QD non-zero). Each coupling coefficient goes into
 * im->derived with its rule. Errors: NG_ENOTFOUND (pointer "/links/it/dep/<table>/<key>/...")
 * for an id no file has, NG_EINVAL for a link needing a missing network or a coefficient that
 * is not finite, NG_ENOMEM. mp, mg, en may be NULL when the request has no such file. */
int ng_import_links(ng_import *im, const ng_links *links, const ng_matpower_case *mp,
                    const ng_matgas_case *mg, const ng_epanet_network *en,
                    const ng_import_params *p, ng_error *err);

void ng_links_free(ng_links *l);

#endif
