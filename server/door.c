/* door.c: a listener that judges each connection's first head before libmicrohttpd reads it. */
#define _GNU_SOURCE /* accept4 */
#include "door.h"

#include <errno.h>
#include <netinet/in.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <sys/epoll.h>
#include <unistd.h>

#include "base/alloc.h"
#include "base/clock.h"

#define CHECK_MS 100
#define EVENTS 64
#define BACKLOG 511

/* A connection whose head is not judged yet. */
typedef struct waiting {
  int fd;
  struct sockaddr_storage addr;
  socklen_t addrlen;
  bool reserve;
  double accepted_s; /* base/clock.h */
  double line_s;     /* when its request line was first seen complete; 0 until then */
  double last_s;     /* when bytes last arrived (or the accept) */
  struct waiting *prev, *next;
} waiting;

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
  waiting *list;                    /* door thread only */
  char peek[NG_HEAD_MAX_BYTES + 1]; /* door thread only */
};

static void unlink_waiting(ng_door *d, waiting *w) {
  if (w->prev)
    w->prev->next = w->next;
  else
    d->list = w->next;
  if (w->next)
    w->next->prev = w->prev;
  epoll_ctl(d->epoll_fd, EPOLL_CTL_DEL, w->fd, NULL);
}

/* Ends w without an answer. */
static void drop(ng_door *d, waiting *w) {
  unlink_waiting(d, w);
  close(w->fd);
  d->calls.gone(d->cls);
  free(w);
}

/* Peeks at w's bytes and acts on the verdict; rdhup says the peer will send no more. */
static void examine(ng_door *d, waiting *w, bool rdhup) {
  ssize_t n = recv(w->fd, d->peek, sizeof d->peek, MSG_PEEK);
  if (n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
    drop(d, w);
    return;
  }
  if (n < 0)
    return;
  w->last_s = ng_clock_s();
  ng_head h;
  int verdict = ng_head_judge(d->peek, (size_t)n, &h);
  if (verdict == NG_HEAD_INCOMPLETE) {
    if (rdhup)
      drop(d, w);
    else if (h.line_complete && w->line_s == 0.0)
      w->line_s = ng_clock_s();
    return;
  }
  unlink_waiting(d, w);
  if (verdict == NG_HEAD_SOUND)
    d->calls.admit(d->cls, w->fd, (struct sockaddr *)&w->addr, w->addrlen);
  else
    d->calls.refuse(d->cls, w->fd, verdict, &h, w->reserve, ng_clock_s() - w->accepted_s);
  free(w);
}

/* Stops polling the listening socket until check() finds a free slot. */
static void pause_listening(ng_door *d) {
  if (d->listening)
    epoll_ctl(d->epoll_fd, EPOLL_CTL_DEL, d->listen_fd, NULL);
  d->listening = false;
}

static void accept_all(ng_door *d) {
  for (;;) {
    if (d->calls.full(d->cls)) {
      pause_listening(d);
      return;
    }
    waiting *w = ng_calloc(1, sizeof *w);
    if (!w)
      return;
    w->addrlen = sizeof w->addr;
    w->fd = accept4(d->listen_fd, (struct sockaddr *)&w->addr, &w->addrlen,
                    SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (w->fd < 0) {
      int e = errno;
      free(w);
      if (e != EAGAIN && e != EWOULDBLOCK && e != EINTR && e != ECONNABORTED) {
        /* Out of descriptors, say: pause accepting until the next check. */
        pause_listening(d);
      }
      if (e == EINTR || e == ECONNABORTED)
        continue;
      return;
    }
    if (!d->calls.arrive(d->cls, &w->reserve)) {
      close(w->fd);
      free(w);
      continue;
    }
    w->accepted_s = w->last_s = ng_clock_s();
    struct epoll_event ev = {.events = EPOLLIN | EPOLLRDHUP | EPOLLET, .data.ptr = w};
    if (epoll_ctl(d->epoll_fd, EPOLL_CTL_ADD, w->fd, &ev) != 0) {
      close(w->fd);
      d->calls.gone(d->cls);
      free(w);
      continue;
    }
    w->next = d->list;
    if (w->next)
      w->next->prev = w;
    d->list = w;
    examine(d, w, false);
  }
}

/* Ends the connections past their deadline, and re-arms a paused or closes a quiesced
 * listener. */
static void check(ng_door *d) {
  double now = ng_clock_s();
  for (waiting *w = d->list, *next; w; w = next) {
    next = w->next;
    /* Silent for the idle time (libmicrohttpd's --connection-timeout), or no request line
     * within it: closed without an answer, as the library closes an idle connection. */
    if (now - w->last_s > d->lim.idle_s ||
        (w->line_s == 0.0 && now - w->accepted_s > d->lim.idle_s)) {
      drop(d, w);
      continue;
    }
    if (w->line_s == 0.0)
      continue;
    if (now - w->line_s <= (w->reserve ? d->lim.reserve_head_s : d->lim.head_s))
      continue;
    ng_head h;
    ssize_t n = recv(w->fd, d->peek, sizeof d->peek, MSG_PEEK);
    ng_head_judge(d->peek, n > 0 ? (size_t)n : 0, &h);
    unlink_waiting(d, w);
    d->calls.refuse(d->cls, w->fd, 408, &h, w->reserve, now - w->line_s);
    free(w);
  }
  if (d->listen_fd >= 0 && atomic_load(&d->quiesce)) {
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

static void *run(void *arg) {
  ng_door *d = arg;
  struct epoll_event events[EVENTS];
  double last = ng_clock_s();
  while (!atomic_load(&d->stop)) {
    int n = epoll_wait(d->epoll_fd, events, EVENTS, CHECK_MS);
    for (int i = 0; i < n; i++) {
      if (!events[i].data.ptr) {
        if (d->listen_fd >= 0 && !atomic_load(&d->quiesce))
          accept_all(d);
        continue;
      }
      waiting *w = events[i].data.ptr;
      bool hup = events[i].events & (EPOLLRDHUP | EPOLLHUP | EPOLLERR);
      /* w may have been ended by an earlier event of this batch only through examine, which
       * ends only the connection it is given: each connection appears once per batch. */
      examine(d, w, hup);
    }
    double now = ng_clock_s();
    if (n <= 0 || now - last >= CHECK_MS * 1e-3 || atomic_load(&d->quiesce)) {
      check(d);
      last = now;
    }
  }
  return NULL;
}

ng_door *ng_door_start(const struct sockaddr *addr, socklen_t addrlen, const ng_door_limits *lim,
                       const ng_door_calls *calls, void *cls) {
  ng_door *d = ng_calloc(1, sizeof *d);
  if (!d)
    return NULL;
  d->lim = *lim;
  d->calls = *calls;
  d->cls = cls;
  d->epoll_fd = -1;
  atomic_init(&d->quiesce, false);
  atomic_init(&d->stop, false);
  d->listen_fd = socket(addr->sa_family, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (d->listen_fd < 0)
    goto fail;
  int on = 1;
  setsockopt(d->listen_fd, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on);
  if (addr->sa_family == AF_INET6)
    setsockopt(d->listen_fd, IPPROTO_IPV6, IPV6_V6ONLY, &on, sizeof on);
  if (bind(d->listen_fd, addr, addrlen) != 0 || listen(d->listen_fd, BACKLOG) != 0)
    goto fail;
  struct sockaddr_storage bound;
  socklen_t blen = sizeof bound;
  if (getsockname(d->listen_fd, (struct sockaddr *)&bound, &blen) != 0)
    goto fail;
  d->port = bound.ss_family == AF_INET6 ? ntohs(((struct sockaddr_in6 *)&bound)->sin6_port)
                                        : ntohs(((struct sockaddr_in *)&bound)->sin_port);
  d->epoll_fd = epoll_create1(EPOLL_CLOEXEC);
  if (d->epoll_fd < 0)
    goto fail;
  struct epoll_event ev = {.events = EPOLLIN, .data.ptr = NULL};
  if (epoll_ctl(d->epoll_fd, EPOLL_CTL_ADD, d->listen_fd, &ev) != 0)
    goto fail;
  d->listening = true;
  if (pthread_create(&d->thread, NULL, run, d) != 0)
    goto fail;
  return d;
fail:;
  int e = errno;
  if (d->epoll_fd >= 0)
    close(d->epoll_fd);
  if (d->listen_fd >= 0)
    close(d->listen_fd);
  free(d);
  errno = e;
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
  while (d->list)
    drop(d, d->list);
  if (d->listen_fd >= 0)
    close(d->listen_fd);
  close(d->epoll_fd);
  free(d);
}
