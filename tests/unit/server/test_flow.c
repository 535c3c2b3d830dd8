/* test_flow.c: the front door's scanners (server/flow.h) of chunked request bodies and of the
 * answers libmicrohttpd writes, on bodies and answers written by hand, split at every offset, and
 * on the seed corpus tests/fuzz/flow (file names start with the verdicts). */
#include <dirent.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "flow.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* ---- chunked bodies ---- */

/* One scan of a whole text by a new scanner; *used and the scanner are the caller's. */
static int scan_text(ng_chunks *c, const char *text, size_t *used) {
  ng_chunks_init(c);
  return ng_chunks_scan(c, text, strlen(text), used);
}

/* The verdict of a whole text, detail in c. */
static int verdict(ng_chunks *c, const char *text) {
  size_t used;
  return scan_text(c, text, &used);
}

/* RFC 9112 §7.1's example with extensions and trailers, then the next request. Its elements, as
 * counted by hand: the chunk-size line "4;name=val\r\n" (12 bytes), 4 bytes of data, CRLF,
 * "5\r\n" (3), 5 of data, CRLF, "E; a=b\r\n" (8), 14 of data, CRLF, "0;last\r\n" (8), the trailer
 * lines "Expires: never\r\n" (16) and "X-Sum: 42\r\n" (11), and the final CRLF: 89 bytes. */
static const char body_example[] = "4;name=val\r\nWiki\r\n"
                                   "5\r\npedia\r\n"
                                   "E; a=b\r\n in\r\n\r\nchunks.\r\n"
                                   "0;last\r\n"
                                   "Expires: never\r\n"
                                   "X-Sum: 42\r\n"
                                   "\r\n"
                                   "GET /healthz HTTP/1.1\r\nHost: a\r\n\r\n";
#define BODY_EXAMPLE_END 89

/* The elements of body_example up to its end: length, and whether it is data (never held). */
static const struct {
  size_t len;
  bool data;
} body_elements[] = {{12, false}, {4, true},   {2, false}, {3, false}, {5, true},
                     {2, false},  {8, false},  {14, true}, {2, false}, {8, false},
                     {16, false}, {11, false}, {2, false}};

/* The held count after the first k bytes of body_example (k < its end), from the element list:
 * the bytes of an element begun but not complete, none inside data. */
static size_t expected_held(size_t k) {
  size_t start = 0;
  for (size_t i = 0; i < sizeof body_elements / sizeof body_elements[0]; i++) {
    size_t end = start + body_elements[i].len;
    if (k < end)
      return body_elements[i].data ? 0 : k - start;
    start = end;
  }
  return 0;
}

static void test_chunks_body_with_extensions_and_trailers_ends_before_next_request(void **state) {
  (void)state;
  size_t sum = 0;
  for (size_t i = 0; i < sizeof body_elements / sizeof body_elements[0]; i++)
    sum += body_elements[i].len;
  assert_int_equal(sum, BODY_EXAMPLE_END);
  assert_memory_equal(body_example + BODY_EXAMPLE_END, "GET ", 4);
  ng_chunks c;
  size_t used = 0;
  assert_int_equal(scan_text(&c, body_example, &used), NG_FLOW_END);
  assert_int_equal(used, BODY_EXAMPLE_END);
  assert_int_equal(ng_chunks_held(&c), 0);
  /* Once ended, nothing more is the body's. */
  assert_int_equal(ng_chunks_scan(&c, "GET", 3, &used), NG_FLOW_END);
  assert_int_equal(used, 0);
}

/* Fed one byte at a time: every byte before the end is the body's, the end comes on byte 89, and
 * the held count follows the elements (a partial line is held from its first byte, which came in
 * an earlier call). */
static void test_chunks_byte_by_byte_holds_each_partial_element_from_its_start(void **state) {
  (void)state;
  ng_chunks c;
  ng_chunks_init(&c);
  for (size_t k = 1; k <= BODY_EXAMPLE_END; k++) {
    size_t used = 99;
    int v = ng_chunks_scan(&c, body_example + k - 1, 1, &used);
    assert_int_equal(used, 1);
    if (k < BODY_EXAMPLE_END) {
      assert_int_equal(v, NG_FLOW_MORE);
      if (ng_chunks_held(&c) != expected_held(k))
        fail_msg("after %zu bytes: held %zu, expected %zu", k, ng_chunks_held(&c),
                 expected_held(k));
    } else {
      assert_int_equal(v, NG_FLOW_END);
      assert_int_equal(ng_chunks_held(&c), 0);
    }
  }
  /* Spot checks of the element list: inside "4;name=val\r\n", after its CR, in data, after the
   * CR ending data, inside the second trailer line, on the final CR. */
  assert_int_equal(expected_held(5), 5);
  assert_int_equal(expected_held(11), 11);
  assert_int_equal(expected_held(14), 0);
  assert_int_equal(expected_held(17), 1);
  assert_int_equal(expected_held(80), 4);
  assert_int_equal(expected_held(88), 1);
}

/* Split in two at every offset: the same end, and the held count after the first piece. */
static void test_chunks_two_pieces_at_every_offset_end_at_the_same_byte(void **state) {
  (void)state;
  size_t total = strlen(body_example);
  for (size_t s = 0; s <= total; s++) {
    ng_chunks c;
    ng_chunks_init(&c);
    size_t used = 0;
    int v = ng_chunks_scan(&c, body_example, s, &used);
    if (s < BODY_EXAMPLE_END) {
      assert_int_equal(v, NG_FLOW_MORE);
      assert_int_equal(used, s);
      assert_int_equal(ng_chunks_held(&c), expected_held(s));
      size_t used2 = 0;
      assert_int_equal(ng_chunks_scan(&c, body_example + s, total - s, &used2), NG_FLOW_END);
      assert_int_equal(s + used2, BODY_EXAMPLE_END);
    } else {
      assert_int_equal(v, NG_FLOW_END);
      assert_int_equal(used, BODY_EXAMPLE_END);
    }
    assert_int_equal(ng_chunks_held(&c), 0);
  }
}

/* Each refusal is a 400 with a one-line detail saying what was expected, and stays one. */
static void assert_refused(const char *text, const char *words) {
  ng_chunks c;
  int v = verdict(&c, text);
  if (v != 400)
    fail_msg("'%s': verdict %d, expected 400", text, v);
  if (!strstr(c.detail, words))
    fail_msg("'%s': detail '%s' does not say '%s'", text, c.detail, words);
  assert_null(strchr(c.detail, '\n'));
  size_t used;
  assert_int_equal(ng_chunks_scan(&c, "0\r\n\r\n", 5, &used), 400);
}

static void test_chunks_line_endings_must_be_crlf(void **state) {
  (void)state;
  assert_refused("4\nWiki\r\n0\r\n\r\n", "bare LF");
  assert_refused("4;a=b\nWiki\r\n0\r\n\r\n", "bare LF");
  assert_refused("4\rWiki\r\n0\r\n\r\n", "bare CR");
  assert_refused("0\r\nA: b\n\r\n", "bare LF");
  assert_refused("0\r\nA: b\rX\r\n", "bare CR");
  assert_refused("0\r\n\n", "bare LF");
  assert_refused("0\r\n\rX", "bare CR");
}

static void test_chunks_size_is_one_to_fifteen_hex_digits(void **state) {
  (void)state;
  ng_chunks c;
  size_t used;
  /* 15 digits, upper and lower case, is 0xA: ten data bytes. */
  const char *fifteen = "00000000000000A\r\n0123456789\r\n000000000000000\r\n\r\n";
  assert_int_equal(scan_text(&c, fifteen, &used), NG_FLOW_END);
  assert_int_equal(used, strlen(fifteen));
  assert_int_equal(verdict(&c, "a\r\n0123456789\r\n0\r\n\r\n"), NG_FLOW_END);
  /* The largest size, 2^60 - 1, is taken: its data goes on. */
  const char *largest = "fffFFFfffFFFfff\r\nabc";
  assert_int_equal(scan_text(&c, largest, &used), NG_FLOW_MORE);
  assert_int_equal(used, strlen(largest));
  assert_int_equal(ng_chunks_held(&c), 0);
  assert_refused("0000000000000001\r\nx\r\n0\r\n\r\n", "more than 15 hexadecimal digits");
  assert_refused("1000000000000000\r\n", "too large");
  assert_refused("g\r\n", "hexadecimal");
  assert_refused("1g\r\nx\r\n0\r\n\r\n", "not hexadecimal: 'g'");
  assert_refused("0x1\r\nx\r\n0\r\n\r\n", "not hexadecimal: 'x'");
  assert_refused("-1\r\n", "hexadecimal digits, not '-'");
  assert_refused("\r\n", "hexadecimal digits");
  assert_refused("1 ;a\r\nx\r\n0\r\n\r\n", "without white space");
}

static void test_chunks_extensions_are_visible_ascii_space_and_tab(void **state) {
  (void)state;
  ng_chunks c;
  assert_int_equal(verdict(&c, "1; a=\"b c\"\t;d\r\nx\r\n0;e=\x7e\r\n\r\n"), NG_FLOW_END);
  assert_refused("1;a\x01\r\nx\r\n0\r\n\r\n", "chunk extension");
  assert_refused("1;a\x7f\r\nx\r\n0\r\n\r\n", "chunk extension");
  assert_refused("1;\xc3\xa9\r\nx\r\n0\r\n\r\n", "chunk extension");
}

static void test_chunks_data_must_be_followed_by_crlf(void **state) {
  (void)state;
  assert_refused("4\r\nWikiX\r\n0\r\n\r\n", "data must be followed by CRLF");
  assert_refused("4\r\nWiki\rX0\r\n\r\n", "data must be followed by CRLF");
  assert_refused("4\r\nWiki\n0\r\n\r\n", "data must be followed by CRLF");
  assert_refused("3\r\nWiki\r\n0\r\n\r\n", "data must be followed by CRLF");
}

static void test_chunks_trailer_lines_are_token_colon_value(void **state) {
  (void)state;
  ng_chunks c;
  assert_int_equal(verdict(&c, "0\r\nX-a!#$%&'*+.^_`|~9:\tv\xc3\xa9 w\r\nB:\r\n\r\n"), NG_FLOW_END);
  assert_refused("0\r\nBad Name: x\r\n\r\n", "token");
  assert_refused("0\r\nName : x\r\n\r\n", "no white space before its colon");
  assert_refused("0\r\n: x\r\n\r\n", "'Name: value'");
  assert_refused("0\r\nNoColon\r\n\r\n", "'Name: value'");
  assert_refused("0\r\n(x): y\r\n\r\n", "'Name: value'");
  assert_refused("0\r\nA: b\x01\r\n\r\n", "control byte");
  assert_refused("0\r\nA: b\x7f\r\n\r\n", "control byte");
  assert_refused("0\r\nA: b\r\n c\r\n\r\n", "obs-fold");
  assert_refused("0\r\nA: b\r\n\tc\r\n\r\n", "obs-fold");
  assert_refused("0\r\n c\r\n\r\n", "obs-fold");
}

/* A chunk-size line of exactly NG_CHUNK_LINE_MAX bytes (CRLF included) is taken; one more byte
 * is refused on that byte, after the first 4096 were held. */
static void test_chunks_size_line_of_4096_bytes_taken_4097_refused(void **state) {
  (void)state;
  static char line[NG_CHUNK_LINE_MAX + 32];
  ng_chunks c;
  size_t used;
  for (size_t total = NG_CHUNK_LINE_MAX; total <= NG_CHUNK_LINE_MAX + 1; total++) {
    memcpy(line, "1;", 2);
    memset(line + 2, 'x', total - 4);
    strcpy(line + total - 2, "\r\na\r\n0\r\n\r\n");
    int v = scan_text(&c, line, &used);
    if (total == NG_CHUNK_LINE_MAX) {
      assert_int_equal(v, NG_FLOW_END);
      assert_int_equal(used, total + 8);
    } else {
      assert_int_equal(v, 400);
      assert_string_equal(c.detail, "a chunk-size line is longer than 4096 bytes");
      ng_chunks_init(&c);
      assert_int_equal(ng_chunks_scan(&c, line, NG_CHUNK_LINE_MAX, &used), NG_FLOW_MORE);
      assert_int_equal(ng_chunks_held(&c), NG_CHUNK_LINE_MAX);
      assert_int_equal(ng_chunks_scan(&c, line + NG_CHUNK_LINE_MAX, 1, &used), 400);
    }
  }
}

/* A trailer section (its field lines and the final CRLF) of exactly NG_TRAILER_MAX bytes is taken:
 * "0\r\n", then "X: " + v + "\r\n" and "\r\n" with 3 + v + 2 + 2 = 16384, so v = 16377. */
static void test_chunks_trailer_section_of_16384_bytes_taken_16385_refused(void **state) {
  (void)state;
  static char body[NG_TRAILER_MAX + 64];
  ng_chunks c;
  size_t used;
  for (size_t v = 16377; v <= 16378; v++) {
    memcpy(body, "0\r\nX: ", 6);
    memset(body + 6, 'b', v);
    strcpy(body + 6 + v, "\r\n\r\nNEXT");
    int verdict_got = scan_text(&c, body, &used);
    if (v == 16377) {
      assert_int_equal(verdict_got, NG_FLOW_END);
      assert_int_equal(used, 3 + NG_TRAILER_MAX);
    } else {
      assert_int_equal(verdict_got, 400);
      assert_string_equal(c.detail, "the trailer section is longer than 16384 bytes");
    }
  }
  /* Two lines share the bound: "X: " + 8000 bytes + CRLF and "Y: " + w + CRLF and the final
   * CRLF make 8005 + w + 5 + 2, at the bound for w = 8372. */
  for (size_t w = 8372; w <= 8373; w++) {
    memcpy(body, "0\r\nX: ", 6);
    memset(body + 6, 'b', 8000);
    memcpy(body + 8006, "\r\nY: ", 5);
    memset(body + 8011, 'c', w);
    strcpy(body + 8011 + w, "\r\n\r\n");
    assert_int_equal(scan_text(&c, body, &used), w == 8372 ? NG_FLOW_END : 400);
  }
}

/* A 5 MiB chunk in pieces of about 1 MiB: every piece is taken whole, nothing held, and the body
 * ends right after the last chunk. */
static void test_chunks_five_mib_chunk_is_taken_in_a_few_calls(void **state) {
  (void)state;
  const size_t data = (size_t)5 << 20; /* 0x500000 */
  const char head[] = "500000\r\n", tail[] = "\r\n0\r\n\r\nGET";
  size_t total = strlen(head) + data + strlen(tail);
  char *body = malloc(total);
  assert_non_null(body);
  memcpy(body, head, strlen(head));
  memset(body + strlen(head), 'z', data);
  memcpy(body + strlen(head) + data, tail, strlen(tail));
  ng_chunks c;
  ng_chunks_init(&c);
  size_t at = 0, calls = 0, used = 0;
  int v = NG_FLOW_MORE;
  while (v == NG_FLOW_MORE && at < total) {
    size_t piece = total - at < ((size_t)1 << 20) + 7 ? total - at : ((size_t)1 << 20) + 7;
    v = ng_chunks_scan(&c, body + at, piece, &used);
    calls++;
    if (v == NG_FLOW_MORE) {
      assert_int_equal(used, piece);
      assert_int_equal(ng_chunks_held(&c), 0);
    }
    at += used;
  }
  assert_int_equal(v, NG_FLOW_END);
  assert_int_equal(at, total - 3);
  assert_int_equal(calls, 5);
  free(body);
}

/* ---- answers ---- */

static void scan_answers(ng_replies *r, const char *text) {
  ng_replies_scan(r, text, strlen(text));
}

static void test_replies_content_length_answer_ends_on_its_last_byte(void **state) {
  (void)state;
  ng_replies r;
  ng_replies_init(&r);
  assert_true(ng_replies_expect(&r, false));
  const char *answer = "HTTP/1.1 200 OK\r\nContent-Length: \t5 \r\nContent-Type: text/plain\r\n"
                       "\r\nhello";
  ng_replies_scan(&r, answer, strlen(answer) - 1);
  assert_int_equal(r.done, 0);
  assert_int_equal(ng_replies_pending(&r), 1);
  assert_true(ng_replies_busy(&r));
  ng_replies_scan(&r, answer + strlen(answer) - 1, 1);
  assert_int_equal(r.done, 1);
  assert_int_equal(ng_replies_pending(&r), 0);
  assert_false(ng_replies_busy(&r));
  assert_false(r.broken);
}

static void test_replies_chunked_answer_ends_after_its_trailers(void **state) {
  (void)state;
  ng_replies r;
  ng_replies_init(&r);
  assert_true(ng_replies_expect(&r, false));
  const char *answer = "HTTP/1.1 200 OK\r\nTransfer-Encoding: chunked\r\n\r\n"
                       "5;x=y\r\nhello\r\nA\r\n0123456789\r\n0\r\nX-Trailer: 1\r\n\r\n";
  ng_replies_scan(&r, answer, strlen(answer) - 1);
  assert_int_equal(r.done, 0);
  assert_true(ng_replies_busy(&r));
  ng_replies_scan(&r, answer + strlen(answer) - 1, 1);
  assert_int_equal(r.done, 1);
  assert_false(ng_replies_busy(&r));
  assert_false(r.broken);
}

/* The last transfer coding decides: "gzip, Chunked" is chunked (a Content-Length beside it does
 * not count), "chunked, gzip" is framed by the close. */
static void test_replies_last_transfer_coding_decides_chunked(void **state) {
  (void)state;
  ng_replies r;
  ng_replies_init(&r);
  scan_answers(&r,
               "HTTP/1.1 200 OK\r\ntransfer-encoding: gzip, Chunked\r\nContent-Length: 3\r\n\r\n"
               "3\r\nabc\r\n");
  assert_int_equal(r.done, 0);
  scan_answers(&r, "0\r\n\r\n");
  assert_int_equal(r.done, 1);
  scan_answers(&r, "HTTP/1.1 200 OK\r\nTransfer-Encoding: chunked, gzip\r\n\r\n0\r\n\r\n");
  assert_int_equal(r.done, 1);
  assert_true(ng_replies_busy(&r));
  ng_replies_close(&r);
  assert_int_equal(r.done, 2);
  assert_false(r.broken);
}

static void test_replies_continue_is_interim_and_the_final_answer_counts(void **state) {
  (void)state;
  ng_replies r;
  ng_replies_init(&r);
  assert_true(ng_replies_expect(&r, false));
  scan_answers(&r, "HTTP/1.1 100 Continue\r\n\r\n");
  assert_int_equal(r.done, 0);
  assert_int_equal(ng_replies_pending(&r), 1);
  assert_false(ng_replies_busy(&r));
  scan_answers(&r, "HTTP/1.1 200 OK\r\nContent-Length: 0\r\n\r\n");
  assert_int_equal(r.done, 1);
  assert_int_equal(ng_replies_pending(&r), 0);
}

/* The answer to HEAD has no body whatever its Content-Length; the next answer's bytes follow. */
static void test_replies_head_answer_has_no_body(void **state) {
  (void)state;
  ng_replies r;
  ng_replies_init(&r);
  assert_true(ng_replies_expect(&r, false));
  assert_true(ng_replies_expect(&r, true));
  assert_true(ng_replies_expect(&r, false));
  scan_answers(&r, "HTTP/1.1 200 OK\r\nContent-Length: 3\r\n\r\nabc");
  assert_int_equal(r.done, 1);
  scan_answers(&r, "HTTP/1.1 200 OK\r\nContent-Length: 1234\r\n\r\n");
  assert_int_equal(r.done, 2);
  assert_false(ng_replies_busy(&r));
  scan_answers(&r, "HTTP/1.1 200 OK\r\nContent-Length: 1\r\n\r\nx");
  assert_int_equal(r.done, 3);
  assert_int_equal(ng_replies_pending(&r), 0);
}

static void test_replies_204_and_304_have_no_body(void **state) {
  (void)state;
  ng_replies r;
  ng_replies_init(&r);
  assert_true(ng_replies_expect(&r, false));
  assert_true(ng_replies_expect(&r, false));
  scan_answers(&r, "HTTP/1.1 204 No Content\r\nContent-Length: 7\r\n\r\n");
  assert_int_equal(r.done, 1);
  scan_answers(&r, "HTTP/1.1 304 Not Modified\r\nTransfer-Encoding: chunked\r\n\r\n");
  assert_int_equal(r.done, 2);
  assert_false(ng_replies_busy(&r));
  assert_int_equal(ng_replies_pending(&r), 0);
}

static void test_replies_close_delimited_answer_counts_only_on_close(void **state) {
  (void)state;
  ng_replies r;
  ng_replies_init(&r);
  assert_true(ng_replies_expect(&r, false));
  scan_answers(&r, "HTTP/1.1 500 Internal Server Error\r\nConnection: close\r\n\r\n<html>");
  scan_answers(&r, "HTTP/1.1 200 OK\r\n\r\n"); /* body bytes, not an answer */
  assert_int_equal(r.done, 0);
  assert_true(ng_replies_busy(&r));
  ng_replies_close(&r);
  assert_int_equal(r.done, 1);
  assert_int_equal(ng_replies_pending(&r), 0);
  assert_false(ng_replies_busy(&r));
}

static void test_replies_answer_cut_short_by_close_is_not_counted(void **state) {
  (void)state;
  const char *cut[] = {"HTTP/1.1 200 OK\r\nContent-Length: 10\r\n\r\nabc",
                       "HTTP/1.1 200 OK\r\nTransfer-Encoding: chunked\r\n\r\n3\r\nabc\r\n",
                       "HTTP/1.1 200 OK\r\nContent-Length: 0\r\n", "HTTP/1.1 2"};
  for (size_t i = 0; i < sizeof cut / sizeof cut[0]; i++) {
    ng_replies r;
    ng_replies_init(&r);
    assert_true(ng_replies_expect(&r, false));
    scan_answers(&r, cut[i]);
    ng_replies_close(&r);
    assert_int_equal(r.done, 0);
    assert_int_equal(ng_replies_pending(&r), 1);
  }
}

/* Three answers in one buffer (the third to HEAD), ending at bytes 42, 122 and 161 (counted by
 * hand: 17 + 19 + 2 + 4; then 22 + 28 + 2 + 7 + 10 + 3 + 6 + 2; then 17 + 20 + 2). */
static const char three_answers[] = "HTTP/1.1 200 OK\r\nContent-Length: 4\r\n\r\n{}\r\n"
                                    "HTTP/1.1 201 Created\r\nTransfer-Encoding: chunked\r\n\r\n"
                                    "8;ext\r\n01234567\r\n0\r\nT: 1\r\n\r\n"
                                    "HTTP/1.1 200 OK\r\nContent-Length: 99\r\n\r\n";

static unsigned long answers_ended_by(size_t k) {
  return (unsigned long)(k >= 42) + (k >= 122) + (k >= 161);
}

static void expect_three(ng_replies *r) {
  ng_replies_init(r);
  assert_true(ng_replies_expect(r, false));
  assert_true(ng_replies_expect(r, false));
  assert_true(ng_replies_expect(r, true));
}

static void test_replies_three_pipelined_answers_split_at_every_offset(void **state) {
  (void)state;
  size_t total = strlen(three_answers);
  assert_int_equal(total, 161);
  ng_replies r;
  expect_three(&r);
  ng_replies_scan(&r, three_answers, total);
  assert_int_equal(r.done, 3);
  for (size_t s = 0; s <= total; s++) {
    expect_three(&r);
    ng_replies_scan(&r, three_answers, s);
    assert_int_equal(r.done, answers_ended_by(s));
    assert_int_equal(ng_replies_pending(&r), 3 - answers_ended_by(s));
    ng_replies_scan(&r, three_answers + s, total - s);
    assert_int_equal(r.done, 3);
    assert_false(r.broken);
  }
  expect_three(&r);
  for (size_t k = 1; k <= total; k++) {
    ng_replies_scan(&r, three_answers + k - 1, 1);
    assert_int_equal(r.done, answers_ended_by(k));
    /* Busy from each answer's first byte to its last. */
    bool ended = k == 42 || k == 122 || k == 161;
    assert_int_equal(ng_replies_busy(&r), !ended);
  }
}

static void test_replies_busy_from_status_line_to_answer_end(void **state) {
  (void)state;
  ng_replies r;
  ng_replies_init(&r);
  assert_false(ng_replies_busy(&r));
  scan_answers(&r, "H");
  assert_true(ng_replies_busy(&r));
  scan_answers(&r, "TTP/1.1 200 OK\r\nContent-Length: 2\r\n\r\n");
  assert_true(ng_replies_busy(&r));
  scan_answers(&r, "o");
  assert_true(ng_replies_busy(&r));
  scan_answers(&r, "k");
  assert_false(ng_replies_busy(&r));
  /* No request was pending: the answer counts as one to a request that was not HEAD. */
  assert_int_equal(r.done, 1);
  assert_int_equal(ng_replies_pending(&r), 0);
}

static void test_replies_accept_bare_lf_line_endings(void **state) {
  (void)state;
  ng_replies r;
  ng_replies_init(&r);
  scan_answers(&r, "HTTP/1.0 200 OK\nContent-Length: 2\n\nok"
                   "HTTP/1.1 200 OK\nTransfer-Encoding: chunked\n\n2\nok\n0\n\n");
  assert_int_equal(r.done, 2);
  assert_false(r.broken);
}

/* A head line over 256 bytes is cut: ignored unless it frames the body. */
static void test_replies_long_lines_are_cut_and_break_only_framing_fields(void **state) {
  (void)state;
  static char answer[2048];
  ng_replies r;
  ng_replies_init(&r);
  int n = snprintf(answer, sizeof answer,
                   "HTTP/1.1 200 OK\r\nSet-Cookie: %01000d\r\n"
                   "Content-Length: 1\r\n\r\nx",
                   0);
  ng_replies_scan(&r, answer, (size_t)n);
  assert_int_equal(r.done, 1);
  assert_false(r.broken);
  ng_replies_init(&r);
  n = snprintf(answer, sizeof answer, "HTTP/1.1 200 OK\r\nContent-Length: %0300d\r\n\r\n", 1);
  ng_replies_scan(&r, answer, (size_t)n);
  assert_true(r.broken);
  ng_replies_init(&r);
  n = snprintf(answer, sizeof answer, "HTTP/1.1 200 OK\r\nTransfer-Encoding: %300s\r\n\r\n",
               "chunked");
  ng_replies_scan(&r, answer, (size_t)n);
  assert_true(r.broken);
}

static void test_replies_broken_on_garbage_and_nothing_more_counted(void **state) {
  (void)state;
  const char *garbage[] = {"HTPT/1.1 200 OK\r\n\r\n",
                           "HTTP/2 200 OK\r\n\r\n",
                           "HTTP/1.1 2000 OK\r\n\r\n",
                           "HTTP/1.1 20 OK\r\n\r\n",
                           "HTTP/1.1 600 Odd\r\n\r\n",
                           "\r\nHTTP/1.1 200 OK\r\nContent-Length: 0\r\n\r\n",
                           "HTTP/1.1 200 OK\r\nContent-Length: 12a\r\n\r\n",
                           "HTTP/1.1 200 OK\r\nContent-Length: -1\r\n\r\n",
                           "HTTP/1.1 200 OK\r\nContent-Length:\r\n\r\n",
                           "HTTP/1.1 200 OK\r\nContent-Length: 99999999999999999999\r\n\r\n",
                           "HTTP/1.1 200 OK\r\nTransfer-Encoding: chunked\r\n\r\nzz\r\n",
                           "HTTP/1.1 200 OK\r\nTransfer-Encoding: chunked\r\n\r\n1\r\nab\r\n",
                           "HTTP/1.1 200 OK\r\nTransfer-Encoding: chunked\r\n\r\n"
                           "1000000000000000\r\n",
                           "HTTP/1.1 101 Switching Protocols\r\nUpgrade: x\r\n\r\n"};
  for (size_t i = 0; i < sizeof garbage / sizeof garbage[0]; i++) {
    ng_replies r;
    ng_replies_init(&r);
    assert_true(ng_replies_expect(&r, false));
    scan_answers(&r, garbage[i]);
    if (!r.broken)
      fail_msg("not broken by '%s'", garbage[i]);
    scan_answers(&r, "HTTP/1.1 200 OK\r\nContent-Length: 0\r\n\r\n");
    ng_replies_close(&r);
    assert_int_equal(r.done, 0);
  }
}

/* 64 requests may be pending, the 65th is refused; the 64th's HEAD bit (bit 63) is kept. */
static void test_replies_expect_refuses_the_65th_request(void **state) {
  (void)state;
  ng_replies r;
  ng_replies_init(&r);
  for (int i = 0; i < NG_REPLIES_MAX; i++)
    assert_true(ng_replies_expect(&r, i == NG_REPLIES_MAX - 1));
  assert_false(ng_replies_expect(&r, false));
  assert_int_equal(ng_replies_pending(&r), 64);
  for (int i = 0; i < NG_REPLIES_MAX - 1; i++)
    scan_answers(&r, "HTTP/1.1 200 OK\r\nContent-Length: 0\r\n\r\n");
  assert_int_equal(r.done, 63);
  scan_answers(&r, "HTTP/1.1 200 OK\r\nContent-Length: 5\r\n\r\n");
  assert_int_equal(r.done, 64);
  assert_int_equal(ng_replies_pending(&r), 0);
  assert_true(ng_replies_expect(&r, false));
}

/* ---- the seed corpus ---- */

/* Each seed of tests/fuzz/flow (named "<verdict>-<answers>-<what>.bin", README there) gets its
 * verdict and answer count, and the fuzz harness finds its scanners agreeing at all 256 splits. */
static void test_flow_seed_corpus_verdicts_and_every_split(void **state) {
  (void)state;
  DIR *dir = opendir(NG_FLOW_CORPUS);
  assert_non_null(dir);
  size_t seen = 0;
  static uint8_t buf[1 << 16];
  for (struct dirent *e; (e = readdir(dir));) {
    if (!strstr(e->d_name, ".bin"))
      continue;
    char path[512];
    snprintf(path, sizeof path, "%s/%s", NG_FLOW_CORPUS, e->d_name);
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    size_t n = fread(buf, 1, sizeof buf, f);
    fclose(f);
    assert_true(n >= 2);
    char *end;
    long want_verdict = strtol(e->d_name, &end, 10);
    assert_int_equal(*end, '-');
    unsigned long want_answers = strtoul(end + 1, &end, 10);
    assert_int_equal(*end, '-');
    ng_chunks c;
    ng_chunks_init(&c);
    size_t used;
    int v = ng_chunks_scan(&c, (const char *)buf + 2, n - 2, &used);
    if (v != want_verdict)
      fail_msg("%s: verdict %d", e->d_name, v);
    ng_replies r;
    ng_replies_init(&r);
    for (int i = 0; i < 8; i++)
      assert_true(ng_replies_expect(&r, (buf[1] >> i) & 1));
    ng_replies_scan(&r, (const char *)buf + 2, n - 2);
    ng_replies_close(&r);
    if (r.done != want_answers)
      fail_msg("%s: %lu answers", e->d_name, r.done);
    for (int split = 0; split < 256; split++) {
      buf[0] = (uint8_t)split;
      LLVMFuzzerTestOneInput(buf, n);
    }
    seen++;
  }
  closedir(dir);
  assert_true(seen >= 8);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_chunks_body_with_extensions_and_trailers_ends_before_next_request),
      cmocka_unit_test(test_chunks_byte_by_byte_holds_each_partial_element_from_its_start),
      cmocka_unit_test(test_chunks_two_pieces_at_every_offset_end_at_the_same_byte),
      cmocka_unit_test(test_chunks_line_endings_must_be_crlf),
      cmocka_unit_test(test_chunks_size_is_one_to_fifteen_hex_digits),
      cmocka_unit_test(test_chunks_extensions_are_visible_ascii_space_and_tab),
      cmocka_unit_test(test_chunks_data_must_be_followed_by_crlf),
      cmocka_unit_test(test_chunks_trailer_lines_are_token_colon_value),
      cmocka_unit_test(test_chunks_size_line_of_4096_bytes_taken_4097_refused),
      cmocka_unit_test(test_chunks_trailer_section_of_16384_bytes_taken_16385_refused),
      cmocka_unit_test(test_chunks_five_mib_chunk_is_taken_in_a_few_calls),
      cmocka_unit_test(test_replies_content_length_answer_ends_on_its_last_byte),
      cmocka_unit_test(test_replies_chunked_answer_ends_after_its_trailers),
      cmocka_unit_test(test_replies_last_transfer_coding_decides_chunked),
      cmocka_unit_test(test_replies_continue_is_interim_and_the_final_answer_counts),
      cmocka_unit_test(test_replies_head_answer_has_no_body),
      cmocka_unit_test(test_replies_204_and_304_have_no_body),
      cmocka_unit_test(test_replies_close_delimited_answer_counts_only_on_close),
      cmocka_unit_test(test_replies_answer_cut_short_by_close_is_not_counted),
      cmocka_unit_test(test_replies_three_pipelined_answers_split_at_every_offset),
      cmocka_unit_test(test_replies_busy_from_status_line_to_answer_end),
      cmocka_unit_test(test_replies_accept_bare_lf_line_endings),
      cmocka_unit_test(test_replies_long_lines_are_cut_and_break_only_framing_fields),
      cmocka_unit_test(test_replies_broken_on_garbage_and_nothing_more_counted),
      cmocka_unit_test(test_replies_expect_refuses_the_65th_request),
      cmocka_unit_test(test_flow_seed_corpus_verdicts_and_every_split),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
