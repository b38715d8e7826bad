// plugins/js/playcanvas.mjs — PlayCanvas's shapes (playcanvas@2.24.3, its
// core/shape classes, as the engine's picking and culling call them),
// audited through graze's worker protocol (docs/protocol.md).
//
// Calls and mapping (JavaScript numbers: f64). None of the calls returns a
// t, only a point, which each computes as point.copy(ray.direction)
// .mulScalar(t).add(ray.origin): the adapter's point records the t its
// mulScalar is given (PlayCanvas's own t, not re-derived from the point).
//   sphere/playcanvas.bounding-sphere   BoundingSphere(center, r).intersectsRay(Ray(o, d/|d|), point):
//       the direction normalised, as PlayCanvas's Ray asks (its b is taken
//       on a normalised copy, its point on the direction as given); t
//       along d is PlayCanvas's t / |d|. From inside: the exit.
//   box/playcanvas.bounding-box         BoundingBox.setMinMax(min, max) then intersectsRay(Ray(o, d), point):
//       the box kept as centre and half extents ((max + min)/2, (max − min)/2:
//       the library's own rounding of the given bounds); slabs by division,
//       a zero direction component by the origin's side; the entry, or the
//       exit from inside: a first-surface ray cast.
//   box/playcanvas.oriented-box         new OrientedBox(Mat4().setTranslate(centre), half extents)
//       .intersectsRay(Ray(o, d), point): the ray taken into the box's frame by
//       the inverse of its world matrix (a Mat4 is a Float32Array: the centre
//       as the matrix holds it, rounded to float — the library's own
//       representation), then the bounding box's test there; the t recorded as
//       for the bounding box, in the box's frame (a translation: the same t).
//   plane/playcanvas.plane              Plane(n, d).intersectsRay(Ray(o, d), point), the case's
//       a b c as n and d as the distance (t = −(n·o + d)/(n·d) does not
//       depend on their scale); n·d = 0 is a miss, even in the plane.
//   polygon/playcanvas.tri              Tri(v0, v1, v2).intersectsRay(Ray(o, d), point): Möller–
//       Trumbore with EPSILON = 1e-6 on the determinant and on t (t ≤ 1e-6
//       is a miss); three vertices only (others: not applicable).
//   mesh/playcanvas.tri                 the same over every triangle, the nearest kept, every
//       triangle hit reported (an enumeration: no parity contract stated).
// Contracts: first-hit for the sphere and the box (the exit from inside).
const gw = await import(process.env.GRAZE_WORKER_JS);
import { Vec3, Mat4, Ray, BoundingBox, BoundingSphere, OrientedBox, Plane, Tri } from 'playcanvas';

const ray = new Ray(), point = new Vec3();
let lastT = null;
const mulScalar = Vec3.prototype.mulScalar;
point.mulScalar = function (s) {
  lastT = s;
  return mulScalar.call(this, s);
};
const set = (v, a) => v.set(a[0], a[1], a[2]);
const lo = new Vec3(), hi = new Vec3();
const sph = new BoundingSphere(), box = new BoundingBox(), plane = new Plane(), tri = new Tri();

gw.sphere('bounding-sphere', 'f64', 'playcanvas BoundingSphere.intersectsRay on the normalised direction, t / |d|',
          (o, d, c, r) => {
            const len = Math.hypot(d[0], d[1], d[2]);
            set(ray.origin, o);
            ray.direction.set(d[0] / len, d[1] / len, d[2] / len);
            set(sph.center, c);
            sph.radius = r;
            lastT = null;
            return sph.intersectsRay(ray, point) ? lastT / len : null;
          });
gw.box('bounding-box', 'f64', 'playcanvas BoundingBox.setMinMax, intersectsRay: the entry, or the exit from inside',
       (o, d, min, max) => {
         set(ray.origin, o);
         set(ray.direction, d);
         box.setMinMax(set(lo, min), set(hi, max));
         lastT = null;
         return box.intersectsRay(ray, point) ? lastT : null;
       }, { firstSurface: true });
gw.box('oriented-box', 'f64', 'playcanvas OrientedBox(Mat4 translation to the centre, half extents).intersectsRay: the entry, or the exit from inside',
       (o, d, min, max) => {
         set(ray.origin, o);
         set(ray.direction, d);
         const c = [(min[0] + max[0]) / 2, (min[1] + max[1]) / 2, (min[2] + max[2]) / 2];
         const h = new Vec3((max[0] - min[0]) / 2, (max[1] - min[1]) / 2, (max[2] - min[2]) / 2);
         const obb = new OrientedBox(new Mat4().setTranslate(c[0], c[1], c[2]), h);
         lastT = null;
         return obb.intersectsRay(ray, point) ? lastT : null;
       }, { firstSurface: true });
gw.plane('plane', 'f64', 'playcanvas Plane.intersectsRay', (o, d, q) => {
  set(ray.origin, o);
  set(ray.direction, d);
  plane.set(q[0], q[1], q[2], q[3]);
  lastT = null;
  return plane.intersectsRay(ray, point) ? lastT : null;
});
const triangle = (o, d, a, b, c) => {
  set(ray.origin, o);
  set(ray.direction, d);
  set(tri.v0, a), set(tri.v1, b), set(tri.v2, c);
  lastT = null;
  return tri.intersectsRay(ray, point) ? lastT : null;
};
gw.polygon('tri', 'f64', 'playcanvas Tri.intersectsRay (Möller–Trumbore, EPSILON 1e-6)',
           (o, d, v) => (v.length === 3 ? triangle(o, d, v[0], v[1], v[2]) : gw.NOT_APPLICABLE));
gw.meshOfTriangles('tri', 'f64', 'playcanvas Tri.intersectsRay over every triangle, nearest kept', triangle);
gw.run('playcanvas');
