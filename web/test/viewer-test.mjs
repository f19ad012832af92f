// The viewer in a real browser: serves web/ and one .glb over HTTP, opens the viewer in
// Debian's chromium (headless, software WebGL) through playwright-core, shows two
// instants of the motion, saves screenshots and checks that the body is visible in both
// and moved between them. Prints a JSON summary; exit status 0 when every check passes.
//
//   node web/test/viewer-test.mjs out/walk.glb OUT_DIR [chromium]
import { createServer } from 'node:http';
import { readFile, writeFile, mkdir } from 'node:fs/promises';
import { extname, join, normalize, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const [glbPath, outDir, browserPath = '/usr/bin/chromium'] = process.argv.slice(2);
if (!glbPath || !outDir) {
  console.error('usage: node viewer-test.mjs FILE.glb OUT_DIR [chromium]');
  process.exit(2);
}
const webRoot = dirname(dirname(fileURLToPath(import.meta.url)));
const types = { '.html': 'text/html', '.js': 'text/javascript', '.mjs': 'text/javascript', '.glb': 'model/gltf-binary' };

const server = createServer(async (req, res) => {
  const path = decodeURIComponent(new URL(req.url, 'http://x').pathname);
  const file = path === '/motion.glb' ? glbPath : join(webRoot, normalize(path === '/' ? '/index.html' : path));
  try {
    const body = await readFile(file);
    res.writeHead(200, { 'Content-Type': types[extname(file)] || 'application/octet-stream' });
    res.end(body);
  } catch {
    res.writeHead(404);
    res.end();
  }
});
await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
const port = server.address().port;

const checks = [];
const check = (name, ok, detail) => checks.push({ name, ok: Boolean(ok), detail });
let browser;
try {
  browser = await chromium.launch({
    executablePath: browserPath,
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
  });
  const page = await browser.newPage({ viewport: { width: 640, height: 480 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(`http://127.0.0.1:${port}/index.html?url=/motion.glb`);
  const info = await page.evaluate(() => window.smdViewer.ready);
  check('loads the glb', !info.error && info.duration > 0, info);
  await mkdir(outDir, { recursive: true });
  // Fraction of pixels that differ from the background colour, and the decoded pixels.
  const analyse = (png) => page.evaluate(async (b64) => {
    const blob = await (await fetch(`data:image/png;base64,${b64}`)).blob();
    const bitmap = await createImageBitmap(blob);
    const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
    const ctx = canvas.getContext('2d');
    ctx.drawImage(bitmap, 0, 0);
    const data = ctx.getImageData(0, 0, bitmap.width, bitmap.height - 56).data;  // the view, not the bar
    let body = 0;
    const mask = new Uint8Array(data.length / 4);
    for (let i = 0; i < data.length; i += 4) {
      // The body is skin-toned (red well above blue); the background (#20242b), the grid
      // lines and the caption are blue-grey or grey.
      const skin = data[i] > 90 && data[i] - data[i + 2] > 25;
      mask[i / 4] = skin ? 1 : 0;
      body += skin;
    }
    return { fraction: body / (data.length / 4), mask: Array.from(mask) };
  }, png.toString('base64'));
  const shots = [];
  for (const [name, t] of [['start', 0], ['middle', info.duration / 2]]) {
    await page.evaluate((s) => window.smdViewer.setTime(s), t);
    const png = await page.screenshot();
    await writeFile(join(outDir, `viewer-${name}.png`), png);
    shots.push(await analyse(png));
  }
  for (const [i, name] of [[0, 'start'], [1, 'middle']]) {
    check(`body visible at ${name}`, shots[i].fraction > 0.01, { fraction: shots[i].fraction });
  }
  let changed = 0;
  for (let i = 0; i < shots[0].mask.length; ++i) changed += shots[0].mask[i] !== shots[1].mask[i];
  check('the body moved between the two instants', changed > 200, { changed_pixels: changed });
  check('no page errors', errors.length === 0, errors);
} catch (e) {
  check('browser run', false, String(e));
} finally {
  if (browser) await browser.close();
  server.close();
}
console.log(JSON.stringify({ checks }, null, 2));
process.exit(checks.every((c) => c.ok) ? 0 : 1);
