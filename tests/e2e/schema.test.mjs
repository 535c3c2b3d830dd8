// schema.test.mjs: the contract checks themselves: they accept what conforms, refuse what does not,
// and every request the project ships (examples/, accepted API cases) conforms to openapi.yaml.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, readdirSync } from 'node:fs';
import path from 'node:path';

import { REPO_ROOT as root, ROUTE_OF as routeOf } from './harness.mjs';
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
  const dir = path.join(root, 'tests', 'api', 'cases');
  let checked = 0;
  for (const name of readdirSync(dir).sort()) {
    const c = JSON.parse(readFileSync(path.join(dir, name), 'utf8'));
    if (c.status !== 200 || !c.request || !(c.endpoint in routeOf)) continue;
    assert.deepEqual(checkRequest('POST', routeOf[c.endpoint], c.request), [], name);
    checked++;
  }
  assert.ok(checked >= 20, `only ${checked} accepted cases found`);
});
