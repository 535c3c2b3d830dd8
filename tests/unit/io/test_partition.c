/* test_partition.c: METIS partitions of graphs whose best cuts are known by hand. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include <limits.h>
#include <math.h>
#include <string.h>

#include "io/partition.h"

#define MAX_EDGES 256

/* A graph under construction: edges as (u, v) pairs, optional weights. */
typedef struct graph {
  size_t n, m;
  size_t e[2 * MAX_EDGES];
  long w[MAX_EDGES];
} graph;

static void add_edge(graph *g, size_t u, size_t v, long w) {
  assert_true(g->m < MAX_EDGES);
  g->e[2 * g->m] = u;
  g->e[2 * g->m + 1] = v;
  g->w[g->m++] = w;
}

/* The weight of the edges whose ends are in different parts, counted here independently. */
static long long cut_of(const graph *g, const size_t *part) {
  long long c = 0;
  for (size_t k = 0; k < g->m; k++)
    if (part[g->e[2 * k]] != part[g->e[2 * k + 1]])
      c += g->w[k];
  return c;
}

/* Partitions g (weights used) and checks that every part index is in range and that the
 * returned cut is the cut of the answer. */
static void split(const graph *g, size_t n_parts, size_t *part, long long *cut) {
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_partition_graph(g->n, g->e, g->m, g->w, n_parts, NULL, part, cut, &err),
                   NG_OK);
  for (size_t i = 0; i < g->n; i++)
    assert_true(part[i] < n_parts);
  assert_int_equal(*cut, cut_of(g, part));
}

static size_t part_size(const size_t *part, size_t n, size_t p) {
  size_t s = 0;
  for (size_t i = 0; i < n; i++)
    s += part[i] == p;
  return s;
}

static void grid4(graph *g) {
  memset(g, 0, sizeof *g);
  g->n = 16;
  for (size_t r = 0; r < 4; r++)
    for (size_t c = 0; c < 4; c++) {
      if (c < 3)
        add_edge(g, 4 * r + c, 4 * r + c + 1, 1);
      if (r < 3)
        add_edge(g, 4 * r + c, 4 * r + c + 4, 1);
    }
}

static void test_partition_splits_two_cliques_at_their_bridge(void **state) {
  (void)state;
  graph g = {.n = 10};
  for (size_t a = 0; a < 5; a++)
    for (size_t b = a + 1; b < 5; b++) {
      add_edge(&g, a, b, 1);
      add_edge(&g, a + 5, b + 5, 1);
    }
  add_edge(&g, 4, 5, 1);
  size_t part[10];
  long long cut;
  split(&g, 2, part, &cut);
  assert_int_equal(cut, 1);
  for (size_t i = 1; i < 5; i++) {
    assert_int_equal(part[i], part[0]);
    assert_int_equal(part[i + 5], part[5]);
  }
  assert_int_not_equal(part[0], part[5]);
}

static void test_partition_cuts_a_path_of_8_once_into_halves(void **state) {
  (void)state;
  graph g = {.n = 8};
  for (size_t i = 0; i + 1 < 8; i++)
    add_edge(&g, i, i + 1, 1);
  size_t part[8];
  long long cut;
  split(&g, 2, part, &cut);
  assert_int_equal(cut, 1);
  assert_int_equal(part_size(part, 8, 0), 4);
  assert_int_equal(part_size(part, 8, 1), 4);
  for (size_t i = 1; i < 4; i++) {
    assert_int_equal(part[i], part[0]);
    assert_int_equal(part[i + 4], part[4]);
  }
}

static void test_partition_grid_4x4_into_4_balanced_parts(void **state) {
  (void)state;
  graph g;
  grid4(&g);
  size_t part[16];
  long long cut;
  split(&g, 4, part, &cut);
  assert_true(cut <= 8); /* the four 2x2 quadrants cut 8 of the 24 edges */
  for (size_t p = 0; p < 4; p++)
    assert_int_equal(part_size(part, 16, p), 4);
}

static void test_partition_grid_4x4_into_3_parts_reaches_the_optimum_cut(void **state) {
  (void)state;
  /* by exhaustive search over parts of 5, 5 and 6 vertices the least cut is 8 (row 0 with
   * vertex 4, {5, 8, 9, 12, 13}, the other six); k-way alone cuts 11 here */
  graph g;
  grid4(&g);
  size_t part[16];
  long long cut;
  split(&g, 3, part, &cut);
  assert_int_equal(cut, 8);
  size_t sizes[3] = {part_size(part, 16, 0), part_size(part, 16, 1), part_size(part, 16, 2)};
  for (size_t p = 0; p < 3; p++)
    assert_true(sizes[p] == 5 || sizes[p] == 6);
}

static void test_partition_one_part_and_one_part_per_vertex(void **state) {
  (void)state;
  graph g;
  grid4(&g);
  size_t part[16];
  long long cut;
  split(&g, 1, part, &cut);
  assert_int_equal(cut, 0);
  for (size_t i = 0; i < 16; i++)
    assert_int_equal(part[i], 0);
  split(&g, 16, part, &cut);
  assert_int_equal(cut, 24);
  for (size_t p = 0; p < 16; p++)
    assert_int_equal(part_size(part, 16, p), 1);
}

static void test_partition_fills_every_part_when_parts_are_nearly_vertices(void **state) {
  (void)state;
  graph g;
  grid4(&g);
  size_t part[16];
  long long cut;
  for (size_t k = 9; k < 16; k++) {
    split(&g, k, part, &cut);
    for (size_t p = 0; p < k; p++)
      assert_true(part_size(part, 16, p) >= 1);
  }
}

static void test_partition_merges_repeated_edges_and_ignores_self_loops(void **state) {
  (void)state;
  /* the 4-cycle 0-1-2-3-0 with 0-1 and 2-3 given three times each: the heavy pairs stay
   * together, the cut is the two single edges */
  graph g = {.n = 4};
  for (int r = 0; r < 3; r++) {
    add_edge(&g, 0, 1, 1);
    add_edge(&g, 3, 2, 1);
  }
  add_edge(&g, 1, 2, 1);
  add_edge(&g, 3, 0, 1);
  add_edge(&g, 2, 2, 50); /* a self-loop is never cut */
  size_t part[4];
  long long cut;
  split(&g, 2, part, &cut);
  assert_int_equal(cut, 2);
  assert_int_equal(part[0], part[1]);
  assert_int_equal(part[2], part[3]);
  assert_int_not_equal(part[0], part[2]);
}

static void test_partition_weights_move_the_cut(void **state) {
  (void)state;
  /* path 0-1-2-3-4-5 with weights 9 1 9 9 9 cut at 1-2 is 1; by count the middle is best */
  graph g = {.n = 6};
  const long w[5] = {9, 1, 9, 9, 9};
  for (size_t i = 0; i < 5; i++)
    add_edge(&g, i, i + 1, w[i]);
  size_t part[6];
  long long cut;
  ng_partition_params p;
  ng_partition_params_init(&p);
  p.imbalance = 1.5; /* parts of 2 and 4 allowed: 4 <= 1.5 x 6 / 2 */
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_partition_graph(g.n, g.e, g.m, g.w, 2, &p, part, &cut, &err), NG_OK);
  assert_int_equal(cut, 1);
  assert_int_equal(cut, cut_of(&g, part));
  assert_int_equal(part[0], part[1]);
  assert_int_not_equal(part[1], part[2]);
}

static void test_partition_separates_components_without_cutting(void **state) {
  (void)state;
  graph g = {.n = 8}; /* two disjoint squares */
  for (size_t s = 0; s < 2; s++)
    for (size_t i = 0; i < 4; i++)
      add_edge(&g, 4 * s + i, 4 * s + (i + 1) % 4, 1);
  size_t part[8];
  long long cut;
  split(&g, 2, part, &cut);
  assert_int_equal(cut, 0);
  assert_int_equal(part_size(part, 8, 0), 4);
  /* no edges at all */
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_partition_graph(6, NULL, 0, NULL, 3, NULL, part, &cut, &err), NG_OK);
  assert_int_equal(cut, 0);
  for (size_t p = 0; p < 3; p++)
    assert_int_equal(part_size(part, 6, p), 2);
}

static void test_partition_is_deterministic_for_a_seed(void **state) {
  (void)state;
  graph g = {.n = 60};
  unsigned long long x = 12345;
  for (size_t k = 0; k < MAX_EDGES; k++) {
    x = x * 6364136223846793005ull + 1442695040888963407ull;
    add_edge(&g, (size_t)(x >> 33) % 60, (size_t)(x >> 13) % 60, 1 + (long)((x >> 50) % 4));
  }
  size_t a[60], b[60];
  long long ca, cb;
  for (int seed = 1; seed <= 3; seed++) {
    ng_partition_params p;
    ng_partition_params_init(&p);
    p.seed = seed;
    ng_error err;
    ng_error_init(&err);
    assert_int_equal(ng_partition_graph(g.n, g.e, g.m, g.w, 5, &p, a, &ca, &err), NG_OK);
    assert_int_equal(ng_partition_graph(g.n, g.e, g.m, g.w, 5, &p, b, &cb, &err), NG_OK);
    assert_memory_equal(a, b, sizeof a);
    assert_int_equal(ca, cb);
    assert_int_equal(ca, cut_of(&g, a));
  }
}

static void assert_refused(size_t n, const size_t *e, size_t m, const long *w, size_t k,
                           const ng_partition_params *p, int code, const char *pointer) {
  size_t part[16];
  long long cut;
  ng_error err;
  ng_error_init(&err);
  assert_int_equal(ng_partition_graph(n, e, m, w, k, p, part, &cut, &err), code);
  assert_int_equal(err.code, code);
  assert_string_equal(err.pointer, pointer);
}

static void test_partition_refuses_bad_parts_edges_and_weights(void **state) {
  (void)state;
  const size_t e[8] = {0, 1, 1, 2, 2, 3, 3, 4};
  const long w[4] = {1, 1, 0, 1};
  const long big[4] = {1, 1, LONG_MAX, 1};
  const long half[4] = {INT_MAX / 2, INT_MAX / 2, 1, 1};
  assert_refused(5, e, 4, NULL, 0, NULL, NG_EINVAL, "/parts");
  assert_refused(5, e, 4, NULL, 6, NULL, NG_EINVAL, "/parts");
  assert_refused(0, NULL, 0, NULL, 1, NULL, NG_EINVAL, "/parts");
  assert_refused(4, e, 4, NULL, 2, NULL, NG_EINVAL, "/edges/3");
  assert_refused(5, e, 4, w, 2, NULL, NG_EINVAL, "/weights/2");
  assert_refused(5, e, 4, big, 2, NULL, NG_ETOOBIG, "/weights");
  assert_refused(5, e, 4, half, 2, NULL, NG_ETOOBIG, "/weights");
  ng_partition_params p;
  ng_partition_params_init(&p);
  p.imbalance = 1.0;
  assert_refused(5, e, 4, NULL, 2, &p, NG_EINVAL, "/imbalance");
  p.imbalance = NAN;
  assert_refused(5, e, 4, NULL, 2, &p, NG_EINVAL, "/imbalance");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_partition_splits_two_cliques_at_their_bridge),
      cmocka_unit_test(test_partition_cuts_a_path_of_8_once_into_halves),
      cmocka_unit_test(test_partition_grid_4x4_into_4_balanced_parts),
      cmocka_unit_test(test_partition_grid_4x4_into_3_parts_reaches_the_optimum_cut),
      cmocka_unit_test(test_partition_one_part_and_one_part_per_vertex),
      cmocka_unit_test(test_partition_fills_every_part_when_parts_are_nearly_vertices),
      cmocka_unit_test(test_partition_merges_repeated_edges_and_ignores_self_loops),
      cmocka_unit_test(test_partition_weights_move_the_cut),
      cmocka_unit_test(test_partition_separates_components_without_cutting),
      cmocka_unit_test(test_partition_is_deterministic_for_a_seed),
      cmocka_unit_test(test_partition_refuses_bad_parts_edges_and_weights),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
