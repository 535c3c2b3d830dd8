// endpoints.test.mjs: the happy path of every model endpoint on the embedded city examples, with
// values checked against independent references: the certificate brackets, probability sums,
// budgets, one /v1/solve per sweep value, and the CLI's answer for the same body; a descriptor
// network solved against its closed form, and refused at /game/window_s once its damages overflow.
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { after, before, test } from 'node:test';

import { NASHGRID, UNSTABLE, get, post, startDaemon } from './harness.mjs';

let d;
before(async () => {
  d = await startDaemon(['--workers', '2']);
});
after(async () => {
  assert.equal(await d.stop(), 0);
});

const sum = (xs) => xs.reduce((a, b) => a + b, 0);
const close = (a, b, tol = 1e-9) => Math.abs(a - b) <= tol * Math.max(1, Math.abs(a), Math.abs(b));

async function example(name) {
  const r = await get(d.base, `/v1/examples/${name}`);
  assert.equal(r.status, 200, r.text);
  return r.body;
}

test('examples are listed and fetched by name; an unknown name is 404', async () => {
  const r = await get(d.base, '/v1/examples');
  assert.equal(r.status, 200);
  const names = r.body.examples.map((e) => e.name);
  for (const n of ['city', 'solve-city', 'simulate-city', 'assemble-city']) assert.ok(names.includes(n));
  for (const e of r.body.examples) assert.equal(typeof e.description, 'string');
  const city = await example('city');
  assert.equal(typeof city, 'object');
  const missing = await get(d.base, '/v1/examples/no-such-example');
  assert.equal(missing.status, 404);
  assert.equal(missing.body.status, 404);
  assert.match(missing.headers.get('content-type'), /^application\/problem\+json/);
});

test('assemble gives a square descriptor of the city with 12 differential states', async () => {
  const r = await post(d.base, '/v1/models/assemble', await example('assemble-city'));
  assert.equal(r.status, 200, r.text);
  const n = r.body.states.length;
  assert.equal(r.body.E.length, n);
  assert.equal(r.body.A.length, n);
  for (const row of r.body.A) assert.equal(row.length, n);
  // Paper Sec. V: 4 generators (delta, omega), 2 gas storages, 2 water tanks.
  assert.equal(r.body.E.filter((e) => e !== 0).length, 12);
  assert.equal(r.body.states.filter((s) => s.attackable).length, 12);
  assert.equal(r.body.subsystems.length, 6);
  const infra = new Set(r.body.states.map((s) => s.infrastructure));
  assert.deepEqual([...infra].sort(), ['gas', 'power', 'water']);
});

test('solve on the city returns a certified equilibrium within the budget', async () => {
  const req = await example('solve-city');
  const r = await post(d.base, '/v1/solve', req);
  assert.equal(r.status, 200, r.text);
  const { value, certificate: c, attacker, defender } = r.body;
  assert.ok(c.lower <= value + 1e-9 * Math.abs(value) && value <= c.upper + 1e-9 * Math.abs(value));
  assert.ok(c.gap <= 1e-9 * Math.max(1, Math.abs(value)), `gap ${c.gap}`);
  assert.ok(close(sum(attacker.strategies.map((s) => s.probability)), 1));
  assert.ok(close(sum(defender.strategies.map((s) => s.probability)), 1));
  const K = req.game.max_attacked_states;
  for (const s of attacker.strategies) assert.ok(s.states.length <= K);
  const B = req.game.connections;
  for (const s of defender.strategies) assert.ok(sum(Object.values(s.allocation)) <= B);
  // Marginals are the attacker mixture's: sum of marginals = expected number of attacked states.
  const expected = sum(attacker.strategies.map((s) => s.probability * s.states.length));
  assert.ok(close(sum(attacker.marginals.map((m) => m.probability)), expected, 1e-7));
  assert.equal(r.body.model.stable, true);

  const cli = spawnSync(NASHGRID, ['solve', '-'], { input: JSON.stringify(req), encoding: 'utf8' });
  assert.equal(cli.status, 0, cli.stderr);
  const a = JSON.parse(cli.stdout);
  delete a.solver.elapsed_ms;
  const b = structuredClone(r.body);
  delete b.solver.elapsed_ms;
  assert.deepEqual(a, b);
});

test('a sweep over connections equals one solve per value', async () => {
  const base = await example('solve-city');
  const B = base.game.connections;
  const values = [Math.round(B / 2), B];
  const r = await post(d.base, '/v1/sweeps', { base, vary: { field: 'game.connections', values } });
  assert.equal(r.status, 200, r.text);
  const results = r.body.results;
  assert.equal(results.length, values.length);
  for (let i = 0; i < values.length; i++) {
    const single = structuredClone(base);
    single.game.connections = values[i];
    const s = await post(d.base, '/v1/solve', single);
    assert.equal(s.status, 200, s.text);
    assert.ok(close(results[i].value, s.body.value), `${results[i].value} vs ${s.body.value}`);
  }
  // More connections detect sooner: the damage does not grow.
  assert.ok(results[1].value <= results[0].value * (1 + 1e-9));
});

test('simulate gives aligned time series of the cost deviation', async () => {
  const r = await post(d.base, '/v1/simulate', await example('simulate-city'));
  assert.equal(r.status, 200, r.text);
  const t = r.body.times_s;
  assert.ok(t.length >= 2);
  for (let i = 1; i < t.length; i++) assert.ok(t[i] > t[i - 1]);
  assert.equal(r.body.cost_deviation.length, t.length);
  for (const v of r.body.cost_deviation) assert.ok(Number.isFinite(v));
  for (const s of r.body.states) assert.equal(s.values.length, t.length);
});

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
