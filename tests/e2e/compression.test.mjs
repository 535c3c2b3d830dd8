// compression.test.mjs: request bodies with Content-Encoding gzip or deflate (zlib), decoded by the
// daemon as they stream in: the same answers as the plain bodies, the body limit applied to the
// decompressed size (a decompression bomb answers 413 without being inflated), corrupt and
// truncated streams 400, unsupported codings 415 with Accept-Encoding, and keep-alive connections
// that carry compressed and plain requests one after the other.
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import http from 'node:http';
import net from 'node:net';
import path from 'node:path';
import { after, before, test } from 'node:test';
import { deflateRawSync, deflateSync, gzipSync } from 'node:zlib';

import {
  NASHGRIDD, REPO_ROOT, ROUTE_OF, derefSchema, get, metrics, request, startDaemon,
} from './harness.mjs';

const SOLVE = '/v1/solve';
const CITY = readFileSync(path.join(REPO_ROOT, 'examples', 'solve-city.json'));
const MIB = 1 << 20;

// The daemon with the default body limit (8 MiB), and one limited to 1 MiB.
let d;
let small;
before(async () => {
  [d, small] = await Promise.all([startDaemon(), startDaemon(['--max-body', String(MIB)])]);
});
after(async () => {
  const codes = await Promise.all([d.stop(), small.stop()]);
  assert.deepEqual(codes, [0, 0]);
});

// POSTs bytes (a Buffer, or an array of Buffers sent as separate chunks) with the given
// Content-Encoding (none when null).
function send(daemon, body, coding, opts = {}) {
  const headers = { 'Content-Type': 'application/json' };
  if (coding !== null) headers['Content-Encoding'] = coding;
  return request(daemon.base, 'POST', SOLVE,
    { ...opts, body, headers: { ...headers, ...opts.headers } });
}

// The answer text with the solver's wall-clock time (the one member that differs between two
// solves of the same request) set to 0, everything else byte for byte.
// A POST that declares a body of `length` bytes and sends none: the daemon judges it by its
// Content-Length alone. (Sent whole, a refused body can race the 413: the daemon closes after
// answering, and on an idle machine the client's upload then fails with EPIPE first.)
function declareOnly(daemon, length) {
  return new Promise((resolve, reject) => {
    const s = net.connect(daemon.port, '127.0.0.1');
    const chunks = [];
    s.on('error', reject);
    s.on('data', (c) => chunks.push(c));
    s.on('end', () => {
      const raw = Buffer.concat(chunks).toString('utf8');
      const [head, ...rest] = raw.split('\r\n\r\n');
      const lines = head.split('\r\n');
      const fields = Object.fromEntries(lines.slice(1).map((l) => {
        const i = l.indexOf(':');
        return [l.slice(0, i).trim().toLowerCase(), l.slice(i + 1).trim()];
      }));
      const text = rest.join('\r\n\r\n');
      resolve({
        status: Number(lines[0].split(' ')[1]), text, body: JSON.parse(text),
        headers: { get: (name) => fields[name.toLowerCase()] ?? null },
      });
    });
    s.write(`POST ${SOLVE} HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n` +
      `Content-Length: ${length}\r\nConnection: close\r\n\r\n`);
  });
}

function sameSolve(text) {
  assert.equal(text.match(/"elapsed_ms":/g)?.length, 1, text.slice(0, 200));
  return text.replace(/"elapsed_ms":[-+0-9.eE]+/, '"elapsed_ms":0');
}

function assertProblem(r, status, detail) {
  assert.equal(r.status, status, r.text);
  assert.match(r.headers.get('content-type'), /^application\/problem\+json/);
  assert.equal(r.body.status, status);
  assert.match(r.body.detail, detail);
  assert.deepEqual(r.body.errors, [{ pointer: '', message: r.body.detail }]);
}

// The request log line of the answer r (by its X-Request-Id), once the daemon has written it.
async function logLine(daemon, r) {
  const id = r.headers.get('x-request-id');
  for (let i = 0; i < 100; i++) {
    const line = daemon.logs.find((l) => l.event === 'request' && l.id === id);
    if (line) return line;
    await new Promise((res) => setTimeout(res, 10));
  }
  assert.fail(`no log line for request ${id}`);
}

// 2 MiB of JSON (the city solve padded with spaces, which JSON allows after the value): over the
// 1 MiB limit, under the 8 MiB default, and compressed to a few KB.
const PADDED = Buffer.concat([CITY, Buffer.alloc(2 * MIB, ' ')]);

let plainAnswer;
test('a gzip body answers byte for byte what the same body sent plain answers', async () => {
  const plain = await send(d, CITY, null);
  assert.equal(plain.status, 200, plain.text);
  assert.equal(plain.body.certificate.exact, true);
  plainAnswer = sameSolve(plain.text);
  const gz = gzipSync(CITY);
  for (const coding of ['gzip', 'x-gzip', 'GZip', 'identity, gzip']) {
    const r = await send(d, gz, coding);
    assert.equal(r.status, 200, `${coding}: ${r.text}`);
    assert.equal(sameSolve(r.text), plainAnswer, coding);
  }
  // Sent in 40-byte chunks (chunked transfer encoding), split anywhere in the gzip stream.
  const parts = [];
  for (let i = 0; i < gz.length; i += 40) parts.push(gz.subarray(i, i + 40));
  const chunked = await send(d, parts, 'gzip');
  assert.equal(chunked.status, 200, chunked.text);
  assert.equal(sameSolve(chunked.text), plainAnswer);
  // identity, or no header, is the body as it is.
  const identity = await send(d, CITY, 'identity');
  assert.equal(sameSolve(identity.text), plainAnswer);
});

test('a deflate (zlib) body answers what the plain body answers; a raw deflate stream is 400',
  async () => {
    assert.ok(plainAnswer, 'the plain answer of the first test');
    const r = await send(d, deflateSync(CITY), 'deflate');
    assert.equal(r.status, 200, r.text);
    assert.equal(sameSolve(r.text), plainAnswer);
    // RFC 9110 §8.4.1.2: deflate is the zlib format; a bare deflate stream has no zlib header.
    assertProblem(await send(d, deflateRawSync(CITY), 'deflate'), 400,
      /^the deflate body is not a valid zlib stream: /);
  });

test('a gzip member after another decodes as their concatenation (RFC 1952 §2.2)', async () => {
  const half = CITY.length >> 1;
  const r = await send(d, Buffer.concat([gzipSync(CITY.subarray(0, half)),
    gzipSync(CITY.subarray(half))]), 'gzip');
  assert.equal(r.status, 200, r.text);
  assert.equal(sameSolve(r.text), plainAnswer);
});

test('a 2 MiB body, over the old 1 MiB default, is served under the 8 MiB default', async () => {
  const gz = gzipSync(PADDED);
  const [plain, compressed] = [await send(d, PADDED, null), await send(d, gz, 'gzip')];
  assert.equal(plain.status, 200, plain.text);
  assert.equal(sameSolve(plain.text), plainAnswer);
  assert.equal(sameSolve(compressed.text), plainAnswer);
  // 8 MiB + 1 decoded byte is one too many, named in the detail.
  const over = gzipSync(Buffer.concat([CITY, Buffer.alloc(8 * MIB + 1 - CITY.length, ' ')]));
  assertProblem(await send(d, over, 'gzip'), 413,
    /^the gzip body decompresses to more than the limit of 8388608 bytes$/);
  const exact = gzipSync(Buffer.concat([CITY, Buffer.alloc(8 * MIB - CITY.length, ' ')]));
  assert.equal((await send(d, exact, 'gzip')).status, 200, 'exactly 8 MiB decoded is taken');
});

test('2 MiB of JSON gzipped to a few KB answers 413 at once under a 1 MiB limit', async () => {
  const gz = gzipSync(PADDED);
  assert.ok(gz.length < 16 * 1024, `${gz.length} bytes compressed`);
  const before_ = await metrics(small);
  const t0 = Date.now();
  const r = await send(small, gz, 'gzip');
  const ms = Date.now() - t0;
  assertProblem(r, 413, /^the gzip body decompresses to more than the limit of 1048576 bytes$/);
  assert.ok(ms < 2000, `answered in ${ms} ms`);
  // The same bytes plain are refused by their size alone.
  assertProblem(await declareOnly(small, PADDED.length), 413, /1048576/);
  // The daemon keeps serving: the city solve is answered as before.
  const next = await send(small, gzipSync(CITY), 'gzip');
  assert.equal(next.status, 200, next.text);
  assert.equal(sameSolve(next.text), plainAnswer);
  // Logged and counted as any 413.
  const line = await logLine(small, r);
  assert.equal(line.status, 413);
  assert.equal(line.route, SOLVE);
  const key = `nashgrid_http_requests_total{route="${SOLVE}",status="413"}`;
  assert.equal((await metrics(small))[key] - (before_[key] ?? 0), 2);
});

// Peak resident memory of a process in bytes (VmHWM of /proc/PID/status).
function peakRss(pid) {
  const m = readFileSync(`/proc/${pid}/status`, 'utf8').match(/^VmHWM:\s+(\d+) kB$/m);
  assert.ok(m, 'VmHWM in /proc/PID/status');
  return Number(m[1]) * 1024;
}

test('a decompression bomb is not inflated past the limit: memory stays bounded', async () => {
  // 64 MiB of spaces gzip to about 64 KB, under the 1 MiB limit as sent: if the daemon
  // inflated or kept it all, its peak memory would grow by 64 MiB.
  const gz = gzipSync(Buffer.alloc(64 * MIB, ' '), { level: 9 });
  assert.ok(gz.length < 128 * 1024, `${gz.length} bytes compressed`);
  const peak0 = peakRss(small.child.pid);
  const t0 = Date.now();
  const r = await send(small, gz, 'gzip');
  const ms = Date.now() - t0;
  assertProblem(r, 413, /decompresses to more than the limit of 1048576 bytes/);
  const grown = peakRss(small.child.pid) - peak0;
  assert.ok(grown < 32 * MIB, `peak memory grew by ${grown} bytes`);
  assert.ok(ms < 5000, `answered in ${ms} ms`);
  assert.equal((await send(small, CITY, null)).status, 200);
});

test('a corrupt or truncated gzip or deflate body answers 400 naming the fault', async () => {
  const before_ = await metrics(d);
  const gz = gzipSync(CITY);
  const cases = [
    // JSON sent as if it were gzip.
    [CITY, 'gzip', /^the gzip body is not a valid gzip stream: incorrect header check$/],
    // The CRC-32 and size trailer cut off (RFC 1952 §2.3).
    [gz.subarray(0, gz.length - 8), 'gzip',
      new RegExp(`^the gzip body is truncated: its ${gz.length - 8} bytes end before`)],
    // Nothing at all.
    [Buffer.alloc(0), 'gzip', /^the gzip body is truncated: its 0 bytes end before/],
    // One byte of the CRC-32 changed: the data decode, the check fails.
    [Buffer.concat([gz.subarray(0, gz.length - 8), Buffer.from([gz[gz.length - 8] ^ 0xff]),
      gz.subarray(gz.length - 7)]), 'gzip',
    /^the gzip body is not a valid gzip stream: incorrect data check$/],
    // A zlib stream with bytes after its end (only gzip may hold several members).
    [Buffer.concat([deflateSync(CITY), Buffer.from('{}')]), 'deflate',
      /^the deflate body has bytes after the end of its zlib stream$/],
    // Bytes after a gzip member that are not another member.
    [Buffer.concat([gz, Buffer.from('{}')]), 'gzip', /^the gzip body is not a valid gzip stream: /],
  ];
  for (const [body, coding, detail] of cases)
    assertProblem(await send(d, body, coding), 400, detail);
  const line = await logLine(d, await send(d, CITY, 'gzip'));
  assert.equal(line.status, 400);
  const key = `nashgrid_http_requests_total{route="${SOLVE}",status="400"}`;
  assert.equal((await metrics(d))[key] - (before_[key] ?? 0), cases.length + 1);
});

test('an unsupported coding, or several, answers 415 with Accept-Encoding', async () => {
  const before_ = await metrics(d);
  const gz = gzipSync(CITY);
  const cases = [
    ['br', /^the content coding 'br' is not supported; /],
    ['compress', /'compress' is not supported/],
    ['gzip, br', /'br' is not supported/],
    ['gzip, gzip', /^the body names 2 content codings; this server undoes one/],
    ['deflate, gzip', /names 2 content codings/],
  ];
  for (const [coding, detail] of cases) {
    const r = await send(d, gz, coding);
    assertProblem(r, 415, detail);
    assert.equal(r.headers.get('accept-encoding'), 'gzip, deflate', coding);
  }
  // The field given twice is one list (RFC 9110 §5.3): gzip then br.
  const twice = await send(d, gz, null, { headers: { 'Content-Encoding': ['gzip', 'br'] } });
  assertProblem(twice, 415, /'br' is not supported/);
  const line = await logLine(d, twice);
  assert.equal(line.status, 415);
  const key = `nashgrid_http_requests_total{route="${SOLVE}",status="415"}`;
  assert.equal((await metrics(d))[key] - (before_[key] ?? 0), cases.length + 1);
});

test('one keep-alive connection carries compressed, refused and plain bodies in turn', async () => {
  const agent = new http.Agent({ keepAlive: true, maxSockets: 1 });
  try {
    const opts = { agent };
    const first = await send(d, gzipSync(CITY), 'gzip', opts);
    const corrupt = await send(d, gzipSync(CITY).subarray(0, 100), 'gzip', opts);
    const plain = await send(d, CITY, null, opts);
    const deflated = await send(d, deflateSync(CITY), 'deflate', opts);
    assert.equal(first.status, 200, first.text);
    assertProblem(corrupt, 400, /truncated/);
    assert.equal(plain.status, 200, plain.text);
    assert.equal(deflated.status, 200, deflated.text);
    for (const r of [first, plain, deflated]) assert.equal(sameSolve(r.text), plainAnswer);
    // All over one connection: the refused body was read to its end, the connection kept.
    for (const r of [corrupt, plain, deflated]) assert.equal(r.localPort, first.localPort);
    // The same after a bomb (the 1 MiB daemon, a connection of its own).
    const bomb = await send(small, gzipSync(PADDED), 'gzip', opts);
    const after_ = await send(small, CITY, null, opts);
    assert.equal(bomb.status, 413);
    assert.equal(after_.status, 200, after_.text);
    assert.equal(after_.localPort, bomb.localPort);
    assert.notEqual(bomb.localPort, first.localPort);
  } finally {
    agent.destroy();
  }
});

test('a CORS preflight lets a browser send Content-Encoding', async () => {
  const r = await request(d.base, 'OPTIONS', SOLVE, {
    headers: { Origin: 'http://dashboard.example', 'Access-Control-Request-Method': 'POST',
      'Access-Control-Request-Headers': 'content-type, content-encoding' },
  });
  assert.equal(r.status, 204);
  const allowed = r.headers.get('access-control-allow-headers').toLowerCase().split(/,\s*/);
  assert.ok(allowed.includes('content-encoding'), allowed.join(', '));
});

test('--help and the served OpenAPI document state the coding and the 8 MiB default', async () => {
  const help = spawnSync(NASHGRIDD, ['--help'], { encoding: 'utf8' });
  assert.match(help.stdout, /--max-body .*decompressed \(8388608\)/);
  const doc = (await get(d.base, '/openapi.json')).body;
  assert.match(doc.info.description, /Content-Encoding: gzip/);
  for (const route of Object.values(ROUTE_OF)) {
    const op = doc.paths[route].post;
    const params = (op.parameters ?? []).map((p) => derefSchema(doc, p));
    const coding = params.find((p) => p.in === 'header' && p.name === 'Content-Encoding');
    assert.ok(coding, `${route}: Content-Encoding parameter`);
    assert.deepEqual(coding.schema.enum, ['gzip', 'x-gzip', 'deflate', 'identity']);
    assert.ok(derefSchema(doc, op.responses['413']), `${route}: 413`);
    const refused = derefSchema(doc, op.responses['415']);
    assert.ok(refused.headers['Accept-Encoding'], `${route}: 415 with Accept-Encoding`);
  }
});
