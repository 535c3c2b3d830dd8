/* tls.c: PEM certificate and key files for HTTPS, checked with GnuTLS before libmicrohttpd sees
 * them so that a bad file is refused with its own reason. */
#include "tls.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gnutls/gnutls.h>

/* Reads a whole file of at most NG_TLS_FILE_MAX bytes into a NUL-terminated buffer. */
static char *read_file(const char *path, const char *flag, size_t *len, char *err, size_t errsize) {
  FILE *f = fopen(path, "rb");
  if (!f) {
    snprintf(err, errsize, "%s %s: %s", flag, path, strerror(errno));
    return NULL;
  }
  char *buf = malloc(NG_TLS_FILE_MAX + 1);
  if (!buf) {
    fclose(f);
    snprintf(err, errsize, "%s %s: out of memory", flag, path);
    return NULL;
  }
  size_t n = fread(buf, 1, NG_TLS_FILE_MAX + 1, f);
  bool failed = ferror(f) != 0;
  fclose(f);
  if (failed || n > NG_TLS_FILE_MAX || n == 0) {
    snprintf(err, errsize, "%s %s: %s", flag, path,
             failed ? "read error"
             : n    ? "larger than 1 MiB"
                    : "the file is empty");
    free(buf);
    return NULL;
  }
  buf[n] = '\0';
  *len = n;
  return buf;
}

bool ng_tls_load(const char *cert_path, const char *key_path, ng_tls_pem *out, char *err,
                 size_t errsize) {
  out->cert = out->key = NULL;
  size_t cert_len = 0, key_len = 0;
  char *cert = read_file(cert_path, "--tls-cert", &cert_len, err, errsize);
  if (!cert)
    return false;
  char *key = read_file(key_path, "--tls-key", &key_len, err, errsize);
  if (!key) {
    free(cert);
    return false;
  }
  gnutls_certificate_credentials_t cred;
  int rc = gnutls_certificate_allocate_credentials(&cred);
  if (rc >= 0) {
    gnutls_datum_t c = {(unsigned char *)cert, (unsigned)cert_len};
    gnutls_datum_t k = {(unsigned char *)key, (unsigned)key_len};
    rc = gnutls_certificate_set_x509_key_mem(cred, &c, &k, GNUTLS_X509_FMT_PEM);
    gnutls_certificate_free_credentials(cred);
  }
  if (rc < 0) {
    snprintf(err, errsize, "--tls-cert %s / --tls-key %s: %s", cert_path, key_path,
             gnutls_strerror(rc));
    out->cert = cert;
    out->key = key;
    ng_tls_pem_free(out);
    return false;
  }
  out->cert = cert;
  out->key = key;
  return true;
}

void ng_tls_pem_free(ng_tls_pem *p) {
  if (p->key) {
    volatile char *k = p->key;
    for (size_t i = 0; k[i]; i++)
      k[i] = 0;
  }
  free(p->key);
  free(p->cert);
  p->cert = p->key = NULL;
}
