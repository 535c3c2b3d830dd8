/* test_head.c: the front door's judge of each request head (server/head.h), on heads written
 * by hand and on the seed corpus tests/fuzz/heads, whose file names start with the verdict. */
#include <dirent.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "head.h"

static int judge(const char *text, ng_head *h) {
  return ng_head_judge(text, strlen(text), h);
}

/* A sound head gives its method, target and length (the empty line included); the body after it
 * is not read. */
static void test_head_sound_gives_method_target_and_length(void **state) {
  (void)state;
  ng_head h;
  const char *head = "POST /v1/solve?x=1 HTTP/1.1\r\nHost: a\r\nContent-Length: 2\r\n\r\n";
  char buf[128];
  snprintf(buf, sizeof buf, "%s{}", head);
  assert_int_equal(judge(buf, &h), NG_HEAD_SOUND);
  assert_string_equal(h.method, "POST");
  assert_string_equal(h.target, "/v1/solve?x=1");
  assert_int_equal(h.head_len, strlen(head));
}

/* A sound head says how its body is framed: its Content-Length, chunked (which then has no
 * length), or no body; and whether it is HEAD or HTTP/1.0. */
static void test_head_gives_the_framing_of_its_body(void **state) {
  (void)state;
  ng_head h;
  assert_int_equal(judge("POST / HTTP/1.1\r\nHost: a\r\nContent-Length: 1234567\r\n\r\n", &h),
                   NG_HEAD_SOUND);
  assert_true(h.length == 1234567ull && !h.chunked && !h.head_method && !h.http10);
  assert_int_equal(judge("POST / HTTP/1.1\r\nHost: a\r\nTransfer-Encoding:  Chunked \r\n\r\n", &h),
                   NG_HEAD_SOUND);
  assert_true(h.chunked && h.length == 0);
  assert_int_equal(judge("HEAD /healthz HTTP/1.0\r\n\r\n", &h), NG_HEAD_SOUND);
  assert_true(h.head_method && h.http10 && !h.chunked && h.length == 0);
  assert_int_equal(judge("GET / HTTP/1.1\r\nHost: a\r\n\r\n", &h), NG_HEAD_SOUND);
  assert_true(!h.chunked && h.length == 0 && !h.head_method && !h.http10);
}

/* A framing two parsers could read differently is refused before any body byte is passed on:
 * two lengths, a length with a coding, chunked not alone or in HTTP/1.0 (400), another coding
 * (501). Host is left to the access handler. */
static void test_head_refuses_ambiguous_framing(void **state) {
  (void)state;
  ng_head h;
  assert_int_equal(
      judge("POST / HTTP/1.1\r\nHost: a\r\nContent-Length: 5\r\nContent-Length: 5\r\n\r\n", &h),
      400);
  assert_non_null(strstr(h.detail, "2 Content-Length headers"));
  assert_int_equal(judge("POST / HTTP/1.1\r\nHost: a\r\nContent-Length: 5\r\n"
                         "Transfer-Encoding: chunked\r\n\r\n",
                         &h),
                   400);
  assert_non_null(strstr(h.detail, "both Content-Length and Transfer-Encoding"));
  assert_int_equal(judge("POST / HTTP/1.1\r\nTransfer-Encoding: chunked, chunked\r\n\r\n", &h),
                   400);
  assert_int_equal(judge("POST / HTTP/1.0\r\nTransfer-Encoding: chunked\r\n\r\n", &h), 400);
  assert_int_equal(judge("POST / HTTP/1.1\r\nTransfer-Encoding: gzip, chunked\r\n\r\n", &h), 501);
  assert_string_equal(h.detail,
                      "Transfer-Encoding 'gzip, chunked' is not supported: send the body with "
                      "Content-Length or 'Transfer-Encoding: chunked' (Content-Encoding: gzip "
                      "compresses it)");
  assert_int_equal(judge("GET / HTTP/1.1\r\n\r\n", &h), NG_HEAD_SOUND);
}

/* Every prefix of a sound head is incomplete, never refused: the door waits for more bytes. */
static void test_head_every_prefix_of_a_sound_head_is_incomplete(void **state) {
  (void)state;
  const char *head = "GET /healthz HTTP/1.1\r\nHost: a\r\nContent-Length: 0\r\n\r\n";
  ng_head h;
  for (size_t n = 0; n < strlen(head); n++)
    assert_int_equal(ng_head_judge(head, n, &h), NG_HEAD_INCOMPLETE);
  assert_int_equal(ng_head_judge(head, strlen(head), &h), NG_HEAD_SOUND);
}

/* The Content-Length values libmicrohttpd 0.9.75 answers in HTML are 400s here, with the value
 * shown. */
static void test_head_content_length_must_be_digits(void **state) {
  (void)state;
  static const char *const bad[] = {"-1", "5, 5", "+25", "0x19", "abc", "1 2", "", "5;"};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    char buf[128];
    snprintf(buf, sizeof buf, "POST / HTTP/1.1\r\nHost: a\r\nContent-Length: %s\r\n\r\n", bad[i]);
    ng_head h;
    assert_int_equal(judge(buf, &h), 400);
    assert_non_null(strstr(h.detail, "Content-Length"));
  }
  ng_head h;
  assert_int_equal(judge("POST / HTTP/1.1\r\nContent-Length:  25 \r\n\r\n", &h), NG_HEAD_SOUND);
  assert_int_equal(judge("POST / HTTP/1.1\r\ncontent-length: 9223372036854775807\r\n\r\n", &h),
                   NG_HEAD_SOUND);
  assert_int_equal(judge("POST / HTTP/1.1\r\ncontent-length: 9223372036854775808\r\n\r\n", &h),
                   413);
}

/* HTTP/1.0 to 1.9 pass (libmicrohttpd serves 1.2-1.9 as 1.1); 0.x, 2.x and up and another
 * protocol are 505, a malformed version 400. */
static void test_head_versions(void **state) {
  (void)state;
  static const struct {
    const char *version;
    int verdict;
  } cases[] = {{"HTTP/1.0", 0},    {"HTTP/1.1", 0},   {"HTTP/1.9", 0},  {"HTTP/2.0", 505},
               {"HTTP/3.0", 505},  {"HTTP/0.9", 505}, {"SPDY/3", 505},  {"HTTP/1", 400},
               {"HTTP/1.10", 400}, {"HTTP/a.b", 400}, {"http/1.1", 505}};
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    char buf[128];
    snprintf(buf, sizeof buf, "GET / %s\r\nHost: a\r\n\r\n", cases[i].version);
    ng_head h;
    assert_int_equal(judge(buf, &h), cases[i].verdict);
  }
}

/* The target bound is 8192 bytes, the head bound 16384: at the bound sound, one past refused,
 * and known before the line or head ends. */
static void test_head_target_and_head_bounds(void **state) {
  (void)state;
  size_t size = NG_HEAD_MAX_BYTES + 64;
  char *buf = malloc(size + 1);
  assert_non_null(buf);
  ng_head h;
  for (size_t t = NG_TARGET_MAX_BYTES; t <= NG_TARGET_MAX_BYTES + 1; t++) {
    memcpy(buf, "GET /", 5);
    memset(buf + 5, 'a', t - 1);
    strcpy(buf + 4 + t, " HTTP/1.1\r\n\r\n");
    assert_int_equal(judge(buf, &h), t == NG_TARGET_MAX_BYTES ? NG_HEAD_SOUND : 414);
    assert_int_equal(ng_head_judge(buf, 4 + t, &h), t == NG_TARGET_MAX_BYTES ? -1 : 414);
  }
  /* "GET / HTTP/1.1\r\n" (16) + "X: " (3) + v + "\r\n" (2) + "\r\n" (2) = 23 + v bytes. */
  for (size_t total = NG_HEAD_MAX_BYTES; total <= NG_HEAD_MAX_BYTES + 1; total++) {
    size_t v = total - 23;
    memcpy(buf, "GET / HTTP/1.1\r\nX: ", 19);
    memset(buf + 19, 'b', v);
    strcpy(buf + 19 + v, "\r\n\r\n");
    assert_int_equal(strlen(buf), total);
    assert_int_equal(judge(buf, &h), total == NG_HEAD_MAX_BYTES ? NG_HEAD_SOUND : 431);
  }
  memcpy(buf, "GET / HTTP/1.1\r\nX: ", 19);
  memset(buf + 19, 'b', size - 19);
  assert_int_equal(ng_head_judge(buf, NG_HEAD_MAX_BYTES + 1, &h), 431);
  free(buf);
}

/* Field lines: a colon with a token name right before it, no folding, no control bytes. */
static void test_head_field_lines(void **state) {
  (void)state;
  ng_head h;
  assert_int_equal(judge("GET / HTTP/1.1\r\nHost : a\r\n\r\n", &h), 400);
  assert_int_equal(judge("GET / HTTP/1.1\r\nHost\r\n\r\n", &h), 400);
  assert_int_equal(judge("GET / HTTP/1.1\r\n: a\r\n\r\n", &h), 400);
  assert_int_equal(judge("GET / HTTP/1.1\r\nA: b\r\n c\r\n\r\n", &h), 400);
  assert_int_equal(judge("GET / HTTP/1.1\r\nA: b\x7f\r\n\r\n", &h), 400);
  assert_int_equal(judge("GET / HTTP/1.1\r\nA: b\rc\r\n\r\n", &h), 400);
  assert_int_equal(judge("GET / HTTP/1.1\r\nA: b\tc \xc3\xa9\r\n\r\n", &h), NG_HEAD_SOUND);
}

/* Each seed of tests/fuzz/heads (named "<verdict>-<what>.http") gets its verdict. */
static void test_head_seed_corpus_verdicts(void **state) {
  (void)state;
  DIR *dir = opendir(NG_HEAD_CORPUS);
  assert_non_null(dir);
  size_t seen = 0;
  static char buf[1 << 16];
  for (struct dirent *e; (e = readdir(dir));) {
    if (!strstr(e->d_name, ".http"))
      continue;
    char path[512];
    snprintf(path, sizeof path, "%s/%s", NG_HEAD_CORPUS, e->d_name);
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    size_t n = fread(buf, 1, sizeof buf, f);
    fclose(f);
    size_t peek = n < NG_HEAD_MAX_BYTES + 1 ? n : NG_HEAD_MAX_BYTES + 1; /* as the door peeks */
    ng_head h;
    int verdict = ng_head_judge(buf, peek, &h);
    if (verdict != atoi(e->d_name))
      fail_msg("%s: verdict %d", e->d_name, verdict);
    seen++;
  }
  closedir(dir);
  assert_true(seen >= 20);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_head_sound_gives_method_target_and_length),
      cmocka_unit_test(test_head_gives_the_framing_of_its_body),
      cmocka_unit_test(test_head_refuses_ambiguous_framing),
      cmocka_unit_test(test_head_every_prefix_of_a_sound_head_is_incomplete),
      cmocka_unit_test(test_head_content_length_must_be_digits),
      cmocka_unit_test(test_head_versions),
      cmocka_unit_test(test_head_target_and_head_bounds),
      cmocka_unit_test(test_head_field_lines),
      cmocka_unit_test(test_head_seed_corpus_verdicts),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
