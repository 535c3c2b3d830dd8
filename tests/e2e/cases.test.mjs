// cases.test.mjs: every refused request of the data-driven API cases (tests/api/cases/, at least
// 30 of them) sent over the wire to a real daemon: each is answered with its 4xx status as
// application/problem+json naming the case's pointer, and the daemon stays healthy throughout.
// Cases with a base are sent whole (loadCases applies their merge patch, checked here against
// RFC 7396 Appendix A).
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { after, before, test } from 'node:test';

import {
  REPO_ROOT as root, ROUTE_OF as routeOf, get, loadCases, mergePatch, post, startDaemon,
} from './harness.mjs';

const refused = loadCases().filter((c) => c.status >= 400 && c.status < 500 && c.endpoint in routeOf);

let d;
before(async () => {
  d = await startDaemon(['--workers', '2']);
});
after(async () => {
  assert.equal(await d.stop(), 0);
});

test('the battery holds at least 30 refused requests', () => {
  assert.ok(refused.length >= 30, `only ${refused.length} refused cases`);
});

test('each refused request is a 4xx problem+json with its pointer; the daemon stays healthy', async () => {
  for (const c of refused) {
    const body = c.request_text !== undefined ? c.request_text : c.request;
    const r = await post(d.base, routeOf[c.endpoint], body);
    assert.equal(r.status, c.status, `${c.name}: ${r.text}`);
    assert.match(r.headers.get('content-type'), /^application\/problem\+json/, c.name);
    assert.equal(r.body.status, c.status, c.name);
    assert.equal(typeof r.body.title, 'string', c.name);
    if (c.pointer !== undefined) {
      const pointers = (r.body.errors || []).map((e) => e.pointer);
      assert.ok(pointers.includes(c.pointer), `${c.name}: ${c.pointer} not in ${pointers}`);
    }
    const h = await get(d.base, '/healthz');
    assert.equal(h.status, 200, `${c.name}: daemon unhealthy after it`);
  }
  const ok = await post(d.base, '/v1/matrix-games/solve', { payoffs: [[2, 0], [0, 1]] });
  assert.equal(ok.status, 200);
  assert.ok(Math.abs(ok.body.value - 2 / 3) < 1e-12);
});

test('mergePatch reproduces the examples of RFC 7396 Appendix A and keeps member order', () => {
  const file = JSON.parse(readFileSync(path.join(root, 'tests', 'api', 'rfc7396-examples.json'), 'utf8'));
  assert.equal(file.examples.length, 15);
  for (const [i, ex] of file.examples.entries()) {
    const original = structuredClone(ex.original), patch = structuredClone(ex.patch);
    assert.deepEqual(mergePatch(ex.original, ex.patch), ex.result, `example ${i + 1}`);
    assert.deepEqual(ex.original, original, `example ${i + 1} changed its original`);
    assert.deepEqual(ex.patch, patch, `example ${i + 1} changed its patch`);
  }
  // As in tests/api/test_merge_patch.c: replaced members keep their place, new ones come last.
  const merged = mergePatch({ x: 1, y: { p: 1, q: 2 } }, { z: 4, y: { p: null, r: 3 }, x: 3 });
  assert.equal(JSON.stringify(merged), '{"x":3,"y":{"q":2,"r":3},"z":4}');
  assert.deepEqual(Object.keys(mergePatch({}, JSON.parse('{"__proto__": {"a": 1}}'))), ['__proto__']);
});
