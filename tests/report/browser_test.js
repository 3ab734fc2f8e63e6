// The report's pages in headless chromium (puppeteer-core), from file://, network closed:
//   - every page (run, suite, sweep, a suite's run page) loads with no console error, no page
//     error and no failed request;
//   - the run's 3D canvas is not blank;
//   - moving the slider moves the drone (its readout and the canvas's pixels);
//   - clicking a cycle on the timeline shows that cycle's candidates plot;
//   - the canvas and the candidates plot match tests/data/report/*.png (half size) within a
//     tolerance (pixelmatch).
// node browser_test.js --work DIR --refs DIR [--update]   (--update rewrites the references)
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');

const args = process.argv.slice(2);
const opt = (name) => { const i = args.indexOf(name); return i >= 0 ? args[i + 1] : null; };
const work = opt('--work'), refs = opt('--refs'), update = args.includes('--update');
const reportDir = path.resolve(__dirname, '..', '..', 'tools', 'report');
const need = (m) => require(require.resolve(m, {paths: [reportDir]}));
const puppeteer = need('puppeteer-core');
const {PNG} = need('pngjs');
const pixelmatch = need('pixelmatch');

let failures = 0;
function check(ok, what) {
  console.log((ok ? 'ok   ' : 'FAIL ') + what);
  if (!ok) failures += 1;
}

// Half size, 2x2 box filter: small references, less sensitive to single-pixel differences.
function half(png) {
  const w = png.width >> 1, h = png.height >> 1;
  const out = new PNG({width: w, height: h});
  for (let y = 0; y < h; ++y) {
    for (let x = 0; x < w; ++x) {
      for (let c = 0; c < 4; ++c) {
        let s = 0;
        for (const [dx, dy] of [[0, 0], [1, 0], [0, 1], [1, 1]]) s += png.data[4 * ((2 * y + dy) * png.width + 2 * x + dx) + c];
        out.data[4 * (y * w + x) + c] = Math.round(s / 4);
      }
    }
  }
  return out;
}

// Fraction of pixels that differ from the most common colour (the background).
function nonBackground(png) {
  const counts = new Map();
  for (let i = 0; i < png.data.length; i += 4) {
    const k = (png.data[i] << 16) | (png.data[i + 1] << 8) | png.data[i + 2];
    counts.set(k, (counts.get(k) || 0) + 1);
  }
  const top = Math.max(...counts.values());
  return 1 - top / (png.data.length / 4);
}

function compare(png, name, maxFraction) {
  const small = half(png);
  const file = path.join(refs, name);
  if (update || !fs.existsSync(file)) {
    fs.writeFileSync(file, PNG.sync.write(small));
    console.log(`wrote reference ${file}` + (update ? '' : ' (none was there: commit it)'));
    if (!update) failures += 1;  // a missing reference is a failure, once
    return;
  }
  const ref = PNG.sync.read(fs.readFileSync(file));
  if (ref.width !== small.width || ref.height !== small.height) {
    check(false, `${name}: size ${small.width}x${small.height}, reference ${ref.width}x${ref.height}`);
    return;
  }
  const diff = new PNG({width: ref.width, height: ref.height});
  const n = pixelmatch(ref.data, small.data, diff.data, ref.width, ref.height, {threshold: 0.15});
  const fraction = n / (ref.width * ref.height);
  if (fraction > maxFraction) fs.writeFileSync(path.join(work, 'diff.' + name), PNG.sync.write(diff));
  check(fraction <= maxFraction, `${name}: ${(100 * fraction).toFixed(2)} % of pixels differ from the reference (at most ${100 * maxFraction} %)`);
}

async function open(browser, file) {
  const page = await browser.newPage();
  await page.setViewport({width: 1200, height: 900});
  const problems = [];
  page.on('console', (m) => { if (m.type() === 'error') problems.push('console: ' + m.text()); });
  page.on('pageerror', (e) => problems.push('page error: ' + e.message));
  page.on('requestfailed', (r) => problems.push('request failed: ' + r.url()));
  const t0 = Date.now();
  await page.goto('file://' + file, {waitUntil: 'load'});
  return {page, problems, loadMs: Date.now() - t0};
}

async function shot(handle) {
  return PNG.sync.read(Buffer.from(await handle.screenshot({type: 'png'})));
}

(async () => {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'dwa3d-chromium-'));
  const browser = await puppeteer.launch({
    executablePath: '/usr/bin/chromium',
    headless: true,
    userDataDir: profile,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync',
      '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--hide-scrollbars'],
  });
  try {
    // The run.
    const run = await open(browser, path.join(work, 'run', 'report', 'index.html'));
    const {page} = run;
    await page.waitForSelector('#viewport canvas', {timeout: 20000});
    const state = await page.evaluate(() => ({cycles: window.DWA3DReplayState.cycles, replay: window.DWA3DReplayState.replay}));
    check(state.replay, `the run's replay is loaded (${state.cycles} cycles, ${run.loadMs} ms to load)`);
    const canvas = await page.$('#viewport canvas');
    const mid = Math.floor(state.cycles / 2);
    await page.evaluate((c) => window.DWA3DReplayState.setCycle(c), mid);
    const atMid = await shot(canvas);
    const lit = nonBackground(atMid);
    check(lit > 0.05, `the 3D canvas is not blank (${(100 * lit).toFixed(1)} % of its pixels are not background)`);
    compare(atMid, 'run_canvas_mid.png', 0.02);

    const pos = () => page.$eval('#drone-readout', (e) => [Number(e.dataset.x), Number(e.dataset.y), Number(e.dataset.z)]);
    await page.$eval('#slider', (s) => { s.value = '0'; s.dispatchEvent(new Event('input')); });
    const p0 = await pos();
    const img0 = await shot(canvas);
    await page.$eval('#slider', (s) => { s.value = s.max; s.dispatchEvent(new Event('input')); });
    const p1 = await pos();
    const img1 = await shot(canvas);
    const moved = Math.hypot(p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]);
    check(moved > 0.5, `moving the slider moves the drone (${moved.toFixed(2)} m between the first and the last cycle)`);
    let changed = 0;
    for (let i = 0; i < img0.data.length; i += 4) if (img0.data[i] !== img1.data[i] || img0.data[i + 1] !== img1.data[i + 1]) ++changed;
    check(changed > 200, `the canvas changes with the slider (${changed} pixels)`);

    // Click a cycle at 40 % of the timeline: its candidates plot.
    const tl = await page.$('#timeline');
    const box = await tl.boundingBox();
    await page.mouse.click(box.x + 0.4 * box.width, box.y + box.height / 2);
    const title = await page.$eval('#candidates-title', (e) => e.textContent);
    const expected = Math.floor(0.4 * state.cycles);
    const m = /^cycle (\d+) .*: (\d+) candidates, (\d+) admissible/.exec(title);
    check(m && Math.abs(Number(m[1]) - expected) <= 1 && Number(m[2]) > 0,
        `clicking the timeline shows the candidates of cycle ~${expected}: "${title}"`);
    const plot = await page.$('#candidates-plot');
    check(!!plot, 'the candidates plot is drawn');
    if (plot) {
      const img = await shot(plot);
      check(nonBackground(img) > 0.01, 'the candidates plot is not blank');
      compare(img, 'candidates_plot.png', 0.02);
    }
    const chosen = await page.$eval('#chosen', (e) => e.textContent);
    check(/chosen/.test(chosen), 'the chosen candidate is listed');
    check(run.problems.length === 0, 'run page: no console error, page error or failed request' +
        (run.problems.length ? ': ' + run.problems.join(' | ') : ''));

    // The suite and one of its run pages; the sweep.
    for (const [name, file, selector] of [
      ['suite', path.join(work, 'suite', 'report', 'index.html'), 'table.sortable tbody tr'],
      ['suite run page', path.join(work, 'suite', 'report', 'runs', 'tiny', 'index.html'), '#viewport canvas'],
      ['sweep', path.join(work, 'sweep', 'report', 'index.html'), 'table.heatmap'],
    ]) {
      const p = await open(browser, file);
      const found = await p.page.$(selector);
      check(!!found, `${name}: ${selector} is there`);
      if (name === 'suite') {
        const link = await p.page.$eval('table.sortable tbody tr a', (a) => a.getAttribute('href'));
        check(link === 'runs/tiny/index.html', `suite: the row links to its run page (${link})`);
        await p.page.click('table.sortable th');  // sorting works without errors
      }
      if (name === 'sweep') {
        const rows = await p.page.$$eval('table.sortable', (t) => t.length);
        check(rows === 2, 'sweep: the worst runs and every run');
      }
      check(p.problems.length === 0, `${name}: no console error, page error or failed request` +
          (p.problems.length ? ': ' + p.problems.join(' | ') : ''));
      await p.page.close();
    }
  } finally {
    await browser.close();
    fs.rmSync(profile, {recursive: true, force: true});
  }
  console.log(failures ? `${failures} check(s) failed` : 'all checks passed');
  process.exit(failures ? 1 : 0);
})().catch((e) => { console.error(e); process.exit(1); });
