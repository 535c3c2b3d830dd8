/* simulate_stream.c: the /v1/simulate answer written from its series as it is read. */
#include "api/simulate_stream.h"

#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "api/dtoa.h"
#include "api/json_write.h"
#include "base/alloc.h"

/* One piece of the text: fixed text, or a series of numbers (scaled by 100 / nominal for the
 * percentages, as encode_answer of simulate.c computes them). */
typedef struct segment {
  const char *text; /* NULL for a series */
  size_t len;
  const double *values;
  size_t n;
  bool percent;
} segment;

typedef struct sim_stream {
  ng_api_stream base;
  double *series;
  double nominal;
  char **owned; /* the texts made here (output heads, the nominal cost), n_owned of them */
  size_t n_owned;
  segment *segs;
  size_t n_segs;
  /* Where reading stands: segment i, byte or number k in it, and a number formatted but not yet
   * copied out (pend[pend_off, pend_len)). */
  size_t i, k;
  char pend[NG_DTOA_MAX + 1];
  size_t pend_len, pend_off;
} sim_stream;

static void destroy(ng_api_stream *base) {
  sim_stream *s = (sim_stream *)base;
  for (size_t j = 0; j < s->n_owned; j++)
    free(s->owned[j]);
  free(s->owned);
  free(s->segs);
  free(s->series);
  free(s);
}

static size_t read_text(ng_api_stream *base, char *buf, size_t max) {
  sim_stream *s = (sim_stream *)base;
  size_t w = 0;
  while (w < max) {
    if (s->pend_off < s->pend_len) {
      size_t n = s->pend_len - s->pend_off < max - w ? s->pend_len - s->pend_off : max - w;
      memcpy(buf + w, s->pend + s->pend_off, n);
      s->pend_off += n;
      w += n;
      continue;
    }
    if (s->i == s->n_segs)
      break;
    const segment *g = &s->segs[s->i];
    if (g->text) {
      size_t n = g->len - s->k < max - w ? g->len - s->k : max - w;
      memcpy(buf + w, g->text + s->k, n);
      s->k += n;
      w += n;
    } else if (s->k < g->n) {
      size_t p = 0;
      if (s->k)
        s->pend[p++] = ',';
      double v = g->percent ? 100 * g->values[s->k] / s->nominal : g->values[s->k];
      p += ng_dtoa(v, s->pend + p);
      s->pend_len = p;
      s->pend_off = 0;
      s->k++;
      continue;
    }
    if ((g->text && s->k == g->len) || (!g->text && s->k == g->n)) {
      s->i++;
      s->k = 0;
    }
  }
  return w;
}

/* Keeps text (malloc'ed; NULL is a failure) as segment *n of s. */
static bool add_owned(sim_stream *s, char *text, size_t *n) {
  if (!text)
    return false;
  s->owned[s->n_owned++] = text;
  s->segs[(*n)++] = (segment){text, strlen(text), NULL, 0, false};
  return true;
}

static void add_text(sim_stream *s, const char *text, size_t *n) {
  s->segs[(*n)++] = (segment){text, strlen(text), NULL, 0, false};
}

static void add_series(sim_stream *s, const double *v, size_t nt, bool percent, size_t *n) {
  s->segs[(*n)++] = (segment){NULL, 0, v, nt, percent};
}

/* "<comma>{\"name\":<name as JSON>,\"values\":[" (malloc'ed), or NULL out of memory. */
static char *state_head(const char *name, bool comma) {
  json_t *str = json_string(name);
  size_t len = 0;
  char *quoted = str ? ng_json_write(str, &len) : NULL;
  json_decref(str);
  if (!quoted)
    return NULL;
  size_t size = len + 32;
  char *head = malloc(size);
  if (head) {
    strcpy(head, comma ? ",{\"name\":" : "{\"name\":");
    strcat(head, quoted);
    strcat(head, ",\"values\":[");
  }
  free(quoted);
  return head;
}

ng_api_stream *ng_simulate_stream_new(double *series, size_t nt, size_t n_outs,
                                      const char *const *names, double nominal_cost) {
  sim_stream *s = ng_calloc(1, sizeof *s);
  if (!s) {
    free(series);
    return NULL;
  }
  s->series = series;
  s->nominal = nominal_cost;
  s->base.read = read_text;
  s->base.destroy = destroy;
  size_t segs = 0, owned = 0;
  if (!ng_size_add(n_outs, 1, &owned) || !ng_size_mul(n_outs, 3, &segs) ||
      !ng_size_add(segs, 10, &segs))
    goto fail;
  s->owned = ng_calloc(owned, sizeof *s->owned);
  s->segs = ng_calloc(segs, sizeof *s->segs);
  if (!s->owned || !s->segs)
    goto fail;
  size_t n = 0;
  bool percent = nominal_cost > 0;
  add_text(s, "{\"times_s\":[", &n);
  add_series(s, series, nt, false, &n);
  add_text(s, "],\"cost_deviation\":[", &n);
  add_series(s, series + nt, nt, false, &n);
  add_text(s, "],\"cost_deviation_abs\":[", &n);
  add_series(s, series + 2 * nt, nt, false, &n);
  if (percent) {
    add_text(s, "],\"cost_deviation_percent\":[", &n);
    add_series(s, series + nt, nt, true, &n);
    char num[NG_DTOA_MAX], *tail = malloc(64);
    if (tail) {
      size_t len = ng_dtoa(nominal_cost, num);
      memcpy(tail, "],\"nominal_cost\":", 17);
      memcpy(tail + 17, num, len);
      strcpy(tail + 17 + len, ",\"states\":[");
    }
    if (!add_owned(s, tail, &n))
      goto fail;
  } else {
    add_text(s, "],\"states\":[", &n);
  }
  for (size_t o = 0; o < n_outs; o++) {
    if (!add_owned(s, state_head(names[o], o > 0), &n))
      goto fail;
    add_series(s, series + (3 + o) * nt, nt, false, &n);
    add_text(s, "]}", &n);
  }
  add_text(s, "]}", &n);
  s->n_segs = n;
  s->base.memory_bytes = sizeof *s + (3 + n_outs) * nt * sizeof(double) + segs * sizeof(segment);
  return &s->base;
fail:
  destroy(&s->base);
  return NULL;
}
