/* send.h: large answers handed to libmicrohttpd through a reader callback rather than as one
 * buffer: a streamed answer (api/stream.h) is written as it is read, and for either kind the
 * bytes handed to the connection are counted for the guard's minimum read rate (guard.h, SEND).
 * The memory the answers hold for their clients is bounded over the whole daemon: an answer that
 * would pass the bound is not queued (the caller answers 503). */
#ifndef NG_SERVER_SEND_H
#define NG_SERVER_SEND_H

#include <stdbool.h>
#include <stddef.h>

#include <microhttpd.h>

#include "api/stream.h"
#include "guard.h"

/* Answers up to this size go out as one buffer (they fit in a socket's send buffer, so a client
 * that does not read holds little); larger ones through send.h. */
#define NG_SEND_BUFFERED_MAX ((size_t)64 << 10)

/* Sets the bound of the memory held by answers for their clients (bytes); call before any answer
 * is made. */
void ng_send_init(size_t limit_bytes);

/* The memory now held by answers made here and not yet freed (bytes). Thread-safe. */
size_t ng_send_in_flight(void);

/* An answer of the len bytes of buf (malloc'ed, taken over: freed with the answer, or here on
 * failure), its sent bytes counted on c of g (c NULL: not counted). Returns NULL, having freed
 * buf, when it would take the memory held past the bound (*over set) or out of memory (*over
 * clear). */
struct MHD_Response *ng_send_buffer(char *buf, size_t len, ng_guard *g, ng_guard_conn *c,
                                    bool *over);

/* The same for a stream (taken over), of unknown length (sent chunked), holding
 * s->memory_bytes. */
struct MHD_Response *ng_send_stream(ng_api_stream *s, ng_guard *g, ng_guard_conn *c, bool *over);

/* Counts one connection closed because its client read its answer too slowly. Thread-safe. */
void ng_send_count_slow_reader(void);

/* Appends nashgrid_answer_bytes_in_flight, nashgrid_answer_bytes_limit and
 * nashgrid_slow_readers_total (text format 0.0.4) to the malloc'ed *text of *len bytes
 * (reallocated). False when out of memory (*text is then freed and NULL). */
bool ng_send_metrics(char **text, size_t *len);

#endif
