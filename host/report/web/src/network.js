// The champion's network as SVG: inputs on the left, outputs on the right, hidden nodes in
// columns by their longest feed-forward path from an input; weights by colour (sign) and width
// (size); recurrent connections (back edges, self-loops) as dashed arcs above the nodes.

const svgNs = 'http://www.w3.org/2000/svg';

function el(name, attrs, parent) {
  const e = document.createElementNS(svgNs, name);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (parent) parent.appendChild(e);
  return e;
}

// which enabled connections close a cycle, found by depth-first search from the inputs
export function layerNetwork(genome) {
  const nodes = genome.nodes.map((n) => n.id);
  const kind = new Map(genome.nodes.map((n) => [n.id, n.kind]));
  const enabled = genome.connections.filter((c) => c.enabled);
  const out = new Map(nodes.map((id) => [id, []]));
  for (const c of enabled) if (out.has(c.from)) out.get(c.from).push(c);
  const state = new Map();  // 1 on the stack, 2 done
  const recurrent = new Set();
  const visit = (id) => {
    state.set(id, 1);
    for (const c of out.get(id) || []) {
      const s = state.get(c.to);
      if (s === 1) recurrent.add(c.innovation);
      else if (s === undefined) visit(c.to);
    }
    state.set(id, 2);
  };
  const sources = nodes.filter((id) => kind.get(id) === 'input' || kind.get(id) === 'bias');
  for (const id of [...sources, ...nodes]) if (!state.has(id)) visit(id);

  // longest path over the feed-forward connections
  const depth = new Map(nodes.map((id) => [id, 0]));
  for (let pass = 0; pass < nodes.length; ++pass) {
    let changed = false;
    for (const c of enabled) {
      if (recurrent.has(c.innovation) || !depth.has(c.from) || !depth.has(c.to)) continue;
      if (depth.get(c.to) < depth.get(c.from) + 1) {
        depth.set(c.to, depth.get(c.from) + 1);
        changed = true;
      }
    }
    if (!changed) break;
  }
  let hiddenDepth = 0;
  for (const id of nodes) if (kind.get(id) === 'hidden') hiddenDepth = Math.max(hiddenDepth, depth.get(id));
  const column = new Map();
  for (const id of nodes) {
    const k = kind.get(id);
    column.set(id, k === 'input' || k === 'bias' ? 0 : k === 'output' ? hiddenDepth + 1 : depth.get(id));
  }
  return { column, recurrent, columns: hiddenDepth + 2, enabled };
}

export function drawNetwork(container, pilot) {
  const genome = pilot.genome;
  const { column, recurrent, columns, enabled } = layerNetwork(genome);
  const byColumn = new Map();
  for (const n of genome.nodes) {
    const c = column.get(n.id);
    if (!byColumn.has(c)) byColumn.set(c, []);
    byColumn.get(c).push(n);
  }
  const tallest = Math.max(...[...byColumn.values()].map((v) => v.length));
  const width = 760, rowGap = 34, top = 70;
  const height = top + tallest * rowGap + 20;
  const xOf = (c) => 90 + (c * (width - 200)) / Math.max(1, columns - 1);
  const pos = new Map();
  for (const [c, list] of byColumn) {
    const offset = top + ((tallest - list.length) * rowGap) / 2;
    list.forEach((n, i) => pos.set(n.id, [xOf(c), offset + i * rowGap + rowGap / 2]));
  }
  const svg = el('svg', { viewBox: `0 0 ${width} ${height}`, width, height, class: 'network' });
  const maxWeight = Math.max(1e-9, ...enabled.map((c) => Math.abs(c.weight)));
  for (const c of enabled) {
    const a = pos.get(c.from), b = pos.get(c.to);
    if (!a || !b) continue;
    const w = 0.6 + (4 * Math.abs(c.weight)) / maxWeight;
    const stroke = c.weight >= 0 ? '#1f77b4' : '#d62728';
    let d;
    if (recurrent.has(c.innovation)) {
      if (c.from === c.to) {
        d = `M${a[0]},${a[1] - 8} c-22,-30 22,-30 0,0`;
      } else {
        const lift = 30 + Math.abs(b[0] - a[0]) * 0.15;
        d = `M${a[0]},${a[1]} C${a[0]},${Math.min(a[1], b[1]) - lift} ${b[0]},${Math.min(a[1], b[1]) - lift} ${b[0]},${b[1]}`;
      }
    } else {
      d = `M${a[0]},${a[1]} L${b[0]},${b[1]}`;
    }
    const path = el('path', {
      d, stroke, 'stroke-width': w.toFixed(2), fill: 'none', opacity: 0.8,
      'stroke-dasharray': recurrent.has(c.innovation) ? '5,3' : 'none',
      class: recurrent.has(c.innovation) ? 'edge recurrent' : 'edge',
    }, svg);
    el('title', {}, path).textContent = `${c.from} -> ${c.to}: ${c.weight.toFixed(4)}`;
  }
  const inputNames = [...(pilot.inputs || []), 'bias'];
  const outputNames = pilot.outputs || [];
  let inputIndex = 0, outputIndex = 0;
  for (const n of genome.nodes) {
    const [x, y] = pos.get(n.id);
    const fill = { input: '#ffffff', bias: '#eeeeee', output: '#ffe9a8', hidden: '#d9ecd0' }[n.kind] || '#fff';
    const circle = el('circle', { cx: x, cy: y, r: 10, fill, stroke: '#333', class: `node ${n.kind}` }, svg);
    el('title', {}, circle).textContent = `node ${n.id} (${n.kind}, ${n.activation})`;
    let label = null;
    if (n.kind === 'input') label = inputNames[inputIndex++] ?? `in ${n.id}`;
    if (n.kind === 'bias') label = 'bias';
    if (n.kind === 'output') label = outputNames[outputIndex++] ?? `out ${n.id}`;
    if (label) {
      const left = n.kind !== 'output';
      el('text', { x: left ? x - 14 : x + 14, y: y + 4, 'text-anchor': left ? 'end' : 'start', class: 'label' }, svg)
        .textContent = label;
    }
  }
  const hidden = genome.nodes.filter((n) => n.kind === 'hidden').length;
  el('text', { x: 10, y: 20, class: 'caption' }, svg).textContent =
    `${hidden} hidden nodes, ${enabled.length} enabled connections ` +
    `(${recurrent.size} recurrent, dashed), ${genome.connections.length - enabled.length} disabled; ` +
    'blue positive, red negative, width by |weight|';
  container.appendChild(svg);
  return { hidden, enabled: enabled.length, recurrent: recurrent.size };
}
