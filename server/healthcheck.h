/* healthcheck.h: `nashgridd --healthcheck`, a probe for container HEALTHCHECKs without curl. */
#ifndef NG_SERVER_HEALTHCHECK_H
#define NG_SERVER_HEALTHCHECK_H

/* Sends GET /healthz to 127.0.0.1:port and returns 0 when the answer is 200, 1 otherwise
 * (refused, timed out after timeout_s, or another status). */
int ng_healthcheck_probe(unsigned port, double timeout_s);

#endif
