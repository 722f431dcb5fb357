// Run directories as the page sees them, and runs grouped into series: runs whose settings
// differ only in their seed belong to one series, labelled by the settings that tell the series
// apart.
import { parseCsv, parseIni } from './csv.js';

// settings that do not make a run a different experiment
const notPartOfSeries = new Set(['train.seed', 'train.threads']);

export function loadRun(raw) {
  const generations = parseCsv(raw.generations_csv);
  // the best fitness any generation has reached so far: the curve the paper's figures read as
  // progress, where each generation's best flies its own episodes
  let best = -Infinity;
  generations.columns.best_so_far = (generations.columns.best_fitness || []).map((v) => {
    if (typeof v === 'number') best = Math.max(best, v);
    return Number.isFinite(best) ? best : null;
  });
  return {
    name: raw.name,
    dir: raw.dir,
    config: parseIni(raw.config_ini),
    generations,
    timing: parseCsv(raw.timing_csv),
    reflights: raw.reflights_csv ? parseCsv(raw.reflights_csv) : null,
    champion: raw.champion || null,
    summary: raw.summary || null,
    telemetry: raw.telemetry_csv ? parseCsv(raw.telemetry_csv) : null,
    wallSeconds: raw.wall_s ?? null,
  };
}

export function groupRuns(runs) {
  const groups = new Map();
  for (const run of runs) {
    const key = Object.keys(run.config)
      .filter((k) => !notPartOfSeries.has(k))
      .sort()
      .map((k) => `${k}=${run.config[k]}`)
      .join('\n');
    if (!groups.has(key)) groups.set(key, { runs: [], config: run.config });
    groups.get(key).runs.push(run);
  }
  const list = [...groups.values()];
  // the label: the settings in which this series differs from any other
  const differing = new Set();
  for (const a of list) {
    for (const b of list) {
      for (const k of new Set([...Object.keys(a.config), ...Object.keys(b.config)])) {
        if (!notPartOfSeries.has(k) && a.config[k] !== b.config[k]) differing.add(k);
      }
    }
  }
  const shown = [...differing].sort();
  for (const g of list) {
    const parts = shown.slice(0, 3).map((k) => `${k.split('.').pop()}=${g.config[k] ?? '-'}`);
    if (shown.length > 3) parts.push(`+${shown.length - 3} more`);
    g.label = parts.length ? parts.join(' ') : g.runs[0].name;
  }
  return list;
}

// per generation across the runs of one series: mean, lowest and highest of a column
export function spread(runs, column) {
  const length = Math.max(...runs.map((r) => r.generations.rows));
  const x = [], mean = [], low = [], high = [];
  for (let g = 0; g < length; ++g) {
    const values = runs
      .map((r) => (r.generations.columns[column] || [])[g])
      .filter((v) => typeof v === 'number');
    x.push(g + 1);
    if (values.length === 0) {
      mean.push(null);
      low.push(null);
      high.push(null);
      continue;
    }
    mean.push(values.reduce((a, b) => a + b, 0) / values.length);
    low.push(Math.min(...values));
    high.push(Math.max(...values));
  }
  return { x, mean, low, high };
}

// species sizes per generation by species id (older runs have no ids: then by rank)
export function speciesSeries(run) {
  const sizes = run.generations.columns.species_sizes || [];
  const ids = run.generations.columns.species_ids || [];
  const bySpecies = new Map();
  const rows = run.generations.rows;
  for (let g = 0; g < rows; ++g) {
    const s = String(sizes[g] ?? '').split(' ').filter(Boolean).map(Number);
    const id = String(ids[g] ?? '').split(' ').filter(Boolean);
    s.forEach((n, k) => {
      const key = id.length === s.length ? id[k] : `rank ${k + 1}`;
      if (!bySpecies.has(key)) bySpecies.set(key, new Array(rows).fill(0));
      bySpecies.get(key)[g] = n;
    });
  }
  return bySpecies;
}
