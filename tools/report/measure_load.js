// How long a report page takes to open in headless chromium: from the navigation's start to the
// replay drawn (window.DWA3DReplayState.readyMs), the median of N loads, each in a fresh tab.
//   node tools/report/measure_load.js REPORT/index.html [N=5]
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const puppeteer = require('puppeteer-core');

(async () => {
  const file = path.resolve(process.argv[2]);
  const n = Number(process.argv[3] || 5);
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'dwa3d-chromium-'));
  const browser = await puppeteer.launch({
    executablePath: '/usr/bin/chromium', headless: true, userDataDir: profile,
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync',
      '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
  const times = [];
  for (let i = 0; i < n; ++i) {
    const page = await browser.newPage();
    await page.setViewport({width: 1200, height: 900});
    await page.goto('file://' + file, {waitUntil: 'load'});
    await page.waitForFunction(() => window.DWA3DReplayState, {timeout: 60000});
    times.push(await page.evaluate(() => window.DWA3DReplayState.readyMs));
    await page.close();
  }
  await browser.close();
  fs.rmSync(profile, {recursive: true, force: true});
  times.sort((a, b) => a - b);
  console.log(`ready after ${times.map((t) => t.toFixed(0)).join(', ')} ms; median ${times[n >> 1].toFixed(0)} ms`);
})().catch((e) => { console.error(e); process.exit(1); });
