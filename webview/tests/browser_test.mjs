// The report page in a real browser: Debian's chromium, headless, driven by playwright-core.
// Writes reports with the CLI, opens them from file:// and checks that nothing leaves file://, no
// console error appears, the answer paragraph heads the step view, the default graph is the small
// one (what decided the episode) with the whole graph one click away, step K's path is
// highlighted in the graph and its bid tables equal the trace's numbers, the slider, the keys and
// the address move the step, the PPO panel of `report --compare` shows what PPO would do, a
// report on recorded observations says what it leaves out, and hostile strings stay text.
// Prints the time to interactive; saves a screenshot. With --examples, a collision of the
// bundled dynamic agent checks the timeline strip against `whatif` and `robustness`: its marks,
// the point of no return, the radii, and that clicking a mark selects its step.
//
// node browser_test.mjs --cli BIN --node-modules DIR --agents DIR --fixtures DIR --env ENV.json
//                       --ppo MODEL.json --out DIR --screenshot PNG [--examples DIR]
// Exit 0: passed, 1: failed, 77: skipped (no chromium or no node_modules, unless
// TPGX_REQUIRE_BROWSER=1, which makes that a failure).
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, statSync, readdirSync, rmSync } from 'node:fs';
import { createRequire } from 'node:module';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';

const SKIP = 77;
const CHROMIUM = process.env.TPGX_CHROMIUM || '/usr/bin/chromium';
const HOSTILE = '</script><img src=x onerror=alert(1)>';

function parseArgs(argv) {
  const args = {};
  for (let i = 0; i < argv.length; i += 2) {
    if (!argv[i].startsWith('--') || i + 1 >= argv.length) throw new Error('bad argument ' + argv[i]);
    args[argv[i].slice(2)] = argv[i + 1];
  }
  for (const key of ['cli', 'node-modules', 'agents', 'env', 'ppo', 'out', 'screenshot'])
    if (!args[key]) throw new Error('missing --' + key);
  return args;
}

function skipOrFail(reason) {
  if (process.env.TPGX_REQUIRE_BROWSER === '1') {
    console.error('FAIL: ' + reason + ' (TPGX_REQUIRE_BROWSER=1)');
    process.exit(1);
  }
  console.log('SKIP: ' + reason);
  process.exit(SKIP);
}

let failures = 0;
function check(condition, message) {
  if (condition) return;
  ++failures;
  console.error('FAIL: ' + message);
}

// The trace's doubles: JSON numbers, or "nan" / "inf" / "-inf".
function traceNumber(v) {
  if (typeof v !== 'string') return v;
  return v === 'inf' ? Infinity : v === '-inf' ? -Infinity : NaN;
}

// The page's display rule (docs/report.md): integers as they are, other doubles with 6
// significant digits, NaN, +inf and -inf spelled so.
function displayed(v) {
  if (Number.isNaN(v)) return 'NaN';
  if (v === Infinity) return '+inf';
  if (v === -Infinity) return '-inf';
  if (Number.isInteger(v) && Math.abs(v) < 1e15) return String(v);
  return String(Number(v.toPrecision(6)));
}

function directoryBytes(dir) {
  return readdirSync(dir).reduce((sum, name) => sum + statSync(join(dir, name)).size, 0);
}

function runCli(cli, args) {
  const started = process.hrtime.bigint();
  execFileSync(cli, args, { stdio: ['ignore', 'pipe', 'inherit'] });
  return Number(process.hrtime.bigint() - started) / 1e6;
}

// The timeline strip of a collision report against the CLI's own whatif and robustness documents.
async function checkTimelineStrip(context, args, out) {
  const agent = join(args.examples, 'agents', 'dynamic.json'), env = join(args.examples, 'envs', 'dynamic.json');
  if (!existsSync(agent)) return;
  // The shortest collision of seeds 0..99 that is at least 30 steps long.
  const evaluation = JSON.parse(execFileSync(args.cli, ['eval', agent, '--env', env, '--seeds', '0..99', '--json'], { encoding: 'utf8' }));
  const collisions = evaluation.episodes.filter((e) => e.outcome === 'collision' && e.steps >= 30).sort((a, b) => a.steps - b.steps);
  check(collisions.length > 0, 'timeline strip: no collision of the dynamic agent to test');
  if (!collisions.length) return;
  const seed = String(collisions[0].seed);
  const dir = join(out, 'collision-report'), tracePath = join(out, 'collision-trace.json');
  runCli(args.cli, ['report', agent, '--env', env, '--seed', seed, '-o', dir]);
  runCli(args.cli, ['trace', agent, '--env', env, '--seed', seed, '-o', tracePath]);
  const whatif = JSON.parse(execFileSync(args.cli, ['whatif', tracePath, agent, '--quiet', '--json'], { encoding: 'utf8' }));
  const robustness = JSON.parse(execFileSync(args.cli, ['robustness', tracePath, agent, '--json'], { encoding: 'utf8' }));
  const pnr = whatif.point_of_no_return;
  check(pnr && pnr.step !== null, `timeline strip: whatif names no point of no return for seed ${seed}`);
  const { page, problems } = await openReport(context, dir, '');
  const strip = await page.evaluate(() => {
    const svg = document.querySelector('#timeline-strip svg');
    const marks = (cls) => [...document.querySelectorAll('#timeline-strip .mark.' + cls)].map((m) => Number(m.dataset.step));
    return {
      present: !!svg,
      above: svg ? svg.getBoundingClientRect().bottom <= document.getElementById('step-slider').getBoundingClientRect().top : false,
      critical: marks('critical'), pnr: marks('pnr'), rescue: marks('rescue'),
      radius: JSON.parse(document.getElementById('data').textContent).timeline.radius,
    };
  });
  check(strip.present && strip.above, 'timeline strip: missing, or not above the step slider');
  check(JSON.stringify(strip.critical) === JSON.stringify(whatif.critical.map((c) => c.step)),
    `timeline strip: critical marks ${JSON.stringify(strip.critical)}, whatif ${JSON.stringify(whatif.critical.map((c) => c.step))}`);
  check(JSON.stringify(strip.pnr) === JSON.stringify([pnr.step]), `timeline strip: point of no return ${JSON.stringify(strip.pnr)}, whatif ${pnr.step}`);
  check(JSON.stringify(strip.rescue) === JSON.stringify(pnr.last_rescue_step === null ? [] : [pnr.last_rescue_step]), 'timeline strip: last rescue mark');
  // Report data format 2 packs the radii as little-endian doubles (base64), +inf included.
  const packed = Buffer.from(strip.radius, 'base64');
  const radii = [];
  for (let i = 0; i + 8 <= packed.length; i += 8) radii.push(packed.readDoubleLE(i));
  check(radii.length === robustness.radii.length && radii.every((r, i) => r === traceNumber(robustness.radii[i])),
    'timeline strip: radii differ from `robustness`');

  // Real mouse clicks: on the point of no return, on each critical mark (where it is the topmost
  // element), and on the strip between marks.
  const clickAt = async (selector, step, what) => {
    const box = await page.locator(selector).boundingBox();
    const x = box.x + box.width / 2, y = box.y + box.height / 2;
    const top = await page.evaluate(([px, py]) => {
      const e = document.elementFromPoint(px, py);
      return e && e.dataset && e.dataset.step !== undefined ? Number(e.dataset.step) : null;
    }, [x, y]);
    if (top !== step) return false;
    await page.mouse.click(x, y);
    const shown = await page.evaluate(() => [window.tpgxReport.step(), Number(document.getElementById('step-slider').value),
      document.getElementById('timeline-strip-caption').textContent]);
    check(shown[0] === step && shown[1] === step, `timeline strip: clicking ${what} shows step ${shown[0]} (slider ${shown[1]}), not ${step}`);
    const r = traceNumber(robustness.radii[step]);
    const radiusText = r === Infinity ? 'certified for any reading' : 'certified radius ' + displayed(r) + ' m';
    check(shown[2].includes('Step ' + step + ': ' + radiusText), `timeline strip: caption "${shown[2]}" lacks "${radiusText}"`);
    check(shown[2].includes('Point of no return: step ' + pnr.step), `timeline strip: caption does not name the point of no return`);
    return true;
  };
  await page.locator('#timeline-strip').scrollIntoViewIfNeeded();
  check(await clickAt('#timeline-strip .mark.pnr', pnr.step, 'the point of no return'), 'timeline strip: the point of no return is covered');
  let clicked = 0;
  for (let i = 0; i < strip.critical.length; ++i)
    if (await clickAt(`#timeline-strip .mark.critical >> nth=${i}`, strip.critical[i], 'critical mark ' + i)) ++clicked;
  check(clicked > 0, 'timeline strip: no critical mark could be clicked');
  // A click on the strip's lower half selects the step under the pointer.
  const box = await page.locator('#timeline-strip svg').boundingBox();
  const n = robustness.radii.length, target = Math.floor(n / 3);
  await page.mouse.click(box.x + (target + 0.5) * box.width / n, box.y + box.height * 0.8);
  check(await page.evaluate(() => window.tpgxReport.step()) === target, `timeline strip: clicking step ${target}'s place does not select it`);
  console.log(`timeline strip: seed ${seed}, ${n} steps, point of no return ${pnr.step}, ${clicked}/${strip.critical.length} critical marks clicked`);
  await page.screenshot({ path: join(out, 'collision-report.png'), fullPage: false });
  checkClean(problems, 'collision report');
}

// Opens a report and records every request that is not file://, console errors and dialogs.
async function openReport(context, dir, hash) {
  const page = await context.newPage();
  const problems = { requests: [], errors: [], dialogs: [] };
  page.on('request', (r) => { if (!r.url().startsWith('file://')) problems.requests.push(r.url()); });
  page.on('console', (m) => { if (m.type() === 'error') problems.errors.push(m.text()); });
  page.on('pageerror', (e) => problems.errors.push(String(e)));
  page.on('dialog', (d) => { problems.dialogs.push(d.message()); d.dismiss().catch(() => {}); });
  const started = Date.now();
  await page.goto(pathToFileURL(join(dir, 'index.html')).href + (hash || ''));
  await page.waitForFunction(() => document.body.dataset.ready === 'true', null, { timeout: 10000 });
  const wallMs = Date.now() - started;
  const pageMs = await page.evaluate(() => window.tpgxReport.readyAt);
  return { page, problems, wallMs, pageMs };
}

// What the page shows for the current step: highlighted SVG ids and the bid tables.
async function shownStep(page) {
  return page.evaluate(() => ({
    step: window.tpgxReport.step(),
    hash: location.hash,
    slider: Number(document.getElementById('step-slider').value),
    highlighted: [...document.querySelectorAll('#graph svg .highlight')].map((e) => e.id).sort(),
    onPathEdges: document.querySelectorAll('#graph svg g.edge.highlight').length,
    tables: [...document.querySelectorAll('#bids .bid-team')].map((block) => ({
      team: Number(block.dataset.team),
      winner: Number(block.querySelector('table').dataset.winner),
      winnerRow: [...block.querySelectorAll('tbody tr')].findIndex((tr) => tr.classList.contains('winner')),
      margin: [block.querySelector('.margin').dataset.value, block.querySelector('.margin').textContent],
      rows: [...block.querySelectorAll('tbody tr')].map((tr) => [...tr.cells].map((td) => [td.dataset.value, td.textContent])),
    })),
  }));
}

// Step k of the page against step k of the trace. Comparison: each bid cell's data-value is
// JavaScript's shortest text of the page's double and must equal that of the trace's double
// (so the doubles are equal), and its text must be the display rule applied to the trace's double.
// A trace step's visits with ranked bids and margins: version 2 files leave them out (they are
// derived: NaN ranks as -inf, the margin is the best ranked bid minus the runner-up's).
function visitsOf(step) {
  return step.path.map((visit) => {
    const edges = visit.edges.map((e) => e.length === 3 ? [e[0], e[1], Number.isNaN(traceNumber(e[1])) ? '-inf' : e[1], e[2]] : e);
    let margin = visit.margin;
    if (margin === undefined) {
      let best = -Infinity, second = -Infinity;
      for (const e of edges) {
        const r = traceNumber(e[2]);
        if (r >= best) { second = best; best = r; } else if (r > second) second = r;
      }
      margin = edges.length < 2 ? Infinity : best === second ? 0 : best - second;
    }
    return { team: visit.team, winner: visit.winner, margin, edges };
  });
}

function checkStep(shown, trace, k, how) {
  const step = Object.assign({}, trace.steps[k]);
  step.path = visitsOf(trace.steps[k]);
  check(shown.step === k, `${how}: the page shows step ${shown.step}, not ${k}`);
  check(shown.slider === k, `${how}: the slider is at ${shown.slider}, not ${k}`);
  const expectedIds = [];
  for (const visit of step.path) expectedIds.push('team-' + visit.team, 'edge-' + visit.team + '-' + visit.winner);
  expectedIds.push('action-' + step.action_vertex);
  expectedIds.sort();
  check(JSON.stringify(shown.highlighted) === JSON.stringify(expectedIds),
    `${how}: highlighted ${JSON.stringify(shown.highlighted)}, the path is ${JSON.stringify(expectedIds)}`);
  check(shown.onPathEdges === step.path.length, `${how}: ${shown.onPathEdges} highlighted edges, path has ${step.path.length}`);
  check(shown.tables.length === step.path.length, `${how}: ${shown.tables.length} bid tables for ${step.path.length} teams`);
  step.path.forEach((visit, v) => {
    const table = shown.tables[v];
    if (!table) return;
    const where = `${how}, step ${k}, team T${visit.team}`;
    check(table.team === visit.team, `${where}: table of T${table.team}`);
    check(table.winner === visit.winner && table.winnerRow === visit.winner, `${where}: winner ${table.winner}/${table.winnerRow}, trace ${visit.winner}`);
    const margin = traceNumber(visit.margin);
    check(table.margin[0] === String(margin) && table.margin[1] === displayed(margin), `${where}: margin ${table.margin}, trace ${margin}`);
    check(table.rows.length === visit.edges.length, `${where}: ${table.rows.length} rows, ${visit.edges.length} edges`);
    visit.edges.forEach(([program, raw, ranked, destination], e) => {
      const cells = table.rows[e];
      if (!cells) return;
      check(cells[0][1] === String(e), `${where} edge ${e}: edge cell ${cells[0][1]}`);
      check(cells[1][0] === String(program), `${where} edge ${e}: program ${cells[1][0]}, trace ${program}`);
      for (const [cell, value, name] of [[cells[2], traceNumber(raw), 'raw bid'], [cells[3], traceNumber(ranked), 'ranked bid']])
        check(cell[0] === String(value) && cell[1] === displayed(value), `${where} edge ${e}: ${name} ${JSON.stringify(cell)}, trace ${value}`);
      check(cells[4][0] === destination, `${where} edge ${e}: destination ${cells[4][0]}, trace ${destination}`);
    });
  });
}

function checkClean(problems, what) {
  check(problems.requests.length === 0, `${what}: requests left file://: ${problems.requests.join(', ')}`);
  check(problems.errors.length === 0, `${what}: console errors: ${problems.errors.join(' | ')}`);
  check(problems.dialogs.length === 0, `${what}: dialogs opened: ${problems.dialogs.join(' | ')}`);
}

async function main() {
  const args = parseArgs(process.argv.slice(2));
  if (!existsSync(CHROMIUM)) skipOrFail('chromium not found at ' + CHROMIUM);
  const modules = resolve(args['node-modules']);
  if (!existsSync(join(modules, 'playwright-core'))) skipOrFail('playwright-core not installed in ' + modules);
  const { chromium } = createRequire(join(modules, 'noop.js'))('playwright-core');

  // The agent: the GEGELATI fixture when present, else the cautious agent made in code.
  const fixture = args.fixtures ? join(args.fixtures, 'gegelati_best.dot') : '';
  const agent = fixture && existsSync(fixture) ? fixture : join(args.agents, 'cautious.json');
  const seed = '1';
  const out = resolve(args.out);
  mkdirSync(out, { recursive: true });
  const reportDir = join(out, 'report'), hostileDir = join(out, 'hostile-report'), tracePath = join(out, 'trace.json');
  const writeMs = runCli(args.cli, ['report', agent, '--env', args.env, '--seed', seed, '-o', reportDir]);
  runCli(args.cli, ['trace', agent, '--env', args.env, '--seed', seed, '-o', tracePath]);
  runCli(args.cli, ['report', join(args.agents, 'hostile.json'), '--env', args.env, '--seed', '0', '-o', hostileDir]);
  // A long episode (the cautious agent creeps until truncation at 1200 steps) for the speed figures.
  const longDir = join(out, 'long-report'), longTracePath = join(out, 'long-trace.json');
  const cautious = join(args.agents, 'cautious.json');
  const longWriteMs = runCli(args.cli, ['report', cautious, '--env', args.env, '--seed', '0', '-o', longDir]);
  runCli(args.cli, ['trace', cautious, '--env', args.env, '--seed', '0', '-o', longTracePath]);
  // The same episode with the bundled PPO model beside it, and the agent on recorded observations.
  const compareDir = join(out, 'compare-report');
  runCli(args.cli, ['report', agent, '--env', args.env, '--seed', seed, '--compare', args.ppo,
    '--ppo-shapley-steps', '5', '-o', compareDir]);
  const observations = args.fixtures ? join(args.fixtures, 'observations.csv') : '';
  const observationDir = join(out, 'observation-report');
  const haveObservations = fixture && existsSync(fixture) && existsSync(observations);
  if (haveObservations)
    runCli(args.cli, ['report', fixture, '--observations', observations, '--explain-steps', '40', '-o', observationDir]);
  const trace = JSON.parse(readFileSync(tracePath, 'utf8'));
  const longTrace = JSON.parse(readFileSync(longTracePath, 'utf8'));
  const n = trace.steps.length;
  console.log(`report of ${agent}: ${n} steps, ${(directoryBytes(reportDir) / 1024).toFixed(0)} KiB, written in ${writeMs.toFixed(0)} ms (CLI, wall)`);
  console.log(`report of ${cautious}: ${longTrace.steps.length} steps, ${(directoryBytes(longDir) / 1024).toFixed(0)} KiB, written in ${longWriteMs.toFixed(0)} ms (CLI, wall)`);

  // K: the decision with the longest path (the earliest of them); then two more.
  let k = 0;
  trace.steps.forEach((s, i) => { if (s.path.length > trace.steps[k].path.length) k = i; });
  const userDir = join(out, 'chromium-profile');
  rmSync(userDir, { recursive: true, force: true });
  const context = await chromium.launchPersistentContext(userDir, {
    executablePath: CHROMIUM,
    headless: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
    viewport: { width: 1400, height: 1000 },
  });
  try {
    // The address selects the step.
    const { page, problems } = await openReport(context, reportDir, '#step=' + k);
    checkStep(await shownStep(page), trace, k, 'address #step=' + k);

    // The answer comes first: a paragraph on the selected decision above the tables.
    const answer = await page.evaluate(() => {
      const box = document.querySelector('#answer .answer-text');
      const bids = document.getElementById('bids-section');
      return { text: box ? box.textContent : '', before: box ? !!(box.compareDocumentPosition(bids) & Node.DOCUMENT_POSITION_FOLLOWING) : false };
    });
    check(new RegExp('^Step ' + k + ': action ').test(answer.text), `the answer paragraph of step ${k} is missing: "${answer.text}"`);
    check(answer.before, 'the answer paragraph is not above the bid tables');
    console.log('answer for step ' + k + ': ' + answer.text);

    // The default graph is what decided the episode; the whole graph is one click away.
    const graph = await page.evaluate(() => ({
      kind: document.getElementById('graph').dataset.graph,
      teams: Number(document.getElementById('graph').dataset.teams),
      drawn: document.querySelectorAll('#graph svg g.node.team').length,
      whole: JSON.parse(document.getElementById('data').textContent).graph.whole_teams,
    }));
    check(graph.kind === 'default' && graph.drawn === graph.teams, `default graph: ${JSON.stringify(graph)}`);
    check(graph.teams <= graph.whole, `the default graph (${graph.teams} teams) is larger than the whole (${graph.whole})`);
    await page.click('#graph-toggle');
    const whole = await page.evaluate(() => ({
      kind: document.getElementById('graph').dataset.graph,
      drawn: document.querySelectorAll('#graph svg g.node.team').length,
    }));
    check(whole.kind === 'whole' && whole.drawn === graph.whole, `whole graph after one click: ${JSON.stringify(whole)}`);
    checkStep(await shownStep(page), trace, k, 'whole graph, step ' + k);
    await page.click('#graph-toggle');
    console.log(`graph: ${graph.teams} teams by default, ${graph.whole} in the whole graph`);

    // The slider, then the keys.
    const k2 = Math.floor(n / 2);
    await page.$eval('#step-slider', (s, v) => { s.value = String(v); s.dispatchEvent(new Event('input', { bubbles: true })); }, k2);
    checkStep(await shownStep(page), trace, k2, 'slider');
    if (n > k2 + 1) {
      await page.focus('#step-slider');
      await page.keyboard.press('ArrowRight');
      const shown = await shownStep(page);
      checkStep(shown, trace, k2 + 1, 'ArrowRight');
      check(shown.hash === '#step=' + (k2 + 1), `the address is ${shown.hash} after ArrowRight`);
    }
    await page.keyboard.press('Home');
    checkStep(await shownStep(page), trace, 0, 'Home');

    // A fragile decision from the list.
    const fragile = await page.$$eval('#fragile li', (items) => items.map((li) => Number(li.dataset.step)));
    if (fragile.length) {
      await page.click('#fragile li:first-child button');
      checkStep(await shownStep(page), trace, fragile[0], 'fragile list');
      const status = await page.textContent('#attribution-status');
      check(/Shapley/.test(status), `a fragile step has its attribution: "${status}"`);
    }

    // Zoom and pan change the graph's view box.
    const before = await page.$eval('#graph svg', (s) => s.getAttribute('viewBox'));
    await page.locator('#graph').scrollIntoViewIfNeeded();
    const box = await page.locator('#graph').boundingBox();
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.wheel(0, -300);
    const zoomed = await page.$eval('#graph svg', (s) => s.getAttribute('viewBox'));
    check(zoomed !== before, 'the mouse wheel does not zoom the graph');
    await page.mouse.down();
    await page.mouse.move(box.x + box.width / 2 + 80, box.y + box.height / 2 + 40, { steps: 4 });
    await page.mouse.up();
    check(await page.$eval('#graph svg', (s) => s.getAttribute('viewBox')) !== zoomed, 'dragging does not pan the graph');

    await page.dblclick('#graph');  // fit the graph again
    await page.evaluate((step) => { window.tpgxReport.setStep(step); window.scrollTo(0, 0); }, k2);
    await page.screenshot({ path: args.screenshot, fullPage: true });
    console.log('screenshot: ' + args.screenshot);
    checkClean(problems, 'report');

    // The long report: time to interactive, the last step, nothing leaving file://.
    const long = await openReport(context, longDir, '');
    // The first load also pays for starting the renderer; a reload is what opening a report costs.
    await long.page.reload();
    await long.page.waitForFunction(() => document.body.dataset.ready === 'true', null, { timeout: 10000 });
    const [reloadMs, scriptMs] = await long.page.evaluate(() =>
      [window.tpgxReport.readyAt, window.tpgxReport.readyAt - window.tpgxReport.scriptStart]);
    console.log(`time to interactive (${longTrace.steps.length} steps): ${reloadMs.toFixed(0)} ms after navigation ` +
      `start, report.js ${scriptMs.toFixed(0)} ms of it; first load in a fresh page ${long.pageMs.toFixed(0)} ms ` +
      `(${long.wallMs} ms wall from goto)`);
    // A measurement, not a check: the target (under a second, docs/report.md) is read off this
    // line on a quiet machine; under CI's load a timed assertion would fail at random.
    console.log(`time to interactive target (1000 ms): ${reloadMs < 1000 ? 'met' : 'NOT met'} on this run`);
    await long.page.keyboard.press('End');
    checkStep(await shownStep(long.page), longTrace, longTrace.steps.length - 1, 'long report, End');
    checkClean(long.problems, 'long report');

    // PPO side by side: what the bundled PPO model would do at the same step, and why.
    const compare = await openReport(context, compareDir, '#step=' + k);
    const ppoPanel = await compare.page.evaluate(() => ({
      visible: !document.getElementById('ppo-section').hidden,
      line: (document.querySelector('#ppo-status .ppo-line') || {}).textContent || '',
      rows: document.querySelectorAll('#ppo-table tbody tr').length,
      answer: (document.querySelector('#ppo-answer .answer-text') || {}).textContent || '',
      tpgAnswer: (document.querySelector('#answer .answer-text') || {}).textContent || '',
    }));
    check(ppoPanel.visible, 'the PPO panel is hidden in a --compare report');
    check(/^PPO chooses /.test(ppoPanel.line), `PPO panel: "${ppoPanel.line}"`);
    check(ppoPanel.rows > 0, 'the PPO panel lists no attribution');
    check(/the PPO model chooses/.test(ppoPanel.answer), `PPO answer: "${ppoPanel.answer}"`);
    check(/^Step /.test(ppoPanel.tpgAnswer), 'the TPG answer is missing from the --compare report');
    checkStep(await shownStep(compare.page), trace, k, 'compare report');
    console.log('PPO at step ' + k + ': ' + ppoPanel.answer);
    checkClean(compare.problems, 'compare report');

    // Recorded observations: no forest, and the page says what it leaves out.
    if (haveObservations) {
      // Step 0 is always explained (the evenly spaced steps start there).
      const obs = await openReport(context, observationDir, '#step=0');
      const seenObs = await obs.page.evaluate(() => ({
        notes: document.getElementById('notes').textContent,
        lidar: document.getElementById('lidar-section').textContent,
        answer: (document.querySelector('#answer .answer-text') || {}).textContent || '',
        tables: document.querySelectorAll('#bids .bid-team').length,
      }));
      check(/left out/.test(seenObs.notes), `observation report notes: "${seenObs.notes}"`);
      check(/No LiDAR/.test(seenObs.lidar), 'the observation report does not say the LiDAR fan is left out');
      check(/^Step 0: action /.test(seenObs.answer), `observation report answer: "${seenObs.answer}"`);
      check(seenObs.tables > 0, 'the observation report shows no bid table');
      checkClean(obs.problems, 'observation report');
    }

    // Hostile strings render as text.
    const hostile = await openReport(context, hostileDir, '');
    const seen = await hostile.page.evaluate((text) => ({
      images: [...document.querySelectorAll('img')].map((i) => i.getAttribute('src')),
      provenance: document.getElementById('provenance').textContent,
      textShown: document.body.textContent.includes(text),
      svgText: [...document.querySelectorAll('#graph svg text')].some((t) => t.textContent.includes(text)),
    }), HOSTILE);
    check(JSON.stringify(seen.images) === JSON.stringify(['trajectory.png']), `hostile report: images ${JSON.stringify(seen.images)}`);
    check(seen.provenance.includes(HOSTILE), 'hostile report: the provenance is not shown as text');
    check(seen.textShown, 'hostile report: the hostile label is not shown as text');
    check(seen.svgText, 'hostile report: the graph does not show the hostile label as text');
    checkClean(hostile.problems, 'hostile report');

    if (args.examples) await checkTimelineStrip(context, args, out);
  } finally {
    await context.close();
  }
  if (failures) {
    console.error(`${failures} check(s) failed`);
    process.exit(1);
  }
  console.log('browser test passed');
}

main().catch((e) => {
  console.error('FAIL: ' + (e && e.stack || e));
  process.exit(1);
});
