// config.test.mjs: nashgridd's flags and NASHGRID_* environment (flags win), --healthcheck's exit
// status for a container HEALTHCHECK, --version and refusals of bad settings.
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { test } from 'node:test';

import { NASHGRIDD, startDaemon } from './harness.mjs';

test('environment configures the daemon and flags win over it', async () => {
  const d = await startDaemon(['--workers', '1'], {
    NASHGRID_WORKERS: '3',
    NASHGRID_MAX_BODY: '100',
  });
  try {
    const listening = d.logs.find((l) => l.event === 'listening');
    assert.equal(listening.workers, 1);
    assert.equal(listening.port, d.port);
    const r = await fetch(`${d.base}/v1/matrix-games/solve`, {
      method: 'POST',
      headers: { 'Content-Type': 'application/json' },
      body: ' '.repeat(101),
    });
    assert.equal(r.status, 413, 'NASHGRID_MAX_BODY applies when no flag overrides it');
  } finally {
    assert.equal(await d.stop(), 0);
  }
});

test('--healthcheck exits 0 against a live daemon and 1 once it stopped', async () => {
  const d = await startDaemon();
  const live = spawnSync(NASHGRIDD, ['--healthcheck', '--port', String(d.port)]);
  assert.equal(live.status, 0);
  assert.equal(await d.stop(), 0);
  const dead = spawnSync(NASHGRIDD, ['--healthcheck', '--port', String(d.port)]);
  assert.equal(dead.status, 1);
});

test('--version, --help and bad settings', () => {
  const v = spawnSync(NASHGRIDD, ['--version'], { encoding: 'utf8' });
  assert.equal(v.status, 0);
  assert.match(v.stdout, /^nashgridd \d+\.\d+\.\d+/);
  const h = spawnSync(NASHGRIDD, ['--help'], { encoding: 'utf8' });
  assert.equal(h.status, 0);
  for (const f of ['--port', '--bind', '--workers', '--max-body', '--matrix-limit',
    '--default-time-limit', '--max-time-limit', '--log-level', 'NASHGRID_PORT', '--send-grace',
    '--min-send-rate', '--answer-memory', 'NASHGRID_ANSWER_MEMORY'])
    assert.ok(h.stdout.includes(f), f);
  for (const args of [['--port', '70000'], ['--workers', '0'], ['--log-level', 'loud'],
    ['--bind', 'not-an-address', '--port', '0'], ['--frobnicate'], ['--answer-memory', '1000'],
    ['--min-send-rate', '-1'], ['--send-grace', 'soon']]) {
    const r = spawnSync(NASHGRIDD, args, { encoding: 'utf8', timeout: 5000 });
    assert.notEqual(r.status, 0, args.join(' '));
    assert.match(r.stderr, /nashgridd: |startup_failed/, args.join(' '));
  }
});
