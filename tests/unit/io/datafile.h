/* datafile.h: the network files of tests/data/networks, read whole for the reader tests. */
#ifndef NG_TEST_DATAFILE_H
#define NG_TEST_DATAFILE_H

#include <stdbool.h>
#include <stddef.h>

#include "io/text.h"

/* The contents of NG_TEST_DATA_DIR/relpath (malloc'd, *len bytes, NUL-terminated); NULL with a
 * message on stderr when the file cannot be read. Free with free(). */
char *ng_test_read_data(const char *relpath, size_t *len);

/* The file with its line `line` (1-based) replaced by repl plus a newline, or removed when repl
 * is NULL; when cut_lines > 0, only its first cut_lines lines. NULL when it cannot be read. */
char *ng_test_edit_data(const char *relpath, long line, const char *repl, long cut_lines,
                        size_t *len);

/* True when some warning of w is at line and its message contains what. */
bool ng_test_warned(const ng_io_warnings *w, long line, const char *what);

#endif
