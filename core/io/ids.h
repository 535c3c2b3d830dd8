/* ids.h: components found by their integer id (bus numbers, junction ids), for the readers. */
#ifndef NG_IO_IDS_H
#define NG_IO_IDS_H

#include <stddef.h>

/* A component's id and its index (row) in its table. */
typedef struct ng_io_id {
  long id;
  size_t index;
} ng_io_id;

/* Sorts n pairs by id, equal ids by index (so a repeated id's later row comes second). */
void ng_io_ids_sort(ng_io_id *ids, size_t n);

/* In sorted ids: the position k >= 1 of the first pair whose id equals that of pair k - 1 (the
 * later row of a repeated id), or SIZE_MAX when the ids are unique. */
size_t ng_io_ids_repeat(const ng_io_id *ids, size_t n);

/* In sorted ids: the index of a component with that id, or SIZE_MAX. O(log n). */
size_t ng_io_ids_find(const ng_io_id *ids, size_t n, long id);

#endif
