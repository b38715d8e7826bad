// plugins/js/turf.mjs — Turf.js's booleanPointInPolygon
// (@turf/boolean-point-in-polygon 7.4.0, about 9 M downloads a month; its
// test is point-in-polygon-hao 1.2.4, Hao et al.'s "Optimal reliable
// point-in-polygon test", with robust-predicates' orient2d on the
// vertices' differences from the point), audited through graze's worker
// protocol (docs/protocol.md).
//
// Calls and mapping (JavaScript numbers: f64):
//   point-in-polygon/turf.boolean-point-in-polygon  booleanPointInPolygon([x, y],
//       { type: 'Polygon', coordinates: [outer, ...holes] }), every ring closed
//       by repeating its first vertex (GeoJSON's linear ring): a boundary
//       point is inside (turf's default, ignoreBoundary false: closed);
//   point-in-polygon/turf.boolean-point-in-polygon-ignore-boundary  the same with
//       { ignoreBoundary: true }: a boundary point is outside (open).
// No bbox is given (turf tests it first when the polygon carries one). A
// case with a fill rule (rings that may cross) is not applicable: a GeoJSON
// polygon is simple by its specification (RFC 7946).
const gw = await import(process.env.GRAZE_WORKER_JS);
import { booleanPointInPolygon } from '@turf/boolean-point-in-polygon';
import { closed } from './lib/rings.mjs';

let from = null, polygon = null;
const geometry = (rings) => {
  if (rings !== from) polygon = { type: 'Polygon', coordinates: rings.map(closed) }, from = rings;
  return polygon;
};
const test = (options) => (p, rings, rule) =>
  rule !== 'even-odd' ? gw.NOT_APPLICABLE : booleanPointInPolygon([p[0], p[1]], geometry(rings), options);
gw.pointInPolygon('boolean-point-in-polygon', 'f64', '@turf/boolean-point-in-polygon@7.4.0 booleanPointInPolygon(point, Polygon)',
                  test({}), { boundaryClosed: true });
gw.pointInPolygon('boolean-point-in-polygon-ignore-boundary', 'f64',
                  '@turf/boolean-point-in-polygon@7.4.0 booleanPointInPolygon(point, Polygon, { ignoreBoundary: true })',
                  test({ ignoreBoundary: true }), { boundaryOpen: true });
gw.run('turf');
