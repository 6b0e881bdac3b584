// How many /ws batches a dashboard page receives, and how often it redraws, while the server runs
// at 100x: the real page in headless Chromium (Debian's /usr/bin/chromium via playwright-core),
// counting its stats over a window through the page's test hook (?test, web/README.md "Test hook").
// A measurement, not a test.
//   node tests/bench/dashboard_rate.mjs PORT [SECONDS=10] [WINDOW_S]
// against e.g. `hstsim serve --port PORT --compare adaptive,fixed_gain,pid`: resets the run, sets
// speed 100, starts, waits 3 s, then counts for SECONDS (keep it under the run's duration / 100).
// With WINDOW_S (one of the page's windows: 30, 60, 120, 300, 600), the plots show the last
// WINDOW_S seconds and the count starts once the page holds that much history: 600 is the
// dashboard's hardest case, all ten minutes on screen (the e2e test's story, which prints the
// same figure as information). Without it, the page's default window (2 min).
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const webDir = process.env.HSTSIM_WEB_DIR || path.resolve(here, '../../web');
const { chromium } = createRequire(path.join(webDir, 'package.json'))('playwright-core');
const port = Number(process.argv[2]);
const seconds = Number(process.argv[3] ?? 10);
const windows = [30, 60, 120, 300, 600]; // web/index.html's #window
const windowS = process.argv[4] === undefined ? null : Number(process.argv[4]);
if (!port || !(seconds > 0)) {
  console.error('usage: dashboard_rate.mjs PORT [SECONDS=10] [WINDOW_S]');
  process.exit(2);
}
if (windowS !== null && !windows.includes(windowS)) {
  console.error(`dashboard_rate.mjs: WINDOW_S "${process.argv[4]}" is none of the page's windows (${windows.join(', ')} s)`);
  process.exit(2);
}
const base = `http://127.0.0.1:${port}`;
const post = async (p, b) => {
  const r = await fetch(base + p, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(b) });
  if (!r.ok) throw new Error(`${p}: ${r.status} ${await r.text()}`);
};
const browser = await chromium.launch({ executablePath: process.env.HSTSIM_CHROMIUM || '/usr/bin/chromium', headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-quic', '--no-first-run',
    '--disable-component-update', '--disable-sync'] });
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  await page.goto(`${base}/?test`);
  await page.waitForSelector('#conn-status[data-state="open"]');
  await post('/api/control', { action: 'reset' });
  await post('/api/speed', { factor: 100 });
  if (windowS !== null) {
    await page.selectOption('#window', String(windowS));
    await page.click('#btn-zoom-reset'); // the rolling window, not a zoomed range
  }
  await post('/api/control', { action: 'start' });
  await page.waitForTimeout(3000);
  if (windowS !== null) {
    await page.waitForFunction((w) => { const st = __hstsimTestHook.store(); return st.lastT - st.firstT >= w; }, windowS, { timeout: 60000, polling: 100 });
  }
  const probe = () => page.evaluate(() => {
    const h = __hstsimTestHook;
    const s = h.snapshot();
    const st = h.store();
    return { batches: s.stats.batches, redraws: s.stats.redraws, draws: s.plots.draws, missed: s.stream.missed, at: performance.now(),
      t: s.state.t, runs: s.runs.names, window_s: s.view.span, history_s: st.lastT - st.firstT };
  });
  const a = await probe();
  await page.waitForTimeout(seconds * 1000);
  const b = await probe();
  const s = (b.at - a.at) / 1000;
  const rate = (k) => Number(((b[k] - a[k]) / s).toFixed(1));
  console.log(JSON.stringify({ runs: a.runs, window_s: a.window_s, history_s: Number(a.history_s.toFixed(1)), seconds: Number(s.toFixed(2)),
    batches_per_s: rate('batches'), redraws_per_s: rate('redraws'), draws_per_s: rate('draws'), missed: b.missed - a.missed,
    sim_from: a.t, sim_to: b.t }));
} finally {
  await browser.close();
}
