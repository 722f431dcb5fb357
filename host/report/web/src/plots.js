// The page's charts, each a uPlot instance kept by name so that a reader (or the page test) can
// compare what is drawn with the run's files.
import uPlot from 'uplot';

export const palette = [
  '#1f77b4', '#d62728', '#2ca02c', '#ff7f0e', '#9467bd', '#8c564b', '#e377c2', '#17becf',
  '#bcbd22', '#7f7f7f',
];

export function colour(i) {
  return palette[i % palette.length];
}

function widthOf(el) {
  return Math.max(320, Math.min(el.clientWidth || 640, 900) - 10);
}

// a table of text cells (never markup: names come from files and settings), a header row first
export function textTable(parent, header, rows, className) {
  const t = document.createElement('table');
  if (className) t.className = className;
  for (const [tag, cells] of [['th', header], ...rows.map((r) => ['td', r])]) {
    const tr = document.createElement('tr');
    for (const text of cells) {
      const cell = document.createElement(tag);
      cell.textContent = text;
      tr.appendChild(cell);
    }
    t.appendChild(tr);
  }
  parent.appendChild(t);
  return t;
}

// one chart: x (logarithmic where xLog) and any number of series, an optional second y axis for
// counts
export function lineChart(el, { title, xLabel, yLabel, y2Label, x, xLog, series, bands, height, legend }) {
  const hasY2 = series.some((s) => s.scale === 'y2');
  const opts = {
    title,
    width: widthOf(el),
    height: height || 260,
    scales: { x: xLog ? { time: false, distr: 3, log: 10 } : { time: false }, ...(hasY2 ? { y2: { auto: true } } : {}) },
    series: [{ label: xLabel }, ...series.map((s) => ({
      label: s.label,
      stroke: s.stroke,
      width: s.width ?? 1.5,
      fill: s.fill,
      dash: s.dash,
      scale: s.scale || 'y',
      points: { show: s.points ?? false },
      // a series on another's x values (an overlay of files) bridges the points it lacks
      spanGaps: s.spanGaps ?? false,
    }))],
    axes: [
      // generations are whole numbers: no tick between two of them
      xLabel === 'generation' ? { label: xLabel, incrs: [1, 2, 5, 10, 20, 50, 100, 200, 500, 1000] } : { label: xLabel },
      { label: yLabel, scale: 'y' },
      ...(hasY2 ? [{ label: y2Label, scale: 'y2', side: 1, grid: { show: false } }] : []),
    ],
    bands: bands || [],
    legend: { live: true, show: legend !== false },
  };
  const box = document.createElement('div');
  box.className = 'chart';
  el.appendChild(box);
  return new uPlot(opts, [x, ...series.map((s) => s.values)], box);
}

// stacked areas as a line chart's spec: the last layer on top, drawn top first so that each
// lower one covers it
export function stackedSpec({ title, xLabel, yLabel, x, layers }) {
  const cumulative = [];
  let running = new Array(x.length).fill(0);
  for (const layer of layers) {
    running = running.map((v, i) => v + (layer.values[i] || 0));
    cumulative.push(running.slice());
  }
  const order = layers.map((_, i) => layers.length - 1 - i);
  return {
    title,
    xLabel,
    yLabel,
    x,
    legend: layers.length <= 16,
    series: order.map((i) => ({
      label: layers[i].label,
      stroke: layers[i].colour,
      fill: layers[i].colour + 'cc',
      width: 0.5,
      values: cumulative[i],
    })),
  };
}
