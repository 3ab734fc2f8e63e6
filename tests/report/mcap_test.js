// tools/report/mcap_export.js's file read back with @mcap/core's indexed reader: every topic has
// its Foxglove (or dwa3d) schema and JSON encoding, one pose per trajectory row, the recorded LiDAR
// frames and candidates, the chosen candidate once per cycle, and messages in time order.
//   node mcap_test.js RUN_DIR OUT.mcap
'use strict';
const fs = require('fs');
const path = require('path');
const {execFileSync} = require('child_process');
const reportDir = path.resolve(__dirname, '..', '..', 'tools', 'report');
const {McapIndexedReader} = require(require.resolve('@mcap/core', {paths: [reportDir]}));

let failures = 0;
const check = (ok, what) => { console.log((ok ? 'ok   ' : 'FAIL ') + what); if (!ok) failures += 1; };

(async () => {
  const [run, out] = process.argv.slice(2);
  execFileSync('node', [path.join(reportDir, 'mcap_export.js'), run, out], {stdio: 'inherit'});
  const fd = fs.openSync(out, 'r');
  const size = fs.fstatSync(fd).size;
  const readable = {
    size: async () => BigInt(size),
    read: async (offset, length) => {
      const b = Buffer.alloc(Number(length));
      fs.readSync(fd, b, 0, Number(length), Number(offset));
      return b;
    },
  };
  const reader = await McapIndexedReader.Initialize({readable});
  const topics = new Map();
  for (const ch of reader.channelsById.values()) {
    topics.set(ch.id, {topic: ch.topic, schema: reader.schemasById.get(ch.schemaId).name, enc: ch.messageEncoding, n: 0, first: null});
  }
  let last = -1n, ordered = true, chosenOnce = true;
  for await (const m of reader.readMessages()) {
    const c = topics.get(m.channelId);
    c.n += 1;
    const msg = JSON.parse(Buffer.from(m.data).toString('utf8'));
    if (!c.first) c.first = msg;
    if (m.logTime < last) ordered = false;
    last = m.logTime;
    if (c.topic === '/dwa3d/candidates') chosenOnce = chosenOnce && msg.candidates.filter((x) => x.chosen).length <= 1;
  }
  const by = Object.fromEntries([...topics.values()].map((c) => [c.topic, c]));
  const rows = fs.readFileSync(path.join(run, 'trajectory.csv'), 'utf8').trim().split('\n').length - 1;
  const summary = JSON.parse(fs.readFileSync(path.join(run, 'summary.json'), 'utf8'));
  check(by['/tf'].schema === 'foxglove.FrameTransform' && by['/lidar'].schema === 'foxglove.PointCloud' &&
      by['/drone/pose'].schema === 'foxglove.PoseInFrame' && by['/global_path'].schema === 'foxglove.PosesInFrame',
  'Foxglove schemas on their topics');
  check([...topics.values()].every((c) => c.enc === 'json'), 'every channel is JSON');
  check(by['/drone/pose'].n === rows && by['/tf'].n === rows && by['/drone/estimate'].n === rows, `one pose per trajectory row (${rows})`);
  check(by['/lidar'].n === summary.replay.lidar_frames, `every recorded LiDAR frame (${summary.replay.lidar_frames})`);
  const cloud = by['/lidar'].first;
  check(cloud && Buffer.from(cloud.data, 'base64').length % 12 === 0 && cloud.point_stride === 12, 'point cloud data: float32 x, y, z');
  check(by['/dwa3d/candidates'].n > 0 && chosenOnce, `candidates on ${by['/dwa3d/candidates'].n} cycles, at most one chosen each`);
  check(ordered, 'messages in time order');
  fs.closeSync(fd);
  console.log(failures ? `${failures} check(s) failed` : 'all checks passed');
  process.exit(failures ? 1 : 0);
})().catch((e) => { console.error(e); process.exit(1); });
