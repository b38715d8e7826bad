// plugins/js/d3-polygon.mjs — d3-polygon's polygonContains (3.0.2; d3's
// polygon module, about 30 M downloads a month), audited through graze's
// worker protocol (docs/protocol.md).
//
// Calls and mapping (JavaScript numbers: f64):
//   point-in-polygon/d3-polygon.contains  polygonContains(ring, [x, y]), the
//       ring as [[x, y], ...] (d3 closes it implicitly): the crossing number
//       with one division an edge. d3's documentation leaves the answer for a
//       point on the boundary unspecified: no boundary contract (boundary
//       points not judged).
// A case with holes is answered as d3's users write it: the parity of the
// rings that hold the point (plugins/js/lib/rings.mjs). Even-odd only: a
// "nonzero" case is not applicable.
const gw = await import(process.env.GRAZE_WORKER_JS);
import { polygonContains } from 'd3-polygon';
import { evenOdd } from './lib/rings.mjs';

gw.pointInPolygon('contains', 'f64', 'd3-polygon@3.0.2 polygonContains(ring, point), holes by parity',
                  (p, rings, rule) => (rule !== 'even-odd' ? gw.NOT_APPLICABLE : evenOdd(rings, (ring) => polygonContains(ring, p))));
gw.run('d3-polygon');
