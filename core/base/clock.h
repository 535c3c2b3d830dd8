/* clock.h: the one monotonic clock of nashgrid's core, for deadlines and elapsed times. */
#ifndef NG_CLOCK_H
#define NG_CLOCK_H

/* Seconds on the monotonic clock (CLOCK_MONOTONIC: never steps back, unaffected by changes of
 * the wall time), resolution about 1 ns. Every deadline in core (ng_game.deadline_s,
 * ng_solver_params.deadline_s, the _until functions of core/damage.h) is an absolute time on this
 * clock; 0 means none. Thread-safe; cannot fail on Linux (a failing clock_gettime would read 0). */
double ng_clock_s(void);

#endif
