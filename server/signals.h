/* signals.h: SIGTERM/SIGINT as a flag the main thread waits for. */
#ifndef NG_SERVER_SIGNALS_H
#define NG_SERVER_SIGNALS_H

#include <stdbool.h>

/* Ignores SIGPIPE, blocks SIGTERM and SIGINT in the calling thread (so threads started later
 * inherit the mask and only ng_signals_wait receives them) and installs handlers that only set a
 * flag. Call before starting any thread. Returns false when sigaction fails. */
bool ng_signals_install(void);

/* Sleeps until SIGTERM or SIGINT has arrived (returns at once if one already has). Returns the
 * signal number. */
int ng_signals_wait(void);

#endif
