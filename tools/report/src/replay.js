// The 3D replay of one run (three.js). Bundled by build.js (esbuild) into dist/replay.js, one
// classic script exposing window.DWA3DReplay.mount(container, page, replayBase64).
//
// page: the run page's data (data.js): trajectory (columns of trajectory.csv), paths, goals,
// world (world.json). replayBase64: replay.bin (sim/include/dwa3d/sim/report/replay.h) or null;
// without it only the world, the trajectory, the paths, the goals and the drone are shown.
// Rendering is on demand (no animation loop unless playing), so screenshots are reproducible.
import * as THREE from 'three';
import {OrbitControls} from 'three/addons/controls/OrbitControls.js';

const TYPES = {f32: Float32Array, u32: Uint32Array, i16: Int16Array, u16: Uint16Array, u8: Uint8Array};

// b64: replay.bin as base64, one string or an array of strings (each whole 4-character groups).
function fromBase64(chunk) {
  if (Uint8Array.fromBase64) return Uint8Array.fromBase64(chunk);  // native (Chromium 140+)
  const raw = atob(chunk);
  const out = new Uint8Array(raw.length);
  for (let i = 0; i < raw.length; ++i) out[i] = raw.charCodeAt(i);
  return out;
}

export function decodeReplay(b64) {
  const parts = (Array.isArray(b64) ? b64 : [b64]).map(fromBase64);
  const bytes = new Uint8Array(parts.reduce((n, p) => n + p.length, 0));  // offset 0: aligned views
  let at = 0;
  for (const p of parts) { bytes.set(p, at); at += p.length; }
  const magic = String.fromCharCode(...bytes.subarray(0, 8));
  if (magic !== 'DWA3DRP1') throw new Error('not a replay (magic ' + magic + ')');
  const n = new DataView(bytes.buffer).getUint32(8, true);
  const header = JSON.parse(new TextDecoder().decode(bytes.subarray(12, 12 + n)));
  const blob = 12 + n;  // 8-aligned
  const a = {};
  for (const [name, spec] of Object.entries(header.arrays)) {
    a[name] = new TYPES[spec.type](bytes.buffer, blob + spec.offset, spec.count);
  }
  return {header, a};
}

// Viridis-like ramp, v in [0, 1].
function ramp(v) {
  const stops = [[0.267, 0.005, 0.329], [0.229, 0.322, 0.546], [0.128, 0.567, 0.551],
    [0.369, 0.789, 0.383], [0.993, 0.906, 0.144]];
  const x = Math.min(1, Math.max(0, v)) * (stops.length - 1);
  const i = Math.min(stops.length - 2, Math.floor(x));
  const f = x - i;
  return stops[i].map((c, k) => c + f * (stops[i + 1][k] - c));
}

function geomObject(g, meshes) {
  const s = g.size;
  let geo;
  let rotX = false;  // three's cylinders and capsules run along y; MuJoCo's along z
  switch (g.type) {
    case 'box': geo = new THREE.BoxGeometry(2 * s[0], 2 * s[1], 2 * s[2]); break;
    case 'sphere': geo = new THREE.SphereGeometry(s[0], 16, 12); break;
    case 'ellipsoid': geo = new THREE.SphereGeometry(1, 16, 12); geo.scale(s[0], s[1], s[2]); break;
    case 'cylinder': geo = new THREE.CylinderGeometry(s[0], s[0], 2 * s[1], 24); rotX = true; break;
    case 'capsule': geo = new THREE.CapsuleGeometry(s[0], 2 * s[1], 4, 16); rotX = true; break;
    case 'plane': {
      const w = s[0] > 0 ? 2 * s[0] : 40, h = s[1] > 0 ? 2 * s[1] : 40;
      geo = new THREE.PlaneGeometry(w, h);
      break;
    }
    case 'mesh': {
      const m = meshes[g.mesh];
      if (!m) return null;
      geo = new THREE.BufferGeometry();
      geo.setAttribute('position', new THREE.Float32BufferAttribute(m.vertices, 3));
      geo.setIndex(m.faces);
      geo.computeVertexNormals();
      break;
    }
    default: return null;
  }
  if (rotX) geo.rotateX(Math.PI / 2);
  const arena = g.body === 'arena' || g.body === 'world' && g.type === 'plane';
  const [r, gr, b, alpha] = g.rgba;
  const mat = new THREE.MeshLambertMaterial({
    color: new THREE.Color(r, gr, b),
    transparent: arena || alpha < 1,
    opacity: g.type === 'plane' ? 0.9 : arena ? 0.12 : alpha,
    depthWrite: !(arena && g.type !== 'plane'),
    side: THREE.DoubleSide,
  });
  const mesh = new THREE.Mesh(geo, mat);
  mesh.position.set(g.pos[0], g.pos[1], g.pos[2]);
  mesh.quaternion.set(g.quat[1], g.quat[2], g.quat[3], g.quat[0]);
  return mesh;
}

function quatZYX(roll, pitch, yaw) {
  return new THREE.Quaternion().setFromEuler(new THREE.Euler(roll, pitch, yaw, 'ZYX'));
}

function el(tag, attrs, text) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
  if (text != null) e.textContent = text;
  return e;
}

export function mount(root, page, b64) {
  const T = page.trajectory;
  const N = T.t.length;
  if (N === 0) throw new Error('empty trajectory');
  const timings = {start: performance.now()};
  const R = b64 ? decodeReplay(b64) : null;
  timings.decoded = performance.now();

  // Layout.
  const wrap = el('div', {id: 'replay'});
  const left = el('div');
  const viewport = el('div', {id: 'viewport'});
  const controls = el('div', {id: 'controls'});
  const play = el('button', {id: 'play'}, 'play');
  const speed = el('select', {id: 'speed'});
  for (const s of [0.25, 0.5, 1, 2, 4, 8]) {
    const o = el('option', {value: String(s)}, s + 'x');
    if (s === 1) o.selected = true;
    speed.append(o);
  }
  const slider = el('input', {id: 'slider', type: 'range', min: '0', max: String(N - 1), step: '1', value: '0'});
  const timeLabel = el('span', {id: 'time'});
  let zTop = -Infinity;
  for (let i = 0; i < N; ++i) zTop = Math.max(zTop, T.z[i]);
  const cut = el('input', {id: 'voxel-cut', type: 'number', step: '0.1', value: (Math.round(10 * zTop) / 10 + 0.6).toFixed(1), title: 'voxels above this height (m) are hidden'});
  const cutLabel = el('label', {}, 'voxels up to z ');
  cutLabel.append(cut);
  controls.append(play, speed, slider, timeLabel);
  if (b64) controls.append(cutLabel);
  const timeline = el('canvas', {id: 'timeline', width: '1000', height: '46', title: 'click a cycle to see its candidates'});
  const legend = el('div', {class: 'legend'});
  legend.innerHTML = '<span>trajectory: speed (dark slow, yellow fast)</span><span style="color:#e67e22">global paths</span>' +
      '<span style="color:#2ecc71">goals</span><span style="color:#ff4fa3">estimated pose</span>' +
      (R ? '<span style="color:#e74c3c">beam rays that hit</span><span style="color:#5dade2">beam</span><span>voxels by height</span><span style="color:#f1c40f">LiDAR</span>' : '');
  left.append(viewport, controls, timeline, legend);
  const side = el('div', {id: 'side'});
  const readout = el('div', {id: 'drone-readout'});
  const cand = el('div', {id: 'candidates'});
  side.append(readout, cand);
  wrap.append(left, side);
  root.append(wrap);

  // Scene.
  const width = viewport.clientWidth || 900, height = viewport.clientHeight || 560;
  const renderer = new THREE.WebGLRenderer({antialias: false, preserveDrawingBuffer: true});
  renderer.setPixelRatio(1);
  renderer.setSize(width, height);
  renderer.setClearColor(0x20242a);
  viewport.append(renderer.domElement);
  const scene = new THREE.Scene();
  scene.add(new THREE.AmbientLight(0xffffff, 0.55));
  const sun = new THREE.DirectionalLight(0xffffff, 0.9);
  sun.position.set(3, -4, 8);
  scene.add(sun);
  const camera = new THREE.PerspectiveCamera(50, width / height, 0.05, 500);
  camera.up.set(0, 0, 1);

  const drone = new THREE.Group();
  const bounds = new THREE.Box3();
  for (let i = 0; i < N; ++i) bounds.expandByPoint(new THREE.Vector3(T.x[i], T.y[i], T.z[i]));
  const movers = {};
  if (page.world) {
    for (const g of page.world.geoms) {
      const o = geomObject(g, page.world.meshes);
      if (!o) continue;
      if (g.frame === 'vehicle') drone.add(o);
      else if (g.frame.startsWith('mover:')) {
        const name = g.frame.slice(6);
        if (!movers[name]) { movers[name] = new THREE.Group(); scene.add(movers[name]); }
        movers[name].add(o);
      } else scene.add(o);
    }
  }
  if (drone.children.length === 0) {  // no world: a marker
    drone.add(new THREE.Mesh(new THREE.CylinderGeometry(0.4, 0.4, 0.15, 24).rotateX(Math.PI / 2),
        new THREE.MeshLambertMaterial({color: 0x3366cc})));
  }
  const heading = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 0.7, 0xffffff);
  drone.add(heading);
  scene.add(drone);
  // The estimate: a translucent ring with its own heading.
  const estimate = new THREE.Group();
  estimate.add(new THREE.Mesh(new THREE.TorusGeometry(0.42, 0.02, 8, 32),
      new THREE.MeshBasicMaterial({color: 0xff4fa3})));
  estimate.add(new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 0.6, 0xff4fa3));
  scene.add(estimate);

  // Trajectory coloured by horizontal speed.
  {
    const pos = new Float32Array(3 * N), col = new Float32Array(3 * N);
    let vmax = 1e-6;
    const speedAt = (i) => Math.hypot(T.vx[i], T.vy[i]);
    for (let i = 0; i < N; ++i) vmax = Math.max(vmax, speedAt(i));
    for (let i = 0; i < N; ++i) {
      pos.set([T.x[i], T.y[i], T.z[i]], 3 * i);
      col.set(ramp(speedAt(i) / vmax), 3 * i);
    }
    const geo = new THREE.BufferGeometry();
    geo.setAttribute('position', new THREE.BufferAttribute(pos, 3));
    geo.setAttribute('color', new THREE.BufferAttribute(col, 3));
    // Drawn over the voxels: the flight is what one looks for first.
    const line = new THREE.Line(geo, new THREE.LineBasicMaterial({vertexColors: true, depthTest: false, transparent: true}));
    line.renderOrder = 2;
    scene.add(line);
  }
  for (const p of page.paths || []) {
    const pts = (p.waypoints || p.waypoints_W || []).map((w) => new THREE.Vector3(w[0], w[1], w[2]));
    if (pts.length < 2) continue;
    const line = new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts),
        new THREE.LineDashedMaterial({color: 0xe67e22, dashSize: 0.15, gapSize: 0.1, depthTest: false, transparent: true}));
    line.computeLineDistances();
    line.renderOrder = 2;
    scene.add(line);
  }
  for (const g of page.goals || []) {
    const m = new THREE.Mesh(new THREE.SphereGeometry(0.12, 16, 12), new THREE.MeshBasicMaterial({color: 0x2ecc71}));
    m.position.set(g[0], g[1], g[2]);
    scene.add(m);
    bounds.expandByPoint(m.position);
  }

  // Replay layers.
  let voxels = null, lidar = null, beam = null;
  const mapState = {sample: -1, set: new Set()};
  if (R) {
    const a = R.a;
    let maxVox = Math.max(1, R.header.map_max_voxels || 0);  // the largest set of the run
    if (!R.header.map_max_voxels) {  // an older file: find it
      const s = new Set();
      for (let k = 0; k < a.map_cycle.length; ++k) {
        applySample(s, k);
        maxVox = Math.max(maxVox, s.size);
      }
    }
    const res = R.header.resolution_m;
    // Translucent, and cut above the flight (an arena's ceiling would hide it all).
    voxels = new THREE.InstancedMesh(new THREE.BoxGeometry(res, res, res),
        new THREE.MeshLambertMaterial({color: 0xffffff, transparent: true, opacity: 0.45, depthWrite: false}), maxVox);
    voxels.count = 0;
    voxels.frustumCulled = false;
    scene.add(voxels);
    const lidarGeo = new THREE.BufferGeometry();
    lidarGeo.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * Math.max(1, R.header.lidar_max_points)), 3));
    lidar = new THREE.Points(lidarGeo, new THREE.PointsMaterial({color: 0xf1c40f, size: 2, sizeAttenuation: false}));
    lidar.frustumCulled = false;
    scene.add(lidar);
    let maxRays = 1;
    for (let c = 0; c < N && c + 1 < a.beam_begin.length; ++c) maxRays = Math.max(maxRays, a.beam_begin[c + 1] - a.beam_begin[c]);
    const beamGeo = new THREE.BufferGeometry();
    beamGeo.setAttribute('position', new THREE.BufferAttribute(new Float32Array(6 * maxRays), 3));
    beamGeo.setAttribute('color', new THREE.BufferAttribute(new Float32Array(6 * maxRays), 3));
    beam = new THREE.LineSegments(beamGeo, new THREE.LineBasicMaterial({vertexColors: true, transparent: true, opacity: 0.6}));
    beam.frustumCulled = false;
    scene.add(beam);
  }

  function applySample(set, k) {
    const a = R.a;
    if (a.map_is_key[k]) set.clear();
    for (let i = a.map_del_begin[k]; i < a.map_del_begin[k + 1]; ++i) {
      set.delete(a.map_del[3 * i] * 4294967296 + a.map_del[3 * i + 1] * 65536 + a.map_del[3 * i + 2]);
    }
    for (let i = a.map_add_begin[k]; i < a.map_add_begin[k + 1]; ++i) {
      set.add(a.map_add[3 * i] * 4294967296 + a.map_add[3 * i + 1] * 65536 + a.map_add[3 * i + 2]);
    }
  }
  // The last index i with arr[i] <= v (arr sorted), or -1.
  function lastAtMost(arr, v) {
    let lo = 0, hi = arr.length - 1, best = -1;
    while (lo <= hi) {
      const mid = (lo + hi) >> 1;
      if (arr[mid] <= v) { best = mid; lo = mid + 1; } else hi = mid - 1;
    }
    return best;
  }

  const cycleOfRow = (i) => i;  // the recorder keeps one cycle per trajectory row
  const matrix = new THREE.Matrix4(), color = new THREE.Color();

  function showMap(c) {
    const a = R.a;
    const k = lastAtMost(a.map_cycle, c);
    if (k === mapState.sample) return;
    if (mapState.sample === -2) { mapState.set.clear(); mapState.sample = -1; }
    if (k < 0) { mapState.set.clear(); mapState.sample = -1; }
    else {
      let key = k;
      while (key > 0 && !a.map_is_key[key]) --key;
      if (!(mapState.sample >= key && mapState.sample < k)) { mapState.set.clear(); mapState.sample = key - 1; }
      for (let s = mapState.sample + 1; s <= k; ++s) applySample(mapState.set, s);
      mapState.sample = k;
    }
    const res = R.header.resolution_m, o = R.header.key_origin;
    const zCut = Number(cut.value);
    let n = 0;
    for (const packed of mapState.set) {
      const kx = Math.floor(packed / 4294967296), ky = Math.floor(packed / 65536) % 65536, kz = packed % 65536;
      const z = (kz - o + 0.5) * res;
      if (z > zCut) continue;
      matrix.makeTranslation((kx - o + 0.5) * res, (ky - o + 0.5) * res, z);
      voxels.setMatrixAt(n, matrix);
      color.setHSL(((z * 0.25) % 1 + 1) % 1 * 0.8, 0.65, 0.55);
      voxels.setColorAt(n, color);
      ++n;
    }
    voxels.count = n;
    voxels.instanceMatrix.needsUpdate = true;
    if (voxels.instanceColor) voxels.instanceColor.needsUpdate = true;
  }

  function showLidar(c) {
    const a = R.a;
    const k = lastAtMost(a.lidar_cycle, c);
    const pos = lidar.geometry.attributes.position;
    if (k < 0) { lidar.geometry.setDrawRange(0, 0); return; }
    const o = [a.lidar_origin[3 * k], a.lidar_origin[3 * k + 1], a.lidar_origin[3 * k + 2]];
    const b = a.lidar_begin[k], e = a.lidar_begin[k + 1];
    for (let i = b; i < e; ++i) {
      pos.setXYZ(i - b, o[0] + a.lidar_pts[3 * i] / 100, o[1] + a.lidar_pts[3 * i + 1] / 100, o[2] + a.lidar_pts[3 * i + 2] / 100);
    }
    pos.needsUpdate = true;
    lidar.geometry.setDrawRange(0, e - b);
  }

  function showBeam(c) {
    const a = R.a;
    const pos = beam.geometry.attributes.position, col = beam.geometry.attributes.color;
    if (c + 1 >= a.beam_begin.length) { beam.geometry.setDrawRange(0, 0); return; }
    const b = a.beam_begin[c], e = a.beam_begin[c + 1];
    const o = [a.beam_origin[3 * c], a.beam_origin[3 * c + 1], a.beam_origin[3 * c + 2]];
    for (let i = b; i < e; ++i) {
      const j = 2 * (i - b);
      pos.setXYZ(j, o[0], o[1], o[2]);
      pos.setXYZ(j + 1, o[0] + a.beam_end[3 * i] / 100, o[1] + a.beam_end[3 * i + 1] / 100, o[2] + a.beam_end[3 * i + 2] / 100);
      const hit = (a.beam_hit[i >> 3] >> (i & 7)) & 1;  // one bit per ray
      col.setXYZ(j, hit ? 0.9 : 0.36, hit ? 0.3 : 0.68, hit ? 0.24 : 0.89);
      col.setXYZ(j + 1, hit ? 0.9 : 0.36, hit ? 0.3 : 0.68, hit ? 0.24 : 0.89);
    }
    pos.needsUpdate = true;
    col.needsUpdate = true;
    beam.geometry.setDrawRange(0, 2 * (e - b));
  }

  function candidatesOf(c) {
    if (!R || c + 1 >= R.a.eval_begin.length) return [];
    const a = R.a, out = [];
    for (let i = a.eval_begin[c]; i < a.eval_begin[c + 1]; ++i) {
      out.push({  // mm/s, mrad/s; terms * 65535 (replay.h)
        vx: a.cand_v[3 * i] / 1000, vz: a.cand_v[3 * i + 1] / 1000, wz: a.cand_v[3 * i + 2] / 1000,
        terms: Array.from(a.cand_terms.subarray(5 * i, 5 * i + 5), (v) => v / 65535),
        admissible: (a.cand_flags[i] & 1) !== 0, chosen: (a.cand_flags[i] & 2) !== 0,
      });
    }
    return out;
  }

  // Parallel coordinates over Head_psi, Head_z, Dist, Vel, G: one line per candidate; grey dashed
  // inadmissible, blue admissible, red the chosen one.
  function showCandidates(c) {
    cand.replaceChildren();
    const list = candidatesOf(c);
    const title = el('h3', {id: 'candidates-title'}, `cycle ${c} (t = ${T.t[c].toFixed(1)} s): ` +
        (list.length ? `${list.length} candidates, ${list.filter((x) => x.admissible).length} admissible` : 'no candidates recorded'));
    cand.append(title);
    if (!list.length) return;
    const W = 400, H = 240, pad = 30;
    const cv = el('canvas', {id: 'candidates-plot', width: String(W), height: String(H)});
    cand.append(cv);
    const g = cv.getContext('2d');
    g.fillStyle = '#fff';
    g.fillRect(0, 0, W, H);
    const names = ['Head_psi', 'Head_z', 'Dist', 'Vel', 'G'];
    const xAt = (k) => pad + k * (W - 2 * pad) / (names.length - 1);
    const yAt = (v) => H - pad - Math.min(1, Math.max(0, v)) * (H - 2 * pad);
    g.strokeStyle = '#888';
    g.fillStyle = '#222';
    g.font = '11px sans-serif';
    names.forEach((n, k) => {
      g.beginPath(); g.moveTo(xAt(k), yAt(0)); g.lineTo(xAt(k), yAt(1)); g.stroke();
      g.fillText(n, xAt(k) - 18, H - 8);
    });
    g.fillText('1', 6, yAt(1) + 4);
    g.fillText('0', 6, yAt(0) + 4);
    const draw = (x, style, w, dash) => {
      g.strokeStyle = style; g.lineWidth = w; g.setLineDash(dash);
      g.beginPath();
      x.terms.forEach((v, k) => (k ? g.lineTo(xAt(k), yAt(v)) : g.moveTo(xAt(k), yAt(v))));
      g.stroke();
    };
    for (const x of list) if (!x.admissible) draw(x, 'rgba(120,120,120,0.5)', 1, [3, 3]);
    for (const x of list) if (x.admissible && !x.chosen) draw(x, 'rgba(40,90,200,0.55)', 1, []);
    for (const x of list) if (x.chosen) draw(x, '#e3262b', 3, []);
    g.setLineDash([]);
    const chosen = list.find((x) => x.chosen);
    const info = el('table', {id: 'chosen'});
    const row = (k, v) => { const tr = el('tr'); tr.append(el('td', {}, k), el('td', {}, v)); info.append(tr); };
    if (chosen) {
      row('chosen (v_x, v_z, w_z)', `${chosen.vx.toFixed(2)} m/s, ${chosen.vz.toFixed(2)} m/s, ${chosen.wz.toFixed(2)} rad/s`);
      row('Head_psi, Head_z, Dist, Vel', chosen.terms.slice(0, 4).map((v) => v.toFixed(3)).join(', '));
      row('G', chosen.terms[4].toFixed(4));
    } else {
      row('chosen', 'none (emergency brake)');
    }
    const best = list.filter((x) => x.admissible).sort((p, q) => q.terms[4] - p.terms[4]).slice(0, 5);
    row('best G', best.map((x) => x.terms[4].toFixed(3)).join(', '));
    cand.append(info);
  }

  // Timeline: the navigator state per cycle (and the selected cycle); a click selects a cycle.
  const stateColor = {tracking: '#7fb3d5', planning: '#f0b27a', emergency_brake: '#e74c3c', goal_reached: '#58d68d',
    no_path: '#af7ac5', waiting_for_map: '#ccc'};
  function drawTimeline(c) {
    const g = timeline.getContext('2d');
    const W = timeline.width, H = timeline.height;
    g.fillStyle = '#fff';
    g.fillRect(0, 0, W, H);
    for (let i = 0; i < N; ++i) {
      g.fillStyle = stateColor[T.state_names[T.state[i]]] || '#999';
      const x0 = Math.floor(i * W / N), x1 = Math.ceil((i + 1) * W / N);
      g.fillRect(x0, 10, Math.max(1, x1 - x0), H - 20);
    }
    g.fillStyle = '#000';
    g.fillRect(Math.floor(c * W / N), 0, 2, H);
  }
  timeline.addEventListener('click', (ev) => {
    const r = timeline.getBoundingClientRect();
    const c = Math.min(N - 1, Math.max(0, Math.floor((ev.clientX - r.left) / r.width * N)));
    setCycle(c);
    showCandidates(c);
  });

  let current = 0;
  function setCycle(c) {
    current = c;
    slider.value = String(c);
    const yaw = T.yaw[c];
    drone.position.set(T.x[c], T.y[c], T.z[c]);
    drone.quaternion.copy(quatZYX(T.roll[c], T.pitch[c], yaw));
    estimate.position.set(T.est_x[c], T.est_y[c], T.est_z[c]);
    estimate.quaternion.copy(quatZYX(0, 0, T.est_yaw[c]));
    if (R) {
      const rc = cycleOfRow(c);
      showMap(rc);
      showLidar(rc);
      showBeam(rc);
      const mv = R.header.movers || [];
      mv.forEach((name, k) => {
        if (!movers[name]) return;
        const i = 3 * (rc * mv.length + k);
        if (i + 2 < R.a.mover_pos.length) movers[name].position.set(R.a.mover_pos[i], R.a.mover_pos[i + 1], R.a.mover_pos[i + 2]);
      });
    }
    timeLabel.textContent = `t = ${T.t[c].toFixed(1)} s`;
    readout.replaceChildren();
    const tab = el('table');
    const row = (k, v) => { const tr = el('tr'); tr.append(el('td', {}, k), el('td', {}, v)); tab.append(tr); };
    row('cycle', String(c));
    row('t', T.t[c].toFixed(2) + ' s');
    row('true x, y, z', `${T.x[c].toFixed(3)}, ${T.y[c].toFixed(3)}, ${T.z[c].toFixed(3)}`);
    row('estimated x, y, z', `${T.est_x[c].toFixed(3)}, ${T.est_y[c].toFixed(3)}, ${T.est_z[c].toFixed(3)}`);
    row('yaw (true, est.)', `${yaw.toFixed(3)}, ${T.est_yaw[c].toFixed(3)} rad`);
    row('command v_x, v_z, w_z', `${T.cmd_vx[c].toFixed(2)}, ${T.cmd_vz[c].toFixed(2)}, ${T.cmd_wz[c].toFixed(2)}`);
    row('clearance', T.clearance[c].toFixed(3) + ' m');
    row('state', T.state_names[T.state[c]]);
    if (R) row('map voxels', String(voxels.count));
    readout.append(tab);
    readout.dataset.x = String(T.x[c]);
    readout.dataset.y = String(T.y[c]);
    readout.dataset.z = String(T.z[c]);
    drawTimeline(c);
    renderer.render(scene, camera);
  }
  slider.addEventListener('input', () => setCycle(Number(slider.value)));
  cut.addEventListener('change', () => { mapState.sample = -2; setCycle(current); });

  // Camera: over the flown volume, from behind-left and above.
  const centre = bounds.getCenter(new THREE.Vector3());
  const size = bounds.getSize(new THREE.Vector3());
  // Far enough to see the flown volume whole, from outside a small arena.
  const r = Math.max(4, 1.2 * size.length());
  camera.position.set(centre.x - 0.3 * r, centre.y - 0.5 * r, centre.z + 0.8 * r);
  camera.lookAt(centre);
  const orbit = new OrbitControls(camera, renderer.domElement);
  orbit.target.copy(centre);
  orbit.update();
  orbit.addEventListener('change', () => renderer.render(scene, camera));

  // Play / pause: simulated time advances at the chosen speed.
  let playing = false, last = 0, simT = 0;
  function tick(now) {
    if (!playing) return;
    const dt = (now - last) / 1000;
    last = now;
    simT += dt * Number(speed.value);
    let c = current;
    while (c + 1 < N && T.t[c + 1] <= simT) ++c;
    if (c !== current) setCycle(c);
    if (c >= N - 1) { playing = false; play.textContent = 'play'; return; }
    requestAnimationFrame(tick);
  }
  play.addEventListener('click', () => {
    playing = !playing;
    play.textContent = playing ? 'pause' : 'play';
    if (playing) {
      if (current >= N - 1) setCycle(0);
      simT = T.t[current];
      last = performance.now();
      requestAnimationFrame(tick);
    }
  });

  timings.built = performance.now();
  setCycle(0);
  timings.drawn = performance.now();
  let first = 0;  // the first cycle DWA-3D ran (after the initial hover)
  while (R && first + 1 < N && candidatesOf(first).length === 0) ++first;
  showCandidates(R ? first : 0);
  window.DWA3DReplayState = {cycles: N, setCycle, get cycle() { return current; }, replay: !!R,
    readyMs: performance.now(), timings};  // since the navigation started: what measure_load.js reports
  return window.DWA3DReplayState;
}
