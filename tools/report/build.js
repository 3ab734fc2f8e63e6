// Bundles src/replay.js and three.js into dist/replay.js: one classic script (IIFE) that sets
// window.DWA3DReplay, so the report opens from file:// (no ES modules, no network).
const esbuild = require('esbuild');
const path = require('path');

esbuild
  .build({
    entryPoints: [path.join(__dirname, 'src', 'replay.js')],
    bundle: true,
    format: 'iife',
    globalName: 'DWA3DReplay',
    minify: true,
    legalComments: 'eof',
    target: ['chrome100'],
    outfile: path.join(__dirname, 'dist', 'replay.js'),
    logLevel: 'warning',
  })
  .catch(() => process.exit(1));
