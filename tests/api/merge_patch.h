/* merge_patch.h: JSON merge patch (RFC 7396) for the data-driven API cases (a case's "patch"
 * applied to its base's request). */
#ifndef NG_TEST_MERGE_PATCH_H
#define NG_TEST_MERGE_PATCH_H

#include <jansson.h>

/* RFC 7396 MergePatch(target, patch): a patch that is not an object replaces the target; an
 * object patch turns a non-object target into {} and then, member by member, removes the
 * target's member where the patch's value is null and otherwise sets it to the merge of the
 * target's member (absent: none) with the patch's value. Arrays are replaced whole.
 *
 * target (may be NULL: no target) and patch are borrowed and left unchanged. Returns a new
 * reference sharing nothing with either, or NULL when memory runs out. Recursion is as deep as
 * the patch (jansson's parser bounds the depth of what it reads at 2048). */
json_t *ng_test_merge_patch(json_t *target, json_t *patch);

#endif
