// tls.test.mjs: HTTPS terminated by the daemon's front door (GnuTLS): a CA and a server
// certificate made here with certtool, a round trip with node's https trusting only that CA (and
// the bearer token on top), plain HTTP on the TLS port answered 400, faulty later heads answered
// as problem+json over TLS, a client's close noticed during a solve, --healthcheck speaking TLS,
// and start-up refusals of incomplete or broken TLS settings.
import assert from 'node:assert/strict';
import { execFileSync, spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import tls from 'node:tls';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { after, before, test } from 'node:test';

import { CITY, NASHGRIDD, exchange, parseResponses, request, startDaemon } from './harness.mjs';

const MATRIX = '/v1/matrix-games/solve';
const TOKEN = 'tls-test-token';

let dir;
let files;
let ca;
let d;

// certtool (gnutls-bin): an ECDSA key, quiet and without the text dump.
function certtool(args) {
  execFileSync('certtool', [...args, '--no-text'], { stdio: ['ignore', 'ignore', 'pipe'] });
}

before(async () => {
  dir = mkdtempSync(path.join(tmpdir(), 'nashgrid-tls-'));
  const f = (name) => path.join(dir, name);
  files = {
    caKey: f('ca.key'), ca: f('ca.pem'), key: f('server.key'), cert: f('server.pem'),
    otherKey: f('other.key'), token: f('token'),
  };
  writeFileSync(f('ca.tmpl'), 'cn = "nashgrid test CA"\nca\ncert_signing_key\nexpiration_days = 2\n');
  writeFileSync(f('server.tmpl'),
    'cn = "127.0.0.1"\nip_address = "127.0.0.1"\ndns_name = "localhost"\ntls_www_server\n' +
    'signing_key\nencryption_key\nexpiration_days = 2\n');
  for (const k of [files.caKey, files.key, files.otherKey])
    certtool(['--generate-privkey', '--key-type', 'ecdsa', '--outfile', k]);
  certtool(['--generate-self-signed', '--load-privkey', files.caKey, '--template', f('ca.tmpl'),
    '--outfile', files.ca]);
  certtool(['--generate-certificate', '--load-privkey', files.key, '--load-ca-certificate',
    files.ca, '--load-ca-privkey', files.caKey, '--template', f('server.tmpl'), '--outfile',
    files.cert]);
  writeFileSync(files.token, TOKEN);
  ca = readFileSync(files.ca, 'utf8');
  d = await startDaemon(
    ['--tls-cert', files.cert, '--tls-key', files.key, '--token-file', files.token], {}, { ca });
});
after(async () => {
  if (d) assert.equal(await d.stop(), 0);
  rmSync(dir, { recursive: true, force: true });
});

test('the daemon listens with https and the health probe is open over TLS', async () => {
  assert.equal(d.logs.find((l) => l.event === 'listening').scheme, 'https');
  assert.match(d.base, /^https:/);
  const h = await request(d.base, 'GET', '/healthz', { ca });
  assert.equal(h.status, 200);
  assert.deepEqual(h.body, { status: 'ok' });
});

test('a matrix game solved over TLS with the token: value 2/3, strategies (1/3, 2/3)', async () => {
  const body = JSON.stringify({ payoffs: [[2, 0], [0, 1]] });
  const headers = { 'Content-Type': 'application/json', Authorization: `Bearer ${TOKEN}` };
  const r = await request(d.base, 'POST', MATRIX, { ca, headers, body });
  assert.equal(r.status, 200, r.text);
  assert.ok(Math.abs(r.body.value - 2 / 3) < 1e-12, `value ${r.body.value}`);
  const row = r.body.row_strategy.map((s) => (typeof s === 'number' ? s : s.probability));
  assert.ok(Math.abs(row[0] - 1 / 3) < 1e-12 && Math.abs(row[1] - 2 / 3) < 1e-12, `row ${row}`);
  const denied = await request(d.base, 'POST', MATRIX, {
    ca, headers: { 'Content-Type': 'application/json' }, body });
  assert.equal(denied.status, 401);
  assert.match(denied.headers.get('www-authenticate'), /^Bearer/);
});

test('TLS 1.2 and 1.3 are served with ALPN http/1.1; TLS 1.1 is refused', async () => {
  const hello = (opts) => new Promise((resolve) => {
    const s = tls.connect({ port: d.port, host: '127.0.0.1', ca, servername: 'localhost',
      ALPNProtocols: ['h2', 'http/1.1'], ...opts }, () => {
      resolve({ version: s.getProtocol(), alpn: s.alpnProtocol });
      s.end();
    });
    s.on('error', (e) => resolve({ error: e.code ?? e.message }));
  });
  for (const v of ['TLSv1.2', 'TLSv1.3']) {
    const h = await hello({ minVersion: v, maxVersion: v });
    assert.deepEqual(h, { version: v, alpn: 'http/1.1' }, v);
  }
  const old = await hello({ minVersion: 'TLSv1', maxVersion: 'TLSv1.1', ciphers: 'DEFAULT@SECLEVEL=0' });
  assert.ok(old.error, `TLS 1.1 refused: ${JSON.stringify(old)}`);
});

test('a client that does not trust the CA refuses the certificate', async () => {
  await assert.rejects(request(d.base, 'GET', '/healthz'), (e) =>
    /self[- ]signed|unable to (get|verify)|certificate/i.test(String(e.code) + e.message));
});

test('plain HTTP on the TLS port is answered 400 problem+json, in plain text', async () => {
  const x = await exchange(d.port, 'GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n', 4000);
  const rs = parseResponses(x.text);
  assert.deepEqual(rs.map((r) => r.status), [400], x.text);
  assert.equal(rs.rest, '');
  assert.equal(rs[0].headers['content-type'], 'application/problem+json');
  assert.match(JSON.parse(rs[0].body).detail, /serves HTTPS/);
  // The daemon still serves TLS afterwards.
  assert.equal((await request(d.base, 'GET', '/healthz', { ca })).status, 200);
});

test('over TLS a faulty later head of a kept-alive connection is the door\'s problem+json', async () => {
  const ok = 'GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n';
  for (const [bad, status, why] of [
    [`POST ${MATRIX} HTTP/1.1\r\nHost: x\r\nContent-Length: -1\r\n\r\n`, 400, /not a length/],
    [`GET /healthz HTTP/1.1\r\nHost: x\r\nX-Big: ${'b'.repeat(70000)}\r\n\r\n`, 431, /16384/],
    ['GET /healthz HTTP/2.0\r\nHost: x\r\n\r\n', 505, /HTTP\/2\.0 is not supported/],
    [`POST ${MATRIX} HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer ${TOKEN}\r\n` +
      'Transfer-Encoding: chunked\r\n\r\nzz\r\n', 400, /hex/i],
  ]) {
    for (const sent of [[ok, 200, bad], [ok + bad]]) {
      const x = await exchange(d.port, sent, 4000, { ca });
      const rs = parseResponses(x.text);
      assert.deepEqual(rs.map((r) => r.status), [200, status], x.text.slice(0, 200));
      assert.equal(rs.rest, '');
      const p = JSON.parse(rs[1].body);
      assert.equal(p.status, status);
      assert.match(p.detail, why);
    }
  }
  const lib = d.logs.filter((l) => l.event === 'libmicrohttpd' && /response code/.test(l.message));
  assert.deepEqual(lib, []);
});

test('a TLS client that closes during a solve is noticed: the solve stops', async () => {
  const gone0 = d.logs.filter((l) => l.event === 'client_gone').length;
  // The example city's joint game at K = 4 takes seconds: long enough to be cut off by the close.
  const game = JSON.stringify({ network: CITY.network,
    game: { ...CITY.game, max_attacked_states: 4, impact: 'joint' }, solver: { time_limit_s: 60 } });
  await new Promise((resolve) => {
    const s = tls.connect({ port: d.port, host: '127.0.0.1', ca, servername: 'localhost' }, () => {
      s.write(`POST /v1/solve HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer ${TOKEN}\r\n` +
        `Content-Type: application/json\r\nContent-Length: ${Buffer.byteLength(game)}\r\n\r\n${game}`);
      setTimeout(() => s.end(), 700); // close_notify, then FIN
    });
    s.on('error', () => {});
    s.on('data', () => {}); // read the answer (a 504 once the solve stops), then the close
    s.on('close', resolve);
  });
  const t0 = Date.now();
  while (d.logs.filter((l) => l.event === 'client_gone').length === gone0 && Date.now() - t0 < 10000)
    await new Promise((r) => setTimeout(r, 50));
  const gone = d.logs.filter((l) => l.event === 'client_gone').slice(gone0);
  assert.equal(gone.length, 1, 'the close was noticed');
  assert.ok(gone[0].after_ms < 5000, `${gone[0].after_ms}`);
});

test('--healthcheck speaks TLS when --tls-cert is set, and fails in plain text', () => {
  const tls = spawnSync(NASHGRIDD, ['--healthcheck', '--port', String(d.port), '--tls-cert',
    files.cert, '--tls-key', files.key], { timeout: 10000 });
  assert.equal(tls.status, 0);
  const env = { ...process.env, NASHGRID_TLS_CERT: files.cert, NASHGRID_TLS_KEY: files.key };
  const fromEnv = spawnSync(NASHGRIDD, ['--healthcheck', '--port', String(d.port)], {
    env, timeout: 10000 });
  assert.equal(fromEnv.status, 0, 'the container environment configures the probe too');
  const plain = spawnSync(NASHGRIDD, ['--healthcheck', '--port', String(d.port)], {
    timeout: 10000 });
  assert.equal(plain.status, 1);
});

test('incomplete or broken TLS settings refuse to start with the reason', () => {
  const junk = path.join(dir, 'junk.pem');
  writeFileSync(junk, 'not a certificate\n');
  for (const [args, status, why] of [
    [['--tls-cert', files.cert], 2, /--tls-cert is given without --tls-key/],
    [['--tls-key', files.key], 2, /--tls-key is given without --tls-cert/],
    [['--tls-cert', path.join(dir, 'absent.pem'), '--tls-key', files.key], 1,
      /absent\.pem: No such file/],
    [['--tls-cert', junk, '--tls-key', files.key], 1, /junk\.pem.*: .+/],
    [['--tls-cert', files.cert, '--tls-key', files.otherKey], 1, /do not match/],
  ]) {
    const r = spawnSync(NASHGRIDD, ['--port', '0', '--bind', '127.0.0.1', ...args], {
      encoding: 'utf8', timeout: 5000 });
    assert.equal(r.status, status, `${args.join(' ')}: ${r.stderr}`);
    assert.match(r.stderr, why, args.join(' '));
  }
});
