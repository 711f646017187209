// Loads a page written by `rameno view` in headless Chromium, steps to a frame, takes a
// screenshot, and prints what it saw as JSON: the frame number the page reports, the one expected
// from the embedded motion, pixel statistics of the 3-D canvas, the page's state
// (window.ramenoViewer.state(): plots and their legends, timeline marks, held-out and untracked
// markers, the ghost of a compared solve) at load, at the frame and after the mouse has hovered a
// plot elsewhere and left it, the summary header's fields, the angle list, what the PNG and CSV
// buttons of the angle plot download, and any console errors.
//   node shoot-view.mjs --modules <node_modules> --page view.html --frame 40 --out shot.png [--shots DIR]
// --shots also writes DIR/summary.png, DIR/timeline.png and DIR/plot-*.png (element screenshots).
// Exit 0 when the page loaded, 1 on failure, 77 when Chromium or playwright-core is missing.
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { args, launch, pngStats } from './browser.mjs';

const a = args();
const frame = Number(a.frame ?? 0);
const { context, close } = await launch(path.resolve(a.modules), a.chromium);
const errors = [];
try {
  const page = await context.newPage();
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(pathToFileURL(path.resolve(a.page)).href);
  await page.waitForFunction(() => window.ramenoViewer && 'ready' in window.ramenoViewer, null, { timeout: 60000 });
  const ready = await page.evaluate(() => window.ramenoViewer.ready);
  if (!ready) throw new Error(await page.evaluate(() => window.ramenoViewer.error));
  // As loaded, before anything is touched (after the first layout).
  await page.waitForTimeout(300);
  const atLoad = await page.evaluate(() => window.ramenoViewer.state());
  const expected = await page.evaluate((f) => JSON.parse(document.getElementById('rameno-motion').textContent).frames[f], frame);
  const index = await page.evaluate((f) => window.ramenoViewer.setFrame(f), frame);
  await page.waitForTimeout(200);
  const reported = Number(await page.textContent('#frame-number'));
  const atFrame = await page.evaluate(() => window.ramenoViewer.state());
  // The mouse over the error plot at a quarter of its width, then away: the legend must come back.
  const over = page.locator('#plot-error .u-over');
  const box = await over.boundingBox();
  // The plots update on the browser's next frames: wait for the legend to follow (at most 3 s, so
  // that a loaded machine does not read it too early), and then to come back.
  const errorLegend = (i, away) => page.waitForFunction(([i, away]) => {
    const p = window.ramenoViewer.state().plots.find((q) => q.id === 'plot-error');
    return away ? p.legendIdx !== i : p.legendIdx === i;
  }, [i, away], { timeout: 3000 }).catch(() => {});
  await page.mouse.move(box.x + box.width * 0.25, box.y + box.height / 2);
  await errorLegend(index, true);
  const hovering = await page.evaluate(() => window.ramenoViewer.state());
  await page.mouse.move(5, 5);
  await errorLegend(index, false);
  await page.waitForTimeout(100);
  const afterHover = await page.evaluate(() => window.ramenoViewer.state());
  const summary = await page.evaluate(() => [...document.querySelectorAll('.summary')].filter((s) => !s.hidden).map((s) =>
    Object.fromEntries([...s.querySelectorAll('dd')].map((dd) => [dd.dataset.field, dd.textContent]))));
  const angleList = await page.evaluate(() => [...document.querySelectorAll('#angle-picker option')].map((o) =>
    ({ text: o.textContent, group: o.parentElement.label, selected: o.selected })));
  const downloads = {};
  for (const kind of ['png', 'csv']) {
    const [dl] = await Promise.all([page.waitForEvent('download'), page.click(`#plot-angles .${kind}`)]);
    const file = await dl.path();
    const bytes = readFileSync(file);
    downloads[kind] = { name: dl.suggestedFilename(), bytes: bytes.length,
      head: kind === 'png' ? [...bytes.subarray(0, 8)] : null, text: kind === 'csv' ? bytes.toString('utf8') : null };
  }
  const canvas = await page.locator('#scene').screenshot();
  const shot = await page.screenshot({ fullPage: true });
  writeFileSync(a.out, shot);
  if (a.shots) {
    mkdirSync(a.shots, { recursive: true });
    const prefix = a.prefix ? `${a.prefix}-` : '';
    await page.locator('header').screenshot({ path: path.join(a.shots, `${prefix}summary.png`) });
    const top = await page.locator('#scene').boundingBox(), bottom = await page.locator('#readout').boundingBox();
    await page.screenshot({ path: path.join(a.shots, `${prefix}scene-timeline.png`), fullPage: true,
      clip: { x: top.x, y: top.y, width: top.width, height: bottom.y + bottom.height - top.y } });
    for (const id of ['plot-angles', 'plot-error', 'plot-residuals'])
      await page.locator(`#${id}`).screenshot({ path: path.join(a.shots, `${prefix}${id}.png`) });
    writeFileSync(path.join(a.shots, `${prefix}page.png`), shot);
  }
  const rest = await page.evaluate(() => (window.ramenoViewer.setFrame(0), 0));
  const canvas0 = await page.locator('#scene').screenshot();
  const stats = await pngStats(page, canvas, canvas0);
  void rest;
  console.log(JSON.stringify({ index, reported, expected, canvas: stats, plots: await page.locator('.uplot').count(),
    atLoad, atFrame, hovering, afterHover, summary, angleList, downloads, errors }));
} catch (e) {
  console.log(JSON.stringify({ failed: String(e), errors }));
  await close();
  process.exit(1);
}
await close();
