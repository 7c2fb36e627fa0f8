// The report page: reads the JSON embedded in index.html (webview/report_data.cpp writes it,
// docs/report.md describes it, version 2) and shows one decision at a time, the answer first.
// Every string from the data is inserted with textContent, never as markup. No third-party
// code, no network.
'use strict';

(function () {
  const scriptStart = performance.now();
  const data = JSON.parse(document.getElementById('data').textContent);
  const byId = (id) => document.getElementById(id);
  const isTpg = data.kind === 'tpg';
  const fromEpisode = data.source === 'episode';

  // ---- values and elements ------------------------------------------------------------------

  // Non-finite doubles travel as the strings "nan", "inf" and "-inf".
  function num(v) {
    if (typeof v !== 'string') return v;
    return v === 'inf' ? Infinity : v === '-inf' ? -Infinity : NaN;
  }

  // Base64 of little-endian float64 / float32 values, or bytes (report_data.cpp packs them).
  function unpackBytes(text) {
    const raw = atob(text || '');
    const bytes = new Uint8Array(raw.length);
    for (let i = 0; i < raw.length; ++i) bytes[i] = raw.charCodeAt(i);
    return bytes;
  }
  function unpackDoubles(text) {
    const bytes = unpackBytes(text), view = new DataView(bytes.buffer);
    const out = new Float64Array(bytes.length / 8);
    for (let i = 0; i < out.length; ++i) out[i] = view.getFloat64(8 * i, true);
    return out;
  }
  function unpackFloats(text) {
    const bytes = unpackBytes(text), view = new DataView(bytes.buffer);
    const out = new Float32Array(bytes.length / 4);
    for (let i = 0; i < out.length; ++i) out[i] = view.getFloat32(4 * i, true);
    return out;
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
  const short = (v) => (Number.isFinite(v) ? String(Number(v.toPrecision(3))) : fmt(v));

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

  function addTerm(dl, term, value) {
    dl.appendChild(el('dt', term));
    dl.appendChild(el('dd', value));
  }

  function hide(id, why) {
    const section = byId(id);
    section.replaceChildren(el('h2', section.querySelector('h2') ? section.querySelector('h2').textContent : ''),
      el('p', why, 'missing'));
    section.classList.add('left-out');
  }

  const names = data.names;
  const inputLabel = (i) => names.prefix + i + (names.directions.length ? ' (' + names.directions[i] + ')' : '');

  const actionLabel = (vertex) => {
    const a = data.actions[vertex];
    if (!a) return 'A' + vertex;
    return a[1] ? a[1] + ' (action ' + a[0] + ')' : 'action ' + a[0];
  };
  const actionIdLabel = (id) => {
    for (const a of data.actions) if (a[0] === id) return a[1] ? a[1] + ' (action ' + id + ')' : 'action ' + id;
    return 'action ' + id;
  };
  const destinationText = (name) =>
    name.startsWith('A') ? name + ' · ' + actionLabel(Number(name.slice(1))) : name;

  // ---- the steps, decoded on demand -----------------------------------------------------------

  const columns = data.steps;
  const stepCount = columns.count;
  const teams = data.teams || {};
  const programs = data.programs || {};
  const distanceBytes = fromEpisode ? unpackBytes(columns.distances) : new Uint8Array(0);
  const beamCount = data.lidar ? data.lidar.beams : names.directions.length;
  // Inputs of the agent: the beams, or twice as many when it also reads the previous scan.
  const inputCount = data.lidar && data.lidar.inputs ? data.lidar.inputs : beamCount;
  // Bids (report_data.cpp): a dictionary of distinct (program, bid) values, and per step, for the
  // first edge of each program that reads a beam, an index into it; programs that read no beam
  // bid the constant of the programs table.
  const bidValues = isTpg ? unpackDoubles(columns.bid_values) : new Float64Array(0);
  const bidIndex = (() => {
    if (!isTpg) return [];
    const bytes = unpackBytes(columns.bid_index), view = new DataView(bytes.buffer);
    const width = columns.bid_index_bytes, out = new Uint32Array(bytes.length / width);
    for (let i = 0; i < out.length; ++i) out[i] = width === 2 ? view.getUint16(2 * i, true) : view.getUint32(4 * i, true);
    return out;
  })();
  const readOnes = isTpg ? unpackBytes(columns.read_ones) : new Uint8Array(0);
  const readValues = isTpg ? unpackDoubles(columns.reads) : new Float64Array(0);
  const isOne = (i) => (readOnes[i >> 3] >> (i & 7)) & 1;
  const constantBid = (program) => programs[program][3];

  // The read beams of a decision: the union of the read sets of every program of every visited
  // team's edges (a program runs for each edge that carries it), ascending.
  function readBeamsOf(path) {
    const set = new Set();
    for (let v = 0; v < path.length; v += 2)
      for (const [program] of teams[path[v]]) for (const b of programs[program][1]) set.add(b);
    return [...set].sort((a, b) => a - b);
  }

  // Where each step starts in the packed arrays: bid indices, read beams, read values not 1.0.
  const indexStart = new Array(stepCount + 1).fill(0), readStart = new Array(stepCount + 1).fill(0);
  const valueStart = new Array(stepCount + 1).fill(0);
  if (isTpg) {
    for (let k = 0; k < stepCount; ++k) {
      const path = columns.paths[k];
      const seen = new Set();
      for (let v = 0; v < path.length; v += 2)
        for (const [program] of teams[path[v]])
          if (constantBid(program) === null) seen.add(program);
      indexStart[k + 1] = indexStart[k] + seen.size;
      const beams = readBeamsOf(path).length;
      readStart[k + 1] = readStart[k] + beams;
      let ones = 0;
      for (let i = readStart[k]; i < readStart[k + 1]; ++i) ones += isOne(i);
      valueStart[k + 1] = valueStart[k] + beams - ones;
    }
  }

  // The margin between the winner's ranked bid and the runner-up's, as explain/ computes it.
  function marginOf(ranked) {
    let best = -Infinity, second = -Infinity;
    for (const r of ranked) {
      if (r >= best) { second = best; best = r; } else if (r > second) second = r;
    }
    return ranked.length < 2 ? Infinity : best === second ? 0 : best - second;
  }

  const stepCache = new Map();
  function step(k) {
    if (stepCache.has(k)) return stepCache.get(k);
    const s = { vertex: columns.vertex[k], path: [], reads: [] };
    if (fromEpisode) {
      s.x = columns.x[k];
      s.y = columns.y[k];
      s.time = columns.time[k];
      const range = num(data.lidar.range);
      s.distances = Array.from(distanceBytes.subarray(k * beamCount, (k + 1) * beamCount), (b) => b / 255 * range);
    }
    if (isTpg) {
      const path = columns.paths[k];
      const bidOf = new Map();
      let next = indexStart[k];
      for (let v = 0; v < path.length; v += 2) {
        const edges = teams[path[v]].map(([program, destination]) => {
          let raw;
          if (constantBid(program) !== null) raw = num(constantBid(program));
          else if (bidOf.has(program)) raw = bidOf.get(program);
          else { raw = bidValues[bidIndex[next++]]; bidOf.set(program, raw); }
          return { program, raw, ranked: Number.isNaN(raw) ? -Infinity : raw, destination };
        });
        s.path.push({ team: path[v], winner: path[v + 1], edges, margin: marginOf(edges.map((e) => e.ranked)) });
      }
      let value = valueStart[k];
      s.reads = readBeamsOf(path).map((b, i) => [b, isOne(readStart[k] + i) ? 1 : readValues[value++]]);
    }
    stepCache.set(k, s);
    return s;
  }

  // ---- formulas: exact text in the data, constants rounded on screen ------------------------

  const tokenPattern = /[A-Za-z_][A-Za-z_0-9]*|-?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?|\s+|./g;
  function formulaElement(exactText, values) {
    const code = el('code', null, 'formula');
    for (const part of exactText.split('; ')) {
      const line = el('span', null, 'formula-line');
      for (const token of part.match(tokenPattern) || []) {
        if (/^-?(?:\d|\.\d)/.test(token)) {
          const n = el('span', String(Number(Number(token).toPrecision(4))), 'constant');
          n.title = token;
          line.appendChild(n);
        } else if (token.startsWith(names.prefix) && /^\d+$/.test(token.slice(names.prefix.length))) {
          const i = Number(token.slice(names.prefix.length));
          const n = el('span', token, 'input');
          n.title = inputLabel(i) + (values && values.has(i) ? ' = ' + fmt(values.get(i)) : '');
          line.appendChild(n);
        } else {
          line.appendChild(document.createTextNode(token));
        }
      }
      code.appendChild(line);
    }
    return code;
  }

  // ---- summary and notes --------------------------------------------------------------------

  function showSummary() {
    const s = data.summary;
    const who = isTpg ? 'TPG' : 'PPO';
    let headline;
    if (fromEpisode) {
      headline = s.outcome + ' after ' + s.steps + ' steps, seed ' + s.seed + ', final y ' +
        fmt(num(s.final.y)) + ' m (goal at ' + fmt(num(s.goal_y)) + ' m)';
    } else {
      headline = s.steps + ' recorded observations, root ' + s.root;
    }
    byId('title').textContent = who + ' decision report';
    document.title = who + ' report: ' + headline;
    byId('headline').textContent = headline;
    const dl = byId('summary');
    addTerm(dl, isTpg ? 'agent' : 'PPO model', s.agent_origin);
    addTerm(dl, isTpg ? 'agent hash' : 'model hash', s.agent_hash);
    if (s.agent_size) addTerm(dl, 'agent size', s.agent_size.teams + ' teams, ' + s.agent_size.programs + ' programs, ' +
      s.agent_size.action_vertices + ' action vertices, ' + s.agent_size.roots + ' roots');
    if (fromEpisode) {
      const env = s.env;
      addTerm(dl, 'environment', env.n_trees + ' trees, ' + env.n_lidar_beams + ' beams of ' + env.lidar_range +
        ' m, ' + (env.y_static_limit < env.y_lim.max ? 'dynamic' : 'static') + ' forest');
      addTerm(dl, 'seed', s.seed);
      if (isTpg) addTerm(dl, 'root', 'index ' + s.root + ' (' + s.root_vertex + ')');
      addTerm(dl, 'outcome', s.outcome);
      addTerm(dl, 'goal reached', s.goal_reached ? 'yes' : 'no');
      addTerm(dl, 'steps', s.steps);
      addTerm(dl, 'final y', fmt(num(s.final.y)) + ' m (goal line ' + fmt(num(s.goal_y)) + ' m)');
      addTerm(dl, 'final time', fmt(num(s.final.time)) + ' s');
      addTerm(dl, 'TPG score', fmt(num(s.tpg_score)));
      addTerm(dl, 'PPO return', fmt(num(s.ppo_return)));
      byId('env').textContent = JSON.stringify(s.env, null, 2);
    } else {
      addTerm(dl, 'rows', s.steps);
      addTerm(dl, 'root', 'index ' + s.root + ' (' + s.root_vertex + ')');
      byId('env').textContent = 'no environment: recorded observations';
    }
    byId('provenance').textContent = JSON.stringify(s.provenance, null, 2);
    const notes = byId('notes');
    for (const note of data.notes) notes.appendChild(el('li', note));
  }

  // ---- graph: import, pan and zoom, path highlight ------------------------------------------

  let graphSvg = null;
  let viewBox = null, fullViewBox = null;
  let showingWhole = false;

  // An SVG document from the data, cleared of anything active before it enters the page.
  function importSvg(text) {
    const doc = new DOMParser().parseFromString(text, 'image/svg+xml');
    const svg = doc.documentElement;
    if (svg.nodeName !== 'svg' || doc.getElementsByTagName('parsererror').length) return null;
    // Graphviz and render/ write no scripts or handlers; drop any all the same.
    for (const bad of svg.querySelectorAll('script, foreignObject')) bad.remove();
    for (const node of [svg, ...svg.querySelectorAll('*')]) {
      for (const attr of [...node.attributes]) {
        const href = attr.localName === 'href' && !attr.value.startsWith('#');
        if (/^on/i.test(attr.name) || href) node.removeAttribute(attr.name);
      }
    }
    return document.importNode(svg, true);
  }

  function showGraph(whole) {
    const container = byId('graph');
    showingWhole = whole;
    const svg = importSvg(whole ? data.graph.whole : data.graph.default);
    container.replaceChildren();
    graphSvg = svg;
    if (!svg) {
      container.appendChild(el('p', 'The graph picture could not be read.', 'missing'));
      return;
    }
    const vb = svg.viewBox.baseVal;
    fullViewBox = { x: vb.x, y: vb.y, w: vb.width, h: vb.height };
    svg.removeAttribute('width');
    svg.removeAttribute('height');
    container.appendChild(svg);
    container.dataset.graph = whole ? 'whole' : 'default';
    container.dataset.teams = String(whole ? data.graph.whole_teams : data.graph.default_teams);
    byId('graph-kind').textContent = whole
      ? 'The whole graph the root reaches: ' + data.graph.whole_teams + ' teams.'
      : 'Shown: ' + data.graph.default_kind + ', ' + data.graph.default_teams + ' teams.';
    byId('graph-toggle').textContent = whole
      ? 'Show only what decided the episode (' + data.graph.default_teams + ' teams)'
      : 'Show the whole graph (' + data.graph.whole_teams + ' teams)';
    resetView();
    if (current >= 0) highlightPath(current);
  }

  function setUpGraph() {
    if (!data.graph) {
      hide('graph-section', isTpg ? 'No graph.' : 'A PPO model has no graph: it is one neural network.');
      return;
    }
    showGraph(false);
    byId('graph-toggle').addEventListener('click', () => showGraph(!showingWhole));
    enablePanZoom(byId('graph'));
  }

  function applyViewBox() {
    graphSvg.setAttribute('viewBox', [viewBox.x, viewBox.y, viewBox.w, viewBox.h].join(' '));
  }

  function resetView() {
    if (!graphSvg) return;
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
      if (!graphSvg) return;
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
      if (event.button !== 0 || !graphSvg) return;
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
    for (const v of step(k).path) ids.push('team-' + v.team, 'edge-' + v.team + '-' + v.winner);
    ids.push('action-' + step(k).vertex);
    return ids;
  }

  function highlightPath(k) {
    for (const e of highlighted) e.classList.remove('highlight');
    highlighted = [];
    if (!graphSvg || !isTpg) return;
    for (const id of pathIds(k)) {
      const e = document.getElementById(id);
      if (e && graphSvg.contains(e)) {
        e.classList.add('highlight');
        highlighted.push(e);
      }
    }
  }

  // ---- the answer ---------------------------------------------------------------------------

  const answers = new Map(data.answers.map(([k, text]) => [k, text]));
  const ppoAnswers = data.ppo ? new Map(data.ppo.answers.map(([k, text]) => [k, text])) : new Map();

  function showAnswer(k) {
    const box = byId('answer');
    const text = isTpg ? answers.get(k) : ppoAnswers.get(k);
    box.replaceChildren();
    if (text) {
      box.appendChild(el('p', text, 'answer-text'));
    } else {
      box.appendChild(el('p', 'No answer was precomputed for step ' + k + ' (see the attribution below).', 'missing'));
    }
    const ppoBox = byId('ppo-answer');
    if (isTpg && data.ppo) {
      ppoBox.hidden = false;
      const same = data.ppo.actions[k] === step(k).vertexActionId;
      ppoBox.replaceChildren(el('h3', 'PPO (' + data.ppo.origin + ') on the same observation' +
        (same ? ': the same action' : ': another action')), el('p', ppoAnswers.get(k) || 'not computed', 'answer-text'));
    }
  }

  // ---- bid tables with formulas ---------------------------------------------------------------

  function showBids(k) {
    const container = byId('bids');
    const s = step(k);
    const blocks = [];
    if (s.path.length === 0) blocks.push(el('p', 'The root is an action vertex: no team bids.', 'missing'));
    const values = new Map(s.reads);
    s.path.forEach(({ team, winner, margin, edges }, depth) => {
      const block = el('div', null, 'bid-team');
      block.dataset.team = team;
      const heading = el('h3', (depth + 1) + '. T' + team + ': edge ' + winner + ' wins by ');
      const marginText = el('span', fmt(margin), 'margin');
      marginText.dataset.value = String(margin);
      heading.appendChild(marginText);
      block.appendChild(heading);
      const table = el('table', null, 'numbers bid-table');
      table.dataset.winner = winner;
      const head = table.createTHead().insertRow();
      for (const h of ['edge', 'program', 'raw bid', 'ranked bid', 'destination', 'bid as a formula']) head.appendChild(el('th', h));
      const body = table.createTBody();
      edges.forEach(({ program, raw, ranked, destination }, e) => {
        const dest = el('td', destinationText(destination));
        dest.dataset.value = destination;
        const formula = el('td', null, 'formula-cell');
        formula.appendChild(formulaElement(programs[program][2], values));
        const tr = row([el('td', e), el('td', 'P' + program), numberCell(raw), numberCell(ranked), dest, formula]);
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
    const s = step(k);
    const distances = s.distances;
    const reads = new Map(s.reads);
    const cx = canvas.width / 2, cy = canvas.height / 2, radius = canvas.width / 2 - 22;
    g.clearRect(0, 0, canvas.width, canvas.height);
    g.strokeStyle = '#ccc';
    g.beginPath();
    g.arc(cx, cy, radius, 0, 2 * Math.PI);
    g.stroke();
    g.fillStyle = '#999';
    g.font = '11px sans-serif';
    g.fillText('forward (+y)', cx + 4, 12);
    // Beam i points 360 i / n degrees counter-clockwise from +x, or fan_degrees i / (n - 1) for
    // a fan narrower than a turn (the corridor's); the canvas' y grows downward.
    const fan = data.lidar.fan_degrees ? num(data.lidar.fan_degrees) * Math.PI / 180 : 0;
    const beamAngle = fan && n > 1 ? fan / (n - 1) : 2 * Math.PI / n;
    for (let pass = 0; pass < 2; ++pass) {
      for (let i = 0; i < n; ++i) {
        const read = reads.has(i);
        if ((pass === 1) !== read) continue;
        const angle = beamAngle * i, r = radius * Math.min(distances[i] / range, 1);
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
    // The read values are exact; their distances are value * range.
    const rows = s.reads.map(([beam, value]) => row([el('td', inputLabel(beam)), el('td', short(value * range)), numberCell(value)]));
    if (rows.length === 0 && isTpg) rows.push(row([el('td', 'no beam read', 'missing')]));
    byId('reads').tBodies[0].replaceChildren(...rows);
  }

  // ---- attribution and thresholds -----------------------------------------------------------

  const explanations = new Map(isTpg ? data.attribution.steps.map((e) => [e.step, e]) : []);
  const explainedSteps = [...explanations.keys()];

  function crossingText(crossing, side) {
    if (!crossing) return side === 'lower' ? 'none down to 0' : 'none up to 1';
    return (side === 'lower' ? '≤ ' : '≥ ') + fmt(crossing[0]) + ' → ' + actionLabel(crossing[1]);
  }

  function nearestExplained(k, keys) {
    let nearest = keys[0];
    for (const s of keys) if (Math.abs(s - k) < Math.abs(nearest - k)) nearest = s;
    return nearest;
  }

  function notPrecomputed(status, k, keys, what) {
    const nearest = nearestExplained(k, keys);
    status.appendChild(el('span', 'No precomputed ' + what + ' for step ' + k + ': this report explains ' +
      keys.length + ' of the ' + stepCount + ' steps (the most fragile decisions and evenly ' +
      'spaced ones; see --explain-steps). ', 'missing'));
    if (nearest !== undefined) {
      const jump = el('button', 'Go to step ' + nearest);
      jump.type = 'button';
      jump.addEventListener('click', () => setStep(nearest));
      status.appendChild(jump);
    }
  }

  function bar(value, largest) {
    const b = el('span', null, 'bar ' + (value >= 0 ? 'positive' : 'negative'));
    b.style.width = (largest > 0 ? Math.round(80 * Math.abs(value) / largest) : 0) + 'px';
    const cell = el('td');
    cell.appendChild(b);
    return cell;
  }

  function showAttribution(k) {
    const status = byId('attribution-status');
    const tbody = byId('attribution').tBodies[0];
    const e = explanations.get(k);
    status.replaceChildren();
    if (!e) {
      notPrecomputed(status, k, explainedSteps, 'attribution');
      tbody.replaceChildren();
      return;
    }
    const reads = step(k).reads;
    // Shapley values come for the players only: the read beams not at the baseline (the others
    // have exactly 0); crossings as [read beam index, side, new action vertex] with thresholds.
    const packed = unpackDoubles(e.shapley), thresholds = unpackDoubles(e.thresholds);
    const baseline = num(data.attribution.baseline);
    let player = 0;
    const shapley = reads.map(([, value]) => (value === baseline ? 0 : packed[player++]));
    const crossings = reads.map(() => [null, null]);
    e.crossings.forEach(([i, side, vertex], c) => { crossings[i][side] = [thresholds[c], vertex]; });
    status.textContent = (e.exact ? 'Exact Shapley values' : 'Shapley values sampled over ' + e.permutations +
      ' permutations') + ' of v over ' + reads.length + ' read beams: v(observation) = ' + fmt(e.value_all) +
      ', v(read beams at ' + fmt(data.attribution.baseline) + ') = ' + fmt(e.value_baseline) + '. Unread beams: 0.';
    let largest = 0;
    for (const v of shapley) largest = Math.max(largest, Math.abs(v) || 0);
    tbody.replaceChildren(...reads.map(([beam, value], i) => row([el('td', inputLabel(beam)), numberCell(value),
      numberCell(shapley[i]), bar(shapley[i], largest),
      el('td', crossingText(crossings[i][0], 'lower')), el('td', crossingText(crossings[i][1], 'upper'))])));
  }

  // ---- PPO: what the model does (or would do) and why ---------------------------------------

  const ppo = data.ppo;
  const ppoAttributed = ppo ? new Map(ppo.attributed.map((a, i) => [a[0], i])) : new Map();
  const ppoMargins = ppo ? unpackDoubles(ppo.margins) : null;
  const ppoIg = ppo ? unpackFloats(ppo.ig) : null;
  const ppoShapley = ppo ? unpackFloats(ppo.shapley) : null;
  const ppoStderr = ppo ? unpackFloats(ppo.shapley_stderr) : null;
  // Row of each attributed step in the Shapley arrays (only some steps have them).
  const ppoShapleyRow = new Map();
  if (ppo) ppo.attributed.forEach((a) => { if (a[4]) ppoShapleyRow.set(a[0], ppoShapleyRow.size); });

  function setUpPpo() {
    if (!ppo) return;
    byId('ppo-section').hidden = false;
    byId('ppo-heading').textContent = ppo.compare
      ? 'PPO side by side: what ' + ppo.origin + ' would do on this observation'
      : 'Why the PPO model chose its action';
    byId('ppo-quantity').textContent = 'Attributed quantity: ' + ppo.quantity;
  }

  function showPpo(k) {
    if (!ppo) return;
    const status = byId('ppo-status');
    const tbody = byId('ppo-table').tBodies[0];
    status.replaceChildren();
    const i = ppoAttributed.get(k);
    const action = ppo.actions[k];
    const tpgAction = isTpg ? data.actions[step(k).vertex][0] : action;
    const line = 'PPO chooses ' + actionIdLabel(action) + ', logit margin ' + fmt(ppoMargins[k]) + ' over ' +
      actionIdLabel(ppo.runner_ups[k]) + (isTpg ? (action === tpgAction ? ' (the TPG agent chose the same)' :
      ' (the TPG agent chose ' + actionLabel(step(k).vertex) + ')') : '') +
      (isTpg ? '. Over the episode they agree on ' + ppo.agree + ' of ' + stepCount + ' steps.' : '.');
    status.appendChild(el('span', line, 'ppo-line'));
    if (i === undefined) {
      tbody.replaceChildren();
      return;
    }
    const [, points, error, tolerance, hasShapley, permutations] = ppo.attributed[i];
    // 0 points: integrated exactly, region by region (a ReLU network).
    status.appendChild(el('span', ' Integrated Gradients ' + (points === 0 ? 'integrated exactly' :
      'over ' + points + ' points') + ', completeness error ' +
      fmt(error) + ' (tolerance ' + fmt(tolerance) + ')' + (hasShapley ? '; Shapley values sampled over ' +
      permutations + ' permutations (± standard error).' : '; no Shapley values at this step (see --ppo-shapley-steps).')));
    const n = inputCount;
    const srow = ppoShapleyRow.get(k);
    const ig = ppoIg.subarray(i * n, (i + 1) * n);
    const sh = srow !== undefined ? ppoShapley.subarray(srow * n, (srow + 1) * n) : null;
    const se = srow !== undefined ? ppoStderr.subarray(srow * n, (srow + 1) * n) : null;
    const order = [...ig.keys()].filter((b) => ig[b] !== 0 || (sh && sh[b] !== 0))
      .sort((a, b) => Math.abs(ig[b]) - Math.abs(ig[a])).slice(0, 16);
    let largestIg = 0, largestSh = 0;
    for (const b of order) { largestIg = Math.max(largestIg, Math.abs(ig[b])); if (sh) largestSh = Math.max(largestSh, Math.abs(sh[b])); }
    const s = step(k);
    tbody.replaceChildren(...order.map((b) => row([el('td', inputLabel(b)),
      el('td', fromEpisode && b < beamCount ? short(s.distances[b]) + ' m' : ''), el('td', short(ig[b])), bar(ig[b], largestIg),
      el('td', sh ? short(sh[b]) + ' ± ' + short(se[b]) : ''), sh ? bar(sh[b], largestSh) : el('td')])));
  }

  // ---- trajectory ---------------------------------------------------------------------------

  const image = data.image;
  const toImage = (x, y) => [(x - num(image.min[0])) / (num(image.max[0]) - num(image.min[0])),
    (num(image.max[1]) - y) / (num(image.max[1]) - num(image.min[1]))];

  function showPosition(k) {
    if (!image) return;
    const [u, v] = toImage(columns.x[k], columns.y[k]);
    const marker = byId('position-marker');
    marker.style.left = (100 * u) + '%';
    marker.style.top = (100 * v) + '%';
  }

  function setUpTrajectory() {
    if (!image) {
      hide('trajectory-section', 'No trajectory: these decisions were taken on recorded observations, without the simulator.');
      return;
    }
    const img = byId('trajectory-image');
    img.src = image.file;
    img.width = image.width;
    img.height = image.height;
    byId('trajectory').addEventListener('click', (event) => {
      const rect = img.getBoundingClientRect();
      const u = (event.clientX - rect.left) / rect.width, v = (event.clientY - rect.top) / rect.height;
      let best = 0, bestDistance = Infinity;
      for (let k = 0; k < stepCount; ++k) {
        const [su, sv] = toImage(columns.x[k], columns.y[k]);
        const d = (su - u) * (su - u) + (sv - v) * (sv - v);
        if (d < bestDistance) { bestDistance = d; best = k; }
      }
      setStep(best);
    });
  }

  // ---- fragile decisions, usage statistics, importance ----------------------------------------

  function showFragile() {
    const list = byId('fragile');
    if (data.fragile.length === 0) list.appendChild(el('li', 'no decision with a margin', 'missing'));
    for (const [k, margin, team] of data.fragile) {
      const item = el('li');
      item.dataset.step = k;
      const button = el('button', 'step ' + k + ': margin ' + fmt(margin) + (isTpg ? ' at T' + team + ', ' +
        actionLabel(step(k).vertex) : ', ' + actionIdLabel(step(k).vertex)));
      button.type = 'button';
      button.addEventListener('click', () => setStep(k));
      item.appendChild(button);
      list.appendChild(item);
    }
  }

  function showStats() {
    const s = data.stats;
    if (!s) {
      hide('stats-section', isTpg ? 'Usage statistics count decisions over simulated episodes; these are recorded observations.'
        : 'Usage statistics count teams and edges: a PPO model has none.');
      return;
    }
    const dl = byId('stats-summary');
    addTerm(dl, 'seeds', s.seeds[0] === s.seeds[1] ? String(s.seeds[0]) : s.seeds[0] + '..' + s.seeds[1]);
    addTerm(dl, 'episodes', s.episodes + ' (' + Object.entries(s.outcomes).map(([o, n]) => n + ' ' + o).join(', ') + ')');
    addTerm(dl, 'decisions', s.decisions);
    addTerm(dl, 'teams', s.reachable_teams + ' reachable, ' + s.never_visited_teams.length + ' never visited');
    addTerm(dl, 'edges never winning', s.never_winning_edges);
    const lengths = s.path_length_histogram.map((n, len) => [len, n]).filter(([, n]) => n > 0);
    addTerm(dl, 'path lengths', lengths.map(([len, n]) => len + ': ' + n).join(', '));

    const visited = s.team_visits.map((visits, team) => [team, visits]).filter(([, v]) => v > 0)
      .sort((a, b) => b[1] - a[1] || a[0] - b[0]).slice(0, 10);
    byId('stats-teams').tBodies[0].replaceChildren(...visited.map(([team, visits]) =>
      row([el('td', 'T' + team), el('td', visits), el('td', fmt(visits / Math.max(s.decisions, 1)))])));

    byId('stats-margins').tBodies[0].replaceChildren(...[['team visits', s.visit_margin], ['decisions (smallest)', s.decision_margin]]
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
  // Format 2 packs the per-step arrays as little-endian doubles (base64), as the step columns.
  if (typeof timeline.radius === 'string') timeline.radius = Array.from(unpackDoubles(timeline.radius));
  if (timeline.whatif && typeof timeline.whatif.importance === 'string')
    timeline.whatif.importance = Array.from(unpackDoubles(timeline.whatif.importance));
  const STRIP_W = 1000, STRIP_H = 56, BAR_TOP = 16, RADIUS_FLOOR = 1e-4;  // m, the scale's bottom
  let stripCursor = null;

  function svgElement(tag, attributes, className) {
    const e = document.createElementNS('http://www.w3.org/2000/svg', tag);
    for (const [name, value] of Object.entries(attributes)) e.setAttribute(name, String(value));
    if (className) e.setAttribute('class', className);
    return e;
  }

  const stripX = (k) => (k + 0.5) * STRIP_W / Math.max(stepCount, 1);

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
    // Only a simulated TPG episode has a strip (null for PPO models and recorded observations).
    if (!data.timeline) return;
    const container = byId('timeline-strip');
    container.hidden = false;
    byId('timeline-strip-caption').hidden = false;
    const svg = svgElement('svg', { viewBox: '0 0 ' + STRIP_W + ' ' + STRIP_H, preserveAspectRatio: 'none',
      role: 'img', 'aria-label': 'timeline of the episode' });
    svg.appendChild(svgElement('rect', { x: 0, y: 0, width: STRIP_W, height: STRIP_H }, 'strip-background'));
    const n = Math.max(stepCount, 1), w = STRIP_W / n;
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
      setStep(Math.floor((event.clientX - rect.left) / rect.width * stepCount));
    });
    container.appendChild(svg);
  }

  // The caption says what the marks mean and what the current step's values are.
  function showTimelineStrip(k) {
    if (stripCursor) {
      const w = STRIP_W / Math.max(stepCount, 1);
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

  function showImportance() {
    if (!data.importance) {
      hide('importance-section', 'Global importance sums Shapley values of TPG decisions; see the PPO attribution per step.');
      return;
    }
    byId('importance-scope').textContent = 'Mean |Shapley value| per beam over ' + data.importance.scope +
      ' (the rose: wedge area, darker when the beam was more often the largest contribution), and ' +
      'each decision\'s contribution of the most important beams (the beeswarm, coloured by the beam\'s value).';
    const svg = importSvg(data.importance.svg);
    if (svg) byId('importance').appendChild(svg);
  }

  // ---- the selected step --------------------------------------------------------------------

  const slider = byId('step-slider');
  let current = -1;
  // Everything that shows the selected step.
  const stepListeners = [showAnswer, highlightPath, showPosition];
  if (isTpg) stepListeners.push(showBids, showAttribution);
  if (data.lidar) stepListeners.push(showLidar);
  if (ppo) stepListeners.push(showPpo);
  if (data.timeline) stepListeners.push(showTimelineStrip);

  function setStep(k, updateAddress = true) {
    if (!Number.isInteger(k) || stepCount === 0) return;
    k = Math.max(0, Math.min(stepCount - 1, k));
    if (k === current) return;
    current = k;
    slider.value = String(k);
    const s = step(k);
    s.vertexActionId = isTpg ? data.actions[s.vertex][0] : s.vertex;
    byId('step-number').textContent = k + ' of ' + (stepCount - 1);
    const chosen = isTpg ? actionLabel(s.vertex) : actionIdLabel(s.vertex);
    byId('step-state').textContent = fromEpisode
      ? 't = ' + fmt(s.time) + ' s, (' + fmt(s.x) + ', ' + fmt(s.y) + ') m → ' + chosen
      : 'row ' + k + ' → ' + chosen;
    for (const show of stepListeners) show(k);
    for (const item of byId('fragile').children) item.classList.toggle('current', Number(item.dataset.step) === k);
    if (updateAddress) history.replaceState(null, '', '#step=' + k);
  }

  function stepFromAddress() {
    const match = /^#step=(\d+)$/.exec(location.hash);
    return match ? Number(match[1]) : null;
  }

  function setUpTimeline() {
    slider.max = String(Math.max(stepCount - 1, 0));
    slider.addEventListener('input', () => setStep(Number(slider.value)));
    byId('step-prev').addEventListener('click', () => setStep(current - 1));
    byId('step-next').addEventListener('click', () => setStep(current + 1));
    const moves = { ArrowLeft: -1, ArrowRight: 1, ArrowDown: -1, ArrowUp: 1, PageDown: -10, PageUp: 10 };
    document.addEventListener('keydown', (event) => {
      if (event.altKey || event.ctrlKey || event.metaKey) return;
      if (event.key in moves) setStep(current + moves[event.key]);
      else if (event.key === 'Home') setStep(0);
      else if (event.key === 'End') setStep(stepCount - 1);
      else return;
      event.preventDefault();  // the slider would move a second time
    });
    window.addEventListener('hashchange', () => {
      const k = stepFromAddress();
      if (k !== null) setStep(k, false);
    });
  }

  showSummary();
  setUpGraph();
  setUpTrajectory();
  setUpPpo();
  if (!isTpg) {
    hide('bids-section', 'A PPO model has no teams or bids.');
    hide('attribution-section', 'Shapley values of the path margin are for TPG agents; the PPO attribution is below.');
  } else {
    byId('attribution-quantity').textContent = 'Attributed quantity: ' + data.attribution.quantity;
    byId('attribution-unread').textContent = 'Beams not read: ' + data.attribution.unread;
  }
  if (!data.lidar) hide('lidar-section', 'No LiDAR fan: the inputs are recorded observations of an environment the report knows nothing about.');
  showFragile();
  showStats();
  showImportance();
  setUpTimelineStrip();
  setUpTimeline();
  if (stepCount === 0) byId('step-state').textContent = 'the episode has no decision';
  const first = stepFromAddress();
  setStep(first !== null ? first : 0, false);
  // Tests and scripts: the page is ready, and this is how to move it.
  window.tpgxReport = { setStep: (k) => setStep(k), step: () => current, format: fmt, scriptStart, readyAt: performance.now() };
  document.body.dataset.ready = 'true';
})();
