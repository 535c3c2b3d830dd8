/* test_merge_patch.c: the JSON merge patch of the API cases against RFC 7396 Appendix A. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "merge_patch.h"

static json_t *parse(const char *text) {
  json_error_t e;
  json_t *v = json_loads(text, JSON_DECODE_ANY | JSON_REJECT_DUPLICATES, &e);
  assert_non_null(v);
  return v;
}

/* Fails the test unless a and b are equal JSON values, printing both. */
static void assert_json_equal(json_t *a, json_t *b, size_t example) {
  if (!json_equal(a, b)) {
    char *sa = json_dumps(a, JSON_ENCODE_ANY), *sb = json_dumps(b, JSON_ENCODE_ANY);
    print_error("example %zu: %s != %s\n", example, sa ? sa : "?", sb ? sb : "?");
    free(sa);
    free(sb);
    fail();
  }
}

/* The 15 examples of RFC 7396 Appendix A (tests/api/rfc7396-examples.json, copied from the RFC
 * in its order), each giving its result and leaving its original and patch unchanged. */
static void test_merge_patch_reproduces_rfc7396_appendix_a(void **state) {
  (void)state;
  json_error_t e;
  json_t *file = json_load_file(NG_RFC7396_EXAMPLES, JSON_REJECT_DUPLICATES, &e);
  assert_non_null(file);
  json_t *examples = json_object_get(file, "examples");
  assert_int_equal(json_array_size(examples), 15);
  size_t i;
  json_t *ex;
  json_array_foreach(examples, i, ex) {
    json_t *original = json_object_get(ex, "original"), *patch = json_object_get(ex, "patch");
    json_t *original_before = json_deep_copy(original), *patch_before = json_deep_copy(patch);
    json_t *result = ng_test_merge_patch(original, patch);
    assert_non_null(result);
    assert_json_equal(result, json_object_get(ex, "result"), i + 1);
    assert_json_equal(original, original_before, i + 1);
    assert_json_equal(patch, patch_before, i + 1);
    json_decref(result);
    json_decref(original_before);
    json_decref(patch_before);
  }
  json_decref(file);
}

/* Changing the result changes neither input: the merged members are copies. */
static void test_merge_patch_result_shares_nothing_with_its_inputs(void **state) {
  (void)state;
  json_t *target = parse("{\"a\": {\"b\": 1}, \"k\": [1]}");
  json_t *patch = parse("{\"c\": {\"d\": 2}, \"a\": {\"e\": 3}}");
  json_t *target_ref = json_deep_copy(target), *patch_ref = json_deep_copy(patch);
  json_t *result = ng_test_merge_patch(target, patch);
  assert_non_null(result);
  json_object_set_new(json_object_get(result, "a"), "b", json_integer(9));
  json_object_set_new(json_object_get(result, "c"), "d", json_integer(9));
  json_array_append_new(json_object_get(result, "k"), json_integer(9));
  assert_json_equal(target, target_ref, 0);
  assert_json_equal(patch, patch_ref, 0);
  json_decref(target_ref);
  json_decref(patch_ref);
  json_decref(result);
  json_decref(target);
  json_decref(patch);
}

/* A replaced member keeps its place and new members follow the target's, so a patched request
 * lists its members (and reports the first of several errors) in the base's order. Without a
 * target an object patch applies to {} (nulls dropped), any other patch is the result. */
static void test_merge_patch_keeps_member_order_and_accepts_no_target(void **state) {
  (void)state;
  json_t *target = parse("{\"x\": 1, \"y\": {\"p\": 1, \"q\": 2}}");
  json_t *patch = parse("{\"z\": 4, \"y\": {\"p\": null, \"r\": 3}, \"x\": 3}");
  json_t *result = ng_test_merge_patch(target, patch);
  char *text = json_dumps(result, JSON_COMPACT);
  assert_string_equal(text, "{\"x\":3,\"y\":{\"q\":2,\"r\":3},\"z\":4}");
  free(text);
  json_decref(result);
  result = ng_test_merge_patch(NULL, patch);
  text = json_dumps(result, JSON_COMPACT);
  assert_string_equal(text, "{\"z\":4,\"y\":{\"r\":3},\"x\":3}");
  free(text);
  json_decref(result);
  json_t *three = json_integer(3);
  result = ng_test_merge_patch(NULL, three);
  assert_json_equal(result, three, 0);
  json_decref(result);
  json_decref(three);
  json_decref(target);
  json_decref(patch);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_merge_patch_reproduces_rfc7396_appendix_a),
      cmocka_unit_test(test_merge_patch_result_shares_nothing_with_its_inputs),
      cmocka_unit_test(test_merge_patch_keeps_member_order_and_accepts_no_target),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
