// schema.test.mjs: the contract checks themselves: they accept what conforms, refuse what does not,
// and every request the project ships (examples/, accepted API cases) conforms to openapi.yaml;
// and the contract held field by field: every member a daemon's answer carries is declared in the
// schema it serves.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';

import {
  REPO_ROOT as root, ROUTE_OF as routeOf, get, loadCases, post, schemaOf, startDaemon, undeclared,
} from './harness.mjs';
import { checkAnswer, checkRequest } from './schema.mjs';

test('a conforming matrix-game answer passes and broken ones are caught', () => {
  const good = {
    value: 2 / 3,
    row_strategy: [1 / 3, 2 / 3],
    column_strategy: [1 / 3, 2 / 3],
    certificate: { lower: 2 / 3, upper: 2 / 3, gap: 0, exact: true },
    solver: { method: 'matrix-lp', iterations: 2, elapsed_ms: 0.1 },
  };
  assert.deepEqual(checkAnswer('POST', '/v1/matrix-games/solve', 200, 'application/json', good), []);
  const noCertificate = { ...good, certificate: undefined };
  assert.notDeepEqual(
    checkAnswer('POST', '/v1/matrix-games/solve', 200, 'application/json', noCertificate), []);
  const badProbability = { ...good, row_strategy: [1.5, -0.5] };
  assert.notDeepEqual(
    checkAnswer('POST', '/v1/matrix-games/solve', 200, 'application/json', badProbability), []);
  assert.notDeepEqual(checkAnswer('POST', '/v1/matrix-games/solve', 418, 'application/json', good), []);
  const problem = { type: 'about:blank', title: 'Bad Request', status: 400 };
  assert.deepEqual(
    checkAnswer('POST', '/v1/solve', 400, 'application/problem+json', problem), []);
  assert.notDeepEqual(
    checkAnswer('POST', '/v1/solve', 400, 'application/problem+json', { status: 400 }), []);
});

test('the shipped example requests conform to the request schemas', () => {
  for (const [file, route] of [
    ['solve-city.json', '/v1/solve'],
    ['simulate-city.json', '/v1/simulate'],
    ['assemble-city.json', '/v1/models/assemble'],
  ]) {
    const body = JSON.parse(readFileSync(path.join(root, 'examples', file), 'utf8'));
    assert.deepEqual(checkRequest('POST', route, body), [], file);
  }
  const city = JSON.parse(readFileSync(path.join(root, 'examples', 'city.json'), 'utf8'));
  assert.deepEqual(checkRequest('POST', '/v1/models/assemble', { network: city }), [], 'city.json');
});

test('every API case the service accepts (200) conforms to the request schema', () => {
  let checked = 0;
  for (const c of loadCases()) {
    if (c.status !== 200 || !c.request || !(c.endpoint in routeOf)) continue;
    assert.deepEqual(checkRequest('POST', routeOf[c.endpoint], c.request), [], c.name);
    checked++;
  }
  assert.ok(checked >= 20, `only ${checked} accepted cases found`);
});

test('every member of every answer is declared in the served OpenAPI schema', async () => {
  const d = await startDaemon(['--workers', '2']);
  try {
    const doc = (await get(d.base, '/openapi.json')).body;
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
      assert.deepEqual(undeclared(doc, schemaOf(doc, path, method, 200), r.body), [],
        `${path} answers members its schema lacks`);
    }
    // The optional members the contract names are really sent where they apply.
    const solve = cases[4][2].body;
    assert.equal(typeof solve.value_percent, 'number');
    assert.equal(solve.game.targets, 12);
    assert.deepEqual(cases[5][2].body.row_labels, ['heads', 'tails']);
    assert.equal(cases[8][2].body.results[1].value_of_field, 2);
  } finally {
    assert.equal(await d.stop(), 0, 'nashgridd exits 0 on SIGTERM');
  }
});
