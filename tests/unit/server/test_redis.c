/* test_redis.c: the pure pieces of server/redis.c: redis:// URLs and the decoding of replies,
 * those of a subscribed connection included. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "redis.h"

static void test_redis_url_reads_host_port_and_db(void **state) {
  (void)state;
  ng_redis_url u;
  char err[200];
  assert_true(ng_redis_url_parse("redis://10.1.2.3:6380/4", &u, err, sizeof err));
  assert_string_equal(u.host, "10.1.2.3");
  assert_int_equal(u.port, 6380);
  assert_int_equal(u.db, 4);
  assert_string_equal(u.password, "");
  /* The defaults: port 6379, database 0; a trailing slash changes nothing. */
  assert_true(ng_redis_url_parse("redis://redis", &u, err, sizeof err));
  assert_string_equal(u.host, "redis");
  assert_int_equal(u.port, 6379);
  assert_int_equal(u.db, 0);
  assert_true(ng_redis_url_parse("redis://redis.jobs.svc:7000/", &u, err, sizeof err));
  assert_string_equal(u.host, "redis.jobs.svc");
  assert_int_equal(u.port, 7000);
  assert_int_equal(u.db, 0);
  assert_true(ng_redis_url_parse("redis://h/15/", &u, err, sizeof err));
  assert_int_equal(u.db, 15);
}

static void test_redis_url_reads_ipv6_and_credentials(void **state) {
  (void)state;
  ng_redis_url u;
  char err[200];
  assert_true(ng_redis_url_parse("redis://[::1]:6390/2", &u, err, sizeof err));
  assert_string_equal(u.host, "::1");
  assert_int_equal(u.port, 6390);
  assert_int_equal(u.db, 2);
  assert_true(ng_redis_url_parse("redis://:s3cret@cache:6379/1", &u, err, sizeof err));
  assert_string_equal(u.user, "");
  assert_string_equal(u.password, "s3cret");
  assert_string_equal(u.host, "cache");
  assert_true(ng_redis_url_parse("redis://jobs:pw@cache", &u, err, sizeof err));
  assert_string_equal(u.user, "jobs");
  assert_string_equal(u.password, "pw");
  assert_string_equal(u.host, "cache");
}

static void test_redis_url_refuses_what_it_cannot_connect_to(void **state) {
  (void)state;
  static const char *const bad[] = {
      NULL,
      "",
      "redis:/host",
      "rediss://host", /* TLS: hiredis 0.14 has none */
      "http://host:6379",
      "redis://",       /* no host */
      "redis://:6379",  /* no host */
      "redis://host:0", /* port out of range */
      "redis://host:65536",
      "redis://host:12ab",
      "redis://host:",
      "redis://host/db", /* the database is a number */
      "redis://host/-1",
      "redis://host/1000001",
      "redis://host/1?timeout=1", /* nothing after the database */
      "redis://host/1/2",
      "redis://ho st",
      "redis://host;rm",
      "redis://[::1",
      "redis://[::g]",
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    ng_redis_url u;
    char err[200] = "";
    assert_false(ng_redis_url_parse(bad[i], &u, err, sizeof err));
    assert_true(strlen(err) > 0);
  }
  /* A host longer than the buffer is refused, not cut. */
  char longer[400] = "redis://";
  memset(longer + 8, 'a', 300);
  ng_redis_url u;
  char err[200];
  assert_false(ng_redis_url_parse(longer, &u, err, sizeof err));
}

static redisReply str(const char *s) {
  redisReply r;
  memset(&r, 0, sizeof r);
  r.type = REDIS_REPLY_STRING;
  r.str = (char *)s;
  r.len = strlen(s);
  return r;
}

static void test_reply_elements_texts_and_numbers_decode_strictly(void **state) {
  (void)state;
  redisReply a = str("0.25"), b = str("12abc"), c = str("");
  redisReply nil;
  memset(&nil, 0, sizeof nil);
  nil.type = REDIS_REPLY_NIL;
  redisReply *items[] = {&a, &b, &c, &nil};
  redisReply arr;
  memset(&arr, 0, sizeof arr);
  arr.type = REDIS_REPLY_ARRAY;
  arr.elements = 4;
  arr.element = items;
  assert_ptr_equal(ng_redis_element(&arr, 0), &a);
  assert_ptr_equal(ng_redis_element(&arr, 3), &nil);
  assert_null(ng_redis_element(&arr, 4));
  assert_null(ng_redis_element(&a, 0)); /* not an array */
  assert_null(ng_redis_element(NULL, 0));
  assert_string_equal(ng_redis_text(&a), "0.25");
  assert_null(ng_redis_text(&nil));
  assert_null(ng_redis_text(&arr));
  assert_true(ng_redis_number(&a, -1.0) == 0.25);
  assert_true(ng_redis_number(&b, -1.0) == -1.0); /* not a number in full */
  assert_true(ng_redis_number(&c, -1.0) == -1.0);
  assert_true(ng_redis_number(&nil, 7.0) == 7.0);
  redisReply inf = str("inf");
  assert_true(ng_redis_number(&inf, 3.0) == 3.0);
}

static void test_error_replies_match_by_their_code(void **state) {
  (void)state;
  redisReply e;
  memset(&e, 0, sizeof e);
  e.type = REDIS_REPLY_ERROR;
  e.str = (char *)"NOGROUP No such key 'nashgrid:queue' or consumer group 'nashgrid'";
  assert_true(ng_redis_error_is(&e, "NOGROUP"));
  assert_false(ng_redis_error_is(&e, "NOGRO"));
  assert_false(ng_redis_error_is(&e, "BUSYGROUP"));
  redisReply s = str("NOGROUP");
  assert_false(ng_redis_error_is(&s, "NOGROUP")); /* a string, not an error */
  assert_false(ng_redis_error_is(NULL, "NOGROUP"));
}

static redisReply integer(long long v) {
  redisReply r;
  memset(&r, 0, sizeof r);
  r.type = REDIS_REPLY_INTEGER;
  r.integer = v;
  return r;
}

static redisReply array(redisReply **items, size_t n) {
  redisReply r;
  memset(&r, 0, sizeof r);
  r.type = REDIS_REPLY_ARRAY;
  r.element = items;
  r.elements = n;
  return r;
}

static void test_push_decode_reads_a_message_its_channel_and_data(void **state) {
  (void)state;
  /* What redis-cli shows for PUBLISH nashgrid:events:0 <id> on a SUBSCRIBEd connection. */
  static const char id[] = "0123456789abcdef0123456789abcdef";
  redisReply kind = str("message"), channel = str("nashgrid:events:0"), data = str(id);
  redisReply *items[] = {&kind, &channel, &data};
  redisReply m = array(items, 3);
  const char *ch = NULL, *d = NULL;
  size_t n = 0;
  assert_int_equal(ng_redis_push_decode(&m, &ch, &d, &n), NG_REDIS_PUSH_MESSAGE);
  assert_string_equal(ch, "nashgrid:events:0");
  assert_ptr_equal(d, data.str);
  assert_int_equal(n, 32);
  /* Data holding a NUL keeps its length. */
  redisReply nul = str("ab");
  nul.len = 3;
  nul.str = (char *)"a\0b";
  items[2] = &nul;
  assert_int_equal(ng_redis_push_decode(&m, NULL, &d, &n), NG_REDIS_PUSH_MESSAGE);
  assert_int_equal(n, 3);
  assert_int_equal(ng_redis_push_decode(&m, NULL, NULL, NULL), NG_REDIS_PUSH_MESSAGE);
}

static void test_push_decode_tells_confirmations_and_pongs_from_messages(void **state) {
  (void)state;
  redisReply sub = str("subscribe"), channel = str("nashgrid:events:3"), one = integer(1);
  redisReply *s_items[] = {&sub, &channel, &one};
  redisReply s = array(s_items, 3);
  const char *ch = NULL, *d = "untouched";
  assert_int_equal(ng_redis_push_decode(&s, &ch, &d, NULL), NG_REDIS_PUSH_SUBSCRIBE);
  assert_string_equal(ch, "nashgrid:events:3");
  assert_string_equal(d, "untouched");
  /* PING on a subscribed connection (RESP2) answers ["pong", ""]. */
  redisReply pong = str("pong"), empty = str("");
  redisReply *p_items[] = {&pong, &empty};
  redisReply p = array(p_items, 2);
  assert_int_equal(ng_redis_push_decode(&p, NULL, NULL, NULL), NG_REDIS_PUSH_PONG);
}

static void test_push_decode_refuses_malformed_pushes(void **state) {
  (void)state;
  redisReply message = str("message"), channel = str("c"), data = str("d"), extra = str("e");
  redisReply one = integer(1), nil;
  memset(&nil, 0, sizeof nil);
  nil.type = REDIS_REPLY_NIL;
  redisReply error;
  memset(&error, 0, sizeof error);
  error.type = REDIS_REPLY_ERROR;
  error.str = (char *)"NOPERM this user has no permissions to access the channel";
  redisReply *too_short[] = {&message, &channel};
  redisReply *too_long[] = {&message, &channel, &data, &extra};
  redisReply *int_data[] = {&message, &channel, &one};
  redisReply *nil_channel[] = {&message, &nil, &data};
  redisReply *int_kind[] = {&one, &channel, &data};
  redisReply pm = str("pmessage");
  redisReply *pattern[] = {&pm, &channel, &channel, &data}; /* PSUBSCRIBE's, not read here */
  redisReply sub = str("subscribe");
  redisReply *sub_string_count[] = {&sub, &channel, &data};
  redisReply upper = str("MESSAGE");
  redisReply *upper_kind[] = {&upper, &channel, &data};
  redisReply cases[] = {
      array(too_short, 2),   array(too_long, 4),         array(int_data, 3),
      array(nil_channel, 3), array(int_kind, 3),         array(pattern, 4),
      array(NULL, 0),        array(sub_string_count, 3), array(upper_kind, 3),
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    const char *ch = "untouched";
    assert_int_equal(ng_redis_push_decode(&cases[i], &ch, NULL, NULL), NG_REDIS_PUSH_OTHER);
    assert_string_equal(ch, "untouched");
  }
  assert_int_equal(ng_redis_push_decode(&error, NULL, NULL, NULL), NG_REDIS_PUSH_OTHER);
  assert_int_equal(ng_redis_push_decode(&message, NULL, NULL, NULL), NG_REDIS_PUSH_OTHER);
  assert_int_equal(ng_redis_push_decode(NULL, NULL, NULL, NULL), NG_REDIS_PUSH_OTHER);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_redis_url_reads_host_port_and_db),
      cmocka_unit_test(test_redis_url_reads_ipv6_and_credentials),
      cmocka_unit_test(test_redis_url_refuses_what_it_cannot_connect_to),
      cmocka_unit_test(test_reply_elements_texts_and_numbers_decode_strictly),
      cmocka_unit_test(test_error_replies_match_by_their_code),
      cmocka_unit_test(test_push_decode_reads_a_message_its_channel_and_data),
      cmocka_unit_test(test_push_decode_tells_confirmations_and_pongs_from_messages),
      cmocka_unit_test(test_push_decode_refuses_malformed_pushes),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
