// CSV text as named columns: numbers where a cell parses as one, else strings.

export function parseCsv(text) {
  const lines = (text || '').split('\n').filter((l) => l.length > 0);
  if (lines.length === 0) return { names: [], rows: 0, columns: {} };
  const names = lines[0].split(',');
  const columns = {};
  for (const n of names) columns[n] = [];
  for (let i = 1; i < lines.length; ++i) {
    const cells = lines[i].split(',');
    for (let k = 0; k < names.length; ++k) {
      const cell = cells[k] === undefined ? '' : cells[k];
      const v = cell === '' ? null : Number(cell);
      columns[names[k]].push(v === null || Number.isNaN(v) ? (cell === '' ? null : cell) : v);
    }
  }
  return { names, rows: lines.length - 1, columns };
}

// "a.b" -> value from INI text (comments and blank lines skipped)
export function parseIni(text) {
  const out = {};
  let section = '';
  for (const raw of (text || '').split('\n')) {
    const line = raw.trim();
    if (!line || line.startsWith('#') || line.startsWith(';')) continue;
    const s = line.match(/^\[(.+)\]$/);
    if (s) {
      section = s[1].trim();
      continue;
    }
    const eq = line.indexOf('=');
    if (eq < 0) continue;
    out[`${section}.${line.slice(0, eq).trim()}`] = line.slice(eq + 1).trim();
  }
  return out;
}
