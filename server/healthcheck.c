/* healthcheck.c: a minimal HTTP/1.0 client for GET /healthz on the loopback interface. */
#include "healthcheck.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <stdio.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

int ng_healthcheck_probe(unsigned port, double timeout_s) {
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
  if (connect(fd, (struct sockaddr *)&addr, sizeof addr) == 0) {
    static const char req[] = "GET /healthz HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n";
    if (send(fd, req, sizeof req - 1, MSG_NOSIGNAL) == (ssize_t)(sizeof req - 1)) {
      char buf[64] = {0};
      size_t got = 0;
      ssize_t n;
      while (got < sizeof buf - 1 && (n = recv(fd, buf + got, sizeof buf - 1 - got, 0)) > 0)
        got += (size_t)n;
      /* "HTTP/1.x 200 ..." */
      if (got >= 12 && strncmp(buf, "HTTP/1.", 7) == 0)
        sscanf(buf + 9, "%3d", &status);
    }
  }
  close(fd);
  return status == 200 ? 0 : 1;
}
