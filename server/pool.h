/* pool.h: a fixed set of worker threads fed by a bounded FIFO queue. */
#ifndef NG_SERVER_POOL_H
#define NG_SERVER_POOL_H

#include <stdbool.h>
#include <stddef.h>

typedef struct ng_pool ng_pool;

/* A job: fn(arg) runs on a worker thread. */
typedef void (*ng_pool_fn)(void *arg);

/* Starts workers threads with room for queue waiting jobs. Each worker calls thread_exit (may be
 * NULL) just before it ends, to release per-thread state of the libraries the jobs use. Returns
 * NULL when a thread or the memory cannot be had (nothing is left running then). */
ng_pool *ng_pool_create(unsigned workers, unsigned queue, void (*thread_exit)(void));

/* Hands fn(arg) to an idle worker or queues it; after fn returns, the job stops counting
 * against the capacity and done(arg) (may be NULL) runs on the same worker, so a client woken by
 * done can submit again at once even at full capacity. Returns false, without running either,
 * when every worker is busy and the queue is full, or when the pool is shutting down.
 * Thread-safe. */
bool ng_pool_submit(ng_pool *pool, ng_pool_fn fn, ng_pool_fn done, void *arg);

/* Jobs running now, and jobs waiting. Thread-safe snapshots. */
unsigned ng_pool_running(ng_pool *pool);
unsigned ng_pool_waiting(ng_pool *pool);

/* Waits until no job runs, waits or is in its done step, at most timeout_s seconds. True when
 * the pool drained. */
bool ng_pool_drain(ng_pool *pool, double timeout_s);

/* Refuses new jobs, lets the workers finish the queued ones, joins them and frees the pool. */
void ng_pool_destroy(ng_pool *pool);

#endif
