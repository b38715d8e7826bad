// plugins/js/pip.mjs — the npm package point-in-polygon (1.1.0, by James
// Halliday; about 7 M downloads a month): W. Randolph Franklin's pnpoly in
// JavaScript, audited through graze's worker protocol (docs/protocol.md).
//
// Calls and mapping (JavaScript numbers: f64):
//   point-in-polygon/pip.inside-nested  inside([x, y], ring), the ring as
//       [[x, y], ...] (the package's nested form);
//   point-in-polygon/pip.inside-flat    inside.flat([x, y], [x0, y0, x1, ...]),
//       its flat form (the same loop over a flat array).
// Both are the crossing number with one division an edge, half-open in y.
// A case with holes is answered as its users write it: the parity of the
// rings that hold the point (in the outer ring and in no hole;
// plugins/js/lib/rings.mjs). The package takes the even-odd rule only: a
// "nonzero" case is not applicable. The package states nothing for a point
// on an edge or at a vertex: no boundary contract (boundary points not
// judged).
const gw = await import(process.env.GRAZE_WORKER_JS);
import inside from 'point-in-polygon';
import { evenOdd } from './lib/rings.mjs';

gw.pointInPolygon('inside-nested', 'f64', 'point-in-polygon@1.1.0 inside(point, ring) (pnpoly), holes by parity',
                  (p, rings, rule) => (rule !== 'even-odd' ? gw.NOT_APPLICABLE : evenOdd(rings, (ring) => inside(p, ring))));
// The flat arrays made once per polygon (the worker hands the same rings
// to every case of one polygon), as a user of the flat form keeps them.
let from = null, flat = null;
const flatRings = (rings) => {
  if (rings !== from) flat = rings.map((ring) => ring.flat()), from = rings;
  return flat;
};
gw.pointInPolygon('inside-flat', 'f64', 'point-in-polygon@1.1.0 inside.flat(point, [x0, y0, ...]) (pnpoly), holes by parity',
                  (p, rings, rule) => (rule !== 'even-odd' ? gw.NOT_APPLICABLE : evenOdd(flatRings(rings), (ring) => inside.flat(p, ring))));
gw.run('pip');
