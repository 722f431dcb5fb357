// `fc-response --json` files overlaid: per axis the steps' mean response (each step as a share
// of its setpoint) and the Bode plot of the chirp, one line per file, and a table of the step
// figures, so that the virtual FC and firmware can be read side by side.
import { colour, lineChart, textTable } from './plots.js';

const kAxes = ['roll', 'pitch', 'yaw', 'throttle'];
const kStepShownMs = 1000;

function fmt(v, digits = 1) {
  return typeof v === 'number' && Number.isFinite(v) ? v.toFixed(digits) : '-';
}

// the files' series on one x axis: the union of their x values, null where a file has none
export function overlay(curves) {
  const x = [...new Set(curves.flatMap((c) => c.x))].sort((a, b) => a - b);
  const index = new Map(x.map((v, i) => [v, i]));
  const values = curves.map((c) => {
    const v = new Array(x.length).fill(null);
    c.x.forEach((xi, i) => { v[index.get(xi)] = c.y[i]; });
    return v;
  });
  return { x, values };
}

function stepCurve(axis) {
  const t = axis.step_response;
  if (!t) return null;
  const n = Math.min(t.normalised.length, Math.floor(kStepShownMs / t.dt_ms) + 1);
  // times rounded to the microsecond: files at one rate share their x values exactly
  return { x: t.normalised.slice(0, n).map((_, k) => Math.round(k * t.dt_ms * 1000) / 1000), y: t.normalised.slice(0, n) };
}

function bodeCurve(axis, key) {
  const bands = axis.frequency_response;
  return { x: bands.map((b) => b.hz), y: bands.map((b) => b[key]) };
}

function chart(plots, parent, name, files, curves, spec) {
  const present = curves.map((c, i) => [c, i]).filter(([c]) => c);
  if (present.length === 0) return;
  const { x, values } = overlay(present.map(([c]) => c));
  plots[name] = lineChart(parent, {
    ...spec, x,
    series: present.map(([, i], k) => ({ label: files[i].name, stroke: colour(i), width: 1.5, spanGaps: true, points: spec.xLog, values: values[k] })),
  });
}

export function renderResponses(section, responses, plots) {
  const axes = kAxes.filter((a) => responses.some((r) => r.axes[a]));
  textTable(section, ['file', 'FC', 'mode', 'axis', 'delay ms', 'rise ms', 'overshoot %', 'settle ms'],
    responses.flatMap((r) => axes.filter((a) => r.axes[a]).map((a) => {
      const s = r.axes[a].step;
      return [r.name, r.fc, r.mode, a, fmt(s.delay_ms), fmt(s.rise_ms), fmt(s.overshoot_pct), fmt(s.settle_ms)];
    })), 'response-figures');
  for (const a of axes) {
    const of = responses.map((r) => r.axes[a] || null);
    chart(plots, section, `response_${a}_step`, responses, of.map((x) => (x ? stepCurve(x) : null)), {
      title: `${a}: the steps' mean response`, xLabel: 'ms after the step', yLabel: 'share of the setpoint',
    });
    chart(plots, section, `response_${a}_gain`, responses, of.map((x) => (x ? bodeCurve(x, 'gain_db') : null)), {
      title: `${a}: gain`, xLabel: 'Hz', yLabel: 'dB', xLog: true,
    });
    chart(plots, section, `response_${a}_phase`, responses, of.map((x) => (x ? bodeCurve(x, 'phase_deg') : null)), {
      title: `${a}: phase`, xLabel: 'Hz', yLabel: 'degrees', xLog: true,
    });
    chart(plots, section, `response_${a}_coherence`, responses, of.map((x) => (x ? bodeCurve(x, 'coherence') : null)), {
      title: `${a}: coherence (below 0.9 the band's gain and phase are uncertain)`, xLabel: 'Hz', yLabel: '0..1', xLog: true, height: 160,
    });
  }
}
