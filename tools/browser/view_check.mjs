// node tools/browser/view_check.mjs SPEC.json
//
// Checks pages written by `animopt view` in headless Chromium (tests/cli/view_test.sh).
// SPEC: {"out": DIR for screenshots, "pages": [{"name", "dir" (holding index.html),
//   "original", "optimized" (the files given to animopt view), "moves" (the optimized
//   joints must move while playing), "max_offset_percent" (largest joint offset
//   between the two at one time, % of the reference size; 0 for a file against
//   itself), "warnings" (how many the page must show, default 0)}]}.
// For each page: no console error, page error or failed request; both models (and
// the ghost) loaded with the joint and animation counts the files hold; play advances
// the time (and moves the joints); the scrubber sets the same time on all three
// models; the skeleton overlay and the ghost exist and toggle; a screenshot of the
// page shows something in both viewports. One page at a time (more with
// ANIMOPT_VIEW_CHECK_JOBS; slower on 2 cores). Prints one line per page, then
// "N passed, N failed". Exit 0 all passed, 1 otherwise, 77 without Chromium or
// playwright-core; 150 s at most per page.
import { readFileSync } from 'node:fs';
import { basename, join, resolve } from 'node:path';
import { launch, watch, deadline, compareShots, distinctColours } from './browser.mjs';

// Per viewport, in its middle: a blank one has 1 colour, the grid alone 16.
const kMinColours = 24;
const kMinMeshColours = 40;  // with the overlays off, where the file has meshes
const kMinOverlayPixels = 20;  // that the skeleton and ghost change (one joint's dot is 25)
const kPageSeconds = 150;  // per page at most, then exit 1 (see the timeouts below)

// What a .gltf or .glb file holds, from its JSON: the joints the page shows (every
// skin's joints; without skins, the nodes the animations target; only nodes of the
// default scene) and the animations.
function expectedOf(path) {
  const bytes = readFileSync(path);
  let json;
  if (bytes.readUInt32LE(0) === 0x46546c67) {  // "glTF"
    const length = bytes.readUInt32LE(12);
    json = JSON.parse(bytes.subarray(20, 20 + length).toString('utf8'));
  } else {
    json = JSON.parse(bytes.toString('utf8'));
  }
  const nodes = json.nodes || [];
  const inScene = new Set();
  const scene = (json.scenes || [])[json.scene || 0];
  const stack = scene ? [...(scene.nodes || [])] : [];
  while (stack.length) {
    const node = stack.pop();
    if (inScene.has(node)) continue;
    inScene.add(node);
    stack.push(...((nodes[node] || {}).children || []));
  }
  const joints = new Set();
  for (const skin of json.skins || []) for (const joint of skin.joints || []) joints.add(joint);
  if (joints.size === 0) {
    for (const animation of json.animations || []) {
      for (const channel of animation.channels || []) if (channel.target?.node !== undefined) joints.add(channel.target.node);
    }
  }
  const shown = [...joints].filter((j) => inScene.has(j));
  // Skeleton lines: from each joint to its nearest ancestor that is a joint too.
  const parent = new Map();
  nodes.forEach((node, i) => (node.children || []).forEach((child) => parent.set(child, i)));
  const shownSet = new Set(shown);
  let segments = 0;
  for (const joint of shown) {
    for (let up = parent.get(joint); up !== undefined; up = parent.get(up)) {
      if (shownSet.has(up)) { segments += 1; break; }
    }
  }
  const meshes = nodes.filter((node, i) => node.mesh !== undefined && inScene.has(i)).length;
  return { joints: shown.length, segments, meshes, animations: (json.animations || []).length };
}

function check(condition, message, problems) {
  if (!condition) problems.push(message);
  return condition;
}

async function checkPage(browser, spec, out) {
  const problems = [];
  const page = await browser.newPage({ viewport: { width: 960, height: 420 } });
  const errors = watch(page);
  try {
    // Generous: a page takes 5 to 10 s, but over 30 s on a 2-core machine under load.
    await page.goto('file://' + resolve(spec.dir, 'index.html'), { waitUntil: 'load', timeout: 60000 });
    await page.waitForFunction(() => window.animoptViewer && (window.animoptViewer.ready || window.animoptViewer.errors.length),
      null, { timeout: 60000 });
    let state = await page.evaluate(() => window.animoptViewer);
    check(state.ready && state.errors.length === 0, 'not ready: ' + state.errors.join(' | '), problems);
    if (!state.ready) return problems.concat(errors);

    // Both files (and the ghost, the original again) as the files hold them.
    const expected = [expectedOf(spec.original), expectedOf(spec.optimized), expectedOf(spec.original)];
    const files = [spec.original, spec.optimized, spec.original];
    state.models.forEach((model, i) => {
      check(model.loaded, `model ${i} not loaded`, problems);
      check(model.file === basename(files[i]), `model ${i} is ${model.file}, not ${basename(files[i])}`, problems);
      check(model.joints === expected[i].joints, `model ${i}: ${model.joints} joints, the file has ${expected[i].joints}`, problems);
      check(model.animations === expected[i].animations,
        `model ${i}: ${model.animations} animations, the file has ${expected[i].animations}`, problems);
      check(model.skeletonSegments === expected[i].segments,
        `model ${i}: ${model.skeletonSegments} skeleton lines, the file's joints make ${expected[i].segments}`, problems);
    });
    check(state.models.length === 3 && state.models[2].label === 'ghost' && state.models[2].visible, 'no ghost', problems);
    check(state.warnings.length === (spec.warnings || 0), `warnings: ${JSON.stringify(state.warnings)}`, problems);
    const selector = await page.locator('#animation-label').isVisible();
    check(selector === (expected[0].animations > 1), `animation selector shown: ${selector}`, problems);

    // Play: the clock runs and (where asked) the optimized joints move.
    if (state.duration > 0) {
      await page.click('#play');
      const before = await page.evaluate(() => ({ time: animoptViewer.time, joints: animoptViewer.jointPositions(1), frames: animoptViewer.frames }));
      await page.waitForFunction((frames) => animoptViewer.frames > frames + 5, before.frames, { timeout: 20000 });
      await page.waitForTimeout(250);
      const after = await page.evaluate(() => ({ time: animoptViewer.time, playing: animoptViewer.playing, joints: animoptViewer.jointPositions(1) }));
      check(after.playing && after.time !== before.time, `play: time ${before.time} -> ${after.time}`, problems);
      let moved = 0;
      for (let k = 0; k < before.joints.length; ++k) moved = Math.max(moved, Math.abs(before.joints[k] - after.joints[k]));
      if (spec.moves) check(moved > 1e-4 * state.size, `play: the optimized joints did not move (${moved})`, problems);
      await page.click('#play');
      check(!(await page.evaluate(() => animoptViewer.playing)), 'pause did not stop the clock', problems);

      // The scrubber sets one time on all three models.
      for (const fraction of [0.37, 0.81]) {
        const time = state.duration * fraction;
        await page.evaluate((time) => {
          const scrubber = document.getElementById('scrubber');
          scrubber.value = String(time);
          scrubber.dispatchEvent(new Event('input', { bubbles: true }));
        }, time);
        const now = await page.evaluate(() => ({ time: animoptViewer.time, times: animoptViewer.models.map((m) => m.time),
          durations: animoptViewer.models.map((m) => m.durations[animoptViewer.animation] || 0), offset: animoptViewer.offset }));
        check(Math.abs(now.time - time) < 1e-6, `scrubber: time ${now.time}, not ${time}`, problems);
        now.times.forEach((t, i) => check(Math.abs(t - Math.min(time, now.durations[i])) < 1e-6,
          `scrubber: model ${i} at ${t}, not ${time}`, problems));
        if (spec.max_offset_percent !== undefined) {
          check(now.offset && now.offset.percent <= spec.max_offset_percent,
            `at ${time.toFixed(3)} s the joints are ${now.offset ? now.offset.percent + '%' : '?'} apart (at most ${spec.max_offset_percent}%)`, problems);
        }
      }
    }

    // Something is drawn in both viewports, and the overlays draw over it.
    const box = await page.locator('#canvas').boundingBox();
    const half = box.width / 2, top = box.y + 90, height = box.height - 90 - 70;  // below the labels, above the legends
    const rects = [{ x: box.x + 10, y: top, width: half - 20, height }, { x: box.x + half + 10, y: top, width: half - 20, height }];
    const shot = async (path) => {
      const frames = await page.evaluate(() => animoptViewer.frames);
      await page.waitForFunction((frames) => animoptViewer.frames > frames + 2, frames, { timeout: 20000 });
      return page.screenshot(path ? { path } : {});
    };
    const withOverlays = await shot(join(out, spec.name + '.png'));

    // The overlays toggle (and draw something).
    await page.click('#skeleton');
    await page.click('#ghost');
    state = await page.evaluate(() => window.animoptViewer);
    check(!state.skeleton && !state.models[0].overlayVisible && !state.models[1].overlayVisible, 'skeleton toggle', problems);
    check(!state.ghost && !state.models[2].visible, 'ghost toggle', problems);
    const bare = await shot();
    const facts = await compareShots(browser, withOverlays, bare, rects);
    const [colours, bareColours, changed] = [facts.first, facts.second, facts.differing];
    check(colours[0] >= kMinColours && colours[1] >= kMinColours, `screenshot nearly blank: ${colours} colours`, problems);
    if (expected[0].joints > 0) {
      check(changed[0] >= kMinOverlayPixels && changed[1] >= kMinOverlayPixels,
        `the overlays change only ${changed} pixels`, problems);
    }
    if (expected[0].meshes > 0) {
      check(bareColours[0] >= kMinMeshColours && bareColours[1] >= kMinMeshColours,
        `without overlays nearly blank: ${bareColours} colours`, problems);
    }
    await page.click('#skeleton');
    await page.click('#ghost');
    state = await page.evaluate(() => window.animoptViewer);
    check(state.skeleton && state.ghost && state.models[1].overlayVisible && state.models[2].visible, 'toggles back', problems);
    spec.colours = `${colours.join(' and ')} (${bareColours.join(' and ')} without overlays, which change ${changed.join(' and ')} pixels)`;
    if (process.env.ANIMOPT_VIEW_CHECK_PROBE) {
      await page.evaluate(() => { document.getElementById('canvas').style.visibility = 'hidden'; });
      console.log(spec.name, 'blank', await distinctColours(browser, await page.screenshot(), rects));
    }
  } catch (error) {
    problems.push(String(error.message || error).split('\n')[0]);
  } finally {
    await page.close();
  }
  return problems.concat(errors);
}

const specPath = process.argv[2];
if (!specPath) {
  console.error('usage: node view_check.mjs SPEC.json');
  process.exit(2);
}
const spec = JSON.parse(readFileSync(specPath, 'utf8'));
const browser = await launch();
// Pages at a time: SwiftShader renders on the CPU, so more only help with more cores.
const kParallel = Math.max(1, Number(process.env.ANIMOPT_VIEW_CHECK_JOBS) || 1);
const results = new Array(spec.pages.length);
let next = 0;
async function worker() {
  while (next < spec.pages.length) {
    const index = next++;
    const pageSpec = spec.pages[index];
    const started = Date.now();
    const cancel = deadline(kPageSeconds, pageSpec.name);
    const problems = await checkPage(browser, pageSpec, spec.out);
    cancel();
    const seconds = ((Date.now() - started) / 1000).toFixed(1);
    results[index] = problems.length ? `FAIL ${pageSpec.name} (${seconds} s): ${problems.join('; ')}`
      : `ok ${pageSpec.name} (${seconds} s, distinct colours in the viewports ${pageSpec.colours})`;
  }
}
try {
  await Promise.all(Array.from({ length: Math.min(kParallel, spec.pages.length) }, worker));
} finally {
  await browser.close();
}
for (const line of results) console.log(line);
const failed = results.filter((line) => line.startsWith('FAIL')).length;
console.log(`${results.length - failed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
