// assets/report/viewer.js: draws a report page from its embedded data (the <script id="le-data"> JSON written
// by report::pageData): fitness charts, tables, and the animated replay with its strips and network diagrams.
// Plain JavaScript, no library, inline SVG only; inlined into every report.html, so the page needs no network.
// URL hash options: #replay=K&step=S (open replay K at step S), view=replay (the replay alone), selftest
// (play, then write a JSON verdict into <pre id="le-selftest"> for the browser test).
(function () {
  'use strict';
  const SVGNS = 'http://www.w3.org/2000/svg';
  const LAYER_COLOURS = ['#2659d9', '#f28c0d', '#8c33b3', '#333333', '#2a9d8f', '#b5651d'];
  const LIGHT_COLOURS = ['#d91a1a', '#1a9e26'];
  const FOLDER_COLOURS = ['#2659d9', '#d95f02', '#1b9e77', '#7570b3', '#e7298a', '#66a61e'];
  const data = JSON.parse(document.getElementById('le-data').textContent);
  const hash = parseHash(location.hash);
  const errors = [];
  window.addEventListener('error', function (e) { errors.push(String(e.message)); });

  function parseHash(text) {
    const out = {};
    text.replace(/^#/, '').split('&').forEach(function (part) {
      if (!part) return;
      const eq = part.indexOf('=');
      if (eq < 0) out[part] = true; else out[part.slice(0, eq)] = decodeURIComponent(part.slice(eq + 1));
    });
    return out;
  }

  // ---- DOM helpers -------------------------------------------------------------------------------
  function svg(tag, attrs, parent) {
    const e = document.createElementNS(SVGNS, tag);
    for (const k in attrs) e.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(e);
    return e;
  }
  function html(tag, attrs, text, parent) {
    const e = document.createElement(tag);
    for (const k in attrs || {}) e.setAttribute(k, attrs[k]);
    if (text !== undefined && text !== null) e.textContent = text;
    if (parent) parent.appendChild(e);
    return e;
  }
  function svgText(parent, x, y, text, attrs) {
    const t = svg('text', Object.assign({ x: x, y: y, 'font-size': 11 }, attrs || {}), parent);
    t.textContent = text;
    return t;
  }
  function fmt(v, digits) {
    if (v === null || v === undefined) return '–';
    if (typeof v !== 'number') return String(v);
    if (!isFinite(v)) return 'NaN';
    return v.toFixed(digits === undefined ? 3 : digits);
  }
  function fmtP(p) { return p < 0.001 ? p.toExponential(1) : p.toFixed(3); }
  function layerColour(k) { return LAYER_COLOURS[k % LAYER_COLOURS.length]; }
  // ---- Charts ------------------------------------------------------------------------------------
  /// A line chart: series [{label, colour, values, lo, hi, dash}], hlines [{label, value, colour}].
  function lineChart(parent, opt) {
    const W = opt.width || 400, L = 46, R = 10, T = 22, B = 36 + 13 * opt.series.length;
    const H = (opt.height || 210) + B;
    const root = svg('svg', { width: W, height: H, class: 'chart', viewBox: '0 0 ' + W + ' ' + H }, parent);
    let lo = Infinity, hi = -Infinity, n = 1;
    function take(v) { if (v !== null && isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); } }
    // s.x: the generation of each point, when a long curve was thinned (page.cpp keptGenerations).
    opt.series.forEach(function (s) {
      n = Math.max(n, s.x && s.x.length ? s.x[s.x.length - 1] + 1 : s.values.length);
      s.values.forEach(take);
      (s.lo || []).forEach(take);
      (s.hi || []).forEach(take);
    });
    (opt.hlines || []).forEach(function (h) { take(h.value); });
    if (!isFinite(lo)) { lo = 0; hi = 1; }
    if (hi - lo < 1e-9) { lo -= 0.5; hi += 0.5; }
    const pad = 0.05 * (hi - lo);
    lo -= pad; hi += pad;
    const X = function (i) { return L + (W - L - R) * (n > 1 ? i / (n - 1) : 0.5); };
    const Y = function (v) { return T + (H - T - B) * (1 - (v - lo) / (hi - lo)); };
    const at = function (s, i) { return s.x ? s.x[i] : i; };
    svgText(root, 6, 14, opt.title, { 'font-size': 11.5, 'font-weight': 600 });
    svg('rect', { x: L, y: T, width: W - L - R, height: H - T - B, fill: 'none', stroke: '#999' }, root);
    for (let k = 0; k <= 4; ++k) {
      const v = lo + (hi - lo) * k / 4;
      svg('line', { x1: L - 3, x2: W - R, y1: Y(v), y2: Y(v), stroke: '#eee' }, root);
      svgText(root, L - 5, Y(v) + 4, v.toFixed(Math.abs(hi - lo) < 3 ? 2 : 1), { 'text-anchor': 'end', 'font-size': 10 });
    }
    for (let k = 0; k <= 4; ++k) {
      const i = Math.round((n - 1) * k / 4);
      svgText(root, X(i), H - B + 13, String(i), { 'text-anchor': 'middle', 'font-size': 10 });
    }
    svgText(root, (L + W - R) / 2, H - B + 25, opt.xLabel || 'generation', { 'text-anchor': 'middle', 'font-size': 10 });
    (opt.hlines || []).forEach(function (h) {
      svg('line', { x1: L, x2: W - R, y1: Y(h.value), y2: Y(h.value), stroke: h.colour || '#888',
        'stroke-dasharray': '5 3' }, root);
      svgText(root, W - R - 3, Y(h.value) - 3, h.label + ' ' + fmt(h.value, 2),
        { 'text-anchor': 'end', 'font-size': 9, fill: h.colour || '#666' });
    });
    opt.series.forEach(function (s) {
      if (s.lo && s.hi && s.lo.length) {
        let d = '';
        s.hi.forEach(function (v, i) { d += (i ? 'L' : 'M') + X(at(s, i)).toFixed(1) + ',' + Y(v).toFixed(1); });
        for (let i = s.lo.length - 1; i >= 0; --i) d += 'L' + X(at(s, i)).toFixed(1) + ',' + Y(s.lo[i]).toFixed(1);
        svg('path', { d: d + 'Z', fill: s.colour, 'fill-opacity': 0.15, stroke: 'none' }, root);
      }
      let d = '';
      s.values.forEach(function (v, i) { d += (i ? 'L' : 'M') + X(at(s, i)).toFixed(1) + ',' + Y(v).toFixed(1); });
      svg('path', { d: d, fill: 'none', stroke: s.colour, 'stroke-width': 1.6,
        'stroke-dasharray': s.dash || 'none' }, root);
    });
    let lx = L, ly = H - B + 40;
    opt.series.forEach(function (s) {
      svg('line', { x1: lx, x2: lx + 16, y1: ly - 4, y2: ly - 4, stroke: s.colour, 'stroke-width': 2,
        'stroke-dasharray': s.dash || 'none' }, root);
      svgText(root, lx + 20, ly, s.label, { 'font-size': 10 });
      ly += 12;
    });
    return root;
  }

  // ---- One folder --------------------------------------------------------------------------------
  function manifestSection(parent, folder) {
    const m = folder.manifest;
    const dl = html('dl', { class: 'manifest' }, null, parent);
    function row(k, v) { html('dt', {}, k, dl); html('dd', {}, v, dl); }
    row('experiment', m.experiment + (m.id ? ' (' + m.id + ')' : '') + (m.paperSection ? ', paper section ' + m.paperSection : ''));
    if (m.description) row('what', m.description);
    row('runs', String(m.runSeeds.length) + ', job seed ' + m.jobSeed + ', run seeds ' + m.runSeeds.join(', '));
    // SPEC A5: how a lower layer reads a higher layer's output (absent in data written before the key).
    if (m.conditionalReading) row('conditional', m.conditionalReading === 'binary' ? 'binary (a higher layer\'s output read at 0.5, SPEC v3)' : 'raw (a higher layer\'s tanh value, SPEC v2)');
    row('program', 'version ' + m.version + ', commit ' + m.commit);
    row('command', m.command);
    row('started', m.startTime + (m.endTime ? ', finished ' + m.endTime : ', not finished'));
    row('resumed', m.resumes.length ? m.resumes.map(function (r) { return r.time + ' (' + r.command + ')'; }).join('; ') : 'never');
  }

  function stageCharts(parent, folder, prefix) {
    const box = html('div', { class: 'charts' }, null, parent);
    folder.stages.forEach(function (st, k) {
      const c = st.curves;
      lineChart(box, {
        width: 420,
        title: prefix + 'stage ' + k + ' ' + st.name + ' (' + st.task + ')',
        series: [
          { label: 'best (mean of runs; band min–max)', colour: '#2659d9', values: c.best.mean, lo: c.best.min, hi: c.best.max, x: c.x },
          { label: 'population mean', colour: '#d95f02', values: c.mean.mean, lo: c.mean.min, hi: c.mean.max, dash: '4 2', x: c.x }],
        hlines: (st.lines || []).map(function (l, i) { return { label: l.label, value: l.value, colour: i ? '#1a9e26' : '#888' }; })
      });
    });
  }

  function mainMetric(name) {
    return name === 'best_fitness' || name === 'final_mean' || /^retest\..*\.(mean|worst_of_5_mean)$/.test(name);
  }
  function summaryTable(parent, folder) {
    metricTable(parent, folder, mainMetric);
    const more = html('details', {}, null, parent);
    html('summary', {}, 'every metric of summary.json (distances, touches, collisions)', more);
    metricTable(more, folder, function () { return true; });
  }
  function metricTable(parent, folder, wanted) {
    const t = html('table', {}, null, parent);
    const hr = html('tr', {}, null, t);
    ['stage', 'metric', 'n', 'mean', 'median', 'min', 'max', 'IQR'].forEach(function (s, i) { html('th', i < 2 ? { class: 'l' } : {}, s, hr); });
    folder.stages.forEach(function (st, k) {
      st.summary.forEach(function (m) {
        if (!wanted(m.metric)) return;
        const r = html('tr', {}, null, t);
        html('td', { class: 'l' }, k + ' ' + st.name, r);
        html('td', { class: 'l' }, m.metric, r);
        [m.n, fmt(m.mean), fmt(m.median), fmt(m.min), fmt(m.max), fmt(m.iqr)].forEach(function (v) { html('td', {}, v, r); });
      });
    });
  }

  function runsTable(parent, folder) {
    const t = html('table', {}, null, parent);
    const hr = html('tr', {}, null, t);
    html('th', {}, 'run', hr);
    html('th', {}, 'seed', hr);
    folder.stages.forEach(function (st, k) { html('th', {}, 'stage ' + k + ' best', hr); });
    html('th', { class: 'l' }, 'final best: re-tests (mean over trials)', hr);
    html('th', { class: 'l' }, 'replays of the final best', hr);
    folder.runs.forEach(function (run) {
      const r = html('tr', {}, null, t);
      html('td', {}, run.run, r);
      html('td', {}, run.seed, r);
      run.stageBest.forEach(function (v) { html('td', {}, fmt(v), r); });
      html('td', { class: 'l' }, run.retests.map(function (x) { return x.name + ' ' + fmt(x.mean) + ' (' + x.trials + ' trials)'; }).join('; '), r);
      const cell = html('td', { class: 'l' }, run.replays.length ? null : (run.leftOut || 'none embedded'), r);
      run.replays.forEach(function (id) {
        const a = html('a', { class: 'replay-link' }, 'trial ' + data.replays[id].trial, cell);
        a.addEventListener('click', function () { viewer.open(id, 0); document.getElementById('replay').scrollIntoView(); });
      });
    });
  }

  // ---- The replay viewer -------------------------------------------------------------------------
  function Viewer(parent) {
    this.parent = parent;
    this.playing = false;
    this.speed = 1;
    this.frames = 0;      // frames drawn since load (the self-test reads it)
    this.timer = null;
    const self = this;
    html('h2', { id: 'replay' }, 'Replay', parent);
    html('p', { class: 'muted' }, 'Exact re-runs of the saved controllers (runTrial with a step observer), recorded ' +
      'when the page was written. Trail: the last 60 steps fade in; the path is coloured by the driving layer, ' +
      'with a tick every 50 steps; the robot\'s rim has the colour of the layer driving; the rest of the path is ' +
      'drawn faintly. x: wrong touch, star: right touch (in the touched light\'s colour), black ring: collision; a red ' +
      'halo while the robot is against an obstacle. Click a strip to seek; click the arena to play or pause.', parent);
    const bar = html('div', { class: 'replay-bar' }, null, parent);
    this.select = html('select', { id: 'le-replay-select' }, null, bar);
    data.replays.forEach(function (r, i) { html('option', { value: i }, r.label, self.select); });
    this.select.addEventListener('change', function () { self.open(+self.select.value, 0); });
    this.playButton = html('button', { id: 'le-play' }, 'play', bar);
    this.playButton.addEventListener('click', function () { self.toggle(); });
    this.slider = html('input', { type: 'range', min: 0, max: 1, value: 0, id: 'le-slider' }, null, bar);
    this.slider.addEventListener('input', function () { self.show(+self.slider.value); });
    const speed = html('select', { id: 'le-speed' }, null, bar);
    [0.25, 0.5, 1, 2, 4, 8].forEach(function (s) { html('option', s === 1 ? { value: s, selected: '' } : { value: s }, s + '×', speed); });
    speed.addEventListener('change', function () { self.speed = +speed.value; });
    this.status = html('span', { class: 'status', id: 'le-status' }, '', bar);
    this.source = html('p', { class: 'muted', id: 'le-source' }, '', parent);
    const grid = html('div', { class: 'replay-grid' }, null, parent);
    this.arenaBox = html('div', {}, null, grid);
    this.stripBox = html('div', {}, null, grid);
    html('h3', {}, 'Networks (unit activity: blue −1 … white 0 … red +1; synapses: width |w|, blue +, red −, dashed plastic)', parent);
    this.netBox = html('div', { class: 'nets' }, null, parent);
  }

  Viewer.prototype.open = function (id, step) {
    this.pause();
    const r = data.replays[id];
    this.id = id;
    this.r = r;
    this.select.value = id;
    this.slider.max = r.steps;
    this.source.textContent = r.source + ', trial seed ' + r.seed +
      (r.reproduced === undefined ? '' : r.reproduced ? '; the recorded fitness reproduced bit for bit' : '; NOT the recorded fitness');
    decode(r);
    this.buildArena();
    this.buildStrips();
    this.buildNets();
    this.show(Math.max(0, Math.min(r.steps, step || 0)));
  };

  /// Quantised integer arrays to numbers, once per replay.
  function decode(r) {
    if (r.d) return;
    const s = 1 / r.scale, p = 1 / r.poseScale;
    const d = { x: r.x.map(function (v) { return v * p; }), y: r.y.map(function (v) { return v * p; }),
      heading: r.heading.map(function (v) { return v * s; }), left: r.left.map(function (v) { return v * s; }),
      right: r.right.map(function (v) { return v * s; }), driving: r.driving,
      ext: r.ext.map(function (a) { return a.map(function (v) { return v * s; }); }),
      collided: r.collided };
    d.layers = r.layers.map(function (L) {
      const u = L.units;
      return { input: u.input.map(function (a) { return a.map(function (v) { return v * s; }); }),
        hidden: u.hidden.map(function (a) { return a.map(function (v) { return v * s; }); }),
        output: u.output.map(function (a) { return a.map(function (v) { return v * s; }); }),
        meanPlastic: L.meanPlastic ? L.meanPlastic.map(function (v) { return v * s; }) : null,
        plastic: L.plastic.map(function (q) { return { m: q.m, i: q.i, w: q.w.map(function (v) { return v * s; }) }; }) };
    });
    // Light positions per step (they move on a touch in learning trials).
    const lights = [];
    let cur = r.startLights, c = 0;
    for (let t = 0; t <= r.steps; ++t) {
      while (c < r.lightMoves.length && r.lightMoves[c][0] === t) {
        const m = r.lightMoves[c++];
        cur = [[m[1] * p, m[2] * p], [m[3] * p, m[4] * p]];
      }
      lights.push(cur);
    }
    d.lights = lights;
    r.d = d;
  }

  /// Pose after step t (t = 0: the start).
  Viewer.prototype.pose = function (t) {
    const r = this.r;
    if (t === 0) return { x: r.start[0], y: r.start[1], h: r.start[2] };
    return { x: r.d.x[t - 1], y: r.d.y[t - 1], h: r.d.heading[t - 1] };
  };

  Viewer.prototype.buildArena = function () {
    const r = this.r, w = r.world, self = this;
    this.arenaBox.textContent = '';
    const px = 500 / Math.max(w.width, w.height);
    const W = w.width * px, H = w.height * px;
    const root = svg('svg', { width: W + 20, height: H + 20, class: 'arena', id: 'le-arena' }, this.arenaBox);
    const g = svg('g', { transform: 'translate(10,' + (H + 10) + ') scale(' + px + ',' + (-px) + ')' }, root);
    this.px = px;
    svg('rect', { x: 0, y: 0, width: w.width, height: w.height, fill: '#f5f5f0', stroke: '#000', 'stroke-width': 1 / px }, g);
    r.obstacles.forEach(function (o) {
      svg('rect', { x: -o[2], y: -o[3], width: 2 * o[2], height: 2 * o[3], fill: '#595961',
        transform: 'translate(' + o[0] + ',' + o[1] + ') rotate(' + (o[4] * 180 / Math.PI) + ')' }, g);
    });
    // The whole path, faint and coloured by the driving layer, with ticks every 50 steps.
    const path = svg('g', { opacity: 0.13 }, g);  // the whole path, faint: where the robot will go
    let prev = this.pose(0), seg = '', segLayer = r.d.driving[0];
    const flush = function (layer) {
      if (seg) svg('path', { d: seg, fill: 'none', stroke: layerColour(layer), 'stroke-width': 2 / px, 'stroke-linecap': 'round' }, path);
      seg = '';
    };
    for (let t = 1; t <= r.steps; ++t) {
      const q = this.pose(t), layer = r.d.driving[t - 1];
      if (layer !== segLayer) { flush(segLayer); segLayer = layer; }
      if (!seg) seg = 'M' + prev.x.toFixed(2) + ',' + prev.y.toFixed(2);
      seg += 'L' + q.x.toFixed(2) + ',' + q.y.toFixed(2);
      prev = q;
    }
    flush(segLayer);
    const ticks = svg('g', {}, g);
    for (let t = 50; t <= r.steps; t += 50) {
      const q = this.pose(t);
      svg('circle', { cx: q.x, cy: q.y, r: 2.5 / px, fill: '#000', opacity: 0.6 }, ticks);
    }
    this.tickLabels = [];
    for (let t = 50; t <= r.steps; t += 50) {
      const q = this.pose(t);
      const label = svgText(root, 10 + q.x * px + 4, H + 10 - q.y * px - 4, String(t), { 'font-size': 9, fill: '#444' });
      label.dataset.step = t;
      this.tickLabels.push(label);
    }
    this.pastG = svg('g', { opacity: 0.6 }, g);  // the path so far, by driving layer
    this.lightG = svg('g', {}, g);
    this.trailG = svg('g', {}, g);
    this.robotG = svg('g', { id: 'le-robot' }, g);
    this.eventG = svg('g', {}, g);   // above the robot: touches and collisions stay visible
    this.arenaLabel = svgText(root, 14, 24, '', { 'font-size': 13, 'font-weight': 600 });
    this.stuckLabel = svgText(root, 14, 40, '', { 'font-size': 12, fill: '#b00' });
    root.addEventListener('click', function () { self.toggle(); });
  };

  Viewer.prototype.drawArena = function (t) {
    const r = this.r, w = r.world, px = this.px, d = r.d;
    this.lightG.textContent = '';
    const lights = d.lights[t];
    for (let i = 0; i < 2; ++i) {
      svg('circle', { cx: lights[i][0], cy: lights[i][1], r: w.touchRadius, fill: LIGHT_COLOURS[i], 'fill-opacity': 0.15 }, this.lightG);
      svg('circle', { cx: lights[i][0], cy: lights[i][1], r: 5 / px, fill: LIGHT_COLOURS[i] }, this.lightG);
      if (i === r.target) svg('circle', { cx: lights[i][0], cy: lights[i][1], r: 11 / px, fill: 'none', stroke: '#000', 'stroke-width': 1.5 / px }, this.lightG);
    }
    // The path so far, one polyline per stretch driven by one layer; tick labels of steps reached.
    this.pastG.textContent = '';
    let seg = '', segLayer = -1;
    const flush = function (g) {
      if (seg) svg('path', { d: seg, fill: 'none', stroke: layerColour(segLayer), 'stroke-width': 2 / px, 'stroke-linecap': 'round' }, g);
      seg = '';
    };
    for (let s = 1; s <= t; ++s) {
      const layer = d.driving[s - 1];
      if (layer !== segLayer) { flush(this.pastG); segLayer = layer; }
      const a = this.pose(s - 1), b = this.pose(s);
      if (!seg) seg = 'M' + a.x.toFixed(2) + ',' + a.y.toFixed(2);
      seg += 'L' + b.x.toFixed(2) + ',' + b.y.toFixed(2);
    }
    flush(this.pastG);
    this.tickLabels.forEach(function (label) { label.setAttribute('visibility', +label.dataset.step <= t ? 'visible' : 'hidden'); });
    // Fading trail: the last 60 steps.
    this.trailG.textContent = '';
    const from = Math.max(0, t - 60);
    for (let s = from + 1; s <= t; ++s) {
      const a = this.pose(s - 1), b = this.pose(s);
      svg('line', { x1: a.x, y1: a.y, x2: b.x, y2: b.y, stroke: layerColour(d.driving[s - 1]), 'stroke-width': 3 / px,
        'stroke-opacity': (0.15 + 0.85 * (s - from) / (t - from)).toFixed(2), 'stroke-linecap': 'round' }, this.trailG);
    }
    // Robot, heading, IR rays (opacity by the reading).
    this.robotG.textContent = '';
    const q = this.pose(t), R = w.robotRadius;
    const collided = t > 0 && d.collided[t - 1];
    if (collided) svg('circle', { cx: q.x, cy: q.y, r: R * 1.45, fill: '#ff0000', 'fill-opacity': 0.25 }, this.robotG);
    const ir = t > 0 ? [d.ext[2][t - 1], d.ext[3][t - 1], d.ext[4][t - 1]] : [0, 0, 0];
    [w.irAngle, 0, -w.irAngle].forEach(function (off, k) {
      const a = q.h + off;
      const x0 = q.x + R * Math.cos(a), y0 = q.y + R * Math.sin(a);
      svg('line', { x1: x0, y1: y0, x2: x0 + w.irRange * Math.cos(a), y2: y0 + w.irRange * Math.sin(a),
        stroke: '#e01b24', 'stroke-width': 2 / px, 'stroke-opacity': (0.25 + 0.75 * ir[k]).toFixed(2) }, this.robotG);
    }, this);
    // The disc's rim in the colour of the layer driving: a handover changes it.
    const driver = t > 0 ? d.driving[t - 1] : d.driving[0];
    svg('circle', { cx: q.x, cy: q.y, r: R, fill: '#f2d933', stroke: layerColour(driver), 'stroke-width': 3 / px }, this.robotG);
    svg('line', { x1: q.x, y1: q.y, x2: q.x + 1.5 * R * Math.cos(q.h), y2: q.y + 1.5 * R * Math.sin(q.h), stroke: '#000', 'stroke-width': 1.5 / px }, this.robotG);
    // Events up to t, drawn above the robot.
    this.eventG.textContent = '';
    const m = 7 / px;
    r.events.forEach(function (e) {
      if (e[0] > t) return;
      const x = e[2], y = e[3], recent = t - e[0] < 30;
      const sw = (recent ? 3 : 1.6) / px;
      if (e[1] === 'c') {
        svg('circle', { cx: x, cy: y, r: m * 0.8, fill: 'none', stroke: '#000', 'stroke-width': sw }, this.eventG);
      } else if (e[1] === 'w') {
        svg('path', { d: 'M' + (x - m) + ',' + (y - m) + 'L' + (x + m) + ',' + (y + m) + 'M' + (x - m) + ',' + (y + m) + 'L' + (x + m) + ',' + (y - m),
          stroke: LIGHT_COLOURS[e[4]], 'stroke-width': sw * 1.4, fill: 'none' }, this.eventG);
      } else {
        let dd = '';
        for (let k = 0; k < 3; ++k) {
          const a = k * Math.PI / 3;
          dd += 'M' + (x - m * Math.cos(a)) + ',' + (y - m * Math.sin(a)) + 'L' + (x + m * Math.cos(a)) + ',' + (y + m * Math.sin(a));
        }
        svg('path', { d: dd, stroke: LIGHT_COLOURS[e[4]], 'stroke-width': sw * 1.4, fill: 'none' }, this.eventG);
      }
    }, this);
    const layer = t > 0 ? d.driving[t - 1] : d.driving[0];
    this.arenaLabel.textContent = 'step ' + t + '/' + r.steps + ' · driving: ' + r.layers[layer].name;
    this.arenaLabel.setAttribute('fill', layerColour(layer));
    // How long the robot has been in contact without a break.
    let stuck = 0;
    for (let s = t; s > 0 && d.collided[s - 1]; --s) ++stuck;
    this.stuckLabel.textContent = stuck >= 10 ? 'against an obstacle for ' + stuck + ' steps' : '';
  };

  /// Rows: every sensor input, every layer output, driving layer, mean plastic weights, touches, collisions.
  Viewer.prototype.buildStrips = function () {
    const r = this.r, d = r.d, self = this;
    this.stripBox.textContent = '';
    const rows = [];
    r.inputNames.forEach(function (name, i) {
      rows.push({ label: name, values: d.ext[i], lo: name === 'feedback' ? -1 : 0, hi: 1, colour: '#555' });
    });
    r.layers.forEach(function (L, k) {
      d.layers[k].output.forEach(function (vals, o) {
        rows.push({ label: L.name + ' out' + o, values: vals, lo: -1, hi: 1, colour: layerColour(k) });
      });
    });
    rows.push({ label: 'driving layer', kind: 'driving' });
    r.layers.forEach(function (L, k) {
      if (d.layers[k].meanPlastic) rows.push({ label: L.name + ' mean plastic w', values: d.layers[k].meanPlastic, lo: 0, hi: 1, colour: layerColour(k), auto: true });
    });
    rows.push({ label: 'touches', kind: 'touches' });
    rows.push({ label: 'collisions', kind: 'collisions' });
    const LW = 130, W = 560, rowH = 19, T = 4;
    const H = T + rows.length * rowH + 16;
    const root = svg('svg', { width: '100%', viewBox: '0 0 ' + (LW + W + 8) + ' ' + H, class: 'strips', id: 'le-strips' }, this.stripBox);
    const X = function (t) { return LW + W * (t / r.steps); };  // step t (1-based) ends at X(t)
    rows.forEach(function (row, i) {
      const y0 = T + i * rowH, h = rowH - 3;
      svg('rect', { x: LW, y: y0, width: W, height: h, fill: i % 2 ? '#fbfbfb' : '#f3f3f3' }, root);
      svgText(root, LW - 5, y0 + h - 4, row.label, { 'text-anchor': 'end', 'font-size': 10 });
      if (row.kind === 'driving') {
        let start = 0;
        for (let t = 1; t <= r.steps; ++t) {
          if (t === r.steps || d.driving[t] !== d.driving[start]) {
            svg('rect', { x: X(start), y: y0, width: X(t) - X(start), height: h, fill: layerColour(d.driving[start]) }, root);
            start = t;
          }
        }
      } else if (row.kind === 'touches') {
        r.events.forEach(function (e) {
          if (e[1] === 'c') return;
          svg('rect', { x: X(e[0] - 1), y: y0, width: Math.max(2, W / r.steps), height: h,
            fill: e[1] === 'r' ? '#1a9e26' : '#d91a1a' }, root);
          svgText(root, X(e[0] - 1) + 3, y0 + h - 4, e[1] === 'r' ? 'right' : 'wrong', { 'font-size': 9 });
        });
      } else if (row.kind === 'collisions') {
        let start = -1;
        for (let t = 0; t <= r.steps; ++t) {
          const on = t < r.steps && d.collided[t];
          if (on && start < 0) start = t;
          if (!on && start >= 0) {
            svg('rect', { x: X(start), y: y0 + h / 4, width: Math.max(1, X(t) - X(start)), height: h / 2, fill: '#000', 'fill-opacity': 0.55 }, root);
            start = -1;
          }
        }
        r.events.forEach(function (e) {
          if (e[1] === 'c') svg('rect', { x: X(e[0] - 1), y: y0, width: 1.5, height: h, fill: '#000' }, root);
        });
      } else {
        let lo = row.lo, hi = row.hi;
        if (row.auto) {
          lo = Math.min.apply(null, row.values); hi = Math.max.apply(null, row.values);
          if (hi - lo < 1e-6) { lo -= 0.01; hi += 0.01; }
        }
        let p = '';
        row.values.forEach(function (v, t) {
          const y = y0 + h - h * (Math.max(lo, Math.min(hi, v)) - lo) / (hi - lo);
          p += (t ? 'L' : 'M') + X(t + 1).toFixed(1) + ',' + y.toFixed(1);
        });
        svg('path', { d: p, fill: 'none', stroke: row.colour, 'stroke-width': 1.2, class: 'strip-line' }, root);
      }
    });
    for (let t = 0; t <= r.steps; t += 50) svgText(root, X(t), H - 3, String(t), { 'text-anchor': 'middle', 'font-size': 9 });
    this.cursor = svg('line', { x1: LW, x2: LW, y1: T, y2: H - 14, stroke: '#000', 'stroke-width': 1.5 }, root);
    root.addEventListener('click', function (e) {
      const box = root.getBoundingClientRect();
      const t = Math.round(((e.clientX - box.left) / box.width * (LW + W + 8) - LW) / W * r.steps);
      if (t >= 0 && t <= r.steps) self.show(t);
    });
    this.stripX = X;
  };

  /// One diagram per layer: input, hidden and output units; synapses as lines.
  Viewer.prototype.buildNets = function () {
    const r = this.r, self = this;
    this.netBox.textContent = '';
    this.nets = r.layers.map(function (L, k) {
      const cols = [L.inputs + (L.bias ? 1 : 0)];
      if (L.hidden > 0) cols.push(L.hidden);
      cols.push(L.outputs);
      const rowsMax = Math.max.apply(null, cols), W = 150 + 120 * (cols.length - 1), H = 30 + 26 * rowsMax;
      const root = svg('svg', { width: W, height: H, class: 'net' }, self.netBox);
      svgText(root, 6, 14, 'layer ' + k + ': ' + L.name, { 'font-size': 12, 'font-weight': 600, fill: layerColour(k) });
      const pos = cols.map(function (n, c) {
        const out = [];
        for (let i = 0; i < n; ++i) out.push([90 + 120 * c, 30 + (H - 30) * (i + 0.5) / n]);
        return out;
      });
      const net = { edges: [[], []], units: [], layer: L };
      // Synapse matrices: rows = targets, cols = sources; flat column-major, like Eigen.
      [0, 1].forEach(function (m) {
        const w = L.weights[m];
        if (!w) return;
        const src = pos[m], dst = pos[m + 1];
        const plastic = {};
        L.plasticIndex[m].forEach(function (i) { plastic[i] = true; });
        for (let c = 0; c < src.length; ++c) {
          for (let rr = 0; rr < dst.length; ++rr) {
            const i = c * dst.length + rr;
            const e = svg('line', { x1: src[c][0], y1: src[c][1], x2: dst[rr][0], y2: dst[rr][1],
              'stroke-dasharray': plastic[i] ? '4 2' : 'none' }, root);
            styleEdge(e, w[i] / r.scale);
            net.edges[m][i] = e;
          }
        }
      });
      const labels = [L.inputLabels.concat(L.bias ? ['bias'] : [])];
      pos.forEach(function (col, c) {
        net.units[c] = col.map(function (p, i) {
          const u = svg('circle', { cx: p[0], cy: p[1], r: 8, stroke: '#333', fill: '#fff' }, root);
          if (c === 0) svgText(root, p[0] - 12, p[1] + 4, labels[0][i] || '', { 'text-anchor': 'end', 'font-size': 9 });
          if (c === pos.length - 1) svgText(root, p[0] + 12, p[1] + 4, 'out' + i, { 'font-size': 9 });
          return u;
        });
      });
      return net;
    });
  };

  function styleEdge(e, w) {
    e.setAttribute('stroke', w >= 0 ? '#2659d9' : '#d91a1a');
    e.setAttribute('stroke-width', (0.3 + 1.6 * Math.min(2, Math.abs(w))).toFixed(2));
    e.setAttribute('stroke-opacity', 0.75);
  }
  function activityColour(v) {
    const a = Math.max(-1, Math.min(1, v));
    const c = function (x) { return Math.round(255 - 200 * x); };
    return a >= 0 ? 'rgb(255,' + c(a) + ',' + c(a) + ')' : 'rgb(' + c(-a) + ',' + c(-a) + ',255)';
  }

  Viewer.prototype.drawNets = function (t) {
    const r = this.r, d = r.d;
    this.nets.forEach(function (net, k) {
      const dl = d.layers[k];
      const at = function (series) { return t > 0 ? series[t - 1] : 0; };
      const cols = [dl.input.map(at).concat(net.layer.bias ? [1] : [])];
      if (net.layer.hidden > 0) cols.push(dl.hidden.map(at));
      cols.push(dl.output.map(at));
      cols.forEach(function (vals, c) {
        vals.forEach(function (v, i) { net.units[c][i].setAttribute('fill', activityColour(v)); });
      });
      dl.plastic.forEach(function (q) {
        const e = net.edges[q.m][q.i];
        if (e) styleEdge(e, t > 0 ? q.w[t - 1] : q.w[0]);
      });
    });
  };

  Viewer.prototype.show = function (t) {
    this.t = t;
    this.slider.value = t;
    this.drawArena(t);
    this.drawNets(t);
    const x = this.stripX(t);
    this.cursor.setAttribute('x1', x);
    this.cursor.setAttribute('x2', x);
    const r = this.r;
    this.status.textContent = 'step ' + t + ' / ' + r.steps + ' (' + (t * r.controlPeriod).toFixed(1) + ' s)';
    ++this.frames;
  };

  Viewer.prototype.toggle = function () { if (this.playing) this.pause(); else this.play(); };
  Viewer.prototype.play = function () {
    const self = this;
    if (this.playing) return;
    if (this.t >= this.r.steps) this.show(0);
    this.playing = true;
    this.playButton.textContent = 'pause';
    // Real time is 1 / controlPeriod steps per s; 30 ms ticks.
    let carry = 0;
    this.timer = setInterval(function () {
      carry += self.speed * 0.03 / self.r.controlPeriod;
      const n = Math.floor(carry);
      carry -= n;
      if (n > 0) self.show(Math.min(self.r.steps, self.t + n));
      if (self.t >= self.r.steps) self.pause();
    }, 30);
  };
  Viewer.prototype.pause = function () {
    this.playing = false;
    if (this.playButton) this.playButton.textContent = 'play';
    if (this.timer) clearInterval(this.timer);
    this.timer = null;
  };

  // ---- Page --------------------------------------------------------------------------------------
  const main = html('main', {}, null, document.body);
  let viewer = null;
  if (!hash.view) {
    html('h1', {}, data.title, main);
    html('p', { class: 'muted' }, 'Written ' + data.generated + ' by ' + data.program + '. Self-contained: this file needs no network and no other file.', main);
    const nav = html('p', {}, 'Contents:', main);
    const link = function (href, text) { nav.appendChild(document.createTextNode(nav.childNodes.length > 1 ? ' · ' : ' ')); html('a', { href: href }, text, nav); };
    if (data.folders.length > 1) link('#comparison', 'comparison');
    data.folders.forEach(function (f, i) { link('#folder-' + i, f.label + ' (' + f.dir + ')'); });
    if (data.replays.length) link('#replay', 'replay');
    // assets/report/compare.js, inlined before this script.
    if (data.folders.length > 1) {
      window.leCompare({ svg: svg, html: html, svgText: svgText, fmt: fmt, fmtP: fmtP, lineChart: lineChart,
        colours: FOLDER_COLOURS }, main, data);
    }
    data.folders.forEach(function (folder, i) {
      html('h2', { id: 'folder-' + i }, folder.label, main);
      html('p', { class: 'muted' }, folder.dir, main);
      manifestSection(main, folder);
      html('h3', {}, 'Fitness per generation', main);
      stageCharts(main, folder, data.folders.length > 1 ? folder.label + ': ' : '');
      if (folder.stages.some(function (st) { return st.curves.x; }))
        html('p', { class: 'muted' }, 'A stage of more than ' + 500 + ' generations is drawn through 500 of them: the first, ' +
          'the last, the best and evenly spaced ones between.', main);
      html('h3', {}, 'Summary over runs', main);
      summaryTable(main, folder);
      html('h3', {}, 'Runs: the final best and its re-tests', main);
      runsTable(main, folder);
      if (folder.leftOut)
        html('p', { class: 'muted' }, 'Left out of the replays: ' + folder.leftOut.join('; ') + '.', main);
    });
  }
  if (data.replays.length) {
    viewer = new Viewer(main);
    viewer.open(Math.min(data.replays.length - 1, +(hash.replay || 0)), +(hash.step || 0));
  }
  if (hash.play && viewer) viewer.play();

  // ---- Self-test (the browser test opens the page with #selftest) ---------------------------------
  const violations = [];
  document.addEventListener('securitypolicyviolation', function (e) { violations.push(e.violatedDirective + ' ' + e.blockedURI); });
  if (hash.selftest) {
    const result = { errors: errors, violations: violations, replays: data.replays.length };
    const before = viewer ? viewer.frames : 0;
    const robotBefore = viewer ? document.getElementById('le-robot').innerHTML : '';
    if (viewer) { viewer.speed = 8; viewer.play(); }
    setTimeout(function () {
      if (viewer) {
        viewer.pause();
        result.framesAdvanced = viewer.frames - before;
        result.step = viewer.t;
        result.robotMoved = document.getElementById('le-robot').innerHTML !== robotBefore;
        result.stripPaths = document.querySelectorAll('#le-strips path.strip-line').length;
        result.stripRects = document.querySelectorAll('#le-strips rect').length;
        result.netUnits = document.querySelectorAll('svg.net circle').length;
        result.netEdges = document.querySelectorAll('svg.net line').length;
      }
      result.charts = document.querySelectorAll('svg.chart path').length;
      // The comparison (compare.js): every run's dot, the medians, the differences and the corrected tests.
      result.stripDots = document.querySelectorAll('svg.strip circle.dot').length;
      result.medians = document.querySelectorAll('svg.strip line.median').length;
      result.differences = document.querySelectorAll('#le-differs li').length;
      result.holmValues = Array.prototype.filter.call(document.querySelectorAll('#le-tests td.holm'),
        function (td) { return td.textContent !== ''; }).length;
      result.resources = performance.getEntriesByType('resource').length;
      const pre = html('pre', { id: 'le-selftest' }, JSON.stringify(result), document.body);
      pre.setAttribute('data-done', '1');
    }, 1500);
  }
})();
