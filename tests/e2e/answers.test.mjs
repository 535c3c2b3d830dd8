// answers.test.mjs: large answers at the HTTP edge: /v1/simulate streamed from its series (the same
// bytes as the CLI's buffered answer), slow readers cut once --send-grace has passed without the
// daemon's memory growing with them, and the bound on the memory answers hold (--answer-memory).
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import net from 'node:net';
import { test } from 'node:test';

import { NASHGRID, metrics, post, startDaemon, waitMetrics } from './harness.mjs';

const SIM = '/v1/simulate';
// 100000 samples of the city with two outputs and its nominal cost: 6 series, 6e5 numbers, about
// 12 MB of JSON from 4.8 MB of series.
const LARGE = {
  network: { example: 'city' },
  attack: { states: ['head.gs1', 'head.wt2'], start_s: 1, end_s: 4 },
  horizon_s: 5, samples: 100000, outputs: ['head.gs1', 'head.wt2'],
};

// The peak resident memory of a process in KiB (VmHWM of /proc/<pid>/status).
function peakKiB(pid) {
  const m = /VmHWM:\s+(\d+) kB/.exec(readFileSync(`/proc/${pid}/status`, 'utf8'));
  return Number(m[1]);
}

// Whether the process runs under AddressSanitizer (its runtime is mapped).
function sanitized(pid) {
  return readFileSync(`/proc/${pid}/maps`, 'utf8').includes('libasan');
}

test('a streamed simulate answer is byte for byte the CLI\'s buffered one', async () => {
  const d = await startDaemon();
  try {
    const req = { ...LARGE, samples: 20000 };
    const r = await fetch(d.base + SIM, { method: 'POST', headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify(req) });
    assert.equal(r.status, 200);
    assert.equal(r.headers.get('transfer-encoding'), 'chunked');
    assert.equal(r.headers.get('content-type'), 'application/json');
    const streamed = await r.text();
    const cli = spawnSync(NASHGRID, ['simulate', '-'], { input: JSON.stringify(req), maxBuffer: 1 << 26 });
    assert.equal(cli.status, 0, cli.stderr.toString());
    assert.equal(streamed, cli.stdout.toString().replace(/\n$/, ''));
    const a = JSON.parse(streamed);
    assert.equal(a.times_s.length, 20000);
    assert.equal(a.times_s[19999], 5);
    // The percentages are 100 * cost / nominal_cost, as the buffered answer computes them.
    for (const k of [0, 7000, 19999])
      assert.equal(a.cost_deviation_percent[k], (100 * a.cost_deviation[k]) / a.nominal_cost);
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

// Opens a connection that asks for body at path and then reads nothing after its first bytes;
// resolves to {socket, bytes: () => bytes read}.
function slowReader(port, path, body) {
  return new Promise((resolve, reject) => {
    const s = net.connect(port, '127.0.0.1');
    let bytes = 0;
    s.on('error', () => {});
    s.once('data', (c) => {
      bytes += c.length;
      s.pause(); // the first bytes, then nothing: the kernel's buffers fill and stay full
    });
    s.on('connect', () => {
      s.write(`POST ${path} HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n` +
        `Content-Length: ${Buffer.byteLength(body)}\r\n\r\n${body}`);
      resolve({ socket: s, bytes: () => bytes });
    });
    s.once('error', reject);
  });
}

test('slow readers of large answers are cut after --send-grace and their memory is freed', async () => {
  // 2 MB/s after 1 s: the socket buffers (a few MB) are soon short of it.
  const d = await startDaemon(['--send-grace', '1', '--min-send-rate', '2000000']);
  try {
    const before = peakKiB(d.child.pid);
    const body = JSON.stringify(LARGE);
    const readers = [];
    for (let i = 0; i < 6; i++) readers.push(await slowReader(d.port, SIM, body));
    // A paused socket sees no end of stream, so the cut is seen from the daemon's side.
    await waitMetrics(d, (m) => m.nashgrid_slow_readers_total === 6, 'six slow readers cut', 60000);
    for (const r of readers) {
      assert.ok(r.bytes() > 0, 'each got the start of its answer');
      r.socket.destroy();
    }
    const m = await metrics(d);
    assert.equal(m.nashgrid_answer_bytes_in_flight, 0);
    assert.equal(m.nashgrid_answer_bytes_limit, 512 * 1024 * 1024);
    const warned = d.logs.filter((l) => l.event === 'slow_reader');
    assert.equal(warned.length, 6);
    assert.ok(warned.every((l) => l.route === SIM && l.min_send_rate === 2000000));
    // Six answers of 12 MB text buffered whole took 1.2 GB before; streamed, each holds its
    // 4.8 MB of series and the socket buffers (38 MB in all, measured). A generous bound, wider
    // under a sanitizer (its quarantine keeps freed memory resident):
    const peak = peakKiB(d.child.pid);
    const bound = sanitized(d.child.pid) ? 800 : 300;
    assert.ok(peak < bound * 1024, `peak RSS ${peak} KiB (at start ${before} KiB)`);
    // The daemon answers on: the same request read at full speed goes through.
    const ok = await post(d.base, SIM, { ...LARGE, samples: 2000 });
    assert.equal(ok.status, 200);
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

test('a batch whose client stops reading stops taking lines, and is cut; its worker is freed', async () => {
  // 100 lines of 12 MB answers: 1.2 GB if the lanes ran on unread. They stop once 1 MiB is unread,
  // and after --send-grace + 1 MiB / --min-send-rate (1 + 1 s here) the stream is cut.
  const d = await startDaemon(['--workers', '1', '--send-grace', '1', '--min-send-rate', '1000000']);
  try {
    const lines = Array.from({ length: 100 }, (_, i) =>
      JSON.stringify({ id: `s${i}`, endpoint: 'simulate', request: LARGE })).join('\n');
    const head = `POST /v1/batch HTTP/1.1\r\nHost: x\r\nContent-Type: application/x-ndjson\r\n` +
      `Content-Length: ${Buffer.byteLength(lines)}\r\n\r\n`;
    const s = net.connect(d.port, '127.0.0.1');
    s.on('error', () => {});
    let bytes = 0;
    s.once('data', (c) => {
      bytes += c.length;
      s.pause();
    });
    await new Promise((r) => s.on('connect', r));
    s.write(head + lines);
    await waitMetrics(d, (m) => m.nashgrid_slow_readers_total === 1, 'the batch cut', 60000);
    assert.ok(bytes > 0, 'the client got the start of the stream');
    const m = await metrics(d);
    const ran = m['nashgrid_solves_total'] ?? 0;
    // Its only worker is free again: a solve is answered at once.
    const t0 = Date.now();
    const ok = await post(d.base, '/v1/solve', { network: { example: 'city' }, game: { max_attacked_states: 2 } });
    assert.equal(ok.status, 200, ok.text.slice(0, 300));
    assert.ok(Date.now() - t0 < 5000, `${Date.now() - t0} ms`);
    const peak = peakKiB(d.child.pid);
    const bound = sanitized(d.child.pid) ? 800 : 300;
    assert.ok(peak < bound * 1024, `peak RSS ${peak} KiB after ${ran} solves`);
    s.destroy();
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

test('answers past --answer-memory are refused 503 with Retry-After; small ones go on', async () => {
  const d = await startDaemon(['--answer-memory', String(1 << 20)]);
  try {
    const r = await post(d.base, SIM, LARGE);
    assert.equal(r.status, 503);
    assert.equal(r.headers.get('retry-after'), '1');
    assert.equal(r.headers.get('content-type'), 'application/problem+json');
    assert.match(r.body.detail, /near the server's bound of 1048576 \(--answer-memory\)/);
    // 2000 samples hold 96 KB of series: within the bound.
    assert.equal((await post(d.base, SIM, { ...LARGE, samples: 2000 })).status, 200);
    const m = await metrics(d);
    assert.equal(m[`nashgrid_http_requests_total{route="${SIM}",status="503"}`], 1);
    assert.equal(m.nashgrid_answer_bytes_in_flight, 0);
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

// A chain of n tanks between two reservoirs (linear pipes, heads falling along it): n
// differential states.
function tankChain(n) {
  const nodes = [{ id: 'r1', kind: 'reservoir', head: 10, subsystem: 'W' }];
  const pipes = [];
  let prev = 'r1';
  for (let i = 0; i < n; i++) {
    nodes.push({ id: `t${i}`, kind: 'tank', head: 10 - (9 * (i + 1)) / (n + 1), capacity: 2, subsystem: 'W' });
    pipes.push({ from: prev, to: `t${i}`, coefficient: 0.5, exponent: 1 });
    prev = `t${i}`;
  }
  nodes.push({ id: 'r2', kind: 'reservoir', head: 1, subsystem: 'W' });
  pipes.push({ from: prev, to: 'r2', coefficient: 0.5, exponent: 1 });
  return { components: { power: { buses: [], generators: [] }, water: { nodes, pipes } } };
}

test('a dense assembly over 2^21 numbers is refused at /matrices, pointing at triplets', async () => {
  const d = await startDaemon();
  try {
    // 1025 states: 2 * 1025^2 = 2101250 numbers, past 2097152; refused before the analysis.
    const t0 = Date.now();
    const r = await post(d.base, '/v1/models/assemble', { network: tankChain(1025) });
    assert.equal(r.status, 422, r.text.slice(0, 300));
    assert.equal(r.body.type, 'tag:nashgrid,2026:problem/limit-exceeded');
    assert.equal(r.body.errors[0].pointer, '/matrices');
    assert.match(r.body.detail, /1025 states dense would be 2101250 numbers, more than the 2097152/);
    assert.match(r.body.detail, /"matrices": "triplets"/);
    assert.ok(Date.now() - t0 < 5000, `refused after ${Date.now() - t0} ms`);
    // At the bound (1024 states: 2097152 numbers) the dense answer is given.
    const small = await post(d.base, '/v1/models/assemble', { network: tankChain(40) });
    assert.equal(small.status, 200);
    assert.equal(small.body.E.length, 40);
  } finally {
    assert.equal(await d.stop(), 0);
  }
});
