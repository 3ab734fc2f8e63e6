// dwa3d-sim report pages: renders window.DWA3D_PAGE (data.js) into #app. A classic script (no
// modules: the report opens from file://). The 3D replay is window.DWA3DReplay (replay.js).
(function () {
  'use strict';
  const page = window.DWA3D_PAGE;
  const root = document.getElementById('app');
  const app = {append: (...xs) => root.append(...xs.filter((x) => x != null))};

  function el(tag, attrs, ...children) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (k === 'class') e.className = v;
      else if (k === 'text') e.textContent = v;
      else e.setAttribute(k, v);
    }
    for (const c of children) if (c != null) e.append(c);
    return e;
  }
  function fmt(v, digits) {
    if (v === null || v === undefined || v === '') return '';
    if (typeof v === 'number') return Number.isFinite(v) ? v.toFixed(digits ?? (Number.isInteger(v) ? 0 : 3)) : String(v);
    return String(v);
  }

  // A sortable table. columns: [{key, label, digits, text, link}]; rows: objects. Clicking a
  // header sorts by it (again: reversed); `initial` orders the rows first.
  function table(columns, rows, initial) {
    const t = el('table', {class: 'sortable'});
    const head = el('tr');
    const body = el('tbody');
    let sortKey = null, asc = true;
    const data = rows.slice();
    if (initial) data.sort(initial);
    function draw() {
      body.replaceChildren();
      for (const r of data) {
        const tr = el('tr', {class: r._fail ? 'fail' : ''});
        for (const c of columns) {
          const v = typeof c.value === 'function' ? c.value(r) : r[c.key];
          const td = el('td', {class: c.text ? 'text' : ''});
          if (c.link && r[c.link]) td.append(el('a', {href: r[c.link], text: fmt(v, c.digits)}));
          else if (c.badge) td.append(el('span', {class: 'badge ' + (v ? 'pass' : 'fail'), text: v ? 'PASS' : 'FAIL'}));
          else td.textContent = fmt(v, c.digits);
          tr.append(td);
        }
        body.append(tr);
      }
    }
    columns.forEach((c) => {
      const th = el('th', {class: c.text ? 'text' : '', text: c.label});
      th.addEventListener('click', () => {
        asc = sortKey === c ? !asc : true;
        sortKey = c;
        const val = (r) => (typeof c.value === 'function' ? c.value(r) : r[c.key]);
        data.sort((a, b) => {
          const x = val(a), y = val(b);
          const nx = typeof x === 'number' ? x : (typeof x === 'boolean' ? +x : NaN);
          const ny = typeof y === 'number' ? y : (typeof y === 'boolean' ? +y : NaN);
          let d = 0;
          if (!Number.isNaN(nx) && !Number.isNaN(ny)) d = nx - ny;
          else d = String(x ?? '').localeCompare(String(y ?? ''));
          return asc ? d : -d;
        });
        head.querySelectorAll('th').forEach((h) => h.classList.remove('sorted-asc', 'sorted-desc'));
        th.classList.add(asc ? 'sorted-asc' : 'sorted-desc');
        draw();
      });
      head.append(th);
    });
    t.append(el('thead', {}, head), body);
    draw();
    return t;
  }

  const ms = (s) => (typeof s === 'number' ? s * 1000 : null);
  const cycle = (r, stat) => r.cycle_time_s && r.cycle_time_s.dwa3d ? ms(r.cycle_time_s.dwa3d[stat]) : null;

  function notes(list) {
    if (!list || !list.length) return null;
    return el('ul', {class: 'notes'}, ...list.map((n) => el('li', {text: n})));
  }

  function runPage() {
    const s = page.summary;
    document.title = page.name + ': ' + s.outcome;
    if (page.back) app.append(el('a', {href: page.back, text: '\u2190 back'}));
    app.append(el('h1', {}, page.name + '  ',
        el('span', {class: 'badge ' + (s.verdict === 'pass' ? 'pass' : 'fail'), text: (s.verdict || '?').toUpperCase()}),
        ' ' + s.outcome + (s.complete === false ? ' (incomplete run)' : '')));
    app.append(el('p', {text: s.reason || ''}));
    if (s.failures && s.failures.length) {
      app.append(el('h2', {text: 'Failed criteria'}), el('ul', {class: 'problem'}, ...s.failures.map((f) => el('li', {text: f}))));
    }
    app.append(notes(page.notes));
    app.append(el('h2', {text: 'Replay'}));
    const replay = el('div', {id: 'replay-root'});
    app.append(replay);
    if (page.viewer && window.DWA3DReplay) {
      try {
        window.DWA3DReplay.mount(replay, page, window.DWA3D_REPLAY_B64 || null);
      } catch (e) {
        console.error('replay failed: ' + e);
        replay.append(el('p', {class: 'problem', text: 'The replay could not start: ' + e}));
      }
    } else {
      replay.append(el('p', {class: 'notes', text: 'No 3D viewer in this report.'}));
    }
    app.append(el('h2', {text: 'Summary'}));
    const rows = [];
    const skip = new Set(['failures', 'stage_times_s', 'cycle_time_s']);
    for (const [k, v] of Object.entries(s)) {
      if (skip.has(k)) continue;
      rows.push(el('tr', {}, el('td', {class: 'text', text: k}), el('td', {class: 'text', text: typeof v === 'object' ? JSON.stringify(v) : fmt(v, 4)})));
    }
    app.append(el('table', {id: 'summary'}, ...rows));
    if (page.figures && page.figures.length) {
      app.append(el('h2', {text: 'Figures (tools/figures.py)'}));
      app.append(el('div', {class: 'figures'}, ...page.figures.map((f) => el('img', {src: f, alt: f}))));
    }
    if (page.snapshots && page.snapshots.length) {
      app.append(el('h2', {text: 'Snapshots'}));
      app.append(el('div', {class: 'thumbs'}, ...page.snapshots.map((f) => el('a', {href: f}, el('img', {src: f, alt: f})))));
    }
    if (page.scenario_yaml) {
      app.append(el('h2', {text: 'Effective scenario'}), el('pre', {class: 'yaml', text: page.scenario_yaml}));
    }
    app.append(el('p', {}, 'Run folder: ', el('a', {href: page.run_link + '/', text: page.run_link})));
  }

  function suitePage() {
    app.append(el('h1', {text: 'Suite ' + page.name}));
    const rows = page.rows.map((r) => Object.assign({_fail: !r.pass}, r));
    const n = rows.length, fails = rows.filter((r) => !r.pass).length;
    app.append(el('p', {text: `${n} scenarios: ${n - fails} passed, ${fails} failed.`}));
    for (const r of rows) if (r.problem) app.append(el('p', {class: 'problem', text: r.problem}));
    const cols = [
      {key: 'scenario', label: 'scenario', text: true, link: 'link'},
      {key: 'pass', label: 'result', badge: true},
      {key: 'outcome', label: 'outcome', text: true},
      {label: 'failed criteria', text: true, value: (r) => (r.failures || []).join('; ')},
      {key: 'time_to_goal_s', label: 'time to goal (s)', digits: 1},
      {key: 'path_length_m', label: 'distance (m)', digits: 2},
      {key: 'mean_speed_xy_mps', label: 'mean speed (m/s)', digits: 2},
      {key: 'max_speed_xy_mps', label: 'max speed (m/s)', digits: 2},
      {key: 'min_clearance_m', label: 'min clearance (m)', digits: 3},
      {label: 'DWA-3D median (ms)', digits: 1, value: (r) => cycle(r, 'median')},
      {label: 'DWA-3D max (ms)', digits: 1, value: (r) => cycle(r, 'max')},
      {key: 'real_time_factor', label: 'real-time factor', digits: 2},
    ];
    app.append(table(cols, rows, (a, b) => (a.pass - b.pass) || String(a.scenario).localeCompare(String(b.scenario))));
  }

  function csvObjects(csv) {
    return csv.rows.map((row) => Object.fromEntries(csv.columns.map((c, i) => [c, row[i]])));
  }

  // Success rate over two swept keys, one table per scenario; other keys pooled (run-weighted).
  function heatmaps(points) {
    const cols = points.columns;
    const keys = cols.slice(2, cols.indexOf('runs'));
    const rows = csvObjects(points);
    const box = el('div', {class: 'heatmaps'});
    const kx = keys[0], ky = keys[1];
    const scenarios = [...new Set(rows.map((r) => r.scenario))];
    for (const sc of scenarios) {
      const mine = rows.filter((r) => r.scenario === sc);
      const xs = kx ? [...new Set(mine.map((r) => r[kx]))] : [''];
      const ys = ky ? [...new Set(mine.map((r) => r[ky]))] : [''];
      const t = el('table', {class: 'heatmap'});
      t.append(el('tr', {}, el('th', {text: (ky || '') + ' \\ ' + (kx || '')}), ...xs.map((x) => el('th', {text: String(x)}))));
      for (const y of ys.slice().reverse()) {
        const tr = el('tr', {}, el('th', {text: String(y)}));
        for (const x of xs) {
          const cell = mine.filter((r) => (!kx || r[kx] === x) && (!ky || r[ky] === y));
          const runs = cell.reduce((a, r) => a + (+r.runs || 0), 0);
          const pass = cell.reduce((a, r) => a + (+r.pass || 0), 0);
          const rate = runs ? pass / runs : NaN;
          const td = el('td', {text: runs ? (100 * rate).toFixed(0) + '%' : '', title: `${pass}/${runs} pass`});
          if (runs) td.style.background = `hsl(${120 * rate}, 70%, 70%)`;
          tr.append(td);
        }
        t.append(tr);
      }
      const pooled = keys.slice(2);
      box.append(el('div', {}, el('h3', {text: `${sc}: success rate` + (pooled.length ? ` (pooled over ${pooled.join(', ')})` : '')}), t));
    }
    return box;
  }

  function sweepPage() {
    const sw = page.sweep;
    app.append(el('h1', {text: 'Sweep ' + (sw.sweep || page.name)}));
    app.append(el('h2', {text: 'Accounting'}));
    const acc = ['planned', 'pass', 'fail', 'crash', 'timeout', 'error', 'missing', 'balanced'];
    app.append(el('table', {id: 'accounting'}, el('tr', {}, ...acc.map((k) => el('th', {text: k}))),
        el('tr', {}, ...acc.map((k) => el('td', {text: String(sw[k])})))));
    if (page.points) {
      app.append(el('h2', {text: 'Heatmaps'}), heatmaps(page.points));
    }
    for (const img of page.images || []) app.append(el('img', {src: img, alt: img, style: 'max-width:100%'}));
    const rank = {crash: 0, timeout: 1, error: 2, missing: 3, fail: 4, pass: 5};
    const results = csvObjects(page.results).map((r) => Object.assign(r, {
      _fail: r.status !== 'pass', link: page.links[r.id] || null,
    }));
    const worst = (a, b) => (rank[a.status] - rank[b.status]) ||
        ((typeof a.min_clearance_m === 'number' ? a.min_clearance_m : 1e9) - (typeof b.min_clearance_m === 'number' ? b.min_clearance_m : 1e9));
    const cols = page.results.columns.filter((c) => c !== 'folder').map((c) => ({
      key: c, label: c, text: typeof results[0]?.[c] !== 'number', link: c === 'id' ? 'link' : null,
      digits: /_s$|_m$|_mps$/.test(c) ? 3 : undefined,
    }));
    app.append(el('h2', {text: 'Worst runs'}));
    app.append(table(cols, results.slice().sort(worst).slice(0, 20), worst));
    app.append(el('h2', {text: 'Every run'}));
    app.append(table(cols, results, null));
    app.append(el('p', {class: 'notes', text: 'Runs have no replay here: dwa3d-sim report RUN_DIR makes one.'}));
  }

  if (page.kind === 'run') runPage();
  else if (page.kind === 'suite') suitePage();
  else if (page.kind === 'sweep') sweepPage();
})();
