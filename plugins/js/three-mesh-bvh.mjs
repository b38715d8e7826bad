// plugins/js/three-mesh-bvh.mjs — three-mesh-bvh (the version pinned in
// package-lock.json, on the three.js beside it), audited through graze's
// worker protocol (docs/protocol.md): a BVH's traversal as well as its
// triangle test.
//
// Calls and mapping (JavaScript numbers: f64):
//   mesh/three-mesh-bvh.raycast-first   per mesh a BufferGeometry (Float32 positions are
//       three's default; the adapter gives a Float64Array, so the vertices are the
//       case's own) with an index, and new MeshBVH(geometry) (its default build);
//       per ray bvh.raycastFirst(new Ray(o, d / |d|), DoubleSide): the ray is made
//       unit, as three.js asks, and the hit's distance (|origin - point|, three-mesh-
//       bvh's own) is over |d| to be a t along d (one more rounding, the user's
//       too). faceIndex is the triangle.
//   mesh/three-mesh-bvh.raycast         bvh.raycast(ray, DoubleSide): every hit, the nearest
//       kept, every triangle reported.
// Contracts: an enumeration (raycast) and a first hit (raycastFirst); no parity stated.
const gw = await import(process.env.GRAZE_WORKER_JS);
import * as THREE from 'three';
import { MeshBVH } from 'three-mesh-bvh';

const pkg = JSON.parse((await import('node:fs')).readFileSync(new URL('./node_modules/three-mesh-bvh/package.json', import.meta.url)));
const version = `three-mesh-bvh@${pkg.version} on three@${THREE.REVISION}`;
const ray = new THREE.Ray();

function build(vertices, triangles) {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(Float64Array.from(vertices.flat()), 3));
  g.setIndex(triangles.flat());
  return new MeshBVH(g);
}
function aim(o, d) {
  const len = Math.hypot(d[0], d[1], d[2]);
  ray.origin.set(o[0], o[1], o[2]);
  ray.direction.set(d[0] / len, d[1] / len, d[2] / len);
  return len;
}

gw.mesh('raycast-first', 'f64', `${version} MeshBVH.raycastFirst, DoubleSide, distance / |d|`, build, (bvh, o, d) => {
  const len = aim(o, d);
  const hit = bvh.raycastFirst(ray, THREE.DoubleSide);
  return hit && { t: hit.distance / len, triangle: hit.faceIndex, hits: [hit.faceIndex] };
});
gw.mesh('raycast', 'f64', `${version} MeshBVH.raycast, DoubleSide, every hit, nearest kept`, build, (bvh, o, d) => {
  const len = aim(o, d);
  const all = bvh.raycast(ray, THREE.DoubleSide);
  if (all.length === 0) return null;
  let best = all[0];
  for (const h of all) if (h.distance < best.distance) best = h;
  return { t: best.distance / len, triangle: best.faceIndex, hits: [...new Set(all.map((h) => h.faceIndex))] };
});
gw.run('three-mesh-bvh');
