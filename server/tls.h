/* tls.h: the certificate and key nashgridd serves HTTPS with, read and checked before start. */
#ifndef NG_SERVER_TLS_H
#define NG_SERVER_TLS_H

#include <stdbool.h>
#include <stddef.h>

/* Largest certificate or key file read, in bytes. */
#define NG_TLS_FILE_MAX ((size_t)1 << 20)

/* PEM texts, NUL-terminated, owned (ng_tls_pem_free). */
typedef struct ng_tls_pem {
  char *cert;
  char *key;
} ng_tls_pem;

/* Reads cert_path (a PEM certificate or chain) and key_path (its PEM private key) and checks with
 * GnuTLS that they parse and belong together. Returns false with a one-line reason in err (the
 * file and GnuTLS's message: unreadable, too large, not PEM, key not matching the certificate);
 * out is then empty. */
bool ng_tls_load(const char *cert_path, const char *key_path, ng_tls_pem *out, char *err,
                 size_t errsize);

/* Wipes the key, frees both texts and empties p. */
void ng_tls_pem_free(ng_tls_pem *p);

#endif
