/* examples.h: the embedded example networks and requests (the paper-like city is the default). */
#ifndef NG_EXAMPLES_H
#define NG_EXAMPLES_H

#include <jansson.h>

/* The network object of a named example ({"components": {...}}), a new reference, or NULL when
 * there is no such example. "city" always exists. */
json_t *ng_api_example_network(const char *name);

#endif
