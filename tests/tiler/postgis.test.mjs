// PostGIS input: merian-tiler reads buildings from a PostgreSQL + PostGIS
// table through GDAL's PG driver (`merian-tiler "PG:host=… dbname=… tables=T"`,
// tiler/README.md "Inputs"). The test starts its own server (initdb + pg_ctl,
// loopback, a temp dir), loads fixtures of tests/data/tiler into tables, and
// checks that the tiles from the table are byte for byte the tiles from the
// GeoJSON file. It skips only where no PostgreSQL server is installed and
// MERIAN_REQUIRE_POSTGIS is unset (.ci/run sets it; scripts/setup.sh installs
// postgresql and postgis).
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync, spawnSync } from 'node:child_process';
import { chownSync, existsSync, mkdtempSync, readdirSync, readFileSync, rmSync, statSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { repoRoot, tilerBin } from '../support/paths.mjs';
import { freePortSync } from '../support/ports.mjs';

const pgBin = (() => {
  const root = '/usr/lib/postgresql';
  if (!existsSync(root)) return null;
  for (const v of readdirSync(root).sort().reverse()) {
    const bin = path.join(root, v, 'bin');
    if (existsSync(path.join(bin, 'initdb')) && existsSync(path.join(root, '..', '..', 'share', 'postgresql', v, 'extension', 'postgis.control')))
      return bin;
  }
  return null;
})();
const why = !existsSync(tilerBin) ? `no ${tilerBin}` : !pgBin ? 'no PostgreSQL server with PostGIS (scripts/setup.sh installs postgresql and postgresql-15-postgis-3)' : false;
if (why && process.env.MERIAN_REQUIRE_POSTGIS) throw new Error(`postgis test: ${why}`);

const fixtures = ['building_parts', 'holes_touching_shell', 'unparseable_tags'];
let dir, port;
// initdb refuses to run as root: the server runs as the postgres user then
const asPostgres = process.getuid?.() === 0;
function pg(cmd, args) {
  const exe = path.join(pgBin, cmd);
  const r = asPostgres ? spawnSync('runuser', ['-u', 'postgres', '--', exe, ...args], { encoding: 'utf8' })
    : spawnSync(exe, args, { encoding: 'utf8' });
  if (r.status !== 0) throw new Error(`${cmd} ${args.join(' ')}: ${r.stderr || r.stdout}`);
  return r.stdout;
}
// The port is one the OS just handed out, and the start is retried on a fresh
// one: another process may take it between the probe and the server's bind.
// A server that will not start fails the test with its own log, the only place
// that says why (port, shared memory, locale).
function startServer(data) {
  const log = path.join(dir, 'log');
  let last;
  for (let attempt = 0; attempt < 3; ++attempt) {
    port = freePortSync();
    try {
      pg('pg_ctl', ['-D', data, '-l', log, '-w', '-t', '60', '-o',
        `-k ${dir} -p ${port} -c listen_addresses=127.0.0.1 -c fsync=off -c shared_buffers=16MB -c max_connections=20`, 'start']);
      return;
    } catch (e) {
      last = `${e.message}\n--- server log ---\n${existsSync(log) ? readFileSync(log, 'utf8').slice(-4000) : '(no log)'}`;
    }
  }
  throw new Error(`PostgreSQL did not start on three ports: ${last}`);
}

function sql(db, text) {
  return pg('psql', ['-X', '-q', '-v', 'ON_ERROR_STOP=1', '-h', '127.0.0.1', '-p', String(port), '-U', 'merian', '-d', db, '-c', text]);
}
const quote = (s) => `'${String(s).replaceAll("'", "''")}'`;
const ident = (s) => `"${String(s).replaceAll('"', '""')}"`;

// One table per fixture: an id column (the feature id), one text column per
// property (GDAL reads every tag as a string either way) and the geometry.
function load(name) {
  const fc = JSON.parse(readFileSync(path.join(repoRoot, 'tests/data/tiler', `${name}.geojson`), 'utf8'));
  const keys = [...new Set(fc.features.flatMap((f) => Object.keys(f.properties ?? {})))].sort();
  const cols = ['id text', ...keys.map((k) => `${ident(k)} text`), 'geom geometry(Geometry, 4326)'];
  const rows = fc.features.map((f) => {
    const vals = [f.id === undefined ? 'NULL' : quote(f.id), ...keys.map((k) => (f.properties?.[k] == null ? 'NULL' : quote(f.properties[k]))),
      `ST_SetSRID(ST_GeomFromGeoJSON(${quote(JSON.stringify(f.geometry))}), 4326)`];
    return `(${vals.join(', ')})`;
  });
  sql('merian', `CREATE TABLE ${ident(name)} (${cols.join(', ')}); INSERT INTO ${ident(name)} VALUES ${rows.join(', ')};`);
}

function filesOf(root) {
  const out = {};
  const walk = (d) => {
    for (const e of readdirSync(d)) {
      const p = path.join(d, e);
      if (statSync(p).isDirectory()) walk(p);
      else out[path.relative(root, p)] = readFileSync(p).toString('base64');
    }
  };
  walk(root);
  return out;
}

function tile(input, out) {
  const r = spawnSync(tilerBin, [input, '-q', '-o', out], { encoding: 'utf8' });
  assert.equal(r.status, 0, `${input}: ${r.stderr}`);
  return JSON.parse(readFileSync(path.join(out, 'report.json'), 'utf8'));
}

test('PostGIS tables tile like the GeoJSON files they were loaded from', { skip: why, timeout: 180_000 }, () => {
  dir = mkdtempSync(path.join(os.tmpdir(), 'merian-pg-'));
  if (asPostgres) chownSync(dir, Number(execFileSync('id', ['-u', 'postgres'], { encoding: 'utf8' })), 0);
  pg('initdb', ['-D', path.join(dir, 'data'), '-A', 'trust', '-U', 'merian', '--no-sync']);
  startServer(path.join(dir, 'data'));
  sql('postgres', 'CREATE DATABASE merian');
  sql('merian', 'CREATE EXTENSION postgis');
  for (const name of fixtures) {
    load(name);
    const fromFile = tile(path.join(repoRoot, 'tests/data/tiler', `${name}.geojson`), path.join(dir, `${name}-file`));
    const conn = `PG:host=127.0.0.1 port=${port} user=merian password=secret dbname=merian tables=${name}`;
    const fromTable = tile(conn, path.join(dir, `${name}-pg`));
    assert.ok(fromFile.counts.buildings_out > 0, name);
    assert.deepEqual(fromTable.counts, fromFile.counts, name);
    assert.deepEqual(fromTable.fallbacks, fromFile.fallbacks, name);
    assert.deepEqual(fromTable.incomplete, fromFile.incomplete, name);
    const a = filesOf(path.join(dir, `${name}-file`)), b = filesOf(path.join(dir, `${name}-pg`));
    delete a['report.json'], delete b['report.json'];
    // manifest.json names each source (a file with its hash, the table without its password)
    const [ma, mb] = [a, b].map((f) => JSON.parse(Buffer.from(f['manifest.json'], 'base64').toString('utf8')));
    delete a['manifest.json'], delete b['manifest.json'];
    delete ma.files['report.json'], delete mb.files['report.json'];  // the reports name their sources
    assert.deepEqual(mb.files, ma.files, `${name}: manifest files`);
    assert.deepEqual(mb.inputs, [{ path: conn.replace('password=secret', 'password=***'), bytes: null, sha256: null }]);
    assert.deepEqual(Object.keys(b).sort(), Object.keys(a).sort(), name);
    for (const k of Object.keys(a)) assert.equal(b[k], a[k], `${name}: ${k} differs`);
    // the report names the source without its password
    assert.deepEqual(fromTable.input.files, [conn.replace('password=secret', 'password=***')]);
  }
  // A table that does not exist read as a layer without features (exit 0, an
  // empty city): it is an input error (exit 105, tiler/include/merian/exit_codes.h)
  // naming the table, and the previous output stays as it was.
  const previous = path.join(dir, `${fixtures[0]}-pg`);
  const before = filesOf(previous);
  const missing = `PG:host=127.0.0.1 port=${port} user=merian password=secret dbname=merian tables=no_such_table`;
  const r = spawnSync(tilerBin, [missing, '-q', '-o', previous], { encoding: 'utf8' });
  assert.equal(r.status, 105, r.stderr);
  assert.match(r.stderr, /password=\*\*\* dbname=merian tables=no_such_table: layer 'no_such_table' cannot be read: ERROR: +relation "no_such_table" does not exist/);
  assert.ok(!r.stderr.includes('secret'), r.stderr);
  assert.deepEqual(filesOf(previous), before);
});

after(() => {
  if (!dir) return;
  try { pg('pg_ctl', ['-D', path.join(dir, 'data'), '-m', 'immediate', '-w', 'stop']); } catch { /* not started */ }
  rmSync(dir, { recursive: true, force: true });
});
