/* healthcheck.c: a minimal HTTP/1.0 client for GET /healthz on the loopback interface, in plain
 * text or over TLS. */
#include "healthcheck.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <stdio.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <gnutls/gnutls.h>

static const char request_text[] = "GET /healthz HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n";

/* The status of an answer beginning "HTTP/1.x 200 ...", or 0. */
static int status_of(const char *buf, size_t got) {
  int status = 0;
  if (got >= 12 && strncmp(buf, "HTTP/1.", 7) == 0)
    sscanf(buf + 9, "%3d", &status);
  return status;
}

static int plain_exchange(int fd) {
  if (send(fd, request_text, sizeof request_text - 1, MSG_NOSIGNAL) !=
      (ssize_t)(sizeof request_text - 1))
    return 0;
  char buf[64] = {0};
  size_t got = 0;
  ssize_t n;
  while (got < sizeof buf - 1 && (n = recv(fd, buf + got, sizeof buf - 1 - got, 0)) > 0)
    got += (size_t)n;
  return status_of(buf, got);
}

/* The same exchange inside a TLS session on fd; 0 on any TLS failure. The socket's receive and
 * send timeouts bound every step; the handshake has its own timeout as well. */
static int tls_exchange(int fd, unsigned timeout_ms) {
  gnutls_session_t session;
  gnutls_certificate_credentials_t cred;
  if (gnutls_certificate_allocate_credentials(&cred) < 0)
    return 0;
  int status = 0;
  if (gnutls_init(&session, GNUTLS_CLIENT) < 0) {
    gnutls_certificate_free_credentials(cred);
    return 0;
  }
  if (gnutls_set_default_priority(session) >= 0 &&
      gnutls_credentials_set(session, GNUTLS_CRD_CERTIFICATE, cred) >= 0) {
    gnutls_transport_set_int(session, fd);
    gnutls_handshake_set_timeout(session, timeout_ms);
    int rc;
    do
      rc = gnutls_handshake(session);
    while (rc < 0 && !gnutls_error_is_fatal(rc));
    if (rc >= 0 && gnutls_record_send(session, request_text, sizeof request_text - 1) ==
                       (ssize_t)(sizeof request_text - 1)) {
      char buf[64] = {0};
      size_t got = 0;
      ssize_t n;
      while (got < sizeof buf - 1) {
        n = gnutls_record_recv(session, buf + got, sizeof buf - 1 - got);
        if (n == GNUTLS_E_INTERRUPTED)
          continue; /* GNUTLS_E_AGAIN is the socket's timeout: give up */
        if (n <= 0)
          break;
        got += (size_t)n;
      }
      status = status_of(buf, got);
      gnutls_bye(session, GNUTLS_SHUT_WR);
    }
  }
  gnutls_deinit(session);
  gnutls_certificate_free_credentials(cred);
  return status;
}

int ng_healthcheck_probe(unsigned port, bool tls, double timeout_s) {
  int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0)
    return 1;
  struct timeval tv = {(time_t)timeout_s,
                       (suseconds_t)((timeout_s - (double)(long)timeout_s) * 1e6)};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
  struct sockaddr_in addr = {0};
  addr.sin_family = AF_INET;
  addr.sin_port = htons((uint16_t)port);
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  int status = 0;
  if (connect(fd, (struct sockaddr *)&addr, sizeof addr) == 0)
    status = tls ? tls_exchange(fd, (unsigned)(timeout_s * 1000.0)) : plain_exchange(fd);
  close(fd);
  return status == 200 ? 0 : 1;
}
