#!/usr/bin/env node
// bench/jobs/run.mjs: figures of the job path on the city (they are printed, not asserted), for
// each job store: the memory store, and the Redis store (--job-store redis://) on a redis-server
// started here on a free loopback port without persistence (skipped, saying so, when
// redis-server is not installed). For each: jobs accepted per second (POST /v1/jobs from C
// concurrent keep-alive clients for S seconds, with a store and queue large enough that none is
// refused), and the overhead of a job over the synchronous solve (median of N sequential city
// solves, each as POST /v1/solve and as POST /v1/jobs followed by its event stream to the result).
// The Redis store is also measured with two daemons: each city job submitted to one and streamed
// from the other (its time to the result), and the progress events of longer jobs (the joint
// city, K = 3, about 3.5 s each) streamed from both daemons at once, each event's lag on the
// daemon that did not run the job behind the one that did (a change reaches another replica's
// streams by a Redis notification; before, they looked every 0.15 s).
//   bench/jobs/run.mjs [seconds=5] [clients=8] [n=50] [long=3]
// Environment: NASHGRIDD (default build/server/nashgridd), NG_WORKERS (default 2), NG_STORES
// (default "memory,redis").
import { spawn, spawnSync } from 'node:child_process';
import { once } from 'node:events';
import net from 'node:net';
import http from 'node:http';
import path from 'node:path';
import { createInterface } from 'node:readline';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const daemon = process.env.NASHGRIDD || path.join(root, 'build/server/nashgridd');
const [seconds = 5, clients = 8, n = 50, long = 3] = process.argv.slice(2).map(Number);
const CITY = { network: { example: 'city' },
  game: { max_attacked_states: 5, window_s: 5, connections: 1200, allocation_quantum: 100 } };
const agent = new http.Agent({ keepAlive: true, maxSockets: 64 });

function send(port, method, p, body) {
  return new Promise((resolve, reject) => {
    const req = http.request({ host: '127.0.0.1', port, method, path: p, agent,
      headers: { 'Content-Type': 'application/json' } }, (res) => {
      let text = '';
      res.setEncoding('utf8');
      res.on('data', (c) => (text += c));
      res.on('end', () => resolve({ status: res.statusCode, text }));
    });
    req.on('error', reject);
    req.end(body);
  });
}

const median = (a) => [...a].sort((x, y) => x - y)[Math.floor(a.length / 2)];

async function freePort() {
  const srv = net.createServer();
  srv.listen(0, '127.0.0.1');
  await once(srv, 'listening');
  const { port } = srv.address();
  srv.close();
  await once(srv, 'close');
  return port;
}

function pong(port) {
  return new Promise((resolve) => {
    const sock = net.connect(port, '127.0.0.1');
    sock.on('error', () => resolve(false));
    sock.on('connect', () => sock.write('PING\r\n'));
    sock.on('data', (d) => {
      sock.destroy();
      resolve(String(d).startsWith('+PONG'));
    });
  });
}

// A redis-server on a free loopback port, or null when none is installed.
async function startRedis() {
  if (spawnSync('redis-server', ['--version']).status !== 0) return null;
  const port = await freePort();
  const child = spawn('redis-server', ['--port', String(port), '--bind', '127.0.0.1', '--save', '',
    '--appendonly', 'no', '--loglevel', 'warning'], { stdio: 'ignore' });
  for (let i = 0; !(await pong(port)); i++) {
    if (i > 100) throw new Error('redis-server did not answer');
    await new Promise((res) => setTimeout(res, 50));
  }
  return { url: `redis://127.0.0.1:${port}/0`, stop: () => child.kill('SIGKILL') };
}

// Starts nashgridd with extra flags; resolves to {port, child}.
async function startDaemon(extra) {
  const child = spawn(daemon, ['--port', '0', '--bind', '127.0.0.1', '--log-level', 'warn',
    '--workers', process.env.NG_WORKERS || '2', '--queue', '65536', '--max-jobs', '1000000',
    '--job-store-bytes', String(2 ** 32), ...extra], { stdio: ['ignore', 'ignore', 'pipe'] });
  child.on('exit', (code) => {
    if (code) {
      console.error(`nashgridd exited with ${code}`);
      process.exit(1);
    }
  });
  const port = await new Promise((resolve) => {
    createInterface({ input: child.stderr }).on('line', (l) => {
      try {
        const r = JSON.parse(l);
        if (r.event === 'listening') resolve(r.port);
      } catch { /* not ours */ }
    });
  });
  return { port, child };
}

async function measure(label, port) {
  const job = JSON.stringify({ kind: 'solve', request: CITY });
  let accepted = 0;
  let refused = 0;
  const until = Date.now() + seconds * 1000;
  await Promise.all(Array.from({ length: clients }, async () => {
    while (Date.now() < until) {
      const r = await send(port, 'POST', '/v1/jobs', job);
      if (r.status === 202) accepted++;
      else refused++;
    }
  }));
  console.log(`${label}: jobs accepted: ${(accepted / seconds).toFixed(0)}/s over ${seconds} s from ${clients} clients (${refused} refused)`);
  // Let the backlog drain before timing single solves.
  for (;;) {
    const m = await send(port, 'GET', '/metrics');
    const q = /nashgrid_jobs\{status="queued"\} (\d+)/.exec(m.text);
    const r = /nashgrid_jobs\{status="running"\} (\d+)/.exec(m.text);
    if (Number(q[1]) + Number(r[1]) === 0) break;
    await new Promise((res) => setTimeout(res, 200));
  }
  const body = JSON.stringify(CITY);
  const sync = [];
  const viaJob = [];
  for (let i = 0; i < n; i++) {
    let t0 = process.hrtime.bigint();
    await send(port, 'POST', '/v1/solve', body);
    sync.push(Number(process.hrtime.bigint() - t0) / 1e6);
    t0 = process.hrtime.bigint();
    const r = await send(port, 'POST', '/v1/jobs', job);
    const id = JSON.parse(r.text).id;
    const events = await send(port, 'GET', `/v1/jobs/${id}/events`);
    if (!events.text.includes('event: result')) throw new Error('no result event');
    viaJob.push(Number(process.hrtime.bigint() - t0) / 1e6);
  }
  const ms = median(sync);
  const mj = median(viaJob);
  console.log(`${label}: city solve, median of ${n}: synchronous ${ms.toFixed(2)} ms, as a job ${mj.toFixed(2)} ms (POST + event stream to the result): overhead ${(mj - ms).toFixed(2)} ms`);
}

// The median time of n jobs each submitted to portA and streamed to its result from portB.
async function measureAcross(label, portA, portB) {
  const job = JSON.stringify({ kind: 'solve', request: CITY });
  const times = [];
  for (let i = 0; i < n; i++) {
    const t0 = process.hrtime.bigint();
    const r = await send(portA, 'POST', '/v1/jobs', job);
    const id = JSON.parse(r.text).id;
    const events = await send(portB, 'GET', `/v1/jobs/${id}/events`);
    if (!events.text.includes('event: result')) throw new Error('no result event');
    times.push(Number(process.hrtime.bigint() - t0) / 1e6);
  }
  const sorted = [...times].sort((x, y) => x - y);
  const p90 = sorted[Math.min(sorted.length - 1, Math.floor(sorted.length * 0.9))];
  // Whichever daemon has a free worker runs the job: when it is the streaming one, its stream is
  // woken by the daemon itself; otherwise by the notification Redis relays.
  console.log(`${label}: city solve as a job submitted to one daemon and streamed from another, of ${n}: median ${median(times).toFixed(2)} ms, p90 ${p90.toFixed(2)} ms`);
}

// Follows the event stream at p on port: resolves at its end to its events [{id, at}] (at: when
// the event arrived, ms).
function follow(port, p) {
  return new Promise((resolve, reject) => {
    http.get({ host: '127.0.0.1', port, path: p, agent }, (res) => {
      const events = [];
      let text = '';
      res.setEncoding('utf8');
      res.on('data', (chunk) => {
        const at = performance.now();
        text += chunk;
        for (let i; (i = text.indexOf('\n\n')) >= 0; text = text.slice(i + 2)) {
          const m = /^id: (\d+)$/m.exec(text.slice(0, i));
          if (m) events.push({ id: m[1], at });
        }
      });
      res.on('end', () => resolve(events));
    }).on('error', reject);
  });
}

const succeeded = async (port) =>
  Number(/nashgrid_jobs_total\{status="succeeded"\} (\d+)/.exec((await send(port, 'GET', '/metrics')).text)[1]);

// The lag of each progress event of `long` joint city jobs on the daemon that did not run the job
// behind the daemon that did, both streaming it from its submission.
async function measureProgressAcross(label, portA, portB) {
  const job = JSON.stringify({ kind: 'solve', request: { network: CITY.network,
    game: { ...CITY.game, max_attacked_states: 3, impact: 'joint' }, solver: { time_limit_s: 60 } } });
  const lags = [];
  for (let i = 0; i < long; i++) {
    const before = [await succeeded(portA), await succeeded(portB)];
    const id = JSON.parse((await send(portA, 'POST', '/v1/jobs', job)).text).id;
    const [ea, eb] = await Promise.all([follow(portA, `/v1/jobs/${id}/events`), follow(portB, `/v1/jobs/${id}/events`)]);
    const ranOnA = (await succeeded(portA)) > before[0];
    if (!ranOnA && !((await succeeded(portB)) > before[1])) throw new Error('the long job did not succeed');
    const [runner, other] = ranOnA ? [ea, eb] : [eb, ea];
    // After the event each stream sends when opened.
    const first = Math.max(Number(runner[0].id), Number(other[0].id));
    const at = new Map(runner.filter((e) => Number(e.id) > first).map((e) => [e.id, e.at]));
    for (const e of other) if (at.has(e.id)) lags.push(e.at - at.get(e.id));
  }
  const sorted = [...lags].sort((x, y) => x - y);
  const p90 = sorted[Math.min(sorted.length - 1, Math.floor(sorted.length * 0.9))];
  console.log(`${label}: progress events of ${long} joint city jobs (K = 3) on the replica that did not run them, behind the one that did, of ${lags.length}: median ${median(lags).toFixed(2)} ms, p90 ${p90.toFixed(2)} ms, max ${sorted.at(-1).toFixed(2)} ms`);
}

const stores = (process.env.NG_STORES || 'memory,redis').split(',');
try {
  for (const store of stores) {
    let redis = null;
    const extra = [];
    if (store === 'redis') {
      redis = await startRedis();
      if (!redis) {
        console.log('redis store: skipped (redis-server is not installed)');
        continue;
      }
      extra.push('--job-store', redis.url);
    }
    const d = await startDaemon(extra);
    const other = redis ? await startDaemon(extra) : null;
    try {
      await measure(`${store} store`, d.port);
      if (other) await measureAcross(`${store} store`, d.port, other.port);
      if (other && long > 0) await measureProgressAcross(`${store} store`, d.port, other.port);
    } finally {
      for (const x of [d, other].filter(Boolean)) {
        x.child.removeAllListeners('exit');
        x.child.kill('SIGTERM');
        await once(x.child, 'exit');
      }
      if (redis) redis.stop();
    }
  }
} finally {
  agent.destroy();
}
