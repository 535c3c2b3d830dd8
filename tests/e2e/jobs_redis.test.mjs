// jobs_redis.test.mjs: /v1/jobs with the shared store (--job-store redis://) against two real
// daemons and a real redis-server started here on a free loopback port (no persistence): a job
// submitted to one is read, listed, streamed and cancelled through the other; a daemon killed
// mid-job loses nothing (the other finishes it after the claim timeout); a Redis restart turns
// the daemons not ready and they recover; the store's bounds hold across replicas; a job's events
// reach a stream on the other daemon within milliseconds (published by Redis, not polled), also
// across a Redis restart. Skipped, with a message, only when redis-server is not installed
// (scripts/test installs it).
import assert from 'node:assert/strict';
import { execFileSync, spawn, spawnSync } from 'node:child_process';
import { once } from 'node:events';
import { mkdtempSync, rmSync } from 'node:fs';
import http from 'node:http';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';
import { test } from 'node:test';

import { CITY, NASHGRIDD, get, metrics, post, pollJob, readEvents, request, sleep, startDaemon, waitMetrics } from './harness.mjs';

const REDIS = (() => {
  const r = spawnSync('redis-server', ['--version'], { encoding: 'utf8' });
  return r.status === 0 ? 'redis-server' : null;
})();
const skip = REDIS ? false : 'redis-server is not installed (apt-get install redis-server; scripts/test does)';

function joint(K) {
  return { network: CITY.network, game: { ...CITY.game, max_attacked_states: K, impact: 'joint' },
    solver: { time_limit_s: 60 } };
}

function withoutElapsed(body) {
  const copy = structuredClone(body);
  if (copy && copy.solver) delete copy.solver.elapsed_ms;
  return copy;
}

// A free loopback port (bound and released).
async function freePort() {
  const s = net.createServer();
  s.listen(0, '127.0.0.1');
  await once(s, 'listening');
  const { port } = s.address();
  s.close();
  await once(s, 'close');
  return port;
}

// Answers PING on port within timeoutMs (true) or not (false).
function ping(port, timeoutMs = 500) {
  return new Promise((resolve) => {
    const sock = net.connect(port, '127.0.0.1');
    let text = '';
    const done = (ok) => {
      sock.destroy();
      resolve(ok);
    };
    sock.setTimeout(timeoutMs, () => done(false));
    sock.on('error', () => done(false));
    sock.on('connect', () => sock.write('PING\r\n'));
    sock.on('data', (d) => {
      text += d;
      if (text.includes('\r\n')) done(text.startsWith('+PONG'));
    });
  });
}

// Starts redis-server on port (no snapshots, no append-only file unless dir is given: then an
// append-only file there, written through at every command, so a SIGKILL loses nothing); resolves
// to {port, stop()}.
async function startRedis(port, dir = null) {
  const persistence = dir ? ['--appendonly', 'yes', '--appendfsync', 'always', '--dir', dir]
    : ['--appendonly', 'no'];
  const child = spawn(REDIS, ['--port', String(port), '--bind', '127.0.0.1', '--save', '',
    ...persistence, '--daemonize', 'no', '--loglevel', 'warning'], { stdio: 'ignore' });
  const exited = once(child, 'exit');
  process.on('exit', () => child.kill('SIGKILL'));
  for (let i = 0; !(await ping(port)); i++) {
    if (i > 100) throw new Error(`redis-server on ${port} did not answer PING`);
    await sleep(50);
  }
  return {
    port,
    url: `redis://127.0.0.1:${port}/0`,
    // SIGSTOP: the server keeps its connections open and answers nothing (a hung Redis).
    pause: () => child.kill('SIGSTOP'),
    resume: () => child.kill('SIGCONT'),
    async stop() {
      child.kill('SIGCONT');
      child.kill('SIGKILL');
      await exited;
    },
  };
}

const finished = (j) => ['succeeded', 'failed', 'cancelled'].includes(j.status);

// Follows the event stream at path, noting when each event arrived (performance.now(), ms):
// {opened, done}: opened resolves when the answer's head came, done to {status, events: [{id,
// event, data, at}]} when the stream ended.
function followEvents(base, p) {
  let opened;
  const head = new Promise((resolve) => (opened = resolve));
  const done = new Promise((resolve, reject) => {
    const req = http.get(new URL(p, base), (res) => {
      opened();
      const events = [];
      let text = '';
      res.setEncoding('utf8');
      res.on('data', (chunk) => {
        const at = performance.now();
        text += chunk;
        for (let i; (i = text.indexOf('\n\n')) >= 0; text = text.slice(i + 2)) {
          const e = { at };
          for (const line of text.slice(0, i).split('\n')) {
            const k = line.indexOf(': ');
            e[line.slice(0, k)] = line.slice(k + 2);
          }
          e.data = JSON.parse(e.data);
          events.push(e);
        }
      });
      res.on('error', reject);
      res.on('end', () => resolve({ status: res.statusCode, events }));
    });
    req.on('error', reject);
  });
  return { opened: head, done };
}

const medianOf = (a) => [...a].sort((x, y) => x - y)[Math.floor(a.length / 2)];

// Starts a on redis and submits a joint(3) solve (3.5 s here, 8 s under ASan) to it; once a runs
// it, starts b: the job is a's, b sees it through Redis only. Resolves to {a, b, job}.
async function jobRunOnA(redis) {
  const a = await startDaemon(['--job-store', redis.url, '--workers', '1']);
  const r = await post(a.base, '/v1/jobs', { kind: 'solve', request: joint(3) });
  assert.equal(r.status, 202, r.text);
  await pollJob(a.base, r.body.href, (j) => j.status === 'running');
  const b = await startDaemon(['--job-store', redis.url, '--workers', '1']);
  return { a, b, job: r.body };
}

// Waits until GET /readyz answers status on d.
async function readyz(d, status, timeoutMs = 10000) {
  const t0 = Date.now();
  for (;;) {
    const r = await get(d.base, '/readyz');
    if (r.status === status) return r;
    if (Date.now() - t0 > timeoutMs) assert.fail(`readyz stayed ${r.status}, wanted ${status}`);
    await sleep(50);
  }
}

// The daemon (of ds) whose log says it started job id (waiting up to 2 s for the line).
async function runnerOf(ds, id) {
  for (let i = 0; i < 80; i++) {
    const d = ds.find((x) => x.logs.some((l) => l.event === 'job' && l.id === id && l.status === 'running'));
    if (d) return d;
    await sleep(25);
  }
  return undefined;
}

test('a job submitted to one daemon is read, listed and streamed from the other, equal to the synchronous answer', { skip }, async () => {
  const redis = await startRedis(await freePort());
  const a = await startDaemon(['--job-store', redis.url, '--workers', '1']);
  const b = await startDaemon([], { NASHGRID_JOB_STORE: redis.url, NASHGRID_WORKERS: '1' });
  try {
    const sync = await post(a.base, '/v1/solve', joint(3));
    assert.equal(sync.status, 200, sync.text);
    const r = await post(a.base, '/v1/jobs', { kind: 'solve', request: joint(3) });
    assert.equal(r.status, 202, r.text);
    assert.match(r.body.id, /^[0-9a-f]{32}$/);
    assert.equal(r.headers.get('location'), `/v1/jobs/${r.body.id}`);
    const stream = readEvents(b.base, `${r.body.href}/events`);
    const [done, seen] = await pollJob(b.base, r.body.href, finished);
    assert.equal(done.status, 'succeeded', JSON.stringify(done.problem));
    assert.deepEqual(withoutElapsed(done.result), withoutElapsed(sync.body));
    const fractions = seen.map((j) => j.progress.fraction);
    for (let i = 1; i < fractions.length; i++)
      assert.ok(fractions[i] >= fractions[i - 1], `fraction fell: ${fractions}`);
    assert.equal(done.progress.fraction, 1);
    assert.ok(seen.some((j) => j.status === 'running' && j.progress.fraction > 0 && j.progress.fraction < 1),
      'progress between 0 and 1 seen from the other daemon');
    // The same job through the submitting daemon.
    assert.deepEqual((await get(a.base, r.body.href)).body, done);

    const ev = await stream;
    assert.equal(ev.status, 200);
    assert.match(ev.headers['content-type'], /^text\/event-stream/);
    const names = ev.events.map((e) => e.event);
    assert.equal(names.at(-1), 'result');
    assert.ok(names.length >= 2 && names.slice(0, -1).every((n) => n === 'progress'), names.join());
    const ids = ev.events.map((e) => Number(e.id));
    for (let i = 1; i < ids.length; i++) assert.ok(ids[i] > ids[i - 1], `ids ${ids}`);
    assert.deepEqual(withoutElapsed(ev.events.at(-1).data.result), withoutElapsed(sync.body));

    const list = (await get(b.base, '/v1/jobs')).body;
    assert.equal(list.count, 1);
    assert.deepEqual(list.jobs.map((j) => j.id), [r.body.id]);
    assert.equal(list.jobs[0].result, undefined);
    assert.equal((await get(b.base, `/v1/jobs/${'0'.repeat(32)}`)).status, 404);

    const runner = await runnerOf([a, b], r.body.id);
    assert.ok(runner, 'one daemon ran the job');
    const m = await metrics(runner);
    assert.equal(m['nashgrid_jobs_total{status="succeeded"}'], 1);
    assert.equal(m.nashgrid_job_store_up, 1);
    assert.equal(m['nashgrid_jobs{status="finished"}'], 1);
    assert.equal(m.nashgrid_job_queue_depth, 0);
    const states = [a, b].flatMap((d) => d.logs).filter((l) => l.event === 'job' && l.id === r.body.id)
      .map((l) => l.status);
    assert.deepEqual(states.sort(), ['queued', 'running', 'succeeded']);
  } finally {
    assert.equal(await a.stop(), 0);
    assert.equal(await b.stop(), 0);
    await redis.stop();
  }
});

test('a job cancelled through the other daemon stops its work within a second', { skip }, async () => {
  const redis = await startRedis(await freePort());
  const a = await startDaemon(['--job-store', redis.url, '--workers', '1']);
  const b = await startDaemon(['--job-store', redis.url, '--workers', '1']);
  try {
    const r = await post(a.base, '/v1/jobs', { kind: 'solve', request: joint(4) });
    assert.equal(r.status, 202, r.text);
    await pollJob(b.base, r.body.href, (j) => j.status === 'running' && j.progress.phase === 'payoffs');
    const runner = await runnerOf([a, b], r.body.id);
    const other = runner === a ? b : a;
    const t0 = Date.now();
    const del = await request(other.base, 'DELETE', r.body.href);
    assert.equal(del.status, 200, del.text);
    assert.equal(del.body.status, 'cancelled');
    // The runner's only worker answers a synchronous solve once the cancelled work stopped.
    const next = await post(runner.base, '/v1/solve', CITY);
    assert.equal(next.status, 200, next.text);
    const freed = Date.now() - t0;
    assert.ok(freed < 1500, `worker freed after ${freed} ms`);
    const job = (await get(runner.base, r.body.href)).body;
    assert.equal(job.status, 'cancelled');
    assert.equal(job.problem.status, 409);
    assert.ok(job.progress.fraction < 1);
    assert.equal((await request(runner.base, 'DELETE', r.body.href)).status, 409);
    // Nothing of it is left in the queue.
    await sleep(300);
    assert.equal((await metrics(a))['nashgrid_jobs{status="running"}'], 0);
  } finally {
    assert.equal(await a.stop(), 0);
    assert.equal(await b.stop(), 0);
    await redis.stop();
  }
});

test('a daemon killed mid-job loses nothing: the other reclaims the job after the claim timeout', { skip }, async () => {
  const redis = await startRedis(await freePort());
  const claim = ['--job-claim-timeout', '2', '--workers', '1'];
  // Only a runs at first, so it takes the job.
  const a = await startDaemon(['--job-store', redis.url, ...claim]);
  let b = null;
  try {
    // The reference first: b's one worker must be free to take the job over.
    const sync = await post(a.base, '/v1/solve', joint(3));
    assert.equal(sync.status, 200, sync.text);
    const r = await post(a.base, '/v1/jobs', { kind: 'solve', request: joint(3) });
    assert.equal(r.status, 202, r.text);
    await pollJob(a.base, r.body.href, (j) => j.status === 'running' && j.progress.fraction > 0.1);
    b = await startDaemon(['--job-store', redis.url, ...claim]);
    a.child.kill('SIGKILL');
    const killed = Date.now();
    const [done] = await pollJob(b.base, r.body.href, finished, 60000);
    assert.equal(done.status, 'succeeded', JSON.stringify(done.problem));
    assert.deepEqual(withoutElapsed(done.result), withoutElapsed(sync.body));
    const started = b.logs.filter((l) => l.event === 'job' && l.id === r.body.id && l.status === 'running');
    assert.equal(started.length, 1);
    // Taken over once the claim (2 s) had been idle long enough, and not much later: the
    // claim is looked for at every read, at least every 0.5 s. It was last refreshed up to a
    // third of the timeout (and the runner's 0.1 s wake-up) before the kill.
    const took = Date.parse(started[0].ts) - killed;
    assert.ok(took >= 2000 - 667 - 100, `reclaimed ${took} ms after the kill, before the claim timeout`);
    assert.ok(took < 5000, `reclaimed ${took} ms after the kill`);
    assert.equal(started[0].reclaimed, true);
    assert.equal(started[0].attempt, 2);
    assert.equal((await metrics(b)).nashgrid_job_reclaims_total, 1);
  } finally {
    if (b) assert.equal(await b.stop(), 0);
    await redis.stop();
  }
});

test('a daemon that shuts down hands its running job back at once; a job whose replicas keep dying fails saying so', { skip }, async () => {
  const redis = await startRedis(await freePort());
  const a = await startDaemon(['--job-store', redis.url, '--workers', '1']);
  let b = null;
  try {
    const r = await post(a.base, '/v1/jobs', { kind: 'solve', request: joint(3) });
    await pollJob(a.base, r.body.href, (j) => j.status === 'running');
    b = await startDaemon(['--job-store', redis.url, '--workers', '1']);
    const t0 = Date.now();
    assert.equal(await a.stop(), 0);
    const [done] = await pollJob(b.base, r.body.href, finished, 60000);
    assert.equal(done.status, 'succeeded');
    // Taken by b well before the default claim timeout (30 s): queued again, not reclaimed.
    const run = b.logs.find((l) => l.event === 'job' && l.id === r.body.id && l.status === 'running');
    assert.ok(Date.parse(run.ts) - t0 < 5000, `taken ${Date.parse(run.ts) - t0} ms after SIGTERM`);
    assert.equal(run.reclaimed, false);
    assert.ok(a.logs.some((l) => l.event === 'job' && l.id === r.body.id && l.status === 'queued' &&
      l.reason === 'replica shutting down'));
    assert.equal((await metrics(b)).nashgrid_job_reclaims_total, 0);
  } finally {
    if (b) assert.equal(await b.stop(), 0);
  }
  // Three runs, each killed: the third reclaim fails the job.
  try {
    const claim = ['--job-store', redis.url, '--job-claim-timeout', '1', '--workers', '1'];
    let d = await startDaemon(claim);
    const r = await post(d.base, '/v1/jobs', { kind: 'solve', request: joint(4) });
    for (let attempt = 1; attempt <= 3; attempt++) {
      await pollJob(d.base, r.body.href, (j) => j.status === 'running' &&
        d.logs.some((l) => l.event === 'job' && l.id === r.body.id && l.attempt === attempt));
      d.child.kill('SIGKILL');
      d = await startDaemon(claim);
    }
    const [done] = await pollJob(d.base, r.body.href, finished, 15000);
    assert.equal(done.status, 'failed');
    assert.equal(done.problem.status, 500);
    assert.match(done.problem.detail, /started 3 times/);
    assert.equal((await metrics(d)).nashgrid_jobs_exhausted_total, 1);
    assert.equal(await d.stop(), 0);
  } finally {
    await redis.stop();
  }
});

test('a Redis restart turns both daemons not ready, refuses jobs with 503, and both recover', { skip }, async () => {
  const port = await freePort();
  let redis = await startRedis(port);
  const a = await startDaemon(['--job-store', redis.url, '--workers', '1']);
  const b = await startDaemon(['--job-store', redis.url, '--workers', '1']);
  try {
    await readyz(a, 200);
    await readyz(b, 200);
    const before = await post(a.base, '/v1/jobs', { kind: 'solve', request: CITY });
    assert.equal(before.status, 202);
    await pollJob(b.base, before.body.href, finished);
    await redis.stop();
    const down = await readyz(a, 503);
    assert.equal(down.body.status, 'job_store_unreachable');
    assert.equal(down.headers.get('retry-after'), '1');
    await readyz(b, 503);
    const t0 = Date.now();
    const refused = await post(b.base, '/v1/jobs', { kind: 'solve', request: CITY });
    assert.ok(Date.now() - t0 < 3000, `answered after ${Date.now() - t0} ms`);
    assert.equal(refused.status, 503, refused.text);
    assert.equal(refused.headers.get('retry-after'), '1');
    assert.match(refused.headers.get('content-type'), /^application\/problem\+json/);
    assert.match(refused.body.detail, /job store cannot be reached/);
    assert.equal((await get(a.base, before.body.href)).status, 503);
    assert.equal((await metrics(a)).nashgrid_job_store_up, 0);
    // The synchronous endpoints do not depend on the store.
    assert.equal((await post(a.base, '/v1/solve', CITY)).status, 200);

    redis = await startRedis(port); // empty: no persistence
    await readyz(a, 200);
    await readyz(b, 200);
    assert.equal((await get(a.base, before.body.href)).status, 404);
    // New jobs are taken again (the consumer group is created anew) through either daemon.
    for (const d of [a, b]) {
      const r = await post(d.base, '/v1/jobs', { kind: 'solve', request: CITY });
      assert.equal(r.status, 202, r.text);
      const [done] = await pollJob(d === a ? b.base : a.base, r.body.href, finished, 15000);
      assert.equal(done.status, 'succeeded', JSON.stringify(done.problem));
    }
  } finally {
    assert.equal(await a.stop(), 0);
    assert.equal(await b.stop(), 0);
    await redis.stop();
  }
});

test('a Redis that hangs bounds every answer by the connection timeout, and the daemon recovers', { skip }, async () => {
  const redis = await startRedis(await freePort());
  const d = await startDaemon(['--job-store', redis.url, '--workers', '1']);
  try {
    const r = await post(d.base, '/v1/jobs', { kind: 'solve', request: CITY });
    assert.equal(r.status, 202, r.text);
    await pollJob(d.base, r.body.href, finished);
    redis.pause();
    // The first call waits for the 1 s command timeout; then the connection backs off and the
    // calls answer at once. Health never waits for the store.
    const timed = async (f) => {
      const t0 = Date.now();
      const out = await f();
      return [out, Date.now() - t0];
    };
    const [first, firstMs] = await timed(() => post(d.base, '/v1/jobs', { kind: 'solve', request: CITY }));
    assert.equal(first.status, 503, first.text);
    assert.equal(first.headers.get('retry-after'), '1');
    assert.ok(firstMs < 2500, `first answer after ${firstMs} ms`);
    const [got, gotMs] = await timed(() => get(d.base, r.body.href));
    assert.equal(got.status, 503);
    assert.ok(gotMs < 2500, `GET answered after ${gotMs} ms`);
    const [health, healthMs] = await timed(() => get(d.base, '/healthz'));
    assert.equal(health.status, 200);
    assert.ok(healthMs < 2500, `healthz answered after ${healthMs} ms`);
    assert.equal((await readyz(d, 503)).body.status, 'job_store_unreachable');
    redis.resume();
    await readyz(d, 200);
    const back = await get(d.base, r.body.href);
    assert.equal(back.status, 200, back.text);
    assert.equal(back.body.status, 'succeeded');
    const again = await post(d.base, '/v1/jobs', { kind: 'solve', request: CITY });
    assert.equal(again.status, 202, again.text);
    const [done] = await pollJob(d.base, again.body.href, finished, 15000);
    assert.equal(done.status, 'succeeded');
  } finally {
    assert.equal(await d.stop(), 0);
    await redis.stop();
  }
});

test('the store bounds hold across replicas and finished jobs expire after the retention', { skip }, async () => {
  const redis = await startRedis(await freePort());
  const flags = ['--job-store', redis.url, '--workers', '1', '--max-jobs', '2', '--job-retention', '1.5'];
  const a = await startDaemon(flags);
  const b = await startDaemon(flags);
  try {
    const x = await post(a.base, '/v1/jobs', { kind: 'solve', request: joint(4) });
    const y = await post(b.base, '/v1/jobs', { kind: 'solve', request: joint(4) });
    assert.equal(x.status, 202);
    assert.equal(y.status, 202);
    const z = await post(a.base, '/v1/jobs', { kind: 'solve', request: CITY });
    assert.equal(z.status, 503, z.text);
    assert.equal(z.headers.get('retry-after'), '1');
    assert.match(z.body.detail, /full of unfinished jobs/);
    assert.equal((await request(b.base, 'DELETE', x.body.href)).status, 200);
    assert.equal((await request(a.base, 'DELETE', y.body.href)).status, 200);
    // Cancelled jobs are finished: they make room, the oldest going first.
    const e = await post(b.base, '/v1/jobs', { kind: 'solve', request: CITY });
    assert.equal(e.status, 202, e.text);
    const [done] = await pollJob(a.base, e.body.href, finished);
    assert.equal(done.status, 'succeeded');
    assert.equal((await get(a.base, x.body.href)).status, 404);
    const list = (await get(a.base, '/v1/jobs')).body;
    assert.deepEqual(list.jobs.map((j) => j.id), [e.body.id, y.body.id]);
    await sleep(1700);
    assert.equal((await get(b.base, `/v1/jobs/${e.body.id}`)).status, 404);
    assert.equal((await get(b.base, '/v1/jobs')).body.count, 0);
    assert.equal((await metrics(a)).nashgrid_job_store_bytes, 0);
  } finally {
    assert.equal(await a.stop(), 0);
    assert.equal(await b.stop(), 0);
    await redis.stop();
  }
});

test('a --job-store that is not a redis:// URL is refused at start-up', () => {
  for (const bad of ['redis:/x', 'http://127.0.0.1:6379', 'redis://127.0.0.1:0', 'redis://host/db', 'redis://h:6379/0?x=1']) {
    const r = spawnSync(NASHGRIDD, ['--job-store', bad], { encoding: 'utf8', timeout: 5000 });
    assert.equal(r.status, 2, `${bad}: ${r.stderr}`);
    assert.match(r.stderr, /--job-store: expected memory or redis:\/\/HOST\[:PORT\]\[\/DB\]/);
  }
  const help = execFileSync(NASHGRIDD, ['--help'], { encoding: 'utf8' });
  assert.match(help, /--job-store +NASHGRID_JOB_STORE/);
  assert.match(help, /--job-claim-timeout +NASHGRID_JOB_CLAIM_TIMEOUT/);
});

test('a job run by one daemon streams its progress from the other within milliseconds, not at a poll', { skip }, async () => {
  const redis = await startRedis(await freePort());
  const { a, b, job } = await jobRunOnA(redis);
  try {
    await waitMetrics(b, (m) => m.nashgrid_job_events_subscribed === 1, 'b subscribed');
    const onA = followEvents(a.base, `${job.href}/events`);
    const onB = followEvents(b.base, `${job.href}/events`);
    await Promise.all([onA.opened, onB.opened]);
    const [ea, eb] = await Promise.all([onA.done, onB.done]);
    assert.equal(ea.events.at(-1).event, 'result');
    assert.equal(eb.events.at(-1).event, 'result');
    assert.equal(eb.events.at(-1).data.status, 'succeeded');
    assert.deepEqual(eb.events.at(-1).data, ea.events.at(-1).data);
    assert.equal((await get(a.base, job.href)).body.status, 'succeeded');
    assert.ok(a.logs.some((l) => l.event === 'job' && l.id === job.id && l.status === 'running'));
    assert.ok(!b.logs.some((l) => l.event === 'job' && l.id === job.id && l.status === 'running'));
    // The same change (the event id is the job's version) as each stream saw it, after the event
    // each sent at once when opened. a's stream is woken by a itself, b's by the notification
    // Redis relays: b is as quick as a. Polled every 0.15 s, b lagged by 75 ms in the median and
    // by over 100 ms for a third of the events.
    const first = Math.max(Number(ea.events[0].id), Number(eb.events[0].id));
    const atA = new Map(ea.events.filter((e) => Number(e.id) > first).map((e) => [e.id, e.at]));
    const lags = eb.events.filter((e) => atA.has(e.id)).map((e) => e.at - atA.get(e.id));
    const fromA = ea.events.filter((e) => Number(e.id) > first).length;
    const fromB = eb.events.filter((e) => Number(e.id) > first).length;
    const what = `lags on b (ms): ${lags.map((x) => x.toFixed(1)).join(' ')}; events after the first: a ${fromA}, b ${fromB}`;
    assert.ok(lags.length >= 5, what);
    assert.ok(fromB >= fromA - 1, what); // b misses no change a shows
    assert.ok(medianOf(lags) < 25, what);
    assert.ok(lags.filter((x) => x > 100).length <= Math.floor(lags.length / 10), what);
    const m = await metrics(b);
    assert.ok(m.nashgrid_job_notifications_total >= lags.length, JSON.stringify(m));
  } finally {
    assert.equal(await a.stop(), 0);
    assert.equal(await b.stop(), 0);
    await redis.stop();
  }
});

test('a stream open on the other daemon across a Redis restart still ends with the result', { skip }, async () => {
  const dir = mkdtempSync(path.join(os.tmpdir(), 'ng-redis-'));
  const port = await freePort();
  let redis = await startRedis(port, dir);
  const { a, b, job } = await jobRunOnA(redis);
  try {
    await waitMetrics(b, (m) => m.nashgrid_job_events_subscribed === 1, 'b subscribed');
    const onB = followEvents(b.base, `${job.href}/events`);
    await onB.opened;
    await sleep(300); // a progress event or two
    await redis.stop();
    const killed = performance.now();
    await waitMetrics(b, (m) => m.nashgrid_job_events_subscribed === 0, 'b unsubscribed');
    await sleep(500);
    redis = await startRedis(port, dir); // the same data, from its append-only file
    const restarted = performance.now();
    const ev = await onB.done;
    assert.equal(ev.status, 200);
    const last = ev.events.at(-1);
    assert.equal(last.event, 'result');
    assert.equal(last.data.status, 'succeeded', JSON.stringify(last.data.problem));
    assert.equal(last.data.progress.fraction, 1);
    assert.ok(last.data.result.value > 0, JSON.stringify(last.data.result));
    assert.ok(last.at > restarted, 'the result came after the restart');
    assert.ok(ev.events.some((e) => e.at < killed), 'the stream was open before the kill');
    const ids = ev.events.map((e) => Number(e.id));
    for (let i = 1; i < ids.length; i++) assert.ok(ids[i] > ids[i - 1], `ids ${ids}`);
    // b subscribed again, said so, and hears notifications again.
    await waitMetrics(b, (m) => m.nashgrid_job_events_subscribed === 1, 'b subscribed again');
    const said = b.logs.filter((l) => l.event === 'job_events').map((l) => l.subscribed);
    assert.deepEqual(said.slice(-3), [true, false, true]);
    const before = (await metrics(b)).nashgrid_job_notifications_total;
    await readyz(a, 200); // a's HTTP side finds its connection closed at its first command
    const again = await post(a.base, '/v1/jobs', { kind: 'solve', request: CITY });
    assert.equal(again.status, 202, again.text);
    const [done] = await pollJob(b.base, again.body.href, finished);
    assert.equal(done.status, 'succeeded');
    await waitMetrics(b, (m) => m.nashgrid_job_notifications_total >= before + 2, 'notifications after the restart');
  } finally {
    assert.equal(await a.stop(), 0);
    assert.equal(await b.stop(), 0);
    await redis.stop();
    rmSync(dir, { recursive: true, force: true });
  }
});
