/* threads.c: per-thread library cleanup for worker threads. GLPK keeps one environment per
 * thread, allocated on first use and only freed by glp_free_env() in that same thread. */
#include "threads.h"

#include <glpk.h>

void ng_threads_release(void) {
  glp_free_env();
}
