// review.test.mjs: the contract held field by field (every member an answer carries is declared in
// the served OpenAPI schema), /readyz while draining, duplicate keys and overflowing games answered
// at their pointers over HTTP and by the CLI, HEAD and query strings on routes, and metrics series
// bounded whatever paths clients invent.
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import net from 'node:net';
import { after, before, test } from 'node:test';

import { NASHGRID, get, parseMetrics, post, startDaemon } from './harness.mjs';

let d, doc;
before(async () => {
  d = await startDaemon(['--workers', '2']);
  doc = (await get(d.base, '/openapi.json')).body;
});
after(async () => {
  assert.equal(await d.stop(), 0, 'nashgridd exits 0 on SIGTERM');
});

// The schema a $ref names, followed until it is not a reference.
function deref(schema) {
  while (schema && schema.$ref) {
    schema = schema.$ref
      .replace(/^#\//, '')
      .split('/')
      .reduce((node, key) => node[key], doc);
  }
  return schema;
}

// Paths of members value carries that schema does not declare: objects with `properties` (and no
// additionalProperties schema) must not hold anything else; arrays and oneOf alternatives are
// followed (the alternative with the fewest undeclared members counts).
function undeclared(schema, value, path = '') {
  schema = deref(schema);
  if (!schema || value === null || typeof value !== 'object') return [];
  if (schema.oneOf || schema.anyOf) {
    const found = (schema.oneOf || schema.anyOf).map((s) => undeclared(s, value, path));
    return found.reduce((a, b) => (b.length < a.length ? b : a));
  }
  if (Array.isArray(value))
    return schema.items ? value.flatMap((v, i) => undeclared(schema.items, v, `${path}/${i}`)) : [];
  const out = [];
  for (const [key, v] of Object.entries(value)) {
    const p = `${path}/${key}`;
    if (schema.properties && key in schema.properties) out.push(...undeclared(schema.properties[key], v, p));
    else if (schema.additionalProperties && typeof schema.additionalProperties === 'object')
      out.push(...undeclared(schema.additionalProperties, v, p));
    else if (schema.properties) out.push(p);
  }
  for (const key of schema.required || []) if (!(key in value)) out.push(`${path}/${key} (required, missing)`);
  return out;
}

function schemaOf(path, method, status) {
  const op = doc.paths[path][method];
  const r = deref(op.responses[String(status)]);
  return Object.values(r.content)[0].schema;
}

test('every member of every answer is declared in the served OpenAPI schema', async () => {
  const city = (await get(d.base, '/v1/examples/solve-city')).body;
  const simulate = (await get(d.base, '/v1/examples/simulate-city')).body;
  const network = { example: 'city' };
  const nfg =
    'NFG 1 R "pennies" { "Row" "Column" } { { "heads" "tails" } { "heads" "tails" } }\n1 -1 -1 1 -1 1 1 -1\n';
  const cases = [
    ['/version', 'get', await get(d.base, '/version')],
    ['/healthz', 'get', await get(d.base, '/healthz')],
    ['/readyz', 'get', await get(d.base, '/readyz')],
    ['/v1/examples', 'get', await get(d.base, '/v1/examples')],
    ['/v1/solve', 'post', await post(d.base, '/v1/solve', city)],
    ['/v1/matrix-games/solve', 'post', await post(d.base, '/v1/matrix-games/solve', { nfg })],
    ['/v1/models/assemble', 'post', await post(d.base, '/v1/models/assemble', { network })],
    [
      '/v1/simulate',
      'post',
      await post(d.base, '/v1/simulate', { ...simulate, step_s: undefined, samples: 5 }),
    ],
    [
      '/v1/sweeps',
      'post',
      await post(d.base, '/v1/sweeps', {
        base: city,
        vary: { field: 'game.max_attacked_states', values: [1, 2] },
      }),
    ],
  ];
  for (const [path, method, r] of cases) {
    assert.equal(r.status, 200, `${path}: ${JSON.stringify(r.body).slice(0, 300)}`);
    assert.deepEqual(undeclared(schemaOf(path, method, 200), r.body), [], `${path} answers members its schema lacks`);
  }
  // The optional members the contract names are really sent where they apply.
  const solve = cases[4][2].body;
  assert.equal(typeof solve.value_percent, 'number');
  assert.equal(solve.game.targets, 12);
  assert.deepEqual(cases[5][2].body.row_labels, ['heads', 'tails']);
  assert.equal(cases[8][2].body.results[1].value_of_field, 2);
});

// Sends raw HTTP/1.1 requests on one kept-alive socket; resolves to the raw answers, split.
function rawExchange(port, requests, gapMs) {
  return new Promise((resolve, reject) => {
    const sock = net.connect(port, '127.0.0.1');
    let data = '';
    const sent = [];
    sock.on('data', (b) => {
      data += b.toString('latin1');
    });
    // A socket left open past the test would hold the run open: destroyed after 8 s at most.
    const timer = setTimeout(() => sock.destroy(), 8000);
    sock.on('error', (e) => {
      clearTimeout(timer);
      reject(e);
    });
    sock.on('close', () => {
      clearTimeout(timer);
      resolve({ data, sent });
    });
    sock.on('connect', async () => {
      for (const r of requests) {
        if (typeof r === 'function') await r();
        else {
          sock.write(r);
          sent.push(r);
        }
        await new Promise((res) => setTimeout(res, gapMs));
      }
    });
  });
}

test('/readyz answers 503 {status: draining} on a kept-alive connection during shutdown', async () => {
  const e = await startDaemon(['--workers', '1']);
  const long = {
    network: { example: 'city' },
    solver: { method: 'fictitious-play', tolerance: 1e-15, max_iterations: 1000000000, time_limit_s: 1 },
    report: { baselines: false },
  };
  const solving = post(e.base, '/v1/solve', long);
  await new Promise((r) => setTimeout(r, 200));
  const { data } = await rawExchange(
    e.port,
    [
      'GET /readyz HTTP/1.1\r\nHost: x\r\n\r\n',
      () => e.child.kill('SIGTERM'),
      'GET /readyz HTTP/1.1\r\nHost: x\r\n\r\n',
    ],
    300,
  );
  const bodies = data.split(/HTTP\/1\.1 /).slice(1);
  assert.equal(bodies.length, 2, data);
  assert.match(bodies[0], /^200 /);
  assert.match(bodies[1], /^503 /);
  assert.match(bodies[1], /Retry-After: 1/i);
  const body = JSON.parse(bodies[1].slice(bodies[1].indexOf('{')));
  assert.deepEqual(body, { status: 'draining' });
  const health = deref(doc.components.schemas.Health);
  assert.ok(health.properties.status.enum.includes(body.status), 'the 503 body is a Health');
  assert.equal((await solving).status, 200, 'the solve in flight finishes');
  assert.equal(await e.stop(), 0);
});

test('a duplicate key is a 400 at the pointer of the repeated member', async () => {
  const r = await post(
    d.base,
    '/v1/solve',
    '{"network": {"example": "city"}, "game": {"window_s": 1, "window_s": 2}}',
  );
  assert.equal(r.status, 400);
  assert.equal(r.body.errors[0].pointer, '/game/window_s');
  assert.match(r.body.detail, /duplicate/);
});

const UNSTABLE = {
  states: [
    { name: 'x1', subsystem: 'E1', infrastructure: 'power', cost_weight: 1 },
    { name: 'x2', subsystem: 'G1', infrastructure: 'gas', cost_weight: 1 },
  ],
  E: [1, 1],
  A: [
    [1, 0],
    [0, -1],
  ],
};

test('damages that overflow a double are a 422 at /game/window_s, not a value of 0', async () => {
  const ok = await post(d.base, '/v1/solve', {
    network: { descriptor: UNSTABLE },
    game: { window_s: 10, connections: 2 },
  });
  assert.equal(ok.status, 200);
  // x1' = x1 + 1 from rest over tau = 10 (one connection): D = e^10 - 1 - 10; x2 gives 1 - (1 - e^-10).
  const d1 = Math.exp(10) - 11, d2 = 10 - (1 - Math.exp(-10));
  assert.ok(Math.abs(ok.body.value - (d1 + d2)) <= 1e-9 * (d1 + d2), `value ${ok.body.value}`);
  const r = await post(d.base, '/v1/solve', {
    network: { descriptor: UNSTABLE },
    game: { window_s: 710, connections: 2 },
  });
  assert.equal(r.status, 422, JSON.stringify(r.body));
  assert.equal(r.body.errors[0].pointer, '/game/window_s');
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

test('HEAD and query strings reach their routes; trailing slashes do not', async () => {
  const head = await fetch(`${d.base}/healthz`, { method: 'HEAD' });
  assert.equal(head.status, 200);
  assert.equal(head.headers.get('content-type'), 'application/json');
  assert.equal(await head.text(), '');
  assert.equal((await fetch(`${d.base}/v1/solve`, { method: 'HEAD' })).status, 405);
  assert.equal((await fetch(`${d.base}/healthz?verbose=1`)).status, 200);
  const q = await post(d.base, '/v1/matrix-games/solve?trace=1', { payoffs: [[3]] });
  assert.equal(q.status, 200);
  assert.equal(q.body.value, 3);
  assert.equal((await fetch(`${d.base}/healthz/`)).status, 404);
});

test('invented paths add no metric series: they all count under route "unmatched"', async () => {
  for (let i = 0; i < 40; i++) await fetch(`${d.base}/probe-${i}-${'x'.repeat(i)}`);
  await fetch(`${d.base}/v1/examples/${'%C3%A9'.repeat(10)}`);
  const text = (await get(d.base, '/metrics')).text;
  const routes = new Set(
    [...text.matchAll(/nashgrid_http_requests_total\{route="([^"]*)"/g)].map((m) => m[1]),
  );
  for (const r of routes) assert.ok(!r.startsWith('/probe'), `route label ${r}`);
  assert.ok(routes.has('unmatched'));
  assert.ok(routes.size <= 13, [...routes].join(' '));
  const m = parseMetrics(text);
  assert.ok(m, 'metrics parse');
});
