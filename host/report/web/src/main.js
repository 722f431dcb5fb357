// The neatpilot report page: run directories as the paper's figures, the champion's network and
// flight, a 3-D replay, and (served by `neatpilot train --serve` or `neatpilot serve`) the same
// page updating while a run trains.
import { parseCsv } from './csv.js';
import { drawNetwork } from './network.js';
import { colour, lineChart, stackedSpec, textTable } from './plots.js';
import { Replay } from './replay.js';
import { renderResponses } from './responses.js';
import { groupRuns, loadRun, speciesSeries, spread } from './runs.js';

const report = { plots: {}, runs: [], series: [], replay: null, generationsShown: 0, ready: false, updates: 0 };
window.neatpilotReport = report;

const $ = (id) => document.getElementById(id);

function section(parent, title, note) {
  const s = document.createElement('section');
  const h = document.createElement('h2');
  h.textContent = title;
  s.appendChild(h);
  if (note) {
    const p = document.createElement('p');
    p.className = 'note';
    p.textContent = note;
    s.appendChild(p);
  }
  parent.appendChild(s);
  return s;
}

// runs written before the outcome was called "succeeded" everywhere
const kEarlierColumnNames = { succeeded: 'hovering', validation_succeeded: 'validation_hovered', bench_succeeded: 'bench_hovered' };

function columnOf(columns, name) {
  return columns[name] || columns[kEarlierColumnNames[name]];
}

function column(run, name) {
  return columnOf(run.generations.columns, name) || [];
}

function generationAxis(run) {
  return column(run, 'generation');
}

function sum(values) {
  return values.reduce((a, b) => a + (typeof b === 'number' ? b : 0), 0);
}

function trainingWall(run) {
  return sum(run.timing.columns.wall_s || []);
}

function fmt(v, digits = 1) {
  return typeof v === 'number' && Number.isFinite(v) ? v.toFixed(digits) : '-';
}

function minutes(s) {
  const t = Math.round(s);
  return `${Math.floor(t / 60)}:${String(t % 60).padStart(2, '0')}`;
}

// several series: mean and spread across each one's seeds
function renderSeries(root) {
  const s = section(root, 'Series across seeds',
    'Each series is the runs whose settings differ only in the seed; the line is their mean per ' +
    'generation, the band their lowest to highest.');
  // cells as text nodes: labels and run names come from settings and directory names
  textTable(s, ['series', 'runs', 'best fitness reached (mean, range)', 'final best fitness (mean, range)',
    'final agents that succeeded (mean)', 'training wall per run'], report.series.map((g) => {
    const reached = g.runs.map((r) => column(r, 'best_so_far').at(-1));
    const finals = g.runs.map((r) => column(r, 'best_fitness').at(-1));
    const succeeded = g.runs.map((r) => column(r, 'succeeded').at(-1));
    const walls = g.runs.map(trainingWall);
    return [g.label, g.runs.map((r) => r.name).join(', '),
      `${fmt(sum(reached) / reached.length)} (${fmt(Math.min(...reached))}-${fmt(Math.max(...reached))})`,
      `${fmt(sum(finals) / finals.length)} (${fmt(Math.min(...finals))}-${fmt(Math.max(...finals))})`,
      fmt(sum(succeeded) / succeeded.length),
      `${minutes(Math.min(...walls))}-${minutes(Math.max(...walls))}`];
  }));
  for (const [name, columnName, yLabel] of [
    ['series_best_so_far', 'best_so_far', 'best fitness so far'],
    ['series_best_fitness', 'best_fitness', 'best fitness'],
    ['series_mean_fitness', 'mean_fitness', 'mean fitness'],
    ['series_succeeded', 'succeeded', 'agents that succeeded'],
    ['series_mean_complexity', 'mean_complexity', 'mean complexity'],
  ]) {
    const spreads = report.series.map((g) => spread(g.runs, columnName));
    const x = spreads.reduce((a, b) => (b.x.length > a.length ? b.x : a), []);
    const pad = (v) => x.map((_, i) => (i < v.length ? v[i] : null));
    const series = [], bands = [];
    spreads.forEach((sp, i) => {
      const c = colour(i);
      const label = report.series[i].label;
      series.push({ label: `${label} mean`, stroke: c, width: 2, values: pad(sp.mean) });
      series.push({ label: `${label} high`, stroke: c + '55', width: 0.5, values: pad(sp.high) });
      series.push({ label: `${label} low`, stroke: c + '55', width: 0.5, values: pad(sp.low) });
      bands.push({ series: [3 * i + 2, 3 * i + 3], fill: c + '22' });
    });
    report.plots[name] = lineChart(s, { title: `${yLabel} per generation`, xLabel: 'generation', yLabel, x, series, bands });
  }
}

// the run's figures as chart specs: created once, and in a live page given new data in place
function runChartSpecs(run) {
  const x = generationAxis(run);
  const specs = [];
  specs.push(['fitness', {
    title: 'Fitness and agents that succeeded per generation (paper Figures 5 and 7)',
    xLabel: 'generation', yLabel: 'fitness', y2Label: 'agents', x,
    series: [
      { label: 'best', stroke: colour(0), width: 2, values: column(run, 'best_fitness') },
      { label: 'mean', stroke: colour(2), values: column(run, 'mean_fitness') },
      { label: 'median', stroke: colour(7), dash: [4, 3], values: column(run, 'median_fitness') },
      { label: 'agents that succeeded', stroke: colour(3), scale: 'y2', values: column(run, 'succeeded') },
    ],
  }]);
  specs.push(['events', {
    title: 'Events and mean complexity per generation (paper Figures 6 and 8)',
    xLabel: 'generation', yLabel: 'episodes with the event', y2Label: 'nodes + connections', x,
    series: [
      { label: 'crashes', stroke: colour(1), values: column(run, 'crashes') },
      { label: 'boundary exits', stroke: colour(4), values: column(run, 'boundary_exits') },
      { label: 'deflection events', stroke: colour(3), values: column(run, 'deflection_events') },
      { label: 'alignment events', stroke: colour(5), values: column(run, 'alignment_events') },
      { label: 'mean complexity', stroke: colour(0), width: 2, scale: 'y2', values: column(run, 'mean_complexity') },
    ],
  }]);
  const layers = [...speciesSeries(run).entries()].map(([id, values], i) => ({
    label: /^\d+$/.test(id) ? `species ${id}` : id, values, colour: colour(i),
  }));
  specs.push(['species', stackedSpec({
    title: 'Species sizes per generation (stacked)', xLabel: 'generation', yLabel: 'genomes', x, layers,
  })]);
  if (column(run, 'validation_fitness').some((v) => typeof v === 'number')) {
    specs.push(['validation', {
      title: 'Validation: the generation\'s best on held-out episodes',
      xLabel: 'generation', yLabel: 'fitness', y2Label: 'episodes', x,
      series: [
        { label: 'validation fitness', stroke: colour(0), width: 2, values: column(run, 'validation_fitness') },
        { label: 'succeeded', stroke: colour(3), scale: 'y2', values: column(run, 'validation_succeeded') },
        { label: 'completed', stroke: colour(2), scale: 'y2', values: column(run, 'validation_completed') },
      ],
    }]);
  }
  const reflown = reflightColumns(run, x);
  if (reflown) {
    specs.push(['reflights', {
      title: 'Re-flown on the bench: the generation\'s best on the loopback and on the bench FCs',
      xLabel: 'generation', yLabel: 'fitness', y2Label: 'episodes', x,
      series: [
        { label: 'loopback fitness', stroke: colour(0), width: 2, points: true, values: reflown.loopback },
        { label: 'bench fitness', stroke: colour(1), width: 2, points: true, values: reflown.bench },
        { label: 'succeeded on the bench', stroke: colour(3), scale: 'y2', points: true, values: reflown.succeeded },
      ],
    }]);
  }
  return specs;
}

// reflights.csv's rank-1 rows on the generation axis (null where a generation was not re-flown)
function reflightColumns(run, x) {
  const r = run.reflights;
  if (!r || r.rows === 0) return null;
  const c = r.columns;
  const at = new Map();
  c.generation.forEach((g, i) => { if (c.rank[i] === 1) at.set(g, i); });
  const pick = (name) => x.map((g) => (at.has(g) ? columnOf(c, name)[at.get(g)] : null));
  return { loopback: pick('loopback_fitness'), bench: pick('bench_fitness'), succeeded: pick('bench_succeeded') };
}

// what a run's page shows apart from the charts' numbers: when it changes, the page is rebuilt
function runShape(run) {
  return JSON.stringify({
    specs: runChartSpecs(run).map(([name, spec]) => [name, spec.series.length]),
    champion: run.champion ? run.champion.generation : null,
    flight: run.telemetry ? run.telemetry.rows : 0,
  });
}

function renderRun(root, run) {
  const s = section(root, `Run ${run.name}`, run.dir);
  for (const [name, spec] of runChartSpecs(run)) report.plots[name] = lineChart(s, spec);
  report.speciesCount = speciesSeries(run).size;
  if (run.champion && run.champion.genome) {
    const n = section(root, 'Champion network',
      `generation ${run.champion.generation}, fitness ${fmt(run.champion.genome.fitness)}`);
    report.network = drawNetwork(n, run.champion);
  }
  if (run.telemetry && run.telemetry.rows > 0) renderFlight(root, run.telemetry, `Champion flight (${run.name})`);
}

// a live page's new numbers into the charts it has; false when the page must be rebuilt
function updateInPlace(data) {
  const runs = data.runs.map(loadRun);
  if (runs.length !== 1 || report.runs.length !== 1 || runs[0].name !== report.runs[0].name) return false;
  if (runShape(runs[0]) !== runShape(report.runs[0])) return false;
  report.runs = runs;
  report.series = groupRuns(runs);
  report.generationsShown = runs[0].generations.rows;
  for (const [name, spec] of runChartSpecs(runs[0])) {
    report.plots[name].setData([spec.x, ...spec.series.map((x) => x.values)]);
  }
  $('summary').textContent = `${runs[0].name}: ${runs[0].generations.rows} generations`;
  return true;
}

function renderFlight(root, telemetry, title) {
  const s = section(root, title, 'the champion\'s own episode, flown again at the end of the run');
  const c = telemetry.columns;
  const x = c.time_s;
  const has = (n) => Array.isArray(c[n]);
  const pos = [
    { label: 'x', stroke: colour(0), values: c.x_m },
    { label: 'y', stroke: colour(1), values: c.y_m },
    { label: 'z', stroke: colour(2), values: c.z_m },
  ];
  if (has('target_x_m')) {
    pos.push({ label: 'target x', stroke: colour(0), dash: [5, 4], values: c.target_x_m });
    pos.push({ label: 'target y', stroke: colour(1), dash: [5, 4], values: c.target_y_m });
    pos.push({ label: 'target z', stroke: colour(2), dash: [5, 4], values: c.target_z_m });
  }
  report.plots.flight_position = lineChart(s, { title: 'Position against target', xLabel: 's', yLabel: 'm', x, series: pos });
  report.plots.flight_attitude = lineChart(s, {
    title: 'Attitude', xLabel: 's', yLabel: 'degrees', x,
    series: [
      { label: 'roll', stroke: colour(0), values: c.roll_deg },
      { label: 'pitch', stroke: colour(1), values: c.pitch_deg },
      { label: 'yaw', stroke: colour(2), values: c.yaw_deg },
    ],
  });
  report.plots.flight_sticks = lineChart(s, {
    title: 'Sticks', xLabel: 's', yLabel: 'us', x,
    series: ['throttle', 'yaw', 'pitch', 'roll'].map((n, i) => ({ label: n, stroke: colour(i), values: c[`${n}_us`] })),
  });
  report.plots.flight_motors = lineChart(s, {
    title: 'Motor outputs', xLabel: 's', yLabel: '0..1', x,
    series: [1, 2, 3, 4].map((m) => ({ label: `motor ${m}`, stroke: colour(m - 1), values: c[`m${m}`] })),
  });
}

function flightOf(name, telemetry, config) {
  const num = (k, d) => (config && config[k] !== undefined ? Number(config[k]) : d);
  const bounds = {
    min: [num('bounds.min_x_m', -10), num('bounds.min_y_m', -10), Math.max(0, num('bounds.min_z_m', 0))],
    max: [num('bounds.max_x_m', 10), num('bounds.max_y_m', 10), num('bounds.max_z_m', 10)],
  };
  let waypoints = [[num('scenario.target_x_m', 0), num('scenario.target_y_m', 0), num('scenario.target_z_m', 1.5)]];
  const kind = config ? config['task.kind'] : 'hover';
  if (kind === 'waypoints' && config['waypoints.course']) {
    waypoints = config['waypoints.course'].split(';').map((w) => w.trim().split(/\s+/).map(Number)).filter((w) => w.length === 3);
  }
  const radius = kind === 'waypoints' ? num('waypoints.arrival_radius_m', 0.3) : num('scenario.hover_radius_m', 0.3);
  return { name, telemetry, bounds, waypoints, hoverRadius: radius };
}

function renderReplay(root) {
  const s = section(root, '3-D replay',
    'Drag to turn the view, scroll to zoom; the follow camera keeps the quad in the middle. ' +
    'Any telemetry CSV from `neatpilot fly --telemetry` can be opened here.');
  s.id = 'replay';
  const bar = document.createElement('div');
  bar.className = 'controls';
  bar.innerHTML = '<select id="replay-flight"></select> <button id="replay-play">play</button> ' +
    '<input id="replay-scrub" type="range" min="0" max="0" value="0"> <span id="replay-clock"></span> ' +
    '<label>speed <select id="replay-speed"><option>0.25</option><option>0.5</option>' +
    '<option selected>1</option><option>2</option><option>4</option><option>8</option></select></label> ' +
    '<label><input id="replay-follow" type="checkbox" checked> follow</label> ' +
    '<label>open telemetry <input id="replay-file" type="file" accept=".csv"></label>';
  s.appendChild(bar);
  const view = document.createElement('div');
  view.className = 'view';
  s.appendChild(view);
  const controls = { play: $('replay-play'), scrub: $('replay-scrub'), clock: $('replay-clock') };
  const replay = new Replay(view, controls);
  report.replay = replay;
  report.flights = [];
  controls.play.addEventListener('click', () => replay.setPlaying(!replay.playing));
  controls.scrub.addEventListener('input', () => replay.show(Number(controls.scrub.value)));
  $('replay-speed').addEventListener('change', (e) => { replay.speed = Number(e.target.value); });
  $('replay-follow').addEventListener('change', (e) => {
    replay.follow = e.target.checked;
    replay.dirty = true;
  });
  $('replay-flight').addEventListener('change', (e) => replay.load(report.flights[Number(e.target.value)]));
  $('replay-file').addEventListener('change', async (e) => {
    const file = e.target.files[0];
    if (!file) return;
    const telemetry = parseCsv(await file.text());
    if (!telemetry.columns.time_s || !telemetry.columns.x_m) {
      controls.clock.textContent = `${file.name} is not a neatpilot telemetry file`;
      return;
    }
    addFlight(flightOf(file.name, telemetry, report.runs[0] ? report.runs[0].config : null), true);
  });
}

function addFlight(flight, select) {
  const existing = report.flights.findIndex((f) => f.name === flight.name);
  const index = existing >= 0 ? existing : report.flights.length;
  report.flights[index] = flight;
  const picker = $('replay-flight');
  if (existing < 0) {
    const o = document.createElement('option');
    o.value = String(index);
    o.textContent = flight.name;
    picker.appendChild(o);
  }
  if (select || report.flights.length === 1) {
    picker.value = String(index);
    report.replay.load(flight);
  }
}

function render(data) {
  const root = $('content');
  root.textContent = '';
  for (const p of Object.values(report.plots)) p.destroy();
  report.plots = {};
  report.runs = data.runs.map(loadRun);
  report.series = groupRuns(report.runs);
  report.generationsShown = sum(report.runs.map((r) => r.generations.rows));
  const header = $('summary');
  const lengths = [...new Set(report.runs.map((r) => r.generations.rows))];
  header.textContent = report.runs.length === 0 ? 'no runs yet' : report.runs.length <= 3 ?
    report.runs.map((r) => `${r.name}: ${r.generations.rows} generations`).join(' | ') :
    `${report.runs.length} runs in ${report.series.length} series, ` +
    `${lengths.length === 1 ? lengths[0] : `${Math.min(...lengths)}-${Math.max(...lengths)}`} generations each`;
  if (report.runs.length > 1) renderSeries(root);
  if ((data.responses || []).length > 0) {
    renderResponses(section(root, 'FC response',
      'fc-response files overlaid: the steps\' mean response and the chirp\'s gain, phase and coherence per axis'),
    data.responses, report.plots);
  }
  const picker = $('run-picker');
  picker.textContent = '';
  report.runs.forEach((r, i) => {
    const o = document.createElement('option');
    o.value = String(i);
    o.textContent = r.name;
    picker.appendChild(o);
  });
  picker.parentElement.style.display = report.runs.length > 1 ? '' : 'none';
  if (report.runs.length === 0 && (data.responses || []).length > 0) header.textContent = `${data.responses.length} FC response file${data.responses.length === 1 ? '' : 's'}`;
  const runRoot = document.createElement('div');
  root.appendChild(runRoot);
  const showRun = (i) => {
    runRoot.textContent = '';
    for (const k of Object.keys(report.plots)) {
      if (!k.startsWith('series_') && !k.startsWith('response_')) {
        report.plots[k].destroy();
        delete report.plots[k];
      }
    }
    if (report.runs[i]) renderRun(runRoot, report.runs[i]);
  };
  picker.onchange = () => showRun(Number(picker.value));
  showRun(0);
}

function addRunFlights(data) {
  report.runs.forEach((r, i) => {
    if (r.telemetry && r.telemetry.rows > 0) addFlight(flightOf(`champion of ${r.name}`, r.telemetry, r.config), false);
    if (i === 0 && data.runs[0]) report.config = r.config;
  });
  for (const f of data.flights || []) {
    addFlight(flightOf(f.name, parseCsv(f.telemetry_csv), report.runs[0] ? report.runs[0].config : null), false);
  }
}

async function live(data) {
  const banner = $('live');
  banner.style.display = '';
  let shownGenerations = report.generationsShown;
  let shownFlight = -1;
  const poll = async () => {
    let status;
    try {
      status = await (await fetch('/api/status', { cache: 'no-store' })).json();
    } catch (e) {
      banner.textContent = 'live: the server has stopped (the run ended or was interrupted)';
      return;
    }
    banner.textContent = `live: ${status.generations} generations so far` +
      (status.flight_generation > 0 ? `; replaying the champion of generation ${status.flight_generation}` : '');
    if (status.generations !== shownGenerations) {
      const fresh = await (await fetch('/api/data', { cache: 'no-store' })).json();
      if (!updateInPlace(fresh)) render(fresh);
      shownGenerations = report.generationsShown;
      report.updates += 1;
    }
    if (status.flight !== shownFlight && status.flight > 0) {
      const flight = await (await fetch('/api/flight', { cache: 'no-store' })).json();
      shownFlight = status.flight;
      if (flight.error) {
        banner.textContent += ` (the champion's flight failed: ${flight.error})`;
        setTimeout(poll, 1000);
        return;
      }
      const cfg = report.runs[0] ? report.runs[0].config : null;
      const current = report.replay.flight;
      const follow = !current || current.name.startsWith('live');
      addFlight(flightOf('live: champion so far', parseCsv(flight.telemetry_csv), cfg), follow);
      // a new champion starts playing at once: the view the paper's users watched
      if (follow) report.replay.setPlaying(true);
      report.liveFlights = (report.liveFlights || 0) + 1;
    }
    setTimeout(poll, 1000);
  };
  await poll();
}

async function start() {
  const data = JSON.parse($('neatpilot-data').textContent);
  document.title = data.title || 'neatpilot report';
  $('title').textContent = data.title || 'neatpilot report';
  render(data);
  renderReplay($('replay-root'));
  addRunFlights(data);
  report.ready = true;
  if (data.live) await live(data);
}

start().catch((e) => {
  $('content').textContent = `The report could not be drawn: ${e.message}`;
  throw e;
});
