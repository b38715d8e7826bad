// tests/workers/faulty.mjs — a JavaScript worker (workers/js/graze-worker.mjs)
// whose sphere routines are the textbook test, but misbehave on purpose on
// the cases faulty.c's crashy picks (the same hash of the inputs' bits): one
// kills itself with SIGSEGV, one exits, one hangs, one writes garbage into
// the answer channel, one throws; one is the textbook test throughout, and
// one the textbook test after 20 µs of spinning (its cost known from below).
import fs from 'node:fs';
const gw = await import(process.env.GRAZE_WORKER_JS);

const f64 = new Float64Array(1), u64 = new BigUint64Array(f64.buffer);
function picked(o, d) {
  let h = 1469598103934665603n;
  const mask = (1n << 64n) - 1n;
  for (let i = 0; i < 3; ++i)
    for (const x of [o[i], d[i]]) {
      f64[0] = x;
      h = ((h ^ u64[0]) * 1099511628211n) & mask;
    }
  h ^= h >> 29n;
  return h % 1000n === 7n;
}

function textbook(o, d, c, r) {
  const f = [o[0] - c[0], o[1] - c[1], o[2] - c[2]];
  const a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  const b = 2 * (d[0] * f[0] + d[1] * f[1] + d[2] * f[2]);
  const cc = f[0] * f[0] + f[1] * f[1] + f[2] * f[2] - r * r;
  const disc = b * b - 4 * a * cc;
  if (disc < 0) return null;
  const s = Math.sqrt(disc), t0 = (-b - s) / (2 * a), t1 = (-b + s) / (2 * a);
  if (t0 >= 0) return t0;
  if (t1 >= 0) return t1;
  return null;
}

gw.sphere('textbook', 'f64', 'the textbook sphere test, in JavaScript', textbook);
gw.sphere('segfaults', 'f64', "textbook; SIGSEGV on crashy's cases", (o, d, c, r) => {
  if (picked(o, d)) process.kill(process.pid, 'SIGSEGV');
  return textbook(o, d, c, r);
});
gw.sphere('exits', 'f64', "textbook; process.exit(3) on crashy's cases", (o, d, c, r) => {
  if (picked(o, d)) process.exit(3);
  return textbook(o, d, c, r);
});
gw.sphere('hangs', 'f64', "textbook; never returns on crashy's cases", (o, d, c, r) => {
  while (picked(o, d));
  return textbook(o, d, c, r);
});
gw.sphere('garbles', 'f64', "textbook; writes into the answer channel on crashy's cases", (o, d, c, r) => {
  if (picked(o, d)) fs.writeSync(4, 'faulty.mjs: hello, answer channel\n');
  return textbook(o, d, c, r);
});
gw.sphere('throws', 'f64', "textbook; throws a RangeError on crashy's cases", (o, d, c, r) => {
  if (picked(o, d)) throw new RangeError('no');
  return textbook(o, d, c, r);
});
gw.sphere('slow', 'f64', 'textbook after 20 us of spinning', (o, d, c, r) => {
  const start = performance.now();
  while (performance.now() - start < 0.02);
  return textbook(o, d, c, r);
});
// The lecture's clipping (graze's polyhedron/lecture, float/polyhedron.hpp),
// the same operations in the same order: the polyhedron family through the
// worker must give the built-in's figures bit for bit.
gw.polyhedron('lecture', 'f64', "the lecture's clipping, in JavaScript", (o, d, hs) => {
  let t0 = 0, t1 = Infinity;
  for (const h of hs) {
    const num = h[0] * o[0] + h[1] * o[1] + h[2] * o[2] + h[3], den = h[0] * d[0] + h[1] * d[1] + h[2] * d[2];
    if (den === 0) {
      if (num > 0) return null;
      continue;
    }
    const t = -num / den;
    if (den > 0) t1 = t < t1 ? t : t1;
    else t0 = t0 < t ? t : t0;
    if (t0 > t1) return null;
  }
  if (!(t0 <= t1)) return null;
  return t0 > 0 ? { t0, t1 } : { inside: true, t1 };
});
// Sunday's winding number (graze's point-in-polygon/winding,
// float/point_in_polygon.hpp), the same operations in the same order: the
// family through the worker must give the built-in's figures bit for bit.
const winding = (p, rings, rule) => {
  let wn = 0;
  for (const ring of rings) {
    for (let i = 0; i < ring.length; ++i) {
      const a = ring[i], b = ring[(i + 1) % ring.length];
      const left = (b[0] - a[0]) * (p[1] - a[1]) - (p[0] - a[0]) * (b[1] - a[1]);
      if (a[1] <= p[1]) {
        if (b[1] > p[1] && left > 0) ++wn;
      } else if (b[1] <= p[1] && left < 0) {
        --wn;
      }
    }
  }
  return rule === 'nonzero' ? wn !== 0 : wn % 2 !== 0;
};
gw.pointInPolygon('winding', 'f64', "Sunday's winding number, in JavaScript", winding);
// The same, saying BOUNDARY for a point equal to a vertex (three-valued).
const atVertex = (p, rings) => rings.some((ring) => ring.some((v) => v[0] === p[0] && v[1] === p[1]));
gw.pointInPolygon('winding-vertices', 'f64', 'the winding number; a vertex is boundary',
                  (p, rings, rule) => (atVertex(p, rings) ? gw.BOUNDARY : winding(p, rings, rule)), { boundaryReported: true });
gw.run('faultyjs');
