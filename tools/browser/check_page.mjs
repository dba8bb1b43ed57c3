// node tools/browser/check_page.mjs URL SCREENSHOT.png
//
// Loads a page in headless Chromium, prints a few facts as JSON (title, counts of
// svg/table/img/canvas elements, images that did not load, document height in CSS
// pixels) and writes a full-page screenshot. Exit 1 with a message on console errors,
// page errors or failed requests (the screenshot is still written); 77 where Chromium
// or playwright-core is not installed; 1 after 60 s without a result.
import { launch, watch, deadline } from './browser.mjs';

const [url, screenshot] = process.argv.slice(2);
if (!url || !screenshot) {
  console.error('usage: node check_page.mjs URL SCREENSHOT.png');
  process.exit(2);
}
const cancel = deadline(60, url);
const browser = await launch();
let failed = false;
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  const errors = watch(page);
  await page.goto(url.includes('://') ? url : 'file://' + (await import('node:path')).resolve(url),
    { waitUntil: 'load', timeout: 30000 });
  await page.waitForTimeout(300);  // scripts that run after load
  const facts = await page.evaluate(() => ({
    title: document.title,
    svg: document.querySelectorAll('svg').length,
    table: document.querySelectorAll('table').length,
    img: document.querySelectorAll('img').length,
    canvas: document.querySelectorAll('canvas').length,
    broken_images: Array.from(document.images).filter((image) => image.complete && image.naturalWidth === 0).length,
    height: document.documentElement.scrollHeight,
  }));
  await page.screenshot({ path: screenshot, fullPage: true });
  console.log(JSON.stringify({ url, ...facts, errors }, null, 1));
  if (errors.length || facts.broken_images) {
    console.error(`FAIL: ${url}: ${errors.length} errors, ${facts.broken_images} broken images` +
      (errors.length ? ': ' + errors.join(' | ') : ''));
    failed = true;
  }
} finally {
  await browser.close();
  cancel();
}
process.exit(failed ? 1 : 0);
