#!/usr/bin/env node
// The live stream through the Foxglove WebSocket protocol, with the official client: npm
// @foxglove/ws-protocol's FoxgloveClient over npm ws (both from web/node_modules), against the
// real `hstsim serve --port 0` started here and stopped afterwards. For each subprotocol
// (foxglove.sdk.v1, foxglove.websocket.v1) on /foxglove, and a Foxglove client on /ws: the
// answered subprotocol, serverInfo, the advertised channels and their JSON schemas, samples
// decoded and checked (t increasing, log time = t in ns, every field there), unsubscribe (nothing
// more), events, the gains as parameters (get, set and seen in GET /api/gains, a bad value refused
// with an error status and nothing changed, updates pushed to subscribers), the token and Origin
// refusals, and a comparison (`hstsim serve --compare adaptive,fixed_gain,pid`): a channel per
// run, its schema valid JSON Schema (ajv, draft 2020-12) that every message meets, each run's e
// that of GET /api/trace?run=NAME at the same t, and its channel unadvertised when a scenario
// loaded leaves the run out.
//
//   node tests/foxglove/foxglove_live.test.mjs path/to/hstsim
//
// ctest runs it as foxglove_live (tests/foxglove/CMakeLists.txt).

import assert from 'node:assert/strict';
import { createRequire } from 'node:module';
import path from 'node:path';
import { after, before, test } from 'node:test';
import { fileURLToPath } from 'node:url';

import { startServe, stopProcess } from '../lib/serve_process.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const repo = path.resolve(here, '../..');
const binary = process.argv[2];
if (!binary) {
  console.error('usage: foxglove_live.test.mjs HSTSIM_BINARY');
  process.exit(2);
}
const webDir = process.env.HSTSIM_WEB_DIR || path.join(repo, 'web');
let FoxgloveClient, WebSocket, Ajv2020;
try {
  const require = createRequire(path.join(webDir, 'package.json'));
  ({ FoxgloveClient } = require('@foxglove/ws-protocol'));
  WebSocket = require('ws');
  Ajv2020 = require('ajv/dist/2020').default;
} catch (e) {
  console.error(`@foxglove/ws-protocol, ws or ajv is not installed in ${webDir}/node_modules: run (cd web && npm ci) or ./dev.sh build\n${e.message}`);
  process.exit(1);
}

const SAMPLE_FIELDS = ['t', 'e', 'e_v', 'x', 'x_m', 'v', 'v_m', 'F', 'nu0', 'mode', 'healthy'];
const decoder = new TextDecoder();
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// ------------------------------------------------------------------------------------------------
// The server.

class Server {
  async start(extra = []) {
    const { proc, line } = await startServe(binary, ['--port', '0', '--scenario', 'paper-case2', ...extra]);
    this.proc = proc;
    const m = /http:\/\/127\.0\.0\.1:(\d+)\//.exec(line);
    assert.ok(m, `no address in the first line: ${line}`);
    assert.match(line, /Foxglove \/foxglove/, 'the banner names the Foxglove endpoint');
    this.port = Number(m[1]);
    this.http = `http://127.0.0.1:${this.port}`;
    this.ws = `ws://127.0.0.1:${this.port}`;
    return this;
  }

  async stop() { await stopProcess(this.proc); }

  async get(p) {
    const r = await fetch(this.http + p);
    return { status: r.status, body: await r.json() };
  }

  async post(p, body, headers = {}) {
    const r = await fetch(this.http + p, { method: 'POST', headers: { 'Content-Type': 'application/json', ...headers }, body: JSON.stringify(body) });
    return { status: r.status, body: await r.json() };
  }
}

// ------------------------------------------------------------------------------------------------
// A FoxgloveClient with its events collected, and waits on them.

class Fox {
  constructor(url, protocols, options = {}) {
    this.ws = new WebSocket(url, protocols, options);
    this.client = new FoxgloveClient({ ws: this.ws });
    this.events = { serverInfo: [], advertise: [], unadvertise: [], status: [], parameterValues: [], message: [], time: [] };
    this.waiters = [];
    for (const name of Object.keys(this.events))
      this.client.on(name, (e) => { this.events[name].push(e); this.wake(); });
    this.client.on('error', (e) => { this.error = e; this.wake(); });
    this.client.on('close', () => { this.closed = true; this.wake(); });
  }

  wake() { for (const w of this.waiters.splice(0)) w(); }

  /// Resolves with pred()'s first truthy value; rejects after `ms` naming `what`.
  async until(what, pred, ms = 10000) {
    const deadline = Date.now() + ms;
    for (;;) {
      const v = pred();
      if (v) return v;
      if (this.error && !this.ignoreErrors) throw new Error(`${what}: client error ${this.error.message}`);
      const left = deadline - Date.now();
      if (left <= 0) throw new Error(`timed out waiting for ${what}`);
      await new Promise((r) => { this.waiters.push(r); setTimeout(r, Math.min(left, 200)); });
    }
  }

  async opened() {
    await this.until('serverInfo and advertise', () => this.events.serverInfo.length && this.events.advertise.length);
    return { info: this.events.serverInfo[0], channels: this.events.advertise.flat() };
  }

  messagesOf(sub) { return this.events.message.filter((m) => m.subscriptionId === sub); }

  async parameterValues(id) {
    return this.until(`parameterValues ${id}`, () => this.events.parameterValues.find((p) => p.id === id));
  }

  close() { this.client.close(); }
}

/// Connecting fails; resolves with the HTTP status the server refused the upgrade with.
function refusedStatus(url, protocols, options = {}) {
  return new Promise((resolve, reject) => {
    const ws = new WebSocket(url, protocols, options);
    ws.on('unexpected-response', (_req, res) => { resolve(res.statusCode); ws.terminate(); });
    ws.on('open', () => { ws.close(); reject(new Error(`${url} accepted the connection`)); });
    ws.on('error', () => {});
  });
}

function decode(m) { return JSON.parse(decoder.decode(m.data)); }
const paramMap = (pv) => Object.fromEntries(pv.parameters.map((p) => [p.name, p.value]));

// ------------------------------------------------------------------------------------------------

const server = new Server();

before(async () => {
  await server.start();
  assert.equal((await server.post('/api/speed', { factor: 20 })).status, 200);
  assert.equal((await server.post('/api/control', { action: 'start' })).status, 200);
});
after(async () => { await server.stop(); });

for (const [where, protocol] of [['/foxglove', 'foxglove.sdk.v1'], ['/foxglove', 'foxglove.websocket.v1'], ['/ws', 'foxglove.websocket.v1']]) {
  test(`${where} with ${protocol}: schemas, samples stamped with simulated time, unsubscribe`, async () => {
    const fox = new Fox(server.ws + where, [protocol]);
    try {
      const { info, channels } = await fox.opened();
      assert.equal(fox.ws.protocol, protocol, 'the server answers with the subprotocol offered');
      assert.match(info.name, /^hstsim /);
      assert.ok(info.capabilities.includes('parameters'), `capabilities: ${info.capabilities}`);
      assert.ok(info.capabilities.includes('parametersSubscribe'));
      assert.ok(info.capabilities.includes('time'), 'the viewer\'s clock is the simulated time');
      const samples = channels.find((c) => c.topic === '/hstsim/samples');
      const events = channels.find((c) => c.topic === '/hstsim/events');
      assert.ok(samples && events, `channels: ${channels.map((c) => c.topic)}`);
      for (const c of [samples, events]) {
        assert.equal(c.encoding, 'json');
        assert.equal(c.schemaEncoding, 'jsonschema');
      }
      const schema = JSON.parse(samples.schema);
      assert.equal(schema.type, 'object');
      for (const f of [...SAMPLE_FIELDS, 'estimates']) {
        assert.ok(schema.properties[f], `the schema describes ${f}`);
        assert.ok(schema.required.includes(f), `the schema requires ${f}`);
      }
      const eschema = JSON.parse(events.schema);
      for (const f of ['seq', 't', 'kind', 'text']) assert.ok(eschema.required.includes(f), `the event schema requires ${f}`);

      const sub = fox.client.subscribe(samples.id);
      await fox.until('40 samples and 3 ticks of the clock', () => fox.messagesOf(sub).length >= 40 && fox.events.time.length >= 3);
      const got = fox.messagesOf(sub);
      let prev = -Infinity;
      for (const m of got) {
        const s = decode(m);
        for (const f of SAMPLE_FIELDS) assert.equal(typeof s[f], 'number', `${f} is a number in ${JSON.stringify(s)}`);
        assert.equal(typeof s.estimates, 'object');
        assert.ok(Array.isArray(s.estimates.xi));
        assert.ok(s.t > prev, `t increases: ${s.t} after ${prev}`);
        prev = s.t;
        assert.equal(m.timestamp, BigInt(Math.round(s.t * 1e9)), `log time ${m.timestamp} ns is t = ${s.t} s`);
      }
      assert.ok(prev > 0, 'the run moves');
      // The server's clock: simulated time, never going back, always the time of a sample sent.
      const times = fox.events.time.map((x) => x.timestamp);
      for (let i = 1; i < times.length; ++i) assert.ok(times[i] >= times[i - 1], 'the clock does not go back');
      const stamps = new Set(got.map((m) => m.timestamp));
      assert.ok(times.some((x) => stamps.has(x)), 'the clock reads the time of the samples');

      fox.client.unsubscribe(sub);
      // What was in flight before the unsubscribe arrived may still come; then nothing.
      await sleep(300);
      const n = fox.messagesOf(sub).length;
      await sleep(1000);
      assert.equal(fox.messagesOf(sub).length, n, 'no samples after unsubscribe');
      assert.equal(fox.events.message.length, n, 'nor on any other subscription');
      assert.deepEqual(fox.events.status.filter((s) => s.level >= 2), [], 'no error status');
    } finally {
      fox.close();
    }
  });
}

test('a client offering both subprotocols gets one of them; /foxglove without one is refused', async () => {
  const fox = new Fox(server.ws + '/foxglove', ['foxglove.websocket.v1', 'foxglove.sdk.v1']);
  try {
    await fox.opened();
    assert.ok(['foxglove.websocket.v1', 'foxglove.sdk.v1'].includes(fox.ws.protocol), fox.ws.protocol);
  } finally {
    fox.close();
  }
  assert.equal(await refusedStatus(server.ws + '/foxglove', []), 400);
  assert.equal(await refusedStatus(server.ws + '/foxglove', ['something.else']), 400);
});

test('events arrive on their channel, stamped with their simulated time', async () => {
  const fox = new Fox(server.ws + '/foxglove', ['foxglove.websocket.v1']);
  try {
    const { channels } = await fox.opened();
    const sub = fox.client.subscribe(channels.find((c) => c.topic === '/hstsim/events').id);
    await sleep(200);  // the subscription is in before the event happens
    assert.equal((await server.post('/api/speed', { factor: 25 })).status, 200);
    const m = await fox.until('the speed event', () => fox.messagesOf(sub).find((x) => decode(x).kind === 'speed'));
    const e = decode(m);
    assert.equal(e.speed, 25);
    assert.equal(typeof e.text, 'string');
    assert.equal(m.timestamp, BigInt(Math.round(e.t * 1e9)));
  } finally {
    fox.close();
  }
});

test('the gains are parameters: get, set (seen in /api/gains), a bad value refused, updates pushed', async () => {
  const fox = new Fox(server.ws + '/foxglove', ['foxglove.sdk.v1']);
  try {
    await fox.opened();
    const rest = (await server.get('/api/gains')).body;
    fox.client.getParameters([], 'all');
    const all = paramMap(await fox.parameterValues('all'));
    assert.deepEqual(all, rest, 'every gain, as GET /api/gains has it');

    fox.client.subscribeParameterUpdates(['r2']);
    const k1 = rest.k1 * 2;
    fox.client.setParameters([{ name: 'k1', value: k1, type: 'float64' }], 'set1');
    assert.deepEqual(paramMap(await fox.parameterValues('set1')), { k1 });
    assert.equal((await server.get('/api/gains')).body.k1, k1, 'GET /api/gains shows the new value');

    fox.client.setParameters([{ name: 'k1', value: -1 }], 'bad');
    assert.deepEqual(paramMap(await fox.parameterValues('bad')), { k1 }, 'the answer has the value unchanged');
    const err = await fox.until('an error status', () => fox.events.status.find((s) => s.level === 2));
    assert.match(err.message, /k1/, err.message);
    assert.equal((await server.get('/api/gains')).body.k1, k1, 'nothing changed');

    fox.client.setParameters([{ name: 'no_such_gain', value: 1 }], 'unknown');
    await fox.parameterValues('unknown');
    assert.ok(fox.events.status.some((s) => s.level === 2 && /no_such_gain/.test(s.message)), JSON.stringify(fox.events.status));
    assert.deepEqual((await server.get('/api/gains')).body, { ...rest, k1 });

    // A change from elsewhere (REST) reaches the subscriber of that parameter.
    const r2 = rest.r2 + 0.5;
    assert.equal((await server.post('/api/gains', { r2 })).status, 200);
    const update = await fox.until('the r2 update', () => fox.events.parameterValues.find((p) => p.id === undefined && paramMap(p).r2 === r2));
    assert.deepEqual(Object.keys(paramMap(update)), ['r2'], 'only the parameter subscribed');
  } finally {
    fox.close();
  }
});

test('token and Origin: the rules of /ws', async () => {
  const locked = new Server();
  await locked.start(['--token', 's3cret']);
  try {
    assert.equal(await refusedStatus(locked.ws + '/foxglove', ['foxglove.sdk.v1']), 401);
    assert.equal(await refusedStatus(locked.ws + '/foxglove?token=wrong', ['foxglove.sdk.v1']), 401);
    assert.equal(await refusedStatus(locked.ws + '/ws', ['foxglove.websocket.v1']), 401);
    assert.equal(await refusedStatus(locked.ws + '/foxglove?token=s3cret', ['foxglove.sdk.v1'], { origin: 'http://evil.example' }), 403);
    const fox = new Fox(locked.ws + '/foxglove', ['foxglove.sdk.v1'], { headers: { Authorization: 'Bearer s3cret' } });
    try {
      await fox.opened();
    } finally {
      fox.close();
    }
    const viaQuery = new Fox(locked.ws + '/foxglove?token=s3cret', ['foxglove.websocket.v1'], { origin: locked.http });
    try {
      const { info } = await viaQuery.opened();
      assert.ok(info.capabilities.includes('parameters'));
    } finally {
      viaQuery.close();
    }
  } finally {
    await locked.stop();
  }
});

test('a comparison: a channel per run with its schema, each run\'s e as GET /api/trace?run=NAME has it, unadvertised when the runs change', async () => {
  const RUNS = ['adaptive', 'fixed_gain', 'pid'];
  const cmp = new Server();
  await cmp.start(['--compare', RUNS.join(',')]);
  const fox = new Fox(cmp.ws + '/foxglove', ['foxglove.sdk.v1']);
  try {
    const { channels } = await fox.opened();
    assert.equal(channels.length, 2 + RUNS.length, `channels: ${channels.map((c) => c.topic)}`);
    const ajv = new Ajv2020({ strict: true, allErrors: true });
    const runs = {};
    for (const name of RUNS) {
      const c = channels.find((x) => x.topic === `/hstsim/runs/${name}/samples`);
      assert.ok(c, `${name}'s channel in ${channels.map((x) => x.topic)}`);
      assert.equal(c.schemaName, 'hstsim.RunSample');
      assert.equal(c.encoding, 'json');
      assert.equal(c.schemaEncoding, 'jsonschema');
      const schema = JSON.parse(c.schema);
      assert.ok(ajv.validateSchema(schema), `${name}'s schema is JSON Schema: ${ajv.errorsText()}`);
      assert.deepEqual([...schema.required].sort(), ['F', 'e', 'e_v', 't']);
      runs[name] = { channel: c, validate: ajv.compile(schema), sub: fox.client.subscribe(c.id) };
    }
    const primary = fox.client.subscribe(channels.find((x) => x.topic === '/hstsim/samples').id);
    await sleep(200);  // subscribed before the run starts
    assert.equal((await cmp.post('/api/speed', { factor: 20 })).status, 200);
    assert.equal((await cmp.post('/api/control', { action: 'start' })).status, 200);
    await fox.until('40 messages of every run', () => RUNS.every((n) => fox.messagesOf(runs[n].sub).length >= 40));
    assert.equal((await cmp.post('/api/control', { action: 'pause' })).status, 200);
    await sleep(300);  // the last tick is in

    const primaryE = new Map(fox.messagesOf(primary).map((m) => { const s = decode(m); return [s.t, s.e]; }));
    for (const name of RUNS) {
      const { body: trace } = await cmp.get(`/api/trace?run=${name}`);
      assert.equal(trace.envelope, false, 'raw history');
      const traceE = new Map(trace.t.map((t, i) => [t, trace.e[i]]));
      const msgs = fox.messagesOf(runs[name].sub);
      let prev = -Infinity;
      for (const m of msgs) {
        const s = decode(m);
        assert.ok(runs[name].validate(s), `${name}: ${JSON.stringify(s)} against its schema: ${ajv.errorsText(runs[name].validate.errors)}`);
        assert.equal(m.timestamp, BigInt(Math.round(s.t * 1e9)), `${name}: log time ${m.timestamp} ns is t = ${s.t} s`);
        assert.ok(s.t > prev, `${name}: t increases: ${s.t} after ${prev}`);
        prev = s.t;
        assert.ok(traceE.has(s.t), `${name}: t = ${s.t} is a row of its trace`);
        // Both print the double's shortest round trip: the same number.
        assert.equal(s.e, traceE.get(s.t), `${name}: e at t = ${s.t}`);
        assert.equal(typeof s.F, 'number', `${name} is running: F at t = ${s.t}`);
      }
      assert.ok(prev > 0, `${name} moves`);
    }
    // The primary's run channel is its /hstsim/samples, and the runs differ from one another.
    const first = fox.messagesOf(runs.adaptive.sub).map(decode);
    assert.ok(first.some((s) => primaryE.has(s.t)), 'the primary\'s samples at the same times');
    for (const s of first) if (primaryE.has(s.t)) assert.equal(s.e, primaryE.get(s.t), `adaptive e at t = ${s.t}`);
    const pidAt = new Map(fox.messagesOf(runs.pid.sub).map(decode).map((s) => [s.t, s.F]));
    assert.ok(first.some((s) => s.t > 0 && pidAt.has(s.t) && pidAt.get(s.t) !== s.F), 'each run its own: the forces differ');

    // fixed_gain leaves: its channel is unadvertised, its subscription ends, the others stay.
    let r = await cmp.post('/api/scenario', { preset: 'paper-case2', compare: ['adaptive', 'pid'] });
    assert.equal(r.status, 200, JSON.stringify(r.body));
    const gone = await fox.until('unadvertise', () => fox.events.unadvertise[0]);
    assert.deepEqual(gone, [runs.fixed_gain.channel.id]);
    assert.equal((await cmp.post('/api/control', { action: 'start' })).status, 200);
    const mark = fox.messagesOf(runs.pid.sub).length;
    await fox.until('pid goes on', () => fox.messagesOf(runs.pid.sub).length >= mark + 20);
    const fixedAfter = fox.messagesOf(runs.fixed_gain.sub).length;

    // A plain scenario: every run's channel goes; /hstsim/samples stays.
    r = await cmp.post('/api/scenario', { preset: 'paper-case2' });
    assert.equal(r.status, 200, JSON.stringify(r.body));
    const rest = await fox.until('the second unadvertise', () => fox.events.unadvertise[1]);
    assert.deepEqual([...rest].sort(), [runs.adaptive.channel.id, runs.pid.channel.id].sort());
    assert.equal((await cmp.post('/api/control', { action: 'start' })).status, 200);
    await sleep(300);  // what was in flight before the unadvertise
    const counts = RUNS.map((n) => fox.messagesOf(runs[n].sub).length);
    const samples = fox.messagesOf(primary).length;
    await fox.until('samples of the plain run', () => fox.messagesOf(primary).length >= samples + 20);
    assert.deepEqual(RUNS.map((n) => fox.messagesOf(runs[n].sub).length), counts, 'no run messages after unadvertise');
    assert.equal(fox.messagesOf(runs.fixed_gain.sub).length, fixedAfter, 'none for fixed_gain since its unadvertise');
    assert.equal(fox.events.advertise.length, 1, 'nothing new advertised');
    assert.deepEqual(fox.events.status.filter((s) => s.level >= 2), [], 'no error status');

    // A client connecting now gets the two channels of a single run.
    const late = new Fox(cmp.ws + '/foxglove', ['foxglove.websocket.v1']);
    try {
      const { channels: now } = await late.opened();
      assert.deepEqual(now.map((c) => c.topic), ['/hstsim/samples', '/hstsim/events']);
    } finally {
      late.close();
    }
  } finally {
    fox.close();
    await cmp.stop();
  }
});
