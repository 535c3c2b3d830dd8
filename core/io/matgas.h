/* matgas.h: GasModels' Matgas case files read into tables of named columns, with ids, junction
 * references and the line of every row. */
#ifndef NG_IO_MATGAS_H
#define NG_IO_MATGAS_H

#include <stdbool.h>
#include <stddef.h>

#include "base/error.h"
#include "io/text.h"

/* The component tables read (mgc.<name>, ng_matgas_kind_name). */
typedef enum ng_matgas_kind {
  NG_MATGAS_JUNCTION,
  NG_MATGAS_PIPE,
  NG_MATGAS_COMPRESSOR,
  NG_MATGAS_SHORT_PIPE,
  NG_MATGAS_RESISTOR,
  NG_MATGAS_LOSS_RESISTOR,
  NG_MATGAS_REGULATOR,
  NG_MATGAS_VALVE,
  NG_MATGAS_RECEIPT,
  NG_MATGAS_DELIVERY,
  NG_MATGAS_TRANSFER,
  NG_MATGAS_STORAGE,
  NG_MATGAS_KINDS
} ng_matgas_kind;

/* One column of a table, named by the file's %column_names% line or, without one, by GasModels'
 * default order for the table (columns past the defaults are named col_<k>, 1-based). */
typedef struct ng_matgas_column {
  char *name;
  double *number; /* rows values; NAN where the entry is text */
  char **text;    /* NULL when no entry is text; otherwise rows strings, NULL where numbers */
} ng_matgas_column;

/* A component table. Edges (pipe, compressor, short_pipe, resistor, loss_resistor, regulator,
 * valve) have fr_junction and to_junction; receipt, delivery, transfer and storage have
 * junction; the other of these arrays is NULL. Every array has rows entries. */
typedef struct ng_matgas_table {
  bool present; /* the file assigns mgc.<name> */
  long line;    /* line of the assignment, 0 when absent */
  size_t rows;
  long *id;    /* column id: unique within the table */
  long *lines; /* the line of each row */
  long *fr_junction, *to_junction;
  long *junction;
  ng_matgas_column *cols; /* every column of the file, id and references included */
  size_t ncols;
} ng_matgas_table;

/* A Matgas case. Global constants are NAN when the file does not set them (units as written,
 * GasModels' "si" or "usc"). Zero-initialise before ng_matgas_parse; free with ng_matgas_free. */
typedef struct ng_matgas_case {
  char *name;      /* mgc.name, else the function name of the header; NULL when neither */
  char *units;     /* mgc.units: "si" or "usc" */
  int is_per_unit; /* mgc.is_per_unit: 0 or 1; -1 when absent */
  double gas_specific_gravity;
  double specific_heat_capacity_ratio;
  double temperature; /* K */
  double sound_speed; /* m/s */
  double R;           /* J/(mol K) */
  double compressibility_factor;
  double gas_molar_mass;   /* kg/mol */
  double standard_density; /* kg/m^3 */
  double base_pressure, base_length, base_flow, base_mass, base_velocity, base_density, base_volume,
      base_time;
  double energy_factor;
  double economic_weighting;
  ng_matgas_table table[NG_MATGAS_KINDS];
  struct ng_io_id *junction_ids; /* private: junction (id, index) sorted by id */
} ng_matgas_case;

/* Reads a Matgas case from text[0..len). Tables: mgc.junction and mgc.pipe required, the other
 * kinds optional; a table mgc.<kind>_<suffix> with %column_names% (GasModels' extension syntax,
 * e.g. mgc.junction_data) adds its columns to mgc.<kind>. mgc.ne_* (network expansion) and every
 * other field not read are ignored with a warning, as are global constants nashgrid does not
 * know. Checks, each an NG_EINVAL error at the line to blame (pointer ""): mgc.units is 'si' or
 * 'usc'; known numeric constants are finite numbers; each table has an id column (and its
 * references: fr_junction and to_junction, or junction_id); ids and references are integers;
 * ids are unique within a table; every reference names a junction; numeric columns of GasModels'
 * format hold finite numbers, not text; an extension matches its table's rows and adds no
 * column twice. Syntax errors are those of ng_mfile_parse. On error out is left empty. */
int ng_matgas_parse(const char *text, size_t len, ng_matgas_case *out, ng_io_warnings *warnings,
                    ng_error *err);

/* "junction", "pipe", ..., the table's name after "mgc.". */
const char *ng_matgas_kind_name(ng_matgas_kind kind);

/* The column of t called name, NULL when t has none. */
const ng_matgas_column *ng_matgas_column_find(const ng_matgas_table *t, const char *name);

/* Row row of the column called name as a number; NAN when the column is absent, the entry text
 * or the row out of range. */
double ng_matgas_number(const ng_matgas_table *t, size_t row, const char *name);

/* Index in the junction table of the junction with that id, or SIZE_MAX; O(log n). */
size_t ng_matgas_junction_index(const ng_matgas_case *c, long id);

/* Frees everything c owns and zeroes it; c may be NULL. */
void ng_matgas_free(ng_matgas_case *c);

#endif
