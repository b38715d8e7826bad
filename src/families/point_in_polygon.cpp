// src/families/point_in_polygon.cpp — the point-in-polygon family, whole: a
// 2D point against an outer ring and its holes.
//
//   case      {"kind":"point-in-polygon","point":[x,y],"polygon":[[x,y],…],
//             "holes":[[[x,y],…],…],"rule":"even-odd"|"nonzero"} (rings
//             closed implicitly; holes and rule optional: without a rule the
//             rings must be simple and not meet, and even-odd holds)
//   oracle    exact::point_in_polygon (exact/point_in_polygon.cpp): the
//             crossing and winding numbers from exact orientation signs
//   routines  float/point_in_polygon.hpp (the polygon family's ring tests,
//             Hormann–Agathos, the angle sum)
//   judgement inside/outside against the exact location; a point on the
//             boundary is boundary for a two-valued test and judged for a
//             three-valued one (which must say boundary)
//   generators gen/generators_pip.cpp
#include "src/families/point_in_polygon.hpp"

#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "float/point_in_polygon.hpp"
#include "src/case_fields.hpp"
#include "src/families/adapters.hpp"
#include "src/families/plugin_calls.hpp"
#include "src/judgement.hpp"

namespace graze {

int point_in_polygon_param(unsigned f) {
  return (f & GRAZE_BOUNDARY_REPORTED ? kPipReported : 0) | (f & GRAZE_BOUNDARY_CLOSED ? kPipClosed : 0) |
         (f & GRAZE_BOUNDARY_OPEN ? kPipOpen : 0);
}

namespace {

// The Koch snowflake of level L, counter-clockwise: the triangle (0, 1),
// (−√3/2, −1/2), (√3/2, −1/2), each edge p → q replaced L times by p, its
// third, the peak outside its middle third, its two thirds. Correctly
// rounded operations only: the same doubles on every machine.
std::vector<std::array<double, 2>> koch(int level) {
  const double h = std::sqrt(3.0) / 2;
  std::vector<std::array<double, 2>> ring = {{0, 1}, {-h, -0.5}, {h, -0.5}};
  const double peak = std::sqrt(3.0) / 6;
  for (int l = 0; l < level; ++l) {
    std::vector<std::array<double, 2>> next;
    next.reserve(4 * ring.size());
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const auto p = ring[i], q = ring[(i + 1) % ring.size()];
      const double dx = q[0] - p[0], dy = q[1] - p[1];
      next.push_back(p);
      next.push_back({p[0] + dx / 3, p[1] + dy / 3});
      // Outside a counter-clockwise ring: the edge's right, (dy, −dx).
      next.push_back({(p[0] + q[0]) / 2 + peak * dy, (p[1] + q[1]) / 2 - peak * dx});
      next.push_back({p[0] + 2 * dx / 3, p[1] + 2 * dy / 3});
    }
    ring = std::move(next);
  }
  return ring;
}

std::unique_ptr<NamedRing> make_named(const std::string& name, std::vector<std::array<double, 2>> v) {
  auto n = std::make_unique<NamedRing>();
  n->name = name;
  std::vector<std::array<double, 2>> v32 = v;
  for (auto& p : v32)
    for (double& x : p) x = fields::rounded_to_f32(x);
  if (std::string e = exact::rings_error({v}, true); !e.empty())
    throw std::logic_error("the built-in ring " + name + " is not valid: " + e);
  n->error32 = exact::rings_error({v32}, true);
  n->convex = exact::ring_turns_one_way(v);
  n->convex32 = exact::ring_turns_one_way(v32);
  n->ring = std::move(v);
  n->ring32 = std::move(v32);
  return n;
}

}  // namespace

namespace {

// The named rings made so far (never removed: cases point into them).
struct NamedRings {
  std::mutex lock;
  std::map<std::string, std::unique_ptr<NamedRing>, std::less<>> made;
};
NamedRings& named_rings() {
  static NamedRings r;
  return r;
}

}  // namespace

const NamedRing* find_named_ring(std::string_view name) {
  if (name.substr(0, 5) != "koch:" || name.size() != 6 || name[5] < '1' || name[5] > '8') return nullptr;
  NamedRings& r = named_rings();
  std::lock_guard<std::mutex> l(r.lock);
  auto& slot = r.made[std::string(name)];
  if (!slot) slot = make_named(std::string(name), koch(name[5] - '0'));
  return slot.get();
}

const NamedRing* named_ring_of(const PointInPolygonCase& c, bool* f32) {
  NamedRings& r = named_rings();
  std::lock_guard<std::mutex> l(r.lock);
  for (const auto& [name, n] : r.made) {
    if (c.polygon.shares_with(n->ring)) {
      if (f32) *f32 = false;
      return n.get();
    }
    if (c.polygon.shares_with(n->ring32)) {
      if (f32) *f32 = true;
      return n.get();
    }
  }
  return nullptr;
}

std::vector<exact::PipRing> PointInPolygonCase::rings() const {
  std::vector<exact::PipRing> r;
  r.reserve(1 + holes.size());
  r.push_back(polygon);
  for (const auto& h : holes) r.push_back(h);
  return r;
}

namespace {

using nlohmann::json;

constexpr int kConvexOnly = kPipConvexOnly, kThreeValued = kPipReported;

// Outcome::figures bits, in the order of figures().
enum : std::size_t { kMissedBoundary, kFalseBoundary };

// What the oracle keeps beyond ExactAnswer's common terms.
struct PipDetail {
  exact::PointInPolygonResult r;
  bool convex = false;  // one simple ring, no holes, convex
};

struct PipFields {
  template <class V, class C> static void visit(V& v, C& c) {
    v.numbers("point", c.point);
    v.rows("polygon", c.polygon, fields::Search::fixed);
  }
};

const char* rule_name(exact::PipRule r) { return r == exact::PipRule::nonzero ? "nonzero" : "even-odd"; }

class PointInPolygonFamily final : public FieldFamily<PointInPolygonCase, PipFields, Family> {
  using Base = FieldFamily<PointInPolygonCase, PipFields, Family>;

 public:
  std::string_view name() const override { return "point-in-polygon"; }
  std::string grazing_axis() const override {
    return "|grazing|: the nearest edge's distance over the longest edge (negative inside)";
  }

  // The fields visit() cannot say: holes (rings of rows) and the rule.
  std::any read(const json& obj) const override {
    // "polygon": a built-in ring's name stands for its vertices.
    const NamedRing* named = nullptr;
    PointInPolygonCase c;
    if (obj.contains("polygon") && obj["polygon"].is_string()) {
      const std::string n = obj["polygon"].get<std::string>();
      named = find_named_ring(n);
      if (!named) throw FieldError("polygon", "a name must be a built-in ring's (koch:1 to koch:8)");
      json rest = obj;
      rest["polygon"] = json::array();
      c = std::any_cast<PointInPolygonCase>(Base::read(rest));
      c.polygon = named->ring;
    } else {
      c = std::any_cast<PointInPolygonCase>(Base::read(obj));
    }
    if (obj.contains("holes")) {
      const json& h = obj["holes"];
      if (!h.is_array()) throw FieldError("holes", "expected an array of rings [[[x,y],...],...]");
      for (std::size_t i = 0; i < h.size(); ++i) {
        const std::string k = "holes[" + std::to_string(i) + "]";
        c.holes.push_back(fields::number_rows<2>(h[i], k));
      }
    }
    if (obj.contains("rule")) {
      const json& r = obj["rule"];
      if (r == "even-odd") c.rule = exact::PipRule::even_odd;
      else if (r == "nonzero") c.rule = exact::PipRule::nonzero;
      else throw FieldError("rule", "expected \"even-odd\" or \"nonzero\"");
    }
    return c;
  }
  void write(const Case& c, json& j) const override {
    const auto& p = c.as<PointInPolygonCase>();
    bool f32 = false;
    if (const NamedRing* n = named_ring_of(p, &f32); n && !f32) {
      // Written by name: its vertices are not formatted (2·10^5 of them for koch:8).
      Case light = c;
      light.as<PointInPolygonCase>().polygon = std::vector<std::array<double, 2>>{};
      Base::write(light, j);
      j["polygon"] = n->name;
    } else {
      Base::write(c, j);
    }
    if (!p.holes.empty()) {
      json h = json::array();
      for (const auto& ring : p.holes) {
        json r = json::array();
        for (const auto& v : ring) r.push_back(fields::hex_array(v));
        h.push_back(std::move(r));
      }
      j["holes"] = std::move(h);
    }
    if (p.rule) j["rule"] = rule_name(*p.rule);
  }
  std::string validate(const Case& c) const override {
    if (std::string e = Base::validate(c); !e.empty()) return e;
    const auto& p = c.as<PointInPolygonCase>();
    for (std::size_t i = 0; i < p.holes.size(); ++i)
      for (std::size_t j = 0; j < p.holes[i].size(); ++j)
        for (double x : p.holes[i][j])
          if (!std::isfinite(x))
            return "field \"holes[" + std::to_string(i) + "][" + std::to_string(j) + "]\": not finite (NaN or infinity)";
    return rings_problem(p);
  }
  // What is wrong with the rings ("" when valid); a named ring's verdict (and
  // its float rounding's) was made once, with the ring.
  static std::string rings_problem(const PointInPolygonCase& p) {
    bool f32 = false;
    if (p.holes.empty())
      if (const NamedRing* n = named_ring_of(p, &f32)) return f32 ? n->error32 : std::string();
    return exact::rings_error(p.rings(), !p.rule);
  }
  Case rounded_to_float(const Case& c) const override {
    bool named32 = false;
    const NamedRing* n = named_ring_of(c.as<PointInPolygonCase>(), &named32);
    if (n && !named32) {  // the named ring's rounding, made once, in place of a copy rounded here
      Case light = c;
      light.as<PointInPolygonCase>().polygon = std::vector<std::array<double, 2>>{};
      Case r = rounded_to_float(light);
      r.as<PointInPolygonCase>().polygon = n->ring32;
      return r;
    }
    Case r = Base::rounded_to_float(c);
    for (auto& ring : r.as<PointInPolygonCase>().holes)
      for (auto& v : ring)
        for (double& x : v) x = fields::rounded_to_f32(x);
    return r;
  }
  std::vector<double*> geometry(Case& c) const override {
    auto v = Base::geometry(c);
    for (auto& ring : c.as<PointInPolygonCase>().holes)
      for (auto& p : ring)
        for (double& x : p) v.push_back(&x);
    return v;
  }

  ExactAnswer oracle(const Case& c, unsigned, exact::Method) const override {
    const auto& p = c.as<PointInPolygonCase>();
    ExactAnswer e;
    // The f32 roundings of a valid case may not be one (two vertices
    // rounded together, an edge moved across another).
    if (std::string why = rings_problem(p); !why.empty()) {
      e.valid = false;
      e.error = why;
      e.verdict = "invalid";
      return e;
    }
    PipDetail d;
    std::vector<const exact::PipRing*> rings = {&p.polygon.get()};
    for (const auto& h : p.holes) rings.push_back(&h);
    d.r = exact::point_in_polygon(p.point, rings, p.fill());
    bool f32 = false;
    const NamedRing* named = named_ring_of(p, &f32);
    d.convex = !p.rule && p.holes.empty() &&
               (named ? (f32 ? named->convex32 : named->convex) : exact::ring_turns_one_way(p.polygon));
    e.verdict = exact::to_string(d.r.location);
    e.boundary = d.r.location == exact::PipLocation::boundary;
    e.grazing = d.r.grazing;
    e.detail = d;
    return e;
  }
  void classify(const ExactAnswer& e, json& j) const override {
    if (!e.detail.has_value()) return;
    const auto& d = e.as<PipDetail>();
    if (d.r.location == exact::PipLocation::boundary) {
      j["on"] = exact::to_string(d.r.on);
      j["ring"] = d.r.ring == 0 ? json("polygon") : json("holes[" + std::to_string(d.r.ring - 1) + "]");
      j["index"] = d.r.index;
    } else {
      j["winding"] = d.r.winding;
      j["crossings"] = d.r.crossings;
    }
    j["convex"] = d.convex;
  }

  void add_routines(std::vector<Routine>& out) const override {
    // Each routine reads the rings through an accessor that rounds a
    // vertex to its type as it reads it.
    auto add = [&](const std::string& variant, const std::string& summary, int param, auto test) {
      each_type([&]<class T>() {
        out.push_back(make_routine<T>(
            *this, variant, Shape::region, summary,
            [test](const Case& c) {
              const auto& p = c.as<PointInPolygonCase>();
              const fp::P2<T> q{static_cast<T>(p.point[0]), static_cast<T>(p.point[1])};
              return test.template operator()<T>(q, p);
            },
            param));
      });
    };
    auto ring_at = []<class T>(const std::vector<std::array<double, 2>>& ring) {
      return [&ring](std::size_t i) { return fp::P2<T>{static_cast<T>(ring[i][0]), static_cast<T>(ring[i][1])}; };
    };
    auto each_ring = [](const PointInPolygonCase& p, auto f) {
      f(p.polygon);
      for (const auto& h : p.holes) f(h);
    };
    auto inside_by = [](const PointInPolygonCase& p, int winding) {
      return p.fill() == exact::PipRule::nonzero ? winding != 0 : (winding % 2) != 0;
    };
    add("crossing", "Franklin's pnpoly: the even-odd crossing number, half-open rule, one division an edge (even-odd only)",
        0, [=]<class T>(const fp::P2<T>& q, const PointInPolygonCase& p) {
          if (p.fill() != exact::PipRule::even_odd) return adapt::not_applicable();
          bool in = false;
          each_ring(p, [&](const auto& ring) { fp::crossing_flips<T>(q, ring.size(), ring_at.template operator()<T>(ring), in); });
          Answer a;
          a.hit = in;
          return a;
        });
    add("winding", "Sunday's winding number: isLeft cross products, no division (the rule from its parity or value)", 0,
        [=]<class T>(const fp::P2<T>& q, const PointInPolygonCase& p) {
          int wn = 0;
          each_ring(p, [&](const auto& ring) { fp::winding_add<T>(q, ring.size(), ring_at.template operator()<T>(ring), wn); });
          Answer a;
          a.hit = inside_by(p, wn);
          return a;
        });
    add("hormann-agathos", "Hormann-Agathos 2001, Algorithm 7: the winding number with the boundary detected (three-valued)",
        kThreeValued, [=]<class T>(const fp::P2<T>& q, const PointInPolygonCase& p) {
          int wn = 0;
          bool off = true;
          each_ring(p, [&](const auto& ring) {
            if (off) off = fp::hormann_agathos_add<T>(q, ring.size(), ring_at.template operator()<T>(ring), wn);
          });
          Answer a;
          a.on_boundary = !off;
          a.hit = off && inside_by(p, wn);
          return a;
        });
    add("angle-sum", "the angle sum: atan2 of each edge's angle at the point, the winding number its sum over 2 pi", 0,
        [=]<class T>(const fp::P2<T>& q, const PointInPolygonCase& p) {
          int wn = 0;
          each_ring(p, [&](const auto& ring) { wn += fp::angle_winding<T>(q, ring.size(), ring_at.template operator()<T>(ring)); });
          Answer a;
          a.hit = inside_by(p, wn);
          return a;
        });
    add("edge-function", "the edge functions, all >= 0 or all <= 0 (closed half planes: convex rings only, judged there)",
        kConvexOnly, [=]<class T>(const fp::P2<T>& q, const PointInPolygonCase& p) {
          if (!p.holes.empty()) return adapt::not_applicable();
          Answer a;
          a.hit = fp::edge_function_inside<T>(q, p.polygon.size(), ring_at.template operator()<T>(p.polygon));
          return a;
        });
  }

  Outcome judge(const Routine& r, const Case&, const Answer& a, const ExactAnswer& ex, exact::Method) const override {
    if (!a.applicable || !ex.valid || !ex.detail.has_value()) return Outcome{};  // invalid
    const auto& d = ex.as<PipDetail>();
    if ((r.param & kConvexOnly) && !d.convex) return Outcome{};  // outside what it is correct for: not judged
    const bool three = r.param & kThreeValued;
    Outcome o;
    if (d.r.location == exact::PipLocation::boundary) {
      if (!(r.param & (kThreeValued | kPipClosed | kPipOpen))) {
        o.cls = Outcome::boundary;  // no promise there: either answer is right
        o.boundary_hit = a.hit;
        return o;
      }
      // Judged by its contract: boundary said, or inside (closed), or outside (open).
      o.cls = Outcome::strict;
      const bool kept = three ? a.on_boundary : (r.param & kPipClosed) ? a.hit && !a.on_boundary : !a.hit && !a.on_boundary;
      if (!kept) o.wrong_other = true, o.figures |= 1u << kMissedBoundary;
      return o;
    }
    o.cls = Outcome::strict;
    if (a.on_boundary) {
      o.wrong_other = true;
      o.figures |= 1u << kFalseBoundary;
      return o;
    }
    const bool in = d.r.location == exact::PipLocation::inside;
    o.false_hit = a.hit && !in;
    o.false_miss = !a.hit && in;
    return o;
  }
  const std::vector<Figure>& figures() const override {
    // A three-valued routine's wrong boundary answers: misclassifications,
    // reported after false "inside" and "outside" answers.
    static const std::vector<Figure> f = {
        {"missed_boundary", "missed_boundaries",
         "boundary points answered against the routine's contract (three-valued: boundary; closed: inside; open: outside)",
         32, true, "", ""},
        {"false_boundary", "false_boundaries", "points off the boundary answered boundary (three-valued routines)", 33,
         true, "", ""},
    };
    return f;
  }
  bool counts(const Routine& r, const Figure& f) const override {
    // missed_boundary for any boundary contract; false_boundary for a routine that says boundary
    return f.name == "false_boundary" ? (r.param & kThreeValued) != 0 : (r.param & (kThreeValued | kPipClosed | kPipOpen)) != 0;
  }

  // int f(const T point[2], const T* xy, const int* ring_sizes, int ring_count, int rule):
  // reals the point then every ring's vertices; integers the rule, then
  // each ring's size.
  bool plugin_encode(const Case& c, PluginCase& p) const override {
    const auto& q = c.as<PointInPolygonCase>();
    p.reals = {q.point[0], q.point[1]};
    p.ints = {q.fill() == exact::PipRule::nonzero ? GRAZE_NONZERO : GRAZE_EVEN_ODD};
    auto add = [&](const std::vector<std::array<double, 2>>& ring) {
      for (const auto& v : ring) p.reals.insert(p.reals.end(), v.begin(), v.end());
      p.ints.push_back(static_cast<long long>(ring.size()));
    };
    add(q.polygon);
    for (const auto& h : q.holes) add(h);
    return true;
  }
  Answer plugin_call(const graze_routine& r, const PluginCase& in, PluginScratch&) const override {
    return plugin_abi::with_type(r.type, [&]<class T>() {
      const auto v = plugin_abi::as<T>(in.reals);
      if (v.size() < 2 || in.ints.empty()) return adapt::not_applicable();
      std::vector<int> sizes;
      std::size_t total = 0;
      for (std::size_t i = 1; i < in.ints.size(); ++i) {
        sizes.push_back(static_cast<int>(in.ints[i]));
        total += static_cast<std::size_t>(in.ints[i]);
      }
      if (2 + 2 * total != v.size()) return adapt::not_applicable();
      const auto f = plugin_abi::function_of<int (*)(const T*, const T*, const int*, int, int)>(r);
      const int k = f(v.data(), v.data() + 2, sizes.data(), static_cast<int>(sizes.size()), static_cast<int>(in.ints[0]));
      if (k == GRAZE_NOT_APPLICABLE) return adapt::not_applicable();
      if (k == GRAZE_OUTSIDE_RANGE) return plugin_abi::outside_range();
      if (k != GRAZE_MISS && k != GRAZE_HIT && !(k == GRAZE_BOUNDARY && (r.flags & GRAZE_BOUNDARY_REPORTED)))
        return plugin_abi::bad_return(k);
      Answer a;
      a.hit = k == GRAZE_HIT;
      a.on_boundary = k == GRAZE_BOUNDARY;
      return a;
    });
  }
  int plugin_shape() const override { return static_cast<int>(Shape::region); }
};

}  // namespace

const Family& PointInPolygonCase::family() {
  static const PointInPolygonFamily f;
  return f;
}

}  // namespace graze
