// A run folder as MCAP (@mcap/core), JSON messages with Foxglove schemas, for Foxglove and Rerun:
//   node tools/report/mcap_export.js RUN_DIR OUT.mcap
// Topics (frame "world", z up; stamps: simulated time):
//   /tf                 foxglove.FrameTransform   world -> base_link, the true pose, every cycle
//   /drone/pose         foxglove.PoseInFrame      the true pose
//   /drone/estimate     foxglove.PoseInFrame      the navigator's pose estimate
//   /global_path        foxglove.PosesInFrame     each global path, when it was made
//   /lidar              foxglove.PointCloud       the recorded LiDAR frames (replay.bin), in world
//   /dwa3d/candidates   dwa3d.Candidates          every candidate of each cycle (replay.bin)
// The last two need a run flown with --record replay. Exit 2 for bad input (one line).
'use strict';
const fs = require('fs');
const path = require('path');
const {McapWriter} = require('@mcap/core');

function fail(msg) {
  console.error('mcap_export.js: ' + msg);
  process.exit(2);
}

function readTrajectory(file) {
  if (!fs.existsSync(file)) fail(file + ': missing');
  const text = fs.readFileSync(file, 'utf8');
  if (!text.endsWith('\n')) fail(file + ': truncated (the last line has no end)');
  const lines = text.trim().split('\n');
  const cols = lines[0].split(',');
  return lines.slice(1).map((l) => {
    const f = l.split(',');
    if (f.length !== cols.length) fail(file + ': truncated row');
    return Object.fromEntries(cols.map((c, i) => [c, c === 'state' ? f[i] : Number(f[i])]));
  });
}

const TYPES = {f32: Float32Array, u32: Uint32Array, i16: Int16Array, u16: Uint16Array, u8: Uint8Array};
function readReplay(file) {
  const buf = fs.readFileSync(file);
  if (buf.toString('latin1', 0, 8) !== 'DWA3DRP1') fail(file + ': not a replay file');
  const n = buf.readUInt32LE(8);
  const header = JSON.parse(buf.toString('utf8', 12, 12 + n));
  const bytes = new Uint8Array(buf.length);
  bytes.set(buf);
  const a = {};
  for (const [name, s] of Object.entries(header.arrays)) {
    const size = TYPES[s.type].BYTES_PER_ELEMENT;
    if (12 + n + s.offset + s.count * size > buf.length) fail(file + ': truncated (array ' + name + ')');
    a[name] = new TYPES[s.type](bytes.buffer, 12 + n + s.offset, s.count);
  }
  return {header, a};
}

const stamp = (t) => ({sec: Math.floor(t), nsec: Math.round((t - Math.floor(t)) * 1e9) % 1000000000});
function quat(roll, pitch, yaw) {  // ZYX
  const cr = Math.cos(roll / 2), sr = Math.sin(roll / 2), cp = Math.cos(pitch / 2), sp = Math.sin(pitch / 2);
  const cy = Math.cos(yaw / 2), sy = Math.sin(yaw / 2);
  return {x: sr * cp * cy - cr * sp * sy, y: cr * sp * cy + sr * cp * sy, z: cr * cp * sy - sr * sp * cy, w: cr * cp * cy + sr * sp * sy};
}

// Minimal JSON schemas under the Foxglove names (Foxglove matches on the name).
const vec3 = {type: 'object', properties: {x: {type: 'number'}, y: {type: 'number'}, z: {type: 'number'}}};
const q4 = {type: 'object', properties: {x: {type: 'number'}, y: {type: 'number'}, z: {type: 'number'}, w: {type: 'number'}}};
const time = {type: 'object', properties: {sec: {type: 'integer'}, nsec: {type: 'integer'}}};
const pose = {type: 'object', properties: {position: vec3, orientation: q4}};
const SCHEMAS = {
  'foxglove.FrameTransform': {type: 'object', properties: {timestamp: time, parent_frame_id: {type: 'string'}, child_frame_id: {type: 'string'}, translation: vec3, rotation: q4}},
  'foxglove.PoseInFrame': {type: 'object', properties: {timestamp: time, frame_id: {type: 'string'}, pose}},
  'foxglove.PosesInFrame': {type: 'object', properties: {timestamp: time, frame_id: {type: 'string'}, poses: {type: 'array', items: pose}}},
  'foxglove.PointCloud': {type: 'object', properties: {timestamp: time, frame_id: {type: 'string'}, pose, point_stride: {type: 'integer'},
    fields: {type: 'array', items: {type: 'object', properties: {name: {type: 'string'}, offset: {type: 'integer'}, type: {type: 'integer'}}}},
    data: {type: 'string', contentEncoding: 'base64'}}},
  'dwa3d.Candidates': {type: 'object', properties: {timestamp: time, cycle: {type: 'integer'}, candidates: {type: 'array', items: {type: 'object',
    properties: {vx: {type: 'number'}, vz: {type: 'number'}, wz: {type: 'number'}, admissible: {type: 'boolean'}, chosen: {type: 'boolean'},
      head_psi: {type: 'number'}, head_z: {type: 'number'}, dist: {type: 'number'}, vel: {type: 'number'}, g: {type: 'number'}}}}}},
};

async function main() {
  const [runDir, out] = process.argv.slice(2);
  if (!runDir || !out) fail('usage: mcap_export.js RUN_DIR OUT.mcap');
  if (!fs.existsSync(path.join(runDir, 'summary.json'))) fail(path.join(runDir, 'summary.json') + ': missing (not a finished run)');
  const rows = readTrajectory(path.join(runDir, 'trajectory.csv'));
  const pathsFile = path.join(runDir, 'paths.json');
  const paths = fs.existsSync(pathsFile) ? JSON.parse(fs.readFileSync(pathsFile, 'utf8')) : [];
  const replayFile = path.join(runDir, 'replay.bin');
  const R = fs.existsSync(replayFile) ? readReplay(replayFile) : null;

  const tmp = out + '.tmp' + process.pid;
  const fd = fs.openSync(tmp, 'w');
  let pos = 0n;
  const writable = {
    write: async (buf) => { fs.writeSync(fd, buf); pos += BigInt(buf.byteLength); },
    position: () => pos,
  };
  const w = new McapWriter({writable});
  await w.start({profile: '', library: 'dwa3d-sitl mcap_export.js'});
  const channels = {};
  for (const [topic, schema] of [['/tf', 'foxglove.FrameTransform'], ['/drone/pose', 'foxglove.PoseInFrame'],
    ['/drone/estimate', 'foxglove.PoseInFrame'], ['/global_path', 'foxglove.PosesInFrame'],
    ['/lidar', 'foxglove.PointCloud'], ['/dwa3d/candidates', 'dwa3d.Candidates']]) {
    const schemaId = await w.registerSchema({name: schema, encoding: 'jsonschema', data: Buffer.from(JSON.stringify(SCHEMAS[schema]))});
    channels[topic] = await w.registerChannel({topic, schemaId, messageEncoding: 'json', metadata: new Map()});
  }
  const seq = {};
  const add = async (topic, t, msg) => {
    seq[topic] = (seq[topic] || 0) + 1;
    const ns = BigInt(Math.round(t * 1e9));
    await w.addMessage({channelId: channels[topic], sequence: seq[topic], logTime: ns, publishTime: ns, data: Buffer.from(JSON.stringify(msg))});
  };
  // Messages in time order: per cycle its pose, estimate, path, cloud and candidates.
  let nextPath = 0;
  for (let c = 0; c < rows.length; ++c) {
    const r = rows[c];
    const ts = stamp(r.t);
    const q = quat(r.roll, r.pitch, r.yaw);
    await add('/tf', r.t, {timestamp: ts, parent_frame_id: 'world', child_frame_id: 'base_link', translation: {x: r.x, y: r.y, z: r.z}, rotation: q});
    await add('/drone/pose', r.t, {timestamp: ts, frame_id: 'world', pose: {position: {x: r.x, y: r.y, z: r.z}, orientation: q}});
    await add('/drone/estimate', r.t, {timestamp: ts, frame_id: 'world', pose: {position: {x: r.est_x, y: r.est_y, z: r.est_z}, orientation: quat(0, 0, r.est_yaw)}});
    while (nextPath < paths.length && paths[nextPath].t <= r.t + 1e-9) {
      const p = paths[nextPath++];
      const wps = p.waypoints || p.waypoints_W || [];
      await add('/global_path', r.t, {timestamp: ts, frame_id: 'world',
        poses: wps.map((v) => ({position: {x: v[0], y: v[1], z: v[2]}, orientation: {x: 0, y: 0, z: 0, w: 1}}))});
    }
    if (!R) continue;
    const a = R.a;
    const k = a.lidar_cycle.indexOf(c);
    if (k >= 0) {
      const b = a.lidar_begin[k], e = a.lidar_begin[k + 1];
      const pts = new Float32Array(3 * (e - b));
      for (let i = b; i < e; ++i) {
        for (let d = 0; d < 3; ++d) pts[3 * (i - b) + d] = a.lidar_origin[3 * k + d] + a.lidar_pts[3 * i + d] / 100;
      }
      await add('/lidar', r.t, {timestamp: ts, frame_id: 'world', pose: {position: {x: 0, y: 0, z: 0}, orientation: {x: 0, y: 0, z: 0, w: 1}},
        point_stride: 12, fields: [{name: 'x', offset: 0, type: 7}, {name: 'y', offset: 4, type: 7}, {name: 'z', offset: 8, type: 7}],
        data: Buffer.from(pts.buffer).toString('base64')});
    }
    if (c + 1 < a.eval_begin.length && a.eval_begin[c + 1] > a.eval_begin[c]) {
      const list = [];
      for (let i = a.eval_begin[c]; i < a.eval_begin[c + 1]; ++i) {
        const tm = (j) => a.cand_terms[5 * i + j] / 65535;
        list.push({vx: a.cand_v[3 * i] / 1000, vz: a.cand_v[3 * i + 1] / 1000, wz: a.cand_v[3 * i + 2] / 1000,
          admissible: (a.cand_flags[i] & 1) !== 0, chosen: (a.cand_flags[i] & 2) !== 0,
          head_psi: tm(0), head_z: tm(1), dist: tm(2), vel: tm(3), g: tm(4)});
      }
      await add('/dwa3d/candidates', r.t, {timestamp: ts, cycle: c, candidates: list});
    }
  }
  await w.end();
  fs.closeSync(fd);
  fs.renameSync(tmp, out);
  console.log(`${out}: ${Object.entries(seq).map(([k, v]) => `${k} ${v}`).join(', ')}`);
}

main().catch((e) => { console.error('mcap_export.js: internal error: ' + (e.stack || e)); process.exit(3); });
