/* door.c: the listener that relays every connection to libmicrohttpd, judging each request. */
#define _GNU_SOURCE /* accept4 */
#include "door.h"

#include <errno.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/epoll.h>
#include <unistd.h>

#include <gnutls/gnutls.h>

#include "base/clock.h"
#include "flow.h"

#define CHECK_MS 100
#define EVENTS 64
#define BACKLOG 511
/* GnuTLS's defaults with TLS 1.2 and 1.3 only. */
#define TLS_PRIORITY "NORMAL:-VERS-ALL:+VERS-TLS1.3:+VERS-TLS1.2"
/* The most bytes GnuTLS takes in one record. */
#define TLS_RECORD ((size_t)16384)
/* libmicrohttpd's end of a socketpair holds at most about this much unread (the kernel doubles
 * it): little more than a socket's own buffer, so that slow readers are seen as slow. */
#define PAIR_BUFFER 65536
/* After the door shut libmicrohttpd's input over a refused body, it waits this long for the close
 * before closing itself. */
#define SHUT_WAIT_S 2.0
/* How long ng_door_stop still hands out answers. */
#define STOP_FLUSH_S 1.0

/* Results of one read or write on a client. */
enum { IO_AGAIN = -1, IO_FAIL = -2 };

typedef enum {
  P_HANDSHAKE, /* TLS: before the handshake ends */
  P_OPEN,      /* relaying */
  P_REFUSE,    /* a request is refused: its answer waits for the answers before it */
  P_CLOSING    /* the last bytes go out, then the connection ends */
} phase;

/* Where the client's bytes stand: in a head, or in a body of known length or chunked. */
typedef enum { R_HEAD, R_LENGTH, R_CHUNKED } req_state;

typedef struct conn {
  int fd; /* the client's socket */
  int up; /* the door's end of the socketpair to libmicrohttpd; -1 before admission or after */
  gnutls_session_t tls; /* NULL: plain */
  phase phase;
  bool reserve, admitted, dead;
  /* Whether each socket may be read or written (edge-triggered epoll): a read is cleared when it
   * finds nothing or less than it asked for, a write when it cannot go on; writability is asked
   * of epoll only while a write waits (watch_*), else writes are just tried. */
  bool cl_in, cl_out, up_in, up_out;
  bool cl_watch_out, up_watch_out;
  bool cl_hup, up_hup; /* epoll said the peer's end came: only a read of 0 (or an error) ends
                        * the reads then, not a short one (the end's edge has been told) */
  bool hello;          /* TLS: the first byte has come (plain HTTP was looked for) */
  bool queued;         /* on the door's list of connections to pump again */
  struct conn *queue_next;
  struct sockaddr_storage addr;
  socklen_t addrlen;
  double accepted_s; /* base/clock.h */
  double line_s;     /* when the current head's request line was first seen complete; 0 before */
  double last_s;     /* when bytes last moved to or from the client */
  double shut_s;     /* when libmicrohttpd's input was shut over a refused body */
  /* Client to libmicrohttpd: in[0, in_sent) is written, [in_sent, in_ok) may be, [in_ok, in_scan)
   * is scanned but held (an element not complete yet), [in_scan, in_len) is not scanned. */
  size_t in_len, in_ok, in_sent, in_scan;
  req_state req;
  unsigned long long left; /* R_LENGTH: body bytes to come */
  ng_chunks chunks;        /* R_CHUNKED */
  bool client_eof;         /* the client will send no more */
  bool up_shut;            /* libmicrohttpd's input is shut */
  bool up_eof;             /* libmicrohttpd closed */
  /* libmicrohttpd to client: out[out_sent, out_len) is to write. */
  size_t out_len, out_sent;
  bool tls_again; /* a record send returned GNUTLS_E_AGAIN: retry it with NULL, 0 */
  ng_replies replies;
  /* P_REFUSE */
  int refusal;
  bool refusal_passed; /* the refused request's head went to libmicrohttpd (a faulty body) */
  double refusal_waited_s;
  ng_head rh;
  struct conn *prev, *next;
  char in[NG_DOOR_BUFFER], out[NG_DOOR_BUFFER];
} conn;

struct ng_door {
  ng_door_limits lim;
  ng_door_calls calls;
  void *cls;
  int listen_fd;  /* -1 once closed (door thread only) */
  bool listening; /* in the epoll set (door thread only) */
  int epoll_fd;
  unsigned port;
  atomic_bool quiesce, stop;
  pthread_t thread;
  gnutls_certificate_credentials_t cred; /* NULL: plain HTTP */
  gnutls_priority_t priority;
  conn *list;  /* door thread only */
  conn *dead;  /* ended in this batch of events, freed after it (door thread only) */
  conn *queue; /* stopped by the round limit with bytes still to move (door thread only) */
};

static const gnutls_datum_t alpn_http11 = {(unsigned char *)"http/1.1", 8};

/* ---- reading and writing ---- */

static bool again(int e) {
  return e == EAGAIN || e == EWOULDBLOCK || e == EINTR;
}

/* Reads the client into buf: bytes, 0 at its end, IO_AGAIN or IO_FAIL. */
static long client_recv(conn *c, char *buf, size_t cap) {
  if (!c->tls) {
    ssize_t n = recv(c->fd, buf, cap, 0);
    if (n >= 0)
      return (long)n;
    return again(errno) ? IO_AGAIN : IO_FAIL;
  }
  ssize_t n = gnutls_record_recv(c->tls, buf, cap);
  if (n >= 0)
    return (long)n;
  if (n == GNUTLS_E_AGAIN || n == GNUTLS_E_INTERRUPTED)
    return IO_AGAIN;
  /* A peer that closes the TCP connection without close_notify has still ended its requests. */
  if (n == GNUTLS_E_PREMATURE_TERMINATION)
    return 0;
  return IO_FAIL;
}

/* Writes buf to the client: bytes written, IO_AGAIN or IO_FAIL. */
static long client_send(conn *c, const char *buf, size_t len) {
  if (!c->tls) {
    ssize_t n = send(c->fd, buf, len, MSG_NOSIGNAL);
    if (n >= 0)
      return (long)n;
    return again(errno) ? IO_AGAIN : IO_FAIL;
  }
  /* A record that could not all go out is retried as GnuTLS keeps it: with NULL, 0. */
  ssize_t n = c->tls_again ? gnutls_record_send(c->tls, NULL, 0)
                           : gnutls_record_send(c->tls, buf, len < TLS_RECORD ? len : TLS_RECORD);
  c->tls_again = n == GNUTLS_E_AGAIN || n == GNUTLS_E_INTERRUPTED;
  if (n >= 0)
    return (long)n;
  return c->tls_again ? IO_AGAIN : IO_FAIL;
}

/* ---- the life of a connection ---- */

static void unlink_conn(ng_door *d, conn *c) {
  if (c->prev)
    c->prev->next = c->next;
  else
    d->list = c->next;
  if (c->next)
    c->next->prev = c->prev;
  c->prev = c->next = NULL;
}

static void close_up(ng_door *d, conn *c) {
  if (c->up < 0)
    return;
  epoll_ctl(d->epoll_fd, EPOLL_CTL_DEL, c->up, NULL);
  close(c->up);
  c->up = -1;
}

/* Ends c: answered (its answers written: TLS is closed and the socket lingers) or not (closed at
 * once). The memory goes when the current batch of events is handled. */
static void end(ng_door *d, conn *c, bool answered) {
  if (c->dead)
    return;
  c->dead = true;
  unlink_conn(d, c);
  close_up(d, c);
  epoll_ctl(d->epoll_fd, EPOLL_CTL_DEL, c->fd, NULL);
  if (c->tls) {
    if (answered)
      gnutls_bye(c->tls, GNUTLS_SHUT_WR); /* one try: the socket is non-blocking */
    gnutls_deinit(c->tls);
    c->tls = NULL;
  }
  if (answered && !c->client_eof)
    d->calls.finish(d->cls, c->fd);
  else
    close(c->fd);
  if (!c->admitted)
    d->calls.gone(d->cls);
  if (c->queued)
    return; /* freed when it comes off the queue */
  c->next = d->dead;
  d->dead = c;
}

static void free_dead(ng_door *d) {
  while (d->dead) {
    conn *c = d->dead;
    d->dead = c->next;
    free(c);
  }
}

static double head_limit(const ng_door *d, const conn *c) {
  return c->reserve ? d->lim.reserve_head_s : d->lim.head_s;
}

/* Refuses the request at hand with status (h its head as far as it got); passed says whether its
 * head went to libmicrohttpd, whose input is then shut so that it drops the request. */
static void refuse(conn *c, int status, const ng_head *h, bool passed, double waited_s) {
  c->phase = P_REFUSE;
  c->refusal = status;
  c->refusal_passed = passed;
  c->refusal_waited_s = waited_s;
  c->rh = *h;
}

/* Hands the connection to libmicrohttpd through a new socketpair. */
static bool admit(ng_door *d, conn *c) {
  int sv[2];
  if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0, sv) != 0)
    return false;
  int size = PAIR_BUFFER;
  setsockopt(sv[0], SOL_SOCKET, SO_SNDBUF, &size, sizeof size);
  setsockopt(sv[1], SOL_SOCKET, SO_SNDBUF, &size, sizeof size);
  /* The socketpair's events are told from the client's by the pointer's low bit. */
  struct epoll_event ev = {.events = EPOLLIN | EPOLLRDHUP | EPOLLET, .data.ptr = (char *)c + 1};
  if (epoll_ctl(d->epoll_fd, EPOLL_CTL_ADD, sv[0], &ev) != 0) {
    close(sv[0]);
    close(sv[1]);
    return false;
  }
  c->up = sv[0];
  c->up_in = c->up_out = true;
  if (!d->calls.admit(d->cls, sv[1], (struct sockaddr *)&c->addr, c->addrlen)) {
    close_up(d, c);
    return false;
  }
  c->admitted = true;
  return true;
}

/* Scans the client's bytes: judges a head, follows a body. Returns whether anything changed. */
static bool scan(ng_door *d, conn *c) {
  if (c->req == R_HEAD) {
    if (c->in_len == c->in_ok)
      return false;
    ng_head h;
    int verdict = ng_head_judge(c->in + c->in_ok, c->in_len - c->in_ok, &h);
    if (verdict == NG_HEAD_INCOMPLETE) {
      if (h.line_complete && c->line_s == 0.0)
        c->line_s = ng_clock_s();
      return false;
    }
    if (verdict != NG_HEAD_SOUND) {
      refuse(c, verdict, &h, false, ng_clock_s() - (c->line_s ? c->line_s : c->accepted_s));
      return true;
    }
    /* Answers are matched to at most NG_REPLIES_MAX pipelined requests: more wait. */
    if (ng_replies_pending(&c->replies) >= NG_REPLIES_MAX)
      return false;
    if (!c->admitted && !admit(d, c)) {
      end(d, c, false);
      return true;
    }
    ng_replies_expect(&c->replies, h.head_method);
    c->in_ok = c->in_scan = c->in_ok + h.head_len;
    c->line_s = 0.0;
    if (h.chunked) {
      c->req = R_CHUNKED;
      ng_chunks_init(&c->chunks);
    } else if (h.length > 0) {
      c->req = R_LENGTH;
      c->left = h.length;
    }
    return true;
  }
  if (c->in_scan == c->in_len)
    return false;
  if (c->req == R_LENGTH) {
    size_t n = c->in_len - c->in_scan;
    if (n > c->left)
      n = (size_t)c->left;
    c->left -= n;
    c->in_ok = c->in_scan += n;
    if (c->left == 0)
      c->req = R_HEAD;
    return true;
  }
  size_t used = 0;
  int v = ng_chunks_scan(&c->chunks, c->in + c->in_scan, c->in_len - c->in_scan, &used);
  if (v == NG_FLOW_MORE) {
    c->in_scan = c->in_len;
    c->in_ok = c->in_scan - ng_chunks_held(&c->chunks);
  } else if (v == NG_FLOW_END) {
    c->in_ok = c->in_scan += used;
    c->req = R_HEAD;
  } else {
    ng_head h;
    memset(&h, 0, sizeof h);
    snprintf(h.detail, sizeof h.detail, "%s", c->chunks.detail);
    refuse(c, v, &h, true, 0.0);
  }
  return true;
}

/* Writes the refusal's answer after every answer before it, or gives it up when libmicrohttpd
 * closed without those answers, then closes. Returns whether anything changed. */
static bool settle_refusal(ng_door *d, conn *c) {
  if (c->out_sent < c->out_len)
    return false;
  bool answer;
  if (!c->refusal_passed) {
    /* Every request passed on is answered; libmicrohttpd then gets the end of its input. */
    bool answered = ng_replies_pending(&c->replies) == 0 && !ng_replies_busy(&c->replies);
    if (c->admitted && !answered && !c->up_eof)
      return false;
    answer = !c->admitted || answered;
  } else {
    /* The refused request's head went on: libmicrohttpd's input is shut once the bytes before
     * the fault are in, and it drops the request and closes, unless it has answered it already
     * (a 413 before the body, say). */
    if (!c->up_shut) {
      if (c->in_sent < c->in_ok)
        return false;
      shutdown(c->up, SHUT_WR);
      c->up_shut = true;
      c->shut_s = ng_clock_s();
    }
    if (!c->up_eof)
      return false;
    answer = ng_replies_pending(&c->replies) == 1 && !ng_replies_busy(&c->replies);
  }
  close_up(d, c);
  if (answer) {
    c->out_len = d->calls.refuse(d->cls, c->refusal, &c->rh, c->reserve, c->refusal_waited_s,
                                 c->out, sizeof c->out);
    c->out_sent = 0;
  }
  c->phase = P_CLOSING;
  return true;
}

static bool look_for_plain_http(conn *c);

/* Asks epoll for fd's writability (with its readability, always asked) or stops asking. */
static void watch_out(ng_door *d, int fd, void *ptr, bool *watching, bool want) {
  if (*watching == want)
    return;
  struct epoll_event ev = {.events = EPOLLIN | EPOLLRDHUP | EPOLLET | (want ? EPOLLOUT : 0),
                           .data.ptr = ptr};
  if (epoll_ctl(d->epoll_fd, EPOLL_CTL_MOD, fd, &ev) == 0)
    *watching = want;
}

static void pump_bytes(ng_door *d, conn *c);

/* Moves c's bytes (pump_bytes), then asks epoll for writability where a write waits: during the
 * TLS handshake (GnuTLS may wait to write), or with bytes left that a socket did not take. */
static void pump(ng_door *d, conn *c) {
  pump_bytes(d, c);
  if (c->dead)
    return;
  bool hs = c->phase == P_HANDSHAKE;
  if (!hs && c->out_sent == c->out_len)
    c->cl_out = true; /* nothing waits: the next write is just tried */
  watch_out(d, c->fd, c, &c->cl_watch_out, hs || !c->cl_out);
  if (c->up >= 0) {
    if (c->in_sent == c->in_ok)
      c->up_out = true;
    watch_out(d, c->up, (char *)c + 1, &c->up_watch_out, !c->up_out);
  }
}

/* Moves c's bytes every way they can go until none can. After ROUNDS rounds that all moved
 * something it stops, so that one busy connection does not hold the others, and queues c to go
 * on after the current batch of events (edge-triggered events would not come again). */
#define ROUNDS 64
static void pump_bytes(ng_door *d, conn *c) {
  for (int round = 0; !c->dead; round++) {
    if (round == ROUNDS) {
      if (!c->queued) {
        c->queued = true;
        c->queue_next = d->queue;
        d->queue = c;
      }
      return;
    }
    bool moved = false;
    if (c->phase == P_HANDSHAKE && !c->hello && !look_for_plain_http(c))
      return;
    if (c->phase == P_HANDSHAKE) {
      int rc = gnutls_handshake(c->tls);
      if (rc == GNUTLS_E_AGAIN || rc == GNUTLS_E_INTERRUPTED)
        return;
      if (rc < 0) {
        end(d, c, false);
        return;
      }
      c->phase = P_OPEN;
      moved = true;
    }
    /* The client's bytes, while its requests are judged. */
    if (c->phase == P_OPEN && c->cl_in && !c->client_eof && c->in_len < sizeof c->in) {
      size_t room = sizeof c->in - c->in_len;
      long n = client_recv(c, c->in + c->in_len, room);
      /* Over TLS a short read is one record: only GnuTLS's EAGAIN says the socket is empty. */
      c->cl_in = n != IO_AGAIN && (c->tls || c->cl_hup || n <= 0 || (size_t)n == room);
      if (n == IO_FAIL) {
        end(d, c, false);
        return;
      }
      if (n >= 0) {
        c->last_s = ng_clock_s();
        moved = true;
        if (n == 0)
          c->client_eof = true;
        c->in_len += (size_t)n;
      }
    }
    /* Every head and body that is in, judged before any goes on: one write for them all. */
    while (c->phase == P_OPEN && !c->dead && scan(d, c))
      moved = true;
    if (c->dead)
      return;
    /* ... on to libmicrohttpd. */
    if (c->up >= 0 && c->up_out && !c->up_shut && c->in_sent < c->in_ok) {
      ssize_t n = send(c->up, c->in + c->in_sent, c->in_ok - c->in_sent, MSG_NOSIGNAL);
      c->up_out = n >= 0 || !again(errno);
      if (n > 0) {
        c->in_sent += (size_t)n;
        moved = true;
      } else if (n < 0 && !again(errno)) {
        c->in_sent = c->in_ok; /* it closed: its end is read next */
        c->up_shut = true;
        moved = true;
      }
    }
    if (c->in_sent > 0 && (c->in_sent == c->in_len || c->in_len == sizeof c->in)) {
      memmove(c->in, c->in + c->in_sent, c->in_len - c->in_sent);
      c->in_len -= c->in_sent;
      c->in_ok -= c->in_sent;
      c->in_scan -= c->in_sent;
      c->in_sent = 0;
    }
    /* A client that has ended: libmicrohttpd gets the end too once its bytes are in (an
     * incomplete head is dropped); a connection never admitted just ends. */
    if (c->phase == P_OPEN && c->client_eof && c->in_sent == c->in_ok) {
      if (!c->admitted) {
        end(d, c, false);
        return;
      }
      if (!c->up_shut && c->up >= 0) {
        shutdown(c->up, SHUT_WR);
        c->up_shut = true;
        moved = true;
      }
    }
    /* libmicrohttpd's answers, as fast as the client takes them. */
    if (c->up >= 0 && c->up_in && !c->up_eof && c->out_len < sizeof c->out) {
      size_t room = sizeof c->out - c->out_len;
      ssize_t n = recv(c->up, c->out + c->out_len, room, 0);
      c->up_in = n > 0 ? c->up_hup || (size_t)n == room : !(n < 0 && again(errno));
      if (n > 0) {
        ng_replies_scan(&c->replies, c->out + c->out_len, (size_t)n);
        c->out_len += (size_t)n;
        moved = true;
      } else if (n == 0 || !again(errno)) {
        c->up_eof = true;
        ng_replies_close(&c->replies);
        moved = true;
      }
    }
    if (c->cl_out && c->out_sent < c->out_len) {
      long n = client_send(c, c->out + c->out_sent, c->out_len - c->out_sent);
      c->cl_out = n != IO_AGAIN;
      if (n == IO_FAIL) {
        end(d, c, false);
        return;
      }
      if (n > 0) {
        c->out_sent += (size_t)n;
        c->last_s = ng_clock_s();
        moved = true;
        if (c->out_sent == c->out_len)
          c->out_len = c->out_sent = 0;
        else if (c->out_len == sizeof c->out && !c->tls_again) {
          memmove(c->out, c->out + c->out_sent, c->out_len - c->out_sent);
          c->out_len -= c->out_sent;
          c->out_sent = 0;
        }
      }
    }
    /* Endings. */
    if (c->phase == P_OPEN && c->up_eof) {
      close_up(d, c);
      c->phase = P_CLOSING;
      moved = true;
    }
    if (c->phase == P_REFUSE)
      moved |= settle_refusal(d, c);
    if (c->phase == P_CLOSING && c->out_sent == c->out_len) {
      end(d, c, true);
      return;
    }
    if (!moved)
      return;
  }
}

/* ---- accepting and the clock ---- */

/* Stops polling the listening socket until check() finds a free slot. */
static void pause_listening(ng_door *d) {
  if (d->listening)
    epoll_ctl(d->epoll_fd, EPOLL_CTL_DEL, d->listen_fd, NULL);
  d->listening = false;
}

/* Starts c's TLS session; false when GnuTLS cannot. */
static bool start_tls(ng_door *d, conn *c) {
  if (gnutls_init(&c->tls, GNUTLS_SERVER | GNUTLS_NONBLOCK | GNUTLS_NO_SIGNAL) < 0) {
    c->tls = NULL;
    return false;
  }
  if (gnutls_priority_set(c->tls, d->priority) < 0 ||
      gnutls_credentials_set(c->tls, GNUTLS_CRD_CERTIFICATE, d->cred) < 0) {
    gnutls_deinit(c->tls);
    c->tls = NULL;
    return false;
  }
  gnutls_alpn_set_protocols(c->tls, &alpn_http11, 1, 0);
  gnutls_transport_set_int(c->tls, c->fd);
  c->phase = P_HANDSHAKE;
  return true;
}

/* On a TLS listener, a first byte that starts no TLS record but could start a request line is
 * plain HTTP sent to the HTTPS port: it is answered, in plain HTTP, so. Returns whether the
 * first byte has come (the handshake, or that refusal, can go on). */
static bool look_for_plain_http(conn *c) {
  unsigned char b;
  ssize_t n = recv(c->fd, &b, 1, MSG_PEEK);
  if (n < 0 && again(errno))
    return false;
  c->hello = true;
  if (n != 1 || b == 0x16 || b < 'A' || b > 'Z')
    return true; /* the handshake finds the end or the fault */
  gnutls_deinit(c->tls);
  c->tls = NULL;
  ng_head h;
  memset(&h, 0, sizeof h);
  snprintf(h.detail, sizeof h.detail,
           "this port serves HTTPS: send the request over TLS (https://), not plain HTTP");
  refuse(c, 400, &h, false, 0.0);
  return true;
}

static void accept_all(ng_door *d) {
  for (;;) {
    if (d->calls.full(d->cls)) {
      pause_listening(d);
      return;
    }
    conn *c = malloc(sizeof *c);
    if (!c)
      return;
    memset(c, 0, offsetof(conn, in));
    c->up = -1;
    c->addrlen = sizeof c->addr;
    c->fd = accept4(d->listen_fd, (struct sockaddr *)&c->addr, &c->addrlen,
                    SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (c->fd < 0) {
      int e = errno;
      free(c);
      if (!again(e) && e != ECONNABORTED)
        pause_listening(d); /* out of descriptors, say: until the next check */
      if (e == EINTR || e == ECONNABORTED)
        continue;
      return;
    }
    if (!d->calls.arrive(d->cls, &c->reserve)) {
      close(c->fd);
      free(c);
      continue;
    }
    /* Each write is a whole answer or as much of one as fits: sent at once, not held for the
     * ACK of the one before (an event stream's small events would wait for delayed ACKs). */
    int on = 1;
    setsockopt(c->fd, IPPROTO_TCP, TCP_NODELAY, &on, sizeof on);
    c->accepted_s = c->last_s = ng_clock_s();
    c->phase = P_OPEN;
    c->cl_in = c->cl_out = true;
    ng_replies_init(&c->replies);
    struct epoll_event ev = {.events = EPOLLIN | EPOLLRDHUP | EPOLLET, .data.ptr = c};
    if ((d->cred && !start_tls(d, c)) || epoll_ctl(d->epoll_fd, EPOLL_CTL_ADD, c->fd, &ev) != 0) {
      if (c->tls)
        gnutls_deinit(c->tls);
      close(c->fd);
      d->calls.gone(d->cls);
      free(c);
      continue;
    }
    c->next = d->list;
    if (c->next)
      c->next->prev = c;
    d->list = c;
    pump(d, c);
  }
}

/* Applies the deadlines, and re-arms a paused or closes a quiesced listener. */
static void check(ng_door *d) {
  double now = ng_clock_s();
  for (conn *c = d->list, *next; c; c = next) {
    next = c->next;
    /* libmicrohttpd has closed (its last answer written, or the guard's cut of a slow reader)
     * and the client takes none of the bytes left for it: closed. */
    if ((c->phase == P_CLOSING || c->up_hup) && now - c->last_s > d->lim.idle_s) {
      end(d, c, false);
      continue;
    }
    if (c->phase == P_CLOSING)
      continue;
    if (c->phase == P_REFUSE) {
      if (c->up_shut && !c->up_eof && now - c->shut_s > SHUT_WAIT_S) {
        c->up_eof = true;
        ng_replies_close(&c->replies);
        pump(d, c);
      }
      continue;
    }
    /* Before its first head: silent for the idle time, or no request line within it, ends
     * without an answer, as libmicrohttpd ends an idle connection. After it libmicrohttpd
     * keeps the idle time. */
    if (!c->admitted && (now - c->last_s > d->lim.idle_s ||
                         (c->line_s == 0.0 && now - c->accepted_s > d->lim.idle_s))) {
      end(d, c, false);
      continue;
    }
    if (c->phase != P_OPEN || c->req != R_HEAD || c->line_s == 0.0 ||
        now - c->line_s <= head_limit(d, c))
      continue;
    ng_head h;
    ng_head_judge(c->in + c->in_ok, c->in_len - c->in_ok, &h);
    refuse(c, 408, &h, false, now - c->line_s);
    pump(d, c);
  }
  if (d->listen_fd >= 0 && (atomic_load(&d->quiesce) || atomic_load(&d->stop))) {
    if (d->listening)
      epoll_ctl(d->epoll_fd, EPOLL_CTL_DEL, d->listen_fd, NULL);
    close(d->listen_fd);
    d->listen_fd = -1;
    d->listening = false;
  } else if (d->listen_fd >= 0 && !d->listening && !d->calls.full(d->cls)) {
    struct epoll_event ev = {.events = EPOLLIN, .data.ptr = NULL};
    d->listening = epoll_ctl(d->epoll_fd, EPOLL_CTL_ADD, d->listen_fd, &ev) == 0;
  }
}

/* Whether c still has something to hand out. */
static bool flushing(const conn *c) {
  return c->out_sent < c->out_len || (c->up >= 0 && !c->up_eof);
}

static void *run(void *arg) {
  ng_door *d = arg;
  struct epoll_event events[EVENTS];
  double last = ng_clock_s(), stop_at = 0.0;
  for (;;) {
    if (atomic_load(&d->stop)) {
      double now = ng_clock_s();
      if (stop_at == 0.0)
        stop_at = now;
      bool busy = false;
      for (conn *c = d->list; c && !busy; c = c->next)
        busy = flushing(c);
      if (!busy || now - stop_at > STOP_FLUSH_S)
        break;
    }
    int n = epoll_wait(d->epoll_fd, events, EVENTS, d->queue ? 0 : CHECK_MS);
    for (int i = 0; i < n; i++) {
      if (!events[i].data.ptr) {
        if (d->listen_fd >= 0 && !atomic_load(&d->quiesce) && !atomic_load(&d->stop))
          accept_all(d);
        continue;
      }
      uintptr_t tag = (uintptr_t)events[i].data.ptr;
      conn *c = (conn *)(tag & ~(uintptr_t)1);
      uint32_t e = events[i].events;
      bool in = e & (EPOLLIN | EPOLLRDHUP | EPOLLHUP | EPOLLERR);
      bool out = e & (EPOLLOUT | EPOLLHUP | EPOLLERR);
      if (c->dead)
        continue;
      bool hup = e & (EPOLLRDHUP | EPOLLHUP | EPOLLERR);
      if (tag & 1) {
        c->up_in |= in;
        c->up_out |= out;
        c->up_hup |= hup;
      } else {
        c->cl_in |= in;
        c->cl_out |= out;
        c->cl_hup |= hup;
      }
      pump(d, c);
    }
    /* Connections stopped by the round limit go on, in turns, until they are done. */
    conn *q = d->queue;
    d->queue = NULL;
    while (q) {
      conn *c = q;
      q = c->queue_next;
      c->queued = false;
      if (c->dead)
        free(c);
      else
        pump(d, c);
    }
    free_dead(d);
    double now = ng_clock_s();
    if (n <= 0 || now - last >= CHECK_MS * 1e-3 || atomic_load(&d->quiesce)) {
      check(d);
      free_dead(d);
      last = now;
    }
  }
  while (d->list)
    end(d, d->list, false);
  free_dead(d);
  while (d->queue) {
    conn *c = d->queue;
    d->queue = c->queue_next;
    free(c);
  }
  return NULL;
}

/* ---- start and stop ---- */

static bool start_credentials(ng_door *d, const ng_tls_pem *tls, char *err, size_t errsize) {
  int rc = gnutls_certificate_allocate_credentials(&d->cred);
  if (rc >= 0) {
    gnutls_datum_t c = {(unsigned char *)tls->cert, (unsigned)strlen(tls->cert)};
    gnutls_datum_t k = {(unsigned char *)tls->key, (unsigned)strlen(tls->key)};
    rc = gnutls_certificate_set_x509_key_mem(d->cred, &c, &k, GNUTLS_X509_FMT_PEM);
  }
  if (rc >= 0)
    rc = gnutls_priority_init(&d->priority, TLS_PRIORITY, NULL);
  if (rc < 0) {
    snprintf(err, errsize, "TLS could not start: %s", gnutls_strerror(rc));
    return false;
  }
  return true;
}

static void free_door(ng_door *d) {
  if (d->epoll_fd >= 0)
    close(d->epoll_fd);
  if (d->listen_fd >= 0)
    close(d->listen_fd);
  if (d->priority)
    gnutls_priority_deinit(d->priority);
  if (d->cred)
    gnutls_certificate_free_credentials(d->cred);
  free(d);
}

ng_door *ng_door_start(const struct sockaddr *addr, socklen_t addrlen, const ng_door_limits *lim,
                       const ng_door_calls *calls, void *cls, const ng_tls_pem *tls, char *err,
                       size_t errsize) {
  ng_door *d = calloc(1, sizeof *d);
  if (!d) {
    snprintf(err, errsize, "out of memory");
    return NULL;
  }
  d->lim = *lim;
  d->calls = *calls;
  d->cls = cls;
  d->epoll_fd = -1;
  atomic_init(&d->quiesce, false);
  atomic_init(&d->stop, false);
  d->listen_fd = socket(addr->sa_family, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (tls && !start_credentials(d, tls, err, errsize)) {
    free_door(d);
    return NULL;
  }
  const char *what = "socket";
  if (d->listen_fd < 0)
    goto fail;
  int on = 1;
  setsockopt(d->listen_fd, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on);
  if (addr->sa_family == AF_INET6)
    setsockopt(d->listen_fd, IPPROTO_IPV6, IPV6_V6ONLY, &on, sizeof on);
  what = "bind";
  if (bind(d->listen_fd, addr, addrlen) != 0)
    goto fail;
  what = "listen";
  if (listen(d->listen_fd, BACKLOG) != 0)
    goto fail;
  struct sockaddr_storage bound;
  socklen_t blen = sizeof bound;
  what = "getsockname";
  if (getsockname(d->listen_fd, (struct sockaddr *)&bound, &blen) != 0)
    goto fail;
  d->port = bound.ss_family == AF_INET6 ? ntohs(((struct sockaddr_in6 *)&bound)->sin6_port)
                                        : ntohs(((struct sockaddr_in *)&bound)->sin_port);
  what = "epoll";
  d->epoll_fd = epoll_create1(EPOLL_CLOEXEC);
  if (d->epoll_fd < 0)
    goto fail;
  struct epoll_event ev = {.events = EPOLLIN, .data.ptr = NULL};
  if (epoll_ctl(d->epoll_fd, EPOLL_CTL_ADD, d->listen_fd, &ev) != 0)
    goto fail;
  d->listening = true;
  what = "thread";
  if (pthread_create(&d->thread, NULL, run, d) != 0)
    goto fail;
  return d;
fail:
  snprintf(err, errsize, "%s: %s", what, strerror(errno));
  free_door(d);
  return NULL;
}

unsigned ng_door_port(const ng_door *d) {
  return d->port;
}

void ng_door_quiesce(ng_door *d) {
  if (d)
    atomic_store(&d->quiesce, true);
}

void ng_door_stop(ng_door *d) {
  if (!d)
    return;
  atomic_store(&d->stop, true);
  pthread_join(d->thread, NULL);
  free_door(d);
}
