// solve.test.mjs: solves through the worker pool, using matrix games with known values: answers,
// the CLI printing the daemon's answer and its exit codes, health while a long solve runs,
// overload (503) and SIGTERM with a solve in flight.
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { test } from 'node:test';

import {
  BIG_BODIES, MATRIX, NASHGRID, UNSTABLE, get, parseMetrics, post, randomMatrix, startDaemon,
} from './harness.mjs';

// Large enough that one solve takes a good fraction of a second on this machine.
const LONG = { payoffs: randomMatrix(380, 380, 7) };

// The probabilities of a strategy, whether encoded as numbers or as {probability} objects.
function probs(strategy) {
  return strategy.map((s) => (typeof s === 'number' ? s : s.probability));
}

function withoutElapsed(body) {
  const copy = structuredClone(body);
  if (copy && copy.solver) delete copy.solver.elapsed_ms;
  return copy;
}

test('matrix game [[2,0],[0,1]] has value 2/3 and strategies (1/3, 2/3)', async () => {
  const d = await startDaemon();
  try {
    const r = await post(d.base, MATRIX, { payoffs: [[2, 0], [0, 1]] });
    assert.equal(r.status, 200, r.text);
    assert.match(r.headers.get('content-type'), /^application\/json/);
    assert.ok(Math.abs(r.body.value - 2 / 3) < 1e-9, `value ${r.body.value}`);
    const row = probs(r.body.row_strategy);
    const col = probs(r.body.column_strategy);
    assert.ok(Math.abs(row[0] - 1 / 3) < 1e-9 && Math.abs(row[1] - 2 / 3) < 1e-9, `row ${row}`);
    assert.ok(Math.abs(col[0] - 1 / 3) < 1e-9 && Math.abs(col[1] - 2 / 3) < 1e-9, `col ${col}`);
    const c = r.body.certificate;
    assert.ok(Math.abs(c.lower - 2 / 3) < 1e-9 && Math.abs(c.upper - 2 / 3) < 1e-9);
    assert.ok(c.gap <= 1e-9);

    const rps = await post(d.base, MATRIX, { payoffs: [[0, -1, 1], [1, 0, -1], [-1, 1, 0]] });
    assert.equal(rps.status, 200);
    assert.ok(Math.abs(rps.body.value) < 1e-9);
    for (const p of probs(rps.body.row_strategy)) assert.ok(Math.abs(p - 1 / 3) < 1e-9);

    const m = parseMetrics((await get(d.base, '/metrics')).text);
    assert.equal(m[`nashgrid_http_requests_total{route="${MATRIX}",status="200"}`], 2);
    assert.equal(m[`nashgrid_solve_duration_seconds_count{route="${MATRIX}"}`], 2);
    assert.equal(m[`nashgrid_solve_duration_seconds_bucket{route="${MATRIX}",le="+Inf"}`], 2);
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

test('nashgrid matrix prints exactly the daemon answer, exit 0 / 2', async () => {
  const d = await startDaemon();
  try {
    const body = JSON.stringify({ payoffs: [[3, -1, 0.5], [-2, 4, 1], [0, 0, 2]] });
    const r = await post(d.base, MATRIX, body);
    assert.equal(r.status, 200);
    const cli = spawnSync(NASHGRID, ['matrix', '-'], { input: body, encoding: 'utf8' });
    assert.equal(cli.status, 0, cli.stderr);
    assert.deepEqual(withoutElapsed(JSON.parse(cli.stdout)), withoutElapsed(r.body));

    const bad = JSON.stringify({ payoffs: 'not a matrix' });
    const rb = await post(d.base, MATRIX, bad);
    assert.ok(rb.status >= 400 && rb.status < 500);
    const cb = spawnSync(NASHGRID, ['matrix', '-'], { input: bad, encoding: 'utf8' });
    assert.equal(cb.status, 2);
    assert.deepEqual(JSON.parse(cb.stdout), rb.body);
    assert.match(cb.stderr, /^nashgrid: 4\d\d: /);
    assert.equal(cb.stderr.trim().split('\n').length, 1);

    const usage = spawnSync(NASHGRID, ['frobnicate'], { encoding: 'utf8' });
    assert.equal(usage.status, 2);
    assert.match(usage.stderr, /usage: nashgrid/);
    const missing = spawnSync(NASHGRID, ['matrix', '/nonexistent/file.json'], { encoding: 'utf8' });
    assert.equal(missing.status, 1);
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

test('the CLI exits 0 on an answer, 2 on a refused request or usage, 1 on an unreadable file', () => {
  const run = (args, input) => spawnSync(NASHGRID, args, { input, encoding: 'utf8' });
  const good = run(['matrix', '-'], '{"payoffs": [[2, 0], [0, 1]]}');
  assert.equal(good.status, 0);
  assert.ok(Math.abs(JSON.parse(good.stdout).value - 2 / 3) < 1e-12);
  const dup = run(['solve', '-'], '{"network": {"example": "city"}, "game": {"K": 1, "K": 2}}');
  assert.equal(dup.status, 2);
  assert.equal(JSON.parse(dup.stdout).errors[0].pointer, '/game/K');
  assert.match(dup.stderr, /^nashgrid: 400: \/game\/K: /);
  const overflow = run(['solve', '-'], JSON.stringify({ network: { descriptor: UNSTABLE }, game: { window_s: 710, connections: 2 } }));
  assert.equal(overflow.status, 2);
  assert.equal(run(['solve', '/nonexistent/request.json']).status, 1);
  assert.equal(run(['frobnicate', '-']).status, 2);
  assert.equal(run([]).status, 2);
});

test('health and metrics answer while a long solve runs', async () => {
  const d = await startDaemon(['--workers', '1', ...BIG_BODIES]);
  try {
    let solved = false;
    const long = post(d.base, MATRIX, LONG).then((r) => {
      solved = true;
      return r;
    });
    // Wait until the solve is on the worker.
    for (let i = 0; i < 200; i++) {
      const m = parseMetrics((await get(d.base, '/metrics')).text);
      if (m.nashgrid_solves_in_flight === 1) break;
      await new Promise((r) => setTimeout(r, 5));
    }
    const t0 = performance.now();
    const h = await get(d.base, '/healthz');
    const healthMs = performance.now() - t0;
    assert.equal(h.status, 200);
    assert.equal(solved, false, 'the solve is still running when /healthz answers');
    assert.ok(healthMs < 250, `/healthz took ${healthMs} ms during a solve`);
    const m = parseMetrics((await get(d.base, '/metrics')).text);
    assert.equal(m.nashgrid_solves_in_flight, 1);
    const r = await long;
    assert.equal(r.status, 200, r.text);
    assert.ok(r.body.certificate.gap <= 1e-6);
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

test('more solves than workers plus queue answer 503 with Retry-After', async () => {
  const d = await startDaemon(['--workers', '1', '--queue', '1', ...BIG_BODIES]);
  try {
    const answers = await Promise.all(
      [1, 2, 3, 4, 5].map((s) => post(d.base, MATRIX, { payoffs: randomMatrix(250, 250, s) })),
    );
    const statuses = answers.map((a) => a.status).sort();
    const busy = answers.filter((a) => a.status === 503);
    assert.equal(answers.filter((a) => a.status === 200).length, 2, `statuses ${statuses}`);
    assert.equal(busy.length, 3, `statuses ${statuses}`);
    for (const b of busy) {
      assert.equal(b.headers.get('retry-after'), '1');
      assert.match(b.headers.get('content-type'), /^application\/problem\+json/);
      assert.equal(b.body.status, 503);
    }
    // Capacity is back once the accepted solves are done.
    const again = await post(d.base, MATRIX, { payoffs: [[2, 0], [0, 1]] });
    assert.equal(again.status, 200);
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

test('SIGTERM during a solve lets it finish, then the daemon exits 0', async () => {
  const d = await startDaemon(['--workers', '1', ...BIG_BODIES]);
  const long = post(d.base, MATRIX, LONG);
  for (let i = 0; i < 200; i++) {
    const m = parseMetrics((await get(d.base, '/metrics')).text);
    if (m.nashgrid_solves_in_flight === 1) break;
    await new Promise((r) => setTimeout(r, 5));
  }
  const exit = d.stop();
  const r = await long;
  assert.equal(r.status, 200, r.text);
  assert.ok(Number.isFinite(r.body.value));
  assert.equal(await exit, 0);
  assert.ok(d.logs.some((l) => l.event === 'shutdown'));
  assert.ok(d.logs.some((l) => l.event === 'stopped' && l.drained === true));
  // Nothing listens any more.
  await assert.rejects(fetch(`${d.base}/healthz`));
});
