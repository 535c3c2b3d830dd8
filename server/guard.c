/* guard.c: one thread that ends connections past their head, body-rate or idle deadline. */
#include "guard.h"

#include <fcntl.h>
#include <pthread.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "base/alloc.h"
#include "base/clock.h"

/* How often every connection is checked: the deadlines are met to within this. */
#define CHECK_NS (100 * 1000 * 1000L)

struct ng_guard {
  ng_guard_limits limits;
  ng_guard_expiry expired;
  void *cls;
  pthread_t thread;
  pthread_mutex_t lock;
  pthread_cond_t wake;
  bool stop;            /* under lock */
  ng_guard_conn *conns; /* under lock */
};

/* Whether c is past its deadline at now_s (under the lock). */
static bool past_deadline(const ng_guard *g, const ng_guard_conn *c, double now_s) {
  double waited = now_s - c->since_s;
  switch (c->phase) {
  case NG_GUARD_IDLE:
    return waited > g->limits.idle_s;
  case NG_GUARD_HEAD:
    return waited > (c->reserve ? g->limits.reserve_head_s : g->limits.head_s);
  case NG_GUARD_BODY:
    return waited > g->limits.body_grace_s &&
           (double)c->body_bytes < g->limits.min_body_rate * (waited - g->limits.body_grace_s);
  case NG_GUARD_SEND:
    return g->limits.min_send_rate > 0 && waited > g->limits.send_grace_s &&
           (double)c->body_bytes < g->limits.min_send_rate * (waited - g->limits.send_grace_s);
  case NG_GUARD_BUSY:
  default:
    return false;
  }
}

static void *run(void *arg) {
  ng_guard *g = arg;
  pthread_mutex_lock(&g->lock);
  while (!g->stop) {
    struct timespec until;
    clock_gettime(CLOCK_REALTIME, &until);
    until.tv_nsec += CHECK_NS;
    if (until.tv_nsec >= 1000000000L) {
      until.tv_sec++;
      until.tv_nsec -= 1000000000L;
    }
    pthread_cond_timedwait(&g->wake, &g->lock, &until);
    double now_s = ng_clock_s();
    for (ng_guard_conn *c = g->conns; c && !g->stop; c = c->next) {
      if (c->expired || !past_deadline(g, c, now_s))
        continue;
      c->expired = true;
      if (c->phase != NG_GUARD_IDLE)
        g->expired(g->cls, c, c->phase, now_s - c->since_s);
      shutdown(c->fd, SHUT_RDWR);
    }
  }
  pthread_mutex_unlock(&g->lock);
  return NULL;
}

ng_guard *ng_guard_start(const ng_guard_limits *limits, ng_guard_expiry expired, void *cls) {
  ng_guard *g = ng_calloc(1, sizeof *g);
  if (!g)
    return NULL;
  g->limits = *limits;
  g->expired = expired;
  g->cls = cls;
  if (pthread_mutex_init(&g->lock, NULL) != 0) {
    free(g);
    return NULL;
  }
  if (pthread_cond_init(&g->wake, NULL) != 0)
    goto fail_lock;
  if (pthread_create(&g->thread, NULL, run, g) != 0)
    goto fail_cond;
  return g;
fail_cond:
  pthread_cond_destroy(&g->wake);
fail_lock:
  pthread_mutex_destroy(&g->lock);
  free(g);
  return NULL;
}

ng_guard_conn *ng_guard_open(ng_guard *g, int fd, bool reserve) {
  ng_guard_conn *c = ng_calloc(1, sizeof *c);
  if (!c)
    return NULL;
  c->fd = fcntl(fd, F_DUPFD_CLOEXEC, 0);
  if (c->fd < 0) {
    free(c);
    return NULL;
  }
  c->reserve = reserve;
  c->phase = NG_GUARD_IDLE;
  c->since_s = ng_clock_s();
  pthread_mutex_lock(&g->lock);
  c->next = g->conns;
  if (c->next)
    c->next->prev = c;
  g->conns = c;
  pthread_mutex_unlock(&g->lock);
  return c;
}

void ng_guard_enter(ng_guard *g, ng_guard_conn *c, ng_guard_phase phase, size_t route) {
  double now_s = ng_clock_s();
  pthread_mutex_lock(&g->lock);
  c->phase = phase;
  c->since_s = now_s;
  c->route = route;
  c->body_bytes = 0;
  pthread_mutex_unlock(&g->lock);
}

void ng_guard_body(ng_guard *g, ng_guard_conn *c, size_t n) {
  pthread_mutex_lock(&g->lock);
  c->body_bytes += n;
  pthread_mutex_unlock(&g->lock);
}

bool ng_guard_expired(ng_guard *g, ng_guard_conn *c) {
  pthread_mutex_lock(&g->lock);
  bool e = c->expired;
  pthread_mutex_unlock(&g->lock);
  return e;
}

int ng_guard_close(ng_guard *g, ng_guard_conn *c) {
  if (!c)
    return -1;
  pthread_mutex_lock(&g->lock);
  if (c->prev)
    c->prev->next = c->next;
  else
    g->conns = c->next;
  if (c->next)
    c->next->prev = c->prev;
  pthread_mutex_unlock(&g->lock);
  int fd = c->fd;
  free(c);
  return fd;
}

void ng_guard_stop(ng_guard *g) {
  if (!g)
    return;
  pthread_mutex_lock(&g->lock);
  g->stop = true;
  pthread_cond_signal(&g->wake);
  pthread_mutex_unlock(&g->lock);
  pthread_join(g->thread, NULL);
  while (g->conns) {
    ng_guard_conn *c = g->conns;
    g->conns = c->next;
    close(c->fd);
    free(c);
  }
  pthread_cond_destroy(&g->wake);
  pthread_mutex_destroy(&g->lock);
  free(g);
}
