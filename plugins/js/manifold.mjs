// plugins/js/manifold.mjs — manifold-3d (the geometry kernel of OpenSCAD's
// and Blender's newest booleans, compiled to WebAssembly; the version
// pinned in package-lock.json), audited through graze's worker protocol
// (docs/protocol.md).
//
// Calls and mapping:
//   mesh/manifold.ray-cast   per mesh new Manifold(new Mesh({numProp: 3,
//       vertProperties: Float32Array of the vertices, triVerts, faceID: each
//       triangle's own index})): the JavaScript binding takes float
//       positions (MeshGL), so the routine is f32, its inputs float. Manifold
//       accepts only a closed, oriented 2-manifold: any other mesh (an open
//       quad, a fan) throws "Not manifold" and its cases are not applicable.
//       Per ray rayCast(o, o + L d): a segment, L a power of two beyond the
//       mesh's reach (so every hit is inside it, and distance · L is exact),
//       the endpoint rounded in double as a user's would be; each hit's
//       distance is a fraction of the segment, t = distance · L. A hit's
//       faceID is Manifold's own triangle order: the triangle graze names is
//       the output mesh's faceID of it (the index the adapter gave). Every
//       hit is reported, the nearest first (an all-hits API; no parity
//       contract stated).
const gw = await import(process.env.GRAZE_WORKER_JS);
import Module from 'manifold-3d';

const pkg = JSON.parse((await import('node:fs')).readFileSync(new URL('./node_modules/manifold-3d/package.json', import.meta.url)));
const wasm = await Module();
wasm.setup();
const { Manifold, Mesh } = wasm;
const len3 = (v) => Math.hypot(v[0], v[1], v[2]);

gw.mesh('ray-cast', 'f32', `manifold-3d@${pkg.version} Manifold.rayCast on the segment o -> o + L d (closed manifolds only), t = distance L`,
        (vertices, triangles) => {
          let manifold;
          try {
            manifold = new Manifold(new Mesh({
              numProp: 3,
              vertProperties: Float32Array.from(vertices.flat()),
              triVerts: Uint32Array.from(triangles.flat()),
              faceID: Uint32Array.from(triangles.keys()),
            }));
          } catch (e) {
            return null;  // not a closed 2-manifold: Manifold refuses it
          }
          return { manifold, faceOf: manifold.getMesh().faceID, reach: Math.max(0, ...vertices.map(len3)) };
        },
        (m, o, d) => {
          if (m === null) return gw.NOT_APPLICABLE;
          const L = 2 ** Math.ceil(Math.log2((2 * (len3(o) + m.reach)) / len3(d) + 1));
          const hits = m.manifold.rayCast([o[0], o[1], o[2]], [o[0] + L * d[0], o[1] + L * d[1], o[2] + L * d[2]]);
          if (hits.length === 0) return null;
          const tri = (h) => m.faceOf[Number(h.faceID)];
          return { t: hits[0].distance * L, triangle: tri(hits[0]), hits: hits.map(tri) };
        });
gw.run('manifold');
