// --resume and manifest.json (docs/tile-format.md "manifest.json"): an output
// that is up to date is kept file for file; a file changed after the run is
// found and the output tiled anew; a shard killed with kill -9 resumes, the
// finished shards kept; a changed input re-tiles only the shares whose objects
// changed, and every share it keeps equals a fresh run on the new input.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import {
  existsSync, mkdtempSync, readFileSync, readdirSync, rmSync, statSync, writeFileSync, cpSync,
} from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { gunzipSync } from 'node:zlib';
import { repoRoot, tilerBin } from '../support/paths.mjs';
import { leafUris, report, tileOk, tiler } from './shards.mjs';

const why = existsSync(tilerBin) ? false : `no ${tilerBin}`;
const helsinki = path.join(repoRoot, 'data/osm/Helsinki.osm.pbf');
const groundInput = path.join(repoRoot, 'tests/data/tiler/ground_features.osm');
const kExitShardCorrupt = 112;
let dir;
before(() => { dir = mkdtempSync(path.join(os.tmpdir(), 'merian-resume-')); });
after(() => { if (dir) rmSync(dir, { recursive: true, force: true }); });

// Every file under `d` (relative path → its inode and modification time).
function stamps(d, under = '') {
  const out = {};
  for (const name of readdirSync(path.join(d, under)).sort()) {
    const rel = path.posix.join(under, name);
    const st = statSync(path.join(d, rel));
    if (st.isDirectory()) Object.assign(out, stamps(d, rel));
    else out[rel] = `${st.ino}:${st.mtimeMs}`;
  }
  return out;
}

// The bytes a run decides: every file but report.json's wall-clock timings
// (manifest.json lists report.json by the hash of the rest).
function outputOf(d) {
  const out = {};
  for (const rel of Object.keys(stamps(d))) {
    if (rel === 'report.json') {
      const r = report(d);
      delete r.timings_ms;
      out[rel] = JSON.stringify(r);
    } else out[rel] = readFileSync(path.join(d, rel)).toString('base64');
  }
  return out;
}

const kept = (r) => /is up to date \(.*\): kept/.test(r.stderr);

test('--resume keeps an output that is up to date, file for file, and only that', { skip: why, timeout: 300_000 }, () => {
  const out = path.join(dir, 'same');
  tileOk([groundInput, '-o', out]);
  const manifest = JSON.parse(readFileSync(path.join(out, 'manifest.json'), 'utf8'));
  // every file the run wrote is listed, with its hash
  assert.deepEqual(Object.keys(manifest.files).sort(), Object.keys(stamps(out)).filter((f) => f !== 'manifest.json').sort());
  assert.equal(manifest.inputs.length, 1);
  assert.match(manifest.inputs[0].sha256, /^[0-9a-f]{64}$/);
  assert.equal(manifest.inputs[0].bytes, statSync(groundInput).size);
  const was = stamps(out);
  const r = tileOk([groundInput, '--resume', '-o', out]);
  assert.ok(kept(r), r.stderr);
  assert.match(r.stderr, /the same input files and options/);
  assert.deepEqual(stamps(out), was, 'a kept output is not rewritten');
  // without --resume the output is written anew
  tileOk([groundInput, '-q', '-o', out]);
  assert.notDeepEqual(stamps(out), was);
  // other options are another output: tiled anew, equal to a fresh run with them
  const flags = ['--max-features-per-tile', '3'];
  const again = tileOk([groundInput, ...flags, '--resume', '-o', out]);
  assert.ok(!kept(again), again.stderr);
  const fresh = path.join(dir, 'same-fresh');
  tileOk([groundInput, ...flags, '-q', '-o', fresh]);
  assert.deepEqual(outputOf(out), outputOf(fresh));
});

test('a file changed after the run is found: --resume tiles anew and merge refuses the shard', { skip: why, timeout: 300_000 }, () => {
  const out = path.join(dir, 'flip');
  tileOk([groundInput, '--shard', '0/1', '-q', '-o', out]);
  const good = outputOf(out);
  const victim = leafUris(out)[0];
  const bytes = readFileSync(path.join(out, victim));
  bytes[bytes.length >> 1] ^= 0x20;  // same length: only the hash tells
  writeFileSync(path.join(out, victim), bytes);
  const spoilt = path.join(dir, 'flip-copy');
  cpSync(out, spoilt, { recursive: true });
  const m = tiler(['merge', path.join(dir, 'flip-merged'), spoilt]);
  assert.equal(m.status, kExitShardCorrupt, m.stderr);
  assert.match(m.stderr, new RegExp(`${victim.replaceAll('/', '\\/').replaceAll('.', '\\.')}: its SHA-256 differs`));
  rmSync(path.join(spoilt, 'manifest.json'));
  const n = tiler(['merge', path.join(dir, 'flip-merged'), spoilt]);
  assert.equal(n.status, kExitShardCorrupt, n.stderr);
  assert.match(n.stderr, /manifest\.json: missing \(not the output of a finished run\)/);
  const r = tileOk([groundInput, '--shard', '0/1', '--resume', '-o', out]);
  assert.ok(!kept(r), r.stderr);
  assert.match(r.stderr, /its SHA-256 differs from manifest\.json's/);
  assert.deepEqual(outputOf(out), good, 'tiled anew, the output is whole again');
});

// Runs the tiler into `out` and kills it with SIGKILL while it writes its
// staging directory; tries again (up to 5 times) when the run ended first.
async function killNine(args, out) {
  const staging = `.${path.basename(out)}.tmp-`;
  for (let attempt = 0; attempt < 5; ++attempt) {
    const child = spawn(tilerBin, [...args, '-q', '-o', out], { stdio: 'ignore' });
    const ended = new Promise((resolve) => child.on('exit', (code, signal) => resolve({ code, signal })));
    let done = null;
    ended.then((e) => { done = e; });
    while (!done && !readdirSync(path.dirname(out)).some((f) => f.startsWith(staging))) await new Promise((r) => setTimeout(r, 1));
    if (!done) child.kill('SIGKILL');
    const e = await ended;
    if (e.signal === 'SIGKILL' && !existsSync(path.join(out, 'tileset.json'))) return;
    rmSync(out, { recursive: true, force: true });
  }
  throw new Error('the run ended before each of 5 kills');
}

test('a shard killed with kill -9 resumes; the finished shards are kept', { skip: why, timeout: 600_000 }, async () => {
  const flags = ['--no-ground'];
  const outs = [0, 1, 2].map((i) => path.join(dir, `killed-${i}-of-3`));
  tileOk([helsinki, ...flags, '--shard', '0/3', '-q', '-o', outs[0]]);
  tileOk([helsinki, ...flags, '--shard', '1/3', '-q', '-o', outs[1]]);
  await killNine([helsinki, ...flags, '--shard', '2/3'], outs[2]);
  assert.ok(!existsSync(outs[2]), 'a killed first run leaves no output');
  const stamped = outs.slice(0, 2).map((d) => stamps(d));
  const again = outs.map((d, i) => tileOk([helsinki, ...flags, '--shard', `${i}/3`, '--resume', '-o', d]));
  assert.deepEqual(again.map(kept), [true, true, false]);
  assert.deepEqual(outs.slice(0, 2).map((d) => stamps(d)), stamped);
  const fresh = path.join(dir, 'killed-fresh');
  tileOk([helsinki, ...flags, '--shard', '2/3', '-q', '-o', fresh]);
  assert.deepEqual(outputOf(outs[2]), outputOf(fresh));
  tileOk(['merge', '-q', path.join(dir, 'killed-merged'), ...outs]);
});

// `xml` with `tag` added to the first way whose tags match `tagged`.
function withTag(xml, tagged, tag) {
  const way = new RegExp(`<way [^>]*>(?:(?!</way>)[\\s\\S])*?${tagged}`).exec(xml);
  assert.ok(way, `a way with ${tagged}`);
  const end = way.index + way[0].length;
  return `${xml.slice(0, end)}\n\t\t${tag}${xml.slice(end)}`;
}

test('a changed input re-tiles only the shares whose objects changed', { skip: why, timeout: 900_000 }, () => {
  // Monaco as OSM XML, so that one object's tags can be changed; default options
  // (levels, ground features), 16 shares
  let xml = gunzipSync(readFileSync(path.join(repoRoot, 'data/osm/monaco.osm.gz'))).toString('utf8');
  const input = path.join(dir, 'monaco.osm');
  writeFileSync(input, xml);
  const n = 16;
  const outs = [...Array(n).keys()].map((i) => path.join(dir, `monaco-${i}-of-${n}`));
  outs.forEach((d, i) => tileOk([input, '--shard', `${i}/${n}`, '-q', '-o', d]));
  // a building (a node tagged building is none), then a street
  const edits = [
    ['one building', '<tag k="building" v="yes" />', '<tag k="building:levels" v="17" />'],
    ['one street', '<tag k="highway" v="residential" />', '<tag k="width" v="14" />'],
  ];
  for (const [what, tagged, tag] of edits) {
    xml = withTag(xml, tagged, tag);
    writeFileSync(input, xml);
    const runs = outs.map((d, i) => tileOk([input, '--shard', `${i}/${n}`, '--resume', '-o', d]));
    const keptShares = runs.map(kept);
    const count = keptShares.filter(Boolean).length;
    assert.ok(count > 0 && count < n, `${what}: ${count} of ${n} shares kept`);
    console.log(`${what} changed in Monaco: ${count} of ${n} shares kept, ${n - count} tiled anew`);
    for (const r of runs.filter(kept)) assert.match(r.stderr, /the input changed, but not in this share/);
    // every share, kept or tiled anew, is what a fresh run on the changed input writes
    for (let i = 0; i < n; ++i) {
      const fresh = path.join(dir, `monaco-fresh-${i}`);
      tileOk([input, '--shard', `${i}/${n}`, '-q', '-o', fresh]);
      assert.deepEqual(outputOf(outs[i]), outputOf(fresh), `${what}: share ${i} (${keptShares[i] ? 'kept' : 'tiled anew'})`);
    }
  }
  // and so is their merge
  const merged = path.join(dir, 'monaco-merged'), freshMerged = path.join(dir, 'monaco-fresh-merged');
  tileOk(['merge', '-q', merged, ...outs]);
  tileOk(['merge', '-q', freshMerged, ...outs.map((d, i) => path.join(dir, `monaco-fresh-${i}`))]);
  const [a, b] = [merged, freshMerged].map((d) => {
    const o = outputOf(d);
    const r = JSON.parse(o['report.json']);
    for (const s of r.merge.shards) delete s.dir, delete s.total_ms;  // where and how long
    o['report.json'] = JSON.stringify(r);
    const m = JSON.parse(Buffer.from(o['manifest.json'], 'base64').toString('utf8'));
    delete m.files['report.json'];  // and so the report's hash
    o['manifest.json'] = JSON.stringify(m);
    return o;
  });
  assert.deepEqual(a, b);
  // the next --resume finds the new input in every manifest and reads nothing
  const second = tileOk([input, '--shard', '0/16', '--resume', '-o', outs[0]]);
  assert.match(second.stderr, /the same input files and options/);
});
