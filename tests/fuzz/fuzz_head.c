/* fuzz_head.c: the front door's head judge (server/head.c) on arbitrary bytes; seeds in
 * tests/fuzz/heads. A verdict is always one of the statuses head.h names, a sound head's length
 * lies within the bytes given and the head bound, and a chunked one has no Content-Length. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include "head.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  ng_head h;
  int v = ng_head_judge((const char *)data, size, &h);
  if (v == NG_HEAD_SOUND && (h.head_len > size || h.head_len > NG_HEAD_MAX_BYTES))
    abort();
  if (v == NG_HEAD_SOUND && h.chunked && h.length != 0)
    abort();
  if (v != NG_HEAD_INCOMPLETE && v != NG_HEAD_SOUND && v != 400 && v != 413 && v != 414 &&
      v != 431 && v != 501 && v != 505)
    abort();
  return 0;
}
