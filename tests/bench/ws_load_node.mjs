// An independent cross-check of tests/bench/ws_load (a Beast client): the same two phases,
// measured by npm `ws` clients in one Node process. Node parses nothing but each message's first
// bytes, like ws_load; one thread, so past a few hundred clients it measures its own queueing
// too (then its latency is an upper bound, its counts and seq gaps still exact).
// ENCODING binary offers hstsim.binary.v1 (the compact stream; a binary frame's JSON header
// starts at byte 8, its history comes in parts and counts as arrived with the last).
//   node tests/bench/ws_load_node.mjs PORT CLIENTS SECONDS [STORM_LIMIT_S=30] [FULL_RATE=30] [json|binary]
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const webDir = process.env.HSTSIM_WEB_DIR || path.resolve(here, '../../web');
const WebSocket = createRequire(path.join(webDir, 'package.json'))('ws');

const [port, n, seconds] = process.argv.slice(2, 5).map(Number);
const stormLimit = Number(process.argv[5] ?? 30);
const fullRate = Number(process.argv[6] ?? 30);
const encoding = process.argv[7] ?? 'json';
if (!port || !n || !seconds || !['json', 'binary'].includes(encoding)) {
  console.error('usage: ws_load_node.mjs PORT CLIENTS SECONDS [STORM_LIMIT_S=30] [FULL_RATE=30] [json|binary]');
  process.exit(2);
}

const now = () => performance.now() / 1e3;  // s
const t0 = now();
const clients = [];
let measuring = false, measured = false;

function field(head, name) {
  const i = head.indexOf(`"${name}":`);
  return i < 0 ? NaN : parseFloat(head.slice(i + name.length + 3));
}

for (let i = 0; i < n; ++i) {
  const c = { failed: false, tHistory: -1, tFirst: -1, tFull: -1, historyBytes: 0, window: [],
              batches: 0, bytes: 0, lost: 0, stormLost: 0, lastSeq: -1, lastArrival: -1, gaps: [], latencies: [] };
  clients.push(c);
  const ws = new WebSocket(`ws://127.0.0.1:${port}/ws`, encoding === 'binary' ? ['hstsim.binary.v1'] : [],
                           { maxPayload: 64 << 20, perMessageDeflate: false });
  c.ws = ws;
  ws.on('error', () => { c.failed = true; });
  ws.on('close', () => { if (!c.closing) c.failed = true; });
  ws.on('message', (data, isBinary) => {
    const t = now() - t0;
    const skip = isBinary ? 8 : 0;
    const head = data.toString('latin1', skip, Math.min(data.length, skip + 200));
    if (head.startsWith('{"type":"samples"')) {
      if (c.tFirst < 0) c.tFirst = t;
      c.window.push(t);
      while (c.window.length && c.window[0] < t - 1) c.window.shift();
      if (c.tFull < 0 && t - c.tFirst >= 1 && c.window.length >= 0.9 * fullRate) c.tFull = t;
      const seq = field(head, 'seq');
      if (!measured && c.lastSeq >= 0 && seq > c.lastSeq + 1) c.stormLost += seq - c.lastSeq - 1;
      if (measuring) {
        ++c.batches;
        c.bytes += data.length;
        if (c.lastArrival >= 0) c.gaps.push(1e3 * (t - c.lastArrival));
        if (c.lastSeq >= 0 && seq > c.lastSeq + 1) c.lost += seq - c.lastSeq - 1;
        c.latencies.push(Date.now() - field(head, 'wall'));
      }
      c.lastArrival = t;
      c.lastSeq = seq;
    } else if (c.tHistory < 0 && head.startsWith('{"type":"history"')) {
      c.historyBytes += data.length;
      const part = field(head, 'part'), parts = field(head, 'parts');
      if (!(part + 1 < parts)) c.tHistory = t;  // the last part (NaN for JSON's one message)
    }
  });
}

const sleep = (s) => new Promise((r) => setTimeout(r, 1e3 * s));
while (now() - t0 < stormLimit && !clients.every((c) => c.tFull >= 0)) await sleep(0.05);
const storm = now() - t0;
await sleep(1);
measuring = measured = true;
const m0 = now();
await sleep(seconds);
measuring = false;
const wall = now() - m0;
for (const c of clients) { c.closing = true; c.ws.terminate(); }

const max = (v) => v.reduce((m, x) => (x > m ? x : m), 0);
const pct = (v, p) => {
  if (!v.length) return 0;
  const s = Float64Array.from(v).sort();
  return s[Math.floor(p * (s.length - 1))];
};
const spread = (v, unit) => {
  const got = v.filter((x) => x >= 0);
  const never = v.length - got.length;
  return `p50 ${pct(got, 0.5).toFixed(2)} p99 ${pct(got, 0.99).toFixed(2)} max ${max(got).toFixed(2)} ${unit}` +
         (never ? ` (${never} clients never)` : '');
};
const all = (k) => clients.flatMap((c) => c[k]);
const rates = clients.map((c) => c.batches / wall).sort((a, b) => a - b);
const failed = clients.filter((c) => c.failed).length;
const reached = clients.every((c) => c.tFull >= 0);
console.log(`connect storm (${encoding}): ${n} clients at once (failed ${failed}), ${reached ? `took ${storm.toFixed(2)} s` : 'not reached'} to every client at ${fullRate} batches/s (limit ${stormLimit} s)`);
console.log(`  history (${(max(clients.map((c) => c.historyBytes)) / 1e3).toFixed(0)} KB) after ${spread(clients.map((c) => c.tHistory), 's')}`);
console.log(`  first live batch after ${spread(clients.map((c) => c.tFirst), 's')}`);
console.log(`  full rate after ${spread(clients.map((c) => c.tFull), 's')}`);
console.log(`  lost before the steady state ${clients.reduce((s, c) => s + c.stormLost, 0)} batches`);
const gaps = all('gaps'), lat = all('latencies');
const batches = clients.reduce((s, c) => s + c.batches, 0), bytes = clients.reduce((s, c) => s + c.bytes, 0);
console.log(`steady state over ${wall.toFixed(1)} s: per client min ${rates[0].toFixed(1)} median ${rates[rates.length >> 1].toFixed(1)} batches/s ` +
            `(${(batches / wall).toFixed(0)}/s, ${(bytes / wall / 1e6).toFixed(1)} MB/s in all, ${(batches ? bytes / batches : 0).toFixed(0)} B per batch), gaps p50 ${pct(gaps, 0.5).toFixed(1)} ` +
            `p99 ${pct(gaps, 0.99).toFixed(1)} max ${max(gaps).toFixed(1)} ms, latency p50 ${pct(lat, 0.5).toFixed(1)} ` +
            `p99 ${pct(lat, 0.99).toFixed(1)} ms, lost ${clients.reduce((s, c) => s + c.lost, 0)} batches`);
process.exit(failed ? 1 : 0);
