/* threads.c: per-thread library cleanup for worker threads: the solver's thread-local state is
 * released through core/ (GLPK's environment, ng_lp_thread_release), not by naming GLPK here. */
#include "threads.h"

#include "solve/lp.h"

void ng_threads_release(void) {
  ng_lp_thread_release();
}
