// auth.test.mjs: optional bearer-token access control: 401 problem+json with a Bearer challenge
// without or with a wrong token, 200 with the right one, the probes always open, /metrics
// protected unless --metrics-public, the token file winning over NASHGRID_TOKEN, and the CLI
// untouched by any of it.
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { after, before, test } from 'node:test';

import { NASHGRID, NASHGRIDD, get, post, startDaemon } from './harness.mjs';

const MATRIX = '/v1/matrix-games/solve';
const TOKEN = 'n4shgrid-Test.token_0123456789~+/=';
const GAME = { payoffs: [[2, 0], [0, 1]] }; // value 2/3
const bearer = (t) => ({ Authorization: `Bearer ${t}` });

let dir;
let tokenFile;
let d;
before(async () => {
  dir = mkdtempSync(path.join(tmpdir(), 'nashgrid-auth-'));
  tokenFile = path.join(dir, 'token');
  // A trailing newline, as editors and `echo` write it, is not part of the token.
  writeFileSync(tokenFile, `${TOKEN}\n`, { mode: 0o600 });
  d = await startDaemon(['--token-file', tokenFile]);
});
after(async () => {
  if (d) assert.equal(await d.stop(), 0);
  rmSync(dir, { recursive: true, force: true });
});

function assertUnauthorized(r, wrongToken) {
  assert.equal(r.status, 401, r.text);
  assert.match(r.headers.get('content-type'), /^application\/problem\+json/);
  assert.equal(r.body.type, 'tag:nashgrid,2026:problem/unauthorized');
  assert.equal(r.body.title, 'Unauthorized');
  assert.equal(r.body.status, 401);
  assert.match(r.body.detail, /bearer/i);
  const challenge = r.headers.get('www-authenticate');
  assert.match(challenge, /^Bearer realm="nashgrid"/);
  if (wrongToken) assert.match(challenge, /error="invalid_token"/);
  else assert.doesNotMatch(challenge, /error=/);
}

test('the listening line says a token from the file is required', () => {
  const l = d.logs.find((x) => x.event === 'listening');
  assert.equal(l.token, 'file');
  assert.equal(l.metrics_public, false);
  assert.ok(!JSON.stringify(d.logs).includes(TOKEN), 'the token is never logged');
});

test('a solve without a token answers 401 with a Bearer challenge', async () => {
  assertUnauthorized(await post(d.base, MATRIX, GAME), false);
  // Another scheme is no token either.
  assertUnauthorized(await post(d.base, MATRIX, GAME, { Authorization: `Basic ${TOKEN}` }), false);
});

test('a wrong, truncated or extended token answers 401 invalid_token', async () => {
  for (const t of ['wrong', TOKEN.slice(0, -1), `${TOKEN}x`, TOKEN.toUpperCase(), `${TOKEN} x`])
    assertUnauthorized(await post(d.base, MATRIX, GAME, bearer(t)), true);
});

test('the right token solves [[2,0],[0,1]] to 2/3', async () => {
  const r = await post(d.base, MATRIX, GAME, bearer(TOKEN));
  assert.equal(r.status, 200, r.text);
  assert.ok(Math.abs(r.body.value - 2 / 3) < 1e-12, `value ${r.body.value}`);
  // The scheme is case-insensitive and extra spaces are allowed (RFC 7235).
  const lower = await post(d.base, MATRIX, GAME, { Authorization: `bearer   ${TOKEN}` });
  assert.equal(lower.status, 200, lower.text);
});

test('healthz and readyz stay open; version, openapi and metrics need the token', async () => {
  assert.equal((await get(d.base, '/healthz')).status, 200);
  assert.equal((await get(d.base, '/readyz')).status, 200);
  for (const p of ['/version', '/openapi.json', '/metrics', '/v1/examples']) {
    assertUnauthorized(await get(d.base, p), false);
    const ok = await get(d.base, p, bearer(TOKEN));
    assert.equal(ok.status, 200, `${p}: ${ok.text.slice(0, 200)}`);
  }
  // An unknown route reveals nothing without the token.
  const r = await fetch(`${d.base}/v2/secret`);
  assert.equal(r.status, 401);
  const withToken = await fetch(`${d.base}/v2/secret`, { headers: bearer(TOKEN) });
  assert.equal(withToken.status, 404);
});

test('a CORS preflight is answered without the token (browsers send none)', async () => {
  const r = await fetch(d.base + MATRIX, {
    method: 'OPTIONS',
    headers: { Origin: 'http://dashboard.example', 'Access-Control-Request-Method': 'POST' },
  });
  assert.equal(r.status, 204);
  assert.match(r.headers.get('access-control-allow-headers'), /Authorization/);
});

test('401s are counted in the metrics by route', async () => {
  await post(d.base, MATRIX, GAME);
  await new Promise((res) => setTimeout(res, 50));
  const m = await get(d.base, '/metrics', bearer(TOKEN));
  assert.match(m.text, /nashgrid_http_requests_total\{route="\/v1\/matrix-games\/solve",status="401"\} [1-9]/);
});

test('--metrics-public opens /metrics only; NASHGRID_TOKEN applies when no file is given', async () => {
  const e = await startDaemon(['--metrics-public'], { NASHGRID_TOKEN: 'from-env' });
  try {
    const l = e.logs.find((x) => x.event === 'listening');
    assert.equal(l.token, 'environment');
    assert.equal(l.metrics_public, true);
    assert.equal((await get(e.base, '/metrics')).status, 200);
    assertUnauthorized(await get(e.base, '/version'), false);
    assert.equal((await get(e.base, '/version', bearer('from-env'))).status, 200);
  } finally {
    assert.equal(await e.stop(), 0);
  }
});

test('the token file wins over NASHGRID_TOKEN', async () => {
  const e = await startDaemon(['--token-file', tokenFile], { NASHGRID_TOKEN: 'from-env' });
  try {
    assertUnauthorized(await post(e.base, MATRIX, GAME, bearer('from-env')), true);
    assert.equal((await post(e.base, MATRIX, GAME, bearer(TOKEN))).status, 200);
  } finally {
    assert.equal(await e.stop(), 0);
  }
});

test('without a token every route is open (the default)', async () => {
  const e = await startDaemon([], { NASHGRID_TOKEN: '' });
  try {
    assert.equal(e.logs.find((x) => x.event === 'listening').token, 'none');
    assert.equal((await post(e.base, MATRIX, GAME)).status, 200);
    assert.equal((await get(e.base, '/metrics')).status, 200);
  } finally {
    assert.equal(await e.stop(), 0);
  }
});

test('a missing, empty or malformed token file refuses to start', () => {
  const empty = path.join(dir, 'empty');
  const spaced = path.join(dir, 'spaced');
  writeFileSync(empty, '\n');
  writeFileSync(spaced, 'two words\n');
  for (const [file, why] of [
    [path.join(dir, 'absent'), /No such file/],
    [empty, /empty/],
    [spaced, /visible ASCII/],
  ]) {
    const r = spawnSync(NASHGRIDD, ['--port', '0', '--token-file', file], {
      encoding: 'utf8',
      timeout: 5000,
    });
    assert.equal(r.status, 2, r.stderr);
    assert.match(r.stderr, /^nashgridd: --token-file/);
    assert.match(r.stderr, why);
  }
});

test('--healthcheck needs no token; the CLI is unaffected by NASHGRID_TOKEN', () => {
  const hc = spawnSync(NASHGRIDD, ['--healthcheck', '--port', String(d.port)]);
  assert.equal(hc.status, 0);
  const cli = spawnSync(NASHGRID, ['matrix', '-'], {
    input: JSON.stringify(GAME),
    encoding: 'utf8',
    env: { ...process.env, NASHGRID_TOKEN: 'irrelevant' },
  });
  assert.equal(cli.status, 0, cli.stderr);
  assert.ok(Math.abs(JSON.parse(cli.stdout).value - 2 / 3) < 1e-12);
});
