// plugins/js/lib/convex.mjs — graze's polyhedra (rows [a, b, c, d] of
// halfspaces a x + b y + c z + d <= 0) in the form physics engines take: a
// hull, its vertices and per face the vertices in counter-clockwise order
// seen from outside. Adapter code, not measured code: the vertices, which
// faces hold them and whether the polyhedron is bounded are decided exactly
// (BigInt rationals of the doubles given), and each vertex coordinate is
// then correctly rounded to a double, so the adapter adds one rounding of
// each vertex to what the library is given and nothing else (the C
// adapters' plugins/common/convex.hpp does the same in long double).
//
// hull(halfspaces) -> { points: [[x, y, z], ...], faces: [[i, j, k, ...], ...] }
//                     or null: unbounded, empty or flat.

const view = new DataView(new ArrayBuffer(8));
// A finite double as m 2^e, m a BigInt.
function split(x) {
  view.setFloat64(0, x);
  const hi = view.getUint32(0), lo = view.getUint32(4);
  const ex = (hi >>> 20) & 0x7ff;
  let m = (BigInt(hi & 0xfffff) << 32n) | BigInt(lo);
  let e = -1074;
  if (ex !== 0) m |= 1n << 52n, e = ex - 1075;
  return { m: hi >>> 31 ? -m : m, e };
}
const bits = (a) => (a === 0n ? 0 : a.toString(16).length * 4);
// x 2^n for a power-of-two scale beyond one double's exponent range.
function scale2(x, n) {
  while (n > 1000) x *= 2 ** 1000, n -= 1000;
  while (n < -1000) x *= 2 ** -1000, n += 1000;
  return x * 2 ** n;
}
// num / den correctly rounded to a double (to nearest: the quotient carried
// to 64 or more bits and a sticky bit, then Number's own rounding).
function ratio(num, den) {
  if (num === 0n) return 0;
  const neg = num < 0n !== den < 0n;
  const a = num < 0n ? -num : num, b = den < 0n ? -den : den;
  const k = 68 - (bits(a) - bits(b));
  let q, r;
  if (k >= 0) {
    const A = a << BigInt(k);
    q = A / b, r = A % b;
  } else {
    const B = b << BigInt(-k);
    q = a / B, r = a % B;
  }
  const v = scale2(Number((q << 1n) | (r !== 0n ? 1n : 0n)), -(k + 1));
  return neg ? -v : v;
}
const dot = (u, v) => u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
const cross = (u, v) => [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];

export function hull(halfspaces) {
  const count = halfspaces.length;
  if (count < 4) return null;
  // Every coefficient an integer: all scaled by one power of two 2^-E.
  const parts = halfspaces.map((h) => h.map(split));
  let E = Infinity;
  for (const h of parts) for (const p of h) if (p.m !== 0n) E = Math.min(E, p.e);
  if (E === Infinity) return null;
  const n = [], d = [];
  for (const h of parts) {
    const z = h.map((p) => (p.m === 0n ? 0n : p.m << BigInt(p.e - E)));
    if (z[0] === 0n && z[1] === 0n && z[2] === 0n) return null;
    n.push([z[0], z[1], z[2]]), d.push(z[3]);
  }
  // Bounded: no u != 0 with n_k·u <= 0 for every k. Where the polyhedron
  // has a vertex, its recession cone is pointed and, unless {0}, has an
  // extreme ray along some n_i × n_j. Each sign is exact: taken in double
  // where it is beyond that value's rounding error (a triple product: 2^-48
  // of the sum of its terms' magnitudes bounds it generously), else in BigInt.
  const h = halfspaces, nd = h.map((r) => [r[0], r[1], r[2]]), na = nd.map((v) => v.map(Math.abs));
  const sign3 = (k, i, j) => {
    const s = dot(nd[k], cross(nd[i], nd[j])), m = dot(na[k], [na[i][1] * na[j][2] + na[i][2] * na[j][1],
      na[i][2] * na[j][0] + na[i][0] * na[j][2], na[i][0] * na[j][1] + na[i][1] * na[j][0]]);
    if (Math.abs(s) > m * 2 ** -48) return Math.sign(s);
    const e = dot(n[k], cross(n[i], n[j]));
    return e > 0n ? 1 : e < 0n ? -1 : 0;
  };
  for (let i = 0; i < count; ++i)
    for (let j = i + 1; j < count; ++j) {
      const u = cross(n[i], n[j]);
      if (u[0] === 0n && u[1] === 0n && u[2] === 0n) continue;
      let up = true, down = true;
      for (let k = 0; k < count && (up || down); ++k) {
        const s = sign3(k, i, j);
        if (s > 0) up = false;
        if (s < 0) down = false;
      }
      if (up || down) return null;
    }
  // The vertices: every triple of planes meeting in one point inside the
  // rest, x = num / den (Cramer; den > 0), each point once. A triple whose
  // point the doubles put clearly outside some halfspace (by more than 2^-30
  // of the terms' magnitudes, far beyond their error) is not taken exactly.
  const verts = [];
  const clearlyOut = (x) => {
    for (let m = 0; m < count; ++m) {
      const r = dot(nd[m], x) + h[m][3], mag = dot(na[m], x.map(Math.abs)) + Math.abs(h[m][3]);
      if (r > mag * 2 ** -30) return true;
    }
    return false;
  };
  for (let i = 0; i < count; ++i)
    for (let j = i + 1; j < count; ++j) {
      const ijd = cross(nd[i], nd[j]);
      for (let k = j + 1; k < count; ++k) {
        const jkd = cross(nd[j], nd[k]), kid = cross(nd[k], nd[i]), dend = dot(nd[i], jkd);
        if (dend !== 0) {
          const x = [0, 1, 2].map((c) => -(h[i][3] * jkd[c] + h[j][3] * kid[c] + h[k][3] * ijd[c]) / dend);
          if (x.every(Number.isFinite) && clearlyOut(x)) continue;
        }
        const ij = cross(n[i], n[j]), jk = cross(n[j], n[k]), ki = cross(n[k], n[i]);
        let den = dot(n[i], jk);
        if (den === 0n) continue;
        let num = [0, 1, 2].map((c) => -(d[i] * jk[c] + d[j] * ki[c] + d[k] * ij[c]));
        if (den < 0n) den = -den, num = num.map((x) => -x);
        let inside = true;
        for (let m = 0; m < count && inside; ++m) inside = dot(n[m], num) + d[m] * den <= 0n;
        if (!inside) continue;
        if (!verts.some((v) => v.num.every((x, c) => x * den === num[c] * v.den))) verts.push({ num, den });
      }
    }
  if (verts.length < 4) return null;
  const points = verts.map((v) => v.num.map((x) => ratio(x, v.den)));
  const faces = [];
  for (let k = 0; k < count; ++k) {
    const f = [];
    verts.forEach((v, i) => {
      if (dot(n[k], v.num) + d[k] * v.den === 0n) f.push(i);
    });
    if (f.length === verts.length) return null;  // every vertex on one plane: flat
    if (f.length < 3) continue;                  // a redundant halfspace, or one touching at an edge
    // Counter-clockwise about the outward normal n_k (an order of distinct
    // points on one face: doubles suffice to sort them).
    const nk = halfspaces[k], len = Math.hypot(nk[0], nk[1], nk[2]);
    const axis = [nk[0] / len, nk[1] / len, nk[2] / len];
    const centre = [0, 1, 2].map((c) => f.reduce((s, i) => s + points[i][c], 0) / f.length);
    const rel = (i) => [0, 1, 2].map((c) => points[i][c] - centre[c]);
    const e0 = rel(f[0]), e1 = cross(axis, e0);
    const angle = (i) => Math.atan2(dot(rel(i), e1), dot(rel(i), e0));
    faces.push(f.sort((a, b) => angle(a) - angle(b)));
  }
  return { points, faces };
}
