/* batch.h: POST /v1/batch: an NDJSON body of requests run on the worker pool by a bounded number
 * of lanes, their answer lines streamed back (chunked) in the order they finish. */
#ifndef NG_SERVER_BATCH_H
#define NG_SERVER_BATCH_H

#include <stddef.h>

#include <microhttpd.h>

#include "api/api.h"
#include "pool.h"

/* Most lines one batch may hold. */
#define NG_BATCH_MAX_LINES 100000

/* Unread answer bytes of one batch past which its lanes take no next line until the client reads
 * (so a batch holds at most this much plus one answer per lane for its client). */
#define NG_BATCH_UNREAD_MAX ((size_t)1 << 20)

/* Starts the batch of body (len bytes, copied) on conn: up to concurrency lanes (>= 1) are
 * handed to pool, each running one line after another with cfg (api/batch.h), and the streaming
 * response that reads their answers is returned for the caller to add headers to and queue. The
 * stream suspends conn while no answer is ready and ends after the last line's answer; a client
 * that goes away stops the lanes at their next line (and the running lines at their next deadline
 * check). While NG_BATCH_UNREAD_MAX bytes are unread the lanes wait; a lane that waited more than
 * wait_max_s seconds in all ends the stream with an error (the connection closes, counted as a
 * slow reader, send.h). *lanes receives the lanes started. NULL, with nothing started, when no
 * lane could be handed to the pool (it is full) or out of memory. */
struct MHD_Response *ng_batch_start(const char *body, size_t len, unsigned concurrency,
                                    const ng_api_config *cfg, double wait_max_s, ng_pool *pool,
                                    struct MHD_Connection *conn, unsigned *lanes);

#endif
