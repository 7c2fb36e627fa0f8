// The report page: reads the JSON embedded in index.html (webview/report_data.cpp writes it,
// docs/report.md describes it) and shows one decision at a time. Every string from the data is
// inserted with textContent, never as markup. No third-party code, no network.
'use strict';

(function () {
  const scriptStart = performance.now();
  const data = JSON.parse(document.getElementById('data').textContent);
  const steps = data.steps;
  // Fields of a step record: [x, y, action_id, action_vertex, path, distances, reads, tpg_score, time]
  const X = 0, Y = 1, ACTION = 2, VERTEX = 3, PATH = 4, DISTANCES = 5, READS = 6, TIME = 8;
  const byId = (id) => document.getElementById(id);

  // ---- values and elements ------------------------------------------------------------------

  // Non-finite doubles travel as the strings "nan", "inf" and "-inf".
  function num(v) {
    if (typeof v !== 'string') return v;
    return v === 'inf' ? Infinity : v === '-inf' ? -Infinity : NaN;
  }

  // Display form of a double: integers as they are, others with 6 significant digits.
  function fmt(value) {
    const v = num(value);
    if (Number.isNaN(v)) return 'NaN';
    if (v === Infinity) return '+inf';
    if (v === -Infinity) return '-inf';
    if (Number.isInteger(v) && Math.abs(v) < 1e15) return String(v);
    return String(Number(v.toPrecision(6)));
  }

  function el(tag, text, className) {
    const e = document.createElement(tag);
    if (text !== undefined && text !== null) e.textContent = String(text);
    if (className) e.className = className;
    return e;
  }

  // A table cell showing a double; data-value keeps it exactly (JavaScript's shortest form).
  function numberCell(value) {
    const td = el('td', fmt(value));
    td.dataset.value = String(num(value));
    return td;
  }

  function row(cells) {
    const tr = document.createElement('tr');
    for (const c of cells) tr.appendChild(c instanceof Node ? c : el('td', c));
    return tr;
  }

  function replaceRows(tbody, rows) {
    tbody.replaceChildren(...rows);
  }

  function addTerm(dl, term, value) {
    dl.appendChild(el('dt', term));
    dl.appendChild(el('dd', value));
  }

  const actionLabel = (vertex) => {
    const a = data.actions[vertex];
    return a ? a[1] + ' (action ' + a[0] + ')' : 'A' + vertex;
  };
  const destinationText = (name) =>
    name.startsWith('A') ? name + ' · ' + actionLabel(Number(name.slice(1))) : name;

  // ---- summary ------------------------------------------------------------------------------

  function showSummary() {
    const s = data.summary;
    const headline = s.outcome + ' after ' + s.steps + ' steps, seed ' + s.seed +
      ', final y ' + fmt(num(s.final.y)) + ' m (goal at ' + fmt(num(s.goal_y)) + ' m)';
    document.title = 'TPG report: ' + headline;
    byId('headline').textContent = headline;
    const dl = byId('summary');
    addTerm(dl, 'agent', s.agent_origin);
    addTerm(dl, 'agent hash', s.agent_hash);
    addTerm(dl, 'agent size', s.agent_size.teams + ' teams, ' + s.agent_size.programs + ' programs, ' +
      s.agent_size.action_vertices + ' action vertices, ' + s.agent_size.roots + ' roots');
    const env = s.env;
    addTerm(dl, 'environment', env.n_trees + ' trees, ' + env.n_lidar_beams + ' beams of ' + env.lidar_range +
      ' m, ' + (env.y_static_limit < env.y_lim.max ? 'dynamic' : 'static') + ' forest');
    addTerm(dl, 'seed', s.seed);
    addTerm(dl, 'root', 'index ' + s.root + ' (' + s.root_vertex + ')');
    addTerm(dl, 'outcome', s.outcome);
    addTerm(dl, 'goal reached', s.goal_reached ? 'yes' : 'no');
    addTerm(dl, 'steps', s.steps);
    addTerm(dl, 'final y', fmt(num(s.final.y)) + ' m (goal line ' + fmt(num(s.goal_y)) + ' m)');
    addTerm(dl, 'final time', fmt(num(s.final.time)) + ' s');
    addTerm(dl, 'TPG score', fmt(num(s.tpg_score)));
    addTerm(dl, 'PPO return', fmt(num(s.ppo_return)));
    byId('provenance').textContent = JSON.stringify(s.provenance, null, 2);
    byId('env').textContent = JSON.stringify(s.env, null, 2);
  }

  // ---- graph: import, pan and zoom, path highlight ------------------------------------------

  let graphSvg = null;
  let viewBox = null, fullViewBox = null;

  function importGraph() {
    const container = byId('graph');
    const doc = new DOMParser().parseFromString(data.graph_svg, 'image/svg+xml');
    const svg = doc.documentElement;
    if (svg.nodeName !== 'svg' || doc.getElementsByTagName('parsererror').length) {
      container.appendChild(el('p', 'The graph picture could not be read.', 'missing'));
      return;
    }
    // Graphviz writes no scripts or handlers; drop any all the same before it enters the page.
    for (const bad of svg.querySelectorAll('script, foreignObject')) bad.remove();
    for (const node of [svg, ...svg.querySelectorAll('*')]) {
      for (const attr of [...node.attributes]) {
        const href = attr.localName === 'href' && !attr.value.startsWith('#');
        if (/^on/i.test(attr.name) || href) node.removeAttribute(attr.name);
      }
    }
    graphSvg = document.importNode(svg, true);
    const vb = graphSvg.viewBox.baseVal;
    fullViewBox = { x: vb.x, y: vb.y, w: vb.width, h: vb.height };
    graphSvg.removeAttribute('width');
    graphSvg.removeAttribute('height');
    container.appendChild(graphSvg);
    resetView();
    enablePanZoom(container);
  }

  function applyViewBox() {
    graphSvg.setAttribute('viewBox', [viewBox.x, viewBox.y, viewBox.w, viewBox.h].join(' '));
  }

  function resetView() {
    viewBox = Object.assign({}, fullViewBox);
    applyViewBox();
  }

  // The graph's user coordinates of a mouse position.
  function svgPoint(event) {
    const p = graphSvg.createSVGPoint();
    p.x = event.clientX;
    p.y = event.clientY;
    return p.matrixTransform(graphSvg.getScreenCTM().inverse());
  }

  function enablePanZoom(container) {
    container.addEventListener('wheel', (event) => {
      event.preventDefault();
      const factor = Math.exp(event.deltaY * 0.0015);
      const w = viewBox.w * factor;
      if (w < fullViewBox.w / 50 || w > fullViewBox.w * 4) return;
      const p = svgPoint(event);
      viewBox = { x: p.x - (p.x - viewBox.x) * factor, y: p.y - (p.y - viewBox.y) * factor,
        w: w, h: viewBox.h * factor };
      applyViewBox();
    }, { passive: false });
    let drag = null;
    container.addEventListener('pointerdown', (event) => {
      if (event.button !== 0) return;
      event.preventDefault();  // no text selection while dragging
      drag = { start: svgPoint(event), box: Object.assign({}, viewBox) };
      container.setPointerCapture(event.pointerId);
      container.classList.add('dragging');
    });
    container.addEventListener('pointermove', (event) => {
      if (!drag) return;
      // Measured against the view at the start of the drag, so the picture follows the mouse.
      viewBox = drag.box;
      applyViewBox();
      const p = svgPoint(event);
      viewBox = Object.assign({}, drag.box, { x: drag.box.x - (p.x - drag.start.x), y: drag.box.y - (p.y - drag.start.y) });
      applyViewBox();
    });
    const stop = () => { drag = null; container.classList.remove('dragging'); };
    container.addEventListener('pointerup', stop);
    container.addEventListener('pointercancel', stop);
    container.addEventListener('dblclick', resetView);
  }

  let highlighted = [];

  // The SVG ids of a decision's path: each visited team and its winning edge, then the action.
  function pathIds(k) {
    const ids = [];
    for (const [team, winner] of steps[k][PATH]) ids.push('team-' + team, 'edge-' + team + '-' + winner);
    ids.push('action-' + steps[k][VERTEX]);
    return ids;
  }

  function highlightPath(k) {
    for (const e of highlighted) e.classList.remove('highlight');
    highlighted = [];
    if (!graphSvg) return;
    for (const id of pathIds(k)) {
      const e = document.getElementById(id);
      if (e && graphSvg.contains(e)) {
        e.classList.add('highlight');
        highlighted.push(e);
      }
    }
  }

  // ---- bid tables ---------------------------------------------------------------------------

  function showBids(k) {
    const container = byId('bids');
    const path = steps[k][PATH];
    const blocks = [];
    if (path.length === 0) blocks.push(el('p', 'The root is an action vertex: no team bids.', 'missing'));
    path.forEach(([team, winner, margin, edges], depth) => {
      const block = el('div', null, 'bid-team');
      block.dataset.team = team;
      const heading = el('h3', (depth + 1) + '. T' + team + ': edge ' + winner + ' wins by ');
      const marginText = el('span', fmt(margin), 'margin');
      marginText.dataset.value = String(num(margin));
      heading.appendChild(marginText);
      block.appendChild(heading);
      const table = el('table', null, 'numbers bid-table');
      table.dataset.winner = winner;
      const head = table.createTHead().insertRow();
      for (const h of ['edge', 'program', 'raw bid', 'ranked bid', 'destination']) head.appendChild(el('th', h));
      const body = table.createTBody();
      edges.forEach(([program, raw, ranked, destination], e) => {
        const dest = el('td', destinationText(destination));
        dest.dataset.value = destination;
        const tr = row([el('td', e), el('td', 'P' + program), numberCell(raw), numberCell(ranked), dest]);
        tr.cells[1].dataset.value = String(program);
        if (e === winner) tr.className = 'winner';
        body.appendChild(tr);
      });
      block.appendChild(table);
      blocks.push(block);
    });
    container.replaceChildren(...blocks);
  }

  // ---- LiDAR --------------------------------------------------------------------------------

  function showLidar(k) {
    const canvas = byId('lidar');
    const g = canvas.getContext('2d');
    const n = data.lidar.beams, range = num(data.lidar.range);
    const distances = steps[k][DISTANCES];
    const reads = new Map(steps[k][READS].map(([beam, value]) => [beam, value]));
    const cx = canvas.width / 2, cy = canvas.height / 2, radius = canvas.width / 2 - 22;
    g.clearRect(0, 0, canvas.width, canvas.height);
    g.strokeStyle = '#ccc';
    g.beginPath();
    g.arc(cx, cy, radius, 0, 2 * Math.PI);
    g.stroke();
    g.fillStyle = '#999';
    g.font = '11px sans-serif';
    g.fillText('forward (+y)', cx + 4, 12);
    // Beam i points 360 i / n degrees counter-clockwise from +x; the canvas' y grows downward.
    for (let pass = 0; pass < 2; ++pass) {
      for (let i = 0; i < n; ++i) {
        const read = reads.has(i);
        if ((pass === 1) !== read) continue;
        const angle = 2 * Math.PI * i / n, r = radius * Math.min(distances[i] / range, 1);
        const ex = cx + r * Math.cos(angle), ey = cy - r * Math.sin(angle);
        g.strokeStyle = read ? '#d9480f' : (distances[i] < range ? '#7a9cc6' : '#e3e3e3');
        g.lineWidth = read ? 2.5 : 1;
        g.beginPath();
        g.moveTo(cx, cy);
        g.lineTo(ex, ey);
        g.stroke();
        if (read) {
          g.fillStyle = '#d9480f';
          g.fillText(String(i), cx + (radius + 10) * Math.cos(angle) - 6, cy - (radius + 10) * Math.sin(angle) + 4);
        }
      }
    }
    g.fillStyle = '#222';
    g.fillRect(cx - 3, cy - 6, 6, 12);
    const rows = steps[k][READS].map(([beam, value]) => row([el('td', beam), el('td', fmt(distances[beam])), numberCell(value)]));
    if (rows.length === 0) rows.push(row([el('td', 'no beam read', 'missing')]));
    replaceRows(byId('reads').tBodies[0], rows);
  }

  // ---- attribution and thresholds -----------------------------------------------------------

  const explanations = new Map(data.attribution.steps.map((e) => [e.step, e]));
  const explainedSteps = [...explanations.keys()];

  function crossingText(crossing, side) {
    if (!crossing) return side === 'lower' ? 'none down to 0' : 'none up to 1';
    const [threshold, , , vertex] = crossing;
    return (side === 'lower' ? '≤ ' : '≥ ') + fmt(threshold) + ' → ' + actionLabel(vertex);
  }

  function showAttribution(k) {
    const status = byId('attribution-status');
    const tbody = byId('attribution').tBodies[0];
    const e = explanations.get(k);
    status.replaceChildren();
    if (!e) {
      let nearest = explainedSteps[0];
      for (const s of explainedSteps) if (Math.abs(s - k) < Math.abs(nearest - k)) nearest = s;
      status.appendChild(el('span', 'No precomputed attribution for step ' + k + ': this report explains ' +
        explainedSteps.length + ' of the ' + steps.length + ' steps (the most fragile decisions and evenly ' +
        'spaced ones; see --explain-steps). ', 'missing'));
      if (nearest !== undefined) {
        const jump = el('button', 'Go to step ' + nearest);
        jump.type = 'button';
        jump.addEventListener('click', () => setStep(nearest));
        status.appendChild(jump);
      }
      replaceRows(tbody, []);
      return;
    }
    status.textContent = (e.exact ? 'Exact Shapley values' : 'Shapley values sampled over ' + e.permutations +
      ' permutations') + ' of v over ' + e.beams.length + ' read beams: v(observation) = ' + fmt(e.value_all) +
      ', v(read beams at ' + fmt(data.attribution.baseline) + ') = ' + fmt(e.value_baseline) + '. Unread beams: 0.';
    const thresholds = new Map(e.thresholds.map(([beam, lower, upper]) => [beam, [lower, upper]]));
    let largest = 0;
    for (const b of e.beams) largest = Math.max(largest, Math.abs(num(b[2])) || 0);
    replaceRows(tbody, e.beams.map(([beam, value, shapley]) => {
      const bar = el('span', null, 'bar ' + (num(shapley) >= 0 ? 'positive' : 'negative'));
      bar.style.width = (largest > 0 ? Math.round(80 * Math.abs(num(shapley)) / largest) : 0) + 'px';
      const barCell = el('td');
      barCell.appendChild(bar);
      const [lower, upper] = thresholds.get(beam) || [null, null];
      return row([el('td', beam), numberCell(value), numberCell(shapley), barCell,
        el('td', crossingText(lower, 'lower')), el('td', crossingText(upper, 'upper'))]);
    }));
  }

  // ---- trajectory ---------------------------------------------------------------------------

  const image = data.image;
  const toImage = (x, y) => [(x - num(image.min[0])) / (num(image.max[0]) - num(image.min[0])),
    (num(image.max[1]) - y) / (num(image.max[1]) - num(image.min[1]))];

  function showPosition(k) {
    const [u, v] = toImage(steps[k][X], steps[k][Y]);
    const marker = byId('position-marker');
    marker.style.left = (100 * u) + '%';
    marker.style.top = (100 * v) + '%';
  }

  function setUpTrajectory() {
    const img = byId('trajectory-image');
    img.src = image.file;
    img.width = image.width;
    img.height = image.height;
    byId('trajectory').addEventListener('click', (event) => {
      const rect = img.getBoundingClientRect();
      const u = (event.clientX - rect.left) / rect.width, v = (event.clientY - rect.top) / rect.height;
      let best = 0, bestDistance = Infinity;
      steps.forEach((s, k) => {
        const [su, sv] = toImage(s[X], s[Y]);
        const d = (su - u) * (su - u) + (sv - v) * (sv - v);
        if (d < bestDistance) { bestDistance = d; best = k; }
      });
      setStep(best);
    });
  }

  // ---- fragile decisions and usage statistics -----------------------------------------------

  function showFragile() {
    const list = byId('fragile');
    if (data.fragile.length === 0) list.appendChild(el('li', 'no decision with a margin', 'missing'));
    for (const [step, margin, team] of data.fragile) {
      const item = el('li');
      item.dataset.step = step;
      const button = el('button', 'step ' + step + ': margin ' + fmt(margin) + ' at T' + team + ', ' +
        actionLabel(steps[step][VERTEX]));
      button.type = 'button';
      button.addEventListener('click', () => setStep(step));
      item.appendChild(button);
      list.appendChild(item);
    }
  }

  function showStats() {
    const s = data.stats;
    const dl = byId('stats-summary');
    addTerm(dl, 'seeds', s.seeds[0] === s.seeds[1] ? String(s.seeds[0]) : s.seeds[0] + '..' + s.seeds[1]);
    addTerm(dl, 'episodes', s.episodes + ' (' + Object.entries(s.outcomes).map(([o, n]) => n + ' ' + o).join(', ') + ')');
    addTerm(dl, 'decisions', s.decisions);
    addTerm(dl, 'teams', s.reachable_teams + ' reachable, ' + s.never_visited_teams.length + ' never visited');
    addTerm(dl, 'edges never winning', s.never_winning_edges);
    const lengths = s.path_length_histogram.map((n, len) => [len, n]).filter(([, n]) => n > 0);
    addTerm(dl, 'path lengths', lengths.map(([len, n]) => len + ': ' + n).join(', '));

    const teams = s.team_visits.map((visits, team) => [team, visits]).filter(([, v]) => v > 0)
      .sort((a, b) => b[1] - a[1] || a[0] - b[0]).slice(0, 10);
    replaceRows(byId('stats-teams').tBodies[0], teams.map(([team, visits]) =>
      row([el('td', 'T' + team), el('td', visits), el('td', fmt(visits / Math.max(s.decisions, 1)))])));

    replaceRows(byId('stats-margins').tBodies[0], [['team visits', s.visit_margin], ['decisions (smallest)', s.decision_margin]]
      .map(([name, d]) => row([el('th', name), ...d.quantiles.map(numberCell)])));

    const canvas = byId('stats-beams');
    const g = canvas.getContext('2d');
    const reads = s.beam_reads_by_execution;
    const most = Math.max(1, ...reads);
    const w = canvas.width / Math.max(reads.length, 1);
    g.fillStyle = '#1c5fb8';
    reads.forEach((n, b) => {
      const h = (canvas.height - 14) * n / most;
      g.fillRect(b * w, canvas.height - 14 - h, Math.max(w - 1, 1), h);
    });
    g.fillStyle = '#666';
    g.font = '10px sans-serif';
    for (let b = 0; b < reads.length; b += 18) g.fillText(String(b), b * w, canvas.height - 2);
  }

  // ---- timeline strip: certified radius per step, critical steps, point of no return ---------
  // Drawn from data.timeline (webview/report_timeline.cpp) above the slider; a click on a mark
  // selects its step, a click elsewhere the step under the pointer.

  const timeline = data.timeline || { radius: null, whatif: null };
  const STRIP_W = 1000, STRIP_H = 56, BAR_TOP = 16, RADIUS_FLOOR = 1e-4;  // m, the scale's bottom
  let stripCursor = null;

  function svgElement(tag, attributes, className) {
    const e = document.createElementNS('http://www.w3.org/2000/svg', tag);
    for (const [name, value] of Object.entries(attributes)) e.setAttribute(name, String(value));
    if (className) e.setAttribute('class', className);
    return e;
  }

  const stripX = (k) => (k + 0.5) * STRIP_W / Math.max(steps.length, 1);

  // Bar height of a radius: log scale from RADIUS_FLOOR to the LiDAR range; inf fills the band.
  function radiusHeight(r) {
    const range = num(timeline.range);
    if (r === Infinity) return STRIP_H - BAR_TOP;
    if (!(r > 0)) return 0;
    const f = (Math.log10(r) - Math.log10(RADIUS_FLOOR)) / (Math.log10(range) - Math.log10(RADIUS_FLOOR));
    return Math.max(1, Math.min(1, f) * (STRIP_H - BAR_TOP));
  }

  function radiusText(k) {
    if (!timeline.radius) return 'no certified radii in this report';
    const r = num(timeline.radius[k]);
    return r === Infinity ? 'certified for any reading of the read beams' : 'certified radius ' + fmt(r) + ' m';
  }

  function setUpTimelineStrip() {
    const container = byId('timeline-strip');
    const svg = svgElement('svg', { viewBox: '0 0 ' + STRIP_W + ' ' + STRIP_H, preserveAspectRatio: 'none',
      role: 'img', 'aria-label': 'timeline of the episode' });
    svg.appendChild(svgElement('rect', { x: 0, y: 0, width: STRIP_W, height: STRIP_H }, 'strip-background'));
    const n = Math.max(steps.length, 1), w = STRIP_W / n;
    if (timeline.radius) {
      // One path per kind of bar keeps the page light for 1200 steps.
      const paths = { finite: '', unbounded: '', zero: '' };
      timeline.radius.forEach((value, k) => {
        const r = num(value), x = k * w;
        if (r === 0) paths.zero += 'M' + x + ' ' + (STRIP_H - 3) + 'h' + w + 'v3h' + (-w) + 'z';
        else {
          const h = radiusHeight(r);
          paths[r === Infinity ? 'unbounded' : 'finite'] += 'M' + x + ' ' + (STRIP_H - h) + 'h' + w + 'v' + h + 'h' + (-w) + 'z';
        }
      });
      for (const [kind, d] of Object.entries(paths)) if (d) svg.appendChild(svgElement('path', { d: d }, 'radius ' + kind));
    }
    const rollouts = timeline.whatif;
    if (rollouts) {
      // Importance as a band along the top, darker where the choice mattered more.
      let most = 0;
      for (const v of rollouts.importance) most = Math.max(most, num(v));
      rollouts.importance.forEach((v, i) => {
        if (!(num(v) > 0)) return;
        svg.appendChild(svgElement('rect', { x: (rollouts.first_step + i) * w, y: 0, width: w, height: 5,
          opacity: (0.25 + 0.75 * num(v) / most).toFixed(3) }, 'importance'));
      });
      // The point of no return and the last rescue first, so the critical marks stay on top.
      const p = rollouts.point_of_no_return;
      if (p && p.step !== null) {
        const x = stripX(p.step) - w / 2;
        const mark = svgElement('rect', { x: x - 2, y: 0, width: 4, height: STRIP_H }, 'mark pnr');
        mark.dataset.step = p.step;
        svg.appendChild(mark);
      }
      if (p && p.last_rescue_step !== null) {
        const mark = svgElement('circle', { cx: stripX(p.last_rescue_step), cy: 10, r: 4 }, 'mark rescue');
        mark.dataset.step = p.last_rescue_step;
        svg.appendChild(mark);
      }
      for (const [step] of rollouts.critical) {
        const x = stripX(step);
        const mark = svgElement('polygon', { points: (x - 6) + ',5 ' + (x + 6) + ',5 ' + x + ',15' }, 'mark critical');
        mark.dataset.step = step;
        svg.appendChild(mark);
      }
    }
    stripCursor = svgElement('rect', { x: 0, y: 0, width: Math.max(w, 2), height: STRIP_H }, 'cursor');
    svg.appendChild(stripCursor);
    svg.addEventListener('click', (event) => {
      const target = event.target.closest('[data-step]');
      if (target) { setStep(Number(target.dataset.step)); return; }
      const rect = svg.getBoundingClientRect();
      setStep(Math.floor((event.clientX - rect.left) / rect.width * steps.length));
    });
    container.appendChild(svg);
  }

  // The caption says what the marks mean and what the current step's values are.
  function showTimelineStrip(k) {
    if (stripCursor) {
      const w = STRIP_W / Math.max(steps.length, 1);
      stripCursor.setAttribute('x', String(Math.max(0, k * w - Math.max(0, 2 - w) / 2)));
    }
    const caption = byId('timeline-strip-caption');
    const parts = ['Step ' + k + ': ' + radiusText(k) + '.'];
    const rollouts = timeline.whatif;
    if (rollouts) {
      const i = k - rollouts.first_step;
      if (i >= 0 && i < rollouts.importance.length) parts.push('Importance ' + fmt(rollouts.importance[i]) + '.');
      const p = rollouts.point_of_no_return;
      if (p && p.step !== null) parts.push('Point of no return: step ' + p.step + (p.at_or_before ? ' or earlier' : '') +
        ' (red bar): from it on no single other action avoids the collision' +
        (p.last_rescue_step !== null ? '; the last rescue (circle) was step ' + p.last_rescue_step + ', ' + p.rescue_label : '') + '.');
      else if (p && p.last_step_rescuable) parts.push('No point of no return: even the last decision could avoid the collision.');
      parts.push('Triangles: the ' + rollouts.critical.length + ' most critical steps (whatif, hold ' + rollouts.hold + ').');
    } else {
      parts.push('No counterfactual rollouts in this report (report --whatif on).');
    }
    parts.push('Bars: certified radius on a log scale from ' + RADIUS_FLOOR + ' m to the range; full height: any reading.');
    caption.textContent = parts.join(' ');
  }

  // ---- the selected step --------------------------------------------------------------------

  const slider = byId('step-slider');
  let current = -1;

  function setStep(k, updateAddress = true) {
    if (!Number.isInteger(k) || steps.length === 0) return;
    k = Math.max(0, Math.min(steps.length - 1, k));
    if (k === current) return;
    current = k;
    slider.value = String(k);
    const s = steps[k];
    byId('step-number').textContent = k + ' of ' + (steps.length - 1);
    byId('step-state').textContent = 't = ' + fmt(s[TIME]) + ' s, (' + fmt(s[X]) + ', ' + fmt(s[Y]) + ') m → ' +
      actionLabel(s[VERTEX]);
    highlightPath(k);
    showBids(k);
    showLidar(k);
    showAttribution(k);
    showPosition(k);
    showTimelineStrip(k);
    for (const item of byId('fragile').children) item.classList.toggle('current', Number(item.dataset.step) === k);
    if (updateAddress) history.replaceState(null, '', '#step=' + k);
  }

  function stepFromAddress() {
    const match = /^#step=(\d+)$/.exec(location.hash);
    return match ? Number(match[1]) : null;
  }

  function setUpTimeline() {
    slider.max = String(Math.max(steps.length - 1, 0));
    slider.addEventListener('input', () => setStep(Number(slider.value)));
    byId('step-prev').addEventListener('click', () => setStep(current - 1));
    byId('step-next').addEventListener('click', () => setStep(current + 1));
    const moves = { ArrowLeft: -1, ArrowRight: 1, ArrowDown: -1, ArrowUp: 1, PageDown: -10, PageUp: 10 };
    document.addEventListener('keydown', (event) => {
      if (event.altKey || event.ctrlKey || event.metaKey) return;
      if (event.key in moves) setStep(current + moves[event.key]);
      else if (event.key === 'Home') setStep(0);
      else if (event.key === 'End') setStep(steps.length - 1);
      else return;
      event.preventDefault();  // the slider would move a second time
    });
    window.addEventListener('hashchange', () => {
      const k = stepFromAddress();
      if (k !== null) setStep(k, false);
    });
  }

  showSummary();
  importGraph();
  setUpTrajectory();
  showFragile();
  showStats();
  byId('attribution-quantity').textContent = 'Attributed quantity: ' + data.attribution.quantity;
  byId('attribution-unread').textContent = 'Beams not read: ' + data.attribution.unread;
  setUpTimelineStrip();
  setUpTimeline();
  if (steps.length === 0) byId('step-state').textContent = 'the episode has no decision';
  const first = stepFromAddress();
  setStep(first !== null ? first : 0, false);
  // Tests and scripts: the page is ready, and this is how to move it.
  window.tpgxReport = { setStep: (k) => setStep(k), step: () => current, format: fmt, scriptStart, readyAt: performance.now() };
  document.body.dataset.ready = 'true';
})();
