// node tools/browser/meshopt_check.mjs ORIGINAL.glb COMPRESSED.glb MAX_OFFSET [SHOT.png]
//
// Loads COMPRESSED (EXT_meshopt_compression) in headless Chromium with three.js's
// GLTFLoader and its MeshoptDecoder (the ES-module builds of tools/viewer's three,
// served from a made-up origin through playwright's routing: modules do not load from
// file://), and ORIGINAL without the decoder; plays every animation of both on one
// clock (60 times over each clip) and measures, on the page, the largest distance
// between the world positions of the same joint (skin joints, else animated nodes,
// by node index) in the two, in model units. Renders the compressed scene once.
// Prints one JSON line {joints, animations, max_offset, moved, errors}. Exit 0 where
// there is no console error, page error or failed request, the joints move, and
// max_offset <= MAX_OFFSET; 1 otherwise; 77 without Chromium or playwright-core; 1
// after 120 s.
import { readFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { launch, watch, deadline } from './browser.mjs';

const [original, compressed, maxOffsetText, shot] = process.argv.slice(2);
if (!original || !compressed || maxOffsetText === undefined) {
  console.error('usage: node meshopt_check.mjs ORIGINAL.glb COMPRESSED.glb MAX_OFFSET [SHOT.png]');
  process.exit(2);
}
const maxOffset = Number(maxOffsetText);
const three = resolve(dirname(fileURLToPath(import.meta.url)), '../viewer/node_modules/three');
const kOrigin = 'http://animopt.test';

const kPage = `<!doctype html><html><head><meta charset="utf-8">
<script type="importmap">{"imports": {"three": "/three/build/three.module.js"}}</script></head>
<body style="margin:0"><script type="module">
import * as THREE from 'three';
import { GLTFLoader } from '/three/examples/jsm/loaders/GLTFLoader.js';
import { DRACOLoader } from '/three/examples/jsm/loaders/DRACOLoader.js';
import { MeshoptDecoder } from '/three/examples/jsm/libs/meshopt_decoder.module.js';
const draco = new DRACOLoader();
draco.setDecoderPath('/three/examples/js/libs/draco/gltf/');
const load = (url, meshopt) => {
  const loader = new GLTFLoader();
  loader.setDRACOLoader(draco);  // --draco --compress: Draco meshes, meshopt for the rest
  if (meshopt) loader.setMeshoptDecoder(MeshoptDecoder);
  return loader.loadAsync(url);
};
const jointsOf = (json) => {
  const joints = new Set();
  for (const skin of json.skins || []) for (const j of skin.joints || []) joints.add(j);
  if (!joints.size)
    for (const a of json.animations || []) for (const c of a.channels || []) if (c.target?.node !== undefined) joints.add(c.target.node);
  return [...joints].sort((x, y) => x - y);
};
try {
  const [a, b] = [await load('/models/original.glb', false), await load('/models/compressed.glb', true)];
  const joints = jointsOf(b.parser.json);
  const nodesA = await Promise.all(joints.map((j) => a.parser.getDependency('node', j)));
  const nodesB = await Promise.all(joints.map((j) => b.parser.getDependency('node', j)));
  let maxOffset = 0, moved = 0;
  const pa = new THREE.Vector3(), pb = new THREE.Vector3();
  for (let i = 0; i < b.animations.length; ++i) {
    const mixerA = new THREE.AnimationMixer(a.scene), mixerB = new THREE.AnimationMixer(b.scene);
    mixerA.clipAction(a.animations[i]).play();
    mixerB.clipAction(b.animations[i]).play();
    const duration = Math.max(a.animations[i].duration, b.animations[i].duration);
    const start = [];
    for (let s = 0; s <= 60; ++s) {
      const t = Math.min(duration * s / 60, duration * 0.999999);
      mixerA.setTime(t);
      mixerB.setTime(t);
      a.scene.updateMatrixWorld(true);
      b.scene.updateMatrixWorld(true);
      joints.forEach((j, k) => {
        nodesA[k].getWorldPosition(pa);
        nodesB[k].getWorldPosition(pb);
        maxOffset = Math.max(maxOffset, pa.distanceTo(pb));
        if (s === 0) start[k] = pb.clone();
        else moved = Math.max(moved, pb.distanceTo(start[k]));
      });
    }
    mixerA.stopAllAction();
    mixerB.stopAllAction();
  }
  const renderer = new THREE.WebGLRenderer({ antialias: false });
  renderer.setSize(640, 480);
  document.body.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x203040);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x444444, 2));
  scene.add(b.scene);
  const box = new THREE.Box3().setFromObject(b.scene);
  const size = box.getSize(new THREE.Vector3()).length() || 1, center = box.getCenter(new THREE.Vector3());
  const camera = new THREE.PerspectiveCamera(45, 640 / 480, size / 100, size * 100);
  camera.position.copy(center).add(new THREE.Vector3(0, size * 0.2, size * 1.2));
  camera.lookAt(center);
  renderer.render(scene, camera);
  window.RESULT = { joints: joints.length, animations: b.animations.length, max_offset: maxOffset, moved };
} catch (error) {
  console.error('load failed: ' + (error?.stack || error));
  window.RESULT = { failed: String(error) };
}
</script></body></html>`;

const cancel = deadline(120, compressed);
const browser = await launch();
let failed = false;
try {
  const page = await browser.newPage({ viewport: { width: 640, height: 480 } });
  const errors = watch(page);
  await page.route(kOrigin + '/**', (route) => {
    const path = new URL(route.request().url()).pathname;
    const types = { js: 'text/javascript', glb: 'model/gltf-binary', html: 'text/html', wasm: 'application/wasm' };
    const type = types[path.split('.').pop()] || 'application/octet-stream';
    let file = null;
    if (path === '/') return route.fulfill({ status: 200, contentType: 'text/html', body: kPage });
    if (path === '/models/original.glb') file = original;
    else if (path === '/models/compressed.glb') file = compressed;
    else if (path.startsWith('/three/') && !path.includes('..')) file = join(three, path.slice('/three/'.length));
    try {
      return route.fulfill({ status: 200, contentType: type, body: readFileSync(file) });
    } catch {
      return route.fulfill({ status: 404, body: 'not found' });
    }
  });
  await page.goto(kOrigin + '/', { waitUntil: 'load', timeout: 30000 });
  await page.waitForFunction(() => window.RESULT !== undefined, null, { timeout: 90000 });
  const result = await page.evaluate(() => window.RESULT);
  if (shot) await page.screenshot({ path: shot });
  console.log(JSON.stringify({ file: compressed, ...result, errors }));
  if (errors.length || result.failed || !(result.moved > 0) || !(result.max_offset <= maxOffset) || !result.joints) {
    console.error(`FAIL: ${compressed}: ${errors.length} errors, moved ${result.moved}, max offset ${result.max_offset}` +
      ` (at most ${maxOffset})` + (errors.length ? ': ' + errors.join(' | ') : ''));
    failed = true;
  }
} finally {
  await browser.close();
  cancel();
}
process.exit(failed ? 1 : 0);
