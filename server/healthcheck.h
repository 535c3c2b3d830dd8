/* healthcheck.h: `nashgridd --healthcheck`, a probe for container HEALTHCHECKs without curl. */
#ifndef NG_SERVER_HEALTHCHECK_H
#define NG_SERVER_HEALTHCHECK_H

#include <stdbool.h>

/* Sends GET /healthz to 127.0.0.1:port and returns 0 when the answer is 200, 1 otherwise
 * (refused, timed out after timeout_s, or another status). With tls the request goes over TLS
 * (GnuTLS, default priorities) without verifying the certificate: it probes the liveness of the
 * local process, which may hold a certificate for a public name, not its authenticity. */
int ng_healthcheck_probe(unsigned port, bool tls, double timeout_s);

#endif
