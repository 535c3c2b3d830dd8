/* api.c: configuration defaults, strict body parsing and response ownership for all endpoints. */
#include "api/api.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/problem.h"
#include "base/clock.h"
#include "solve/lp.h"

/* Deepest nesting the duplicate-key locator follows; deeper keys are reported at the body. */
#define DUP_DEPTH_MAX 64

/* One open container while scanning: an object's latest key or an array's current index. */
typedef struct dup_level {
  bool object;
  size_t index;
  char key[NG_POINTER_MAX];
} dup_level;

/* Copies the JSON string token starting at body[*i] (a '"') into out, decoded by jansson (so
 * escapes and \u sequences give the member name itself); advances *i past the token. False when
 * the token does not end before len (never for a prefix jansson accepted). */
static bool dup_string(const char *body, size_t len, size_t *i, char *out, size_t size) {
  size_t j = *i + 1;
  while (j < len && body[j] != '"')
    j += body[j] == '\\' ? 2 : 1;
  if (j >= len)
    return false;
  json_t *s = json_loadb(body + *i, j + 1 - *i, JSON_DECODE_ANY, NULL);
  snprintf(out, size, "%s", json_is_string(s) ? json_string_value(s) : "");
  json_decref(s);
  *i = j + 1;
  return true;
}

/* The JSON pointer of the member whose key jansson found repeated: body[0, end) is the valid
 * prefix up to and including that key, so the pointer is the path of open containers to the
 * innermost object's latest key. Leaves "" in ptr when the prefix cannot be followed. */
static void duplicate_key_pointer(const char *body, size_t len, size_t end, char *ptr,
                                  size_t size) {
  dup_level *stack = calloc(DUP_DEPTH_MAX, sizeof *stack);
  ptr[0] = '\0';
  if (!stack)
    return;
  size_t depth = 0, i = 0;
  bool expect_key = false, ok = true;
  if (end > len)
    end = len;
  while (ok && i < end) {
    char c = body[i];
    if (c == '{' || c == '[') {
      ok = depth < DUP_DEPTH_MAX;
      if (ok) {
        stack[depth].object = c == '{';
        stack[depth].index = 0;
        stack[depth].key[0] = '\0';
        depth++;
        expect_key = c == '{';
      }
      i++;
    } else if (c == '}' || c == ']') {
      ok = depth > 0;
      depth -= ok;
      expect_key = false;
      i++;
    } else if (c == ',') {
      if (depth && stack[depth - 1].object)
        expect_key = true;
      else if (depth)
        stack[depth - 1].index++;
      i++;
    } else if (c == '"') {
      char tmp[NG_POINTER_MAX];
      bool is_key = expect_key && depth && stack[depth - 1].object;
      ok = dup_string(body, len, &i, is_key ? stack[depth - 1].key : tmp,
                      is_key ? sizeof stack[depth - 1].key : sizeof tmp);
      expect_key = false;
    } else {
      i++; /* whitespace, ':', and the characters of numbers and literals */
    }
  }
  if (ok && depth && stack[depth - 1].object) {
    char buf[NG_POINTER_MAX];
    for (size_t k = 0; k < depth; k++) {
      snprintf(buf, sizeof buf, "%s", ptr);
      if (stack[k].object)
        ng_ptr_key(ptr, size, buf, stack[k].key);
      else
        ng_ptr_index(ptr, size, buf, stack[k].index);
    }
  }
  free(stack);
}

void ng_api_config_init(ng_api_config *cfg) {
  cfg->matrix_limit_bytes = (size_t)256 << 20;
  cfg->default_time_limit_s = 10.0;
  cfg->max_time_limit_s = 60.0;
  cfg->max_sweep_values = 64;
  cfg->cache = NULL;
  cfg->arrival_s = 0;
  cfg->stream = NULL;
}

double ng_api_deadline(const ng_api_config *cfg, double limit_s) {
  return (cfg->arrival_s > 0 ? cfg->arrival_s : ng_clock_s()) + limit_s;
}

void ng_api_handle_body(ng_api_handler handler, const char *body, size_t len,
                        const ng_api_config *cfg, ng_api_response *out) {
  out->status = 0;
  out->problem = false;
  out->body = NULL;
  json_error_t jerr;
  json_t *request = json_loadb(body ? body : "", len, JSON_REJECT_DUPLICATES, &jerr);
  if (!request) {
    ng_problem p;
    ng_problem_init(&p);
    char ptr[NG_POINTER_MAX] = "";
    /* A repeated key is named by its pointer, like every other error of a member. */
    if (json_error_code(&jerr) == json_error_duplicate_key)
      duplicate_key_pointer(body ? body : "", len, (size_t)jerr.position, ptr, sizeof ptr);
    ng_problem_add(&p, 400, ptr, "malformed JSON at line %d, column %d: %s", jerr.line, jerr.column,
                   jerr.text);
    ng_problem_respond(&p, out);
    return;
  }
  handler(request, cfg, out);
  json_decref(request);
}

void ng_api_response_clear(ng_api_response *out) {
  json_decref(out->body);
  out->body = NULL;
  out->status = 0;
  out->problem = false;
}

void ng_api_thread_release(void) {
  ng_lp_thread_release();
}
