// The report page in headless Chromium: a report of small real runs loads with no console
// errors and no network requests, its plots hold the runs' numbers, the replay's quad moves when
// played, fc-response files overlay as step and Bode plots with their numbers, and the live page
// of `train --serve` updates as generations finish.
//
//   node report_page_test.cjs --neatpilot BIN --source SRC_DIR --work DIR
//        [--screenshots DIR] [--showcase "RUN_DIR RUN_DIR ..."]
//
// Exits 77 (ctest: skipped) with the reason when there is no Chromium.
'use strict';
const { execFileSync, spawn } = require('node:child_process');
const fs = require('node:fs');
const path = require('node:path');

const args = {};
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, '')] = process.argv[i + 1];
const chromium = process.env.NEATPILOT_CHROMIUM || '/usr/bin/chromium';
if (!fs.existsSync(chromium)) {
  console.log(`SKIP: no Chromium at ${chromium} (install Debian's chromium, or set NEATPILOT_CHROMIUM)`);
  process.exit(77);
}
const puppeteer = require(path.join(args.source, 'host/report/web/node_modules/puppeteer-core'));
const work = args.work;
fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
const shots = args.screenshots || path.join(work, 'screenshots');
fs.mkdirSync(shots, { recursive: true });
// --showcase "DIR DIR ...": also screenshot a report of these runs into --screenshots
const showcaseDirs = args.showcase ? args.showcase.split(' ').filter(Boolean) : [];

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures += 1;
}
function near(a, b) {
  return typeof a === 'number' && typeof b === 'number' && Math.abs(a - b) <= 1e-6 * Math.max(1, Math.abs(b));
}
function sameSeries(drawn, expected) {
  return drawn.length === expected.length && drawn.every((v, i) => (expected[i] === null ? v === null : near(v, expected[i])));
}

function csvColumns(file) {
  const lines = fs.readFileSync(file, 'utf8').split('\n').filter(Boolean);
  const names = lines[0].split(',');
  const cols = Object.fromEntries(names.map((n) => [n, []]));
  for (const line of lines.slice(1)) {
    const cells = line.split(',');
    names.forEach((n, k) => cols[n].push(cells[k] === '' || cells[k] === undefined ? null : Number.isNaN(Number(cells[k])) ? cells[k] : Number(cells[k])));
  }
  return cols;
}

const small = [
  '--config', path.join(args.source, 'configs/experiments/quick_hover.ini'),
  '--set', 'neat.population_size=12', '--set', 'scenario.duration_s=8',
  '--set', 'train.validation_episodes=2', '--set', 'train.validation_top=2', '--threads', '2',
];
function train(dir, extra) {
  execFileSync(args.neatpilot, ['train', ...small, '--generations', '4', '--out', dir, ...extra], { stdio: 'inherit' });
}

// a lockstep virtual FC device on a pty, tuned as `small` tunes the runs: a hybrid run's bench
async function startVfc() {
  const settings = small.filter((a, i) => a !== '--threads' && small[i - 1] !== '--threads');
  const proc = spawn(args.neatpilot, ['vfc', '--pty', '--lockstep', ...settings], { stdio: ['ignore', 'pipe', 'ignore'] });
  const pty = await new Promise((resolve, reject) => {
    let out = '';
    const timer = setTimeout(() => reject(new Error('vfc printed no pty path')), 10000);
    proc.stdout.on('data', (d) => {
      out += d;
      const line = out.split('\n').find((l) => l.startsWith('/dev/'));
      if (line) { clearTimeout(timer); resolve(line.trim()); }
    });
  });
  return { proc, pty };
}

async function launch() {
  return puppeteer.launch({
    executablePath: chromium,
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
      '--disable-background-networking', '--disable-component-update', '--disable-sync',
      '--no-first-run', '--disable-quic', `--user-data-dir=${path.join(work, 'profile')}`],
  });
}

// every console error, page error and request of a page
function watch(page) {
  const seen = { errors: [], requests: [] };
  page.on('console', (m) => { if (m.type() === 'error') seen.errors.push(m.text()); });
  page.on('pageerror', (e) => seen.errors.push(e.message));
  page.on('request', (r) => seen.requests.push(r.url()));
  return seen;
}

// each view of a loaded report page as a PNG: the series overlay (where the page has one), the
// first run's figures, its network and flight, and the replay part-way through the flight
async function takeScreenshots(page, dir) {
  fs.mkdirSync(dir, { recursive: true });
  for (const s of await page.$$('section')) {
    const title = await s.$eval('h2', (h) => h.textContent);
    const name = title.startsWith('Series') ? 'report_series' : title.startsWith('Run ') ? 'report_run'
      : title.startsWith('Champion network') ? 'report_network' : title.startsWith('Champion flight') ? 'report_flight' : null;
    if (!name) continue;
    // a long section (the overlay's five charts) to its first screenful
    await page.evaluate(() => window.scrollTo(0, 0));  // then the box is in page coordinates
    const box = await s.boundingBox();
    if (box.height > 1100) await page.screenshot({ path: path.join(dir, `${name}.png`), clip: { x: box.x, y: box.y, width: box.width, height: 1100 }, captureBeyondViewport: true });
    else await s.screenshot({ path: path.join(dir, `${name}.png`) });
  }
  await page.$eval('#replay-scrub', (s) => { s.value = String(Math.floor(Number(s.max) * 0.3)); s.dispatchEvent(new Event('input')); });
  await new Promise((r) => setTimeout(r, 200));
  await (await page.$('#replay')).screenshot({ path: path.join(dir, 'report_replay.png') });
}

// the README's pictures: a report of run directories the caller names, in the same browser
async function showcase(browser, dirs) {
  const html = path.join(work, 'showcase.html');
  execFileSync(args.neatpilot, ['report', ...dirs, '-o', html], { stdio: 'inherit' });
  const page = await browser.newPage();
  await page.setViewport({ width: 1200, height: 900 });
  const seen = watch(page);
  await page.goto(`file://${html}`);
  await page.waitForFunction('window.neatpilotReport && window.neatpilotReport.ready', { timeout: 60000 });
  await takeScreenshots(page, shots);
  check(seen.errors.length === 0, `showcase report: no console errors${seen.errors.length ? ': ' + seen.errors.join(' | ') : ''}`);
  await page.close();
}

async function staticReport(browser) {
  const a = path.join(work, 'run_a'), b = path.join(work, 'run_b'), c = path.join(work, 'run_c');
  train(a, ['--seed', '1']);
  train(b, ['--seed', '2']);
  // run c is a hybrid run: its best two of each generation re-fly on a lockstep device
  const vfc = await startVfc();
  train(c, ['--seed', '1', '--set', 'neat.activation=sigmoid', '--set', `train.reflight_fc=serial:${vfc.pty}`,
    '--set', 'hitl.lockstep=true', '--set', 'train.reflight_top=2']);
  vfc.proc.kill('SIGINT');
  const html = path.join(work, 'report.html');
  execFileSync(args.neatpilot, ['report', a, b, c, '-o', html, '--telemetry', path.join(a, 'champion_telemetry.csv')], { stdio: 'inherit' });

  const page = await browser.newPage();
  await page.setViewport({ width: 1200, height: 900 });
  const seen = watch(page);
  await page.goto(`file://${html}`);
  await page.waitForFunction('window.neatpilotReport && window.neatpilotReport.ready', { timeout: 30000 });
  const drawn = await page.evaluate(() => {
    const r = window.neatpilotReport;
    const plots = Object.fromEntries(Object.entries(r.plots).map(([k, p]) => [k, { data: p.data, labels: p.series.map((s) => s.label) }]));
    return {
      plots, network: r.network, species: r.speciesCount, series: r.series.map((s) => ({ label: s.label, runs: s.runs.map((x) => x.name) })),
      svgNodes: document.querySelectorAll('svg.network circle.node').length,
      svgEdges: document.querySelectorAll('svg.network path.edge').length,
      flights: r.flights.map((f) => f.name),
    };
  });
  const gens = csvColumns(path.join(a, 'generations.csv'));
  const p = drawn.plots;
  check(sameSeries(p.fitness.data[0], gens.generation), 'fitness plot: one point per generation of generations.csv');
  check(sameSeries(p.fitness.data[1], gens.best_fitness), 'fitness plot: best fitness as in generations.csv');
  check(sameSeries(p.fitness.data[2], gens.mean_fitness), 'fitness plot: mean fitness as in generations.csv');
  check(sameSeries(p.fitness.data[4], gens.succeeded), 'fitness plot: succeeded agents as in generations.csv');
  check(sameSeries(p.events.data[1], gens.crashes) && sameSeries(p.events.data[2], gens.boundary_exits) &&
        sameSeries(p.events.data[3], gens.deflection_events) && sameSeries(p.events.data[4], gens.alignment_events),
  'events plot: crashes, boundary exits, deflection and alignment events as in generations.csv');
  check(sameSeries(p.events.data[5], gens.mean_complexity), 'events plot: mean complexity as in generations.csv');
  const ids = new Set(gens.species_ids.flatMap((s) => String(s).split(' ')));
  check(drawn.species === ids.size && p.species.data.length === ids.size + 1, `species plot: one layer per species id (${ids.size})`);
  const totals = gens.species_sizes.map((s) => String(s).split(' ').map(Number).reduce((x, y) => x + y, 0));
  check(sameSeries(p.species.data[1], totals) && totals.every((t) => t === 12), 'species plot: the stack adds up to the population in every generation');
  check(p.validation && sameSeries(p.validation.data[1], gens.validation_fitness), 'validation plot: validation fitness as in generations.csv');

  const champion = JSON.parse(fs.readFileSync(path.join(a, 'champion.json'), 'utf8'));
  const enabled = champion.genome.connections.filter((x) => x.enabled).length;
  check(drawn.svgNodes === champion.genome.nodes.length && drawn.svgEdges === enabled,
    `network: ${champion.genome.nodes.length} nodes and ${enabled} enabled connections drawn`);

  const tel = csvColumns(path.join(a, 'champion_telemetry.csv'));
  const ft = p.flight_position.data[0];
  check(near(ft[0], tel.time_s[0]) && near(ft.at(-1), tel.time_s.at(-1)), 'flight plot: from the first to the last row of champion_telemetry.csv');
  const expectedRows = Math.floor(tel.time_s.at(-1) * 50);
  check(Math.abs(ft.length - expectedRows) <= 3, `flight plot: thinned to 50 rows a second (${ft.length} for ${tel.time_s.at(-1)} s)`);
  const row = tel.time_s.indexOf(ft[10]);
  check(row >= 0 && near(p.flight_position.data[3][10], tel.z_m[row]) && near(p.flight_position.data[6][10], tel.target_z_m[row]),
    'flight plot: height and target height as in champion_telemetry.csv');

  check(drawn.series.length === 2 && drawn.series.some((s) => s.runs.length === 2), `series: two, one with both seeds (${JSON.stringify(drawn.series)})`);
  const gb = csvColumns(path.join(b, 'generations.csv'));
  const mean = gens.best_fitness.map((v, i) => (v + gb.best_fitness[i]) / 2);
  const twoSeeds = drawn.series.findIndex((s) => s.runs.length === 2);
  const sb = p.series_best_fitness.data;
  check(sameSeries(sb[1 + 3 * twoSeeds], mean) &&
        sameSeries(sb[3 + 3 * twoSeeds], gens.best_fitness.map((v, i) => Math.min(v, gb.best_fitness[i]))),
  'series plot: mean and lowest best fitness across the two seeds');
  check(drawn.flights.length === 4 && drawn.flights.includes('champion_telemetry.csv'), 'replay: the three champions and the extra telemetry file');

  await takeScreenshots(page, path.join(work, 'screenshots'));
  await page.$eval('#replay-scrub', (s) => { s.value = '0'; s.dispatchEvent(new Event('input')); });

  // the replay: play moves the quad, pause stops it, the slider scrubs
  const before = await page.evaluate(() => window.neatpilotReport.replay.state());
  check(before.webgl, 'replay: WebGL is there');
  await page.select('#replay-speed', '2');
  await page.click('#replay-play');
  await page.waitForFunction('window.neatpilotReport.replay.state().time > Math.min(2, window.neatpilotReport.replay.duration() / 2)', { timeout: 20000 });
  await page.click('#replay-play');
  const after = await page.evaluate(() => window.neatpilotReport.replay.state());
  const moved = Math.hypot(...after.position.map((v, i) => v - before.position[i]));
  check(after.index > before.index && moved > 1e-4, `replay: the quad moved ${moved.toFixed(4)} m in ${after.time.toFixed(2)} s of flight`);
  const at = tel.time_s.indexOf(ft[after.index]);
  check(after.flight === 'champion of run_a' && at >= 0 && after.position.every((v, i) => near(v, tel[['x_m', 'y_m', 'z_m'][i]][at])),
    'replay: the quad stands where its telemetry row says');
  const paused = await page.evaluate(() => window.neatpilotReport.replay.state());
  await new Promise((r) => setTimeout(r, 300));
  const still = await page.evaluate(() => window.neatpilotReport.replay.state());
  check(!paused.playing && still.time === paused.time, 'replay: pause holds the quad');
  await page.$eval('#replay-scrub', (s) => { s.value = '20'; s.dispatchEvent(new Event('input')); });
  const scrubbed = await page.evaluate(() => window.neatpilotReport.replay.state());
  check(scrubbed.index === 20 && near(scrubbed.time, ft[20]), 'replay: the slider moves to its row');

  // run c's re-flights: the picker shows its charts, the bench's numbers are reflights.csv's
  await page.select('#run-picker', '2');
  const reflown = await page.evaluate(() => {
    const p = window.neatpilotReport.plots.reflights;
    return p ? p.data : null;
  });
  const rc = csvColumns(path.join(c, 'reflights.csv'));
  const best = (name) => rc[name].filter((_, i) => rc.rank[i] === 1);
  check(reflown && sameSeries(reflown[0], [1, 2, 3, 4]) && sameSeries(reflown[1], best('loopback_fitness')) &&
        sameSeries(reflown[2], best('bench_fitness')) && sameSeries(reflown[3], best('bench_succeeded')),
  'reflights plot: the best genome\'s loopback and bench fitness per generation as in reflights.csv');
  check(reflown && sameSeries(reflown[1], reflown[2]), 'reflights plot: on a lockstep device the bench gives the loopback\'s fitness');

  const foreign = seen.requests.filter((u) => u !== `file://${html}` && !u.startsWith('data:') && !u.startsWith('blob:'));
  check(foreign.length === 0, `no network requests (${foreign.length ? foreign.join(' ') : 'only the page itself'})`);
  check(seen.errors.length === 0, `no console errors${seen.errors.length ? ': ' + seen.errors.join(' | ') : ''}`);
  await page.close();
}

// two fc-response files of the loopback (with and without angle mode's stick feedforward), and
// one written before the step's trace was recorded: the page overlays their numbers
async function responseReport(browser) {
  const files = [];
  for (const [name, extra] of [['feedforward.json', []], ['no_feedforward.json', ['--set', 'fc.level_f=0']]]) {
    const file = path.join(work, name);
    fs.writeFileSync(file, execFileSync(args.neatpilot, ['fc-response', '--axes', 'roll,yaw', '--json', ...extra]));
    files.push(file);
  }
  const older = JSON.parse(fs.readFileSync(files[1], 'utf8'));
  delete older.axes.roll.step_response;
  delete older.axes.yaw;
  files.push(path.join(work, 'older.json'));
  fs.writeFileSync(files[2], JSON.stringify(older));
  const html = path.join(work, 'responses.html');
  execFileSync(args.neatpilot, ['report', ...files.flatMap((f) => ['--fc-response', f]), '-o', html], { stdio: 'inherit' });
  const page = await browser.newPage();
  await page.setViewport({ width: 1200, height: 900 });
  const seen = watch(page);
  await page.goto(`file://${html}`);
  await page.waitForFunction('window.neatpilotReport && window.neatpilotReport.ready', { timeout: 30000 });
  const drawn = await page.evaluate(() => ({
    plots: Object.fromEntries(Object.entries(window.neatpilotReport.plots).map(([k, p]) => [k, { data: p.data, labels: p.series.map((s) => s.label) }])),
    rows: document.querySelectorAll('table.response-figures tr').length,
  }));
  const j = files.slice(0, 2).map((f) => JSON.parse(fs.readFileSync(f, 'utf8')));
  const p = drawn.plots;
  const roll = j.map((x) => x.axes.roll);
  check(p.response_roll_step && p.response_roll_step.labels.length === 3 && p.response_roll_step.labels[1] === 'feedforward.json',
    `fc-response step plot: one line per file with a trace (${p.response_roll_step ? p.response_roll_step.labels.slice(1).join(', ') : 'none'})`);
  const step = p.response_roll_step ? p.response_roll_step.data : [[], []];
  const shown = step[0].length;
  check(shown > 900 && near(step[0][1], roll[0].step_response.dt_ms) && sameSeries(step[1], roll[0].step_response.normalised.slice(0, shown)) &&
        sameSeries(step[2], roll[1].step_response.normalised.slice(0, shown)),
  `fc-response step plot: each file's normalised response from the step on (${shown} points)`);
  const gain = p.response_roll_gain ? p.response_roll_gain.data : [[]];
  check(gain.length === 4 && sameSeries(gain[0], roll[0].frequency_response.map((b) => b.hz)) &&
        [0, 1].every((i) => sameSeries(gain[1 + i], roll[i].frequency_response.map((b) => b.gain_db))) &&
        sameSeries(gain[3], older.axes.roll.frequency_response.map((b) => b.gain_db)),
  'fc-response gain plot: every file\'s bands, the older one\'s too');
  const phase = p.response_roll_phase ? p.response_roll_phase.data : [[]];
  check(phase.length === 4 && sameSeries(phase[1], roll[0].frequency_response.map((b) => b.phase_deg)),
    'fc-response phase plot: the bands\' phase');
  check(p.response_yaw_gain && p.response_yaw_gain.data.length === 3, 'fc-response: the yaw axis drawn for the two files that have it');
  // the table: its header, then a row per file and axis (2 + 2 + 1)
  check(drawn.rows === 6, `fc-response table: a row per file and axis (${drawn.rows - 1})`);
  check(seen.errors.length === 0, `fc-response report: no console errors${seen.errors.length ? ': ' + seen.errors.join(' | ') : ''}`);
  await page.screenshot({ path: path.join(shots, 'report_fc_response.png'), clip: { x: 0, y: 0, width: 1200, height: 900 } });
  await page.close();
  // a file that is not fc-response output: a clear error naming it
  const bad = path.join(work, 'bad.json');
  fs.writeFileSync(bad, JSON.stringify({ fc: 'x', axes: { roll: { step: {} } } }));
  let message = '';
  try {
    execFileSync(args.neatpilot, ['report', '--fc-response', bad, '-o', path.join(work, 'bad.html')], { stdio: 'pipe' });
  } catch (e) {
    message = String(e.stderr);
  }
  check(message.includes('bad.json') && message.includes('frequency_response'), `fc-response: a malformed file is refused by name (${message.trim()})`);
}

// text from runs (a setting's value, a directory's name) reaches the page as text, never as
// markup, and the page's policy refuses inline handlers that would come in any other way
async function hostileReport(browser) {
  const a = path.join(work, 'run_a');
  const d = path.join(work, 'run_<img src=x onerror="window.__injected=1">');
  train(d, ['--seed', '1', '--set', 'airframe.name=x<img src=y onerror=window.__injected=2>']);
  const html = path.join(work, 'hostile.html');
  execFileSync(args.neatpilot, ['report', a, d, '-o', html], { stdio: 'inherit' });
  const page = await browser.newPage();
  const seen = watch(page);
  await page.goto(`file://${html}`);
  await page.waitForFunction('window.neatpilotReport && window.neatpilotReport.ready', { timeout: 30000 });
  await new Promise((r) => setTimeout(r, 300));
  const shown = await page.evaluate(() => ({
    injected: window.__injected,
    images: document.querySelectorAll('#content img').length,
    text: document.getElementById('content').textContent,
    policy: (document.querySelector('meta[http-equiv="Content-Security-Policy"]') || {}).content || '',
  }));
  check(shown.injected === undefined && shown.images === 0, `hostile names: no markup ran or was made (${shown.injected}, ${shown.images} images)`);
  check(shown.text.includes('name=x<img src=y onerror=window.__injected=2>') && shown.text.includes('run_<img src=x'),
    'hostile names: shown as the literal text they are');
  check(seen.errors.length === 0, `hostile names: no console errors${seen.errors.length ? ': ' + seen.errors.join(' | ') : ''}`);
  const scriptSrc = (shown.policy.match(/script-src ([^;]*)/) || [])[1] || '';
  check(shown.policy.includes("default-src 'none'") && /^'sha256-[A-Za-z0-9+/=]+'$/.test(scriptSrc),
    `the page carries its policy: its one script by hash (${scriptSrc.slice(0, 24)}...)`);
  await page.evaluate(() => document.body.insertAdjacentHTML('beforeend', '<img src="x" onerror="window.__csp=1">'));
  await new Promise((r) => setTimeout(r, 500));
  check(await page.evaluate(() => window.__csp === undefined), 'the policy refuses an inline handler that reaches the page');
  await page.close();
}

async function livePage(browser) {
  const dir = path.join(work, 'live');
  const trainer = spawn(args.neatpilot, ['train', ...small, '--set', 'scenario.duration_s=20', '--generations', '400', '--seed', '3', '--out', dir, '--serve', '0'], { stdio: ['ignore', 'pipe', 'pipe'] });
  let stderr = '';
  const url = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`no "serving" line: ${stderr}`)), 30000);
    trainer.stderr.on('data', (d) => {
      stderr += d;
      const m = stderr.match(/serving (http:\/\/127\.0\.0\.1:\d+\/)/);
      if (m) { clearTimeout(timer); resolve(m[1]); }
    });
    trainer.on('exit', (code) => reject(new Error(`train exited ${code}: ${stderr}`)));
  });
  check(true, `live: train --serve listens at ${url}`);
  const page = await browser.newPage();
  await page.setViewport({ width: 1200, height: 900 });
  const seen = watch(page);
  const response = await page.goto(url);
  const policy = response.headers()['content-security-policy'] || '';
  check(policy.includes("default-src 'none'") && policy.includes("script-src 'sha256-"), `live: the server sends the page's policy (${policy.slice(0, 40)}...)`);
  await page.waitForFunction('window.neatpilotReport && window.neatpilotReport.ready', { timeout: 30000 });
  const first = await page.evaluate(() => window.neatpilotReport.generationsShown);
  await page.waitForFunction((n) => window.neatpilotReport.generationsShown > n + 1 && window.neatpilotReport.updates >= 2, { timeout: 60000 }, first);
  const shown = await page.evaluate(() => ({ n: window.neatpilotReport.generationsShown, x: window.neatpilotReport.plots.fitness.data[0], best: window.neatpilotReport.plots.fitness.data[1] }));
  const rows = csvColumns(path.join(dir, 'generations.csv'));
  check(shown.n > first && rows.generation.length >= shown.n && sameSeries(shown.best, rows.best_fitness.slice(0, shown.x.length)),
    `live: the page went from ${first} to ${shown.n} generations as they finished, with generations.csv's numbers`);
  await page.waitForFunction(() => (window.neatpilotReport.liveFlights || 0) >= 1 && window.neatpilotReport.replay.state().time > 0.5, { timeout: 60000 });
  const live = await page.evaluate(() => window.neatpilotReport.replay.state());
  check(live.flight === 'live: champion so far' && live.playing, `live: the champion's flight plays in 3-D (at ${live.time.toFixed(2)} s)`);
  await page.screenshot({ path: path.join(shots, 'live.png'), clip: { x: 0, y: 0, width: 1200, height: 900 } });
  await (await page.$('#replay')).screenshot({ path: path.join(shots, 'live_replay.png') });
  const foreign = seen.requests.filter((u) => !u.startsWith(url));
  check(foreign.length === 0, `live: requests to the server only (${foreign.join(' ') || 'none elsewhere'})`);
  check(seen.errors.length === 0, `live: no console errors${seen.errors.length ? ': ' + seen.errors.join(' | ') : ''}`);
  await page.close();
  trainer.kill('SIGINT');
  const code = await new Promise((resolve) => trainer.on('exit', (c) => resolve(c)));
  check(code === 130 && fs.existsSync(path.join(dir, 'checkpoint.json')), `live: Ctrl-C ends train --serve with its checkpoint (exit ${code})`);
}

(async () => {
  const browser = await launch();
  try {
    await staticReport(browser);
    await responseReport(browser);
    await hostileReport(browser);
    await livePage(browser);
    if (showcaseDirs.length) await showcase(browser, showcaseDirs);
  } finally {
    await browser.close();
  }
  console.log(failures === 0 ? 'report page: all checks passed' : `report page: ${failures} checks failed`);
  process.exit(failures === 0 ? 0 : 1);
})().catch((e) => {
  console.error(e);
  process.exit(1);
});
