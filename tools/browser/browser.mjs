// Shared by the page checks: the system Chromium, headless, through playwright-core
// (which downloads no browser), and what a page reports as errors.
import { existsSync } from 'node:fs';

export const kSkip = 77;  // ctest SKIP_RETURN_CODE: no Chromium or no node modules here
export const kChromium = process.env.ANIMOPT_CHROMIUM || '/usr/bin/chromium';
// WebGL without a GPU: ANGLE on SwiftShader (software; the same pixels every run).
const kArgs = ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-gpu-sandbox',
  '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'];

export function skip(message) {
  console.log('skipped: ' + message);
  process.exit(kSkip);
}

// Exits 1 with the message after `seconds` unless cancelled: a hung browser must not
// hang the test.
export function deadline(seconds, what) {
  const timer = setTimeout(() => {
    console.error(`FAIL: ${what}: no result after ${seconds} s`);
    process.exit(1);
  }, seconds * 1000);
  return () => clearTimeout(timer);
}

export async function launch() {
  if (!existsSync(kChromium)) skip(`no Chromium at ${kChromium} (set ANIMOPT_CHROMIUM)`);
  let chromium;
  try {
    ({ chromium } = await import('playwright-core'));
  } catch {
    skip('playwright-core is not installed (scripts/setup: npm ci --prefix tools/browser)');
  }
  return chromium.launch({ executablePath: kChromium, args: kArgs, timeout: 30000 });
}

// Collects console errors, uncaught exceptions and failed requests of a page.
export function watch(page) {
  const errors = [];
  page.on('console', (message) => {
    if (message.type() === 'error') errors.push('console: ' + message.text());
  });
  page.on('pageerror', (error) => errors.push('page error: ' + error.message));
  page.on('requestfailed', (request) => errors.push(`request failed: ${request.url().slice(0, 200)}: ${request.failure()?.errorText}`));
  return errors;
}

// Distinct colours in rectangles of a PNG (decoded by the browser itself): a blank
// area has one or two.
export async function distinctColours(browser, png, rects) {
  return (await compareShots(browser, png, png, rects)).first;
}

// Of two screenshots of the same size, in each rectangle: the distinct colours of
// each and how many pixels differ between them (one decoding page for all).
export async function compareShots(browser, first, second, rects) {
  const page = await browser.newPage();
  try {
    await page.setContent('<img id="a"><img id="b">');
    return await page.evaluate(async ({ a, b, rects }) => {
      const decode = async (id, data) => {
        const image = document.getElementById(id);
        image.src = 'data:image/png;base64,' + data;
        await image.decode();
        const canvas = document.createElement('canvas');
        canvas.width = image.naturalWidth;
        canvas.height = image.naturalHeight;
        const context = canvas.getContext('2d');
        context.drawImage(image, 0, 0);
        return context;
      };
      const [ca, cb] = [await decode('a', a), await decode('b', b)];
      const facts = { first: [], second: [], differing: [] };
      for (const { x, y, width, height } of rects) {
        const args = [Math.round(x), Math.round(y), Math.round(width), Math.round(height)];
        const pa = ca.getImageData(...args).data, pb = cb.getImageData(...args).data;
        const seenA = new Set(), seenB = new Set();
        let differing = 0;
        for (let i = 0; i < pa.length; i += 4) {
          const colourA = (pa[i] << 16) | (pa[i + 1] << 8) | pa[i + 2], colourB = (pb[i] << 16) | (pb[i + 1] << 8) | pb[i + 2];
          seenA.add(colourA);
          seenB.add(colourB);
          if (colourA !== colourB) differing += 1;
        }
        facts.first.push(seenA.size);
        facts.second.push(seenB.size);
        facts.differing.push(differing);
      }
      return facts;
    }, { a: first.toString('base64'), b: second.toString('base64'), rects });
  } finally {
    await page.close();
  }
}
