/* batch.c: a batch's lines shared out to lanes on the pool, and its answers read by a content
 * reader that suspends its connection between them. */
#include "batch.h"

#include <pthread.h>
#include <stdatomic.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "api/batch.h"
#include "base/clock.h"
#include "base/progress.h"
#include "send.h"

typedef struct batch {
  ng_api_config cfg;
  struct MHD_Connection *conn;
  double wait_max_s;   /* how long a lane waits for the client to read, in all */
  pthread_cond_t room; /* the client read, or went away */
  char *body;
  size_t len;
  pthread_mutex_t lock;
  /* Under the lock. */
  size_t pos, line_no; /* where the next line is read from */
  bool input_done;     /* every line has been taken */
  unsigned lanes;      /* lanes still running */
  char *out;           /* answers not yet read */
  size_t out_len, out_off, out_cap;
  bool suspended;   /* the reader found nothing and suspended conn */
  bool failed;      /* out of memory or a client too slow: the stream ends with an error */
  bool slow;        /* the client read too slowly */
  int refs;         /* the response's and each lane's */
  atomic_bool gone; /* the response was freed: the client went away */
} batch;

static void release_locked(batch *b, bool *free_it) {
  *free_it = --b->refs == 0;
}

static void batch_free(batch *b) {
  pthread_cond_destroy(&b->room);
  pthread_mutex_destroy(&b->lock);
  free(b->body);
  free(b->out);
  free(b);
}

static void release(batch *b) {
  bool free_it;
  pthread_mutex_lock(&b->lock);
  release_locked(b, &free_it);
  pthread_mutex_unlock(&b->lock);
  if (free_it)
    batch_free(b);
}

/* Wakes the reader (under the lock). */
static void wake_locked(batch *b) {
  if (b->suspended) {
    b->suspended = false;
    MHD_resume_connection(b->conn);
  }
}

/* Appends one answer line (under the lock); false when out of memory. */
static bool append_locked(batch *b, const char *text, size_t n) {
  if (b->out_off == b->out_len)
    b->out_off = b->out_len = 0;
  if (b->out_len + n > b->out_cap) {
    size_t cap = b->out_cap ? b->out_cap : 4096;
    while (cap < b->out_len + n)
      cap *= 2;
    char *grown = realloc(b->out, cap);
    if (!grown)
      return false;
    b->out = grown;
    b->out_cap = cap;
  }
  memcpy(b->out + b->out_len, text, n);
  b->out_len += n;
  return true;
}

/* A lane: takes the next line, runs it, appends its answer, until none is left or the client
 * has gone. */
static void lane(void *arg) {
  batch *b = arg;
  ng_progress ctx = {0};
  ctx.cancel = &b->gone;
  ng_progress_bind(&ctx);
  double waited_s = 0.0;
  for (;;) {
    const char *line = NULL;
    size_t line_len = 0, line_no = 0;
    pthread_mutex_lock(&b->lock);
    /* Backpressure: no next line while the client has NG_BATCH_UNREAD_MAX unread; a client that
     * reads slower than the stated rate ends its batch. */
    while (b->out_len - b->out_off > NG_BATCH_UNREAD_MAX && !atomic_load(&b->gone) && !b->failed) {
      if (waited_s > b->wait_max_s) {
        b->failed = true;
        b->slow = true;
        wake_locked(b);
        break;
      }
      double t0 = ng_clock_s();
      struct timespec until;
      clock_gettime(CLOCK_REALTIME, &until);
      until.tv_nsec += 200 * 1000 * 1000;
      if (until.tv_nsec >= 1000000000L) {
        until.tv_sec++;
        until.tv_nsec -= 1000000000L;
      }
      pthread_cond_timedwait(&b->room, &b->lock, &until);
      waited_s += ng_clock_s() - t0;
    }
    bool more = !atomic_load(&b->gone) && !b->failed && !b->input_done &&
                ng_api_batch_next(b->body, b->len, &b->pos, &b->line_no, &line, &line_len);
    if (!more)
      b->input_done = true;
    line_no = b->line_no;
    pthread_mutex_unlock(&b->lock);
    if (!more)
      break;
    int status = 0;
    size_t n = 0;
    char *answer = ng_api_batch_run(line, line_len, line_no, &b->cfg, &status, &n);
    pthread_mutex_lock(&b->lock);
    if (!answer || !append_locked(b, answer, n))
      b->failed = true;
    wake_locked(b);
    pthread_mutex_unlock(&b->lock);
    free(answer);
  }
  ng_progress_bind(NULL);
}

/* After a lane returned: one lane fewer; the last one wakes the reader to end the stream. */
static void lane_done(void *arg) {
  batch *b = arg;
  bool free_it;
  pthread_mutex_lock(&b->lock);
  b->lanes--;
  wake_locked(b);
  release_locked(b, &free_it);
  pthread_mutex_unlock(&b->lock);
  if (free_it)
    batch_free(b);
}

static ssize_t batch_read(void *cls, uint64_t pos, char *buf, size_t max) {
  (void)pos;
  batch *b = cls;
  ssize_t ret;
  pthread_mutex_lock(&b->lock);
  if (b->slow) {
    ret = MHD_CONTENT_READER_END_WITH_ERROR; /* what is unread is dropped: the client is too slow */
  } else if (b->out_off < b->out_len) {
    size_t n = b->out_len - b->out_off < max ? b->out_len - b->out_off : max;
    memcpy(buf, b->out + b->out_off, n);
    b->out_off += n;
    ret = (ssize_t)n;
    pthread_cond_broadcast(&b->room);
  } else if (b->failed) {
    ret = MHD_CONTENT_READER_END_WITH_ERROR;
  } else if (b->lanes == 0) {
    ret = MHD_CONTENT_READER_END_OF_STREAM;
  } else {
    b->suspended = true;
    MHD_suspend_connection(b->conn);
    ret = 0;
  }
  pthread_mutex_unlock(&b->lock);
  return ret;
}

static void batch_response_free(void *cls) {
  batch *b = cls;
  pthread_mutex_lock(&b->lock);
  atomic_store(&b->gone, true);
  bool slow = b->slow;
  pthread_cond_broadcast(&b->room);
  pthread_mutex_unlock(&b->lock);
  if (slow)
    ng_send_count_slow_reader();
  release(b);
}

struct MHD_Response *ng_batch_start(const char *body, size_t len, unsigned concurrency,
                                    const ng_api_config *cfg, double wait_max_s, ng_pool *pool,
                                    struct MHD_Connection *conn, unsigned *lanes) {
  *lanes = 0;
  batch *b = calloc(1, sizeof *b);
  if (!b)
    return NULL;
  b->body = malloc(len ? len : 1);
  if (!b->body || pthread_mutex_init(&b->lock, NULL) != 0) {
    free(b->body);
    free(b);
    return NULL;
  }
  if (pthread_cond_init(&b->room, NULL) != 0) {
    pthread_mutex_destroy(&b->lock);
    free(b->body);
    free(b);
    return NULL;
  }
  b->wait_max_s = wait_max_s;
  memcpy(b->body, body, len);
  b->len = len;
  b->cfg = *cfg;
  b->conn = conn;
  atomic_init(&b->gone, false);
  b->refs = 1;
  struct MHD_Response *r = MHD_create_response_from_callback(MHD_SIZE_UNKNOWN, 16384, batch_read, b,
                                                             batch_response_free);
  if (!r) {
    batch_free(b);
    return NULL;
  }
  for (unsigned i = 0; i < concurrency; i++) {
    pthread_mutex_lock(&b->lock);
    b->refs++;
    b->lanes++;
    pthread_mutex_unlock(&b->lock);
    if (!ng_pool_submit(pool, lane, lane_done, b)) {
      pthread_mutex_lock(&b->lock);
      b->refs--;
      b->lanes--;
      pthread_mutex_unlock(&b->lock);
      break;
    }
    (*lanes)++;
  }
  if (*lanes == 0) {
    MHD_destroy_response(r); /* frees b through batch_response_free */
    return NULL;
  }
  return r;
}
