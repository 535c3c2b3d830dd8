/* datafile.h: the network files of tests/data/networks, read whole for the reader tests. */
#ifndef NG_TEST_DATAFILE_H
#define NG_TEST_DATAFILE_H

#include <stddef.h>

/* The contents of NG_TEST_DATA_DIR/relpath (malloc'd, *len bytes, NUL-terminated); NULL with a
 * message on stderr when the file cannot be read. Free with free(). */
char *ng_test_read_data(const char *relpath, size_t *len);

#endif
