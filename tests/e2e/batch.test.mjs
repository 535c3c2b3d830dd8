// batch.test.mjs: POST /v1/batch and `nashgrid batch` against a real daemon: 200 NDJSON lines
// with 10 bad ones give 200 answers, streamed chunked, each bad line its own problem, the good
// ones the synchronous answers; the CLI sends the same file to the service or solves it locally.
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import http from 'node:http';
import os from 'node:os';
import path from 'node:path';
import { test } from 'node:test';

import { CITY, NASHGRID, post, startDaemon } from './harness.mjs';

// 200 lines: every 20th from the 8th is bad, alternately malformed JSON and an unknown example.
function lines() {
  const out = [];
  const bad = new Map();
  for (let i = 0; i < 200; i++) {
    if (i % 20 === 7) {
      if (i % 40 === 7) {
        out.push(`{"id": "bad${i}", "endpoint": "solve", "request": `);
        bad.set(i + 1, { id: null, status: 400, pointer: '' });
      } else {
        out.push(JSON.stringify({ id: `bad${i}`, endpoint: 'solve',
          request: { network: { example: 'nowhere' } } }));
        bad.set(i + 1, { id: `bad${i}`, status: 422, pointer: '/request/network/example' });
      }
    } else {
      const game = { ...CITY.game, max_attacked_states: 2, connections: 600 + 100 * (i % 10) };
      out.push(JSON.stringify({ id: `s${i}`, [i % 2 ? 'kind' : 'endpoint']: 'solve',
        request: { network: CITY.network, game } }));
    }
  }
  return { text: out.join('\n') + '\n', bad };
}

// The answer lines, checked: one per request line, each line number once, bad lines their own
// problem, the good ones equal to the synchronous answers of their connections.
async function check(d, answerText, bad) {
  const answers = answerText.trim().split('\n').map((l) => JSON.parse(l));
  assert.equal(answers.length, 200);
  assert.deepEqual(answers.map((a) => a.line).sort((a, b) => a - b),
    Array.from({ length: 200 }, (_, i) => i + 1));
  const sync = new Map();
  for (const a of answers) {
    const b = bad.get(a.line);
    if (b) {
      assert.equal(a.status, b.status, JSON.stringify(a));
      assert.equal(a.id, b.id);
      assert.equal(a.problem.errors[0].pointer, b.pointer);
      continue;
    }
    assert.equal(a.status, 200, JSON.stringify(a).slice(0, 300));
    assert.equal(a.id, `s${a.line - 1}`);
    const connections = 600 + 100 * ((a.line - 1) % 10);
    if (!sync.has(connections)) {
      const r = await post(d.base, '/v1/solve', { network: CITY.network,
        game: { ...CITY.game, max_attacked_states: 2, connections } });
      sync.set(connections, r.body.value);
    }
    assert.equal(a.result.value, sync.get(connections));
  }
}

test('POST /v1/batch of 200 lines with 10 bad ones streams 200 answers', async () => {
  const d = await startDaemon(['--workers', '2']);
  try {
    const { text, bad } = lines();
    const res = await new Promise((resolve, reject) => {
      const req = http.request(new URL('/v1/batch?concurrency=2', d.base), { method: 'POST',
        headers: { 'Content-Type': 'application/x-ndjson' } }, (r) => {
        let body = '';
        let chunks = 0;
        r.setEncoding('utf8');
        r.on('data', (c) => { body += c; chunks++; });
        r.on('end', () => resolve({ status: r.statusCode, headers: r.headers, body, chunks }));
      });
      req.on('error', reject);
      req.end(text);
    });
    assert.equal(res.status, 200);
    assert.equal(res.headers['content-type'], 'application/x-ndjson');
    assert.equal(res.headers['transfer-encoding'], 'chunked');
    assert.ok(res.chunks > 1, `${res.chunks} chunks`);
    await check(d, res.body, bad);
    const tooMany = await post(d.base, '/v1/batch?concurrency=3', text);
    assert.equal(tooMany.status, 400);
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

test('nashgrid batch sends a file to the service or solves it locally, as NDJSON or CSV', async () => {
  const d = await startDaemon(['--workers', '2']);
  const dir = mkdtempSync(path.join(os.tmpdir(), 'ng-batch-'));
  try {
    const { text, bad } = lines();
    const file = path.join(dir, 'batch.ndjson');
    writeFileSync(file, text);
    const remote = spawnSync(NASHGRID, ['batch', file, '--url', d.base, '--concurrency', '3'],
      { encoding: 'utf8' });
    assert.equal(remote.status, 2, remote.stderr); // some lines refused: 2
    assert.equal(remote.stderr, ''); // no progress bar when stderr is no terminal
    await check(d, remote.stdout, bad);
    const requests = d.logs.filter((l) => l.event === 'request' && l.route === '/v1/solve');
    assert.ok(requests.length >= 195, `${requests.length} solves`); // the 5 malformed never sent
    const local = spawnSync(NASHGRID, ['batch', file, '--concurrency', '2', '--progress'],
      { encoding: 'utf8' });
    assert.equal(local.status, 2);
    assert.match(local.stderr, /200\/200/);
    await check(d, local.stdout, bad);
    // The same numbers in the same text either way (shortest round-trip form), and the same
    // refusals byte for byte.
    const byId = (out) => new Map(out.trim().split('\n').map((l) => [JSON.parse(l).id, l]));
    const [r, l] = [byId(remote.stdout), byId(local.stdout)];
    for (const [id, line] of l) {
      const value = (t) => /"value":(-?[0-9.e+-]+)/.exec(t)?.[1];
      if (JSON.parse(line).status === 200) assert.equal(value(r.get(id)), value(line), id);
      else assert.equal(r.get(id), line, id);
    }
    const csv = spawnSync(NASHGRID, ['batch', file, '--format', 'csv', '--quiet'], { encoding: 'utf8' });
    const rows = csv.stdout.trim().split('\n');
    assert.equal(rows[0], 'id,line,status,value,lower,upper,gap,exact,detail');
    assert.equal(rows.length, 201);
    const first = rows.find((r) => r.startsWith('s0,'));
    assert.match(first, /^s0,1,200,[0-9.e-]+,[0-9.e-]+,[0-9.e-]+,[0-9.e-]+,true,$/);
    assert.ok(rows.some((r) => r.startsWith('bad27,28,422,,,,,,')));
    const wrong = spawnSync(NASHGRID, ['batch', file, '--url', 'https://x'], { encoding: 'utf8' });
    assert.equal(wrong.status, 2);
  } finally {
    rmSync(dir, { recursive: true, force: true });
    assert.equal(await d.stop(), 0);
  }
});

test('nashgrid solve --job follows a job to its result, with a progress bar when asked', async () => {
  const d = await startDaemon();
  const dir = mkdtempSync(path.join(os.tmpdir(), 'ng-job-'));
  try {
    const file = path.join(dir, 'solve.json');
    // A time limit a loaded machine cannot reach: the synchronous reference must not time out.
    const req = { network: CITY.network, game: { ...CITY.game, max_attacked_states: 3, impact: 'joint' },
      solver: { time_limit_s: 60 } };
    writeFileSync(file, JSON.stringify(req));
    const sync = await post(d.base, '/v1/solve', req);
    const { spawn } = await import('node:child_process');
    const child = spawn(NASHGRID, ['solve', file, '--job', '--url', d.base, '--progress']);
    let out = '';
    let err = '';
    child.stdout.on('data', (c) => (out += c));
    child.stderr.on('data', (c) => (err += c));
    const code = await new Promise((resolve) => child.on('close', resolve));
    assert.equal(code, 0, err);
    assert.equal(JSON.parse(out).value, sync.body.value);
    assert.match(err, /\[#+\] 100%/);
    const quiet = spawnSync(NASHGRID, ['solve', file, '--job', '--url', d.base, '--quiet'], { encoding: 'utf8' });
    assert.equal(quiet.status, 0);
    assert.equal(quiet.stderr, '');
    assert.ok(d.logs.some((l) => l.event === 'job' && l.status === 'succeeded'));
  } finally {
    rmSync(dir, { recursive: true, force: true });
    assert.equal(await d.stop(), 0);
  }
});
