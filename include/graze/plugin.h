/* graze/plugin.h — the plugin ABI: intersection routines graze did not
 * compile, audited beside its exact oracle.
 *
 * Plain C, stable, versioned. A plugin is a shared library exporting
 *
 *     int graze_plugin_entry(unsigned host_abi, graze_plugin* out);
 *
 * which fills `out` (abi, name, the table of routines) and returns 0, or
 * returns nonzero to refuse (for example a host_abi it does not know). graze
 * refuses a plugin whose abi differs from its own GRAZE_PLUGIN_ABI, a
 * missing entry point, a duplicate routine name, or a malformed table, with a
 * message that says which.
 *
 * A routine is named <family>/<plugin>.<name>/<type> in graze, e.g.
 * sphere/mine.fast/f64: the '.' never occurs in a built-in name, so plugin
 * routines cannot collide with graze's own.
 *
 * Every routine sees the case's inputs rounded to its own type (float,
 * double, or long double = x87 80-bit extended) and answers in it. Arrays
 * are passed as pointers to the routine's type, row after row. The ray is
 * o + t d, t >= 0, d not necessarily unit.
 *
 * The functions, by family (T the routine's type):
 *
 *   sphere      int f(const T o[3], const T d[3], const T center[3], T radius, T *t)
 *   quadric     int f(const T o[3], const T d[3], const T coef[10], T *t)
 *                 coef: A B C D E F G H J K of A x² + B xy + C xz + D y² + E yz
 *                 + F z² + G x + H y + J z + K = 0
 *   plane       int f(const T o[3], const T d[3], const T plane[4], T *t)
 *                 plane: a b c d of a x + b y + c z + d = 0
 *   polygon     int f(const T o[3], const T d[3], const T *vertices, int count, T *t)
 *                 vertices: count rows of x y z (a triangle has count = 3)
 *     each returns 1 and sets *t (the first hit, t >= 0), 0 for a miss, or
 *     GRAZE_NOT_APPLICABLE for an input it does not handle.
 *   polyhedron  int f(const T o[3], const T d[3], const T *halfspaces, int count, T *t0, T *t1)
 *                 halfspaces: count rows of a b c d of a x + b y + c z + d <= 0;
 *     returns GRAZE_MISS, GRAZE_HIT (enters at *t0, leaves at *t1),
 *     GRAZE_INSIDE (the origin is inside, leaves at *t1; +inf if unbounded)
 *     or GRAZE_NOT_APPLICABLE.
 *     With GRAZE_FIRST_SURFACE (a ray cast that knows no interval, as a
 *     physics engine's): returns GRAZE_HIT with *t0 the first point of the
 *     polyhedron's surface on the ray (where it enters, or where it leaves
 *     from an origin inside), or GRAZE_MISS; *t1 is not read.
 *   box         int f(const T o[3], const T d[3], const T lo[3], const T hi[3], T *t0, T *t1)
 *                 the axis-aligned box lo <= x <= hi (lo = hi on an axis: a
 *                 flat box); returns and flags as for a polyhedron: a touch
 *                 (entry = exit: through an edge, a corner, a flat box) is a
 *                 hit the routine must report.
 *   implicit    int f(const T o[3], const T d[3], int shape, const T *params, int count, T *t)
 *                 shape GRAZE_IMPLICIT_TORUS: params = cx cy cz axis R r
 *                   (axis 0, 1, 2 for x, y, z; ((X²+Y²+Z²) + R² − r²)² −
 *                   4R²(the two coordinates across the axis)², X = x − cx);
 *                 GRAZE_IMPLICIT_TANGLECUBE: params = cx cy cz s
 *                   (X⁴ − 5X² + Y⁴ − 5Y² + Z⁴ − 5Z² + 11.8, X = (x − cx)/s);
 *                 GRAZE_IMPLICIT_SUPERELLIPSOID: params = cx cy cz a b c n
 *                   ((X/a)ⁿ + (Y/b)ⁿ + (Z/c)ⁿ − 1, n = 2, 4 or 6);
 *                 GRAZE_IMPLICIT_TERMS: params = bx by bz bradius (the ball
 *                   to search) then count rows of coef i j k (Σ coef xⁱ yʲ zᵏ,
 *                   i + j + k <= 6; the exponents as values of T);
 *                 count is the number of terms (0 for the named shapes).
 *     returns 1 and sets *t (the first root t >= 0), 0 for a miss, or
 *     GRAZE_NOT_APPLICABLE (a routine for tori only returns it for the rest).
 *   point-in-polygon
 *               int f(const T point[2], const T *xy, const int *ring_sizes, int ring_count, int rule)
 *                 xy: every ring's vertices as rows of x y, the outer ring
 *                 first, then each hole, ring k of ring_sizes[k] vertices
 *                 (closed implicitly: the first is not repeated); rule
 *                 GRAZE_EVEN_ODD or GRAZE_NONZERO (the rings may then
 *                 self-intersect);
 *     returns GRAZE_HIT (inside), GRAZE_MISS (outside), GRAZE_BOUNDARY (on
 *     an edge or at a vertex, for a routine with GRAZE_BOUNDARY_REPORTED) or
 *     GRAZE_NOT_APPLICABLE (a rule or holes it does not handle). Its
 *     contract on the boundary is a flag: GRAZE_BOUNDARY_CLOSED (a boundary
 *     point is inside: Boost.Geometry's covered_by), GRAZE_BOUNDARY_OPEN (it
 *     is outside: within) or GRAZE_BOUNDARY_REPORTED (it says
 *     GRAZE_BOUNDARY); without one it promises nothing there and boundary
 *     points are not judged.
 *   quadratic   int f(T a, T b, T c, T roots[2])
 *     returns the number of real roots (0, 1 or 2), smaller first.
 *   mesh        three functions, so that an acceleration structure is built
 *               once per mesh, not once per ray:
 *     void *prepare(const T *vertices, int vertex_count,
 *                   const long long *triangles, int triangle_count)
 *       vertices: rows of x y z; triangles: rows of three vertex indices;
 *       returns a handle (NULL: failed; the cases are then not applicable);
 *     int intersect(void *handle, const T o[3], const T d[3], T *t, int *triangle,
 *                   int *hits, int max_hits, int *hit_count)
 *       returns 1 and sets *t and *triangle (the first hit) or 0 for a miss;
 *       with GRAZE_REPORTS_HITS, also every triangle hit, in hits[0 ..
 *       *hit_count) (at most max_hits);
 *     void release(void *handle).
 *
 * Unless a routine's flags say GRAZE_THREAD_SAFE, graze never calls it from
 * two threads of one process at once. Out of process (the default) every
 * worker is a process of its own: a crash, a hang, or a change to the
 * floating-point environment (rounding mode, FTZ, DAZ) is a finding on the
 * case that caused it, and the campaign goes on.
 */
#ifndef GRAZE_PLUGIN_H
#define GRAZE_PLUGIN_H

#ifdef __cplusplus
extern "C" {
#endif

#define GRAZE_PLUGIN_ABI 1u

typedef enum graze_scalar { GRAZE_F32 = 1, GRAZE_F64 = 2, GRAZE_F80 = 3 } graze_scalar;

/* Routine flags. */
#define GRAZE_THREAD_SAFE 1u  /* may be called from several threads at once */
#define GRAZE_REPORTS_HITS 2u /* meshes: reports every triangle hit */
#define GRAZE_FIRST_SURFACE 4u /* polyhedra: reports the first surface point only (see below) */
/* Contracts a library states, so that its figures count only the cases it
 * promises to answer:
 *   GRAZE_NO_INSIDE: no answer from inside a solid (Bullet's rayTest):
 *     sphere, quadric and polyhedron cases whose origin is exactly inside
 *     are counted as outside_contract, not judged;
 *   GRAZE_PARITY: meshes with GRAZE_REPORTS_HITS: every crossing is reported
 *     once (a ray through a shared edge, one triangle), as a renderer's
 *     parity needs; without it an enumeration's both triangles at an edge
 *     are counted as double_reports, not as a failure;
 *   GRAZE_CULL_BACK: meshes and polygons: back faces are culled (three.js's
 *     intersectTriangle with backfaceCulling): a face is hit only from its
 *     front, where the ray meets it against its normal (d·n < 0, n =
 *     (v1 − v0) × (v2 − v0) for a triangle, the winding's by the right hand
 *     for a polygon: counter-clockwise seen from the ray's origin). Cases
 *     whose exact first hit is on a back face or edge-on (any face holding
 *     the hit point not a front face) are counted as outside_contract, not
 *     judged; the rest (front-face hits, and misses) are judged as usual. */
#define GRAZE_NO_INSIDE 8u
#define GRAZE_PARITY 16u
#define GRAZE_CULL_BACK 32u
/* Points in polygons: the routine's answer on the boundary (at most one). */
#define GRAZE_BOUNDARY_CLOSED 64u
#define GRAZE_BOUNDARY_OPEN 128u
#define GRAZE_BOUNDARY_REPORTED 256u

/* Points in polygons: the fill rule argument. */
#define GRAZE_EVEN_ODD 0
#define GRAZE_NONZERO 1

/* Implicit surfaces: the shape argument. */
#define GRAZE_IMPLICIT_TERMS 0
#define GRAZE_IMPLICIT_TORUS 1
#define GRAZE_IMPLICIT_TANGLECUBE 2
#define GRAZE_IMPLICIT_SUPERELLIPSOID 3

/* Return values. */
#define GRAZE_MISS 0
#define GRAZE_HIT 1
#define GRAZE_INSIDE 2
#define GRAZE_BOUNDARY 3 /* points in polygons: on the boundary */
#define GRAZE_NOT_APPLICABLE (-1)
/* Any routine but the expression family's may also return
 * GRAZE_OUTSIDE_RANGE: the input is outside the working range the library
 * states or asserts (Embree's ray.valid(): every |o_k|, |d_k| <= 1.844e18),
 * so the library is not asked. The case is counted as outside_contract,
 * not judged; the routine's description should state the bound. */
#define GRAZE_OUTSIDE_RANGE (-2)

typedef void (*graze_function)(void); /* cast to the family's signature above */

typedef struct graze_routine {
  const char *name;        /* the variant, [a-z0-9_-]+, e.g. "fast" */
  const char *family;      /* "sphere", "quadric", "plane", "polygon", "polyhedron", "box", "quadratic", "mesh", "implicit",
                              "point-in-polygon" */
  graze_scalar type;
  const char *description; /* one line: the formula and where it fails */
  unsigned flags;
  graze_function function; /* every family but mesh */
  graze_function prepare, intersect, release; /* mesh */
} graze_routine;

typedef struct graze_plugin {
  unsigned abi;            /* GRAZE_PLUGIN_ABI of the header the plugin was built with */
  const char *name;        /* [a-z0-9_-]+: the routines' prefix */
  const graze_routine *routines;
  int count;
} graze_plugin;

typedef int (*graze_plugin_entry_fn)(unsigned host_abi, graze_plugin *out);
#define GRAZE_PLUGIN_ENTRY "graze_plugin_entry"

#ifdef __cplusplus
}
#endif

#endif /* GRAZE_PLUGIN_H */
