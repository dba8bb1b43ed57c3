// animopt view: plays the original and the optimized file side by side on one clock.
//
// Classic script (no modules, no fetch, no workers): Chromium blocks those on file://
// pages, and this page must work opened from disk. models.js sets window.ANIMOPT_VIEW
// (both files as base64 GLB, their external images as data URIs); three.js r147 and
// its GLTFLoader and OrbitControls are copied beside the page; Draco meshes decode on
// this thread with Draco's asm.js decoder (draco_decoder.js, loaded only when needed).
//
// window.animoptViewer is the page's state, for people and tests alike:
//   ready, time, playing, duration (s), animation (index), speed, skeleton, ghost,
//   models[0] original, models[1] optimized, models[2] the ghost (the original again):
//     {label, file, loaded, joints, animations, meshes, time, skeletonSegments, ...},
//   offset: largest distance optimized - original now of a joint or one of its shell
//     points {distance, percent, joint, point} (percent of the original's reference
//     size; the points animopt compare measures, at the default 1% shell),
//   follow: the camera follows the original's motion (on when it travels),
//   frames (drawn so far), errors, warnings,
//   play(), pause(), setTime(t), setAnimation(i), jointPositions(model) -> [x, y, z, ...],
//   measuredPoints(model) -> per joint its origin and X, Y, Z shell points.
(function () {
  'use strict';

  const state = {
    ready: false, time: 0, playing: false, duration: 0, animation: 0, speed: 1,
    skeleton: true, ghost: true, follow: false, models: [], offset: null, size: 1, frames: 0, errors: [], warnings: [],
    timings: {},  // ms since the page started: parsed, framed, drawn
  };
  window.animoptViewer = state;

  const $ = (id) => document.getElementById(id);
  const kColors = { original: 0x52b6ff, optimized: 0x6ee07a, ghost: 0xffa040 };
  const kFrameStep = 1 / 30;  // s, the arrow keys' step

  function showMessage(text, isError) {
    const box = $('message');
    box.textContent = text;
    box.className = isError ? 'error' : '';
  }

  function fail(text) {
    state.errors.push(text);
    showMessage(state.errors.join('\n'), true);
    console.error('animopt view: ' + text);
  }

  window.addEventListener('error', (event) => {
    if (event.message) fail(event.message);
  });
  window.addEventListener('unhandledrejection', (event) => {
    fail(String(event.reason && event.reason.message ? event.reason.message : event.reason));
  });

  function bytesText(bytes) {
    if (bytes < 1024) return bytes + ' B';
    if (bytes < 1024 * 1024) return (bytes / 1024).toFixed(1) + ' KiB';
    return (bytes / (1024 * 1024)).toFixed(2) + ' MiB';
  }

  function base64ToArrayBuffer(text) {
    const binary = atob(text);
    const bytes = new Uint8Array(binary.length);
    for (let i = 0; i < binary.length; ++i) bytes[i] = binary.charCodeAt(i);
    return bytes.buffer;
  }

  // Draco on this thread: the interface GLTFLoader expects of a DRACOLoader
  // (decodeDracoFile with glTF's unique attribute ids), over the asm.js module.
  function loadDraco() {
    return new Promise((resolve, reject) => {
      const script = document.createElement('script');
      script.src = 'draco_decoder.js';
      script.onerror = () => reject(new Error('draco_decoder.js did not load (it should be beside index.html)'));
      script.onload = () => {
        // The module is a thenable: wrap it before resolving.
        window.DracoDecoderModule({ onModuleLoaded: (draco) => resolve({ draco: draco }) });
      };
      document.head.appendChild(script);
    }).then((module) => dracoDecoder(module.draco));
  }

  function dracoDecoder(draco) {
    const dataTypes = {
      Float32Array: draco.DT_FLOAT32, Int8Array: draco.DT_INT8, Int16Array: draco.DT_INT16,
      Int32Array: draco.DT_INT32, Uint8Array: draco.DT_UINT8, Uint16Array: draco.DT_UINT16,
      Uint32Array: draco.DT_UINT32,
    };
    return {
      preload() { return this; },
      decodeDracoFile(buffer, callback, attributeIds, attributeTypes) {
        const decoder = new draco.Decoder();
        const input = new draco.DecoderBuffer();
        input.Init(new Int8Array(buffer), buffer.byteLength);
        let mesh = null;
        try {
          if (decoder.GetEncodedGeometryType(input) !== draco.TRIANGULAR_MESH) {
            throw new Error('Draco: not a triangle mesh');
          }
          mesh = new draco.Mesh();
          const status = decoder.DecodeBufferToMesh(input, mesh);
          if (!status.ok() || mesh.ptr === 0) throw new Error('Draco: decoding failed: ' + status.error_msg());
          const geometry = new THREE.BufferGeometry();
          for (const name in attributeIds) {
            const typeName = attributeTypes[name] || 'Float32Array';
            const ArrayType = window[typeName];
            const attribute = decoder.GetAttributeByUniqueId(mesh, attributeIds[name]);
            if (!attribute || attribute.ptr === 0) throw new Error('Draco: no attribute ' + attributeIds[name] + ' (' + name + ')');
            const components = attribute.num_components();
            const count = mesh.num_points() * components;
            const byteLength = count * ArrayType.BYTES_PER_ELEMENT;
            const pointer = draco._malloc(byteLength);
            decoder.GetAttributeDataArrayForAllPoints(mesh, attribute, dataTypes[typeName], byteLength, pointer);
            const array = new ArrayType(draco.HEAPF32.buffer, pointer, count).slice();
            draco._free(pointer);
            geometry.setAttribute(name, new THREE.BufferAttribute(array, components));
          }
          const indexCount = mesh.num_faces() * 3;
          const pointer = draco._malloc(indexCount * 4);
          decoder.GetTrianglesUInt32Array(mesh, indexCount * 4, pointer);
          geometry.setIndex(new THREE.BufferAttribute(new Uint32Array(draco.HEAPF32.buffer, pointer, indexCount).slice(), 1));
          draco._free(pointer);
          callback(geometry);
        } finally {
          if (mesh) draco.destroy(mesh);
          draco.destroy(input);
          draco.destroy(decoder);
        }
      },
    };
  }

  function parseGlb(entry, draco) {
    return new Promise((resolve, reject) => {
      const manager = new THREE.LoadingManager();
      // External images of a .gltf travel as data URIs under their URI.
      manager.setURLModifier((url) => (entry.images && entry.images[url] !== undefined ? entry.images[url] : url));
      const loader = new THREE.GLTFLoader(manager);
      if (draco) loader.setDRACOLoader(draco);
      loader.parse(base64ToArrayBuffer(entry.glb), '', resolve, (error) => reject(error));
    });
  }

  // One loaded file: its scene, mixer, joints and skeleton overlay.
  function makeModel(gltf, entry, role) {
    const root = gltf.scene;
    const json = gltf.parser.json;
    const nodeObjects = [];
    root.traverse((object) => {
      const association = gltf.parser.associations.get(object);
      if (association && association.nodes !== undefined && nodeObjects[association.nodes] === undefined) {
        nodeObjects[association.nodes] = object;
      }
    });
    // The skeleton: every skin's joints; without skins, the nodes the animations move.
    const jointSet = new Set();
    for (const skin of json.skins || []) for (const joint of skin.joints || []) jointSet.add(joint);
    if (jointSet.size === 0) {
      for (const animation of json.animations || []) {
        for (const channel of animation.channels || []) {
          if (channel.target && channel.target.node !== undefined) jointSet.add(channel.target.node);
        }
      }
    }
    const jointIndices = Array.from(jointSet).filter((i) => nodeObjects[i] !== undefined).sort((a, b) => a - b);
    const joints = jointIndices.map((i) => nodeObjects[i]);
    const jointOf = new Map(joints.map((object, k) => [object, k]));
    const parents = joints.map((object) => {
      for (let up = object.parent; up && up !== root; up = up.parent) if (jointOf.has(up)) return jointOf.get(up);
      return -1;
    });
    const segments = [];
    parents.forEach((parent, k) => { if (parent >= 0) segments.push(k, parent); });
    // Each joint's shell points, as animopt measures them: local points at the shell
    // distance (1% of the original's reference size) along its X, Y and Z axes in the
    // rest pose, so they move with the joint's scale as its vertices do. Where a rest
    // axis has length 0, the length with the joint's own scale 1; where that is 0, 1.
    const shell = 0.01 * (window.ANIMOPT_VIEW.models[0].reference_size || 1);
    root.updateMatrixWorld(true);
    const shellOffsets = joints.map((object) => {
      const rest = object.matrixWorld.elements;
      const unscaled = new THREE.Matrix4().compose(object.position, object.quaternion, new THREE.Vector3(1, 1, 1));
      if (object.parent) unscaled.premultiply(object.parent.matrixWorld);
      return [0, 1, 2].map((axis) => {
        let length = Math.hypot(rest[axis * 4], rest[axis * 4 + 1], rest[axis * 4 + 2]);
        if (!(length > 0)) {
          const e = unscaled.elements;
          length = Math.hypot(e[axis * 4], e[axis * 4 + 1], e[axis * 4 + 2]);
        }
        return shell / (length > 0 ? length : 1);
      });
    });
    const shellPositions = new Float64Array(Math.max(joints.length, 1) * 9);

    const color = kColors[role];
    const overlay = new THREE.Group();
    const linePositions = new Float32Array(Math.max(segments.length, 2) * 3);
    const lineGeometry = new THREE.BufferGeometry();
    lineGeometry.setAttribute('position', new THREE.BufferAttribute(linePositions, 3));
    lineGeometry.setDrawRange(0, segments.length);
    const lines = new THREE.LineSegments(lineGeometry, new THREE.LineBasicMaterial({
      color: color, depthTest: false, transparent: true, opacity: role === 'ghost' ? 0.7 : 0.95 }));
    const pointPositions = new Float32Array(Math.max(joints.length, 1) * 3);
    const pointGeometry = new THREE.BufferGeometry();
    pointGeometry.setAttribute('position', new THREE.BufferAttribute(pointPositions, 3));
    pointGeometry.setDrawRange(0, joints.length);
    const points = new THREE.Points(pointGeometry, new THREE.PointsMaterial({
      color: color, size: 5, sizeAttenuation: false, depthTest: false, transparent: true }));
    // Over the meshes; the optimized skeleton over the ghost's.
    lines.renderOrder = points.renderOrder = role === 'ghost' ? 10 : 11;
    lines.frustumCulled = points.frustumCulled = false;
    overlay.add(lines, points);

    let meshes = 0;
    root.traverse((object) => { if (object.isMesh) meshes += 1; });
    if (role === 'ghost') {
      const material = new THREE.MeshBasicMaterial({
        color: kColors.ghost, transparent: true, opacity: 0.22, depthWrite: false });
      root.traverse((object) => {
        if (!object.isMesh) return;
        object.material = Array.isArray(object.material) ? object.material.map(() => material) : material;
        object.renderOrder = 5;
      });
    }

    // The rest pose and morph weights, restored when the animation changes (a clip
    // leaves what it does not animate as the last one left it).
    const rest = [];
    root.traverse((object) => {
      rest.push([object, object.position.clone(), object.quaternion.clone(), object.scale.clone(),
        object.morphTargetInfluences ? object.morphTargetInfluences.slice() : null]);
    });
    const mixer = new THREE.AnimationMixer(root);
    const actions = gltf.animations.map((clip) => {
      const action = mixer.clipAction(clip);
      action.setLoop(THREE.LoopOnce, 1);
      action.clampWhenFinished = true;
      return action;
    });

    const info = {
      label: entry.label, file: entry.file, loaded: true, joints: joints.length, jointNames: joints.map((o) => o.name),
      animations: gltf.animations.length, animationNames: gltf.animations.map((clip) => clip.name),
      durations: gltf.animations.map((clip) => clip.duration), meshes: meshes, nodes: (json.nodes || []).length,
      skins: (json.skins || []).length, time: 0, skeletonSegments: segments.length / 2, overlayVisible: true,
      visible: true,
    };
    let current = -1;
    const position = new THREE.Vector3();
    const model = {
      root: root, overlay: overlay, info: info, joints: joints,
      setAnimation(index) {
        if (index === current) return;
        for (const action of actions) action.stop();
        for (const [object, p, q, s, weights] of rest) {
          object.position.copy(p);
          object.quaternion.copy(q);
          object.scale.copy(s);
          if (weights) for (let w = 0; w < weights.length; ++w) object.morphTargetInfluences[w] = weights[w];
        }
        current = index;
        if (actions[index]) actions[index].play();
      },
      setTime(time) {
        const action = actions[current];
        if (action) {
          action.time = Math.min(time, action.getClip().duration);
          mixer.update(0);
        }
        info.time = action ? action.time : 0;
        root.updateMatrixWorld(true);
        for (let k = 0; k < joints.length; ++k) {
          const m = joints[k].matrixWorld.elements;
          position.setFromMatrixPosition(joints[k].matrixWorld);
          position.toArray(pointPositions, k * 3);
          for (let axis = 0; axis < 3; ++axis) {
            for (let i = 0; i < 3; ++i) shellPositions[k * 9 + axis * 3 + i] = m[12 + i] + shellOffsets[k][axis] * m[axis * 4 + i];
          }
        }
        for (let s = 0; s < segments.length; ++s) {
          linePositions[s * 3] = pointPositions[segments[s] * 3];
          linePositions[s * 3 + 1] = pointPositions[segments[s] * 3 + 1];
          linePositions[s * 3 + 2] = pointPositions[segments[s] * 3 + 2];
        }
        lineGeometry.attributes.position.needsUpdate = true;
        pointGeometry.attributes.position.needsUpdate = true;
      },
      jointPositions() { return Array.from(pointPositions.subarray(0, joints.length * 3)); },
      // Per joint: its origin, then its X, Y and Z shell points (12 numbers a joint).
      measuredPoints() {
        const out = [];
        for (let k = 0; k < joints.length; ++k) {
          out.push(pointPositions[k * 3], pointPositions[k * 3 + 1], pointPositions[k * 3 + 2]);
          for (let i = 0; i < 9; ++i) out.push(shellPositions[k * 9 + i]);
        }
        return out;
      },
    };
    return model;
  }

  // The box of a model's pose now: its joints, and its meshes unless only_joints.
  // Skinned meshes are measured at up to 400 of their vertices, skinned (their
  // geometry's box is the bind pose's).
  function poseBox(model, box, onlyJoints) {
    const point = new THREE.Vector3(), meshBox = new THREE.Box3();
    box.makeEmpty();
    for (const joint of model.joints) box.expandByPoint(point.setFromMatrixPosition(joint.matrixWorld));
    if (onlyJoints && !box.isEmpty()) return box;
    model.root.traverse((object) => {
      if (!object.isMesh || !object.geometry || !object.geometry.attributes.position) return;
      if (!object.isSkinnedMesh) {
        if (!object.geometry.boundingBox) object.geometry.computeBoundingBox();
        box.union(meshBox.copy(object.geometry.boundingBox).applyMatrix4(object.matrixWorld));
        return;
      }
      const count = object.geometry.attributes.position.count;
      const stride = Math.max(1, Math.floor(count / 400));
      for (let i = 0; i < count; i += stride) {
        object.boneTransform(i, point.fromBufferAttribute(object.geometry.attributes.position, i));  // r147: in and out
        box.expandByPoint(point.applyMatrix4(object.matrixWorld));
      }
    });
    return box;
  }

  // Over every animation (sampled): the box all poses fill (the ground under a motion
  // that travels) and the largest pose (what the camera frames).
  function boundsOf(model) {
    const travel = new THREE.Box3(), pose = new THREE.Box3(), first = new THREE.Box3();
    const samples = 12;
    let poseSize = 0;
    const count = Math.max(model.info.animations, 1);
    for (let a = 0; a < count; ++a) {
      model.setAnimation(a);
      const duration = model.info.durations[a] || 0;
      for (let s = 0; s <= samples; ++s) {
        model.setTime(duration * s / samples);
        poseBox(model, pose);
        if (pose.isEmpty()) continue;
        if (first.isEmpty()) first.copy(pose);
        travel.union(pose);
        poseSize = Math.max(poseSize, pose.getSize(new THREE.Vector3()).length());
      }
    }
    if (travel.isEmpty()) {
      travel.set(new THREE.Vector3(-0.5, -0.5, -0.5), new THREE.Vector3(0.5, 0.5, 0.5));
      first.copy(travel);
    }
    const travelSize = travel.getSize(new THREE.Vector3()).length();
    return { travel: travel, first: first, poseSize: poseSize || travelSize || 1, travelSize: travelSize || 1 };
  }

  function makeScene(box, size) {  // box: the ground's extent; size: a pose's
    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0x15171c);
    scene.add(new THREE.HemisphereLight(0xffffff, 0x404450, 1.1));
    const light = new THREE.DirectionalLight(0xffffff, 1.0);
    light.position.set(0.5, 1, 0.8);
    scene.add(light);
    const center = box.getCenter(new THREE.Vector3());
    const extent = Math.max(box.max.x - box.min.x, box.max.z - box.min.z, size) * 1.5;
    const divisions = Math.min(Math.max(Math.round(extent / size * 6), 12), 120);  // cells about a sixth of a pose
    const grid = new THREE.GridHelper(extent, divisions, 0x4a505c, 0x2c3038);
    grid.position.set(center.x, box.min.y, center.z);
    scene.add(grid);
    return scene;
  }

  function start(models, entries) {
    const [original, optimized, ghost] = models;
    state.models = models.map((model) => model.info);
    state.timings.parsed = Math.round(performance.now());
    const bounds = boundsOf(original);
    state.timings.framed = Math.round(performance.now());
    const size = bounds.poseSize;
    const referenceSize = entries[0].reference_size > 0 ? entries[0].reference_size : size;
    state.size = referenceSize;
    const scenes = [makeScene(bounds.travel, size), makeScene(bounds.travel, size)];
    scenes[0].add(original.root, original.overlay);
    scenes[1].add(optimized.root, ghost.root, optimized.overlay, ghost.overlay);

    const canvas = $('canvas');
    const renderer = new THREE.WebGLRenderer({ canvas: canvas, antialias: true });
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.outputEncoding = THREE.sRGBEncoding;
    // Framed on one pose; a motion that travels more than its size is followed.
    const camera = new THREE.PerspectiveCamera(35, 1, size / 1000, Math.max(size, bounds.travelSize) * 100);
    const follow = $('follow');
    follow.checked = bounds.travelSize > 1.5 * size;
    const framed = follow.checked ? bounds.first : bounds.travel;
    const center = framed.getCenter(new THREE.Vector3());
    // Far enough for the box's height and width to fit one pane, seen from the front.
    const extent = framed.getSize(new THREE.Vector3());
    const aspect = Math.max(canvas.clientWidth / 2, 1) / Math.max(canvas.clientHeight, 1);
    const halfFov = THREE.MathUtils.degToRad(35 / 2);
    const width = Math.max(extent.x, extent.z);
    const distance = Math.max(extent.y / 2 / Math.tan(halfFov), width / 2 / (Math.tan(halfFov) * aspect)) * 1.45 +
      width / 2 || size;
    camera.position.copy(center).add(new THREE.Vector3(0.55, 0.35, 1).normalize().multiplyScalar(distance));
    const controls = new THREE.OrbitControls(camera, canvas);
    controls.target.copy(center);
    controls.update();
    const followed = new THREE.Vector3().copy(center);  // where the camera last looked, following
    const followBox = new THREE.Box3(), followCenter = new THREE.Vector3();

    // Animations by index: animopt keeps their order.
    const animationCount = Math.max(original.info.animations, optimized.info.animations);
    const select = $('animation');
    for (let a = 0; a < animationCount; ++a) {
      const option = document.createElement('option');
      const name = original.info.animationNames[a] || optimized.info.animationNames[a] || '';
      const duration = Math.max(original.info.durations[a] || 0, optimized.info.durations[a] || 0);
      option.value = String(a);
      option.textContent = a + (name ? " '" + name + "'" : '') + ' (' + duration.toFixed(2) + ' s)';
      select.appendChild(option);
    }
    $('animation-label').hidden = animationCount < 2;
    if (original.info.animations !== optimized.info.animations) {
      state.warnings.push('the files have ' + original.info.animations + ' and ' + optimized.info.animations + ' animations');
    }

    const scrubber = $('scrubber');
    const playButton = $('play');
    const timeText = $('time');
    const offsetText = document.querySelector('#pane-optimized .offset');  // in the legend

    function applyTime() {
      for (const model of models) model.setTime(state.time);
      if (state.follow) {
        // Move the camera with the original's pose, across the ground only.
        poseBox(original, followBox, true);
        if (!followBox.isEmpty()) {
          followBox.getCenter(followCenter);
          followCenter.y = followed.y;
          const delta = followCenter.clone().sub(followed);
          camera.position.add(delta);
          controls.target.add(delta);
          followed.copy(followCenter);
          controls.update();
        }
      }
      scrubber.value = String(state.time);
      timeText.textContent = state.time.toFixed(3) + ' / ' + state.duration.toFixed(3) + ' s';
      // How far the optimized joints and their shell points are from the original's
      // now (same joint order when the files have the same skeleton).
      const a = original.measuredPoints(), b = optimized.measuredPoints();
      if (a.length === b.length && a.length > 0) {
        let worst = 0, worstAt = 0;
        for (let k = 0; k < a.length; k += 3) {
          const d = Math.hypot(a[k] - b[k], a[k + 1] - b[k + 1], a[k + 2] - b[k + 2]);
          if (d > worst) { worst = d; worstAt = k / 3; }
        }
        const joint = Math.floor(worstAt / 4), point = ['origin', 'X shell point', 'Y shell point', 'Z shell point'][worstAt % 4];
        const name = original.info.jointNames[joint] || ('joint ' + joint);
        state.offset = { distance: worst, percent: 100 * worst / referenceSize, joint: name, point: point };
        offsetText.textContent = 'now: joints and shell points within ' + worst.toPrecision(3) + ' of the original (' +
          state.offset.percent.toPrecision(2) + '% of its size), farthest: ' + name + ' (' + point + ')';
      } else {
        state.offset = null;
        offsetText.textContent = 'the skeletons differ (' + a.length / 3 + ' and ' + b.length / 3 + ' joints)';
      }
    }

    function setAnimation(index) {
      state.animation = index;
      for (const model of models) model.setAnimation(index);
      state.duration = Math.max(original.info.durations[index] || 0, optimized.info.durations[index] || 0);
      scrubber.max = String(state.duration);
      select.value = String(index);
      state.time = Math.min(state.time, state.duration);
      applyTime();
    }

    function setPlaying(playing) {
      state.playing = playing && state.duration > 0;
      playButton.textContent = state.playing ? 'Pause' : 'Play';
    }

    function setOverlays() {
      state.skeleton = $('skeleton').checked;
      state.ghost = $('ghost').checked;
      original.overlay.visible = optimized.overlay.visible = state.skeleton;
      ghost.root.visible = state.ghost;
      ghost.overlay.visible = state.ghost && state.skeleton;
      original.info.overlayVisible = optimized.info.overlayVisible = state.skeleton;
      ghost.info.visible = state.ghost;
      ghost.info.overlayVisible = ghost.overlay.visible;
      state.follow = follow.checked;
    }

    playButton.addEventListener('click', () => setPlaying(!state.playing));
    scrubber.addEventListener('input', () => {
      state.time = Math.min(Math.max(Number(scrubber.value) || 0, 0), state.duration);
      applyTime();
    });
    select.addEventListener('change', () => setAnimation(Number(select.value)));
    $('speed').addEventListener('change', () => { state.speed = Number($('speed').value) || 1; });
    $('skeleton').addEventListener('change', setOverlays);
    $('ghost').addEventListener('change', setOverlays);
    follow.addEventListener('change', setOverlays);
    window.addEventListener('keydown', (event) => {
      if (event.target && (event.target.tagName === 'SELECT' || event.target.tagName === 'INPUT') && event.key !== ' ') return;
      if (event.key === ' ') {
        setPlaying(!state.playing);
      } else if (event.key === 'ArrowRight' || event.key === 'ArrowLeft') {
        setPlaying(false);
        const step = event.key === 'ArrowRight' ? kFrameStep : -kFrameStep;
        state.time = Math.min(Math.max(state.time + step, 0), state.duration);
        applyTime();
      } else if (event.key === 'Home') {
        state.time = 0;
        applyTime();
      } else {
        return;
      }
      event.preventDefault();
    });

    state.play = () => setPlaying(true);
    state.pause = () => setPlaying(false);
    state.setTime = (time) => { state.time = Math.min(Math.max(Number(time) || 0, 0), state.duration); applyTime(); };
    state.setAnimation = (index) => setAnimation(index);
    state.jointPositions = (index) => models[index].jointPositions();
    state.measuredPoints = (index) => models[index].measuredPoints();

    const stage = $('stage');
    function render() {
      const width = canvas.clientWidth, height = canvas.clientHeight;
      if (width === 0 || height === 0) return;
      const vertical = height > width * 1.1;  // tall windows: one above the other
      stage.className = vertical ? 'split-y' : 'split-x';
      const ratio = renderer.getPixelRatio();
      if (canvas.width !== Math.floor(width * ratio) || canvas.height !== Math.floor(height * ratio)) {
        renderer.setSize(width, height, false);
      }
      const paneWidth = vertical ? width : Math.floor(width / 2);
      const paneHeight = vertical ? Math.floor(height / 2) : height;
      camera.aspect = paneWidth / paneHeight;
      camera.updateProjectionMatrix();
      renderer.setScissorTest(true);
      for (let side = 0; side < 2; ++side) {
        // Viewport y counts from the bottom.
        const x = vertical ? 0 : side * paneWidth;
        const y = vertical ? (side === 0 ? height - paneHeight : 0) : 0;
        const w = vertical ? width : (side === 0 ? paneWidth : width - paneWidth);
        renderer.setViewport(x, y, w, paneHeight);
        renderer.setScissor(x, y, w, paneHeight);
        renderer.render(scenes[side], camera);
      }
      state.frames += 1;
    }

    let last = null;
    function frame(now) {
      if (last !== null && state.playing && state.duration > 0) {
        const step = Math.min((now - last) / 1000, 0.25) * state.speed;  // s; a hidden tab does not jump
        state.time = (state.time + step) % state.duration;
        applyTime();
      }
      last = now;
      render();
      requestAnimationFrame(frame);
    }

    entries.forEach((entry, side) => {
      const pane = $(side === 0 ? 'pane-original' : 'pane-optimized');
      const info = models[side].info;
      pane.querySelector('.file').textContent = entry.file;
      const facts = [bytesText(entry.file_bytes), 'animation ' + bytesText(entry.animation_bytes),
        info.animations + (info.animations === 1 ? ' animation' : ' animations'), info.joints + ' joints'];
      if (info.meshes === 0) facts.push('no mesh: skeleton only');
      pane.querySelector('.facts').textContent = facts.join(', ');
    });
    const saved = entries[0].file_bytes > 0 ? 100 * (1 - entries[1].file_bytes / entries[0].file_bytes) : 0;
    $('summary').textContent = entries[0].file + ' (' + bytesText(entries[0].file_bytes) + ') against ' + entries[1].file +
      ' (' + bytesText(entries[1].file_bytes) + ', ' + (saved >= 0 ? saved.toFixed(1) + '% smaller' : (-saved).toFixed(1) + '% larger') + ')';
    document.title = 'animopt view: ' + entries[0].file + ' / ' + entries[1].file;
    if (state.warnings.length) $('warnings').textContent = 'warning: ' + state.warnings.join('; ');

    setOverlays();
    setAnimation(0);
    setPlaying(false);
    playButton.disabled = scrubber.disabled = false;
    showMessage('', false);
    render();
    state.timings.drawn = Math.round(performance.now());
    state.ready = true;
    requestAnimationFrame(frame);
  }

  function main() {
    const view = window.ANIMOPT_VIEW;
    if (typeof THREE === 'undefined' || !THREE.GLTFLoader || !THREE.OrbitControls) {
      fail('three.js did not load (three.min.js, GLTFLoader.js and OrbitControls.js should be beside index.html)');
      return;
    }
    if (!view || !view.models || view.models.length !== 2) {
      fail('models.js did not load (it should be beside index.html)');
      return;
    }
    for (const entry of view.models) for (const warning of entry.warnings || []) state.warnings.push(warning);
    showMessage('loading ' + view.models[0].file + ' and ' + view.models[1].file + '...', false);
    const dracoReady = view.draco ? loadDraco() : Promise.resolve(null);
    dracoReady.then((draco) => {
      // The ghost is the original loaded a second time, drawn translucent.
      const roles = ['original', 'optimized', 'ghost'];
      const entries = [view.models[0], view.models[1], view.models[0]];
      return Promise.all(entries.map((entry, i) => parseGlb(entry, draco).then(
        (gltf) => makeModel(gltf, entry, roles[i]),
        (error) => { throw new Error(entry.label + ' ' + entry.file + ': ' + (error && error.message ? error.message : error)); })))
        .then((models) => {
          models[2].info.label = 'ghost';
          start(models, view.models);
        });
    }).catch((error) => fail(error && error.message ? error.message : String(error)));
  }

  main();
})();
