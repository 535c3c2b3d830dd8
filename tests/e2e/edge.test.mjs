// edge.test.mjs: the HTTP edge under a hostile client, over raw sockets: framing that two parsers
// could read differently (RFC 9112 §6), answers that reach a client still sending its body
// (lingering close), small parsing traps (a NUL in a path, a bare +json type), and signals.
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import net from 'node:net';
import { test } from 'node:test';

import {
  BIG_BODIES, MATRIX, NASHGRIDD, exchange, metrics, parseResponses, randomMatrix, request,
  sanitizerReport, sleep, startDaemon, waitMetrics,
} from './harness.mjs';

// Checks that r is one problem+json answer of that status with a detail matching why.
function assertProblem(r, status, why) {
  assert.equal(r.status, status, JSON.stringify(r));
  assert.equal(r.headers['content-type'], 'application/problem+json');
  const p = JSON.parse(r.body);
  assert.equal(p.status, status);
  assert.match(p.type, /^tag:nashgrid,2026:problem\/[a-z-]+$/);
  assert.match(p.detail, why);
  assert.ok(p.detail.endsWith(p.errors[0].message), p.detail);
}

const HEALTHZ = 'GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n';
const POST_HEAD = `POST ${MATRIX} HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n`;

test('a length with a transfer coding, or two lengths, answers 400 and closes: nothing smuggled', async () => {
  const d = await startDaemon();
  try {
    const game = '{"payoffs":[[2,0],[0,1]]}';
    const cases = [
      // Both framings: a reader taking Content-Length would see the hidden request as body.
      [`${POST_HEAD}Content-Length: ${game.length + 5}\r\nTransfer-Encoding: chunked\r\n\r\n` +
        `${game.length.toString(16)}\r\n${game}\r\n0\r\n\r\n${HEALTHZ}`, /both Content-Length and Transfer-Encoding/],
      // Two lengths: the first would leave "GET /healthz ..." as the next request.
      [`${POST_HEAD}Content-Length: ${game.length}\r\nContent-Length: ${game.length + 36}\r\n\r\n` +
        `${game}${HEALTHZ}`, /2 Content-Length headers/],
      [`${POST_HEAD}Content-Length: 25\r\ncontent-length: 25\r\n\r\n${game}`, /2 Content-Length headers/],
      [`${POST_HEAD}Transfer-Encoding: chunked, gzip\r\n\r\n0\r\n\r\n${HEALTHZ}`, /chunked must be named once, as the last/],
      [`${POST_HEAD}Transfer-Encoding: chunked\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n${HEALTHZ}`, /chunked must be named once/],
    ];
    for (const [raw, why] of cases) {
      const x = await exchange(d.port, raw);
      const rs = parseResponses(x.text);
      assert.equal(rs.length, 1, `one answer, not one per smuggled request: ${x.text}`);
      assertProblem(rs[0], 400, why);
      assert.equal(rs[0].headers.connection, 'close');
      assert.ok(x.closed, 'the connection is closed after the answer');
    }
    // Nothing of them reached a solver.
    const m = await metrics(d);
    assert.equal(m[`nashgrid_solve_duration_seconds_count{route="${MATRIX}"}`] ?? 0, 0);
    assert.equal(m[`nashgrid_http_requests_total{route="${MATRIX}",status="400"}`], cases.length);
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

test('a transfer coding other than chunked answers 501 at once instead of holding the connection', async () => {
  const d = await startDaemon(['--connection-timeout', '30']);
  try {
    for (const te of ['gzip, chunked', 'identity', 'deflate']) {
      const x = await exchange(d.port, `${POST_HEAD}Transfer-Encoding: ${te}\r\n\r\n0\r\n\r\n`);
      assert.ok(x.closed && x.ms < 2000, `answered and closed within 2 s, not at the 30 s idle timeout (${x.ms} ms)`);
      const rs = parseResponses(x.text);
      assert.equal(rs.length, 1, x.text);
      assertProblem(rs[0], 501, new RegExp(`Transfer-Encoding '${te}' is not supported`));
      assert.equal(JSON.parse(rs[0].body).type, 'tag:nashgrid,2026:problem/not-implemented');
    }
    // Plain chunked still works, and keeps the connection for the next request.
    const game = '{"payoffs":[[2,0],[0,1]]}';
    const x = await exchange(d.port, `${POST_HEAD}Transfer-Encoding: chunked\r\n\r\n` +
      `${game.length.toString(16)}\r\n${game}\r\n0\r\n\r\n${HEALTHZ}`, 1000);
    const rs = parseResponses(x.text);
    assert.equal(rs.length, 2, x.text);
    assert.equal(rs[0].status, 200);
    assert.ok(Math.abs(JSON.parse(rs[0].body).value - 2 / 3) < 1e-12);
    assert.equal(rs[1].status, 200);
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

test('Host: missing in HTTP/1.1 or repeated is a 400; absolute-form targets are served by their path', async () => {
  const d = await startDaemon();
  try {
    let rs = parseResponses((await exchange(d.port, 'GET /healthz HTTP/1.1\r\n\r\n')).text);
    assertProblem(rs[0], 400, /needs a Host header/);
    rs = parseResponses((await exchange(d.port, 'GET /healthz HTTP/1.1\r\nHost: a\r\nHost: b\r\n\r\n')).text);
    assertProblem(rs[0], 400, /2 Host headers/);
    // HTTP/1.0 needs none.
    rs = parseResponses((await exchange(d.port, 'GET /healthz HTTP/1.0\r\n\r\n')).text);
    assert.equal(rs[0].status, 200);
    assert.deepEqual(JSON.parse(rs[0].body), { status: 'ok' });
    rs = parseResponses((await exchange(d.port,
      `GET http://127.0.0.1:${d.port}/healthz HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n`)).text);
    assert.equal(rs[0].status, 200);
    assert.deepEqual(JSON.parse(rs[0].body), { status: 'ok' });
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

test('a 413 reaches a client that sends its whole too-large body before reading', async () => {
  const d = await startDaemon(['--max-body', '100000']);
  try {
    // 6 MB written at once, as urllib does: the answer is queued after the head, and the
    // daemon must keep reading (and discarding) so that closing does not reset the connection.
    for (let i = 0; i < 5; i++) {
      const size = 6 << 20;
      const x = await exchange(d.port, [`${POST_HEAD}Content-Length: ${size}\r\n\r\n`,
        Buffer.alloc(size, 0x20)], 8000);
      const rs = parseResponses(x.text);
      assert.equal(rs.length, 1, `attempt ${i}: ${x.error} ${JSON.stringify(x.text.slice(0, 200))}`);
      assertProblem(rs[0], 413, new RegExp(`the body has ${size} bytes; this server accepts at most 100000`));
      assert.equal(rs[0].headers.connection, 'close');
      assert.ok(x.closed);
    }
    // A GET with a body over the limit is answered too, not dropped.
    const x = await exchange(d.port, [`GET /healthz HTTP/1.1\r\nHost: x\r\nContent-Length: 2000000\r\n\r\n`,
      Buffer.alloc(2000000, 0x20)], 8000);
    assertProblem(parseResponses(x.text)[0], 413, /2000000 bytes/);
    const chunked = await exchange(d.port, [`GET /healthz HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n`,
      `30d40\r\n${' '.repeat(200000)}\r\n0\r\n\r\n`], 8000);
    assertProblem(parseResponses(chunked.text)[0], 413, /200000 bytes; this server accepts at most 100000/);
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

test('small traps: a NUL in a path is no name end, a bare +json is no JSON type', async () => {
  const d = await startDaemon();
  try {
    const r = await request(d.base, 'GET', '/v1/examples/city%00.json');
    assert.equal(r.status, 404);
    assert.match(r.body.detail, /no example named "city%00.json"/);
    assert.equal((await request(d.base, 'GET', '/v1/examples/city')).status, 200);
    for (const ct of ['+json', 'application/+json', '/+json']) {
      const x = await request(d.base, 'POST', MATRIX, {
        headers: { 'Content-Type': ct }, body: '{"payoffs":[[1]]}' });
      assert.equal(x.status, 415, ct);
    }
    const ok = await request(d.base, 'POST', MATRIX, {
      headers: { 'Content-Type': 'application/merge-patch+json' }, body: '{"payoffs":[[1]]}' });
    assert.equal(ok.status, 200);
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

test('NASHGRID_TOKEN_FILE set but empty refuses to start', () => {
  const r = spawnSync(NASHGRIDD, ['--port', '0'], {
    encoding: 'utf8', timeout: 5000, env: { ...process.env, NASHGRID_TOKEN_FILE: '' } });
  assert.equal(r.status, 2, r.stderr);
  assert.match(r.stderr, /^nashgridd: NASHGRID_TOKEN_FILE is set but empty/);
});

test('SIGHUP is ignored, SIGUSR1 logs a status line, SIGQUIT drains like SIGTERM', async () => {
  const d = await startDaemon();
  d.child.kill('SIGHUP');
  d.child.kill('SIGUSR1');
  await sleep(200);
  assert.equal((await request(d.base, 'GET', '/healthz')).status, 200, 'alive after SIGHUP');
  const status = d.logs.find((l) => l.event === 'status');
  assert.ok(status, 'a status line after SIGUSR1');
  assert.equal(status.solves_in_flight, 0);
  d.child.kill('SIGQUIT');
  const [code] = await new Promise((resolve) => d.child.on('close', (...a) => resolve(a)));
  assert.equal(code, 0);
  assert.equal(sanitizerReport(d.logs), '');
  assert.ok(d.logs.some((l) => l.event === 'shutdown' && l.signal === 3));
});

test('a solve outliving --shutdown-grace is answered 503 and the exit status is 3', async () => {
  const d = await startDaemon(['--workers', '1', '--shutdown-grace', '0.3', ...BIG_BODIES]);
  const body = JSON.stringify({ payoffs: randomMatrix(500, 500, 3), solver: { time_limit_s: 60 } });
  const answer = request(d.base, 'POST', MATRIX, { headers: { 'Content-Type': 'application/json' }, body });
  await waitMetrics(d, (m) => m.nashgrid_solves_in_flight === 1, 'the solve to start');
  const t0 = Date.now();
  d.child.kill('SIGTERM');
  const r = await answer;
  assert.equal(r.status, 503, r.text.slice(0, 200));
  assert.match(r.body.detail, /outlived its grace period/);
  assert.equal(r.headers.get('retry-after'), '1');
  assert.ok(Date.now() - t0 < 5000);
  const [code] = await new Promise((resolve) => d.child.on('close', (...a) => resolve(a)));
  assert.equal(code, 3);
  assert.equal(sanitizerReport(d.logs), '', 'no sanitizer report (leaks included) at the cut-off exit');
  const stopped = d.logs.find((l) => l.event === 'stopped');
  assert.deepEqual([stopped.drained, stopped.cut_off], [false, 1]);
});

// A stable descriptor of n states (x_i' = -x_i + v), every one a power state of its own
// subsystem: its analysis is O(n^3).
function diagonalNetwork(n) {
  return {
    descriptor: {
      states: Array.from({ length: n }, (_, i) => ({ name: `x${i}`, subsystem: `S${i % 8}`,
        infrastructure: 'power', cost_weight: 1 })),
      E: Array(n).fill(1),
      A: Array.from({ length: n }, (_, i) => Array.from({ length: n }, (_, j) => (i === j ? -1 : 0))),
    },
  };
}

test('deadlines count from arrival: the analysis is refused when it cannot fit, for every endpoint', async () => {
  const d = await startDaemon(['--max-time-limit', '0.05', ...BIG_BODIES]);
  try {
    const network = diagonalNetwork(512);
    const json = { 'Content-Type': 'application/json' };
    // The details come from the estimate checked before the analysis (which would otherwise run
    // for 0.3 s here and seconds under ASan): nothing was analysed.
    const solve = await request(d.base, 'POST', '/v1/solve', { headers: json,
      body: JSON.stringify({ network, game: { max_attacked_states: 1 }, solver: { time_limit_s: 0.001 } }) });
    assert.equal(solve.status, 422, solve.text.slice(0, 300));
    assert.equal(solve.body.errors[0].pointer, '/solver/time_limit_s');
    // ng_model_analysis_estimate_s: 3.3e-9 x (0.6 x 512^3 + 512^3 / 40 + 1032 x 512), about
    // 0.28 s, more than the 1 ms limit.
    assert.match(solve.body.detail, /the analysis of this model \(512 states\) would take about 0\.28 s/);
    assert.match(solve.body.detail, /\/v1\/jobs/);
    // /v1/models/assemble has no limit of its own: --max-time-limit bounds it.
    const assemble = await request(d.base, 'POST', '/v1/models/assemble', { headers: json,
      body: JSON.stringify({ network }) });
    assert.equal(assemble.status, 422, assemble.text.slice(0, 300));
    assert.match(assemble.body.detail, /the analysis of this model \(512 states\)/);
    // Within the limit the same endpoint answers.
    const small = await request(d.base, 'POST', '/v1/models/assemble', { headers: json,
      body: JSON.stringify({ network: diagonalNetwork(4) }) });
    assert.equal(small.status, 200, small.text.slice(0, 300));
    assert.equal(small.body.model.states, 4);
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

test('a matrix game whose body took longer than its time limit to arrive answers 504', async () => {
  const d = await startDaemon();
  try {
    const body = '{"payoffs":[[2,0],[0,1]],"solver":{"time_limit_s":0.3}}';
    // The head at once, the body in two halves 0.6 s apart: the limit passes while it arrives.
    const x = await exchange(d.port, `${POST_HEAD}Content-Length: ${body.length}\r\n\r\n${body.slice(0, 10)}`, 300);
    assert.equal(x.text, '', 'nothing answered before the body');
    const s = net.connect(d.port, '127.0.0.1');
    await new Promise((r) => s.on('connect', r));
    const chunks = [];
    s.on('data', (c) => chunks.push(c));
    s.write(`${POST_HEAD}Content-Length: ${body.length}\r\n\r\n${body.slice(0, 10)}`);
    await sleep(600);
    s.write(body.slice(10));
    for (let i = 0; i < 100 && !Buffer.concat(chunks).toString().includes('}]}'); i++) await sleep(20);
    s.destroy();
    const [r] = parseResponses(Buffer.concat(chunks).toString());
    assertProblem(r, 504, /the time limit of 0\.3 s passed while the request was read/);
    assert.equal(JSON.parse(r.body).errors[0].pointer, '/solver/time_limit_s');
    // Sent at once, the same request is solved.
    const [ok] = parseResponses((await exchange(d.port,
      `${POST_HEAD}Content-Length: ${body.length}\r\nConnection: close\r\n\r\n${body}`)).text);
    assert.equal(ok.status, 200);
    assert.ok(Math.abs(JSON.parse(ok.body).value - 2 / 3) < 1e-12);
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

// Opens a connection that sends the request line of a POST and then one header line every
// periodMs, never finishing its head (a slowloris); resolves to {socket, closed: Promise of
// {text, ms}} once connected.
function trickle(port, periodMs) {
  return new Promise((resolve, reject) => {
    const s = net.connect(port, '127.0.0.1');
    const chunks = [];
    const t0 = Date.now();
    let timer;
    const closed = new Promise((done) => s.on('close', () => {
      clearInterval(timer);
      done({ text: Buffer.concat(chunks).toString(), ms: Date.now() - t0 });
    }));
    s.on('data', (c) => chunks.push(c));
    s.on('error', () => {});
    s.on('connect', () => {
      s.write(`POST ${MATRIX} HTTP/1.1\r\nHost: x\r\n`);
      let i = 0;
      timer = setInterval(() => s.write(`X-Slow-${i++}: y\r\n`), periodMs);
      resolve({ socket: s, closed });
    });
    s.once('error', reject);
  });
}

test('slow heads get 408 by --header-timeout, and probes still answer while they hold every slot', async () => {
  const d = await startDaemon(['--max-connections', '20', '--header-timeout', '1.5',
    '--connection-timeout', '30']);
  try {
    const slow = [];
    for (let i = 0; i < 20; i++) slow.push(await trickle(d.port, 200));
    await sleep(300);
    // Every configured slot is held (each connection sends a line every 0.2 s, so it is never
    // idle); the reserve answers the probes, and only them.
    const t0 = Date.now();
    const health = await request(d.base, 'GET', '/healthz', { timeoutMs: 1000 });
    assert.equal(health.status, 200);
    assert.equal((await request(d.base, 'GET', '/readyz', { timeoutMs: 1000 })).status, 200);
    assert.ok(Date.now() - t0 < 1000, `probes answered in ${Date.now() - t0} ms`);
    const refused = await request(d.base, 'POST', MATRIX, { headers: { 'Content-Type': 'application/json' },
      body: '{"payoffs":[[1]]}', timeoutMs: 1000 });
    assert.equal(refused.status, 503);
    assert.match(refused.body.detail, /serve \/healthz and \/readyz only/);
    // At 1.5 s (checked every 0.1 s) each slow head is answered 408 and closed; one that fell in
    // the reserve (the harness's own kept-alive connection holds a slot) at the reserve's 2 s.
    for (const { closed } of slow) {
      const { text, ms } = await closed;
      assert.ok(ms >= 1400 && ms < 4500, `closed after ${ms} ms with a 1.5 s head deadline`);
      const [r] = parseResponses(text);
      assertProblem(r, 408, /head did not arrive within (1\.5|2) s \(--header-timeout\)/);
      assert.equal(JSON.parse(r.body).type, 'tag:nashgrid,2026:problem/request-timeout');
    }
    // The slots are free again: a solve goes through on a configured slot.
    const ok = await request(d.base, 'POST', MATRIX, { headers: { 'Content-Type': 'application/json' },
      body: '{"payoffs":[[2,0],[0,1]]}' });
    assert.equal(ok.status, 200);
    const m = await metrics(d);
    assert.equal(m[`nashgrid_http_requests_total{route="${MATRIX}",status="408"}`], 20);
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

test('a body slower than --min-body-rate gets 408 once --header-timeout has passed', async () => {
  const d = await startDaemon(['--header-timeout', '1', '--min-body-rate', '1000']);
  try {
    const body = JSON.stringify({ payoffs: [[2, 0], [0, 1]], pad: ' '.repeat(4000) });
    const s = net.connect(d.port, '127.0.0.1');
    await new Promise((r) => s.on('connect', r));
    const chunks = [];
    const t0 = Date.now();
    s.on('data', (c) => chunks.push(c));
    s.on('error', () => {});
    const closed = new Promise((r) => s.on('close', () => r(Date.now() - t0)));
    s.write(`${POST_HEAD}Content-Length: ${body.length}\r\n\r\n`);
    // 50 bytes every 0.1 s: 500 bytes/s, half the minimum.
    let sent = 0;
    const timer = setInterval(() => {
      if (sent < body.length) s.write(body.slice(sent, (sent += 50)));
    }, 100);
    const ms = await closed;
    clearInterval(timer);
    // At t seconds 500 t bytes are in, 1000 (t - 1) asked for: short from t = 2 s on.
    assert.ok(ms >= 1900 && ms < 5000, `closed after ${ms} ms`);
    const [r] = parseResponses(Buffer.concat(chunks).toString());
    assertProblem(r, 408, /slower than 1000 bytes per second \(--min-body-rate\) after 1 s/);
    await waitMetrics(d, (m) => m[`nashgrid_http_requests_total{route="${MATRIX}",status="408"}`] === 1,
      'the 408 to be counted');
    assert.equal((await metrics(d))[`nashgrid_solve_duration_seconds_count{route="${MATRIX}"}`] ?? 0, 0);
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

// Checks that text holds exactly one response, complete: one status line and header block, a body
// of exactly its Content-Length, and nothing after it.
function assertOneResponse(text, what) {
  assert.equal(text.match(/HTTP\/1\.[01] \d{3} /g)?.length ?? 0, 1, `one status line: ${what}`);
  const end = text.indexOf('\r\n\r\n');
  assert.ok(end > 0, what);
  const [r] = parseResponses(text);
  assert.equal(Buffer.byteLength(r.body, 'latin1'), Number(r.headers['content-length']), what);
  assert.equal(text.length, end + 4 + Number(r.headers['content-length']), `nothing more: ${what}`);
  return r;
}

// Heads libmicrohttpd would answer itself, in HTML, were they not refused first by the door:
// [raw, status, detail, route counted].
function faultyHeads() {
  const long = 'a'.repeat(40000);
  return [
      [`${POST_HEAD}Content-Length: -1\r\n\r\n`, 400, /Content-Length '-1' is not a length/, MATRIX],
      [`${POST_HEAD}Content-Length: 5, 5\r\n\r\n`, 400, /Content-Length '5, 5'/, MATRIX],
      [`${POST_HEAD}Content-Length: +25\r\n\r\n`, 400, /Content-Length '\+25'/, MATRIX],
      [`${POST_HEAD}Content-Length: 0x19\r\n\r\n`, 400, /Content-Length '0x19'/, MATRIX],
      [`${POST_HEAD}Content-Length: abc\r\n\r\n`, 400, /Content-Length 'abc'/, MATRIX],
      [`${POST_HEAD}Content-Length: 99999999999999999999\r\n\r\n`, 413, /past 2\^63/, MATRIX],
      [`${POST_HEAD}X-No-Colon\r\n\r\n`, 400, /must read 'Name: value'/, MATRIX],
      [`${POST_HEAD}X-Folded: a\r\n b\r\n\r\n`, 400, /obs-fold/, MATRIX],
      [`GET /${long} HTTP/1.1\r\nHost: x\r\n\r\n`, 414, /target has more than 8192 bytes/, 'unmatched'],
      [`GET /healthz HTTP/1.1\r\nHost: x\r\nX-Big: ${long}\r\n\r\n`, 431, /more than 16384 bytes/, '/healthz'],
      ['GET /healthz HTTP/2.5\r\nHost: x\r\n\r\n', 505, /HTTP\/2\.5 is not supported/, '/healthz'],
      ['GET /healthz HTTP/2.0\r\nHost: x\r\n\r\n', 505, /HTTP\/2\.0 is not supported/, '/healthz'],
      ['GET /healthz FOO/1.0\r\nHost: x\r\n\r\n', 505, /'FOO\/1\.0' is not HTTP/, '/healthz'],
      ['GET /healthz HTTP/1\r\nHost: x\r\n\r\n', 400, /HTTP\/<digit>\.<digit>/, '/healthz'],
      ['GET\r\n\r\n', 400, /must read 'METHOD target HTTP\/1\.1'/, 'unmatched'],
      // Past libmicrohttpd's own 64 KiB of connection memory, where it answered 431 itself.
      [`GET /healthz HTTP/1.1\r\nHost: x\r\nX-Big: ${'c'.repeat(70000)}\r\n\r\n`, 431,
        /more than 16384 bytes/, '/healthz'],
      [`${POST_HEAD}Content-Length: 5\r\nTransfer-Encoding: chunked\r\n\r\n`, 400,
        /both Content-Length and Transfer-Encoding/, MATRIX],
  ];
}

// No answer came from libmicrohttpd's own refusals (logged from its messages).
function assertNoLibraryAnswers(d) {
  const lib = d.logs.filter((l) => l.event === 'libmicrohttpd' && /response code/.test(l.message));
  assert.deepEqual(lib, []);
}

test('every head the library would refuse itself is one problem+json, logged and counted', async () => {
  const d = await startDaemon();
  try {
    const cases = faultyHeads();
    const counted = {};
    for (const [raw, status, why, route] of cases) {
      const x = await exchange(d.port, raw);
      assert.ok(x.closed, `closed after the refusal: ${raw.slice(0, 60)}`);
      const r = assertOneResponse(x.text, raw.slice(0, 60));
      assertProblem(r, status, why);
      assert.match(r.headers['x-request-id'], /^[0-9a-f]{16}$/);
      const key = `nashgrid_http_requests_total{route="${route}",status="${status}"}`;
      counted[key] = (counted[key] ?? 0) + 1;
    }
    const m = await metrics(d);
    for (const [key, n] of Object.entries(counted)) assert.equal(m[key], n, key);
    const lines = d.logs.filter((l) => l.event === 'request' && l.status >= 400);
    assert.deepEqual(lines.map((l) => l.status).sort(), cases.map((c) => c[1]).sort());
    // A sound head still goes through the door untouched, on a connection kept alive.
    const ok = await exchange(d.port, [HEALTHZ, HEALTHZ], 500);
    assert.deepEqual(parseResponses(ok.text).map((r) => r.status), [200, 200]);
    assertNoLibraryAnswers(d);
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

test('on a kept-alive connection, pipelined or not, a faulty head is refused after the answers before it', async () => {
  const d = await startDaemon();
  try {
    const game = '{"payoffs":[[2,0],[0,1]]}';
    const solve = `${POST_HEAD}Content-Length: ${game.length}\r\n\r\n${game}`;
    const counted = {};
    for (const [raw, status, why, route] of faultyHeads()) {
      // After an answered request (a pause between them), and pipelined behind a solve and a
      // probe in one write: the earlier answers come first, whole, then the refusal, then the end.
      for (const sent of [[HEALTHZ, 300, raw], [solve + HEALTHZ + raw]]) {
        const x = await exchange(d.port, sent);
        const what = `${sent.length > 1 ? 'kept alive' : 'pipelined'}: ${raw.slice(0, 50)}`;
        assert.ok(x.closed, `closed after the refusal (${what})`);
        const rs = parseResponses(x.text);
        const first = sent.length > 1 ? [200] : [200, 200];
        assert.deepEqual(rs.map((r) => r.status), [...first, status], what);
        assert.equal(x.text.match(/HTTP\/1\.1 \d{3} /g).length, first.length + 1, what);
        if (sent.length === 1) assert.ok(Math.abs(JSON.parse(rs[0].body).value - 2 / 3) < 1e-12);
        const last = rs[rs.length - 1];
        assertProblem(last, status, why);
        assert.equal(last.headers.connection, 'close');
        assert.equal(x.text.length, x.text.lastIndexOf('\r\n\r\n') + 4 + last.body.length, what);
        const key = `nashgrid_http_requests_total{route="${route}",status="${status}"}`;
        counted[key] = (counted[key] ?? 0) + 1;
      }
    }
    const m = await metrics(d);
    for (const [key, n] of Object.entries(counted)) assert.equal(m[key], n, key);
    assertNoLibraryAnswers(d);
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

test('a hundred pipelined requests, HEAD among them, are answered in order before a faulty one', async () => {
  const d = await startDaemon();
  try {
    const head = 'HEAD /healthz HTTP/1.1\r\nHost: x\r\n\r\n';
    // Past the 64 requests the door matches answers to at once: the rest wait their turn.
    const many = [];
    for (let i = 0; i < 100; i++) many.push(i % 10 === 3 ? head : HEALTHZ);
    const bad = 'GET /healthz HTTP/2.0\r\nHost: x\r\n\r\n';
    const x = await exchange(d.port, many.join('') + bad, 8000);
    assert.ok(x.closed, 'closed after the refusal');
    // HEAD answers carry a Content-Length but no body: parse them by hand.
    const statuses = [];
    let rest = x.text;
    for (let i = 0; i < 101 && rest.startsWith('HTTP/1.1 '); i++) {
      const end = rest.indexOf('\r\n\r\n');
      statuses.push(Number(rest.slice(9, 12)));
      const n = i < 100 && many[i] === head ? 0 : Number(/content-length: (\d+)/i.exec(rest.slice(0, end))[1]);
      rest = rest.slice(end + 4 + n);
    }
    assert.equal(rest, '');
    assert.deepEqual(statuses, [...Array(100).fill(200), 505]);
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

test('a later head of a kept-alive connection that comes too slowly gets 408 after the first answer', async () => {
  const d = await startDaemon(['--header-timeout', '1', '--connection-timeout', '30']);
  try {
    const slowly = [HEALTHZ, 200, 'GET /healthz HTTP/1.1\r\n'];
    for (let i = 0; i < 12; i++) slowly.push(250, `X-Slow-${i}: y\r\n`);
    const x = await exchange(d.port, slowly, 6000);
    assert.ok(x.closed && x.ms < 4000, `closed after ${x.ms} ms with a 1 s head deadline`);
    const rs = parseResponses(x.text);
    assert.deepEqual(rs.map((r) => r.status), [200, 408]);
    assertProblem(rs[1], 408, /head did not arrive within 1 s \(--header-timeout\)/);
    const m = await metrics(d);
    assert.equal(m['nashgrid_http_requests_total{route="/healthz",status="408"}'], 1);
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

test('a malformed chunked body is refused 400 by the door, first or kept alive, and ends the connection', async () => {
  const d = await startDaemon();
  try {
    const head = `${POST_HEAD}Transfer-Encoding: chunked\r\n\r\n`;
    const game = '{"payoffs":[[2,0],[0,1]]}';
    const n = game.length.toString(16);
    const cases = [
      [`${n}\n${game}\r\n0\r\n\r\n`, /CRLF|line/i],
      [`zz\r\n${game}\r\n0\r\n\r\n`, /hexadecimal|hex/i],
      [`${n}\r\n${game}XX0\r\n\r\n`, /CRLF/],
      [`${'0'.repeat(15)}1${n}\r\n${game}\r\n0\r\n\r\n`, /too large|15|digits/i],
      [`${n};${'e'.repeat(5000)}\r\n${game}\r\n0\r\n\r\n`, /longer than 4096/],
      [`${n}\r\n${game}\r\n0\r\nX-Trailer no colon\r\n\r\n`, /trailer|Name: value|colon/i],
    ];
    for (const [body, why] of cases) {
      for (const sent of [[head + body + HEALTHZ], [HEALTHZ, 300, head, 100, body, HEALTHZ]]) {
        const x = await exchange(d.port, sent);
        const what = `${sent.length > 1 ? 'kept alive' : 'first'}: ${JSON.stringify(body.slice(0, 40))}`;
        assert.ok(x.closed, `closed (${what})`);
        const rs = parseResponses(x.text);
        const first = sent.length > 1 ? [200] : [];
        assert.deepEqual(rs.map((r) => r.status), [...first, 400], what);
        assert.equal(x.text.match(/HTTP\/1\.1 \d{3} /g).length, first.length + 1, what);
        assertProblem(rs[rs.length - 1], 400, why);
      }
    }
    // A sound chunked body with extensions and a trailer is read, and the connection goes on.
    const x = await exchange(d.port, `${head}${n};a=b\r\n${game}\r\n0\r\nX-T: 1\r\n\r\n${HEALTHZ}`, 1000);
    const rs = parseResponses(x.text);
    assert.deepEqual(rs.map((r) => r.status), [200, 200], x.text.slice(0, 300));
    assert.ok(Math.abs(JSON.parse(rs[0].body).value - 2 / 3) < 1e-12);
    assertNoLibraryAnswers(d);
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

test('past every slot the door stops accepting: a new connection waits, then is served', async () => {
  const d = await startDaemon(['--max-connections', '2', '--probe-reserve', '0',
    '--connection-timeout', '3']);
  try {
    // The harness's readiness probe holds a kept-alive slot until the idle timeout closes it.
    await sleep(3500);
    const holders = [];
    for (let i = 0; i < 2; i++) {
      const s = net.connect(d.port, '127.0.0.1');
      s.on('error', () => {});
      await new Promise((r) => s.on('connect', r));
      holders.push(s);
    }
    await sleep(300);
    const t0 = Date.now();
    const s = net.connect(d.port, '127.0.0.1');
    s.on('error', () => {});
    s.on('connect', () => s.write(HEALTHZ));
    const first = new Promise((r) => s.once('data', (c) => r({ ms: Date.now() - t0, text: c.toString() })));
    await sleep(800);
    holders[0].destroy(); // a slot frees: the waiting connection is accepted and answered
    const { ms, text } = await first;
    assert.match(text, /^HTTP\/1\.1 200 /);
    assert.ok(ms >= 750 && ms < 3000, `answered after ${ms} ms (a slot freed at 800 ms)`);
    s.destroy();
    holders[1].destroy();
  } finally {
    assert.equal(await d.stop(), 0);
  }
});
