/* guard.h: deadlines of each connection that libmicrohttpd's idle timeout does not give: a
 * request's head must be in within a deadline (a client sending a header line a second is never
 * idle), its body must arrive at a minimum rate, and a connection between requests is closed
 * after the idle time even when it trickles bytes. One thread checks every connection a few
 * times a second and ends those past their deadline. */
#ifndef NG_SERVER_GUARD_H
#define NG_SERVER_GUARD_H

#include <stdbool.h>
#include <stddef.h>

/* Where a connection stands. */
typedef enum {
  NG_GUARD_IDLE, /* between requests: no request line yet */
  NG_GUARD_HEAD, /* the request line is in, the head is not complete */
  NG_GUARD_BODY, /* the head is in, the body is arriving */
  NG_GUARD_BUSY, /* the request is being answered: no deadline here */
  NG_GUARD_SEND  /* its answer is being read by the client: at a minimum rate after a grace */
} ng_guard_phase;

typedef struct ng_guard_limits {
  double idle_s;         /* IDLE longer than this: closed without an answer */
  double head_s;         /* HEAD longer than this: 408 */
  double reserve_head_s; /* the same for a connection in the reserve (probes send at once) */
  double body_grace_s;   /* BODY: no rate is asked for during the first seconds */
  double min_body_rate;  /* BODY: bytes per second on average after the grace, else 408 */
  double send_grace_s;   /* SEND: no rate is asked for during the first seconds */
  double min_send_rate;  /* SEND: bytes per second handed out on average after it, else closed;
                          * 0: none */
} ng_guard_limits;

/* One connection, as the guard sees it. The caller reads fd, route and reserve; the rest is the
 * guard's (under its lock). */
typedef struct ng_guard_conn {
  int fd;       /* a descriptor of the connection's socket of the guard's own */
  bool reserve; /* opened over the configured connection limit: probes only */
  size_t route; /* the caller's label of the current request, for the expiry callback */
  /* The guard's. */
  ng_guard_phase phase;
  double since_s; /* base/clock.h: when the phase began */
  size_t body_bytes;
  bool expired;
  struct ng_guard_conn *prev, *next;
} ng_guard_conn;

/* Called on the guard's thread, under its lock, for a connection past its deadline in phase
 * (HEAD, BODY or SEND, where nothing may be written: IDLE ones close without a call) after waited_s
 * seconds in it: it may write an answer on c->fd (non-blocking) and must not call back into the
 * guard. The guard then shuts the socket down, so libmicrohttpd closes the connection at its next
 * read. */
typedef void (*ng_guard_expiry)(void *cls, const ng_guard_conn *c, ng_guard_phase phase,
                                double waited_s);

typedef struct ng_guard ng_guard;

/* Starts the checking thread (every 100 ms). Returns NULL when out of memory or the thread cannot
 * start. limits is copied; cls is passed to expired. */
ng_guard *ng_guard_start(const ng_guard_limits *limits, ng_guard_expiry expired, void *cls);

/* Follows a new connection on socket fd (duplicated: the guard's descriptor stays valid until
 * ng_guard_close, whatever libmicrohttpd does with its own), IDLE from now. Returns NULL when out
 * of memory or descriptors (the connection then simply goes unguarded). Thread-safe. */
ng_guard_conn *ng_guard_open(ng_guard *g, int fd, bool reserve);

/* Moves c to phase (its clock restarts) with route as its label. Thread-safe. */
void ng_guard_enter(ng_guard *g, ng_guard_conn *c, ng_guard_phase phase, size_t route);

/* Counts n more bytes of c's phase: body bytes received (BODY), answer bytes handed to the
 * connection (SEND). Thread-safe. */
void ng_guard_body(ng_guard *g, ng_guard_conn *c, size_t n);

/* Whether the guard has ended c (its answer, if any, is written). Thread-safe. */
bool ng_guard_expired(ng_guard *g, ng_guard_conn *c);

/* Stops following c and frees it; returns its descriptor, which the caller now owns (to close,
 * or to linger on). c NULL returns -1. Thread-safe. */
int ng_guard_close(ng_guard *g, ng_guard_conn *c);

/* Stops the thread; connections still followed are freed and their descriptors closed. g is
 * freed; NULL is ignored. */
void ng_guard_stop(ng_guard *g);

#endif
