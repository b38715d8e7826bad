// plugins/js/babylon.mjs — Babylon.js (@babylonjs/core, the version pinned
// in package-lock.json), audited through graze's worker protocol
// (docs/protocol.md).
//
// Calls and mapping (JavaScript numbers: f64):
//   mesh/babylon.intersects-triangle    new Ray(o, d).intersectsTriangle(v0, v1, v2) over
//       every triangle, the nearest kept, every triangle hit reported. Babylon's
//       test is Moller-Trumbore with its barycentrics accepted within the ray's
//       epsilon (default Epsilon = 0.001): the triangle grows by 0.001 of its
//       parameter range (false hits beside an edge, no cracks). IntersectionInfo's
//       distance is the t along d as given (the adapter normalises nothing).
//   polygon/babylon.intersects-triangle the same on a polygon of three vertices.
//   plane/babylon.intersects-plane      new Ray(o, d).intersectsPlane(new Plane(a, b, c, d)):
//       (-d - n.o) / n.d, null when |n.d| < 1e-6 (a threshold in the plane's and
//       the direction's own units), 0 for a plane up to 1e-6 behind the origin.
//   mesh/babylon.pick-with-ray          per mesh a Scene on a NullEngine (headless) holding
//       one Mesh of the case's vertices and indices (VertexData.applyToMesh:
//       Babylon keeps positions as Float32, so the routine is f32, its inputs
//       float) and a StandardMaterial (without a material Babylon answers the
//       bounding box); per ray scene.pickWithRay(new Ray(o, d / |d|), only
//       that mesh): the direction normalised, as createPickingRay gives it;
//       its bounding-sphere and bounding-box pre-tests (Ray.intersectsSphere,
//       intersectsBox) included, as in every pick; t = distance / |d|, the
//       distance Babylon's |picked point − origin|; faceId the triangle.
//       Babylon's picking culls no face (backFaceCulling is the renderer's).
// Left out: Ray.intersectsSphere and intersectsBox answer a boolean (a culling
// test with a unit direction assumed), no t: they are judged only inside the
// pick, as its pre-tests.
const gw = await import(process.env.GRAZE_WORKER_JS);
import { Ray } from '@babylonjs/core/Culling/ray.core.js';
import { Vector3 } from '@babylonjs/core/Maths/math.vector.pure.js';
import { Plane } from '@babylonjs/core/Maths/math.plane.js';
import { NullEngine } from '@babylonjs/core/Engines/nullEngine.js';
import { Scene } from '@babylonjs/core/scene.js';
import { Mesh } from '@babylonjs/core/Meshes/mesh.js';
import { VertexData } from '@babylonjs/core/Meshes/mesh.vertexData.js';
import { StandardMaterial } from '@babylonjs/core/Materials/standardMaterial.js';
import { Ray as PickRay } from '@babylonjs/core/Culling/ray.js';  // with Scene.pickWithRay
import { Logger } from '@babylonjs/core/Misc/logger.js';

const pkg = JSON.parse((await import('node:fs')).readFileSync(new URL('./node_modules/@babylonjs/core/package.json', import.meta.url)));
const version = `@babylonjs/core@${pkg.version}`;
const ray = new Ray(new Vector3(), new Vector3(0, 0, 1));
const a = new Vector3(), b = new Vector3(), c = new Vector3();

function aim(o, d) {
  ray.origin.set(o[0], o[1], o[2]);
  ray.direction.set(d[0], d[1], d[2]);
}
function triangle(p, q, r) {
  a.set(p[0], p[1], p[2]), b.set(q[0], q[1], q[2]), c.set(r[0], r[1], r[2]);
  const info = ray.intersectsTriangle(a, b, c);
  return info === null ? null : info.distance;
}

gw.meshOfTriangles('intersects-triangle', 'f64', `${version} Ray.intersectsTriangle over every triangle (epsilon 0.001), nearest kept`,
                   (o, d, a, b, c) => {
                     aim(o, d);
                     return triangle(a, b, c);
                   });
gw.polygon('intersects-triangle', 'f64', `${version} Ray.intersectsTriangle (epsilon 0.001)`, (o, d, v) => {
  if (v.length !== 3) return gw.NOT_APPLICABLE;
  aim(o, d);
  return triangle(v[0], v[1], v[2]);
});
gw.plane('intersects-plane', 'f64', `${version} Ray.intersectsPlane (parallel below |n.d| < 1e-6)`, (o, d, p) => {
  aim(o, d);
  return ray.intersectsPlane(new Plane(p[0], p[1], p[2], p[3]));
});
Logger.LogLevels = Logger.ErrorLogLevel;  // the engine's banner is not an answer
let engine = null, scene = null;
gw.mesh('pick-with-ray', 'f32', `${version} Scene.pickWithRay on a Mesh (Float32 positions), t = distance / |d|`,
        (vertices, triangles) => {
          engine ??= new NullEngine();
          scene?.dispose();
          scene = new Scene(engine);
          const mesh = new Mesh('case', scene), data = new VertexData();
          data.positions = vertices.flat();
          data.indices = triangles.flat();
          data.applyToMesh(mesh);
          mesh.material = new StandardMaterial('case', scene);
          mesh.computeWorldMatrix(true);
          return { scene, mesh, ray: new PickRay(new Vector3(), new Vector3(0, 0, 1)) };
        },
        (m, o, d) => {
          const len = Math.hypot(d[0], d[1], d[2]);
          m.ray.origin.set(o[0], o[1], o[2]);
          m.ray.direction.set(d[0] / len, d[1] / len, d[2] / len);
          const pick = m.scene.pickWithRay(m.ray, (x) => x === m.mesh);
          if (!pick || !pick.hit || pick.faceId < 0) return null;
          return { t: pick.distance / len, triangle: pick.faceId };
        });
gw.run('babylon');
