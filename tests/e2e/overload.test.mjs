// overload.test.mjs: nashgridd at and past its capacity: more concurrent solves than workers
// (503 with Retry-After, every request answered), SIGTERM with solves running and queued (all
// finish, /readyz answering draining meanwhile), and a matrix LP that runs out of time falling
// back to fictitious play, reported.
import assert from 'node:assert/strict';
import net from 'node:net';
import { test } from 'node:test';

import {
  BIG_BODIES, CITY, MATRIX, derefSchema, get, post, randomMatrix, startDaemon, waitMetrics,
} from './harness.mjs';

test('more concurrent solves than workers: 503 with Retry-After, every request answered', async () => {
  const workers = 1;
  const queue = 2;
  const n = 8;
  const d = await startDaemon(['--workers', String(workers), '--queue', String(queue),
    ...BIG_BODIES]);
  try {
    const bodies = Array.from({ length: n }, (_, i) => ({ payoffs: randomMatrix(250, 250, i + 1) }));
    const settled = await Promise.allSettled(bodies.map((b) => post(d.base, MATRIX, b)));
    const lost = settled.filter((s) => s.status === 'rejected');
    assert.equal(lost.length, 0, `requests without an answer: ${lost.map((s) => s.reason)}`);
    const answers = settled.map((s) => s.value);
    const ok = answers.filter((a) => a.status === 200);
    const busy = answers.filter((a) => a.status === 503);
    assert.equal(ok.length + busy.length, n, `statuses ${answers.map((a) => a.status)}`);
    assert.ok(ok.length >= workers + queue, `${ok.length} solved`);
    assert.ok(busy.length >= 1, 'some were refused');
    for (const a of ok) assert.ok(a.body.certificate.gap <= 1e-9);
    for (const b of busy) {
      assert.equal(b.headers.get('retry-after'), '1');
      assert.equal(b.body.type, 'tag:nashgrid,2026:problem/overloaded');
    }
    const m = await waitMetrics(d, (x) => x.nashgrid_solves_in_flight === 0, 'in-flight 0');
    assert.equal(m[`nashgrid_http_requests_total{route="${MATRIX}",status="200"}`], ok.length);
    assert.equal(m[`nashgrid_http_requests_total{route="${MATRIX}",status="503"}`], busy.length);
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

test('SIGTERM with solves running and queued: all of them finish, then exit 0', async () => {
  const d = await startDaemon(['--workers', '2', '--queue', '4', ...BIG_BODIES]);
  const bodies = [11, 12, 13, 14].map((s) => ({ payoffs: randomMatrix(250, 250, s) }));
  const pending = bodies.map((b) => post(d.base, MATRIX, b));
  await waitMetrics(d, (m) => m.nashgrid_solves_in_flight === 4, 'four solves in flight');
  const exit = d.stop();
  const answers = await Promise.all(pending);
  for (const a of answers) {
    assert.equal(a.status, 200, a.text.slice(0, 200));
    assert.ok(a.body.certificate.gap <= 1e-9);
    assert.equal(a.headers.get('connection'), 'close');
  }
  assert.equal(await exit, 0);
  assert.ok(d.logs.some((l) => l.event === 'stopped' && l.drained === true));
});

// Sends raw HTTP/1.1 requests on one kept-alive socket; resolves to the raw answers, split.
function rawExchange(port, requests, gapMs) {
  return new Promise((resolve, reject) => {
    const sock = net.connect(port, '127.0.0.1');
    let data = '';
    const sent = [];
    sock.on('data', (b) => {
      data += b.toString('latin1');
    });
    // A socket left open past the test would hold the run open: destroyed after 8 s at most.
    const timer = setTimeout(() => sock.destroy(), 8000);
    sock.on('error', (e) => {
      clearTimeout(timer);
      reject(e);
    });
    sock.on('close', () => {
      clearTimeout(timer);
      resolve({ data, sent });
    });
    sock.on('connect', async () => {
      for (const r of requests) {
        if (typeof r === 'function') await r();
        else {
          sock.write(r);
          sent.push(r);
        }
        await new Promise((res) => setTimeout(res, gapMs));
      }
    });
  });
}

test('/readyz answers 503 {status: draining} on a kept-alive connection during shutdown', async () => {
  const e = await startDaemon(['--workers', '1']);
  const doc = (await get(e.base, '/openapi.json')).body;
  const long = {
    network: { example: 'city' },
    solver: { method: 'fictitious-play', tolerance: 1e-15, max_iterations: 1000000000, time_limit_s: 1 },
    report: { baselines: false },
  };
  const solving = post(e.base, '/v1/solve', long);
  await new Promise((r) => setTimeout(r, 200));
  const { data } = await rawExchange(
    e.port,
    [
      'GET /readyz HTTP/1.1\r\nHost: x\r\n\r\n',
      () => e.child.kill('SIGTERM'),
      'GET /readyz HTTP/1.1\r\nHost: x\r\n\r\n',
    ],
    300,
  );
  const bodies = data.split(/HTTP\/1\.1 /).slice(1);
  assert.equal(bodies.length, 2, data);
  assert.match(bodies[0], /^200 /);
  assert.match(bodies[1], /^503 /);
  assert.match(bodies[1], /Retry-After: 1/i);
  const body = JSON.parse(bodies[1].slice(bodies[1].indexOf('{')));
  assert.deepEqual(body, { status: 'draining' });
  const health = derefSchema(doc, doc.components.schemas.Health);
  assert.ok(health.properties.status.enum.includes(body.status), 'the 503 body is a Health');
  assert.equal((await solving).status, 200, 'the solve in flight finishes');
  assert.equal(await e.stop(), 0);
});

test('a matrix LP that runs out of time falls back to fictitious play, and says so', async () => {
  const d = await startDaemon();
  try {
    const game = { ...CITY.game, max_attacked_states: 3 };
    const exact = await post(d.base, '/v1/solve', { network: CITY.network, game,
      solver: { method: 'matrix-lp' } });
    assert.equal(exact.status, 200, exact.text);
    assert.equal(exact.body.solver.fallback, false);
    const v = exact.body.value;
    // The LP gets three quarters of the time limit left after the payoff matrix is built, and
    // fictitious play the rest. Bisect the limit between a 504 (even building is too slow) and the
    // exact LP until the LP is the step that runs out; every answer on the way is one of the three.
    const probe = async (limit) => {
      const r = await post(d.base, '/v1/solve', { network: CITY.network, game,
        solver: { method: 'matrix-lp', time_limit_s: limit } });
      if (r.status === 504) {
        assert.equal(r.body.type, 'tag:nashgrid,2026:problem/deadline-exceeded');
        return 'timeout';
      }
      assert.equal(r.status, 200, r.text.slice(0, 300));
      if (r.body.solver.fallback) return r.body;
      assert.equal(r.body.solver.method, 'matrix-lp');
      return 'exact';
    };
    let fallback = null;
    let lo = 1e-4;
    let hi = 1;
    for (let i = 0; i < 40 && !fallback; i++) {
      const limit = Math.sqrt(lo * hi);
      const got = await probe(limit);
      if (got === 'timeout') lo = limit;
      else if (got === 'exact') hi = limit;
      else fallback = got;
      if (hi / lo < 1.02) {
        // Timing noise closed the bracket without a hit: open it again around the transition.
        lo /= 1.3;
        hi *= 1.3;
      }
    }
    assert.ok(fallback, 'no time limit made the LP fall back');
    assert.equal(fallback.solver.method, 'fictitious-play');
    assert.match(fallback.solver.fallback_reason, /^matrix-lp failed \(deadline exceeded\)/);
    const c = fallback.certificate;
    const slack = 1e-12 * Math.abs(v);
    assert.ok(c.lower <= v + slack && v - slack <= c.upper, `${c.lower} <= ${v} <= ${c.upper}`);
    assert.equal(c.exact, c.gap <= 1e-9);
  } finally {
    assert.equal(await d.stop(), 0);
  }
});
