/* door.h: the front door of a plain-HTTP listener. nashgridd accepts each connection itself,
 * peeks at its first request head (recv with MSG_PEEK: nothing is consumed) and judges it
 * (head.h) before libmicrohttpd sees a byte: a sound head is handed over untouched
 * (MHD_add_connection), a faulty one is answered by the caller as problem+json and the
 * connection closed, and one that does not arrive in time is answered 408. One thread, epoll
 * edge-triggered (a peek leaves the bytes readable), deadlines checked every 100 ms. */
#ifndef NG_SERVER_DOOR_H
#define NG_SERVER_DOOR_H

#include <stdbool.h>
#include <stddef.h>
#include <sys/socket.h>

#include "head.h"

typedef struct ng_door_limits {
  double idle_s;         /* no request line this long after the accept, or no byte this long:
                          * closed without an answer */
  double head_s;         /* the head not complete this long after its request line: 408 */
  double reserve_head_s; /* the same for a connection in the probe reserve */
} ng_door_limits;

/* The caller's side, each called on the door's thread. */
typedef struct ng_door_calls {
  /* Whether every slot is taken: the door then stops accepting (new connections wait in the
   * listen backlog, as libmicrohttpd leaves them at its limit) until one frees. */
  bool (*full)(void *cls);
  /* A new connection: returns false to refuse it (closed at once: every slot was taken in the
   * meantime), else true with *reserve telling whether it is in the probe reserve. */
  bool (*arrive)(void *cls, bool *reserve);
  /* A sound head: fd (non-blocking, its bytes unread) is handed over and owned by the callee,
   * which counts the connection from here on. */
  void (*admit)(void *cls, int fd, const struct sockaddr *addr, socklen_t addrlen);
  /* A refused head (status from ng_head_judge, or 408 when it came too slowly, h then as far
   * as it got): the callee writes the answer on fd (non-blocking), logs and counts it, and owns
   * fd from here on. waited_s is the time since the accept. */
  void (*refuse)(void *cls, int fd, int status, const ng_head *h, bool reserve, double waited_s);
  /* A connection closed without an answer (idle, or its peer went away): the count drops. */
  void (*gone)(void *cls);
} ng_door_calls;

typedef struct ng_door ng_door;

/* Opens a listening socket on addr (port 0 picks one) and starts the door's thread. Returns NULL
 * when the socket cannot be bound or listened on, or out of memory or threads (errno kept). */
ng_door *ng_door_start(const struct sockaddr *addr, socklen_t addrlen, const ng_door_limits *lim,
                       const ng_door_calls *calls, void *cls);

/* The port the door listens on. */
unsigned ng_door_port(const ng_door *d);

/* Stops accepting (the listening socket is closed); connections waiting for their head are still
 * judged. Thread-safe, idempotent. */
void ng_door_quiesce(ng_door *d);

/* Stops the thread and closes every connection still waiting (each reported gone). d is freed;
 * NULL is ignored. */
void ng_door_stop(ng_door *d);

#endif
