// harness.mjs: starts a real nashgridd on an ephemeral loopback port, reads the port from its
// first log line, waits for /healthz, and stops it with SIGTERM (checking exit code 0).
import { spawn } from 'node:child_process';
import { once } from 'node:events';
import { createInterface } from 'node:readline';

import { assertConforms } from './schema.mjs';

export const NASHGRIDD = process.env.NASHGRIDD;
export const NASHGRID = process.env.NASHGRID;

if (!NASHGRIDD) throw new Error('set NASHGRIDD to the nashgridd binary (CTest does)');

// Starts the daemon with extra flags; resolves to {base, port, child, logs, stop()}.
export async function startDaemon(args = [], env = {}) {
  const child = spawn(NASHGRIDD, ['--port', '0', '--bind', '127.0.0.1', ...args], {
    stdio: ['ignore', 'ignore', 'pipe'],
    env: { ...process.env, ...env },
  });
  const logs = [];
  const exited = once(child, 'exit');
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
  const base = `http://127.0.0.1:${port}`;
  for (let i = 0; ; i++) {
    try {
      const r = await fetch(`${base}/healthz`);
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
    // Sends SIGTERM and resolves to the exit code (null when killed by a signal).
    stop() {
      if (!stopped) {
        child.kill('SIGTERM');
        stopped = exited.then(([code]) => code);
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
