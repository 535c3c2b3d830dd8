/* fuzz_flow.c: the front door's two scanners (server/flow.c) on arbitrary bytes; seeds in
 * tests/fuzz/flow. Input: byte 0 chooses the split point (0 before the first payload byte, 255
 * after the last), byte 1 says which of the 8 requests expected by the answer scanner are HEAD
 * (bit i: the i-th), the rest is the payload. The payload is scanned whole and in two pieces by
 * both scanners, which must agree: the same verdict, END offset, held count and refusal detail
 * for the chunked body; the same count of answers, pending requests, busy and broken flags for
 * the answers, before and after the close. test_flow replays every seed with every split. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "flow.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

typedef struct chunks_result {
  int verdict;
  size_t used, held;
  char detail[sizeof((ng_chunks *)0)->detail];
} chunks_result;

/* Scans p[0, n) as pieces [0, split) and [split, n) (split == n: one piece). */
static chunks_result chunks_run(const char *p, size_t n, size_t split) {
  ng_chunks c;
  ng_chunks_init(&c);
  chunks_result r = {0};
  size_t used = 0;
  r.verdict = ng_chunks_scan(&c, p, split, &used);
  if (r.verdict == NG_FLOW_MORE) {
    if (used != split || ng_chunks_held(&c) > split)
      abort();
    size_t used2 = 0;
    r.verdict = ng_chunks_scan(&c, p + split, n - split, &used2);
    used = split + used2;
  }
  if (r.verdict == NG_FLOW_END || r.verdict == NG_FLOW_MORE) {
    if (used > n || (r.verdict == NG_FLOW_MORE && used != n))
      abort();
    r.used = used;
    r.held = ng_chunks_held(&c);
    if (r.held > r.used || r.held > NG_TRAILER_MAX || (r.verdict == NG_FLOW_END && r.held))
      abort();
  } else if (r.verdict == 400) {
    if (!c.detail[0] || memchr(c.detail, '\n', strlen(c.detail)))
      abort();
    memcpy(r.detail, c.detail, sizeof r.detail);
    /* A refused body stays refused. */
    if (ng_chunks_scan(&c, p, n, &used) != 400)
      abort();
  } else {
    abort();
  }
  return r;
}

typedef struct replies_result {
  unsigned long done, done_closed;
  unsigned pending;
  bool busy, broken;
} replies_result;

static replies_result replies_run(const char *p, size_t n, size_t split, unsigned heads) {
  ng_replies r;
  ng_replies_init(&r);
  for (int i = 0; i < 8; i++)
    if (!ng_replies_expect(&r, (heads >> i) & 1))
      abort();
  ng_replies_scan(&r, p, split);
  if (r.done + ng_replies_pending(&r) < 8 || ng_replies_pending(&r) > 8)
    abort();
  ng_replies_scan(&r, p + split, n - split);
  replies_result out = {r.done, 0, ng_replies_pending(&r), ng_replies_busy(&r), r.broken};
  ng_replies_close(&r);
  out.done_closed = r.done;
  if (out.done_closed < out.done || out.done_closed > out.done + 1)
    abort();
  return out;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size < 2)
    return 0;
  const char *p = (const char *)data + 2;
  size_t n = size - 2, split = (size_t)data[0] * n / 255;
  chunks_result whole = chunks_run(p, n, n), parts = chunks_run(p, n, split);
  if (whole.verdict != parts.verdict)
    abort();
  if (whole.verdict == 400 ? strcmp(whole.detail, parts.detail) != 0
                           : whole.used != parts.used || whole.held != parts.held)
    abort();
  replies_result rw = replies_run(p, n, n, data[1]), rp = replies_run(p, n, split, data[1]);
  if (rw.done != rp.done || rw.done_closed != rp.done_closed || rw.pending != rp.pending ||
      rw.busy != rp.busy || rw.broken != rp.broken)
    abort();
  return 0;
}
