#!/usr/bin/env node
// The dashboard end to end: the real `hstsim serve --port 0` on 127.0.0.1 and the page in headless
// Chromium (Debian's /usr/bin/chromium driven by playwright-core from web/node_modules), one story
// in order: load, start, inject a fault, change gains, refuse a bad gain, snapshot, downloads,
// scenario upload, baseline controllers, a live comparison of three, the page drawing at 100x with 10 minutes of history,
// screenshots at 1280x720 and 400 px, the Space key, and a reconnect after the server restarts.
//
//   node tests/web/dashboard_e2e.test.mjs path/to/hstsim path/to/build/web OUT_DIR [--through-nginx]
//
// ctest runs it as dashboard_e2e (tests/web/CMakeLists.txt). It writes OUT_DIR/dashboard.png,
// OUT_DIR/dashboard-narrow.png, OUT_DIR/dashboard-compare.png and OUT_DIR/dashboard_fps.json; with HSTSIM_UPDATE_SCREENSHOT=1 it
// also refreshes assets/screenshots/dashboard.png.
//
// --through-nginx (ctest: dashboard_e2e_nginx): the same story with the page loaded from
// https://hstsim.example.org:PORT/hstsim/, Debian's nginx with the project's example config
// (tests/proxy/nginx_proxy.py) in front of `hstsim serve --base-path /hstsim/`, TLS with a
// certificate made for the run (Chromium trusts exactly that certificate's key), the name mapped to
// 127.0.0.1 inside Chromium. The test's own checks still ask hstsim directly.
//
// What it checks is what the page shows (text, attributes, canvas pixels) and what it asks of the
// server; what a user cannot read off the page (the samples behind the curves, the markers'
// times, the stream's counters, the charts' scales to find a curve's pixels) through the page's
// one test hook, window.__hstsimTestHook, which the page installs when its address has ?test
// (web/js/test_hook.js, web/README.md "Test hook"): read-only, and one action, dropLink().
//
// The page's time is Playwright's clock (clock.install on the browser context before the page
// loads: Date, performance.now, timers and animation frames), flowing as real time. Where a
// check must not depend on how fast a loaded machine is, the test stops that clock, does what it
// needs while the page's timers wait (the reconnect backoff), and moves it on by a stated amount
// (holdPageClock, runPageClock): a dropped link then stays down until the test has stepped the
// run, and the page reconnects on the attempt the test lets happen.

import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import { createRequire } from 'node:module';
import os from 'node:os';
import path from 'node:path';
import { after, before, test } from 'node:test';
import { fileURLToPath } from 'node:url';

import { startServe, stopProcess } from '../lib/serve_process.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const repo = path.resolve(here, '../..');
const args = process.argv.slice(2);
const throughNginx = args.includes('--through-nginx');
const [binary, webRoot, outDirArg] = args.filter((a) => a !== '--through-nginx');
if (!binary || !webRoot) {
  console.error('usage: dashboard_e2e.test.mjs HSTSIM_BINARY WEB_ROOT [OUT_DIR] [--through-nginx]');
  process.exit(2);
}
const basePath = throughNginx ? '/hstsim/' : '/';
const outDir = outDirArg || fs.mkdtempSync(path.join(os.tmpdir(), 'hstsim-e2e-out-'));
fs.mkdirSync(outDir, { recursive: true });
const webDir = process.env.HSTSIM_WEB_DIR || path.join(repo, 'web');
const chromiumPath = process.env.HSTSIM_CHROMIUM || '/usr/bin/chromium';

let chromium;
try {
  ({ chromium } = createRequire(path.join(webDir, 'package.json'))('playwright-core'));
} catch (e) {
  console.error(`playwright-core is not installed in ${webDir}/node_modules: run (cd web && npm ci) or ./dev.sh build\n${e.message}`);
  process.exit(1);
}
if (!fs.existsSync(chromiumPath)) {
  console.error(`no Chromium at ${chromiumPath}: apt-get install -y --no-install-recommends chromium (.ci/apt-packages, group test)`);
  process.exit(1);
}

// ------------------------------------------------------------------------------------------------
// The server.

class Server {
  constructor() { this.proc = null; this.port = 0; }

  async start({ port = 0, scenario = 'paper-case2' } = {}) {
    const mount = throughNginx ? ['--base-path', basePath, '--allow-host', 'hstsim.example.org'] : [];
    const { proc, line } = await startServe(binary, ['--port', String(port), '--scenario', scenario, '--web-root', webRoot, ...mount]);
    this.proc = proc;
    const m = /http:\/\/127\.0\.0\.1:(\d+)(\/\S*)/.exec(line);
    assert.ok(m, `no address in the first line: ${line}`);
    assert.equal(m[2], basePath, 'served under the base path');
    this.port = Number(m[1]);
    this.base = `http://127.0.0.1:${this.port}${basePath.replace(/\/$/, '')}`; // + '/api/...'
    return this;
  }

  async stop() {
    await stopProcess(this.proc);
    this.proc = null;
  }

  async get(p) {
    const r = await fetch(this.base + p);
    const body = await r.json();
    return { status: r.status, body };
  }

  async post(p, body) {
    const r = await fetch(this.base + p, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body) });
    return { status: r.status, body: await r.json() };
  }

  async state() { return (await this.get('/api/state')).body; }
}

// ------------------------------------------------------------------------------------------------
// nginx in front (--through-nginx): tests/proxy/nginx_proxy.py runs it until its stdin closes.

class Proxy {
  async start(upstream) {
    const script = path.join(repo, 'tests/proxy/nginx_proxy.py');
    const proc = spawn('/usr/bin/python3', [script, '--upstream', String(upstream)], { stdio: ['pipe', 'pipe', 'pipe'] });
    this.proc = proc;
    let err = '';
    proc.stderr.on('data', (d) => { err += d; });
    const info = await new Promise((resolve, reject) => {
      let out = '';
      const timer = setTimeout(() => reject(new Error(`nginx_proxy.py printed nothing in 20 s: ${err}`)), 20000);
      proc.stdout.on('data', (d) => {
        out += d;
        const nl = out.indexOf('\n');
        if (nl >= 0) { clearTimeout(timer); resolve(JSON.parse(out.slice(0, nl))); }
      });
      proc.on('exit', (code) => { clearTimeout(timer); reject(new Error(`nginx_proxy.py exited with ${code}: ${err}`)); });
    });
    this.origin = `https://${info.name}:${info.https_port}`;
    this.chromiumArgs = [`--host-resolver-rules=MAP ${info.name} 127.0.0.1`, `--ignore-certificate-errors-spki-list=${info.spki}`];
    return this;
  }

  async stop() {
    const p = this.proc;
    if (!p || p.exitCode !== null) return;
    const exited = new Promise((resolve) => p.once('exit', resolve));
    p.stdin.end(); // it stops nginx and removes its folder
    const t = setTimeout(() => p.kill('SIGTERM'), 10000);
    await exited;
    clearTimeout(t);
  }
}

// ------------------------------------------------------------------------------------------------
// The browser, and everything the page says that it should not.

const server = new Server();
const proxy = throughNginx ? new Proxy() : null;
let pageUrl = ''; // where the browser loads the dashboard
let pageOrigin = ''; // the only origin the page may talk to
let browser; // a persistent context on a fresh, empty profile
let page;
let profileDir;
const problems = [];      // console errors, page errors, failed requests, HTTP errors
const external = [];      // requests that left the page's own origin
const tracesAsked = [];   // the page's JSON /api/trace requests, as URLSearchParams
const sockets = [];       // the addresses of the page's WebSockets, in order
let tolerateWsFailures = false; // while the server is down on purpose
let navigating = false;          // while the page leaves on purpose: what it still had asked for is aborted

/** Polls fn until it returns something truthy; on timeout fails with what the page shows. */
async function waitFor(what, fn, timeout = 15000, every = 100) {
  const t0 = Date.now();
  let last;
  for (;;) {
    try {
      last = await fn();
      if (last) return last;
    } catch (e) {
      last = e;
    }
    if (Date.now() - t0 > timeout) {
      let shown = '';
      try {
        shown = await page.evaluate(() => [...document.querySelectorAll('.error')].filter((e) => e.textContent.trim())
          .map((e) => `${e.id || e.dataset.errorFor}: ${e.textContent.trim()}`).join('; '));
      } catch { /* no page */ }
      assert.fail(`timed out after ${timeout} ms waiting for ${what} (last: ${last instanceof Error ? last.message : JSON.stringify(last)})` +
        (shown ? `; the page shows errors: ${shown}` : ''));
    }
    await new Promise((r) => setTimeout(r, every));
  }
}

const js = (fn, arg) => page.evaluate(fn, arg);
/** The test hook's snapshot of the page (plain data, copied). */
const snap = () => js(() => __hstsimTestHook.snapshot());

/**
 * Stops the page's clock where it stands: no timer of the page (the reconnect's backoff, the
 * debounced refreshes, the animation frames) fires until runPageClock or resumePageClock.
 */
async function holdPageClock() {
  for (;;) {
    const now = await js(() => Date.now());
    try {
      // A little ahead of the time read: the clock, still flowing, may have passed it meanwhile.
      await browser.clock.pauseAt(now + 50);
      return;
    } catch (e) {
      if (!/past/.test(e.message)) throw e;
    }
  }
}
/** Moves the held clock on by `ms`, firing the page's timers due meanwhile in their order. */
const runPageClock = (ms) => browser.clock.runFor(ms);
/** The page's clock flows as real time again. */
const resumePageClock = () => browser.clock.resume();
/** The longest first wait before reconnecting (web/js/link_state.js retryDelay: 0.5 s +- 10 %). */
const FIRST_RETRY_MS = 550;

/**
 * Drops the page's link (the test hook) with its clock held: the link stays down, showing its
 * wait, while `meanwhile` runs; then the clock runs past the first retry and flows again.
 */
async function dropLinkWhile(meanwhile) {
  tolerateWsFailures = true;
  await holdPageClock();
  try {
    await js(() => __hstsimTestHook.dropLink());
    await waitFor('the link to drop and wait', async () => (await page.getAttribute('#conn-status', 'data-state')) === 'waiting', 5000);
    await meanwhile();
    assert.equal(await page.getAttribute('#conn-status', 'data-state'), 'waiting', 'still down: its clock held, the page has not retried');
    await runPageClock(FIRST_RETRY_MS);
  } finally {
    await resumePageClock();
  }
  await page.waitForSelector('#conn-status[data-state="open"]', { timeout: 15000 });
  tolerateWsFailures = false;
}

/** Starts or pauses with the page's run/pause button (a precondition of several tests). */
async function setRunning(on) {
  if ((await server.state()).running !== on) await page.click('#btn-run');
  await waitFor(on ? 'running' : 'paused', async () => (await server.state()).running === on);
  await waitFor('the button to follow', async () => (await text('#btn-run')) === (on ? 'Pause' : 'Start'));
}
const text = async (sel) => (await page.locator(sel).textContent()).trim();

before(async () => {
  await server.start();
  if (proxy) {
    await proxy.start(server.port);
    pageUrl = `${proxy.origin}${basePath}?test`;
    pageOrigin = proxy.origin;
  } else {
    pageUrl = `${server.base}/?test`;
    pageOrigin = `http://127.0.0.1:${server.port}`;
  }
  profileDir = fs.mkdtempSync(path.join(os.tmpdir(), 'hstsim-chromium-'));
  browser = await chromium.launchPersistentContext(profileDir, {
    executablePath: chromiumPath,
    headless: true,
    viewport: { width: 1280, height: 720 },
    acceptDownloads: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-quic',
      '--no-first-run', '--disable-component-update', '--disable-sync', ...(proxy ? proxy.chromiumArgs : [])],
  });
  await browser.clock.install(); // the page's time, flowing as real time until a test holds it
  page = browser.pages()[0] || await browser.newPage();
  // Which runtime and browser this run used, so that drift (a newer Node.js, a Chromium update)
  // shows in the log at once; the same line goes to a file that ./dev.sh test prints.
  const pw = createRequire(path.join(webDir, 'package.json'))('playwright-core/package.json').version;
  const cdp = await browser.newCDPSession(page);
  const { product } = await cdp.send('Browser.getVersion');
  await cdp.detach();
  const versions = `Node.js ${process.version}, playwright-core ${pw}, ${product} (${chromiumPath})`;
  console.log(`dashboard_e2e: ${versions}`);
  fs.writeFileSync(path.join(outDir, 'versions.txt'), versions + '\n');
  page.on('console', (m) => {
    if (m.type() !== 'error' && m.type() !== 'warning') return;
    const t = m.text();
    if (tolerateWsFailures && /WebSocket connection to .* failed|ERR_CONNECTION_REFUSED/.test(t)) return;
    // The browser's echo of a 502 that nginx gives while hstsim is down (the response rule below).
    if (tolerateWsFailures && proxy && /the server responded with a status of 502/.test(t)) return;
    problems.push(`console ${m.type()}: ${t}`);
  });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => {
    if (tolerateWsFailures) return;
    // A download the page hands to the browser is "aborted" for the page; it is not a failure.
    if (/\/api\/(trace\?.*format=csv|session\/scenario)/.test(r.url())) return;
    if (navigating && r.failure()?.errorText === 'net::ERR_ABORTED') return;
    problems.push(`request failed: ${r.url()} ${r.failure()?.errorText}`);
  });
  page.on('websocket', (ws) => sockets.push(ws.url()));
  page.on('request', (r) => {
    const u = r.url();
    const wsOrigin = pageOrigin.replace(/^http/, 'ws');
    if (!u.startsWith(`${pageOrigin}/`) && !u.startsWith(`${wsOrigin}/`) && !u.startsWith('data:') && !u.startsWith('blob:')) external.push(u);
    const url = new URL(u);
    if (url.pathname.endsWith('/api/trace') && !url.searchParams.has('format')) tracesAsked.push(url.searchParams);
  });
  page.on('response', (r) => {
    // nginx answers 502 while hstsim is down on purpose.
    if (r.status() >= 400 && !(tolerateWsFailures && proxy && r.status() === 502)) problems.push(`HTTP ${r.status()} ${r.url()}`);
  });
});

after(async () => {
  try { if (browser) await browser.close(); } catch { /* already gone */ }
  await server.stop();
  if (proxy) await proxy.stop();
  if (profileDir) fs.rmSync(profileDir, { recursive: true, force: true });
});

// ------------------------------------------------------------------------------------------------

test('the page loads from the server alone, connects and shows no console errors', { timeout: 30000 }, async () => {
  await page.goto(pageUrl);
  await page.waitForSelector('#conn-status[data-state="open"]', { timeout: 10000 });
  assert.equal(await text('#scenario-name'), 'paper-case2');
  assert.equal(await page.locator('.plot-card').count(), 7, 'seven charts');
  assert.ok(await page.locator('.plot-card canvas').count() >= 7, 'every chart has its canvas');
  await waitFor('the preset list', async () => (await page.locator('#preset option').count()) >= 5);
  await waitFor('the current gains in the gain panel', async () => (await page.inputValue('#gain-r2')) === '2');
  // The panel lists exactly the gains the server's table has, in its order, and GET /api/gains
  // answers with the same names.
  const schema = (await server.get('/api/gains/schema')).body;
  const names = schema.gains.map((g) => g.name);
  assert.deepEqual(await js(() => [...document.querySelectorAll('#gain-fields input')].map((i) => i.name)), names);
  assert.deepEqual(await js(() => [...document.querySelectorAll('#gain-switching option')].map((o) => o.value)), schema.switching);
  assert.deepEqual(Object.keys((await server.get('/api/gains')).body).sort(), [...names, 'switching'].sort());
  assert.equal(await page.getAttribute('label[for="gain-gamma_rho"]', 'title'), `gamma_rho: ${schema.gains.find((g) => g.name === 'gamma_rho').description} [kg s^2/m^2]`);
  assert.equal(await text('#healthy-true'), '16');
  assert.equal(await text('#healthy-est'), '20', 'case 2 starts at 80 % of the truth: 1/rho_knu = 20');
  assert.equal(await js(() => typeof globalThis.uPlot), 'function', 'uPlot was served by hstsim');
  // The page's globals beyond a fresh window's (a same-origin frame's, Playwright's clock aside):
  // uPlot's IIFE build and, with ?test, the test hook; its own state stays in its modules.
  const added = () => js(() => {
    const frame = document.createElement('iframe');
    document.body.append(frame);
    const fresh = new Set(Object.getOwnPropertyNames(frame.contentWindow));
    frame.remove();
    return Object.getOwnPropertyNames(globalThis).filter((n) => !fresh.has(n) && !n.startsWith('__pw')).sort();
  });
  assert.deepEqual(await added(), ['__hstsimTestHook', 'uPlot']);
  await page.waitForTimeout(500);
  assert.deepEqual(problems, []);
  assert.deepEqual(external, [], `nothing is fetched from outside ${pageOrigin}`);
  if (proxy) {
    assert.equal(await js(() => location.href), pageUrl, 'loaded through nginx, under the mount');
    assert.equal(sockets.at(-1), `${proxy.origin.replace(/^https/, 'wss')}${basePath}ws`);
  }
});

test('starting the simulation makes the error plot grow', { timeout: 30000 }, async () => {
  const drawn = () => js(() => ({ ...__hstsimTestHook.snapshot().plots.info, len: __hstsimTestHook.store().length }));
  const before0 = await drawn();
  const pixels0 = await js(() => document.querySelector('#plot-e canvas').toDataURL());
  await page.selectOption('#speed', '100');
  await waitFor('speed 100 on the server', async () => (await server.state()).speed === 100);
  await page.click('#btn-run');
  await waitFor('running on the server', async () => (await server.state()).running === true);
  await waitFor('the run/pause button to say Pause', async () => (await text('#btn-run')) === 'Pause');
  const grown = await waitFor('e(t) to cover 40 s', async () => {
    const i = await drawn();
    return i.lastT > 40 && i.points > before0.points + 50 && i.len > before0.len + 200 ? i : null;
  });
  assert.ok(grown.xmax > before0.xmax);
  assert.notEqual(await js(() => document.querySelector('#plot-e canvas').toDataURL()), pixels0, 'the canvas changed');
  // What is plotted is the server's e(t): one stored sample against /api/trace at the same time.
  const s = await js(() => { const st = __hstsimTestHook.store(); const i = st.length >> 1; return { t: st.at('t', i), e: st.at('e', i) }; });
  const tr = (await server.get(`/api/trace?from=${s.t}&to=${s.t}`)).body;
  assert.equal(tr.t.length, 1, `one trace row at t = ${s.t}`);
  assert.ok(Math.abs(tr.e[0] - s.e) <= 1e-6 * Math.abs(tr.e[0]) + 1e-12, `e(${s.t}) plotted ${s.e}, served ${tr.e[0]}`);
});

test('the page asks for the compact stream and plots the server\'s values to float32', { timeout: 30000 }, async () => {
  // Negotiated: the server answered the page's subprotocol, and every batch came binary.
  const got = await waitFor('50 binary frames', async () => {
    const { stream } = await snap();
    const r = { protocol: stream.protocol, ...stream.received };
    return r.binary > 50 ? r : null;
  });
  assert.equal(got.protocol, 'hstsim.binary.v1', 'the subprotocol the server chose');
  assert.equal(got.textSamples, 0, 'no JSON batch on the compact stream');
  // The values: rows of the store (what the plots draw) against /api/trace's full doubles at the
  // same times. t, x and xm are float64 and exact (the JSON stream's 7 digits would not be);
  // the rest are each double rounded to float32 (relative error at most 2^-24).
  await setRunning(false);
  const rows = await js(() => {
    const out = [];
    const st = __hstsimTestHook.store();
    const n = st.length;
    for (let k = 1; k <= 12; k++) {
      const i = Math.floor((k * (n - 1)) / 13);
      const row = {};
      for (const c of st.columns()) row[c] = st.at(c, i);
      out.push(row);
    }
    return out;
  });
  const exact = new Set(['t', 'x', 'xm']);
  let compared = 0;
  for (const row of rows) {
    const tr = (await server.get(`/api/trace?from=${row.t}&to=${row.t}`)).body;
    assert.equal(tr.t.length, 1, `one trace row at t = ${row.t}`);
    for (const [c, v] of Object.entries(row)) {
      if (!Array.isArray(tr[c])) continue;
      const want = tr[c][0];
      if (want === null) { assert.ok(Number.isNaN(v), `${c}(${row.t}) = ${v}, served null`); continue; }
      if (exact.has(c)) assert.equal(v, want, `${c}(${row.t}) exact`);
      else assert.ok(Math.abs(v - want) <= 2 ** -24 * Math.abs(want), `${c}(${row.t}) plotted ${v}, served ${want}`);
      compared++;
    }
  }
  assert.ok(compared >= 12 * 15, `values compared: ${compared}`);
  // Left paused: the next test injects a fault that must have 150 s before the one at 600 s.
});

test('a stuck-motor fault injected from the panel reaches the server, the log and the estimate', { timeout: 40000 }, async () => {
  // Paused, and stepped from the toolbar rather than run: at 100x a loaded machine would otherwise
  // let the run reach the scenario's own fault at 600 s before this one has had its 150 s.
  await setRunning(false);
  const stepCount0 = await page.inputValue('#step-count');
  /** Steps the paused run n times (1 ms each) with the toolbar, until the page shows the new time. */
  const step = async (n) => {
    const t = (await server.state()).t;
    await page.fill('#step-count', String(n));
    await page.click('#btn-step');
    await waitFor(`${n} steps on the page`, async () =>
      (await js(() => parseFloat(document.getElementById('sim-time').textContent))) >= Math.floor(10 * (t + n / 1000 - 0.05)) / 10, 20000);
  };
  await page.fill('#fault-motor', '5');
  await page.selectOption('#fault-kind', 'stuck');
  await page.fill('#fault-force', '2e5');
  await page.selectOption('#fault-when', 'now');
  await page.click('#btn-fault');
  await waitFor('the fault on the server', async () => (await server.get('/api/faults')).body.some((x) => x.motor === 5));
  await step(1000);
  const st = await waitFor('the fault in /api/state', async () => {
    const s = await server.state();
    const f = s.faults.find((x) => x.motor === 5 && x.active);
    return f && s.sample.healthy === 15 ? { s, f } : null;
  });
  assert.deepEqual(st.f.force, [{ const: 200000 }]);
  assert.equal(st.f.kind, 'force');
  const tInj = st.f.from;
  assert.ok(tInj < 500, `injected before the scenario's own fault at 600 s (t = ${tInj})`);
  await waitFor('the event log entry', async () => {
    const t = await page.locator('#event-log li[data-kind="fault_injected"]').allTextContents();
    return t.some((x) => /motor 5/.test(x));
  });
  await waitFor('the fault in the panel list', async () => (await page.locator(`#fault-list tr[data-fault-id="${st.f.id}"]`).count()) === 1);
  await waitFor('the truth in the status line', async () => (await text('#healthy-true')) === '15');
  assert.ok((await snap()).plots.faults.some((m) => Math.abs(m.t - tInj) < 1e-6 && !m.end), 'a fault marker at the injection time');

  // The adaptation's view: 1/rho_knu sits at its initial 20 until the fault, then moves toward
  // the new truth, 15 (not monotonically: the speed transitions stir it, hence the margin).
  await step(150000 - 1000 + 500); // to 150.5 s after the fault
  await page.fill('#step-count', stepCount0);
  assert.ok((await server.state()).t > tInj + 150, '150 s of simulated time after the fault');
  const seen = await js((t) => {
    const s = __hstsimTestHook.store();
    const at = (tt) => { const i = Math.min(s.length - 1, s.lowerBound(tt)); return { t: s.at('t', i), est: s.at('healthy_est', i), truth: s.at('healthy', i) }; };
    return { before: at(t - 1), after: at(t + 150), now: at(Infinity) };
  }, tInj);
  // Paused: what the status line shows is the server's estimate now.
  seen.shown = (await server.state()).estimates.healthy_est;
  assert.equal(seen.before.truth, 16);
  assert.equal(seen.after.truth, 15);
  assert.ok(Math.abs(seen.before.est - 20) < 0.01, `estimate at its start value before the fault: ${JSON.stringify(seen.before)}`);
  const gap0 = Math.abs(seen.before.est - 15);
  assert.ok(Math.abs(seen.after.est - 15) < gap0 - 0.2, `150 s after the fault the estimate is nearer 15: ${JSON.stringify(seen)}`);
  assert.ok(Math.abs(seen.now.est - 15) < gap0 - 0.2, `and now: ${JSON.stringify(seen)}`);
  assert.equal(Number(await text('#healthy-est')).toFixed(2), seen.shown.toFixed(2), 'the status line shows it');
  assert.equal(await text('#healthy-true'), '15');
});

test('scheduled and time-varying faults, loss of effectiveness, lock_in_place, a refusal at its field, and repair', { timeout: 30000 }, async () => {
  await setRunning(false);
  const t = (await server.state()).t;
  const inject = async (setup) => {
    const before = new Set((await server.get('/api/faults')).body.map((f) => f.id));
    await setup();
    await page.click('#btn-fault');
    return waitFor('the new fault', async () => (await server.get('/api/faults')).body.find((f) => !before.has(f.id)));
  };
  // The paper's time-varying failure on its basis, at a simulated time ahead.
  const tv = await inject(async () => {
    await page.fill('#fault-motor', '7');
    await page.selectOption('#fault-kind', 'timevarying');
    await page.fill('#fault-A', '2e5');
    await page.selectOption('#fault-when', 'at');
    await page.fill('#fault-at', String(Math.round(t + 50)));
  });
  assert.equal(tv.motor, 7);
  assert.equal(tv.pending, true);
  assert.equal(tv.from, Math.round(t + 50));
  assert.deepEqual(tv.force, [{ const: 200000 }, { sine: { amp: 200000, omega: 0.05, phase: -30 } }]);
  await waitFor('the scheduled time marked on the plots', async () => (await snap()).plots.faults.some((m) => m.t === tv.from && !m.end));
  await waitFor('the pending fault in the list', async () => (await page.locator(`#fault-list tr.pending[data-fault-id="${tv.id}"]`).count()) === 1);
  // Loss of effectiveness with an unparameterizable term, now.
  await page.selectOption('#fault-when', 'now');
  const eff = await inject(async () => {
    await page.fill('#fault-motor', '8');
    await page.selectOption('#fault-kind', 'effectiveness');
    await page.fill('#fault-eff', '0.5');
    await page.check('#fault-unparam');
    await page.fill('#fault-unparam-amp', '500');
    await page.fill('#fault-unparam-omega', '0.09');
    await page.fill('#fault-unparam-bound', '500');
  });
  assert.equal(eff.kind, 'effectiveness');
  assert.equal(eff.effectiveness, 0.5);
  assert.deepEqual(eff.unparam, [{ sine: { amp: 500, omega: 0.09, phase: 0 } }]);
  assert.equal(eff.unparam_bound, 500);
  await page.uncheck('#fault-unparam');
  const lock = await inject(async () => {
    await page.fill('#fault-motor', '9');
    await page.selectOption('#fault-kind', 'lock_in_place');
  });
  assert.equal(lock.kind, 'lock_in_place');
  // A motor that does not exist: the server's message next to the motor field.
  const count = (await server.get('/api/faults')).body.length;
  await page.fill('#fault-motor', '99');
  await page.click('#btn-fault');
  await waitFor('the refusal next to motor', async () => /out of range/.test(await text('[data-error-for="motor"]')));
  assert.equal((await server.get('/api/faults')).body.length, count, 'nothing injected');
  await page.fill('#fault-motor', '5');
  // Repair the three from the list.
  for (const f of [tv, eff, lock]) {
    await page.click(`#fault-list tr[data-fault-id="${f.id}"] button[data-repair]`);
    // Repaired: no longer active nor pending (a pending one is listed as cancelled).
    await waitFor(`fault ${f.id} repaired`, async () =>
      (await server.get('/api/faults')).body.some((x) => x.id === f.id && !x.active && !x.pending));
    await waitFor(`fault ${f.id} without its Repair button`, async () =>
      (await page.locator(`#fault-list tr[data-fault-id="${f.id}"] button[data-repair]`).count()) === 0);
  }
  await waitFor('the repairs in the event log', async () => (await page.locator('#event-log li[data-kind="fault_repaired"]').count()) >= 3);
  await page.click('#btn-step'); // the truth follows at the next step: motor 5 is still failed
  await waitFor('15 healthy motors again', async () => (await server.state()).sample.healthy === 15);
});

test('paused, the plots show the whole run; drag zooms, the wheel zooms, Shift+drag pans, Reset zoom restores', { timeout: 30000 }, async () => {
  await setRunning(false);
  const tNow = (await server.state()).t;
  const whole = await waitFor('the whole run from /api/trace', async () => {
    const { plots } = await snap();
    const b = { t0: plots.t0, t1: plots.t1, label: await text('#view-label') };
    return b.t0 === 0 && Math.abs(b.t1 - tNow) < 0.2 ? b : null;
  });
  assert.match(whole.label, /whole run/);
  const box = await page.locator('#plot-e .u-over').boundingBox();
  const y = box.y + box.height / 2;
  // Drag-select the second quarter of the time axis.
  await page.mouse.move(box.x + box.width * 0.25, y);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width * 0.5, y, { steps: 6 });
  await page.mouse.up();
  const zoomed = (await snap()).view;
  assert.equal(zoomed.mode, 'range');
  assert.match(await text('#view-label'), /^zoomed: /);
  const q = tNow / 4;
  assert.ok(Math.abs(zoomed.t0 - q) < 0.05 * tNow && Math.abs(zoomed.t1 - 2 * q) < 0.05 * tNow, `zoomed to ${zoomed.t0}..${zoomed.t1} of ${tNow}`);
  await waitFor('the zoomed range fetched at full resolution', async () => js(() => {
    const h = __hstsimTestHook;
    const e = h.plot(h.plotIds()[0]).data[0];
    const { plots } = h.snapshot();
    return e.length > 100 && e[0] <= plots.t0 + 1 && e[e.length - 1] >= plots.t1 - 1;
  }));
  // Every chart shares the time axis.
  assert.ok(await js(() => {
    const h = __hstsimTestHook;
    const { plots } = h.snapshot();
    return h.plotIds().every((id) => { const { x } = h.plot(id); return x.min === plots.t0 && x.max === plots.t1; });
  }));
  // Wheel: zoom in around the cursor.
  await page.mouse.move(box.x + box.width / 2, y);
  await page.mouse.wheel(0, -300);
  const wheeled = await waitFor('a narrower range', async () => {
    const { view } = await snap();
    const v = [view.t0, view.t1];
    return v[1] - v[0] < 0.8 * (zoomed.t1 - zoomed.t0) ? v : null;
  });
  // Shift+drag: pan left by about a quarter of the range.
  await page.keyboard.down('Shift');
  await page.mouse.move(box.x + box.width * 0.4, y);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width * 0.65, y, { steps: 5 });
  await page.mouse.up();
  await page.keyboard.up('Shift');
  const panned = await snap().then(({ view }) => [view.t0, view.t1]);
  const span = wheeled[1] - wheeled[0];
  assert.ok(Math.abs((panned[1] - panned[0]) - span) < 1e-6 * span + 1e-9, 'panning keeps the span');
  assert.ok(Math.abs((wheeled[0] - panned[0]) - 0.25 * span) < 0.05 * span, `panned by a quarter: ${wheeled} -> ${panned}`);
  await page.click('#btn-zoom-reset');
  await waitFor('the whole run again', async () => snap().then(({ plots }) => plots.t0 === 0 && Math.abs(plots.t1 - tNow) < 0.2));
  assert.match(await text('#view-label'), /whole run/);
});

test('changing r2 in the gain panel changes /api/gains', { timeout: 20000 }, async () => {
  await setRunning(false);
  await page.fill('#gain-r2', '2.5');
  await page.click('#btn-gains');
  await waitFor('r2 = 2.5 on the server', async () => (await server.get('/api/gains')).body.r2 === 2.5);
  await waitFor('the panel showing it', async () => (await text('#gain-current-r2')) === '= 2.5');
  await waitFor('a gains event in the log', async () => (await page.locator('#event-log li[data-kind="gains"]').count()) >= 1);
  assert.equal(await text('#gain-error-r2'), '');
});

test('a negative gain shows the server error next to its field and changes nothing', { timeout: 20000 }, async () => {
  const gains0 = (await server.get('/api/gains')).body;
  const refusal = await server.post('/api/gains', { r2: -1 }); // what the server says, for comparison
  assert.equal(refusal.status, 400);
  assert.equal(refusal.body.error.field, 'r2');
  await page.fill('#gain-r2', '-1');
  await page.click('#btn-gains');
  await waitFor('the error next to r2', async () => (await text('#gain-error-r2')) === refusal.body.error.message);
  assert.ok(await page.locator('#gain-error-r2').isVisible());
  assert.equal(await page.locator('#gains-error').isVisible(), false, 'shown at the field, not under the panel');
  assert.deepEqual((await server.get('/api/gains')).body, gains0, 'nothing changed');

  // Another field: the message moves to it.
  await page.click('#btn-gains-revert');
  await page.fill('#gain-gamma_xi', '-3');
  await page.click('#btn-gains');
  await waitFor('the error next to gamma_xi', async () => /must be >= 0/.test(await text('#gain-error-gamma_xi')));
  assert.equal(await text('#gain-error-r2'), '');
  assert.deepEqual((await server.get('/api/gains')).body, gains0, 'nothing changed');
  await page.click('#btn-gains-revert');
});

test('the snapshot button shows the server\'s PNG', { timeout: 30000 }, async () => {
  await page.click('#btn-snapshot');
  const outcome = await waitFor('a decoded snapshot image or a refusal', async () => {
    if (await page.locator('#snapshot-error').isVisible()) return 'refused';
    return (await js(() => {
      const img = document.getElementById('snapshot-img');
      return !img.hidden && img.complete && img.naturalWidth > 0 ? img.decode().then(() => img.naturalWidth) : 0;
    })) > 0 ? 'image' : null;
  }, 25000);
  assert.equal(outcome, 'image', `the page shows: ${await text('#snapshot-error')}`);
  const size = await js(() => { const i = document.getElementById('snapshot-img'); return [i.naturalWidth, i.naturalHeight]; });
  assert.deepEqual(size, [1280, 720]);
});

test('CSV and MAT downloads and session export', { timeout: 20000 }, async () => {
  const [csv] = await Promise.all([page.waitForEvent('download'), page.click('#lnk-csv')]);
  const rows = fs.readFileSync(await csv.path(), 'utf8').trim().split('\n');
  assert.match(rows[0], /^t,x,v,xm,vm,e,ev,/);
  assert.ok(rows.length > 1000, `rows: ${rows.length}`);
  // The MAT link: the same replay as a MAT v5 file (its 116-byte text header, then matio's data).
  const [mat] = await Promise.all([page.waitForEvent('download'), page.click('#lnk-mat')]);
  assert.equal(mat.suggestedFilename(), 'trace.mat');
  const bytes = fs.readFileSync(await mat.path());
  assert.match(bytes.subarray(0, 116).toString('latin1'), /^MATLAB 5\.0 MAT-file, written by hstsim .*paper-case2/);
  assert.ok(bytes.length > 8 * rows.length, `a MAT file of ${bytes.length} bytes for ${rows.length} CSV lines`);
  const [session] = await Promise.all([page.waitForEvent('download'), page.click('#lnk-session')]);
  assert.match(session.suggestedFilename(), /paper-case2-session\.json$/);
  const sc = JSON.parse(fs.readFileSync(await session.path(), 'utf8'));
  assert.ok(sc.schedule.some((c) => c.op === 'fault' && c.motor === 5), 'the injected fault is in the session');
  assert.ok(sc.schedule.some((c) => c.op === 'gains' && c.r2 === 2.5), 'the gain change is in the session');
});

test('a scenario file is validated by the server; a good one loads', { timeout: 30000 }, async () => {
  await setRunning(false);
  const base = (await server.get('/api/scenario')).body;
  const bad = structuredClone(base);
  bad.train.motors = 0;
  const refusal = await server.post('/api/scenario', bad);
  assert.equal(refusal.status, 400);
  const t0 = (await server.state()).t;
  await page.setInputFiles('#scenario-file', { name: 'bad.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(bad)) });
  await waitFor('the refusal next to the file control', async () => {
    const t = await text('#scenario-error');
    return t.includes(refusal.body.error.message) && t.includes(refusal.body.error.field);
  });
  const s1 = await server.state();
  assert.equal(s1.scenario, 'paper-case2');
  assert.equal(s1.t, t0, 'nothing changed');

  const good = structuredClone(base);
  good.name = 'paper-case2-4000s';
  good.duration = 4000;
  await page.setInputFiles('#scenario-file', { name: 'good.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(good)) });
  await waitFor('the uploaded scenario on the server', async () => {
    const s = await server.state();
    return s.scenario === 'paper-case2-4000s' && s.duration === 4000 && s.t === 0;
  });
  await waitFor('its name on the page', async () => (await text('#scenario-name')) === 'paper-case2-4000s');
  assert.equal(await page.locator('#scenario-error').isVisible(), false);
});

test('the controller picker reloads the scenario with a baseline and back', { timeout: 30000 }, async () => {
  for (const kind of ['pid', 'fixed_gain', 'adaptive']) {
    await page.selectOption('#controller-kind', kind);
    await page.click('#btn-controller');
    await waitFor(`controller.kind = ${kind}`, async () => (await server.get('/api/scenario')).body.controller.kind === kind);
    assert.equal(await page.locator('#controller-error').isVisible(), false);
  }
  assert.equal((await server.state()).scenario, 'paper-case2-4000s');
});

// A live comparison: the picker loads three controllers side by side; each run is drawn in its
// own colour where its values put it, named in the legend, its metrics in the table as the server
// has them; its history comes back on reconnecting; a plain scenario removes it all.
/** The page, when a test runs alone (node --test-name-pattern) and no earlier one loaded it. */
async function pageLoaded() {
  if (await js(() => !!globalThis.__hstsimTestHook).catch(() => false)) return;
  await page.goto(pageUrl);
  await page.waitForSelector('#conn-status[data-state="open"]', { timeout: 10000 });
}

test('a comparison picked on loading: every run drawn in its colour, named, its metrics in the table', { timeout: 60000 }, async () => {
  await pageLoaded();
  await setRunning(false);
  const base = (await server.get('/api/scenario')).body;
  const kinds = ['adaptive', 'fixed_gain', 'pid'];
  await waitFor('the preset list', async () => (await page.locator('#preset option').count()) >= 5);
  await page.selectOption('#preset', 'paper-case2');
  for (const k of kinds) await page.check(`#compare-picker input[value="${k}"]`);
  await page.click('#btn-load-preset');
  await waitFor('three runs on the server', async () => {
    const s = await server.state();
    return s.scenario === 'paper-case2' && s.t === 0 && s.runs.map((r) => r.name).join() === kinds.join();
  });
  assert.equal(await page.locator('#scenario-error').isVisible(), false);
  // 450 s stepped from the toolbar rather than run: at 100x the pause of a loaded machine came
  // late, past 600 s, and the history on reconnecting below (the last ten minutes) then no longer
  // started at 0.
  const stepCount0 = await page.inputValue('#step-count');
  await page.fill('#step-count', '450000');
  await page.click('#btn-step');
  await waitFor('450 s stepped', async () => Math.abs((await server.state()).t - 450) < 1e-6, 30000);
  await page.fill('#step-count', stepCount0);
  const s = await server.state();
  assert.ok(s.runs.every((r) => r.metrics.max_abs_e_after_100s > 0), 'metrics past 100 s');

  // The legend over the error plot names every run, the primary first, in the plot's colours.
  await waitFor('the legend naming the runs', async () =>
    (await page.locator('#plot-e .run-legend li').allTextContents()).join() === kinds.join());
  assert.equal(await page.locator('#plot-e .run-legend').isVisible(), true);
  // Each run's colour as its legend item shows it; the primary's is the plot's own.
  const legend = await js(() => [...document.querySelectorAll('#plot-e .run-legend li')]
    .map((li) => [li.textContent, li.style.getPropertyValue('--run-colour').trim()]));
  assert.equal(legend[0][1], '#c62828', 'the primary in the error plot\'s colour');
  const colours = Object.fromEntries(legend.slice(1));
  assert.deepEqual(Object.keys(colours), ['fixed_gain', 'pid']);
  assert.notEqual(colours.fixed_gain, colours.pid);
  for (const id of ['ev', 'F']) {
    assert.deepEqual(await page.locator(`#plot-${id} .run-legend li`).allTextContents(), kinds, `the ${id} plot's legend`);
  }
  const uLegend = await text('#plot-e .u-legend');
  assert.ok(uLegend.includes('fixed_gain') && uLegend.includes('pid'), `uPlot's legend: ${uLegend}`);

  // The metrics table: a row per run with the server's numbers (paused: GET /api/state's).
  const shown = await waitFor('the table with the server\'s metrics', async () => {
    const rows = await js(() => [...document.querySelectorAll('#compare-rows tr')].map((tr) => ({
      run: tr.dataset.run,
      cells: Object.fromEntries([...tr.querySelectorAll('td[data-metric]')].map((td) => [td.dataset.metric, { value: td.dataset.value, text: td.textContent }])),
    })));
    if (rows.length !== 3) return null;
    const same = rows.every((row, i) => row.run === s.runs[i].name &&
      ['max_abs_e', 'rms_e', 'max_abs_e_after_100s', 'max_abs_F'].every((m) => row.cells[m].value === String(s.runs[i].metrics[m])));
    return same ? rows : null;
  });
  assert.equal(await page.locator('#panel-compare').isVisible(), true);
  shown.forEach((row, i) => {
    const m = s.runs[i].metrics;
    const close = (txt, v) => Math.abs(Number(txt) - v) <= 5e-4 * Math.abs(v);
    assert.ok(close(row.cells.max_abs_e.text, m.max_abs_e * 1e3), `${row.run} max |e| ${row.cells.max_abs_e.text} mm`);
    assert.ok(close(row.cells.rms_e.text, m.rms_e * 1e3), `${row.run} RMS e ${row.cells.rms_e.text} mm`);
    assert.ok(close(row.cells.max_abs_e_after_100s.text, m.max_abs_e_after_100s * 1e3), `${row.run} after 100 s`);
    assert.ok(close(row.cells.max_abs_F.text, m.max_abs_F * 1e-3), `${row.run} max |F| ${row.cells.max_abs_F.text} kN`);
    assert.equal(row.cells.status.text, s.runs[i].status);
  });

  // Pixels: zoomed past the start (every run's /api/trace over the range, so that the y axis
  // spreads the runs apart); at times where the three curves lie apart, the error plot's canvas
  // has each run's colour where that run's e puts it.
  const asked = tracesAsked.length;
  const zoomAnswer = page.waitForResponse((r) => /\/api\/trace\?/.test(r.url()) && new URL(r.url()).searchParams.has('from'));
  // Drag-select 120 s .. 441 s on the error plot, where its time axis has them.
  const over = await page.locator('#plot-e .u-over').boundingBox();
  const [x120, x441] = await js(() => [120, 441].map((t) => __hstsimTestHook.plot('e').pos(t, 'x', false)));
  await page.mouse.move(over.x + x120, over.y + over.height / 2);
  await page.mouse.down();
  await page.mouse.move(over.x + x441, over.y + over.height / 2, { steps: 6 });
  await page.mouse.up();
  assert.equal((await zoomAnswer).status(), 200);
  await waitFor('every run in the zoomed error plot', async () => js(() => {
    const u = __hstsimTestHook.plot('e');
    const t = u.data[0];
    return u.series === 4 && u.data.length === 4 && [1, 2, 3].every((k) => u.data[k].some((v) => v !== null && v !== undefined)) &&
      t[0] > 110 && t[0] < 121 && t[t.length - 1] > 439;
  }));
  // The runs came in one answer (runs=all), never asked for one by one: a scenario loaded between
  // two such requests made the second a 404.
  const zoomAsks = tracesAsked.slice(asked);
  assert.ok(zoomAsks.some((q) => q.get('runs') === 'all' && q.get('from') !== null), `the zoom's trace requests: ${zoomAsks.map(String)}`);
  assert.deepEqual(zoomAsks.filter((q) => q.get('runs') !== 'all' || q.has('run')).map(String), []);
  await page.waitForTimeout(300); // the frame after the data
  await page.screenshot({ path: path.join(outDir, 'dashboard-compare.png') });
  const seen = await js((want) => {
    const h = __hstsimTestHook;
    const u = h.plot('e');
    const d = u.data;
    const { left, top, width, height } = u.bbox;
    const canvas = document.querySelector('#plot-e .uplot canvas');
    const W = canvas.width;
    const img = canvas.getContext('2d').getImageData(0, 0, W, canvas.height).data; // one readback
    const faults = h.snapshot().plots.faults.map((f) => u.pos(f.t, 'x'));
    const rgb = (hex) => [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16));
    const targets = want.map(rgb);
    const px = (x, y) => Array.from(img.slice(4 * (y * W + x), 4 * (y * W + x) + 4));
    // The pixel nearest in colour to `c` within 3 px of (x, y).
    const best = (x, y, c) => {
      let b = null;
      for (let dy = -3; dy <= 3; dy++) {
        for (let dx = -1; dx <= 1; dx++) {
          const p = px(Math.round(x) + dx, Math.round(y) + dy);
          const dist = p[3] < 128 ? Infinity : Math.hypot(p[0] - c[0], p[1] - c[1], p[2] - c[2]);
          if (!b || dist < b.dist) b = { dist, p };
        }
      }
      return b;
    };
    const found = [];
    for (let i = 1; i + 1 < d[0].length && found.length < 3; i++) {
      const x = u.pos(d[0][i], 'x');
      if (x < left + 10 || x > left + width - 10 || faults.some((f) => Math.abs(f - x) < 8)) continue;
      const spans = [1, 2, 3].map((k) => {
        const ys = [d[k][i - 1], d[k][i], d[k][i + 1]];
        if (ys.some((v) => v === null || v === undefined)) return null;
        const p = ys.map((v) => u.pos(v, 'y'));
        return { y: p[1], lo: Math.min(...p), hi: Math.max(...p) };
      });
      if (spans.some((sp) => !sp || sp.lo < top + 20 || sp.hi > top + height - 4)) continue;
      const apart = spans.every((a, j) => spans.every((b, k) => j === k || a.hi + 8 < b.lo || b.hi + 8 < a.lo));
      if (!apart) continue;
      found.push({ t: d[0][i], x, at: spans.map((sp, k) => ({ y: sp.y, ...best(x, sp.y, targets[k]) })) });
      i += 20; // a few places well apart
    }
    return found;
  }, ['#c62828', colours.fixed_gain, colours.pid]);
  assert.ok(seen.length >= 1, 'a time where the three runs lie apart in the error plot');
  for (const place of seen) {
    place.at.forEach((hit, k) => {
      assert.ok(hit.dist < 60, `${kinds[k]}'s colour at t = ${place.t} s, y = ${hit.y.toFixed(1)} px: found ${JSON.stringify(hit.p)} (distance ${hit.dist})`);
    });
  }
  await page.click('#btn-zoom-reset');

  // The histories of the other runs come with the reconnection, as the primary's does: the 2 s
  // stepped while the link is down reach every run's store only through it.
  const tAway = (await server.state()).t;
  await dropLinkWhile(async () => {
    assert.equal((await server.post('/api/control', { action: 'step', steps: 2000 })).status, 200); // 2 s while away
  });
  const tEnd = (await server.state()).t;
  assert.ok(Math.abs(tEnd - (tAway + 2)) < 1e-6, `stepped 2 s while away: ${tAway} -> ${tEnd}`);
  const primaryEnd = await waitFor('the primary\'s history', async () => js((t) => {
    const st = __hstsimTestHook.store();
    return st.length > 1000 && st.lastT > t + 1 ? st.lastT : null;
  }, tAway));
  assert.ok(Math.abs(primaryEnd - tEnd) < 0.011, `the history ends where the run stands: ${primaryEnd} vs ${tEnd}`);
  let held = null; // what the stores last held, for the message
  const filled = await waitFor('each run\'s history in its store', async () => {
    const r = held = await js((away) => __hstsimTestHook.snapshot().runs.others.map((name) => {
      const st = __hstsimTestHook.store(name);
      let gap = 0; // its samples of the 2 s away (thinned, as the history of a long run is)
      for (let i = st.lowerBound(away + 0.005); i < st.length && st.at('t', i) <= away + 2 + 1e-9; ++i) ++gap;
      return { name, n: st.length, first: st.firstT, last: st.lastT, gap, e: st.last('e'), F: st.last('F') };
    }), tAway);
    return r.length === 2 && r.every((x) => x.n > 1000 && x.first < 1 && x.last === primaryEnd && x.gap > 0) ? r : null;
  }).catch((e) => assert.fail(`${e.message}; the primary's ends at ${primaryEnd}, the others': ${JSON.stringify(held)}`));
  // Each store holds its own run: the history keeps every peak (min/max thinning), so its largest
  // |e| after 100 s is that run's metric (sampled at 100 Hz where the metric sees every step).
  const s2 = await server.state();
  for (const x of filled) {
    const peak = await js((name) => {
      const st = __hstsimTestHook.store(name);
      let m = 0;
      for (let i = st.lowerBound(100); i < st.length; i++) m = Math.max(m, Math.abs(st.at('e', i)));
      return m;
    }, x.name);
    const want = s2.runs.find((r) => r.name === x.name).metrics.max_abs_e_after_100s;
    assert.ok(Math.abs(peak - want) <= 1e-3 * want, `${x.name}: max |e| after 100 s in its history ${peak} vs its metric ${want}`);
  }

  // A plain run again: no overlays, no legend, no table.
  for (const k of kinds) await page.uncheck(`#compare-picker input[value="${k}"]`);
  await page.click('#btn-load-preset');
  const single = await waitFor('a single run on the server', async () => {
    const st = await server.state();
    return st.t === 0 && st.runs.length === 1 && st.runs[0].name === '' ? st : null;
  });
  await waitFor('the overlays gone', async () => js(() => {
    const h = __hstsimTestHook;
    const charts = h.plotIds().map((id) => h.plot(id)).filter((c) => c.comparesRuns);
    return charts.length === 3 && charts.every((c) => c.series === 1 + c.ownSeries && document.querySelector(`#plot-${c.id} .run-legend`).hidden) &&
      document.getElementById('panel-compare').hidden && JSON.stringify(h.snapshot().runs.names) === '[""]';
  }));
  // The page follows the load the server shows, by its epoch, never an older one.
  await waitFor('the page on the new load', async () => (await snap()).runs.epoch >= single.epoch);
  assert.equal(await page.locator('#plot-e .run-legend').isVisible(), false);
  assert.equal(await page.locator('#panel-compare').isVisible(), false);
  assert.ok(!(await text('#plot-e .u-legend')).includes('pid'));
  // Back to the scenario the later tests expect.
  assert.equal((await server.post('/api/scenario', base)).status, 200);
  await waitFor('the scenario back', async () => (await text('#scenario-name')) === base.name);
});

test('a compared run that diverges is shown diverged with its time while the other goes on', { timeout: 40000 }, async () => {
  await pageLoaded();
  await setRunning(false);
  const base = (await server.get('/api/scenario')).body;
  // A PID too weak to follow: its |e| passes the limit within half a minute; the adaptive law's
  // stays far inside. Its own compare list, from a file (the picker, unticked, leaves it be).
  const sc = structuredClone(base);
  sc.name = 'weak-pid';
  sc.duration = 120;
  sc.limits = { ...(sc.limits || {}), max_abs_e: 5 };
  sc.compare = ['adaptive', { name: 'weak_pid', kind: 'pid', pid: { kp: 10, ki: 0, kd: 10 } }];
  assert.deepEqual(await js(() => [...document.querySelectorAll('#compare-picker input:checked')].length), 0);
  await page.setInputFiles('#scenario-file', { name: 'weak.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(sc)) });
  await waitFor('the comparison on the server', async () => (await server.state()).runs.map((r) => r.name).join() === 'adaptive,weak_pid');
  await waitFor('the picker following the session', async () =>
    (await js(() => [...document.querySelectorAll('#compare-picker input:checked')].map((b) => b.value))).join() === 'adaptive,pid');
  await page.selectOption('#speed', '100');
  await setRunning(true);
  const s = await waitFor('the weak PID diverged and the run at its end', async () => {
    const st = await server.state();
    return st.runs[1].status === 'diverged' && st.t >= 120 ? st : null;
  }, 20000);
  const at = s.runs[1].diverged_at;
  assert.ok(at > 0 && at < 120, `diverged at ${at}`);
  await waitFor('its row: diverged, at its time', async () => {
    const row = await js(() => [...document.querySelectorAll('#compare-rows tr')].map((tr) => ({
      run: tr.dataset.run, status: tr.querySelector('[data-metric="status"]').textContent, state: tr.dataset.status })));
    return row.length === 2 && row[1].run === 'weak_pid' && row[1].state === 'diverged' &&
      row[1].status === `diverged at ${Number(at.toPrecision(5))} s` && row[0].status === s.runs[0].status;
  });
  // Its curve stops where it diverged: its store has nothing finite after that time.
  const after = await js((t) => {
    const st = __hstsimTestHook.store('weak_pid');
    let finite = 0;
    for (let i = st.lowerBound(t + 0.011); i < st.length; i++) if (Number.isFinite(st.at('e', i))) finite++;
    return { finite, lastT: st.lastT };
  }, at);
  assert.equal(after.finite, 0, 'no values after it diverged');
  assert.ok(after.lastT > at + 10, `its rows go on (NaN) with the others' times: ${after.lastT}`);
  // Back to the scenario the later tests expect; the picker follows the plain run.
  assert.equal((await server.post('/api/scenario', base)).status, 200);
  await waitFor('the scenario back, the comparison gone', async () => (await text('#scenario-name')) === base.name &&
    (await js(() => document.getElementById('panel-compare').hidden && !document.querySelector('#compare-picker input:checked'))));
});

test('Reset returns the run to t = 0 and the plots start over', { timeout: 20000 }, async () => {
  await page.selectOption('#speed', '100');
  await setRunning(true);
  await waitFor('some history', async () => (await js(() => __hstsimTestHook.store().lastT)) > 50);
  await page.click('#btn-reset');
  await waitFor('t = 0 on the server', async () => (await server.state()).t < 1e-9);
  await waitFor('paused, as a reset leaves it', async () => (await text('#btn-run')) === 'Start');
  await waitFor('a reset in the event log', async () => (await page.locator('#event-log li[data-kind="control"]').allTextContents()).some((x) => /reset/.test(x)));
  await waitFor('the page to drop the old run', async () => js(() => { const st = __hstsimTestHook.store(); return !(st.lastT > 1) && st.length <= 2; }));
});

test('modes by position are shaded from where the run crossed into them', { timeout: 40000 }, async () => {
  await setRunning(false);
  const base = (await server.get('/api/scenario')).body;
  const sc = structuredClone(base);
  sc.name = 'slope-at-1-km';
  const slope = structuredClone(base.modes[0]);
  delete slope.from;
  slope.at_position = 1000;
  slope.theta_deg = 0.3;
  sc.modes = [structuredClone(base.modes[0]), slope];
  // Only this run's events: the paper run before it has a mode 2 of its own (at 400 s).
  const since = (await server.get('/api/events?since=0')).body.last;
  assert.equal((await server.post('/api/scenario', sc)).status, 200);
  await waitFor('the scenario on the page', async () => (await text('#scenario-name')) === 'slope-at-1-km');
  await page.selectOption('#speed', '100');
  await setRunning(true);
  // The engine's own switch event is the truth the band must start at.
  const crossed = await waitFor('the switch into the slope', async () => {
    const ev = (await server.get(`/api/events?since=${since}`)).body.events;
    return ev.filter((e) => e.kind === 'mode' && e.mode === 2).at(-1) || null;
  });
  const bands = await waitFor('two bands on the page', async () => {
    const m = (await snap()).plots.modes;
    return m.length === 2 ? m : null;
  });
  assert.equal(bands[0].t0, 0);
  assert.equal(bands[0].t1, crossed.t);
  assert.equal(bands[1].t0, crossed.t);
  assert.equal(bands[1].index, 1);
  assert.equal(bands[1].label, (await server.state()).modes[1].label);
  await setRunning(false);
  // Back to the scenario the later tests expect.
  assert.equal((await server.post('/api/scenario', base)).status, 200);
  await waitFor('the scenario back', async () => (await text('#scenario-name')) === base.name);
});

test('a line scenario shows its profile under the distance plot, with the train on it', { timeout: 40000 }, async () => {
  await setRunning(false);
  const base = (await server.get('/api/scenario')).body;
  const lines = (await server.get('/api/lines')).body.lines;
  const file = lines.find((l) => l.file === 'neustadt-bergheim.json');
  assert.ok(file, `the example line is served: ${JSON.stringify(lines)}`);
  const sc = { name: 'on-the-line', line: file.file, controller: { kind: 'adaptive' } };
  const posted = await server.post('/api/scenario', sc);
  assert.equal(posted.status, 200, JSON.stringify(posted.body));
  await waitFor('the scenario on the page', async () => (await text('#scenario-name')) === 'on-the-line');
  const line = (await server.state()).line;
  assert.ok(line && line.sections.from.length > 10);
  await waitFor('the strip shown with the server\'s sections', async () => js((n) => !document.getElementById('line-strip').hidden &&
    __hstsimTestHook.snapshot().line.sections === n, line.sections.from.length));
  assert.equal(await page.locator('#line-strip').isVisible(), true);
  // Pixels: a tunnel's middle is shaded, the train is where the newest sample has it.
  const tunnel = line.sections.tunnel.indexOf(true);
  const mid = (line.sections.from[tunnel] + line.sections.to[tunnel]) / 2;
  await page.selectOption('#speed', '100');
  await setRunning(true);
  await waitFor('the train past 2 km', async () => (await server.state()).sample.x > 2000);
  await setRunning(false);
  await waitFor('the marker at the newest x', async () =>
    js(() => { const h = __hstsimTestHook; const st = h.store(); return h.snapshot().line.trainX === st.at('x', st.length - 1); }));
  // One readback of one row (several would make Chromium warn about readback speed).
  const seen = await js((m) => {
    const h = __hstsimTestHook;
    const canvas = document.querySelector('#line-strip canvas');
    const y = Math.round(canvas.height / 2);
    const row = canvas.getContext('2d').getImageData(0, y, canvas.width, 1).data;
    const px = (x) => Array.from(row.slice(4 * Math.round(h.lineStripPx(x)), 4 * Math.round(h.lineStripPx(x)) + 4));
    const { trainX } = h.snapshot().line;
    return { x: trainX, train: px(trainX), tunnel: px(m), open: px(1000) };
  }, mid);
  assert.deepEqual(seen.train.slice(0, 3), [0xd6, 0x27, 0x28], `the train's red at ${seen.x} m`);
  assert.deepEqual(seen.tunnel.slice(0, 3), [0xcd, 0xc8, 0xbe], 'the tunnel shaded');
  assert.notDeepEqual(seen.open.slice(0, 3), [0xcd, 0xc8, 0xbe], 'open track not shaded');
  // A scenario without a line hides it again.
  assert.equal((await server.post('/api/scenario', base)).status, 200);
  await waitFor('the scenario back', async () => (await text('#scenario-name')) === base.name);
  await waitFor('the strip hidden', async () => js(() => document.getElementById('line-strip').hidden));
});

// At 100x with all ten minutes of history on screen (the hardest case), the page keeps drawing
// the stream: it redraws, the plots' window is the ten minutes and follows the newest samples, and
// it misses no batch but those the server dropped for it as a slow reader (a correct client
// misses nothing else). How fast it redraws is a measurement, not a pass/fail: printed here and
// written to OUT_DIR/dashboard_fps.json, and measured by tests/bench/dashboard_rate.mjs (RESULTS.md).
// Through nginx (its TLS on the same two cores) the same story checks that the stream arrives
// whole.
const smoothName = proxy
  ? 'at 100x through nginx: the page keeps drawing the stream holding 10 minutes of history'
  : 'at 100x: the page keeps drawing the stream holding 10 minutes of history';
/** The server's count of batches dropped for slow /ws readers (GET /metrics). */
async function droppedBatches() {
  const r = await fetch(`${server.base}/metrics`);
  assert.equal(r.status, 200);
  const m = /^hstsim_ws_batches_dropped_total (\S+)$/m.exec(await r.text());
  assert.ok(m, 'hstsim_ws_batches_dropped_total in /metrics');
  return Number(m[1]);
}
test(smoothName, { timeout: 60000 }, async () => {
  await page.selectOption('#window', '600');
  await page.selectOption('#speed', '100');
  await waitFor('speed 100', async () => (await server.state()).speed === 100);
  await page.click('#btn-zoom-reset');
  // Paused here (the scenario was loaded after a pause): no batch in flight, so the two counts
  // below and their counterparts after the next pause bound the same batches.
  assert.equal((await server.state()).running, false);
  const dropped0 = await droppedBatches();
  const missed0 = (await snap()).stream.missed;
  await setRunning(true);
  await waitFor('600 s of history in the page', async () => (await js(() => { const st = __hstsimTestHook.store(); return st.lastT - st.firstT; })) >= 600, 20000);
  const m = await js(async () => {
    const h = __hstsimTestHook;
    const first = h.snapshot();
    const start = { ...first.stats, draws: first.plots.draws, missed: first.stream.missed, drawn: first.plots.info };
    const times = [];
    let worstGap = 0;
    let prev = performance.now();
    const t0 = prev;
    await new Promise((resolve) => {
      const tick = (now) => {
        worstGap = Math.max(worstGap, now - prev);
        prev = now;
        times.push(h.snapshot().stats.renderMs);
        if (now - t0 < 5000) requestAnimationFrame(tick);
        else resolve();
      };
      requestAnimationFrame(tick);
    });
    const secs = (performance.now() - t0) / 1000;
    times.sort((x, y) => x - y);
    const end = h.snapshot();
    const s = end.stats;
    const b = end.plots;
    const st = h.store();
    const drawn = b.info;
    return {
      seconds: secs,
      redraws: s.redraws - start.redraws,
      draws: b.draws - start.draws,
      batches: s.batches - start.batches,
      redraws_per_s: (s.redraws - start.redraws) / secs,
      draws_per_s: (b.draws - start.draws) / secs,
      frames_per_s: (s.frames - start.frames) / secs,
      batches_per_s: (s.batches - start.batches) / secs,
      missed_batches: end.stream.missed - start.missed,
      redraw_ms_median: times[times.length >> 1],
      redraw_ms_p95: times[Math.floor(times.length * 0.95)],
      worst_frame_gap_ms: worstGap,
      history_s: st.lastT - st.firstT,
      samples_held: st.length,
      newest_t: st.lastT,
      window_s: end.view.span,
      drawn_from: start.drawn,
      drawn_to: drawn,
      points_drawn_per_series: drawn.points,
    };
  });
  m.realtime_factor = (await server.state()).realtime_factor;
  m.viewport = '1280x720';
  fs.writeFileSync(path.join(outDir, 'dashboard_fps.json'), `${JSON.stringify(m, null, 2)}\n`);
  console.log(`# smoothness at 100x, 10 min window (information; tests/bench/dashboard_rate.mjs measures it): ` +
    `${m.redraws_per_s.toFixed(1)} redraws/s (uPlot draws ${m.draws_per_s.toFixed(1)}/s), ` +
    `redraw median ${m.redraw_ms_median.toFixed(1)} ms, p95 ${m.redraw_ms_p95.toFixed(1)} ms, ${m.samples_held} samples over ${m.history_s.toFixed(0)} s held, ` +
    `${m.batches_per_s.toFixed(1)} batches/s received, ${m.missed_batches} missed`);
  // The ten minutes held and on screen.
  assert.ok(m.history_s >= 600, `history held: ${m.history_s} s`);
  assert.equal(m.window_s, 600, 'the view is the 10-minute window');
  assert.ok(Math.abs(m.drawn_to.xmax - m.drawn_to.xmin - 600) < 1e-6, `the plots span 600 s: ${JSON.stringify(m.drawn_to)}`);
  assert.ok(m.points_drawn_per_series > 0, 'the error plot draws points');
  // Still drawing the stream: batches came, the page redrew, and the plots moved on with them.
  assert.ok(m.batches > 0, 'batches during the 5 s');
  assert.ok(m.redraws > 0 && m.draws > 0, `redraws ${m.redraws}, uPlot draws ${m.draws} during the 5 s`);
  assert.ok(m.drawn_to.xmax > m.drawn_from.xmax && m.drawn_to.lastT > m.drawn_from.lastT,
    `the plots follow the newest samples: from ${JSON.stringify(m.drawn_from)} to ${JSON.stringify(m.drawn_to)}`);
  assert.ok(m.drawn_to.lastT <= m.newest_t && m.drawn_to.lastT > m.newest_t - 600, 'the newest drawn point is inside the window');
  // Every batch sent reached the page: its gaps in seq, over the whole run from the pause before
  // to the pause after (the page has taken a batch of the paused run, the last the server sends),
  // are batches the server dropped for a slow reader.
  await setRunning(false);
  await waitFor('the page to take the paused run\'s batch', async () => (await snap()).stream.lastRunning === false);
  const missed = (await snap()).stream.missed - missed0;
  const dropped = (await droppedBatches()) - dropped0;
  assert.ok(missed <= dropped, `the page missed ${missed} batches, the server dropped ${dropped}`);
  await setRunning(true); // the next tests show the running dashboard
});

test('screenshots of the running dashboard at 1280x720 and 400 px wide', { timeout: 30000 }, async () => {
  assert.equal((await server.state()).running, true);
  if (await page.locator('#btn-snapshot-close').isVisible()) await page.click('#btn-snapshot-close');
  await page.waitForTimeout(300);
  const wide = path.join(outDir, 'dashboard.png');
  await page.screenshot({ path: wide });
  assert.ok(fs.statSync(wide).size > 20000);
  if (process.env.HSTSIM_UPDATE_SCREENSHOT === '1' && !proxy) {
    fs.mkdirSync(path.join(repo, 'assets/screenshots'), { recursive: true });
    fs.copyFileSync(wide, path.join(repo, 'assets/screenshots/dashboard.png'));
  }

  await page.setViewportSize({ width: 400, height: 860 });
  await waitFor('the charts to fit 400 px', async () => js(() => [...document.querySelectorAll('.plot-card canvas')]
    .every((c) => c.getBoundingClientRect().width <= 400 && c.getBoundingClientRect().width > 250)));
  const layout = await js(() => ({
    scrollWidth: document.documentElement.scrollWidth,
    runVisible: document.getElementById('btn-run').getBoundingClientRect().right <= 400,
    plotsLeft: document.getElementById('plot-e').getBoundingClientRect().left,
  }));
  assert.ok(layout.scrollWidth <= 400, `no horizontal scrolling at 400 px (scrollWidth ${layout.scrollWidth})`);
  assert.ok(layout.runVisible, 'the run button fits');
  await page.waitForTimeout(300);
  await page.screenshot({ path: path.join(outDir, 'dashboard-narrow.png'), fullPage: true });
  await page.setViewportSize({ width: 1280, height: 720 });
});

test('Space toggles run/pause, but not while typing in a field', { timeout: 20000 }, async () => {
  const running0 = (await server.state()).running;
  await page.click('h1');
  await page.keyboard.press('Space');
  await waitFor('the run state to flip', async () => (await server.state()).running === !running0);
  await page.focus('#fault-until');
  await page.keyboard.press('Space');
  await page.waitForTimeout(400);
  assert.equal((await server.state()).running, !running0, 'typing a space in a field does not toggle');
  assert.equal(await page.inputValue('#fault-until'), ' ');
  await page.fill('#fault-until', '');
  await page.click('h1');
  await page.keyboard.press('Space');
  await waitFor('back', async () => (await server.state()).running === running0);
});

test('New session: a run of its own at s/ID/, steered from this browser; its watch-only link watches', { timeout: 60000 }, async () => {
  await pageLoaded();
  await setRunning(false);
  assert.equal(await page.getAttribute('#session-right', 'data-right'), 'root');
  const root0 = await server.state();
  navigating = true;
  await page.click('#btn-new-session');
  await page.waitForURL(/\/s\/[0-9a-f]{32}\/$/, { timeout: 15000 });
  const id = /\/s\/([0-9a-f]{32})\/$/.exec(page.url())[1];
  assert.equal(new URL(page.url()).pathname, `${basePath}s/${id}/`, 'under the mount point');
  await page.waitForSelector('#conn-status[data-state="open"]', { timeout: 15000 });
  navigating = false;
  await waitFor('the page to say it steers', async () => (await page.getAttribute('#session-right', 'data-right')) === 'steer');
  assert.equal(await text('#session-name'), id.slice(0, 8));
  const session = async () => (await server.get(`/s/${id}/api/state`)).body;
  await page.click('#btn-step');
  await waitFor('the session to step', async () => (await session()).steps === 100);
  assert.equal((await server.state()).steps, root0.steps, 'the root session took none of it');

  // Reloaded without any token in the address, the page still steers: this browser keeps it.
  navigating = true;
  await page.reload();
  await page.waitForSelector('#conn-status[data-state="open"]', { timeout: 15000 });
  navigating = false;
  assert.equal(await page.getAttribute('#session-right', 'data-right'), 'steer');
  const watch = await page.getAttribute('#lnk-watch', 'href');
  assert.equal(watch, page.url(), 'the address is the watch-only link: it carries no token');
  assert.ok(!/token/.test(watch));

  // The link in another browser (nothing kept): the page watches, and its Start is refused.
  const other = await chromium.launch({ executablePath: chromiumPath, headless: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-component-update',
      '--disable-sync', ...(proxy ? proxy.chromiumArgs : [])] });
  try {
    const viewer = await (await other.newContext()).newPage();
    await viewer.goto(`${watch}?test`); // the same page, with the test hook
    await viewer.waitForSelector('#conn-status[data-state="open"]', { timeout: 15000 });
    assert.equal(await viewer.getAttribute('#session-right', 'data-right'), 'watch');
    assert.ok(await viewer.isHidden('#lnk-watch'));
    await viewer.waitForFunction(() => globalThis.__hstsimTestHook?.store().length > 0, null, { timeout: 15000 });
    await viewer.click('#btn-run');
    await viewer.waitForSelector('#toolbar-error:not([hidden])', { timeout: 10000 });
    assert.match(await viewer.locator('#toolbar-error').textContent(), /token/);
    assert.equal((await session()).running, false, 'a watcher cannot start it');
  } finally {
    await other.close();
  }
  navigating = true;
  await page.goto(pageUrl);  // back to the root session for the tests after this one
  await page.waitForSelector('#conn-status[data-state="open"]', { timeout: 15000 });
  navigating = false;
});

test('after the server restarts, the page reconnects and re-fetches the history', { timeout: 40000 }, async () => {
  const port = server.port;
  tolerateWsFailures = true;
  // The page's clock held: it attempts to reconnect when the test lets it, however long the
  // server takes to stop and start on a loaded machine.
  await holdPageClock();
  try {
    await server.stop();
    await waitFor('the link to show the outage', async () => (await page.getAttribute('#conn-status', 'data-state')) === 'waiting', 10000);
    // Its first attempt, while the server is down, fails; the next wait is twice as long.
    await runPageClock(FIRST_RETRY_MS);
    await waitFor('the second, longer wait', async () => /^reconnecting in (0\.9|1\.0|1\.1) s$/.test(await text('#conn-status')), 10000);
    await server.start({ port, scenario: 'paper-case1' });
    await runPageClock(2 * FIRST_RETRY_MS);
  } finally {
    await resumePageClock();
  }
  await page.waitForSelector('#conn-status[data-state="open"]', { timeout: 15000 });
  tolerateWsFailures = false;
  await waitFor('the new session on the page', async () => (await text('#scenario-name')) === 'paper-case1');
  await page.click('#btn-step');
  await waitFor('the new history in the store', async () => js(() => { const st = __hstsimTestHook.store(); return st.length > 0 && st.lastT < 1; }));
  await waitFor('the new scenario\'s faults (none) in the panel', async () => (await page.locator('#fault-list tr').count()) === 0);

  // A link that drops while the run goes on: what happened meanwhile comes back with the history
  // the server sends on reconnecting (the stream alone would leave a gap).
  await setRunning(false);
  const t1 = (await server.state()).t;
  await dropLinkWhile(async () => {
    assert.equal((await server.post('/api/control', { action: 'step', steps: 2000 })).status, 200); // 2 s while away
  });
  const gap = await waitFor('the 2 s missed while away in the store', async () => {
    const r = await js((t) => {
      const s = __hstsimTestHook.store();
      let n = 0;
      for (let i = s.lowerBound(t + 0.005); i < s.length && s.at('t', i) <= t + 2 + 1e-9; ++i) ++n;
      return { n, lastT: s.lastT };
    }, t1);
    return r.n === 200 ? r : null;
  });
  assert.ok(Math.abs(gap.lastT - (t1 + 2)) < 1e-6, `the store ends where the server is: ${gap.lastT} vs ${t1 + 2}`);
});

test('no console errors, page errors or failed requests over the whole session', () => {
  assert.deepEqual(problems, []);
  assert.deepEqual(external, []);
  // Every plot's trace of the session was one answer with all the runs (see the comparison's test).
  assert.ok(tracesAsked.length > 0);
  assert.deepEqual(tracesAsked.filter((q) => q.get('runs') !== 'all' || q.has('run')).map(String), []);
});
