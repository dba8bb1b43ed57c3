// node tools/browser/report_check.mjs PAGES.json
//
// Report pages of `animopt optimize --html` in headless Chromium, one browser for all.
// PAGES.json: [{"file": REPORT.html, "screenshot": PNG, "cards": N, "animations": A}].
// Each page: no console or page errors, no request at all (self-contained), the size
// table's seven rows, one world error plot per animation (A: 0 without a world bound)
// and N channel cards, each card's plot laid out at its size with its curves drawn, no
// key above its tolerance, and the first card's and world plot's pixels not blank; SCREENSHOT: the top of the page. Prints the facts
// as JSON. Exit 1 when a page fails, 77 where Chromium or playwright-core is missing.
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { deadline, distinctColours, launch, watch } from './browser.mjs';

const [list] = process.argv.slice(2);
if (!list) {
  console.error('usage: node report_check.mjs PAGES.json');
  process.exit(2);
}
const pages = JSON.parse(readFileSync(list, 'utf8'));
const cancel = deadline(30 + 20 * pages.length, list);
const browser = await launch();
let failed = 0;

async function check({ file, screenshot, cards, animations }) {
  const expected = { cards, animations };
  const failures = [];
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  try {
    const errors = watch(page);
    const requests = [];
    page.on('request', (request) => {
      if (!request.url().startsWith('file://')) requests.push(request.url().slice(0, 200));
    });
    await page.goto('file://' + resolve(file), { waitUntil: 'load', timeout: 30000 });
    const facts = await page.evaluate(() => {
      const box = (element) => {
        const r = element.getBoundingClientRect();
        return { x: r.x + window.scrollX, y: r.y + window.scrollY, width: r.width, height: r.height };
      };
      const cards = Array.from(document.querySelectorAll('div.card'));
      const worlds = Array.from(document.querySelectorAll('svg.world'));
      const sizes = Array.from(document.querySelectorAll('table')[0]?.querySelectorAll('tr') ?? []).slice(1);
      return {
        title: document.title,
        size_rows: sizes.map((row) => row.cells[0].textContent),
        cards: cards.length,
        cards_laid_out: cards.filter((card) => {
          const svg = card.querySelector('svg');
          const r = svg && svg.getBoundingClientRect();
          return r && r.width >= 290 && r.height >= 150 && svg.querySelectorAll('path').length >= 2;
        }).length,
        over: cards.reduce((sum, card) => sum + Number(card.dataset.over), 0),
        worlds: worlds.length,
        world_paths: worlds.filter((svg) => (svg.querySelector('path')?.getAttribute('d') ?? '').split('L').length > 10).length,
        first_card: cards.length ? box(cards[0].querySelector('svg')) : null,
        first_world: worlds.length ? box(worlds[0]) : null,
        run_time: document.getElementById('run-time')?.textContent ?? null,
        height: document.documentElement.scrollHeight,
      };
    });
    // The top of the page as the screenshot; the plots checked are shot on their own
    // (a full-page shot of 120 cards costs seconds).
    await page.screenshot({ path: screenshot });
    facts.colours = [];
    for (const rect of [facts.first_card, facts.first_world].filter((r) => r)) {
      const png = await page.screenshot({ clip: rect, fullPage: true });
      facts.colours.push(...(await distinctColours(browser, png, [{ x: 0, y: 0, width: rect.width, height: rect.height }])));
    }
    console.log(JSON.stringify({ file, ...facts, errors, requests }, null, 1));

    const want = ['animation times', 'animation values', 'meshes', 'images', 'JSON', 'other', 'file'];
    if (JSON.stringify(facts.size_rows) !== JSON.stringify(want)) failures.push(`size rows ${facts.size_rows}`);
    if (facts.cards !== expected.cards) failures.push(`${facts.cards} cards, expected ${expected.cards}`);
    if (facts.cards_laid_out !== facts.cards) failures.push(`${facts.cards - facts.cards_laid_out} cards not laid out`);
    if (facts.over !== 0) failures.push(`${facts.over} keys above their tolerance`);
    if (facts.worlds !== expected.animations || facts.world_paths !== expected.animations)
      failures.push(`${facts.worlds} world plots (${facts.world_paths} drawn), expected ${expected.animations}`);
    if (!/^[0-9.]+ s$/.test(facts.run_time ?? '')) failures.push(`run time '${facts.run_time}'`);
    // A plot with curves, band, dots and text has many colours (anti-aliasing); blank: 1 or 2.
    facts.colours.forEach((n, i) => { if (n < 20) failures.push(`plot ${i} has ${n} colours (blank?)`); });
    if (errors.length) failures.push(errors.join(' | '));
    if (requests.length) failures.push(`requests: ${requests.join(' ')}`);
  } finally {
    await page.close();
  }
  if (failures.length) {
    console.error(`FAIL: ${file}: ${failures.join('; ')}`);
    ++failed;
  }
}

try {
  for (const entry of pages) await check(entry);
} finally {
  await browser.close();
  cancel();
}
process.exit(failed ? 1 : 0);
