/* door.h: the front door of nashgridd's listener. The door accepts each connection itself,
 * terminates TLS when the daemon serves HTTPS (GnuTLS), and relays every byte between the client
 * and libmicrohttpd through a socketpair, judging each request head as it passes (head.h) and
 * following each body to its end (Content-Length, or chunked: flow.h), so that no byte reaches
 * libmicrohttpd that it would answer itself in HTML: a faulty head, a malformed chunked body or a
 * head that comes too slowly is answered by the door, as problem+json, after every answer to the
 * requests passed on before it (flow.h counts them), and the connection closes.
 *
 * A connection is handed to libmicrohttpd (MHD_add_connection of its end of the socketpair) when
 * its first head is sound, so connections refused at once never reach it. One thread, epoll
 * edge-triggered, deadlines checked every 100 ms. Each connection holds two buffers of
 * NG_DOOR_BUFFER bytes; answers are read from libmicrohttpd only as fast as the client takes them,
 * so a slow reader slows libmicrohttpd's writes as it would on a direct socket. */
#ifndef NG_SERVER_DOOR_H
#define NG_SERVER_DOOR_H

#include <stdbool.h>
#include <stddef.h>
#include <sys/socket.h>

#include "head.h"
#include "tls.h"

/* Bytes of each of a connection's two buffers (client to libmicrohttpd, and back). */
#define NG_DOOR_BUFFER ((size_t)32 << 10)

typedef struct ng_door_limits {
  double idle_s;         /* no request line this long after the accept (TLS handshake included),
                          * or no byte this long before the first head: closed without an answer;
                          * a client that takes no byte of its last answers this long: closed */
  double head_s;         /* a head not complete this long after its request line: 408 */
  double reserve_head_s; /* the same for a connection in the probe reserve */
} ng_door_limits;

/* The caller's side, each called on the door's thread. */
typedef struct ng_door_calls {
  /* Whether every slot is taken: the door then stops accepting (new connections wait in the
   * listen backlog) until one frees. */
  bool (*full)(void *cls);
  /* A new connection: returns false to refuse it (closed at once: every slot was taken in the
   * meantime), else true with *reserve telling whether it is in the probe reserve. The door
   * counts it until it is admitted or gone. */
  bool (*arrive)(void *cls, bool *reserve);
  /* A sound first head: fd is libmicrohttpd's end of the connection's socketpair (non-blocking),
   * owned by the callee, which counts the connection from here on. addr is the client's. Returns
   * false when fd was not taken (the connection then ends without an answer, reported gone). */
  bool (*admit)(void *cls, int fd, const struct sockaddr *addr, socklen_t addrlen);
  /* A refused request (status from ng_head_judge or ng_chunks_scan, 408 for a head that came too
   * slowly, 400 for plain HTTP on a TLS listener; h as far as the head got, h->detail the
   * reason): the callee logs and counts it and writes the whole answer (status line, fields,
   * body) into buf, at most cap bytes, returning its length. waited_s is the time since the
   * accept or since the request line. */
  size_t (*refuse)(void *cls, int status, const ng_head *h, bool reserve, double waited_s,
                   char *buf, size_t cap);
  /* A connection not admitted ended: the count drops. */
  void (*gone)(void *cls);
  /* The client socket fd is done, every answer written (and TLS closed): the callee closes it,
   * lingering (linger.h) so that a client still sending gets its answer. */
  void (*finish)(void *cls, int fd);
} ng_door_calls;

typedef struct ng_door ng_door;

/* Opens a listening socket on addr (port 0 picks one) and starts the door's thread; tls NULL
 * serves plain HTTP, else HTTPS with its certificate and key (checked by ng_tls_load). Returns
 * NULL with a one-line reason in err when the socket cannot be bound or listened on, the TLS
 * credentials cannot be set up, or out of memory or threads. */
ng_door *ng_door_start(const struct sockaddr *addr, socklen_t addrlen, const ng_door_limits *lim,
                       const ng_door_calls *calls, void *cls, const ng_tls_pem *tls, char *err,
                       size_t errsize);

/* The port the door listens on. */
unsigned ng_door_port(const ng_door *d);

/* Stops accepting (the listening socket is closed); open connections go on. Thread-safe,
 * idempotent. */
void ng_door_quiesce(ng_door *d);

/* Stops the door: for at most a second it still hands out what libmicrohttpd has written (call
 * it after libmicrohttpd has stopped, so that every answer is written), then closes every
 * connection. d is freed; NULL is ignored. */
void ng_door_stop(ng_door *d);

#endif
