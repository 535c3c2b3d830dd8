/* merge_patch.c: JSON merge patch (RFC 7396) on jansson values. */
#include "merge_patch.h"

/* The merge of patch into target, an owned reference (stolen; NULL for none) that is changed in
 * place where it is an object. Returns a new reference, or NULL on allocation failure (target is
 * released either way). */
static json_t *merge_owned(json_t *target, json_t *patch) {
  if (!json_is_object(patch)) {
    json_decref(target);
    return json_deep_copy(patch);
  }
  if (!json_is_object(target)) {
    json_decref(target);
    if (!(target = json_object()))
      return NULL;
  }
  const char *key;
  json_t *value;
  json_object_foreach(patch, key, value) {
    if (json_is_null(value)) {
      json_object_del(target, key); /* absent already: nothing to remove */
      continue;
    }
    json_t *merged = merge_owned(json_incref(json_object_get(target, key)), value);
    if (!merged || json_object_set_new(target, key, merged) != 0) {
      json_decref(target);
      return NULL;
    }
  }
  return target;
}

json_t *ng_test_merge_patch(json_t *target, json_t *patch) {
  json_t *copy = NULL;
  if (target && !(copy = json_deep_copy(target)))
    return NULL;
  return merge_owned(copy, patch);
}
