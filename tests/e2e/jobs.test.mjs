// jobs.test.mjs: /v1/jobs against a real daemon: progress that rises to 1 and a result equal to
// the synchronous answer, Server-Sent Events, cancellation that frees the worker, validation up
// front with the synchronous pointers, retention and the store's bounds, metrics and logs.
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import { test } from 'node:test';

import {
  CITY, REPO_ROOT, get, metrics, post, pollJob, readEvents, request, sleep, startDaemon,
} from './harness.mjs';

// The city with joint impact: K = 3 takes about 1.5 s here, K = 4 about 8 s.
function joint(K) {
  return { network: CITY.network, game: { ...CITY.game, max_attacked_states: K, impact: 'joint' },
    solver: { time_limit_s: 60 } };
}

function withoutElapsed(body) {
  const copy = structuredClone(body);
  if (copy && copy.solver) delete copy.solver.elapsed_ms;
  return copy;
}

test('a joint job rises monotonically to 1, streams its progress and equals the synchronous answer', async () => {
  const d = await startDaemon(['--workers', '1']);
  try {
    const sync = await post(d.base, '/v1/solve', joint(3));
    assert.equal(sync.status, 200, sync.text);
    const r = await post(d.base, '/v1/jobs', { kind: 'solve', request: joint(3) });
    assert.equal(r.status, 202, r.text);
    assert.match(r.body.id, /^[0-9a-f]{32}$/);
    assert.equal(r.headers.get('location'), `/v1/jobs/${r.body.id}`);
    assert.equal(r.body.href, r.headers.get('location'));
    assert.ok(['queued', 'running'].includes(r.body.status), r.body.status);
    const stream = readEvents(d.base, `${r.body.href}/events`);
    const [done, seen] = await pollJob(d.base, r.body.href, (j) => j.status !== 'queued' &&
      j.status !== 'running');
    assert.equal(done.status, 'succeeded', JSON.stringify(done.problem));
    const fractions = seen.map((j) => j.progress.fraction);
    for (let i = 1; i < fractions.length; i++)
      assert.ok(fractions[i] >= fractions[i - 1], `fraction fell: ${fractions}`);
    assert.equal(done.progress.fraction, 1);
    assert.equal(done.progress.eta_s, 0);
    // Several distinct values in between: progress is reported while the payoffs are built.
    const between = new Set(fractions.filter((f) => f > 0 && f < 1));
    assert.ok(between.size >= 3, `fractions seen ${[...between]}`);
    const phases = new Set(seen.map((j) => j.progress.phase));
    assert.ok(phases.has('payoffs'), [...phases].join());
    assert.deepEqual(withoutElapsed(done.result), withoutElapsed(sync.body));
    assert.ok(Date.parse(done.created_at) <= Date.parse(done.started_at));
    assert.ok(Date.parse(done.started_at) <= Date.parse(done.finished_at));

    const ev = await stream;
    assert.equal(ev.status, 200);
    assert.match(ev.headers['content-type'], /^text\/event-stream/);
    assert.equal(ev.headers['access-control-allow-origin'], '*');
    const names = ev.events.map((e) => e.event);
    assert.ok(names.length >= 3, names.join());
    assert.equal(names.at(-1), 'result');
    assert.ok(names.slice(0, -1).every((n) => n === 'progress'), names.join());
    const evf = ev.events.slice(0, -1).map((e) => e.data.progress.fraction);
    for (let i = 1; i < evf.length; i++) assert.ok(evf[i] >= evf[i - 1], `events fell: ${evf}`);
    const ids = ev.events.map((e) => Number(e.id));
    for (let i = 1; i < ids.length; i++) assert.ok(ids[i] > ids[i - 1], `ids ${ids}`);
    const last = ev.events.at(-1).data;
    assert.equal(last.status, 'succeeded');
    assert.deepEqual(withoutElapsed(last.result), withoutElapsed(sync.body));

    // A finished job's stream is its result at once.
    const again = await readEvents(d.base, `${r.body.href}/events`);
    assert.deepEqual(again.events.map((e) => e.event), ['result']);

    const m = await metrics(d);
    assert.equal(m['nashgrid_jobs_total{status="succeeded"}'], 1);
    assert.equal(m['nashgrid_jobs{status="succeeded"}'], 1);
    assert.equal(m['nashgrid_job_duration_seconds_count{status="succeeded"}'], 1);
    assert.ok(m['nashgrid_job_duration_seconds_sum{status="succeeded"}'] > 0.1);
    const states = d.logs.filter((l) => l.event === 'job' && l.id === r.body.id).map((l) => l.status);
    assert.deepEqual(states, ['queued', 'running', 'succeeded']);
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

test('cancelling a running joint job frees its worker within a second', async () => {
  const d = await startDaemon(['--workers', '1']);
  try {
    const r = await post(d.base, '/v1/jobs', { kind: 'solve', request: joint(4) });
    assert.equal(r.status, 202, r.text);
    await pollJob(d.base, r.body.href, (j) => j.status === 'running' && j.progress.phase === 'payoffs');
    const t0 = Date.now();
    const del = await request(d.base, 'DELETE', r.body.href);
    assert.equal(del.status, 200, del.text);
    assert.equal(del.body.status, 'cancelled');
    // The only worker runs the next solve: it answers once the cancelled work has stopped.
    const next = await post(d.base, '/v1/solve', CITY);
    assert.equal(next.status, 200, next.text);
    const freed = Date.now() - t0;
    assert.ok(freed < 1000, `worker freed after ${freed} ms`);
    const job = (await get(d.base, r.body.href)).body;
    assert.equal(job.status, 'cancelled');
    assert.equal(job.problem.status, 409);
    assert.ok(job.progress.fraction < 1);
    const again = await request(d.base, 'DELETE', r.body.href);
    assert.equal(again.status, 409);
    const m = await metrics(d);
    assert.equal(m['nashgrid_jobs_total{status="cancelled"}'], 1);
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

test('a job request is validated up front with the synchronous pointers under /request', async () => {
  const d = await startDaemon();
  try {
    const bad = { network: CITY.network, game: { ...CITY.game, max_attacked_states: -1 } };
    const sync = await post(d.base, '/v1/solve', bad);
    assert.equal(sync.status, 422, sync.text);
    const r = await post(d.base, '/v1/jobs', { kind: 'solve', request: bad });
    assert.equal(r.status, sync.status, r.text);
    assert.deepEqual(r.body.errors.map((e) => e.pointer),
      sync.body.errors.map((e) => `/request${e.pointer}`));
    assert.equal(r.body.errors[0].pointer, '/request/game/max_attacked_states');

    const unknown = await post(d.base, '/v1/jobs', { kind: 'dance', request: {} });
    assert.equal(unknown.status, 422);
    assert.equal(unknown.body.errors[0].pointer, '/kind');
    const missing = await post(d.base, '/v1/jobs', { kind: 'solve' });
    assert.equal(missing.status, 400);
    assert.equal(missing.body.errors[0].pointer, '/request');
    const extra = await post(d.base, '/v1/jobs', { kind: 'solve', request: CITY, x: 1 });
    assert.equal(extra.status, 400);
    assert.equal(extra.body.errors[0].pointer, '/x');
    const badSweep = { base: CITY, vary: { field: 'game.nope', values: [1] } };
    const syncSweep = await post(d.base, '/v1/sweeps', badSweep);
    assert.equal(syncSweep.status, 400, syncSweep.text);
    const sweep = await post(d.base, '/v1/jobs', { kind: 'sweep', request: badSweep });
    assert.equal(sweep.status, syncSweep.status, sweep.text);
    assert.equal(sweep.body.errors[0].pointer, '/request/vary/field');
    const malformed = await post(d.base, '/v1/jobs', '{"kind": ');
    assert.equal(malformed.status, 400);
    // Nothing was stored for any of them.
    assert.equal((await get(d.base, '/v1/jobs')).body.count, 0);

    const missingJob = await get(d.base, `/v1/jobs/${'0'.repeat(32)}`);
    assert.equal(missingJob.status, 404);
    assert.equal((await get(d.base, '/v1/jobs/not-an-id')).status, 404);
    assert.equal((await get(d.base, '/v1/jobs?limit=0')).status, 400);
    assert.equal((await request(d.base, 'PUT', '/v1/jobs')).status, 405);
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

test('sweep, simulate and import jobs give the synchronous answers', async () => {
  const d = await startDaemon();
  try {
    const sweep = { base: CITY, vary: { field: 'game.max_attacked_states', values: [1, 2, 3] } };
    const simulate = (await get(d.base, '/v1/examples/simulate-city')).body;
    const case9 = readFileSync(path.join(REPO_ROOT, 'tests/data/networks/power/case9.m'), 'utf8');
    const imported = { power: { format: 'matpower', text: case9 } };
    for (const [kind, route, req] of [['sweep', '/v1/sweeps', sweep], ['simulate', '/v1/simulate', simulate],
      ['import', '/v1/models/import', imported]]) {
      const sync = await post(d.base, route, req);
      assert.equal(sync.status, 200, sync.text);
      const r = await post(d.base, '/v1/jobs', { kind, request: req });
      assert.equal(r.status, 202, r.text);
      const [done] = await pollJob(d.base, r.body.href, (j) => j.status === 'succeeded' || j.status === 'failed');
      assert.equal(done.status, 'succeeded', JSON.stringify(done.problem));
      assert.equal(done.kind, kind);
      assert.deepEqual(withoutElapsed(done.result), withoutElapsed(sync.body));
      if (kind === 'sweep') assert.deepEqual(done.progress.values, { done: 3, total: 3 });
    }
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

test('finished jobs expire after the retention and the oldest go first past --max-jobs', async () => {
  const d = await startDaemon(['--max-jobs', '2', '--job-retention', '1.5']);
  try {
    const ids = [];
    for (let i = 0; i < 3; i++) {
      const r = await post(d.base, '/v1/jobs', { kind: 'solve', request: CITY });
      assert.equal(r.status, 202, r.text);
      await pollJob(d.base, r.body.href, (j) => j.status === 'succeeded');
      ids.push(r.body.id);
    }
    const list = (await get(d.base, '/v1/jobs')).body;
    assert.equal(list.count, 2);
    assert.deepEqual(list.jobs.map((j) => j.id), [ids[2], ids[1]]);
    assert.equal(list.jobs[0].result, undefined);
    assert.equal((await get(d.base, `/v1/jobs/${ids[0]}`)).status, 404);
    assert.equal((await get(d.base, '/v1/jobs?limit=1')).body.jobs.length, 1);
    await sleep(1700);
    assert.equal((await get(d.base, `/v1/jobs/${ids[2]}`)).status, 404);
    assert.equal((await get(d.base, '/v1/jobs')).body.count, 0);
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

test('a store full of unfinished jobs answers 503 with Retry-After; an answer over the byte bound fails with 507', async () => {
  const d = await startDaemon(['--workers', '1', '--max-jobs', '2']);
  try {
    const a = await post(d.base, '/v1/jobs', { kind: 'solve', request: joint(4) });
    const b = await post(d.base, '/v1/jobs', { kind: 'solve', request: joint(4) });
    assert.equal(a.status, 202);
    assert.equal(b.status, 202);
    const c = await post(d.base, '/v1/jobs', { kind: 'solve', request: CITY });
    assert.equal(c.status, 503, c.text);
    assert.equal(c.headers.get('retry-after'), '1');
    const m = await metrics(d);
    assert.equal(m.nashgrid_jobs_refused_total, 1);
    assert.equal(m['nashgrid_jobs{status="queued"}'] + m['nashgrid_jobs{status="running"}'], 2);
    assert.equal((await request(d.base, 'DELETE', a.body.href)).status, 200);
    assert.equal((await request(d.base, 'DELETE', b.body.href)).status, 200);
    // Cancelled jobs are finished: they make room.
    const e = await post(d.base, '/v1/jobs', { kind: 'solve', request: CITY });
    assert.equal(e.status, 202, e.text);
  } finally {
    assert.equal(await d.stop(), 0);
  }
  const small = await startDaemon(['--job-store-bytes', '1024']);
  try {
    const r = await post(small.base, '/v1/jobs', { kind: 'solve', request: CITY });
    assert.equal(r.status, 202, r.text);
    const [done] = await pollJob(small.base, r.body.href, (j) => j.status === 'failed' || j.status === 'succeeded');
    assert.equal(done.status, 'failed');
    assert.equal(done.problem.status, 507);
    assert.ok((await metrics(small)).nashgrid_job_store_bytes <= 1024);
  } finally {
    assert.equal(await small.stop(), 0);
  }
});

test('--max-job-time bounds a job apart from the synchronous limit', async () => {
  const d = await startDaemon(['--max-job-time', '0.5', '--max-time-limit', '60'], {});
  try {
    const r = await post(d.base, '/v1/jobs', { kind: 'solve', request: joint(4) });
    assert.equal(r.status, 202, r.text);
    const [done] = await pollJob(d.base, r.body.href, (j) => j.status === 'failed' || j.status === 'succeeded');
    assert.equal(done.status, 'failed');
    assert.equal(done.problem.status, 504);
    assert.ok(Date.parse(done.finished_at) - Date.parse(done.started_at) < 2000);
  } finally {
    assert.equal(await d.stop(), 0);
  }
  const env = await startDaemon([], { NASHGRID_MAX_JOB_TIME: '0.5' });
  try {
    const r = await post(env.base, '/v1/jobs', { kind: 'solve', request: joint(4) });
    const [done] = await pollJob(env.base, r.body.href, (j) => j.status === 'failed' || j.status === 'succeeded');
    assert.equal(done.problem.status, 504);
  } finally {
    assert.equal(await env.stop(), 0);
  }
});

test('a sweep past its time limit answers its finished entries, each value with its own status', async () => {
  const d = await startDaemon();
  try {
    const values = [1, 2, 3, 4, 5];
    const req = { base: { ...joint(1), solver: { time_limit_s: 8 } },
      vary: { field: 'game.max_attacked_states', values } };
    const t0 = Date.now();
    const r = await post(d.base, '/v1/sweeps', req);
    const took = Date.now() - t0;
    assert.equal(r.status, 200, r.text);
    assert.ok(took < 11000, `took ${took} ms`);
    assert.equal(r.body.complete, false);
    const status = r.body.results.map((e) => e.status);
    assert.deepEqual(r.body.results.map((e) => e.value_of_field), values);
    // K = 1 and 2 take well under a second; K = 5 cannot finish in what is left of 8 s.
    assert.equal(status[0], 'solved');
    assert.equal(status[1], 'solved');
    assert.equal(status[4], 'timed_out');
    const firstLate = status.indexOf('timed_out');
    assert.ok(status.slice(firstLate).every((s) => s === 'timed_out'), status.join());
    for (let i = 0; i < firstLate; i++) {
      const one = await post(d.base, '/v1/solve', { ...joint(values[i]),
        report: { baselines: ['equal_allocation'] } });
      assert.equal(one.status, 200);
      assert.ok(Math.abs(r.body.results[i].value - one.body.value) <= 1e-9 * one.body.value,
        `K=${values[i]}: ${r.body.results[i].value} vs ${one.body.value}`);
    }
    assert.equal(r.body.problem.status, 504);
    const late = r.body.problem.errors;
    // The time limit is the base's; the message names the value itself.
    assert.equal(late.length, values.length - firstLate);
    for (const e of late) assert.equal(e.pointer, '/base/solver/time_limit_s');
    for (let k = 0; k < late.length; k++)
      assert.match(late[k].message, new RegExp(`^game\\.max_attacked_states = ${values[firstLate + k]}: `));
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

test('a client that disconnects from a synchronous solve frees its worker', async () => {
  const d = await startDaemon(['--workers', '1']);
  try {
    const body = JSON.stringify(joint(4));
    const req = http.request(new URL('/v1/solve', d.base), { method: 'POST',
      headers: { 'Content-Type': 'application/json', 'Content-Length': Buffer.byteLength(body) } });
    req.on('error', () => {});
    req.end(body);
    await sleep(700);
    const t0 = Date.now();
    req.destroy();
    const next = await post(d.base, '/v1/solve', CITY);
    assert.equal(next.status, 200, next.text);
    const freed = Date.now() - t0;
    assert.ok(freed < 1000, `worker freed after ${freed} ms`);
    const gone = d.logs.filter((l) => l.event === 'client_gone');
    assert.equal(gone.length, 1);
    assert.equal(gone[0].route, '/v1/solve');
    assert.ok(gone[0].after_ms < 3000, `${gone[0].after_ms}`);
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

test('SIGTERM cancels the running and queued jobs, ends their streams and exits 0 at once', async () => {
  const d = await startDaemon(['--workers', '1']);
  const a = await post(d.base, '/v1/jobs', { kind: 'solve', request: joint(4) });
  const b = await post(d.base, '/v1/jobs', { kind: 'solve', request: joint(4) });
  assert.equal(a.status, 202);
  assert.equal(b.status, 202);
  await pollJob(d.base, a.body.href, (j) => j.status === 'running');
  const stream = readEvents(d.base, `${b.body.href}/events`);
  await sleep(200);
  const t0 = Date.now();
  assert.equal(await d.stop(), 0);
  assert.ok(Date.now() - t0 < 2000, `stopped after ${Date.now() - t0} ms`);
  const ev = await stream;
  assert.equal(ev.events.at(-1).event, 'result');
  assert.equal(ev.events.at(-1).data.status, 'cancelled');
  const states = d.logs.filter((l) => l.event === 'job').map((l) => `${l.id === a.body.id ? 'a' : 'b'}:${l.status}`);
  assert.ok(states.includes('a:cancelled') && states.includes('b:cancelled'), states.join());
});
