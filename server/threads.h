/* threads.h: release of the per-thread state the solver libraries keep in worker threads. */
#ifndef NG_SERVER_THREADS_H
#define NG_SERVER_THREADS_H

/* Frees what the calling thread's solves left behind in thread-local library state (GLPK's
 * environment). Safe when the thread never solved. Call as a worker thread ends. */
void ng_threads_release(void);

#endif
