// log.mcap read back with the official MCAP reader (npm @mcap/core, the library Foxglove uses) and compared with
// log.csv value by value. Usage: node mcap_reader_test.js <node_modules folder> <run folder>
// Checks: the stream reader reads every record with CRC validation (chunks); the indexed reader opens the summary
// (summary CRC, statistics, chunk indexes) and seeks by time; the data-section CRC matches; every channel has a JSON
// Schema its messages conform to; every per-tick channel has one message per log row at log time = t, whose fields
// equal the CSV columns (this file's own field -> column table); the KMP updates are exactly the rows with
// goal_update = 1 among the skill's goal decisions; the fault channel changes exactly where the
// columns do; every CSV column is carried by some channel.
'use strict';
const fs = require('node:fs');
const path = require('node:path');
const { createRequire } = require('node:module');
const { readLog } = require('./csv.js');

const [modules, runDir] = process.argv.slice(2);
const need = createRequire(path.join(path.resolve(modules), 'package.json'));
const { McapIndexedReader, McapStreamReader } = need('@mcap/core');
const { crc32 } = need('@foxglove/crc');

let failures = 0, checks = 0;
function check(ok, what) {
  ++checks;
  if (!ok) {
    ++failures;
    if (failures <= 25) console.log('FAIL: ' + what);
  }
}

// ---- the field -> CSV column tables (independent of the writer's) ----
const xyz = (field, prefix) => [[field + '.x', prefix + 'x'], [field + '.y', prefix + 'y'], [field + '.z', prefix + 'z']];
const joints = (field, prefix) => [1, 2, 3, 4, 5, 6, 7].map((j) => [field + '[' + (j - 1) + ']', prefix + j]);
const PER_TICK = {
  '/wbl/reference': [['t', 't'], ['tau', 'tau'], ...xyz('ee_position', 'ref_p'), ...xyz('ee_velocity', 'ref_v'),
                     ['base_pose.x', 'ref_bx'], ['base_pose.y', 'ref_by'], ['base_pose.yaw', 'ref_byaw'],
                     ['ee_in_arm_frame.x', 'refr_x'], ['ee_in_arm_frame.y', 'refr_y'], ['ee_in_arm_frame.z', 'refr_z']],
  '/wbl/state': [['t', 't'], ...xyz('ee_position', 'ee_p'), ...xyz('ee_velocity', 'ee_v'),
                 ...xyz('ee_in_arm_frame', 'ee_r'), ['base_pose.x', 'base_x'], ['base_pose.y', 'base_y'],
                 ['base_pose.yaw', 'base_yaw'], ['base_rates.x', 'base_dx'], ['base_rates.y', 'base_dy'],
                 ['base_rates.yaw', 'base_dyaw'], ...joints('q', 'q'), ...joints('dq', 'dq'),
                 ...xyz('object', 'obj_'), ['object_grasped', 'obj_grasped'], ['target_sequence', 'obj_seq'],
                 ['clearance', 'clearance'], ['touching', 'touching']],
  '/wbl/command': [['t', 't'], ['base_twist.vx', 'cmd_vx'], ['base_twist.vy', 'cmd_vy'], ['base_twist.wz', 'cmd_wz'],
                   ['base_twist_shaped.vx', 'shaped_vx'], ['base_twist_shaped.vy', 'shaped_vy'],
                   ['base_twist_shaped.wz', 'shaped_wz'], ...joints('q', 'qc'), ...joints('dq', 'dqc'),
                   ...joints('tau', 'tau')],
  '/wbl/hqp': [['t', 't'], ['iterations', 'hqp_iters'], ['outcome', 'hqp_outcome']],
};
const EVENT_COLUMNS = ['goal_update', 'goal_status', 'ctrl_mode', 'ctrl_faults', 'shaper_faults'];
const get = (obj, p) => p.split(/\.|\[|\]/).filter((s) => s.length).reduce((o, k) => (o == null ? undefined : o[k]), obj);
const same = (json, csv) => (Number.isFinite(csv) ? (typeof json === 'boolean' ? Number(json) : json) === csv
                                                 : json === null);

// A small JSON Schema check: the types this project's schemas use (object/properties, array/items, number,
// integer, boolean, string, enum; "type" may be a list).
function conforms(v, s, where, out) {
  const types = Array.isArray(s.type) ? s.type : s.type ? [s.type] : [];
  const typeOf = v === null ? 'null' : Array.isArray(v) ? 'array' : typeof v;
  const ok = types.length === 0 || types.some((t) => t === typeOf || (t === 'integer' && Number.isInteger(v)) ||
                                                     (t === 'number' && typeof v === 'number'));
  if (!ok) { out.push(where + ': ' + JSON.stringify(v) + ' is not ' + types.join('|')); return; }
  if (s.enum && !s.enum.includes(v)) out.push(where + ': ' + v + ' not in ' + s.enum.join(','));
  if (typeOf === 'object' && s.properties) {
    for (const k of Object.keys(v)) {
      if (!(k in s.properties)) out.push(where + '.' + k + ': not in the schema');
      else conforms(v[k], s.properties[k], where + '.' + k, out);
    }
  }
  if (typeOf === 'array' && s.items) {
    if (s.minItems !== undefined && v.length < s.minItems) out.push(where + ': fewer than ' + s.minItems + ' items');
    if (s.maxItems !== undefined && v.length > s.maxItems) out.push(where + ': more than ' + s.maxItems + ' items');
    v.forEach((x, k) => conforms(x, s.items, where + '[' + k + ']', out));
  }
}

async function main() {
  const file = path.join(runDir, 'log.mcap');
  const bytes = fs.readFileSync(file);
  const log = readLog(path.join(runDir, 'log.csv'));
  const n = log.rows.length;
  console.log('log.mcap ' + bytes.length + ' bytes, log.csv ' + n + ' rows x ' + log.names.length + ' columns');

  // ---- stream reader: every record, chunk CRCs validated ----
  const stream = new McapStreamReader({ validateCrcs: true });
  stream.append(bytes);
  const counts = {};
  const channels = new Map(), schemas = new Map();
  const byTopic = {};
  let header = null, rec;
  while ((rec = stream.nextRecord()) !== undefined) {
    counts[rec.type] = (counts[rec.type] || 0) + 1;
    if (rec.type === 'Header') header = rec;
    else if (rec.type === 'Schema') schemas.set(rec.id, rec);
    else if (rec.type === 'Channel') channels.set(rec.id, rec);
    else if (rec.type === 'Message') {
      const topic = channels.get(rec.channelId).topic;
      (byTopic[topic] = byTopic[topic] || []).push(rec);
    }
  }
  check(stream.done(), 'the stream reader reached the end of the file');
  check(header && header.library.startsWith('wbl '), 'header library names wbl: ' + (header && header.library));
  console.log('records: ' + JSON.stringify(counts));
  check((counts.Chunk || 0) === 0 && (counts.Message || 0) > 0, 'messages are read out of their chunks');

  // ---- indexed reader: summary, statistics, seeking ----
  const readable = { size: async () => BigInt(bytes.length),
                     read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)) };
  const indexed = await McapIndexedReader.Initialize({ readable });
  const total = Object.values(byTopic).reduce((s, v) => s + v.length, 0);
  check(indexed.statistics && Number(indexed.statistics.messageCount) === total,
        'statistics message count ' + (indexed.statistics && indexed.statistics.messageCount) + ' = ' + total);
  for (const [id, c] of indexed.channelsById) {
    const expected = (byTopic[c.topic] || []).length;
    check(Number(indexed.statistics.channelMessageCounts.get(id)) === expected, c.topic + ': statistics count');
  }
  check(indexed.chunkIndexes.length > 1, 'more than one chunk, each indexed (' + indexed.chunkIndexes.length + ')');
  let indexedCount = 0, lastTime = -1n, ordered = true;
  for await (const m of indexed.readMessages()) {
    ++indexedCount;
    if (m.logTime < lastTime) ordered = false;
    lastTime = m.logTime;
  }
  check(indexedCount === total, 'indexed reader reads every message: ' + indexedCount + ' of ' + total);
  check(ordered, 'indexed reader yields messages in log-time order');
  const t0 = BigInt(Math.round(log.value(Math.floor(n / 3), 't') * 1e9)), t1 = t0 + 100000000n;  // 100 ms
  let window = 0;
  for await (const m of indexed.readMessages({ topics: ['/wbl/hqp'], startTime: t0, endTime: t1 })) {
    check(m.logTime >= t0 && m.logTime <= t1, 'seek: message inside the window');
    ++window;
  }
  const inWindow = log.rows.filter((r) => { const t = BigInt(Math.round(r[log.col('t')] * 1e9)); return t >= t0 && t <= t1; }).length;
  check(window === inWindow, 'seek by time on /wbl/hqp: ' + window + ' messages, log rows in the window ' + inWindow);
  check(indexed.dataSectionCrc === crc32(bytes.subarray(0, Number(indexed.dataEndOffset))),
        'data section CRC (' + indexed.dataSectionCrc + ')');

  // ---- schemas: every channel is JSON with a JSON Schema its messages conform to ----
  const parsed = {};
  for (const c of channels.values()) {
    const s = schemas.get(c.schemaId);
    check(c.messageEncoding === 'json' && s && s.encoding === 'jsonschema', c.topic + ': json + jsonschema');
    const schema = JSON.parse(new TextDecoder().decode(s.data));
    const msgs = (byTopic[c.topic] || []).map((m) => JSON.parse(new TextDecoder().decode(m.data)));
    parsed[c.topic] = msgs;
    const problems = [];
    for (const [k, m] of msgs.entries()) {
      conforms(m, schema, c.topic + '#' + k, problems);
      if (problems.length > 3) break;
    }
    check(problems.length === 0, c.topic + ' conforms to its schema: ' + problems.slice(0, 3).join('; '));
  }

  // ---- per-tick channels = the CSV ----
  const covered = new Set(EVENT_COLUMNS);
  const compare = (topic, table, msgs, times) => {
    check(msgs.length === n, topic + ': ' + msgs.length + ' messages for ' + n + ' rows');
    let bad = 0;
    for (let i = 0; i < Math.min(n, msgs.length); ++i) {
      if (times[i] !== BigInt(Math.round(log.rows[i][log.col('t')] * 1e9))) { if (bad++ < 3) check(false, topic + ' row ' + i + ': log time'); }
      for (const [field, column] of table) {
        const v = get(msgs[i], field), c = log.rows[i][log.col(column)];
        if (!same(v, c)) { if (bad++ < 3) check(false, topic + ' row ' + i + ' ' + field + ' = ' + v + ', CSV ' + column + ' = ' + c); }
      }
    }
    check(bad === 0, topic + ': every field equals its CSV column (' + bad + ' differences)');
  };
  for (const [topic, table] of Object.entries(PER_TICK)) {
    for (const [, column] of table) covered.add(column);
    compare(topic, table, parsed[topic] || [], (byTopic[topic] || []).map((m) => m.logTime));
  }
  // Columns a later version of the log adds travel on /wbl/log/other under their CSV names.
  const rest = log.names.filter((c) => !covered.has(c));
  if (rest.length) {
    console.log('columns on /wbl/log/other: ' + rest.join(', '));
    compare('/wbl/log/other', rest.map((c) => [c, c]), parsed['/wbl/log/other'] || [],
            (byTopic['/wbl/log/other'] || []).map((m) => m.logTime));
  } else {
    check(!parsed['/wbl/log/other'], 'no /wbl/log/other channel when every column has a typed one');
  }
  const hqpNames = ['optimal', 'iteration_limit', 'invalid_input'];
  check((parsed['/wbl/hqp'] || []).every((m) => m.outcome_name === hqpNames[m.outcome]), '/wbl/hqp outcome names');

  // ---- KMP goal decisions: one message per target the skill took; the applied updates are the rows with
  //      goal_update = 1 (same time, same status) ----
  const kmp = parsed['/wbl/kmp/update'] || [];
  const kmpTimes = (byTopic['/wbl/kmp/update'] || []).map((m) => m.logTime);
  const updateRows = [];
  for (let i = 0; i < n; ++i) if (log.value(i, 'goal_update') === 1) updateRows.push(i);
  const applied = [];
  for (const [j, m] of kmp.entries()) if (m.event && m.event.changed && m.status === 0) applied.push(j);
  check(applied.length === updateRows.length && updateRows.length > 0,
        '/wbl/kmp/update: ' + applied.length + ' applied updates, log has ' + updateRows.length);
  for (let k = 0; k < Math.min(applied.length, updateRows.length); ++k) {
    const j = applied[k], i = updateRows[k], m = kmp[j];
    check(kmpTimes[j] === BigInt(Math.round(log.value(i, 't') * 1e9)), '/wbl/kmp/update at row ' + i + ': time');
    check(m.status === log.value(i, 'goal_status'), '/wbl/kmp/update at row ' + i + ': status');
    // The object's sequence 1 is its start position, sequence k + 2 the scenario's move k (move number k + 1).
    check(m.event.kind === 'place' || m.event.move === m.target_sequence - 1,
          '/wbl/kmp/update at row ' + i + ': the move of this sequence');
  }

  // ---- faults: a message at the first row and at every change, equal to the columns ----
  const faults = parsed['/wbl/faults'] || [];
  const faultTimes = (byTopic['/wbl/faults'] || []).map((m) => m.logTime);
  let f = -1, missing = 0, extra = 0, wrong = 0;
  for (let i = 0; i < n; ++i) {
    const ti = BigInt(Math.round(log.value(i, 't') * 1e9));
    const changed = i === 0 || ['ctrl_mode', 'ctrl_faults', 'shaper_faults'].some((c) => log.value(i, c) !== log.value(i - 1, c));
    const here = f + 1 < faults.length && faultTimes[f + 1] === ti;
    if (here) ++f;
    if (changed && !here) ++missing;
    if (here && !changed) ++extra;
    const m = faults[f];
    if (!m || m.mode !== log.value(i, 'ctrl_mode') || m.controller_faults !== log.value(i, 'ctrl_faults') ||
        m.shaper_faults !== log.value(i, 'shaper_faults')) ++wrong;
    else {
      const bits = Object.values(m.controller).reduce((s, b, q) => s + (b ? 1 << q : 0), 0);
      if (bits !== m.controller_faults) ++wrong;
    }
  }
  check(missing === 0 && extra === 0 && wrong === 0,
        '/wbl/faults follows the columns (missing ' + missing + ', extra ' + extra + ', wrong ' + wrong + ', ' +
        faults.length + ' messages)');

  console.log((checks - failures) + ' passed, ' + failures + ' failed');
  process.exit(failures === 0 ? 0 : 1);
}

main().catch((e) => { console.log('FAIL: ' + (e.stack || e)); process.exit(1); });
