/* pool.c: worker threads and a ring-buffer job queue under one mutex. */
#include "pool.h"

#include <errno.h>
#include <pthread.h>
#include <stdlib.h>
#include <time.h>

typedef struct {
  ng_pool_fn fn;
  ng_pool_fn done; /* may be NULL */
  void *arg;
} job;

struct ng_pool {
  pthread_mutex_t lock;
  pthread_cond_t work; /* a job was queued, or stopping */
  pthread_cond_t idle; /* a job finished */
  job *ring;           /* capacity = workers + queue: every worker's job passes the ring */
  size_t capacity, head, count;
  unsigned running, workers_started;
  unsigned finishing; /* jobs past fn, in done: no longer admitted against, still drained */
  unsigned workers, queue;
  bool stopping;
  void (*thread_exit)(void);
  pthread_t *threads;
};

static void *worker_main(void *p) {
  ng_pool *pool = p;
  pthread_mutex_lock(&pool->lock);
  for (;;) {
    while (pool->count == 0 && !pool->stopping)
      pthread_cond_wait(&pool->work, &pool->lock);
    if (pool->count == 0)
      break; /* stopping and nothing left */
    job j = pool->ring[pool->head];
    pool->head = (pool->head + 1) % pool->capacity;
    pool->count--;
    pool->running++;
    pthread_mutex_unlock(&pool->lock);
    j.fn(j.arg);
    pthread_mutex_lock(&pool->lock);
    pool->running--;
    if (j.done) {
      /* The slot is free before done runs, so whoever done wakes can submit at once. */
      pool->finishing++;
      pthread_mutex_unlock(&pool->lock);
      j.done(j.arg);
      pthread_mutex_lock(&pool->lock);
      pool->finishing--;
    }
    pthread_cond_broadcast(&pool->idle);
  }
  pthread_mutex_unlock(&pool->lock);
  if (pool->thread_exit)
    pool->thread_exit();
  return NULL;
}

ng_pool *ng_pool_create(unsigned workers, unsigned queue, void (*thread_exit)(void)) {
  if (workers == 0)
    return NULL;
  ng_pool *pool = calloc(1, sizeof *pool);
  if (!pool)
    return NULL;
  pool->workers = workers;
  pool->queue = queue;
  pool->thread_exit = thread_exit;
  pool->capacity = (size_t)workers + queue;
  pool->ring = calloc(pool->capacity, sizeof *pool->ring);
  pool->threads = calloc(workers, sizeof *pool->threads);
  if (!pool->ring || !pool->threads) {
    free(pool->ring);
    free(pool->threads);
    free(pool);
    return NULL;
  }
  pthread_mutex_init(&pool->lock, NULL);
  pthread_cond_init(&pool->work, NULL);
  pthread_cond_init(&pool->idle, NULL);
  for (unsigned i = 0; i < workers; i++) {
    if (pthread_create(&pool->threads[i], NULL, worker_main, pool) != 0) {
      ng_pool_destroy(pool);
      return NULL;
    }
    pool->workers_started++;
  }
  return pool;
}

bool ng_pool_submit(ng_pool *pool, ng_pool_fn fn, ng_pool_fn done, void *arg) {
  pthread_mutex_lock(&pool->lock);
  /* Admission counts running jobs too: at most workers running plus queue waiting. */
  bool ok = !pool->stopping && pool->count + pool->running < pool->capacity;
  if (ok) {
    pool->ring[(pool->head + pool->count) % pool->capacity] = (job){fn, done, arg};
    pool->count++;
    pthread_cond_signal(&pool->work);
  }
  pthread_mutex_unlock(&pool->lock);
  return ok;
}

unsigned ng_pool_running(ng_pool *pool) {
  pthread_mutex_lock(&pool->lock);
  unsigned n = pool->running;
  pthread_mutex_unlock(&pool->lock);
  return n;
}

unsigned ng_pool_waiting(ng_pool *pool) {
  pthread_mutex_lock(&pool->lock);
  unsigned n = (unsigned)pool->count;
  pthread_mutex_unlock(&pool->lock);
  return n;
}

bool ng_pool_drain(ng_pool *pool, double timeout_s) {
  struct timespec deadline;
  clock_gettime(CLOCK_REALTIME, &deadline);
  double whole = (double)(long)timeout_s;
  deadline.tv_sec += (time_t)whole;
  deadline.tv_nsec += (long)((timeout_s - whole) * 1e9);
  if (deadline.tv_nsec >= 1000000000L) {
    deadline.tv_sec++;
    deadline.tv_nsec -= 1000000000L;
  }
  pthread_mutex_lock(&pool->lock);
  int rc = 0;
  while ((pool->count || pool->running || pool->finishing) && rc != ETIMEDOUT)
    rc = pthread_cond_timedwait(&pool->idle, &pool->lock, &deadline);
  bool drained = pool->count == 0 && pool->running == 0 && pool->finishing == 0;
  pthread_mutex_unlock(&pool->lock);
  return drained;
}

void ng_pool_destroy(ng_pool *pool) {
  if (!pool)
    return;
  pthread_mutex_lock(&pool->lock);
  pool->stopping = true;
  pthread_cond_broadcast(&pool->work);
  pthread_mutex_unlock(&pool->lock);
  for (unsigned i = 0; i < pool->workers_started; i++)
    pthread_join(pool->threads[i], NULL);
  pthread_cond_destroy(&pool->work);
  pthread_cond_destroy(&pool->idle);
  pthread_mutex_destroy(&pool->lock);
  free(pool->ring);
  free(pool->threads);
  free(pool);
}
