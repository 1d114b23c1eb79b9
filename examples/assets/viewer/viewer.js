// The viewer of plans and simulated runs: reads window.VIEWER_DATA (written by the experiments'
// viewer module), draws the robot from its URDF with the model's forward kinematics, and plays
// the motions. Plain script on the global THREE (three.js r147): it runs from file:// with no
// server. Its state is on window.viewerState for the browser test.
(function () {
  'use strict';

  const DATA = window.VIEWER_DATA;
  const ROBOT = DATA.robot;
  const UP = new THREE.Vector3(0, 1, 0);
  const FOOT_COLORS = ['#d6336c', '#2b8a3e', '#1c7ed6', '#f59f00', '#7048e8', '#0c8599'];
  /** Arrow length (m) of a force equal to the robot's weight. */
  const FORCE_SCALE = 0.5 / (Math.max(ROBOT.mass, 1e-3) * 9.81);
  /** A simulated foot is in contact above this normal force (N). */
  const CONTACT_FORCE = 0.1;

  const state = {
    ready: false,
    motion: null,
    motions: DATA.motions.map((m) => m.name),
    time: 0,
    duration: 0,
    playing: false,
    speed: 1,
    follow: true,
    basePosition: null,
    followed: null,
    firstFrameMs: null,
    /** Milestones of the first load (ms since navigation start). */
    timings: { script: performance.now() },
    framesDrawn: 0,
  };
  window.viewerState = state;

  // ---- packed data -------------------------------------------------------------------------

  function bytesOf(base64) {
    const text = atob(base64);
    const bytes = new Uint8Array(text.length);
    for (let i = 0; i < text.length; i++) bytes[i] = text.charCodeAt(i);
    return bytes;
  }

  async function inflate(base64) {
    const stream = new Blob([bytesOf(base64)]).stream()
      .pipeThrough(new DecompressionStream('deflate-raw'));
    return new Response(stream).arrayBuffer();
  }

  /** Channel-major values: channel k, frame i at [k * frames + i] (see the module encode.rs). */
  async function unpack(packed) {
    const view = new DataView(await inflate(packed.data));
    const n = packed.frames;
    const out = new Float64Array(n * packed.lo.length);
    packed.lo.forEach((lo, k) => {
      const step = packed.step[k];
      let level = 0;
      for (let i = 0; i < n; i++) {
        level = (level + view.getUint16(2 * (k * n + i), true)) & 0xffff;
        out[k * n + i] = lo + step * level;
      }
    });
    return out;
  }

  // Every surface is Lambert-shaded and every line vertex-coloured: two shader programs, which
  // a software renderer compiles before the first frame.

  // ---- scene -------------------------------------------------------------------------------

  const container = document.getElementById('scene');
  const renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
  renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
  renderer.setSize(container.clientWidth, container.clientHeight);
  // The first frame is drawn without shadows, whose shaders take a software renderer (headless
  // Chromium) about half a second to compile; the next frame has them (enableShadows).
  renderer.shadowMap.enabled = false;
  renderer.shadowMap.type = THREE.PCFShadowMap;
  container.appendChild(renderer.domElement);

  const scene = new THREE.Scene();
  scene.background = new THREE.Color('#dfe6ee');
  const camera = new THREE.PerspectiveCamera(45, container.clientWidth / container.clientHeight, 0.01, 200);
  camera.up.set(0, 0, 1);
  camera.position.set(0.9, -1.3, 0.7);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.target.set(0, 0, 0.2);
  controls.update();

  scene.add(new THREE.HemisphereLight('#ffffff', '#8d8d8d', 0.75));
  const sun = new THREE.DirectionalLight('#ffffff', 0.8);
  sun.castShadow = true;
  sun.shadow.mapSize.set(1024, 1024);
  Object.assign(sun.shadow.camera, { left: -1.5, right: 1.5, top: 1.5, bottom: -1.5, near: 0.1, far: 12 });
  scene.add(sun, sun.target);

  const ground = new THREE.Mesh(new THREE.PlaneGeometry(400, 400),
    new THREE.MeshLambertMaterial({ color: '#f4f6f8' }));
  ground.receiveShadow = true;
  scene.add(ground);
  const grid = makeGrid(8, 0.25, 4);
  scene.add(grid);

  /**
   * Lines on the ground every `step` (m) within ±`half`, every `major`-th one darker, cut in
   * pieces of one `step` (a software rasterizer drops a long line that passes behind the camera).
   */
  function makeGrid(half, step, major) {
    const n = Math.round(half / step);
    const points = [];
    const colors = [];
    const minorColor = new THREE.Color('#c3cad3');
    const majorColor = new THREE.Color('#8f9aa6');
    for (let i = -n; i <= n; i++) {
      const c = i % major === 0 ? majorColor : minorColor;
      const x = i * step;
      for (let k = -n; k < n; k++) {
        const a = k * step;
        const b = a + step;
        points.push(x, a, 0, x, b, 0, a, x, 0, b, x, 0);
        for (let v = 0; v < 4; v++) colors.push(c.r, c.g, c.b);
      }
    }
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(points, 3));
    geometry.setAttribute('color', new THREE.Float32BufferAttribute(colors, 3));
    const lines = new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ vertexColors: true }));
    lines.position.z = 0.0005;
    lines.userData.major = major * step;
    return lines;
  }

  let dirty = true;
  controls.addEventListener('change', () => { dirty = true; });
  window.addEventListener('resize', () => {
    camera.aspect = container.clientWidth / container.clientHeight;
    camera.updateProjectionMatrix();
    renderer.setSize(container.clientWidth, container.clientHeight);
    dirty = true;
  });

  // ---- the robot ---------------------------------------------------------------------------

  let meshGeometries = [];

  async function loadMeshes() {
    const loader = new THREE.STLLoader();
    meshGeometries = await Promise.all(ROBOT.meshes.map(async (m) => loader.parse(await inflate(m.data))));
  }

  function shapeGeometry(shape) {
    switch (shape.kind) {
      case 'mesh': return meshGeometries[shape.mesh];
      case 'box': return new THREE.BoxGeometry(shape.size[0], shape.size[1], shape.size[2]);
      case 'sphere': return new THREE.SphereGeometry(shape.radius, 24, 16);
      case 'cylinder':
        return new THREE.CylinderGeometry(shape.radius, shape.radius, shape.length, 24).rotateX(Math.PI / 2);
      case 'capsule':
        return new THREE.CapsuleGeometry(shape.radius, shape.length, 8, 16).rotateX(Math.PI / 2);
      default: return null;
    }
  }

  function material(visual, track) {
    if (track.kind === 'plan') {
      return new THREE.MeshLambertMaterial({
        color: track.color, transparent: true, opacity: 0.3, depthWrite: false,
      });
    }
    const color = new THREE.Color().setRGB(visual.color[0], visual.color[1], visual.color[2])
      .lerp(new THREE.Color(track.color || '#888888'), 0.3);
    return new THREE.MeshLambertMaterial({ color });
  }

  /** The joint tree: per joint a fixed placement and a moving child, per link its frame. */
  function makeRobot(track) {
    const root = new THREE.Group();
    const moving = [];
    ROBOT.joints.forEach((j) => {
      const fixed = new THREE.Group();
      fixed.position.fromArray(j.position);
      fixed.quaternion.fromArray(j.quaternion);
      const motion = new THREE.Group();
      fixed.add(motion);
      (j.parent < 0 ? root : moving[j.parent]).add(fixed);
      moving.push(motion);
    });
    const links = {};
    ROBOT.links.forEach((l) => {
      const frame = new THREE.Group();
      frame.position.fromArray(l.position);
      frame.quaternion.fromArray(l.quaternion);
      (l.joint < 0 ? root : moving[l.joint]).add(frame);
      links[l.name] = frame;
      l.visuals.forEach((v) => {
        const geometry = shapeGeometry(v.shape);
        if (!geometry) return;
        const mesh = new THREE.Mesh(geometry, material(v, track));
        mesh.position.fromArray(v.position);
        mesh.quaternion.fromArray(v.quaternion);
        if (v.shape.kind === 'mesh') mesh.scale.fromArray(v.shape.scale);
        mesh.castShadow = track.kind !== 'plan';
        mesh.renderOrder = track.kind === 'plan' ? 1 : 0;
        frame.add(mesh);
      });
    });
    return { root, moving, links };
  }

  const axes = ROBOT.joints.map((j) => new THREE.Vector3().fromArray(j.axis));

  /** oM_j = oM_parent · pM_j · M_j(q): sets each joint's motion M_j(q). */
  function setConfiguration(robot, q) {
    ROBOT.joints.forEach((j, k) => {
      const m = robot.moving[k];
      const i = j.iq;
      if (j.kind === 'free') {
        m.position.set(q[i], q[i + 1], q[i + 2]);
        m.quaternion.set(q[i + 3], q[i + 4], q[i + 5], q[i + 6]).normalize();
      } else if (j.kind === 'revolute') {
        m.quaternion.setFromAxisAngle(axes[k], q[i]);
      } else if (j.kind === 'prismatic') {
        m.position.copy(axes[k]).multiplyScalar(q[i]);
      }
    });
    robot.root.updateMatrixWorld(true);
  }

  // ---- markers -----------------------------------------------------------------------------

  const shaftGeometry = new THREE.CylinderGeometry(1, 1, 1, 12).translate(0, 0.5, 0);
  const headGeometry = new THREE.ConeGeometry(1, 1, 16).translate(0, 0.5, 0);

  function makeArrow(color, radius, opacity) {
    const mat = new THREE.MeshLambertMaterial({ color, transparent: opacity < 1, opacity });
    const arrow = new THREE.Group();
    const shaft = new THREE.Mesh(shaftGeometry, mat);
    const head = new THREE.Mesh(headGeometry, mat);
    arrow.add(shaft, head);
    arrow.userData = { shaft, head, radius };
    arrow.visible = false;
    scene.add(arrow);
    return arrow;
  }

  const direction = new THREE.Vector3();

  /** Draws `vector` (scaled) from `origin`; hidden when too short. */
  function setArrow(arrow, origin, vector, scale) {
    const length = vector.length() * scale;
    arrow.visible = length > 1e-3;
    if (!arrow.visible) return;
    const { shaft, head, radius } = arrow.userData;
    const headLength = Math.min(0.3 * length, 6 * radius);
    direction.copy(vector).normalize();
    arrow.position.copy(origin);
    arrow.quaternion.setFromUnitVectors(UP, direction);
    shaft.scale.set(radius, length - headLength, radius);
    head.scale.set(2.2 * radius, headLength, 2.2 * radius);
    head.position.set(0, length - headLength, 0);
  }

  // ---- motions -----------------------------------------------------------------------------

  let current = null;
  const tmp = new THREE.Vector3();
  const tmp2 = new THREE.Vector3();

  /** Value of `channel` of `track` at time t (linear between grid samples). */
  function sampler(motion, values) {
    return (track, channel, t) => {
      const f = Math.min(Math.max(t / motion.dt, 0), track.frames - 1);
      const i = Math.floor(f);
      const a = f - i;
      const base = channel * motion.frames;
      const x0 = values[base + i];
      return a > 0 && i + 1 < track.frames ? x0 + a * (values[base + i + 1] - x0) : x0;
    };
  }

  function comLine(motion, values, track) {
    const points = new Float32Array(3 * track.frames);
    for (let i = 0; i < track.frames; i++) {
      for (let c = 0; c < 3; c++) points[3 * i + c] = values[(track.com + c) * motion.frames + i];
    }
    const color = new THREE.Color(track.color);
    const colors = new Float32Array(3 * track.frames);
    for (let i = 0; i < track.frames; i++) color.toArray(colors, 3 * i);
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(points, 3));
    geometry.setAttribute('color', new THREE.BufferAttribute(colors, 3));
    return new THREE.Line(geometry, new THREE.LineBasicMaterial({ vertexColors: true }));
  }

  function contactMarkers(motion) {
    const group = new THREE.Group();
    const discs = [];
    motion.contacts.forEach((phases, e) => {
      phases.forEach((p) => {
        const color = FOOT_COLORS[e % FOOT_COLORS.length];
        const mat = new THREE.MeshLambertMaterial({
          color, emissive: color, emissiveIntensity: 0.5, transparent: true, opacity: 0.35, depthWrite: false,
        });
        const disc = new THREE.Mesh(new THREE.CircleGeometry(0.018, 24), mat);
        disc.position.set(p.position[0], p.position[1], p.position[2] + 0.001);
        group.add(disc);
        discs.push({ disc, phase: p });
      });
    });
    scene.add(group);
    return { group, discs };
  }

  function makeTrack(motion, values, track) {
    const robot = makeRobot(track);
    scene.add(robot.root);
    const line = comLine(motion, values, track);
    scene.add(line);
    const simulated = track.kind === 'simulated';
    const comMarker = new THREE.Mesh(new THREE.SphereGeometry(0.012, 16, 12),
      new THREE.MeshLambertMaterial({ color: track.color, emissive: track.color, emissiveIntensity: 0.5 }));
    scene.add(comMarker);
    const feet = track.foot_forces === null ? [] : motion.effectors.map(() =>
      makeArrow(track.color, simulated ? 0.006 : 0.003, simulated ? 1 : 0.6));
    const net = track.net_force === null ? null : makeArrow(track.color, 0.004, 0.45);
    const pushes = track.pushes.map(() => makeArrow('#e03131', 0.008, 1));
    return {
      data: track, robot, line, comMarker, feet, net, pushes, visible: track.visible,
      objects: [robot.root, line, comMarker],
    };
  }

  async function selectMotion(name) {
    const motion = DATA.motions.find((m) => m.name === name);
    if (!motion) throw new Error('no motion named ' + name);
    state.ready = false;
    setStatus('loading ' + name + '…');
    const values = await unpack(motion.packed);
    if (current) disposeMotion(current);
    const tracks = motion.tracks.map((t) => makeTrack(motion, values, t));
    current = {
      motion, values, tracks, sample: sampler(motion, values), contacts: contactMarkers(motion),
    };
    state.motion = name;
    state.duration = Math.max(0, (motion.frames - 1) * motion.dt);
    scrub.max = String(state.duration);
    scrub.step = String(motion.dt);
    menu.value = name;
    buildTrackList();
    setTime(0);
    followBase(true);
    setStatus('');
    dirty = true;
  }

  function disposeMotion(m) {
    m.tracks.forEach((t) => {
      t.objects.concat(t.feet, t.pushes, t.net ? [t.net] : []).forEach((o) => scene.remove(o));
    });
    scene.remove(m.contacts.group);
  }

  // ---- time --------------------------------------------------------------------------------

  const q = new Float64Array(ROBOT.nq);

  function updateTrack(t, track) {
    const show = track.visible;
    track.objects.forEach((o) => { o.visible = show; });
    const d = track.data;
    if (!show) {
      track.feet.concat(track.pushes, track.net ? [track.net] : []).forEach((a) => { a.visible = false; });
      return;
    }
    for (let i = 0; i < ROBOT.nq; i++) q[i] = current.sample(d, d.q + i, t);
    setConfiguration(track.robot, q);
    const com = tmp2.set(current.sample(d, d.com, t), current.sample(d, d.com + 1, t), current.sample(d, d.com + 2, t));
    track.comMarker.position.copy(com);
    if (track.net) {
      tmp.set(current.sample(d, d.net_force, t), current.sample(d, d.net_force + 1, t), current.sample(d, d.net_force + 2, t));
      setArrow(track.net, com, tmp, FORCE_SCALE);
    }
    track.feet.forEach((arrow, e) => {
      const c = d.foot_forces + 3 * e;
      tmp.set(current.sample(d, c, t), current.sample(d, c + 1, t), current.sample(d, c + 2, t));
      const link = track.robot.links[current.motion.effectors[e]];
      const origin = link ? link.getWorldPosition(new THREE.Vector3()) : com;
      setArrow(arrow, origin, tmp, FORCE_SCALE);
    });
    d.pushes.forEach((p, k) => {
      const active = t + current.motion.t0 >= p.start && t + current.motion.t0 < p.start + p.duration;
      const arrow = track.pushes[k];
      if (!active) { arrow.visible = false; return; }
      tmp.fromArray(p.force);
      const base = track.robot.moving[0].getWorldPosition(new THREE.Vector3());
      const origin = base.addScaledVector(tmp, -FORCE_SCALE);
      setArrow(arrow, origin, tmp, FORCE_SCALE);
    });
  }

  function setTime(t) {
    if (!current) return;
    state.time = Math.min(Math.max(t, 0), state.duration);
    const time = state.time + current.motion.t0;
    current.tracks.forEach((track) => updateTrack(state.time, track));
    current.contacts.discs.forEach(({ disc, phase }) => {
      const active = time >= phase.start && time < phase.end;
      disc.material.opacity = active ? 0.95 : 0.3;
      disc.scale.setScalar(active ? 1.35 : 1);
    });
    const followed = followedTrack();
    state.followed = followed ? followed.data.label : null;
    state.basePosition = followed ? basePosition(followed) : null;
    scrub.value = String(state.time);
    timeLabel.textContent = state.time.toFixed(2) + ' / ' + state.duration.toFixed(2) + ' s';
    updatePhases(time);
    updateMetrics();
    dirty = true;
  }

  function followedTrack() {
    const visible = current.tracks.filter((t) => t.visible);
    return visible.find((t) => t.data.kind === 'simulated') || visible[0] || null;
  }

  function basePosition(track) {
    const p = track.robot.moving[0].getWorldPosition(new THREE.Vector3());
    return [p.x, p.y, p.z];
  }

  /** Moves the orbit target (and the camera with it) onto the followed robot's base. */
  function followBase(force) {
    if (!current || (!state.follow && !force) || !state.basePosition) return;
    const target = tmp.fromArray(state.basePosition);
    const delta = target.clone().sub(controls.target);
    controls.target.add(delta);
    camera.position.add(delta);
    controls.update();
    sun.target.position.copy(target);
    const cell = grid.userData.major;
    grid.position.set(Math.round(target.x / cell) * cell, Math.round(target.y / cell) * cell, grid.position.z);
    sun.position.copy(target).add(new THREE.Vector3(1.5, -1.0, 4.0));
  }

  // ---- panel -------------------------------------------------------------------------------

  const menu = document.getElementById('motion');
  const scrub = document.getElementById('scrub');
  const playButton = document.getElementById('play');
  const speedMenu = document.getElementById('speed');
  const followBox = document.getElementById('follow');
  const timeLabel = document.getElementById('time');
  const trackList = document.getElementById('tracks');
  const phaseTable = document.getElementById('phases');
  const metricTable = document.getElementById('metrics');
  const statusLine = document.getElementById('status');

  function setStatus(text) { statusLine.textContent = text; }

  function buildMenu() {
    const groups = new Map();
    DATA.motions.forEach((m) => {
      if (!groups.has(m.group)) {
        const g = document.createElement('optgroup');
        g.label = m.group;
        groups.set(m.group, g);
        menu.appendChild(g);
      }
      const option = document.createElement('option');
      option.value = m.name;
      option.textContent = m.name;
      groups.get(m.group).appendChild(option);
    });
    menu.addEventListener('change', () => {
      selectMotion(menu.value).catch(report);
    });
  }

  function buildTrackList() {
    trackList.replaceChildren();
    current.tracks.forEach((track) => {
      const label = document.createElement('label');
      const box = document.createElement('input');
      box.type = 'checkbox';
      box.checked = track.visible;
      box.dataset.track = track.data.label;
      box.addEventListener('change', () => setTrackVisible(track.data.label, box.checked));
      const swatch = document.createElement('span');
      swatch.className = 'swatch';
      swatch.style.background = track.data.color;
      swatch.style.opacity = track.data.kind === 'plan' ? 0.45 : 1;
      label.append(box, swatch, document.createTextNode(track.data.label));
      trackList.appendChild(label);
    });
  }

  function setTrackVisible(labelText, visible) {
    const track = current.tracks.find((t) => t.data.label === labelText);
    if (!track) throw new Error('no track ' + labelText);
    track.visible = visible;
    const box = trackList.querySelector('input[data-track="' + CSS.escape(labelText) + '"]');
    if (box) box.checked = visible;
    setTime(state.time);
  }

  function cell(row, text, cls) {
    const td = document.createElement('td');
    td.textContent = text;
    if (cls) td.className = cls;
    row.appendChild(td);
  }

  function updatePhases(time) {
    const m = current.motion;
    const runs = current.tracks.filter((t) => t.visible && t.data.kind === 'simulated' && t.data.foot_forces !== null);
    phaseTable.replaceChildren();
    const head = phaseTable.insertRow();
    ['foot', 'plan'].concat(runs.map((r) => r.data.label.replace(', simulated', ' (sim)'))).forEach((h) => {
      const th = document.createElement('th');
      th.textContent = h;
      head.appendChild(th);
    });
    m.effectors.forEach((name, e) => {
      const row = phaseTable.insertRow();
      cell(row, name);
      const stance = m.contacts[e].some((p) => time >= p.start && time < p.end);
      cell(row, stance ? 'stance' : 'swing', stance ? 'on' : 'off');
      runs.forEach((r) => {
        const fz = current.sample(r.data, r.data.foot_forces + 3 * e + 2, state.time);
        const touching = fz > CONTACT_FORCE;
        cell(row, touching ? 'contact' : '—', touching ? 'on' : 'off');
      });
    });
  }

  function updateMetrics() {
    metricTable.replaceChildren();
    const add = (label, value, cls) => {
      const row = metricTable.insertRow();
      if (cls) row.className = cls;
      cell(row, label);
      cell(row, value);
    };
    current.motion.metrics.forEach(([l, v]) => add(l, v));
    current.tracks.forEach((track) => {
      const d = track.data;
      add(d.label, '', 'head');
      d.metrics.forEach(([l, v]) => add(l, v));
      if (d.errors !== null) {
        add('CoM error now', (1e3 * current.sample(d, d.errors, state.time)).toFixed(2) + ' mm');
        add('orientation error now', (180 / Math.PI * current.sample(d, d.errors + 1, state.time)).toFixed(2) + '°');
      }
    });
  }

  function setPlaying(on) {
    state.playing = on;
    playButton.textContent = on ? 'pause' : 'play';
  }

  playButton.addEventListener('click', () => {
    if (!state.playing && state.time >= state.duration) setTime(0);
    setPlaying(!state.playing);
  });
  scrub.addEventListener('input', () => {
    setPlaying(false);
    setTime(Number(scrub.value));
    followBase(false);
  });
  speedMenu.addEventListener('change', () => { state.speed = Number(speedMenu.value); });
  followBox.addEventListener('change', () => { state.follow = followBox.checked; followBase(false); dirty = true; });

  // ---- the loop ----------------------------------------------------------------------------

  let last = performance.now();

  function frame(now) {
    const elapsed = Math.min((now - last) / 1000, 0.1);
    last = now;
    if (current && state.playing) {
      let t = state.time + elapsed * state.speed;
      if (t > state.duration) t = 0;
      setTime(t);
      followBase(false);
    }
    if (dirty && current) {
      renderer.render(scene, camera);
      dirty = false;
      state.framesDrawn += 1;
      if (state.firstFrameMs === null) {
        // Reading a pixel waits until the frame is drawn, not only issued.
        const gl = renderer.getContext();
        gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
        state.firstFrameMs = performance.now();
        state.timings.firstFrame = state.firstFrameMs;
        enableShadows();
      } else if (state.timings.shadows === undefined) {
        state.timings.shadows = performance.now();
      }
      state.ready = true;
    }
    requestAnimationFrame(frame);
  }

  function enableShadows() {
    renderer.shadowMap.enabled = true;
    scene.traverse((o) => {
      if (o.material) o.material.needsUpdate = true;
    });
    dirty = true;
  }

  function report(error) {
    setStatus('error: ' + error.message);
    console.error(error);
  }

  // ---- for tests and scripts ---------------------------------------------------------------

  Object.assign(state, {
    selectMotion: (name) => selectMotion(name),
    setTime: (t) => { setTime(t); followBase(false); },
    setPlaying,
    setTrackVisible,
    setFollow: (on) => { state.follow = on; followBox.checked = on; },
    tracks: () => current.tracks.map((t) => ({ label: t.data.label, kind: t.data.kind, visible: t.visible })),
    /** World position of link `link` of track `label`, as drawn. */
    linkPosition: (label, link) => {
      const track = current.tracks.find((t) => t.data.label === label);
      const p = track.robot.links[link].getWorldPosition(new THREE.Vector3());
      return [p.x, p.y, p.z];
    },
    /** How many arrows are shown: contact forces per foot and at the CoM, pushes. */
    arrows: () => {
      const shown = (list) => list.filter((a) => a.visible).length;
      return current.tracks.reduce((n, t) => ({
        feet: n.feet + shown(t.feet),
        net: n.net + (t.net && t.net.visible ? 1 : 0),
        pushes: n.pushes + shown(t.pushes),
      }), { feet: 0, net: 0, pushes: 0 });
    },
    /** Page coordinates (CSS px) of a world point. */
    project: (p) => {
      const v = new THREE.Vector3().fromArray(p).project(camera);
      const rect = renderer.domElement.getBoundingClientRect();
      return { x: rect.left + (v.x + 1) / 2 * rect.width, y: rect.top + (1 - v.y) / 2 * rect.height };
    },
    /** Draws now (the test reads the canvas after it). */
    render: () => { renderer.render(scene, camera); state.framesDrawn += 1; },
    canvas: () => renderer.domElement,
  });

  async function main() {
    buildMenu();
    await loadMeshes();
    state.timings.meshes = performance.now();
    if (DATA.motions.length === 0) throw new Error('the data hold no motion');
    await selectMotion(DATA.motions[0].name);
    state.timings.motion = performance.now();
    requestAnimationFrame(frame);
  }

  main().catch(report);
})();
