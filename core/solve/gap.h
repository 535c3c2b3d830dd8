/* gap.h: the relative gap of a certificate, one definition for every solver. */
#ifndef NG_GAP_H
#define NG_GAP_H

/* Relative gap at or under which an answer is called exact. */
#define NG_EXACT_GAP 1e-9

/* Fraction of the payoff scale under which a value counts as zero for the relative gap. */
#define NG_GAP_SCALE_FLOOR 1e-6

/* (upper - lower) / max(|upper|, |lower|, NG_GAP_SCALE_FLOOR * payoff_scale), clamped at 0 (a lower
 * bound above the upper one can only be rounding, both being payoffs of exact best responses).
 * payoff_scale is the largest absolute payoff of a pure profile (0 when unknown): it keeps the
 * gap of a game whose value is 0 from dividing rounding noise by zero; for such a game exact then
 * means upper - lower <= 1e-15 times the payoff scale. A payoff scale that is not finite floors
 * nothing. Bounds that are NaN or infinite certify nothing: the gap is then +inf, never exact. */
double ng_gap_relative(double lower, double upper, double payoff_scale);

#endif
