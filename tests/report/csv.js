// Reads a run's log.csv (tick_log.hpp: a header of column names, one row of numbers per tick) into columns.
'use strict';
const fs = require('node:fs');

function readLog(file) {
  const lines = fs.readFileSync(file, 'utf8').split('\n').filter((l) => l.length > 0);
  const names = lines[0].split(',');
  const rows = lines.slice(1).map((l) => l.split(',').map(Number));  // "nan", "inf" -> NaN (compared as non-finite)
  for (const [i, r] of rows.entries()) {
    if (r.length !== names.length) throw new Error(file + ': row ' + (i + 1) + ' has ' + r.length + ' values');
  }
  const index = new Map(names.map((n, k) => [n, k]));
  const col = (name) => {
    if (!index.has(name)) throw new Error(file + ': no column ' + name);
    return index.get(name);
  };
  return { names, rows, col, value: (row, name) => rows[row][col(name)] };
}

module.exports = { readLog };
