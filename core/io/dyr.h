/* dyr.h: the PSS/E dynamics data file (.dyr), read for its synchronous machines: the records of
 * the models GENCLS, GENROU and GENSAL. */
#ifndef NG_IO_DYR_H
#define NG_IO_DYR_H

#include <stdbool.h>
#include <stddef.h>

#include "base/error.h"
#include "io/text.h"

/* The machine models read. Their constants (CONs), in the order of the PSS/E record:
 *   GENCLS (2):  H D
 *   GENROU (14): T'do T''do T'qo T''qo H D Xd Xq X'd X'q X''d Xl S(1.0) S(1.2)
 *   GENSAL (12): T'do T''do T''qo H D Xd Xq X'd X''d Xl S(1.0) S(1.2)
 * Time constants in s, reactances in pu on the machine's MVA base (MBASE of the power-flow data),
 * H in s on that base, D in pu torque per pu speed deviation, S(1.0) and S(1.2) the saturation
 * at 1.0 and 1.2 pu flux. */
typedef enum ng_dyr_model { NG_DYR_GENCLS = 0, NG_DYR_GENROU = 1, NG_DYR_GENSAL = 2 } ng_dyr_model;

#define NG_DYR_CONS_MAX 14 /* the most constants of a machine model (GENROU) */
#define NG_DYR_ID_MAX 2    /* PSS/E machine ids have one or two characters */

/* Bounds that hostile input meets: a token (a number, a name, a quoted string without its
 * quotes) of more than NG_DYR_TOKEN_MAX characters, or a record of any model with more than
 * NG_DYR_RECORD_FIELDS_MAX fields after its model name, is an error. */
#define NG_DYR_TOKEN_MAX 64
#define NG_DYR_RECORD_FIELDS_MAX 1024

/* One machine record. */
typedef struct ng_dyr_machine {
  long bus;                   /* bus number, >= 1 */
  char id[NG_DYR_ID_MAX + 1]; /* machine id: blanks trimmed, letters upper-cased ("1", "G1") */
  ng_dyr_model model;
  double h_s;                   /* inertia constant H >= 0, s on the machine base (0: infinite) */
  double d_pu;                  /* damping D, pu on the machine base */
  bool has_xd_transient;        /* false for GENCLS, which has no X'd */
  double xd_transient_pu;       /* X'd, pu on the machine base; 0 when absent */
  size_t n_cons;                /* 2, 14 or 12 */
  double cons[NG_DYR_CONS_MAX]; /* the record's constants in order; the rest 0 */
  long line;                    /* 1-based line where the record starts (its bus number) */
} ng_dyr_machine;

/* The machines of a file, in file order. Free with ng_dyr_free. */
typedef struct ng_dyr {
  ng_dyr_machine *machines;
  size_t n_machines;
} ng_dyr;

/* Reads the .dyr text s[0..len) (not NUL-terminated; NUL bytes are ordinary non-blank bytes).
 *
 * Syntax: free format, fields separated by blanks or commas; a record is
 * `BUS MODEL ID CON1 CON2 ... /` and may span lines; whatever follows its `/` on the same line is
 * a comment, and so is a line from `@!` on. MODEL is quoted ('GENROU', "GENROU") or not, and
 * compared without regard to case; ID is quoted or not. A quoted string ends on its line and may
 * hold blanks, commas and `/`.
 *
 * Records of other models (exciters, governors, stabilisers, loads, user models) are skipped,
 * each with a warning that names the model and the line; a file without any machine record gets
 * a warning at line 0. warnings may be NULL.
 *
 * Errors (ng_error_set_line, pointer "", line of the record or of the offending token): a record
 * that does not start with an integer bus number (>= 1 for a machine), lacks its model name or
 * machine id, or has no `/` before the end of the text; a machine id that is empty, longer than
 * NG_DYR_ID_MAX or not printable ASCII; a constant that is not a finite decimal number
 * (ng_io_parse_double: a Fortran exponent such as 1.0D-2 is refused); a machine record with another
 * number of constants than its model has; H negative; a second machine record for the same (bus,
 * id); a token or record over the bounds above (NG_EINVAL for all of these); NG_ENOMEM. On error
 * out is left empty and safe to free; warnings keep what was found before the error. */
int ng_dyr_read(const char *s, size_t len, ng_dyr *out, ng_io_warnings *warnings, ng_error *err);

/* Frees the machines and empties d; d may be NULL. */
void ng_dyr_free(ng_dyr *d);

/* The PSS/E name of a model ("GENROU"); "?" for a value outside the enum. */
const char *ng_dyr_model_name(ng_dyr_model model);

/* How many constants a record of the model has (2, 14, 12); 0 outside the enum. */
size_t ng_dyr_model_n_cons(ng_dyr_model model);

#endif
