// plugins/js/rapier.mjs — Rapier (@dimforge/rapier3d-compat: Rust's parry
// compiled to WebAssembly, f32; the version pinned in package-lock.json),
// audited through graze's worker protocol (docs/protocol.md).
//
// Calls and mapping (f32: the inputs are rounded to float before the call, as
// the wasm build's Float32 vectors do, and its t is a float):
//   sphere/rapier.ball-cast-ray      new Ball(r).castRay(new Ray(o, d), c, identity,
//       1e30, false): the time of impact along d as given (parry's toi is in units
//       of the ray's direction), -1 a miss. solid = false: from inside, the exit,
//       as graze's sphere contract asks (solid = true answers 0 there).
//   box/rapier.cuboid-cast-ray       new Cuboid(hx, hy, hz).castRay(ray, centre, identity,
//       1e30, false), the cuboid kept as centre and half extents ((max + min)/2,
//       (max − min)/2, computed in double from the f32 bounds, then to f32 by
//       the wasm call: the library's own representation of a box); hollow, so
//       from inside the exit: a first-surface ray cast.
//   polyhedron/rapier.convex-cast-ray graze's halfspaces made a hull exactly
//       (plugins/js/lib/convex.mjs: its vertices rounded once), placed as a body
//       is: the shape's position the vertices' mean c and its vertices v − c
//       (in double, then f32); new ConvexPolyhedron(vertices, null) (parry
//       computes the hull, as ColliderDesc.convexHull does) .castRay(ray, c,
//       identity, 1e30, false): hollow, the first surface point. Unbounded
//       polyhedra: not applicable (a hull has vertices); a hull parry cannot
//       build (an exception): not applicable too, counted apart.
//   mesh/rapier.trimesh-cast-ray     per mesh new TriMesh(Float32Array vertices,
//       Uint32Array indices) (built once); per ray castRayAndGetNormal(ray, 0,
//       identity, 1e30, false): its timeOfImpact, featureId the triangle (the
//       only one reported: a first-hit API).
// Contracts: first hit; no parity stated.
const gw = await import(process.env.GRAZE_WORKER_JS);
import RAPIER from '@dimforge/rapier3d-compat';
import { hull } from './lib/convex.mjs';

await RAPIER.init();
const version = `@dimforge/rapier3d-compat@${RAPIER.version()}`;
const identity = { x: 0, y: 0, z: 0, w: 1 }, zero = { x: 0, y: 0, z: 0 };
const ray = new RAPIER.Ray({ x: 0, y: 0, z: 0 }, { x: 0, y: 0, z: 1 });
function aim(o, d) {
  ray.origin = { x: o[0], y: o[1], z: o[2] };
  ray.dir = { x: d[0], y: d[1], z: d[2] };
}

gw.sphere('ball-cast-ray', 'f32', `${version} Ball.castRay, hollow (from inside: the exit)`, (o, d, c, r) => {
  aim(o, d);
  const toi = new RAPIER.Ball(r).castRay(ray, { x: c[0], y: c[1], z: c[2] }, identity, 1e30, false);
  return toi < 0 ? null : toi;
});
gw.box('cuboid-cast-ray', 'f32', `${version} Cuboid.castRay (centre, half extents), hollow: the first surface point`,
       (o, d, lo, hi) => {
         aim(o, d);
         const shape = new RAPIER.Cuboid((hi[0] - lo[0]) / 2, (hi[1] - lo[1]) / 2, (hi[2] - lo[2]) / 2);
         const c = { x: (lo[0] + hi[0]) / 2, y: (lo[1] + hi[1]) / 2, z: (lo[2] + hi[2]) / 2 };
         const toi = shape.castRay(ray, c, identity, 1e30, false);
         return toi < 0 ? null : toi;
       }, { firstSurface: true });
gw.polyhedron('convex-cast-ray', 'f32', `${version} ConvexPolyhedron (parry's hull of the exact vertices).castRay, hollow: the first surface point`,
              (o, d, hs) => {
                const h = hull(hs);
                if (!h) return gw.NOT_APPLICABLE;
                const c = [0, 1, 2].map((k) => h.points.reduce((s, p) => s + p[k], 0) / h.points.length);
                const shape = new RAPIER.ConvexPolyhedron(Float32Array.from(h.points.flatMap((p) => [p[0] - c[0], p[1] - c[1], p[2] - c[2]])), null);
                aim(o, d);
                let toi;
                try {
                  toi = shape.castRay(ray, { x: c[0], y: c[1], z: c[2] }, identity, 1e30, false);
                } catch (e) {
                  return gw.NOT_APPLICABLE;
                }
                return toi < 0 ? null : toi;
              }, { firstSurface: true });
gw.mesh('trimesh-cast-ray', 'f32', `${version} TriMesh.castRayAndGetNormal, hollow, first hit`,
        (vertices, triangles) => new RAPIER.TriMesh(Float32Array.from(vertices.flat()), Uint32Array.from(triangles.flat())),
        (mesh, o, d) => {
          aim(o, d);
          const hit = mesh.castRayAndGetNormal(ray, zero, identity, 1e30, false);
          if (!hit) return null;
          return { t: hit.timeOfImpact, triangle: hit.featureId ?? -1, hits: hit.featureId >= 0 ? [hit.featureId] : [] };
        });
gw.run('rapier');
