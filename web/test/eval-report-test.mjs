// smd eval motion's HTML report in a real browser: opens the file in Debian's chromium
// (headless) through playwright-core, checks that its tables hold a Real row and the
// generated rows, that every plot rendered with a visible size and marks, and saves a
// screenshot. Prints a JSON summary; exit status 0 when every check passes.
//
//   node web/test/eval-report-test.mjs out/eval.html OUT_DIR ROWS [chromium]
import { mkdir } from 'node:fs/promises';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';

const [htmlPath, outDir, rows, browserPath = '/usr/bin/chromium'] = process.argv.slice(2);
if (!htmlPath || !outDir || !rows) {
  console.error('usage: node eval-report-test.mjs REPORT.html OUT_DIR ROWS [chromium]');
  process.exit(2);
}
const checks = [];
const check = (name, ok, detail) => checks.push({ name, ok: Boolean(ok), detail });
let browser;
try {
  browser = await chromium.launch({ executablePath: browserPath, args: ['--no-sandbox'] });
  const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(pathToFileURL(resolve(htmlPath)).href);
  const info = await page.evaluate(() => {
    const labels = [...document.querySelectorAll('#metrics tr td:first-child')].map((td) => td.textContent);
    const plots = [...document.querySelectorAll('svg.plot')].map((svg) => {
      const box = svg.getBoundingClientRect();
      return { width: box.width, height: box.height,
               marks: svg.querySelectorAll('polyline, rect, circle').length,
               title: svg.querySelector('text')?.textContent };
    });
    return { labels, plots, physicalRows: document.querySelectorAll('#physical tr').length - 1 };
  });
  check('the metrics table starts with Real', info.labels[0] === 'Real', info.labels);
  check(`the metrics table has ${rows} rows`, info.labels.length === Number(rows), info.labels);
  check('the physical table has as many rows', info.physicalRows === Number(rows), info.physicalRows);
  check('there are plots', info.plots.length >= 2, info.plots.length);
  check('every plot has a size and marks', info.plots.every((p) => p.width > 100 && p.height > 100 && p.marks > 0),
        info.plots);
  await mkdir(outDir, { recursive: true });
  await page.screenshot({ path: join(outDir, 'eval-report.png'), fullPage: true });
  check('no page errors', errors.length === 0, errors);
} catch (e) {
  check('browser run', false, String(e));
} finally {
  if (browser) await browser.close();
}
console.log(JSON.stringify({ checks }, null, 2));
process.exit(checks.every((c) => c.ok) ? 0 : 1);
