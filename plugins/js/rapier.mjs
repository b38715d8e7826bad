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
//   mesh/rapier.trimesh-cast-ray     per mesh new TriMesh(Float32Array vertices,
//       Uint32Array indices) (built once); per ray castRayAndGetNormal(ray, 0,
//       identity, 1e30, false): its timeOfImpact, featureId the triangle (the
//       only one reported: a first-hit API).
// Contracts: first hit; no parity stated.
const gw = await import(process.env.GRAZE_WORKER_JS);
import RAPIER from '@dimforge/rapier3d-compat';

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
gw.mesh('trimesh-cast-ray', 'f32', `${version} TriMesh.castRayAndGetNormal, hollow, first hit`,
        (vertices, triangles) => new RAPIER.TriMesh(Float32Array.from(vertices.flat()), Uint32Array.from(triangles.flat())),
        (mesh, o, d) => {
          aim(o, d);
          const hit = mesh.castRayAndGetNormal(ray, zero, identity, 1e30, false);
          if (!hit) return null;
          return { t: hit.timeOfImpact, triangle: hit.featureId ?? -1, hits: hit.featureId >= 0 ? [hit.featureId] : [] };
        });
gw.run('rapier');
