// workers/js/graze-worker.mjs — audit a JavaScript ray-intersection routine
// with graze. A worker speaks graze's worker protocol (docs/protocol.md) on
// file descriptors 3 (requests) and 4 (answers); register each routine by
// family, name and type, then call run():
//
//   const gw = await import(process.env.GRAZE_WORKER_JS);  // graze names this file there
//   gw.sphere('mine', 'f64', 'my sphere test', (o, d, c, r) => t /* or null for a miss */);
//   gw.run('myjs');                           // graze run --plugin mine.mjs ...
//
// The families and their arguments (the arrays of include/graze/plugin.h):
//   sphere(o, d, center, radius)   -> t | null
//   plane(o, d, plane)             -> t | null
//   polygon(o, d, vertices)        -> t | null     (vertices: [[x, y, z], ...])
//   box(o, d, lo, hi)              -> {t0, t1} | {inside: true, t1} | null
//                                     (with { firstSurface: true }: t | null)
//   polyhedron(o, d, halfspaces)   the same (halfspaces: [[a, b, c, d], ...] of
//                                     a x + b y + c z + d <= 0)
//   mesh(prepare, intersect)       prepare(vertices, triangles) -> handle;
//                                  intersect(handle, o, d) -> {t, triangle, hits?} | null
//   meshOfTriangles(test)          test(o, d, a, b, c) -> t | null over every triangle
//   pointInPolygon(point, rings, rule) -> true (inside) | false (outside) | BOUNDARY
//                                  (rings: [[[x, y], ...], ...], the outer ring
//                                  first, then the holes, each closed implicitly;
//                                  rule: 'even-odd' or 'nonzero')
// Each takes, last, the contract its library states (plugin.h's flags):
// { firstSurface, noInside, parity, cullBack } — e.g. { noInside: true }
// for a ray cast that gives no answer from inside a solid, { cullBack: true }
// for a triangle test that culls back faces; a point-in-polygon routine's
// boundary contract: { boundaryClosed } (a point on an edge or a vertex is
// inside), { boundaryOpen } (outside), { boundaryReported } (it answers
// BOUNDARY), or none (no promise: boundary points are not judged).
// A routine may return NOT_APPLICABLE, or OUTSIDE_RANGE (the input is
// outside the library's stated working range: counted outside its
// contract). "f32" routines see every input rounded by Math.fround and
// their t is rounded too. The arrays a routine is given are reused from
// case to case (a batch is decoded once into typed arrays): copy what you
// keep. An exception in a routine is that case's finding (crash:exception
// NAME); the worker goes on.
import fs from 'node:fs';

export const NOT_APPLICABLE = Symbol('not applicable');
export const OUTSIDE_RANGE = Symbol('outside range');
export const BOUNDARY = Symbol('boundary');
const TABLE = 0x47525a54, REQUEST = 0x47525a51, ANSWER = 0x47525a41, END = 0x47525a45;
const RAY_ONLY = 0x80000000, RAY_REALS = 6, TIMED = 2;
const TYPES = { f32: 1, f64: 2 };
const routines = [];

// A routine's call sees one case: its ray (rays[6 i .. 6 i + 6]) and its
// whole record (w: w.reals[w.at .. w.at + w.n], w.ints[w.iat .. w.iat + w.ni];
// the cases of one mesh share one, named by w.record). The arrays handed to
// a user's routine are reused from case to case: a routine must not keep them.
// The contracts a library states (include/graze/plugin.h's flags), given as
// a routine's last argument: { firstSurface, noInside, parity, cullBack }.
const FLAGS = { reportsHits: 2, firstSurface: 4, noInside: 8, parity: 16, cullBack: 32,
                boundaryClosed: 64, boundaryOpen: 128, boundaryReported: 256 };
function flagsOf(contract) {
  let f = 0;
  for (const [k, v] of Object.entries(contract || {})) {
    if (!(k in FLAGS)) throw new Error(`graze-worker: no contract named ${k} (${Object.keys(FLAGS).join(', ')})`);
    if (v) f |= FLAGS[k];
  }
  return f;
}
function register(family, name, type, description, call, mesh = false, contract = {}) {
  if (!(type in TYPES)) throw new Error(`graze-worker: type must be 'f32' or 'f64', not ${type}`);
  routines.push({ family, name, type, description, call, mesh, interval: family === 'box' || family === 'polyhedron',
                  region: family === 'point-in-polygon', flags: flagsOf(contract) | (mesh ? 2 : 0) });
}
const id = (x) => x;
const rounding = (type) => (type === 'f32' ? Math.fround : id);
// The record's numbers after the ray, as [x, y, z] rows.
const triples = (w, round) => {
  const out = [];
  for (let i = w.at + 6; i + 2 < w.at + w.n; i += 3) out.push([round(w.reals[i]), round(w.reals[i + 1]), round(w.reals[i + 2])]);
  return out;
};
// o and d of case i, rounded to the routine's type, into reused arrays.
function rayInto(o, d, rays, i, round) {
  const k = 6 * i;
  o[0] = round(rays[k]), o[1] = round(rays[k + 1]), o[2] = round(rays[k + 2]);
  d[0] = round(rays[k + 3]), d[1] = round(rays[k + 4]), d[2] = round(rays[k + 5]);
}
export function sphere(name, type, description, f, contract) {
  const o = [0, 0, 0], d = [0, 0, 0], c = [0, 0, 0], round = rounding(type);
  register('sphere', name, type, description, (rays, i, w) => {
    rayInto(o, d, rays, i, round);
    const r = w.reals, k = w.at;
    c[0] = round(r[k + 6]), c[1] = round(r[k + 7]), c[2] = round(r[k + 8]);
    return f(o, d, c, round(r[k + 9]));
  }, false, contract);
}
// An axis-aligned box lo <= x <= hi: f(o, d, lo, hi) returns null (a miss),
// { t0, t1 } (enters at t0, leaves at t1; a touch has t0 = t1), or
// { inside: true, t1 } (the origin in the box, leaving at t1). With the
// contract { firstSurface: true } it returns the first surface point's t
// alone (or null), as a ray cast that knows no interval does.
export function box(name, type, description, f, contract) {
  const o = [0, 0, 0], d = [0, 0, 0], lo = [0, 0, 0], hi = [0, 0, 0], round = rounding(type);
  register('box', name, type, description, (rays, i, w) => {
    rayInto(o, d, rays, i, round);
    const r = w.reals, k = w.at;
    lo[0] = round(r[k + 6]), lo[1] = round(r[k + 7]), lo[2] = round(r[k + 8]);
    hi[0] = round(r[k + 9]), hi[1] = round(r[k + 10]), hi[2] = round(r[k + 11]);
    return f(o, d, lo, hi);
  }, false, contract);
}
// A convex polyhedron, the intersection of halfspaces a x + b y + c z + d <= 0
// (rows [a, b, c, d]; possibly unbounded): f(o, d, halfspaces) answers as a
// box routine does.
export function polyhedron(name, type, description, f, contract) {
  const o = [0, 0, 0], d = [0, 0, 0], round = rounding(type);
  let from = -1, halfspaces = null;
  register('polyhedron', name, type, description, (rays, i, w) => {
    rayInto(o, d, rays, i, round);
    if (w.record !== from) {
      halfspaces = [];
      for (let j = w.at + 6; j + 3 < w.at + w.n; j += 4)
        halfspaces.push([round(w.reals[j]), round(w.reals[j + 1]), round(w.reals[j + 2]), round(w.reals[j + 3])]);
      from = w.record;
    }
    return f(o, d, halfspaces);
  }, false, contract);
}
export function plane(name, type, description, f, contract) {
  const o = [0, 0, 0], d = [0, 0, 0], q = [0, 0, 0, 0], round = rounding(type);
  register('plane', name, type, description, (rays, i, w) => {
    rayInto(o, d, rays, i, round);
    const r = w.reals, k = w.at;
    q[0] = round(r[k + 6]), q[1] = round(r[k + 7]), q[2] = round(r[k + 8]), q[3] = round(r[k + 9]);
    return f(o, d, q);
  }, false, contract);
}
export function polygon(name, type, description, f, contract) {
  const o = [0, 0, 0], d = [0, 0, 0], round = rounding(type);
  let from = -1, vertices = null;
  register('polygon', name, type, description, (rays, i, w) => {
    rayInto(o, d, rays, i, round);
    if (w.record !== from) vertices = triples(w, round), from = w.record;
    return f(o, d, vertices);
  }, false, contract);
}
export function mesh(name, type, description, prepare, intersect, contract) {
  const o = [0, 0, 0], d = [0, 0, 0], round = rounding(type);
  let from = -1, key = null, handle = null;
  register('mesh', name, type, description, (rays, i, w) => {
    // A new whole record may still hold the mesh already prepared (every
    // request's first record is whole): compared once per record, not per ray.
    if (w.record !== from) {
      const reals = w.reals.subarray(w.at + 6, w.at + w.n), ints = w.ints.subarray(w.iat, w.iat + w.ni);
      const k = w.n + ':' + reals.join(',') + ':' + ints.join(',');
      if (k !== key) {
        const tris = [];
        for (let j = 0; j + 2 < ints.length; j += 3) tris.push([ints[j], ints[j + 1], ints[j + 2]]);
        handle = prepare(triples(w, round), tris);
        key = k;
      }
      from = w.record;
    }
    rayInto(o, d, rays, i, round);
    return intersect(handle, o, d);
  }, true, contract);
}

// A 2D point against rings (the outer ring, then its holes), under a fill
// rule ('even-odd', or 'nonzero' for a case whose rings may self-intersect):
// f(point, rings, rule) returns true (inside), false (outside), or BOUNDARY
// (on an edge or at a vertex; only with the contract { boundaryReported }).
// The record: the point, then every ring's vertices; its integers the rule
// (0 even-odd, 1 nonzero), then each ring's size.
export function pointInPolygon(name, type, description, f, contract) {
  const point = [0, 0], round = rounding(type);
  let from = -1, rings = null, rule = 'even-odd';
  register('point-in-polygon', name, type, description, (rays, i, w) => {
    if (w.record !== from) {
      const r = w.reals, ints = w.ints;
      rule = ints[w.iat] === 1 ? 'nonzero' : 'even-odd';
      rings = [];
      let k = w.at + 2;
      for (let j = 1; j < w.ni; ++j) {
        const ring = [];
        for (let v = 0; v < ints[w.iat + j]; ++v, k += 2) ring.push([round(r[k]), round(r[k + 1])]);
        rings.push(ring);
      }
      if (k !== w.at + w.n) throw new Error('graze-worker: a point-in-polygon record whose ring sizes do not add up');
      from = w.record;
    }
    // The point from the case's own first reals (a record that repeats the
    // previous case's rings carries only those: w is the whole record's).
    point[0] = round(rays[6 * i]), point[1] = round(rays[6 * i + 1]);
    return f(point, rings, rule);
  }, false, contract);
}

// A mesh routine made of a triangle test, test(o, d, a, b, c) -> t | null:
// every triangle tested, the nearest hit kept, every triangle hit reported
// (an enumeration, as a Raycaster without a BVH is: no parity contract
// unless one is stated).
export function meshOfTriangles(name, type, description, test, contract) {
  mesh(name, type, description, (vertices, triangles) => ({ vertices, triangles }), (m, o, d) => {
    let best = null;
    const hits = [];
    for (let i = 0; i < m.triangles.length; ++i) {
      const t = m.triangles[i];
      const s = test(o, d, m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]);
      if (s === null) continue;
      hits.push(i);
      if (best === null || s < best.t) best = { t: s, triangle: i };
    }
    return best && { ...best, hits };
  }, contract);
}

// ---------------------------------------------------------------- the wire

const f64 = new Float64Array(1);

// x as the 16 bytes of an x87 80-bit extended value (exact: every double is
// one): sign and exponent rebiased, the 52-bit fraction below an explicit
// integer bit, in two 32-bit words (no BigInt: each operation allocates).
const w32 = new Uint32Array(f64.buffer);  // little-endian: w32[0] low, w32[1] high
function x87(view, at, x) {
  f64[0] = x;
  const lo = w32[0], hi = w32[1];
  const sign = hi >>> 31 ? 0x8000 : 0;
  let e = (hi >>> 20) & 0x7ff, fhi = hi & 0xfffff, flo = lo;
  let mhi, mlo, exp;
  if (e === 0x7ff) {
    mhi = fhi || flo ? 0xc0000000 : 0x80000000;
    mlo = 0;
    exp = 0x7fff;
  } else if (e === 0 && fhi === 0 && flo === 0) {
    mhi = 0, mlo = 0, exp = 0;
  } else {
    if (e === 0) {  // subnormal: normalise, the integer bit at 2^52
      e = 1;
      while (!(fhi & 0x100000)) {
        fhi = ((fhi << 1) | (flo >>> 31)) >>> 0;
        flo = (flo << 1) >>> 0;
        --e;
      }
      fhi &= 0xfffff;
    }
    mhi = (0x80000000 | (fhi << 11) | (flo >>> 21)) >>> 0;
    mlo = (flo << 11) >>> 0;
    exp = e - 1023 + 16383;
  }
  view.setUint32(at, mlo, true);
  view.setUint32(at + 4, mhi, true);
  view.setUint16(at + 8, sign | exp, true);
  view.setUint16(at + 10, 0, true);
  view.setUint32(at + 12, 0, true);
}

function str(s) {
  const b = Buffer.from(s, 'utf8');
  const h = Buffer.alloc(4);
  h.writeUInt32LE(b.length);
  return Buffer.concat([h, b]);
}

// The request channel, read through one buffer: ensure(n) makes n bytes
// from pos readable in place (no allocation per record).
class Input {
  constructor(fd) {
    this.fd = fd;
    this.buf = Buffer.alloc(1 << 20);
    this.pos = 0;
    this.len = 0;
  }
  ensure(n) {
    if (this.len - this.pos >= n) return true;
    if (n > this.buf.length) {
      const bigger = Buffer.alloc(Math.max(n, 2 * this.buf.length));
      this.buf.copy(bigger, 0, this.pos, this.len);
      this.buf = bigger;
    } else {
      this.buf.copy(this.buf, 0, this.pos, this.len);
    }
    this.len -= this.pos;
    this.pos = 0;
    while (this.len < n) {
      const k = fs.readSync(this.fd, this.buf, this.len, this.buf.length - this.len, null);
      if (k === 0) return false;
      this.len += k;
    }
    return true;
  }
}

// The answer channel: records encoded into one buffer, written at the end
// of a request, every tenth of a second, or every kFlushBytes.
const kFlushBytes = 1 << 19;
class Output {
  constructor() {
    this.buf = Buffer.alloc(1 << 20);
    this.view = new DataView(this.buf.buffer, this.buf.byteOffset, this.buf.length);
    this.len = 0;
  }
  room(n) {
    if (this.len + n <= this.buf.length) return;
    const bigger = Buffer.alloc(Math.max(this.len + n, 2 * this.buf.length));  // zeroed
    this.buf.copy(bigger, 0, 0, this.len);
    this.buf = bigger;
    this.view = new DataView(bigger.buffer, bigger.byteOffset, bigger.length);
  }
  // Written, then zeroed again: a record's unused fields and padding are
  // the zeros already there.
  flush() {
    for (let off = 0; off < this.len;) off += fs.writeSync(4, this.buf, off, this.len - off);
    this.buf.fill(0, 0, this.len);
    this.len = 0;
  }
}

const kNoHits = [];
function answer(out, seq, index, a) {
  const fault = a.fault ? Buffer.from(a.fault, 'utf8').subarray(0, 4096) : null;
  const hits = a.hits || kNoHits;
  const n = 128 + 4 * hits.length + (fault ? fault.length : 0);
  out.room(n);
  const v = out.view, at = out.len;
  v.setUint32(at, ANSWER, true);
  v.setUint32(at + 4, seq, true);
  v.setUint32(at + 8, index, true);
  v.setUint8(at + 16, a.hit ? 1 : 0);
  v.setUint8(at + 17, (a.inside ? 1 : 0) | (a.boundary ? 2 : 0));
  v.setUint8(at + 18, a.applicable === false ? 0 : 1);
  v.setUint8(at + 19, a.outsideRange ? 1 : 0);
  v.setInt32(at + 24, a.triangle ?? -1, true);
  if (a.t) x87(v, at + 32, a.t);  // 0: the zero bytes already there
  if (a.t1) x87(v, at + 48, a.t1);
  v.setUint32(at + 112, hits.length, true);
  v.setUint32(at + 116, fault ? fault.length : 0, true);
  for (let i = 0; i < hits.length; ++i) v.setInt32(at + 128 + 4 * i, hits[i], true);
  if (fault) fault.copy(out.buf, at + 128 + 4 * hits.length);
  out.len += n;
}

// The routine on case i, as an answer's fields.
const kMiss = {};
function call(r, rays, i, w) {
  const res = r.call(rays, i, w);
  if (res === NOT_APPLICABLE) return { applicable: false };
  if (res === OUTSIDE_RANGE) return { outsideRange: true };
  if (res === null || res === undefined) return kMiss;
  if (r.region) {
    if (res === BOUNDARY) {
      if (!(r.flags & FLAGS.boundaryReported)) throw new Error('BOUNDARY answered by a routine without the boundaryReported contract');
      return { boundary: true };
    }
    if (typeof res !== 'boolean') throw new TypeError('a point-in-polygon routine answers true, false or BOUNDARY');
    return res ? { hit: true } : kMiss;
  }
  const round = r.type === 'f32' ? Math.fround : id;
  if (r.mesh) return { hit: true, t: round(res.t), triangle: res.triangle, hits: res.hits || [] };
  if (r.interval && typeof res === 'object') {
    if (res.inside) return { hit: true, inside: true, t: 0, t1: round(res.t1) };
    return { hit: true, t: round(res.t0), t1: round(res.t1) };
  }
  return { hit: true, t: round(res) };
}

// The clock's own cost in ms, taken off each call's time: the mean of many
// back-to-back readings, run after the calls' loop (when V8 has compiled the
// clock's calls as it has there), their slowest tenth
// left out (a collection or a preemption is not the clock's cost). The mean,
// not the least: performance.now() ticks in tens of nanoseconds, and only
// the mean keeps the sum over many calls unbiased.
const deltas = new Float64Array(512);
function clockCost() {
  for (let i = 0; i < deltas.length; ++i) {
    const start = performance.now();
    deltas[i] = performance.now() - start;
  }
  deltas.sort();
  const keep = Math.floor(deltas.length * 0.9);
  let sum = 0;
  for (let i = 0; i < keep; ++i) sum += deltas[i];
  return sum / keep;
}

// Lists the registered routines to graze and answers its requests until it closes the pipe.
export function run(name) {
  const parts = [Buffer.alloc(8)];
  parts[0].writeUInt32LE(TABLE, 0);
  parts[0].writeUInt32LE(0, 4);
  parts.push(str(name));
  const howMany = Buffer.alloc(4);
  howMany.writeUInt32LE(routines.length);
  parts.push(howMany);
  for (const r of routines) {
    parts.push(str(r.name), str(r.family));
    const t = Buffer.alloc(4);
    t.writeUInt32LE(TYPES[r.type]);
    parts.push(t, str(r.description));
    const f = Buffer.alloc(4);
    f.writeUInt32LE(r.flags);  // GRAZE_REPORTS_HITS for meshes, and the stated contracts
    parts.push(f);
  }
  fs.writeSync(4, Buffer.concat(parts));
  const input = new Input(3), out = new Output();
  let rays = new Float64Array(6 * 1024), reals = new Float64Array(1 << 16), ints = new Float64Array(1 << 10);
  let at = new Int32Array(1024), n = new Int32Array(1024), iat = new Int32Array(1024), ni = new Int32Array(1024);
  let requests = 0;
  const grown = (a, need) => {
    if (a.length >= need) return a;
    const b = new a.constructor(Math.max(need, 2 * a.length));
    b.set(a);
    return b;
  };
  for (;;) {
    if (!input.ensure(20)) return;
    const buf = input.buf;
    let p = input.pos;
    const magic = buf.readUInt32LE(p), seq = buf.readUInt32LE(p + 4), routine = buf.readUInt32LE(p + 8);
    const count = buf.readUInt32LE(p + 12);
    input.pos += 20;
    if (magic !== REQUEST || routine >= routines.length) process.exit(2);
    const r = routines[routine];
    ++requests;
    // The whole request is read before any answer is written, so that
    // neither side blocks on a full pipe (graze writes it all first): into
    // typed arrays, every ray, and each whole record once (no object a case).
    rays = grown(rays, 6 * count);
    at = grown(at, count), n = grown(n, count), iat = grown(iat, count), ni = grown(ni, count);
    let realsLen = 0, intsLen = 0, wat = -1, wn = 0, wiat = 0, wni = 0;
    for (let i = 0; i < count; ++i) {
      if (!input.ensure(8)) process.exit(2);
      const nr = input.buf.readUInt32LE(input.pos), nin = input.buf.readUInt32LE(input.pos + 4);
      input.pos += 8;
      const len = nr & RAY_ONLY ? RAY_REALS : nr;
      if (len < RAY_REALS || !input.ensure(8 * len + 8 * nin) || ((nr & RAY_ONLY) && wat < 0)) process.exit(2);
      p = input.pos;
      const b = input.buf;
      for (let k = 0; k < RAY_REALS; ++k) rays[6 * i + k] = b.readDoubleLE(p + 8 * k);
      if (!(nr & RAY_ONLY)) {
        reals = grown(reals, realsLen + nr);
        for (let k = 0; k < nr; ++k) reals[realsLen + k] = b.readDoubleLE(p + 8 * k);
        ints = grown(ints, intsLen + nin);
        for (let k = 0; k < nin; ++k) ints[intsLen + k] = Number(b.readBigInt64LE(p + 8 * nr + 8 * k));
        wat = realsLen, wn = nr, wiat = intsLen, wni = nin;
        realsLen += nr, intsLen += nin;
      }
      at[i] = wat, n[i] = wn, iat[i] = wiat, ni[i] = wni;
      input.pos = p + 8 * len + 8 * nin;
    }
    // One view of a case's record, reused (record: unique per whole record).
    const w = { reals, ints, at: 0, n: 0, iat: 0, ni: 0, record: 0 };
    let last = performance.now(), routineMs = 0;
    for (let i = 0; i < count; ++i) {
      w.at = at[i], w.n = n[i], w.iat = iat[i], w.ni = ni[i];
      w.record = requests * 4294967296 + at[i];
      let a;
      const start = performance.now();
      try {
        a = call(r, rays, i, w);
      } catch (e) {
        a = { fault: 'crash:exception ' + (e && e.constructor ? e.constructor.name : 'Error') };
      }
      // The call's own time (the routine and the adapter's unpacking of
      // its arguments, as a built-in's call is timed); the clock's own cost
      // is taken off after the loop.
      const now = performance.now();
      routineMs += now - start;
      // Answers go out at least every tenth of a second (graze's deadline
      // for the next answer is the case timeout and half a second).
      answer(out, seq, i, a);
      if (now - last >= 100 || out.len >= kFlushBytes) {
        out.flush();
        last = now;
      }
    }
    routineMs -= count * clockCost();
    // The end record, with the routine's time (version 1.1: status bit 2).
    out.room(24);
    out.view.setUint32(out.len, END, true);
    out.view.setUint32(out.len + 4, seq, true);
    out.view.setUint32(out.len + 8, count, true);
    out.view.setUint32(out.len + 12, TIMED, true);
    out.view.setBigUint64(out.len + 16, BigInt(Math.max(0, Math.round(routineMs * 1e6))), true);
    out.len += 24;
    out.flush();
  }
}
