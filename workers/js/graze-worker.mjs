// workers/js/graze-worker.mjs — audit a JavaScript ray-intersection routine
// with graze. A worker speaks graze's worker protocol (docs/protocol.md) on
// file descriptors 3 (requests) and 4 (answers); register each routine by
// family, name and type, then call run():
//
//   import * as gw from 'graze-worker.mjs';   // graze puts workers/js on NODE_PATH
//   gw.sphere('mine', 'f64', 'my sphere test', (o, d, c, r) => t /* or null for a miss */);
//   gw.run('myjs');                           // graze run --plugin mine.mjs ...
//
// The families and their arguments (the arrays of include/graze/plugin.h):
//   sphere(o, d, center, radius)   -> t | null
//   plane(o, d, plane)             -> t | null
//   polygon(o, d, vertices)        -> t | null     (vertices: [[x, y, z], ...])
//   mesh(prepare, intersect)       prepare(vertices, triangles) -> handle;
//                                  intersect(handle, o, d) -> {t, triangle, hits?} | null
// A routine may return NOT_APPLICABLE, or OUTSIDE_RANGE (the input is
// outside the library's stated working range: counted outside its contract). "f32" routines see every input
// rounded by Math.fround and their t is rounded too. An exception in a
// routine is that case's finding (crash:exception NAME); the worker goes on.
import fs from 'node:fs';

export const NOT_APPLICABLE = Symbol('not applicable');
export const OUTSIDE_RANGE = Symbol('outside range');
const TABLE = 0x47525a54, REQUEST = 0x47525a51, ANSWER = 0x47525a41, END = 0x47525a45;
const SAME_TAIL = 0x80000000, RAY_REALS = 6;
const TYPES = { f32: 1, f64: 2 };
const routines = [];

function register(family, name, type, description, call, mesh = false) {
  if (!(type in TYPES)) throw new Error(`graze-worker: type must be 'f32' or 'f64', not ${type}`);
  routines.push({ family, name, type, description, call, mesh });
}
const triples = (r, from) => {
  const out = [];
  for (let i = from; i + 2 < r.length; i += 3) out.push([r[i], r[i + 1], r[i + 2]]);
  return out;
};
export const sphere = (name, type, description, f) =>
  register('sphere', name, type, description, (r) => f(r.slice(0, 3), r.slice(3, 6), r.slice(6, 9), r[9]));
export const plane = (name, type, description, f) =>
  register('plane', name, type, description, (r) => f(r.slice(0, 3), r.slice(3, 6), r.slice(6, 10)));
export const polygon = (name, type, description, f) =>
  register('polygon', name, type, description, (r) => f(r.slice(0, 3), r.slice(3, 6), triples(r, 6)));
export function mesh(name, type, description, prepare, intersect) {
  let key = null, handle = null;
  register('mesh', name, type, description, (r, ints) => {
    const k = r.length + ':' + ints.length + ':' + r.slice(6).join(',') + ':' + ints.join(',');
    if (k !== key) {
      const tris = [];
      for (let i = 0; i + 2 < ints.length; i += 3) tris.push([ints[i], ints[i + 1], ints[i + 2]]);
      handle = prepare(triples(r, 6), tris);
      key = k;
    }
    return intersect(handle, r.slice(0, 3), r.slice(3, 6));
  }, true);
}

// ---------------------------------------------------------------- the wire

const f64 = new Float64Array(1), u64 = new BigUint64Array(f64.buffer);

// x as the 16 bytes of an x87 80-bit extended value (exact: every double is one).
function x87(view, at, x) {
  f64[0] = x;
  const bits = u64[0];
  const sign = bits >> 63n ? 0x8000 : 0;
  let e = Number((bits >> 52n) & 0x7ffn), m = bits & ((1n << 52n) - 1n);
  let sig, exp;
  if (e === 0x7ff) {
    sig = m ? 0xc000000000000000n : 0x8000000000000000n;
    exp = 0x7fff;
  } else if (e === 0 && m === 0n) {
    sig = 0n;
    exp = 0;
  } else {
    if (e === 0) {  // subnormal: normalise
      e = 1;
      while (!(m & (1n << 52n))) m <<= 1n, --e;
      m &= (1n << 52n) - 1n;
    }
    sig = (1n << 63n) | (m << 11n);
    exp = e - 1023 + 16383;
  }
  view.setBigUint64(at, sig, true);
  view.setUint16(at + 8, sign | exp, true);
}

function str(s) {
  const b = Buffer.from(s, 'utf8');
  const h = Buffer.alloc(4);
  h.writeUInt32LE(b.length);
  return Buffer.concat([h, b]);
}

class Input {
  constructor(fd) {
    this.fd = fd;
    this.buf = Buffer.alloc(1 << 16);
    this.pos = 0;
    this.len = 0;
  }
  read(n) {
    const out = Buffer.alloc(n);
    let got = 0;
    while (got < n) {
      if (this.pos === this.len) {
        this.len = fs.readSync(this.fd, this.buf, 0, this.buf.length, null);
        this.pos = 0;
        if (this.len === 0) return null;
      }
      const k = Math.min(n - got, this.len - this.pos);
      this.buf.copy(out, got, this.pos, this.pos + k);
      this.pos += k;
      got += k;
    }
    return out;
  }
}

function answer(seq, index, a) {
  const fault = Buffer.from(a.fault || '', 'utf8').subarray(0, 4096);
  const hits = a.hits || [];
  const b = Buffer.alloc(128 + 4 * hits.length + fault.length);
  const v = new DataView(b.buffer, b.byteOffset, b.length);
  v.setUint32(0, ANSWER, true);
  v.setUint32(4, seq, true);
  v.setUint32(8, index, true);
  v.setUint32(12, 0, true);
  v.setUint8(16, a.hit ? 1 : 0);
  v.setUint8(18, a.applicable === false ? 0 : 1);
  v.setUint8(19, a.outsideRange ? 1 : 0);
  v.setInt32(24, a.triangle ?? -1, true);
  x87(v, 32, a.t ?? 0);
  for (const at of [48, 64, 80, 96]) x87(v, at, 0);
  v.setUint32(112, hits.length, true);
  v.setUint32(116, fault.length, true);
  hits.forEach((h, i) => v.setInt32(128 + 4 * i, h, true));
  fault.copy(b, 128 + 4 * hits.length);
  return b;
}

function call(r, reals, ints) {
  const x = r.type === 'f32' ? reals.map(Math.fround) : reals;
  const res = r.mesh ? r.call(x, ints) : r.call(x);
  if (res === NOT_APPLICABLE) return { applicable: false };
  if (res === OUTSIDE_RANGE) return { outsideRange: true };
  if (res === null || res === undefined) return {};
  const round = r.type === 'f32' ? Math.fround : (t) => t;
  if (r.mesh) return { hit: true, t: round(res.t), triangle: res.triangle, hits: res.hits || [] };
  return { hit: true, t: round(res) };
}

function writeAll(b) {
  for (let off = 0; off < b.length;) off += fs.writeSync(4, b, off, b.length - off);
}

// Lists the registered routines to graze and answers its requests until it closes the pipe.
export function run(name) {
  const parts = [Buffer.alloc(8)];
  parts[0].writeUInt32LE(TABLE, 0);
  parts[0].writeUInt32LE(0, 4);
  parts.push(str(name));
  const n = Buffer.alloc(4);
  n.writeUInt32LE(routines.length);
  parts.push(n);
  for (const r of routines) {
    parts.push(str(r.name), str(r.family));
    const t = Buffer.alloc(4);
    t.writeUInt32LE(TYPES[r.type]);
    parts.push(t, str(r.description));
    const f = Buffer.alloc(4);
    f.writeUInt32LE(r.mesh ? 2 : 0);  // GRAZE_REPORTS_HITS for meshes
    parts.push(f);
  }
  fs.writeSync(4, Buffer.concat(parts));
  const input = new Input(3);
  let reals = [], ints = [];
  for (;;) {
    const head = input.read(20);
    if (!head) return;
    const magic = head.readUInt32LE(0), seq = head.readUInt32LE(4), routine = head.readUInt32LE(8);
    const count = head.readUInt32LE(12);
    if (magic !== REQUEST || routine >= routines.length) process.exit(2);
    const r = routines[routine];
    // The whole request is read before any answer is written, so that
    // neither side blocks on a full pipe (graze writes it all first).
    const cases = [];
    for (let i = 0; i < count; ++i) {
      const rec = input.read(8);
      const nr = rec.readUInt32LE(0), ni = rec.readUInt32LE(4);
      if (nr & SAME_TAIL) {
        const b = input.read(8 * RAY_REALS);
        for (let k = 0; k < RAY_REALS; ++k) reals[k] = b.readDoubleLE(8 * k);
      } else {
        const b = input.read(8 * nr), c = input.read(8 * ni);
        reals = new Array(nr);
        for (let k = 0; k < nr; ++k) reals[k] = b.readDoubleLE(8 * k);
        ints = new Array(ni);
        for (let k = 0; k < ni; ++k) ints[k] = Number(c.readBigInt64LE(8 * k));
      }
      cases.push([reals.slice(), ints]);
    }
    let pending = [], last = Date.now();
    for (let i = 0; i < count; ++i) {
      const [reals, ints] = cases[i];
      let a;
      try {
        a = call(r, reals, ints);
      } catch (e) {
        a = { fault: 'crash:exception ' + (e && e.constructor ? e.constructor.name : 'Error') };
      }
      // Answers go out at least every tenth of a second (graze's deadline
      // for the next answer is the case timeout and half a second).
      pending.push(answer(seq, i, a));
      const now = Date.now();
      if (now - last >= 100 || pending.length >= 512) {
        writeAll(Buffer.concat(pending));
        pending = [];
        last = now;
      }
    }
    const end = Buffer.alloc(16);
    end.writeUInt32LE(END, 0);
    end.writeUInt32LE(seq, 4);
    end.writeUInt32LE(count, 8);
    end.writeUInt32LE(0, 12);
    pending.push(end);
    writeAll(Buffer.concat(pending));
  }
}
