// plugins/js/robust-pip.mjs — the npm package robust-point-in-polygon
// (1.0.3, Mikola Lysenko; exact: robust-orientation's adaptive orientation
// test on the vertices and the point themselves), audited through graze's
// worker protocol (docs/protocol.md). An exact test: it should score zero.
//
// Calls and mapping (JavaScript numbers: f64):
//   point-in-polygon/robust-pip.classify  classifyPoint(ring, [x, y]): -1 inside,
//       0 on the boundary, 1 outside (three-valued: boundary reported).
// A case with holes is answered as its users write it: on any ring's
// boundary is on the polygon's; else the parity of the rings that hold the
// point (plugins/js/lib/rings.mjs). Even-odd only: a "nonzero" case is not
// applicable.
const gw = await import(process.env.GRAZE_WORKER_JS);
import classifyPoint from 'robust-point-in-polygon';
import { evenOddOrBoundary } from './lib/rings.mjs';

const where = (k) => (k < 0 ? 'inside' : k > 0 ? 'outside' : 'boundary');
gw.pointInPolygon('classify', 'f64', 'robust-point-in-polygon@1.0.3 classifyPoint(ring, point), holes by parity',
                  (p, rings, rule) => (rule !== 'even-odd' ? gw.NOT_APPLICABLE
                                       : evenOddOrBoundary(rings, (ring) => where(classifyPoint(ring, p)), gw.BOUNDARY)),
                  { boundaryReported: true });
gw.run('robust-pip');
