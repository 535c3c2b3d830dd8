// import.test.mjs: POST /v1/models/import against a real daemon: MATPOWER files translated over
// HTTP with counts, provenance and the DC operating point checked against the file itself; the
// 2000-bus ACTIVSg case imported but refused for solving; solves on {"network": {"import": ...}};
// hostile files answered 422 with their line; the CLI printing the daemon's bytes; the README's
// import line working as written.
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { after, before, test } from 'node:test';

import {
  NASHGRID, REPO_ROOT as root, get, post, schemaOf, startDaemon, undeclared,
} from './harness.mjs';

const IMPORT = '/v1/models/import';
const POWER = path.join(root, 'tests', 'data', 'networks', 'power');
const text = (name) => readFileSync(path.join(POWER, name), 'utf8');
const matpower = (t) => ({ power: { format: 'matpower', text: t } });

// The rows of table `mpc.<name> = [` ... `];` of a MATPOWER text, each {line (1-based), cols}
// (numbers; a row is one line in these files).
function rows(t, name) {
  const lines = t.split('\n');
  const start = lines.findIndex((l) => l.startsWith(`mpc.${name} = [`));
  assert.ok(start >= 0, `no mpc.${name}`);
  const out = [];
  for (let i = start + 1; !lines[i].startsWith('];'); i++)
    out.push({ line: i + 1, cols: lines[i].trim().replace(/;$/, '').split(/\s+/).map(Number) });
  return out;
}

// What the case holds in service, counted from the file: buses of type 1-3, generators with
// GEN_STATUS > 0 at such buses, branches with BR_STATUS 1 between two of them (MATPOWER's rules).
function inService(t) {
  const bus = rows(t, 'bus').filter((r) => r.cols[1] !== 4);
  const live = new Set(bus.map((r) => r.cols[0]));
  const gen = rows(t, 'gen').filter((r) => r.cols[7] > 0 && live.has(r.cols[0]));
  const branch = rows(t, 'branch').filter(
    (r) => r.cols[10] !== 0 && live.has(r.cols[0]) && live.has(r.cols[1]));
  return { bus, gen, branch };
}

let d, doc, tmp;
before(async () => {
  // The default body limit (1 MiB) admits the 2000-bus case (about 790 KB as JSON).
  d = await startDaemon(['--workers', '2']);
  doc = (await get(d.base, '/openapi.json')).body;
  tmp = mkdtempSync(path.join(tmpdir(), 'ng-import-'));
});
after(async () => {
  rmSync(tmp, { recursive: true, force: true });
  assert.equal(await d.stop(), 0);
});

// Posts an import and checks that the answer declares nothing its schema lacks.
async function importOk(body) {
  const r = await post(d.base, IMPORT, body);
  assert.equal(r.status, 200, r.text.slice(0, 500));
  assert.match(r.headers.get('content-type'), /^application\/json/);
  assert.deepEqual(undeclared(doc, schemaOf(doc, IMPORT, 'post', 200), r.body), []);
  return r;
}

test('case14 imports with the counts, rows and DC power flow of its file', async () => {
  const t = text('case14.m');
  const { bus, gen, branch } = inService(t);
  const r = await importOk(matpower(t));
  const { components, model, sources, operating_point: op, warnings } = r.body;
  assert.equal(components.power.buses.length, bus.length);
  assert.equal(components.power.generators.length, gen.length);
  assert.equal(components.power.lines.length, branch.length);
  assert.deepEqual(components.power.buses.map((b) => b.id), bus.map((b) => `bus-${b.cols[0]}`));
  assert.equal(model.solvable, true);
  assert.equal(model.states, bus.length + 2 * gen.length);
  assert.equal(model.differential, 2 * gen.length);
  assert.equal(model.attackable, 2 * gen.length);
  assert.deepEqual(model.subsystems, [{ name: 'power-area-1', infrastructure: 'power' }]);
  assert.equal(typeof r.body.diagnostics, 'object');
  // every mpc.bus, mpc.gen and mpc.branch row is a source at its own line
  for (const [table, list] of [['bus', bus], ['gen', gen], ['branch', branch]]) {
    const found = sources.filter((s) => s.file === 'power' && s.table === table);
    assert.deepEqual(found.map((s) => s.line), list.map((row) => row.line), table);
  }
  // mpc.bus_name is read; the file has nothing else to warn about
  assert.deepEqual(warnings, []);
  // the DC power flow: the reference bus at its VA, every flow (theta_f - theta_t) / (x tap)
  // baseMVA, and at every other bus the flows out balance PG - PD - GS
  const theta = new Map(op.power.buses.map((b) => [Number(b.id), b.angle_rad]));
  assert.equal(theta.size, bus.length);
  const ref = bus.find((b) => b.cols[1] === 3);
  assert.ok(Math.abs(theta.get(ref.cols[0]) - (ref.cols[8] * Math.PI) / 180) < 1e-12);
  assert.equal(op.power.branches.length, branch.length);
  const net = new Map(bus.map((b) => [b.cols[0], -(b.cols[2] + b.cols[4])]));
  for (const g of gen) net.set(g.cols[0], net.get(g.cols[0]) + g.cols[1]);
  op.power.branches.forEach((f, i) => {
    const [from, to, , x, , , , , tap] = branch[i].cols;
    assert.deepEqual([f.from, f.to], [String(from), String(to)]);
    const expected = ((theta.get(from) - theta.get(to)) / (x * (tap || 1))) * 100;
    const tol = 1e-9 * Math.max(1, Math.abs(expected));
    assert.ok(Math.abs(f.flow_mw - expected) <= tol, `branch ${i + 1}: ${f.flow_mw} MW`);
    net.set(from, net.get(from) - f.flow_mw);
    net.set(to, net.get(to) + f.flow_mw);
  });
  for (const [id, left] of net)
    if (id !== ref.cols[0]) assert.ok(Math.abs(left) < 1e-9, `bus ${id} unbalanced by ${left} MW`);
});

test('the documented two-bus example imports as computed by hand', async () => {
  const examples = doc.paths[IMPORT].post.requestBody.content['application/json'].examples;
  const example = examples['two-bus'].value;
  const r = await importOk(example);
  // P2 = -50 MW = -0.5 pu over b = 1 / 0.1: theta2 = -0.05 rad, 50 MW from bus 1 to bus 2
  assert.deepEqual(r.body.operating_point.power.buses.map((b) => b.id), ['1', '2']);
  assert.ok(Math.abs(r.body.operating_point.power.buses[1].angle_rad + 0.05) < 1e-15);
  assert.ok(Math.abs(r.body.operating_point.power.branches[0].flow_mw - 50) < 1e-12);
  assert.equal(r.body.model.states, 4);
  assert.deepEqual(r.body.model.subsystems, [{ name: 'power', infrastructure: 'power' }]);
  // M = 2 H / (2 pi 60) with H = 5 s by default, each derived value listed with its rule
  const inertia = r.body.derived.find((x) => x.path === '/power/generators/0/inertia');
  assert.ok(Math.abs(inertia.value - 10 / (120 * Math.PI)) < 1e-17);
  assert.match(inertia.rule, /H by default/);
});

test('case_ACTIVSg2000 imports whole and its analysis fits a request\'s default time', async () => {
  const t = text('case_ACTIVSg2000.m');
  const { bus, gen, branch } = inService(t);
  const r = await importOk(matpower(t));
  assert.equal(r.body.components.power.buses.length, bus.length);
  assert.equal(r.body.components.power.generators.length, gen.length);
  assert.equal(r.body.components.power.lines.length, branch.length);
  assert.equal(r.body.model.states, bus.length + 2 * gen.length);
  // within the 8192-state limit, and its analysis (a sparse reduction of the 2000 bus angles, an
  // eigen decomposition over the 864 generator states) estimated within a request's default 10 s
  assert.ok(r.body.model.states <= r.body.model.max_states);
  assert.equal(r.body.model.max_states, 8192);
  assert.equal(r.body.model.solvable, true, JSON.stringify(r.body.model));
  // the areas of mpc.bus become the subsystems of the buses
  const areas = new Set(bus.map((b) => `power-area-${b.cols[6]}`));
  assert.deepEqual(new Set(r.body.components.power.buses.map((b) => b.subsystem)), areas);
  // mpc.gentype is not read, and the answer says so at its line
  const gentype = t.split('\n').findIndex((l) => l.startsWith('mpc.gentype')) + 1;
  assert.ok(r.body.warnings.some((w) => w.source === 'power' && w.line === gentype),
    JSON.stringify(r.body.warnings));
  // the analysis ran: every generator contributes its two differential states (the refusal of an
  // analysis that cannot fit is tested on a network that parses at once, in edge.test.mjs: here
  // the parsing alone can outlast a small limit under a sanitizer)
  assert.equal(r.body.model.differential, 2 * gen.length);
  assert.equal(r.body.model.algebraic, bus.length);
});

test('a solve on an imported case9 is exact and equals the solve on its components', async () => {
  const subsystems = { power: { by: 'parts', parts: 3 } };
  const network = { import: { ...matpower(text('case9.m')), subsystems } };
  const game = { max_attacked_states: 2, window_s: 5, connections: 6, allocation_quantum: 1 };
  const s = await post(d.base, '/v1/solve', { network, game });
  assert.equal(s.status, 200, s.text.slice(0, 300));
  assert.equal(s.body.certificate.exact, true);
  assert.equal(s.body.game.subsystems, 3);
  const im = await importOk(network.import);
  // METIS cuts the 6-bus ring with its 3 spurs into 3 parts of 3 buses across 3 lines, the least
  const part = new Map(im.body.components.power.buses.map((b) => [b.id, b.subsystem]));
  const sizes = [...part.values()].reduce((m, p) => m.set(p, (m.get(p) || 0) + 1), new Map());
  assert.deepEqual([...sizes.values()], [3, 3, 3]);
  const cut = im.body.components.power.lines.filter((l) => part.get(l.from) !== part.get(l.to));
  assert.equal(cut.length, 3);
  const c = await post(d.base, '/v1/solve', { network: { components: im.body.components }, game });
  assert.equal(c.status, 200, c.text.slice(0, 300));
  assert.equal(c.body.value, s.body.value);
  assert.equal(c.body.value_percent, s.body.value_percent);
});

test('a hostile file answers 422 problem+json naming its text and line', async () => {
  const lines = text('case14.m').split('\n');
  const at = lines.findIndex((l) => l.startsWith('mpc.branch = [')) + 3; // the third branch row
  lines[at] = lines[at].replace(/\t[0-9.]+;$/, '\t1e999;');
  const bad = lines.join('\n');
  const r = await post(d.base, IMPORT, matpower(bad));
  assert.equal(r.status, 422, r.text);
  assert.match(r.headers.get('content-type'), /^application\/problem\+json/);
  assert.deepEqual(r.body.errors.map((e) => [e.pointer, e.line]), [['/power/text', at + 1]]);
  assert.match(r.body.errors[0].message, new RegExp(`^line ${at + 1}: `));
  // inside another endpoint's network the pointer says where the import is
  const s = await post(d.base, '/v1/models/assemble', { network: { import: matpower(bad) } });
  assert.equal(s.status, 422, s.text);
  assert.deepEqual(s.body.errors.map((e) => [e.pointer, e.line]),
    [['/network/import/power/text', at + 1]]);
});

test('nashgrid import FILE prints the daemon\'s answer byte for byte', async () => {
  const good = path.join(tmp, 'case14.json'), bad = path.join(tmp, 'bad.json');
  writeFileSync(good, JSON.stringify(matpower(text('case14.m'))));
  writeFileSync(bad, JSON.stringify(matpower('mpc.baseMVA = 100;\nmpc.bus = [\n1 3 x;\n];\n')));
  for (const [file, status, code] of [[good, 200, 0], [bad, 422, 2]]) {
    const r = await post(d.base, IMPORT, readFileSync(file, 'utf8'));
    assert.equal(r.status, status, r.text.slice(0, 300));
    const c = spawnSync(NASHGRID, ['import', file], { encoding: 'utf8', maxBuffer: 1 << 26 });
    assert.equal(c.status, code, c.stderr);
    assert.equal(c.stdout, `${r.text}\n`, file);
  }
});

test('the README\'s import line answers case9 as documented', (t) => {
  const readme = readFileSync(path.join(root, 'README.md'), 'utf8').split('\n');
  const line = readme.find((l) => l.includes(`localhost:8080${IMPORT}`));
  assert.ok(line, 'README has no import line');
  if (spawnSync('jq', ['--version']).status !== 0) {
    t.skip('jq is not installed');
    return;
  }
  const cmd = line.replace('localhost:8080', `127.0.0.1:${d.port}`);
  const r = spawnSync('bash', ['-c', `set -o pipefail; ${cmd}`], { cwd: root, encoding: 'utf8' });
  assert.equal(r.status, 0, r.stderr);
  const body = JSON.parse(r.stdout);
  assert.equal(body.model.states, 15);
  assert.equal(body.components.power.generators.length, 3);
});
