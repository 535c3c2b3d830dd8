/* datafile.c: whole-file reads of the test networks. */
#include "datafile.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

char *ng_test_edit_data(const char *relpath, long line, const char *repl, long cut_lines,
                        size_t *len) {
  size_t n;
  char *text = ng_test_read_data(relpath, &n);
  char *out = text ? malloc(n + (repl ? strlen(repl) : 0) + 2) : NULL;
  if (!out) {
    free(text);
    return NULL;
  }
  size_t k = 0;
  long at = 1;
  for (size_t i = 0; i < n && !(cut_lines > 0 && at > cut_lines); at++) {
    const char *nl = memchr(text + i, '\n', n - i);
    size_t end = nl ? (size_t)(nl - text) + 1 : n;
    if (at != line) {
      memcpy(out + k, text + i, end - i);
      k += end - i;
    } else if (repl) {
      memcpy(out + k, repl, strlen(repl));
      k += strlen(repl);
      out[k++] = '\n';
    }
    i = end;
  }
  out[k] = '\0';
  free(text);
  *len = k;
  return out;
}

bool ng_test_warned(const ng_io_warnings *w, long line, const char *what) {
  for (size_t i = 0; i < w->n; i++)
    if (w->items[i].line == line && strstr(w->items[i].message, what))
      return true;
  return false;
}
