// How many /ws batches a dashboard page receives, and how often it redraws, while the server runs
// at 100x: the real page in headless Chromium (Debian's /usr/bin/chromium via playwright-core),
// counting window.hstsim's stats over a window. A measurement, not a test.
//   node tests/bench/dashboard_rate.mjs PORT [SECONDS=10]
// against e.g. `hstsim serve --port PORT --compare adaptive,fixed_gain,pid`: resets the run, sets
// speed 100, starts, waits 3 s, then counts for SECONDS (keep it under the run's duration / 100).
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const webDir = process.env.HSTSIM_WEB_DIR || path.resolve(here, '../../web');
const { chromium } = createRequire(path.join(webDir, 'package.json'))('playwright-core');
const port = Number(process.argv[2]);
const seconds = Number(process.argv[3] ?? 10);
if (!port || !(seconds > 0)) {
  console.error('usage: dashboard_rate.mjs PORT [SECONDS=10]');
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
  await page.goto(`${base}/`);
  await page.waitForSelector('#conn-status[data-state="open"]');
  await post('/api/control', { action: 'reset' });
  await post('/api/speed', { factor: 100 });
  await post('/api/control', { action: 'start' });
  await page.waitForTimeout(3000);
  const probe = () => page.evaluate(() => ({ batches: hstsim.stats.batches, redraws: hstsim.stats.redraws, missed: hstsim.conn.missed,
    at: performance.now(), t: hstsim.state.t, runs: hstsim.compare.names }));
  const a = await probe();
  await page.waitForTimeout(seconds * 1000);
  const b = await probe();
  const s = (b.at - a.at) / 1000;
  console.log(JSON.stringify({ runs: a.runs, seconds: Number(s.toFixed(2)), batches_per_s: Number(((b.batches - a.batches) / s).toFixed(1)),
    redraws_per_s: Number(((b.redraws - a.redraws) / s).toFixed(1)), missed: b.missed - a.missed, sim_from: a.t, sim_to: b.t }));
} finally {
  await browser.close();
}
