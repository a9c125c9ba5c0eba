// Independent LAS 1.4 validator (npm package `copc`, not our code). Usage:
//   node check_las.mjs file.las expected.json
// expected.json: { "point_count", "point_format", "system_identifier", "file_source_id",
//   "wkt_contains", "min": [x,y,z], "max": [x,y,z],
//   "points": [ { "index", "x", "y", "z", "source_id", "gps_time", "red" } ] }
// Prints one JSON line with what it read and exits 1 on the first mismatch.
import { readFileSync } from 'node:fs';
import { Las } from 'copc';

const [file, expectedPath] = process.argv.slice(2);
const bytes = new Uint8Array(readFileSync(file));
const expected = JSON.parse(readFileSync(expectedPath, 'utf8'));
const failures = [];
const check = (what, ok, detail) => { if (!ok) failures.push(`${what}: ${detail}`); };

const header = Las.Header.parse(bytes.slice(0, 375));
check('version', header.majorVersion === 1 && header.minorVersion === 4, `${header.majorVersion}.${header.minorVersion}`);
check('point format', header.pointDataRecordFormat === expected.point_format, header.pointDataRecordFormat);
check('point count', header.pointCount === expected.point_count, header.pointCount);
check('system identifier', header.systemIdentifier === expected.system_identifier, header.systemIdentifier);
check('file source id', header.fileSourceId === expected.file_source_id, header.fileSourceId);
check('global encoding: adjusted GPS time (bit 0)', (header.globalEncoding & 1) === 1, header.globalEncoding);
check('global encoding: WKT (bit 4)', (header.globalEncoding & 16) === 16, header.globalEncoding);
check('legacy point count is 0', new DataView(bytes.buffer).getUint32(107, true) === 0, 'nonzero');
for (let k = 0; k < 3; ++k) {
  check(`min[${k}]`, Math.abs(header.min[k] - expected.min[k]) < 0.0011, `${header.min[k]} vs ${expected.min[k]}`);
  check(`max[${k}]`, Math.abs(header.max[k] - expected.max[k]) < 0.0011, `${header.max[k]} vs ${expected.max[k]}`);
  check(`scale[${k}]`, header.scale[k] === 0.001, header.scale[k]);
}

const getter = async (begin, end) => bytes.slice(begin, end);
const vlrs = await Las.Vlr.walk(getter, header);
const wktVlr = Las.Vlr.find(vlrs, 'LASF_Projection', 2112);
check('WKT VLR present', wktVlr !== undefined, 'missing');
if (wktVlr) {
  const text = new TextDecoder().decode(bytes.slice(wktVlr.contentOffset, wktVlr.contentOffset + wktVlr.contentLength));
  check('WKT content', text.includes(expected.wkt_contains), text.slice(0, 80));
}

const pointBytes = bytes.slice(header.pointDataOffset, header.pointDataOffset + header.pointCount * header.pointDataRecordLength);
const view = Las.View.create(pointBytes, header);
const get = Object.fromEntries(['X', 'Y', 'Z', 'PointSourceId', 'GpsTime', 'Red', 'ReturnNumber'].map((d) => [d, view.getter(d)]));
let minReturn = Infinity;
for (let i = 0; i < header.pointCount; i += Math.max(1, Math.floor(header.pointCount / 1000)))
  minReturn = Math.min(minReturn, get.ReturnNumber(i));
check('return number >= 1', minReturn >= 1, minReturn);
for (const p of expected.points) {
  const i = p.index;
  check(`point ${i} x`, Math.abs(get.X(i) - p.x) <= 0.001, `${get.X(i)} vs ${p.x}`);
  check(`point ${i} y`, Math.abs(get.Y(i) - p.y) <= 0.001, `${get.Y(i)} vs ${p.y}`);
  check(`point ${i} z`, Math.abs(get.Z(i) - p.z) <= 0.001, `${get.Z(i)} vs ${p.z}`);
  check(`point ${i} source id`, get.PointSourceId(i) === p.source_id, get.PointSourceId(i));
  check(`point ${i} gps time`, Math.abs(get.GpsTime(i) - p.gps_time) < 1e-6, `${get.GpsTime(i)} vs ${p.gps_time}`);
  if (p.red !== undefined) check(`point ${i} red`, get.Red(i) === p.red, get.Red(i));
}
console.log(JSON.stringify({ file, pointCount: header.pointCount, format: header.pointDataRecordFormat,
  vlrs: vlrs.map((v) => `${v.userId}/${v.recordId}`), failures }));
process.exit(failures.length ? 1 : 0);
