// harness.mjs: starts a real nashgridd on an ephemeral loopback port, reads the port from its
// first log line, waits for /healthz, and stops it with SIGTERM (checking exit code 0, and that
// no sanitizer report, leaks included, appeared on its stderr).
import assert from 'node:assert/strict';
import { execFileSync, spawn } from 'node:child_process';
import { once } from 'node:events';
import { readFileSync, readdirSync } from 'node:fs';
import http from 'node:http';
import https from 'node:https';
import net from 'node:net';
import path from 'node:path';
import { createInterface } from 'node:readline';
import tls from 'node:tls';
import { fileURLToPath } from 'node:url';

import { assertConforms } from './schema.mjs';

export const NASHGRIDD = process.env.NASHGRIDD;
export const NASHGRID = process.env.NASHGRID;
// The repository root (README.md, examples/, tests/api/cases/).
export const REPO_ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
// The route of each POST endpoint by the name the data-driven API cases (tests/api/cases/*.json)
// give it, from the one endpoint table of the C side (api/wire.c) as `nashgrid endpoints` prints it.
if (!NASHGRID) throw new Error('set NASHGRID to the nashgrid binary (CTest does)');
export const ROUTE_OF = Object.freeze(Object.fromEntries(
  JSON.parse(execFileSync(NASHGRID, ['endpoints'], { encoding: 'utf8' })).endpoints
    .filter((e) => e.method === 'POST')
    .map((e) => [e.name, e.path])));
export const MATRIX = ROUTE_OF.matrix;
// The daemon flag letting the long matrix solves' bodies (a few MiB) through.
export const BIG_BODIES = Object.freeze(['--max-body', String(8 << 20)]);
// The paper-sized city (separable impact) as a /v1/solve request's network and game.
export const CITY = Object.freeze({ network: Object.freeze({ example: 'city' }),
  game: Object.freeze({ max_attacked_states: 5, window_s: 5, connections: 1200,
    allocation_quantum: 100 }) });

if (!NASHGRIDD) throw new Error('set NASHGRIDD to the nashgridd binary (CTest does)');

// Daemons still running when the test process exits (a test that failed before stop()).
const running = new Set();
process.on('exit', () => {
  for (const child of running) child.kill('SIGKILL');
});

// Lines of an ASan, LSan or UBSan report: any of them fails stop().
const SANITIZER_REPORT = /(ERROR|WARNING): (Address|Leak|Thread|Memory)Sanitizer|runtime error: |SUMMARY: \w+Sanitizer/;

// Starts the daemon with extra flags; resolves to {base, port, child, logs, stop()}. options.ca
// (a PEM string) is the CA to trust when the daemon serves HTTPS (--tls-cert): base is then
// https://127.0.0.1:PORT and the readiness wait goes through request() with that CA.
export async function startDaemon(args = [], env = {}, options = {}) {
  const child = spawn(NASHGRIDD, ['--port', '0', '--bind', '127.0.0.1', ...args], {
    stdio: ['ignore', 'ignore', 'pipe'],
    env: { ...process.env, ...env },
  });
  running.add(child);
  const logs = [];
  // 'close' comes after stderr has been read to its end, so an exit-time report is in logs.
  const exited = once(child, 'close').then((r) => {
    running.delete(child);
    return r;
  });
  const rl = createInterface({ input: child.stderr });
  const port = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error('no listening line within 10 s')), 10000);
    rl.on('line', (line) => {
      let rec = null;
      try {
        rec = JSON.parse(line);
      } catch {
        rec = { unparsed: line };
      }
      logs.push(rec);
      if (rec.event === 'listening') {
        clearTimeout(timer);
        resolve(rec.port);
      }
    });
    child.on('exit', (code) => reject(new Error(`nashgridd exited early with ${code}`)));
  });
  const scheme = logs.find((l) => l.event === 'listening').scheme === 'https' ? 'https' : 'http';
  const base = `${scheme}://127.0.0.1:${port}`;
  for (let i = 0; ; i++) {
    try {
      const r =
        scheme === 'https'
          ? await request(base, 'GET', '/healthz', { ca: options.ca })
          : await fetch(`${base}/healthz`);
      if (r.status === 200) break;
    } catch (e) {
      if (i > 100) throw e;
    }
    await new Promise((r) => setTimeout(r, 50));
  }
  let stopped = null;
  return {
    base,
    port,
    child,
    logs,
    // Sends SIGTERM and resolves to the exit code (null when killed by a signal); rejects with
    // the report when a sanitizer wrote one (a leak found at exit, say), whatever the code.
    stop() {
      if (!stopped) {
        child.kill('SIGTERM');
        stopped = exited.then(([code, signal]) => {
          const report = sanitizerReport(logs);
          if (report)
            throw new Error(`nashgridd (exit ${code ?? signal}) wrote a sanitizer report:\n${report}`);
          return code;
        });
      }
      return stopped;
    },
  };
}

// POSTs a JSON value (or a raw string) and resolves to {status, headers, body, text}.
export async function post(base, path, body, headers = {}) {
  const r = await fetch(base + path, {
    method: 'POST',
    headers: { 'Content-Type': 'application/json', ...headers },
    body: typeof body === 'string' ? body : JSON.stringify(body),
  });
  return answer('POST', path, r);
}

export async function get(base, path, headers = {}) {
  const r = await fetch(base + path, { headers });
  return answer('GET', path, r);
}

// Reads a fetch response into {status, headers, body, text}, after checking it against the
// OpenAPI document (schema.mjs): every answer the tests see must conform to the contract.
async function answer(method, path, r) {
  const text = await r.text();
  let json = null;
  try {
    json = JSON.parse(text);
  } catch {
    json = null;
  }
  const ct = r.headers.get('content-type') || '';
  if (ct.startsWith('application/json') || ct.startsWith('application/problem+json')) {
    if (json === null) throw new Error(`${method} ${path}: ${ct} body is not JSON: ${text}`);
  }
  assertConforms(method, path, r.status, ct, json);
  return { status: r.status, headers: r.headers, body: json, text };
}

// The stderr lines of a sanitizer report among a daemon's logs (with the 40 lines after the
// first), or '' when there is none.
export function sanitizerReport(logs) {
  const lines = logs.map((l) => (l.unparsed !== undefined ? l.unparsed : JSON.stringify(l)));
  const first = lines.findIndex((l) => SANITIZER_REPORT.test(l));
  return first < 0 ? '' : lines.slice(first, first + 40).join('\n');
}

// One request with node:http or node:https (for what fetch cannot do: a private CA, a body
// written by the test, a chosen connection). opts: {headers, body (string or Buffer, or an array
// of them written one by one, chunked), ca (PEM), agent (a keep-alive http.Agent; default none: a
// connection of its own), timeoutMs}. Resolves to {status, headers: {get(name)}, body (parsed JSON
// or null), text, localPort (the client side of the connection)}, checked against the OpenAPI
// document like post() and get().
export function request(base, method, path, opts = {}) {
  const url = new URL(path, base);
  const lib = url.protocol === 'https:' ? https : http;
  return new Promise((resolve, reject) => {
    const req = lib.request(
      url,
      { method, headers: opts.headers || {}, ca: opts.ca, agent: opts.agent ?? false },
      (res) => {
        const localPort = res.socket.localPort;
        const chunks = [];
        res.on('data', (c) => chunks.push(c));
        res.on('error', reject);
        res.on('end', () => {
          const text = Buffer.concat(chunks).toString('utf8');
          const headers = { get: (name) => res.headers[name.toLowerCase()] ?? null };
          let json = null;
          try {
            json = JSON.parse(text);
          } catch {
            json = null;
          }
          try {
            assertConforms(method, path, res.statusCode, headers.get('content-type') || '', json);
          } catch (e) {
            reject(e);
            return;
          }
          resolve({ status: res.statusCode, headers, body: json, text, localPort });
        });
      },
    );
    req.on('error', reject);
    if (opts.timeoutMs) req.setTimeout(opts.timeoutMs, () => req.destroy(new Error('timeout')));
    if (Array.isArray(opts.body)) {
      for (const part of opts.body) req.write(part);
      req.end();
    } else {
      req.end(opts.body);
    }
  });
}

// Parses Prometheus text into {"name{labels}": value}.
export function parseMetrics(text) {
  const out = {};
  for (const line of text.split('\n')) {
    if (!line || line.startsWith('#')) continue;
    const i = line.lastIndexOf(' ');
    out[line.slice(0, i)] = Number(line.slice(i + 1));
  }
  return out;
}

// A deterministic pseudo-random n x m payoff matrix (values in [0, 1), 3 decimals) for long
// solves.
export function randomMatrix(n, m, seed = 1) {
  let s = seed >>> 0;
  const next = () => {
    s = (Math.imul(s, 1664525) + 1013904223) >>> 0;
    return Math.round((s / 2 ** 32) * 1000) / 1000;
  };
  return Array.from({ length: n }, () => Array.from({ length: m }, next));
}

// Polls GET href on base every 20 ms until pred(job) holds; resolves to [job, every job seen].
export async function pollJob(base, href, pred, timeoutMs = 30000) {
  const seen = [];
  const t0 = Date.now();
  for (;;) {
    const r = await get(base, href);
    assert.equal(r.status, 200, r.text);
    seen.push(r.body);
    if (pred(r.body)) return [r.body, seen];
    if (Date.now() - t0 > timeoutMs) assert.fail(`job ${href} still ${r.body.status}`);
    await sleep(20);
  }
}

// Reads a Server-Sent Events stream to its end: resolves to {status, headers, events: [{id,
// event, data}]}.
export function readEvents(base, path) {
  return new Promise((resolve, reject) => {
    const req = http.get(new URL(path, base), (res) => {
      let text = '';
      res.setEncoding('utf8');
      res.on('data', (c) => (text += c));
      res.on('error', reject);
      res.on('end', () => {
        const events = text.split('\n\n').filter((b) => b.trim()).map((block) => {
          const e = {};
          for (const line of block.split('\n')) {
            const i = line.indexOf(': ');
            e[line.slice(0, i)] = line.slice(i + 2);
          }
          e.data = JSON.parse(e.data);
          return e;
        });
        resolve({ status: res.statusCode, headers: res.headers, events });
      });
    });
    req.on('error', reject);
  });
}

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// The daemon's /metrics, parsed (parseMetrics).
export async function metrics(d) {
  return parseMetrics((await get(d.base, '/metrics')).text);
}

// Polls /metrics every 10 ms until pred(m) holds and resolves to m; fails the test (assert.fail
// naming `what`) after timeoutMs.
export async function waitMetrics(d, pred, what, timeoutMs = 20000) {
  const t0 = Date.now();
  for (;;) {
    const m = await metrics(d);
    if (pred(m)) return m;
    if (Date.now() - t0 > timeoutMs) assert.fail(`timed out waiting for ${what}`);
    await sleep(10);
  }
}

// The node of an OpenAPI document (doc, as served at /openapi.json) that schema stands for: local
// $refs ('#/components/...') followed until a node that is not a reference.
export function derefSchema(doc, schema) {
  while (schema && schema.$ref) {
    schema = schema.$ref
      .replace(/^#\//, '')
      .split('/')
      .reduce((node, key) => node[key], doc);
  }
  return schema;
}

// Paths of members value carries that schema (a node of the served document doc) does not
// declare: objects with `properties` (and no additionalProperties schema) must not hold anything
// else; arrays and oneOf alternatives are followed (the alternative with the fewest undeclared
// members counts).
export function undeclared(doc, schema, value, path = '') {
  schema = derefSchema(doc, schema);
  if (!schema || value === null || typeof value !== 'object') return [];
  if (schema.oneOf || schema.anyOf) {
    const found = (schema.oneOf || schema.anyOf).map((s) => undeclared(doc, s, value, path));
    return found.reduce((a, b) => (b.length < a.length ? b : a));
  }
  if (Array.isArray(value))
    return schema.items
      ? value.flatMap((v, i) => undeclared(doc, schema.items, v, `${path}/${i}`))
      : [];
  const out = [];
  for (const [key, v] of Object.entries(value)) {
    const p = `${path}/${key}`;
    if (schema.properties && key in schema.properties)
      out.push(...undeclared(doc, schema.properties[key], v, p));
    else if (schema.additionalProperties && typeof schema.additionalProperties === 'object')
      out.push(...undeclared(doc, schema.additionalProperties, v, p));
    else if (schema.properties) out.push(p);
  }
  for (const key of schema.required || []) if (!(key in value)) out.push(`${path}/${key} (required, missing)`);
  return out;
}

// The schema of the answer of (path, method) with that status in the served document doc.
export function schemaOf(doc, path, method, status) {
  const op = doc.paths[path][method];
  const r = derefSchema(doc, op.responses[String(status)]);
  return Object.values(r.content)[0].schema;
}

// A descriptor network with one unstable state (x1' = x1 + v, power) and one stable one
// (x2' = -x2 + v, gas): its damages overflow a double for windows beyond about 709 s.
export const UNSTABLE = Object.freeze({
  states: [
    { name: 'x1', subsystem: 'E1', infrastructure: 'power', cost_weight: 1 },
    { name: 'x2', subsystem: 'G1', infrastructure: 'gas', cost_weight: 1 },
  ],
  E: [1, 1],
  A: [
    [1, 0],
    [0, -1],
  ],
});

// RFC 7396 JSON merge patch, as tests/api/merge_patch.c applies it: a patch that is not an object
// replaces the target; an object patch merges into the target (a non-object target counts as {})
// member by member, null removing a member. Neither argument changes and the result shares
// nothing with them; a replaced member keeps its place, new members come last.
export function mergePatch(target, patch) {
  const isObject = (v) => v !== null && typeof v === 'object' && !Array.isArray(v);
  if (!isObject(patch)) return structuredClone(patch);
  const out = isObject(target) ? structuredClone(target) : {};
  for (const [key, value] of Object.entries(patch)) {
    if (value === null) delete out[key];
    else {
      const merged = mergePatch(Object.hasOwn(out, key) ? out[key] : undefined, value);
      // defineProperty, not assignment: a member named __proto__ stays a member.
      Object.defineProperty(out, key, { value: merged, enumerable: true, writable: true, configurable: true });
    }
  }
  return out;
}

// How deep case bases may chain (CASE_BASE_DEPTH of tests/api/run_cases.c).
const CASE_BASE_DEPTH = 8;

// The data-driven API cases (tests/api/cases/*.json) sorted by file name, each {name, ...case}
// with its request resolved as tests/api/run_cases.c resolves it: a case with "base" gets the
// request of that case (resolved alike) with its "patch" merged in (mergePatch). Throws on a
// base that is not a plain case name, is missing or nests deeper than CASE_BASE_DEPTH.
export function loadCases() {
  const dir = path.join(REPO_ROOT, 'tests', 'api', 'cases');
  const read = (name) => JSON.parse(readFileSync(path.join(dir, `${name}.json`), 'utf8'));
  const requestOf = (c, depth) => {
    if (c.base === undefined) return c.request;
    if (typeof c.base !== 'string' || !/^[^./][^/]*$/.test(c.base))
      throw new Error(`"base" must name a case file of the same folder: ${c.base}`);
    if (c.request !== undefined || c.request_text !== undefined || c.patch === undefined)
      throw new Error(`a case with base ${c.base} has a "patch" and no request`);
    if (depth >= CASE_BASE_DEPTH) throw new Error(`bases nested deeper than ${CASE_BASE_DEPTH} at ${c.base}`);
    return mergePatch(requestOf(read(c.base), depth + 1), c.patch);
  };
  return readdirSync(dir)
    .filter((f) => f.endsWith('.json'))
    .sort()
    .map((f) => {
      const c = read(f.slice(0, -5));
      return { name: f, ...c, request: requestOf(c, 0) };
    });
}

// Sends raw bytes (a string, or an array of strings and Buffers written in turn, where a number
// is a pause of that many ms) on a connection of its own, over TLS trusting ca when it is given,
// and collects what comes back until the server closes it or waitMs pass. Resolves to {text,
// closed (by the server), ms (until then), error (a socket error code or null)}.
export function exchange(port, data, waitMs = 3000, { ca } = {}) {
  return new Promise((resolve) => {
    const s = ca ? tls.connect({ port, host: '127.0.0.1', ca, servername: 'localhost' })
      : net.connect(port, '127.0.0.1');
    const chunks = [];
    const t0 = Date.now();
    let error = null;
    let done = false;
    const finish = (closed) => {
      if (done) return;
      done = true;
      clearTimeout(timer);
      s.destroy();
      resolve({ text: Buffer.concat(chunks).toString('latin1'), closed, ms: Date.now() - t0, error });
    };
    const timer = setTimeout(() => finish(false), waitMs);
    s.on('data', (c) => chunks.push(c));
    s.on('error', (e) => (error = e.code));
    s.on('close', () => finish(true));
    s.on(ca ? 'secureConnect' : 'connect', async () => {
      for (const part of Array.isArray(data) ? data : [data]) {
        if (typeof part === 'number') await sleep(part);
        else if (!done) s.write(part);
      }
    });
  });
}

// The responses in a byte stream: [{status, headers (lower-case names), body (text)}], each
// framed by its Content-Length; a header block without one is the last. Its rest property holds
// the bytes after the last response.
export function parseResponses(text) {
  const out = [];
  let rest = text;
  while (rest.startsWith('HTTP/')) {
    const end = rest.indexOf('\r\n\r\n');
    if (end < 0) break;
    const lines = rest.slice(0, end).split('\r\n');
    const status = Number(lines[0].split(' ')[1]);
    const headers = {};
    for (const l of lines.slice(1)) {
      const i = l.indexOf(':');
      headers[l.slice(0, i).toLowerCase()] = l.slice(i + 1).trim();
    }
    const n = Number(headers['content-length'] ?? 0);
    out.push({ status, headers, body: rest.slice(end + 4, end + 4 + n) });
    rest = rest.slice(end + 4 + n);
  }
  out.rest = rest;
  return out;
}
