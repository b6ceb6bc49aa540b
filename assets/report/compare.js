// assets/report/compare.js: the comparison section of a report page of several folders or a study (the data's
// "comparison", report/src/compare_data.cpp): the conditions by label, what each differs in from the control, the
// stages matched by name and task, the best-fitness curves overlaid, every run's re-test values as strip plots,
// and the rank tests with Holm's correction. Inlined before viewer.js, which calls window.leCompare with its
// drawing helpers; plain JavaScript and inline SVG, no network.
window.leCompare = function (lib, parent, data) {
  'use strict';
  const svg = lib.svg, html = lib.html, svgText = lib.svgText, fmt = lib.fmt, fmtP = lib.fmtP;
  const cmp = data.comparison, folders = data.folders, control = cmp.control;
  function label(i) { return folders[i].label; }
  function colour(i) { return lib.colours[i % lib.colours.length]; }
  function stageTitle(s) { return s.name + ' (' + s.task + ')'; }
  function pText(p) { return p === undefined || p === null ? '' : fmtP(p); }
  function only(s) { return s.stageOf.findIndex(function (k) { return k !== null; }); }

  html('h2', { id: 'comparison' }, (data.study ? 'Study ' + data.study + ': ' : 'Comparison of ') +
    folders.length + ' conditions', parent);
  const ul = html('ul', { id: 'le-conditions' }, null, parent);
  folders.forEach(function (f, i) {
    const li = html('li', {}, null, ul);
    html('span', { style: 'color:' + colour(i) + ';font-weight:600' }, '■ ', li);
    html('strong', { class: 'condition' }, label(i), li);
    li.appendChild(document.createTextNode(' — ' + f.manifest.experiment + (f.manifest.id ? ' (' + f.manifest.id + ')' : '') +
      ', ' + f.runs.length + ' runs, ' + f.dir + (i === control ? ' (the control)' : '')));
  });

  // ---- What differs -------------------------------------------------------------------------------
  html('h3', {}, 'Differs from the control, ' + label(control) + ', in', parent);
  const differs = html('div', { id: 'le-differs', class: 'differs' }, null, parent);
  folders.forEach(function (f, i) {
    if (i === control) return;
    const p = html('p', {}, null, differs);
    html('strong', {}, label(i), p);
    const list = cmp.differs[i];
    p.appendChild(document.createTextNode(list.length ? ' (' + list.length + ' keys):' : ': nothing (the same experiment)'));
    const dl = html('ul', { class: 'differs-list' }, null, differs);
    list.forEach(function (d) {
      const li = html('li', {}, null, dl);
      html('code', {}, d.key, li);
      li.appendChild(document.createTextNode(' ' + d.from + ' → ' + d.to));
    });
  });
  html('p', { class: 'muted' }, 'Computed from each manifest\'s resolved experiment (ga, world, stages, layout ' +
    'options, seeds, ...), leaf by leaf; stages and re-tests are named by their names, "(none)": the key is absent.', parent);

  // ---- Stages ------------------------------------------------------------------------------------
  html('h3', {}, 'Stages, matched by name and task (never by position)', parent);
  const stages = html('ul', { id: 'le-stages' }, null, parent);
  cmp.stages.forEach(function (s) {
    const have = [];
    s.stageOf.forEach(function (k, i) { if (k !== null) have.push(label(i) + ' stage ' + k); });
    let text = stageTitle(s) + ': ' + have.join(', ');
    if (s.present === 1) text += ' — shown alone: no other condition has a stage of this name and task';
    else if (s.missing.length) text += ' — not in ' + s.missing.map(label).join(', ');
    html('li', s.present === 1 ? { class: 'alone' } : {}, text, stages);
  });

  // ---- Curves ------------------------------------------------------------------------------------
  html('h3', {}, 'Best fitness per generation, overlaid (mean over runs, band min–max)', parent);
  const charts = html('div', { class: 'charts' }, null, parent);
  cmp.stages.forEach(function (s) {
    const series = [];
    s.stageOf.forEach(function (k, i) {
      if (k === null) return;
      const c = folders[i].stages[k].curves;
      series.push({ label: label(i), colour: colour(i), values: c.best.mean, lo: c.best.min, hi: c.best.max, x: c.x });
    });
    lib.lineChart(charts, { title: stageTitle(s) + (s.present === 1 ? ', ' + label(only(s)) + ' alone' : ''),
      series: series, width: 420 });
  });

  // ---- Strip plots -------------------------------------------------------------------------------
  html('h3', {}, 'Final re-test values: every run a dot, the median a bar, the box the quartiles', parent);
  const strips = html('div', { class: 'charts' }, null, parent);
  const plotted = {};
  cmp.rows.forEach(function (row) {
    if (/^retest\./.test(row.metric)) { stripPlot(strips, row); plotted[row.stage] = true; }
  });
  // A stage without re-tests shows its best fitness instead.
  cmp.rows.forEach(function (row) {
    if (!plotted[row.stage] && row.metric === 'best_fitness') stripPlot(strips, row);
  });

  function stripPlot(box, row) {
    const cells = row.folders;
    const L = 46, R = 10, T = 22, colW = 86, B = 24 + 13 * cells.length;
    const W = Math.max(460, L + R + colW * cells.length), H = 200 + B;
    const root = svg('svg', { width: W, height: H, class: 'chart strip', viewBox: '0 0 ' + W + ' ' + H }, box);
    let lo = Infinity, hi = -Infinity;
    cells.forEach(function (c) { c.values.forEach(function (v) { lo = Math.min(lo, v); hi = Math.max(hi, v); }); });
    if (!isFinite(lo)) { lo = 0; hi = 1; }
    if (hi - lo < 1e-9) { lo -= 0.5; hi += 0.5; }
    const pad = 0.06 * (hi - lo);
    lo -= pad; hi += pad;
    const Y = function (v) { return T + (H - T - B) * (1 - (v - lo) / (hi - lo)); };
    svgText(root, 6, 14, row.stageName + ' (' + row.task + '): ' + row.metric, { 'font-size': 11.5, 'font-weight': 600 });
    svg('rect', { x: L, y: T, width: W - L - R, height: H - T - B, fill: 'none', stroke: '#999' }, root);
    for (let k = 0; k <= 4; ++k) {
      const v = lo + (hi - lo) * k / 4;
      svg('line', { x1: L - 3, x2: W - R, y1: Y(v), y2: Y(v), stroke: '#eee' }, root);
      const digits = hi - lo < 0.1 ? 3 : hi - lo < 3 ? 2 : 1;
      svgText(root, L - 5, Y(v) + 4, v.toFixed(digits), { 'text-anchor': 'end', 'font-size': 10 });
    }
    const step = (W - L - R) / cells.length;
    cells.forEach(function (c, j) {
      const cx = L + step * (j + 0.5), col = colour(c.folder);
      if (c.n > 0) {
        svg('rect', { x: cx - 18, y: Y(c.q3), width: 36, height: Math.max(1, Y(c.q1) - Y(c.q3)), fill: col,
          'fill-opacity': 0.12, stroke: col, class: 'quartiles' }, root);
        svg('line', { x1: cx - 24, x2: cx + 24, y1: Y(c.median), y2: Y(c.median), stroke: col, 'stroke-width': 3,
          class: 'median' }, root);
      }
      // Deterministic spread (golden-ratio offsets), so equal values stay visible side by side.
      c.values.forEach(function (v, r) {
        const dx = ((r * 0.618034) % 1 - 0.5) * 30;
        const dot = svg('circle', { cx: (cx + dx).toFixed(1), cy: Y(v).toFixed(1), r: 3.2, fill: col, 'fill-opacity': 0.75,
          stroke: '#fff', 'stroke-width': 0.6, class: 'dot' }, root);
        svg('title', {}, dot).textContent = label(c.folder) + ': ' + fmt(v);
      });
      const name = label(c.folder);
      const t = svgText(root, cx, H - B + 13, name.length > 14 ? name.slice(0, 13) + '…' : name,
        { 'text-anchor': 'middle', 'font-size': 10 });
      svg('title', {}, t).textContent = name;
    });
    let ly = H - B + 28;
    cells.forEach(function (c) {
      svg('circle', { cx: L + 6, cy: ly - 4, r: 3.5, fill: colour(c.folder) }, root);
      svgText(root, L + 14, ly, label(c.folder) + ': median ' + fmt(c.median) + ' [' + fmt(c.q1) + ', ' + fmt(c.q3) +
        '], n ' + c.n + (c.folder === control ? ' (control)' : c.pHolm !== undefined ? ', p (Holm) ' + pText(c.pHolm) : ''),
        { 'font-size': 10 });
      ly += 13;
    });
  }

  // ---- Table -------------------------------------------------------------------------------------
  html('h3', {}, 'Rank tests against the control (' + label(control) + '), Holm-corrected over all ' + cmp.tests +
    ' tests', parent);
  const t = html('table', { id: 'le-tests' }, null, parent);
  const hr = html('tr', {}, null, t);
  ['stage', 'metric', 'condition', 'n', 'median [q1, q3]', 'mean', 'min', 'max', 'U', 'p', 'p (Holm)',
    'Wilcoxon vs chance: p'].forEach(function (s, i) { html('th', i < 3 ? { class: 'l' } : {}, s, hr); });
  cmp.rows.forEach(function (row) {
    row.folders.forEach(function (f, i) {
      const r = html('tr', {}, null, t);
      html('td', { class: 'l' }, i === 0 ? row.stageName + ' (' + row.task + ')' : '', r);
      html('td', { class: 'l' }, i === 0 ? row.metric : '', r);
      html('td', { class: 'l' }, label(f.folder) + (f.folder === control ? ' (control)' : ''), r);
      [f.n, fmt(f.median) + ' [' + fmt(f.q1) + ', ' + fmt(f.q3) + ']', fmt(f.mean), fmt(f.min), fmt(f.max)]
        .forEach(function (v) { html('td', {}, v, r); });
      html('td', {}, f.u === undefined ? '' : fmt(f.u, 1), r);
      html('td', {}, pText(f.p), r);
      const sig = f.pHolm !== undefined && f.pHolm !== null && f.pHolm < 0.05;
      html('td', { class: sig ? 'sig holm' : 'holm' }, pText(f.pHolm), r);
      html('td', {}, pText(f.wilcoxonP), r);
    });
  });
  html('p', { class: 'muted', id: 'le-tests-note' }, cmp.note, parent);
};
