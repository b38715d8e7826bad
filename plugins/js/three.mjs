// plugins/js/three.mjs — three.js, audited through graze's worker protocol
// (docs/protocol.md), two versions side by side: r185 (three@0.185.1, its
// Ray.intersectTriangle from Geometric Tools, before three.js PR #33661) and
// r188 (three@0.188.0, Woop et al.'s watertight test since 0.186.0).
//
// Calls and mapping (JavaScript numbers: f64):
//   mesh/three.intersect-triangle-rNNN   Ray(o, d).intersectTriangle(a, b, c, false, target)
//       over every triangle (no culling), the nearest kept; every triangle hit
//       reported (GRAZE_REPORTS_HITS). t is three's own: Ray.at(t, target) is
//       wrapped to record the t it is given, so no t is re-derived from the
//       point. The direction is passed as given (the triangle test does not
//       need it unit).
//   sphere/three.intersect-sphere-rNNN   Ray(o, d / |d|).intersectSphere(sphere, target):
//       three.js asks for a unit direction (Raycaster.set), so the adapter
//       normalises d, as a user does; t along d is three's t / |d| (one more
//       rounding, the user's too).
//   mesh/three.intersect-triangle-cull-rNNN, polygon/…-cull-rNNN  the same with
//       backfaceCulling = true: a triangle is hit only from its front
//       (three culls where d·((b − a) × (c − a)) > 0), declared cullBack, so
//       only cases whose exact first hit is on front faces (and misses) are
//       judged.
//   mesh/three.raycaster-rNNN        Raycaster.intersectObject(mesh) on a Mesh of a
//       BufferGeometry with Float32 positions (what three.js users build: the
//       routine is f32, its inputs float) and an index, MeshBasicMaterial
//       with side DoubleSide (no culling); the direction normalised, as
//       Raycaster asks; its bounding-sphere and bounding-box pre-tests
//       included, as in every scene. t = distance / |d|, the distance being
//       three's |hit point − origin| (a length from the point), rounded to
//       f32 as the routine's answer; every intersection's faceIndex reported.
//   mesh/three.raycaster-front-rNNN  the same with side FrontSide, a material's
//       default (Raycaster culls back faces there: cullBack).
//   polygon/three.intersect-triangle-rNNN  the triangle test on a polygon of
//       three vertices (others: not applicable).
//   box/three.intersect-box-rNNN     Ray(o, d).intersectBox(Box3(min, max), target):
//       the slab test with 1/d (Williams et al.'s sign choice, NaN slabs
//       skipped); it returns the point closest on the positive side — the
//       entry, or the exit from inside — so it is declared firstSurface; t
//       is three's own (Ray.at wrapped), along d as given (no unit needed).
//   plane/three.intersect-plane-rNNN Ray(o, d).intersectPlane(Plane(n, c), target)
//       with n = (a, b, c) and the constant d of the case's plane as given
//       (three's t, -(o·n + c) / (n·d), does not depend on their scale); a
//       ray in the plane answers 0 there, three's choice.
// Contracts: a first-hit API for the sphere and the box (from inside, three
// returns the exit); the triangle loop is an enumeration (no parity
// contract stated).
const gw = await import(process.env.GRAZE_WORKER_JS);
import * as r188 from 'three';
import * as r185 from 'three-r185';

function kit(THREE, tag) {
  const ray = new THREE.Ray(), target = new THREE.Vector3();
  const a = new THREE.Vector3(), b = new THREE.Vector3(), c = new THREE.Vector3();
  const sph = new THREE.Sphere(), box3 = new THREE.Box3(), plane = new THREE.Plane();
  let lastT = null;
  const at = THREE.Ray.prototype.at;
  ray.at = function (t, out) {
    lastT = t;
    return at.call(this, t, out);
  };
  const triangleTest = (cull) => (o, d, p, q, r) => {
    ray.origin.set(o[0], o[1], o[2]);
    ray.direction.set(d[0], d[1], d[2]);
    a.set(p[0], p[1], p[2]), b.set(q[0], q[1], q[2]), c.set(r[0], r[1], r[2]);
    lastT = null;
    return ray.intersectTriangle(a, b, c, cull, target) === null ? null : lastT;
  };
  const triangle = triangleTest(false), culled = triangleTest(true);
  gw.meshOfTriangles(`intersect-triangle-${tag}`, 'f64',
                     `three@${THREE.REVISION} Ray.intersectTriangle over every triangle, no culling, nearest kept`, triangle);
  gw.meshOfTriangles(`intersect-triangle-cull-${tag}`, 'f64',
                     `three@${THREE.REVISION} Ray.intersectTriangle over every triangle, backfaceCulling, nearest kept`,
                     culled, { cullBack: true });
  const raycaster = new THREE.Raycaster();
  const raycast = (side, name, about, contract) =>
    gw.mesh(`${name}-${tag}`, 'f32',
            `three@${THREE.REVISION} Raycaster.intersectObject on a Mesh (Float32 positions, ${about}), t = distance / |d|`,
            (vertices, triangles) => {
              const g = new THREE.BufferGeometry();
              g.setAttribute('position', new THREE.Float32BufferAttribute(vertices.flat(), 3));
              g.setIndex(triangles.flat());
              const mesh = new THREE.Mesh(g, new THREE.MeshBasicMaterial({ side }));
              mesh.updateMatrixWorld(true);
              return mesh;
            },
            (mesh, o, d) => {
              const len = Math.hypot(d[0], d[1], d[2]);
              raycaster.ray.origin.set(o[0], o[1], o[2]);
              raycaster.ray.direction.set(d[0] / len, d[1] / len, d[2] / len);
              const found = raycaster.intersectObject(mesh, false);
              if (found.length === 0) return null;
              return { t: found[0].distance / len, triangle: found[0].faceIndex, hits: found.map((h) => h.faceIndex) };
            }, contract);
  raycast(THREE.DoubleSide, 'raycaster', 'DoubleSide');
  raycast(THREE.FrontSide, 'raycaster-front', "FrontSide, the material's default: back faces culled", { cullBack: true });
  gw.polygon(`intersect-triangle-${tag}`, 'f64', `three@${THREE.REVISION} Ray.intersectTriangle, no culling`,
             (o, d, v) => (v.length === 3 ? triangle(o, d, v[0], v[1], v[2]) : gw.NOT_APPLICABLE));
  gw.polygon(`intersect-triangle-cull-${tag}`, 'f64', `three@${THREE.REVISION} Ray.intersectTriangle, backfaceCulling`,
             (o, d, v) => (v.length === 3 ? culled(o, d, v[0], v[1], v[2]) : gw.NOT_APPLICABLE), { cullBack: true });
  gw.sphere(`intersect-sphere-${tag}`, 'f64',
            `three@${THREE.REVISION} Ray.intersectSphere on the normalised direction, t / |d|`,
            (o, d, cen, r) => {
              const len = Math.hypot(d[0], d[1], d[2]);
              ray.origin.set(o[0], o[1], o[2]);
              ray.direction.set(d[0] / len, d[1] / len, d[2] / len);
              sph.center.set(cen[0], cen[1], cen[2]);
              sph.radius = r;
              lastT = null;
              return ray.intersectSphere(sph, target) === null ? null : lastT / len;
            });
  gw.box(`intersect-box-${tag}`, 'f64',
         `three@${THREE.REVISION} Ray.intersectBox: the entry, or the exit from inside`,
         (o, d, lo, hi) => {
           ray.origin.set(o[0], o[1], o[2]);
           ray.direction.set(d[0], d[1], d[2]);
           box3.min.set(lo[0], lo[1], lo[2]);
           box3.max.set(hi[0], hi[1], hi[2]);
           lastT = null;
           return ray.intersectBox(box3, target) === null ? null : lastT;
         }, { firstSurface: true });
  gw.plane(`intersect-plane-${tag}`, 'f64', `three@${THREE.REVISION} Ray.intersectPlane`, (o, d, q) => {
    ray.origin.set(o[0], o[1], o[2]);
    ray.direction.set(d[0], d[1], d[2]);
    plane.normal.set(q[0], q[1], q[2]);
    plane.constant = q[3];
    lastT = null;
    return ray.intersectPlane(plane, target) === null ? null : lastT;
  });
}

kit(r185, 'r185');
kit(r188, 'r188');
gw.run('three');
