// plugins/osg/osg.cpp — OpenSceneGraph 3.6 (Debian's libopenscenegraph-dev)
// as graze routines: the picking ray of a scene graph.
//
// Calls: per mesh (prepare) an osg::Geometry with an osg::Vec3Array of the
// vertices (float, as OSG's geometry holds them) and one
// osg::DrawElementsUInt(GL_TRIANGLES), in an osg::Geode; for the -kdtree
// routine an osg::KdTreeBuilder run over the Geode (the KdTree OSG's
// readers build when asked). Per ray an osgUtil::LineSegmentIntersector
// (start, end) in an osgUtil::IntersectionVisitor with
// setUseKdTreeWhenAvailable, and geode->accept(visitor); the first
// intersection (the multiset's smallest ratio) is the answer, its
// primitiveIndex the triangle, and every intersection's primitiveIndex the
// triangles hit. The -float routine sets the intersector's precision hint to
// USE_FLOAT_CALCULATIONS (OSG's default is USE_DOUBLE_CALCULATIONS).
//
// Mapping: OSG intersects segments: start = o, end = o + L d (in double)
// with L twice the farthest vertex's distance (in units of |d|) plus one,
// so every hit t >= 0 is inside; graze's t = ratio · L, rounded to float
// (the routine's type: the vertices are float). Which seams crack depends
// on L (the segment's end point is rounded, and OSG intersects in ratios of
// the segment), the crack rate does not: docs/measure/osg-segment-length.sh
// scales L by GRAZE_OSG_SEGMENT_SCALE (a measurement knob, 1 when unset;
// the descriptions name a scale that is not 1) and docs/libraries.md shows
// the rate from L/2 to 64 L. Left out: osg::Vec3dArray
// geometry (the KdTree builder takes float vertices only), transforms
// (MatrixTransform nodes: graze has no instances yet).
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/KdTree>
#include <osgUtil/IntersectionVisitor>
#include <osgUtil/LineSegmentIntersector>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include <graze/plugin.hpp>

namespace {

// GRAZE_OSG_SEGMENT_SCALE: L's factor, for the segment-length measurement.
double segment_scale() {
  static const double s = [] {
    const char* e = std::getenv("GRAZE_OSG_SEGMENT_SCALE");
    if (!e || !*e) return 1.0;
    char* end = nullptr;
    const double v = std::strtod(e, &end);
    return (*end == 0 && v >= 0x1p-4 && v <= 0x1p10) ? v : 1.0;
  }();
  return s;
}

struct Mesh {
  osg::ref_ptr<osg::Geode> geode;
  double far_sq = 0;  // the farthest vertex from the origin, squared
};

void* prepare(const float* v, int nv, const long long* tri, int nt, bool kdtree) {
  auto* m = new Mesh;
  osg::ref_ptr<osg::Vec3Array> vertices = new osg::Vec3Array;
  vertices->reserve(static_cast<std::size_t>(nv));
  for (int i = 0; i < nv; ++i) {
    vertices->push_back(osg::Vec3(v[3 * i], v[3 * i + 1], v[3 * i + 2]));
    m->far_sq = std::max(m->far_sq, double(v[3 * i]) * v[3 * i] + double(v[3 * i + 1]) * v[3 * i + 1] +
                                        double(v[3 * i + 2]) * v[3 * i + 2]);
  }
  osg::ref_ptr<osg::DrawElementsUInt> triangles = new osg::DrawElementsUInt(GL_TRIANGLES);
  triangles->reserve(3 * static_cast<std::size_t>(nt));
  for (int i = 0; i < 3 * nt; ++i) triangles->push_back(static_cast<unsigned>(tri[i]));
  osg::ref_ptr<osg::Geometry> geometry = new osg::Geometry;
  geometry->setVertexArray(vertices.get());
  geometry->addPrimitiveSet(triangles.get());
  m->geode = new osg::Geode;
  m->geode->addDrawable(geometry.get());
  if (kdtree) {
    osg::ref_ptr<osg::KdTreeBuilder> builder = new osg::KdTreeBuilder;
    m->geode->accept(*builder);
  }
  return m;
}

int intersect(void* h, const float* o, const float* d, float* t, int* first, int* hits, int max_hits, int* count,
              bool kdtree, bool float_calculations) {
  auto* m = static_cast<Mesh*>(h);
  const osg::Vec3d start(o[0], o[1], o[2]), dir(d[0], d[1], d[2]);
  const double L = segment_scale() * (2 * (start.length() + std::sqrt(m->far_sq)) / dir.length() + 1);
  osg::ref_ptr<osgUtil::LineSegmentIntersector> picker = new osgUtil::LineSegmentIntersector(start, start + dir * L);
  if (float_calculations) picker->setPrecisionHint(osgUtil::Intersector::USE_FLOAT_CALCULATIONS);
  osgUtil::IntersectionVisitor visitor(picker.get());
  visitor.setUseKdTreeWhenAvailable(kdtree);
  m->geode->accept(visitor);
  *count = 0;
  for (const auto& i : picker->getIntersections()) {
    const int tri = static_cast<int>(i.primitiveIndex);
    bool seen = false;
    for (int k = 0; k < *count; ++k) seen = seen || hits[k] == tri;
    if (!seen && *count < max_hits) hits[(*count)++] = tri;
  }
  if (!picker->containsIntersections()) return GRAZE_MISS;
  const auto hit = picker->getFirstIntersection();
  *t = static_cast<float>(hit.ratio * L);
  *first = static_cast<int>(hit.primitiveIndex);
  return GRAZE_HIT;
}

void release(void* h) { delete static_cast<Mesh*>(h); }

// A description, with the segment scale when it is not 1 (the measurement's runs).
const char* described(std::string* keep, const char* text) {
  *keep = text;
  if (segment_scale() != 1) keep->append("; segment scaled by ").append(std::to_string(segment_scale()));
  return keep->c_str();
}

}  // namespace

GRAZE_PLUGIN("osg") {
  static std::string text[3];
  table.mesh("linesegment", described(&text[0], "OpenSceneGraph 3.6 osgUtil::LineSegmentIntersector on an osg::Geometry (float vertices; t = ratio * L)"),
             [](const float* v, int nv, const long long* tri, int nt) { return prepare(v, nv, tri, nt, false); },
             [](void* h, const float* o, const float* d, float* t, int* f, int* hs, int m, int* c) {
               return intersect(h, o, d, t, f, hs, m, c, false, false);
             },
             [](void* h) { release(h); }, GRAZE_REPORTS_HITS);
  table.mesh("linesegment-kdtree", described(&text[1], "OpenSceneGraph 3.6 LineSegmentIntersector through an osg::KdTree (KdTreeBuilder)"),
             [](const float* v, int nv, const long long* tri, int nt) { return prepare(v, nv, tri, nt, true); },
             [](void* h, const float* o, const float* d, float* t, int* f, int* hs, int m, int* c) {
               return intersect(h, o, d, t, f, hs, m, c, true, false);
             },
             [](void* h) { release(h); }, GRAZE_REPORTS_HITS);
  table.mesh("linesegment-float", described(&text[2], "OpenSceneGraph 3.6 LineSegmentIntersector, precision hint USE_FLOAT_CALCULATIONS"),
             [](const float* v, int nv, const long long* tri, int nt) { return prepare(v, nv, tri, nt, false); },
             [](void* h, const float* o, const float* d, float* t, int* f, int* hs, int m, int* c) {
               return intersect(h, o, d, t, f, hs, m, c, false, true);
             },
             [](void* h) { release(h); }, GRAZE_REPORTS_HITS);
}
