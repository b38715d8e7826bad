// plugins/js/cannon.mjs — cannon-es (cannon-es@0.20.0, the physics engine of
// many three.js games), audited through graze's worker protocol
// (docs/protocol.md).
//
// Calls and mapping (JavaScript numbers: f64): World.raycastClosest(from,
// to, {}, result) on a world of one static body (mass 0) at the object's
// place, as a game's picking or line-of-sight query calls it. cannon-es
// casts segments: from = o, to = o + L d with L = 2(|o| + the object's
// reach)/|d| + 1, so every hit is inside the segment; t = result.distance /
// |d| (cannon's distance is |hit point − from|, a length: its rounding is
// the library's answer as users read it).
//   sphere/cannon.ray-sphere       a Sphere(r) body at the centre.
//   box/cannon.ray-box             a Box(half extents) body at the centre: cannon keeps a box as
//       centre and half extents ((max + min)/2, (max − min)/2: the library's
//       own rounding of the given bounds); the first surface point the ray
//       meets (a first-surface ray cast).
//   polyhedron/cannon.ray-convex   graze's halfspaces made a hull exactly (plugins/js/lib/convex.mjs:
//       its vertices rounded once), placed as a body is: a ConvexPolyhedron
//       of the vertices v − c (faces counter-clockwise seen from outside, as
//       cannon asks) on a body at their mean c; the first surface point the
//       ray meets. Unbounded polyhedra: not applicable (a hull has vertices).
//   mesh/cannon.ray-trimesh        a Trimesh(vertices, indices) body (its octree built once
//       per mesh); the triangle from result.hitFaceIndex.
// Contracts: a closest-hit query; no answer is promised from inside a solid
// (cannon reports the surfaces its segment crosses: from inside a sphere or
// a box, the exit, which graze judges as the first surface point).
const gw = await import(process.env.GRAZE_WORKER_JS);
import * as CANNON from 'cannon-es';
import { hull } from './lib/convex.mjs';

const len3 = (v) => Math.hypot(v[0], v[1], v[2]);
// The closest hit of the segment o -> o + L d in `world`: [t along d, the hit's face index] or null.
function cast(world, o, d, reach) {
  const dl = len3(d);
  const L = (2 * (len3(o) + reach)) / dl + 1;
  const from = new CANNON.Vec3(o[0], o[1], o[2]);
  const to = new CANNON.Vec3(o[0] + L * d[0], o[1] + L * d[1], o[2] + L * d[2]);
  const res = new CANNON.RaycastResult();
  world.raycastClosest(from, to, {}, res);
  return res.hasHit ? [res.distance / dl, res.hitFaceIndex] : null;
}
function worldOf(shape, at) {
  const world = new CANNON.World();
  // The position goes in with the shape: the constructor computes the body's
  // AABB (updateMassProperties), which the broadphase then trusts until a
  // step; a position set after it would leave the AABB at the origin.
  const body = new CANNON.Body({ mass: 0, shape, position: new CANNON.Vec3(at[0], at[1], at[2]) });
  world.addBody(body);
  return world;
}

gw.sphere('ray-sphere', 'f64', 'cannon-es World.raycastClosest on a Sphere body, t = distance / |d|', (o, d, c, r) => {
  const hit = cast(worldOf(new CANNON.Sphere(r), c), o, d, len3(c) + r);
  return hit && hit[0];
});
gw.box('ray-box', 'f64', 'cannon-es World.raycastClosest on a Box body (centre, half extents): the first surface point',
       (o, d, lo, hi) => {
         const c = [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2];
         const h = new CANNON.Vec3((hi[0] - lo[0]) / 2, (hi[1] - lo[1]) / 2, (hi[2] - lo[2]) / 2);
         const hit = cast(worldOf(new CANNON.Box(h), c), o, d, Math.max(len3(lo), len3(hi)) * 2);
         return hit && hit[0];
       }, { firstSurface: true });
gw.polyhedron('ray-convex', 'f64',
              'cannon-es World.raycastClosest on a ConvexPolyhedron body (the exact hull, vertices rounded once): the first surface point',
              (o, d, hs) => {
                const h = hull(hs);
                if (!h) return gw.NOT_APPLICABLE;
                const c = [0, 1, 2].map((k) => h.points.reduce((s, p) => s + p[k], 0) / h.points.length);
                const shape = new CANNON.ConvexPolyhedron({
                  vertices: h.points.map((p) => new CANNON.Vec3(p[0] - c[0], p[1] - c[1], p[2] - c[2])),
                  faces: h.faces,
                });
                const hit = cast(worldOf(shape, c), o, d, Math.max(...h.points.map(len3)));
                return hit && hit[0];
              }, { firstSurface: true });
gw.mesh('ray-trimesh', 'f64', 'cannon-es World.raycastClosest on a Trimesh body, the triangle from hitFaceIndex',
        (vertices, triangles) => {
          const shape = new CANNON.Trimesh(vertices.flat(), triangles.flat());
          return { world: worldOf(shape, [0, 0, 0]), reach: Math.max(0, ...vertices.map(len3)) };
        },
        (m, o, d) => {
          const hit = cast(m.world, o, d, m.reach);
          return hit && { t: hit[0], triangle: hit[1] };
        });
gw.run('cannon');
