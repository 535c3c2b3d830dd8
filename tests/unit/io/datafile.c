/* datafile.c: whole-file reads of the test networks. */
#include "datafile.h"

#include <stdio.h>
#include <stdlib.h>

#ifndef NG_TEST_DATA_DIR
#error "NG_TEST_DATA_DIR must name tests/data/networks"
#endif

char *ng_test_read_data(const char *relpath, size_t *len) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", NG_TEST_DATA_DIR, relpath);
  FILE *f = fopen(path, "rb");
  if (!f) {
    perror(path);
    return NULL;
  }
  char *buf = NULL;
  long n = -1;
  if (fseek(f, 0, SEEK_END) == 0 && (n = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0 &&
      (buf = malloc((size_t)n + 1)) && fread(buf, 1, (size_t)n, f) == (size_t)n) {
    buf[n] = '\0';
    *len = (size_t)n;
  } else {
    fprintf(stderr, "%s: cannot read\n", path);
    free(buf);
    buf = NULL;
  }
  fclose(f);
  return buf;
}
