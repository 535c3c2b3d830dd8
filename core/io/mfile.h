/* mfile.h: the subset of MATLAB that MATPOWER and Matgas case files are written in, read into a
 * list of named values (numbers, strings, matrices, cell arrays) with the line of each. */
#ifndef NG_IO_MFILE_H
#define NG_IO_MFILE_H

#include <stdbool.h>
#include <stddef.h>

#include "base/error.h"
#include "io/text.h"

/* Longest input accepted (bytes): beyond it ng_mfile_parse answers NG_ETOOBIG. Memory use is at
 * most about 16 bytes per input byte, time linear in the input (plus n log n in the number of
 * assignments, to find repeated names). */
#define NG_MFILE_MAX_BYTES ((size_t)64 << 20)

/* Longest assigned name ("mpc.bus_name") and longest column name of a %column_names% line. */
#define NG_MFILE_NAME_MAX 128

typedef enum ng_mfile_kind {
  NG_MFILE_NUMBER, /* mpc.baseMVA = 100; */
  NG_MFILE_STRING, /* mpc.version = '2'; */
  NG_MFILE_MATRIX, /* mpc.bus = [ ... ]; entries numbers or strings (Matgas mixes them) */
  NG_MFILE_CELL    /* mpc.genfuel = { 'coal'; 'wind' }; */
} ng_mfile_kind;

/* One entry of a matrix or cell array: a string when text is not NULL, otherwise a number (which
 * may be Inf or NaN when the file writes them: readers check finiteness). */
typedef struct ng_mfile_entry {
  double number;    /* 0 for a string */
  const char *text; /* NUL-terminated, quotes removed, '' read as '; NULL for a number */
} ng_mfile_entry;

/* A named value of the file. All pointers are owned by the ng_mfile and valid until
 * ng_mfile_free. */
typedef struct ng_mfile_value {
  const char *name; /* as written, struct prefix included: "mpc.bus", "mgc.sound_speed" */
  long line;        /* 1-based line of the name */
  ng_mfile_kind kind;
  double number;    /* NG_MFILE_NUMBER (may be Inf or NaN, as written) */
  const char *text; /* NG_MFILE_STRING */
  /* NG_MFILE_MATRIX and NG_MFILE_CELL: rows x cols entries, row-major; [] is 0 x 0. Every row
   * has the same number of entries (a ragged row is an error). */
  size_t rows, cols;
  ng_mfile_entry *entries;
  long *row_lines; /* rows: the line of the first entry of each row */
  /* The names of a %column_names% comment line directly before the assignment (n_column_names
   * 0 when there is none); as many as cols unless the table is empty. */
  size_t n_column_names;
  const char **column_names;
  long column_names_line;
} ng_mfile_value;

/* A parsed file. Zero-initialise before ng_mfile_parse; free with ng_mfile_free. */
typedef struct ng_mfile {
  /* "function mpc = case9": output "mpc", function_name "case9"; both NULL without a header. A
   * version 1 MATPOWER header "function [baseMVA, bus, gen] = case9" has output "[baseMVA, bus,
   * gen]". A quoted name ('NG146.json') is unquoted; the name is otherwise the rest of the line. */
  const char *output;
  const char *function_name;
  long function_line;
  ng_mfile_value *values; /* in the order of the file */
  size_t n;
  struct ng_mfile_block *arena; /* private: storage of names and strings */
  size_t cap;                   /* private */
} ng_mfile;

/* Parses text[0..len) (need not be NUL-terminated). Statements are assignments `name = value`
 * (name an identifier with dotted fields; value a number, a quoted string, a matrix [...] or a
 * cell array {...}) ended by ';', ',' or a newline, the header `function out = name` (at most
 * one, before any assignment), and `end`/`return`. In matrices, rows end at ';' or a newline,
 * entries are separated by blanks, tabs or commas; `...` continues a line; '%' starts a comment;
 * %{ ... %} lines are block comments. Numbers are decimal (ng_io_parse_double) or Inf/NaN.
 * On error returns a negative code with err set at the line to blame (pointer ""): NG_EINVAL
 * for malformed text (unterminated string or matrix, ragged row, a token that is no number, a
 * name assigned twice, column names that do not match the table), NG_ETOOBIG beyond
 * NG_MFILE_MAX_BYTES, NG_ENOMEM; out is then empty (ng_mfile_free is still allowed).
 * warnings (may be NULL) receives remarks such as column names that precede no table. */
int ng_mfile_parse(const char *text, size_t len, ng_mfile *out, ng_io_warnings *warnings,
                   ng_error *err);

/* The value assigned to name ("mpc.bus"), NULL when none. Linear in the number of values. */
const ng_mfile_value *ng_mfile_find(const ng_mfile *m, const char *name);

/* Entry (row, col) of a matrix or cell value; NULL out of range. */
const ng_mfile_entry *ng_mfile_at(const ng_mfile_value *v, size_t row, size_t col);

/* The column of a table named by its %column_names% line, or SIZE_MAX. */
size_t ng_mfile_column(const ng_mfile_value *v, const char *name);

/* Entry (row, col) of a matrix or cell value v as a finite number. NG_EINVAL at the row's line
 * (pointer "") when the entry is missing, text, Inf or NaN; what names the column in the message
 * ("PD" gives "mpc.bus row 3, column 3 (PD): ..."). */
int ng_mfile_number(const ng_mfile_value *v, size_t row, size_t col, const char *what, double *out,
                    ng_error *err);

/* As ng_mfile_number, for an integer column (ids, types): the number must be integral and within
 * the range of long. */
int ng_mfile_long(const ng_mfile_value *v, size_t row, size_t col, const char *what, long *out,
                  ng_error *err);

/* The errors of the readers of these files: sets err (may be NULL; first error wins) to
 * NG_EINVAL at line with pointer "" and a printf-style message; returns NG_EINVAL. */
int ng_mfile_fail(ng_error *err, long line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* ng_io_warn when w is not NULL (an out-of-memory warning is dropped). */
void ng_mfile_warn(ng_io_warnings *w, long line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* A short name of a kind ("matrix"). */
const char *ng_mfile_kind_name(ng_mfile_kind kind);

/* Frees everything m owns and zeroes it; m may be NULL. */
void ng_mfile_free(ng_mfile *m);

#endif
