// gen/transforms.cpp — modelling transforms and the "base@kind" wrapper
// (gen/transforms.hpp). Only + − × ÷ √ and integer operations, so every
// machine makes the same bits.
#include "gen/transforms.hpp"

#include <cmath>
#include <stdexcept>

#include "src/case.hpp"

namespace graze::gen {

namespace {

constexpr TransformKind kKinds[] = {TransformKind::identity, TransformKind::rotation, TransformKind::permutation,
                                    TransformKind::scale,    TransformKind::shear,    TransformKind::translate,
                                    TransformKind::condition, TransformKind::chain};

exact::Affine identity() {
  exact::Affine m{};
  m.m[0] = m.m[5] = m.m[10] = 1;
  return m;
}

// A uniformly random rotation from a unit quaternion, rounded.
exact::Affine rotation(Rng& r) {
  double q[4], n2;
  do {
    n2 = 0;
    for (double& x : q) x = r.uniform(-1, 1), n2 += x * x;
  } while (n2 > 1 || n2 < 1e-6);
  const double n = std::sqrt(n2);
  for (double& x : q) x /= n;
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  exact::Affine m{};
  const double R[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
                       2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                       2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m.m[4 * i + j] = R[3 * i + j];
  return m;
}

// A random permutation of the axes, as indices.
void permutation_of(Rng& r, int p[3]) {
  p[0] = 0, p[1] = 1, p[2] = 2;
  for (int i = 2; i > 0; --i) std::swap(p[i], p[r.below(static_cast<std::uint64_t>(i + 1))]);
}

exact::Affine diagonal(const double s[3], const int p[3]) {
  exact::Affine m{};
  for (int i = 0; i < 3; ++i) m.m[4 * i + p[i]] = s[i];
  return m;
}

}  // namespace

std::optional<TransformKind> transform_kind(std::string_view name) {
  for (TransformKind k : kKinds)
    if (to_string(k) == name) return k;
  return std::nullopt;
}

std::string_view to_string(TransformKind k) {
  switch (k) {
    case TransformKind::identity: return "identity";
    case TransformKind::rotation: return "rotation";
    case TransformKind::permutation: return "permutation";
    case TransformKind::scale: return "scale";
    case TransformKind::shear: return "shear";
    case TransformKind::translate: return "translate";
    case TransformKind::condition: return "condition";
    case TransformKind::chain: return "chain";
  }
  return "?";
}

std::string transform_kind_names() {
  std::string s;
  const int n = static_cast<int>(std::size(kKinds));
  for (int i = 0; i < n; ++i) s.append(i == 0 ? "" : i + 1 == n ? " or " : ", ").append(to_string(kKinds[i]));
  return s;
}

exact::Affine compose(const exact::Affine& a, const exact::Affine& b) {
  exact::Affine c{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j)
      c.m[4 * i + j] = a.m[4 * i] * b.m[j] + a.m[4 * i + 1] * b.m[4 + j] + a.m[4 * i + 2] * b.m[8 + j];
    c.m[4 * i + 3] = a.m[4 * i] * b.m[3] + a.m[4 * i + 1] * b.m[7] + a.m[4 * i + 2] * b.m[11] + a.m[4 * i + 3];
  }
  return c;
}

Vec3d apply_rounded(const exact::Affine& m, const Vec3d& v, bool translate) {
  Vec3d r;
  for (int i = 0; i < 3; ++i)
    r[i] = m.m[4 * i] * v[0] + m.m[4 * i + 1] * v[1] + m.m[4 * i + 2] * v[2] + (translate ? m.m[4 * i + 3] : 0.0);
  return r;
}

MadeTransform make_transform(TransformKind k, Rng& r) {
  MadeTransform t;
  t.m = identity();
  int p[3];
  switch (k) {
    case TransformKind::identity: break;
    case TransformKind::rotation: t.m = rotation(r); break;
    case TransformKind::permutation: {
      permutation_of(r, p);
      const double s[3] = {r.sign(), r.sign(), r.sign()};
      t.m = diagonal(s, p);
      break;
    }
    case TransformKind::scale: {
      const long e = r.range(0, 60);
      permutation_of(r, p);
      const double s[3] = {std::ldexp(1.0, static_cast<int>(e)), 1.0, std::ldexp(1.0, -static_cast<int>(e))};
      t.m = diagonal(s, p);
      t.sweep_name = "log2_scale";
      t.sweep = static_cast<double>(e);
      break;
    }
    case TransformKind::shear: {
      const long e = r.range(-10, 30);
      const long i = r.range(0, 2), j = (i + r.range(1, 2)) % 3;
      t.m.m[4 * i + j] = r.sign() * std::ldexp(1.0, static_cast<int>(e));
      t.sweep_name = "log2_shear";
      t.sweep = static_cast<double>(e);
      break;
    }
    case TransformKind::translate: {
      const long e = r.range(0, 60);
      t.m = rotation(r);
      const auto u = r.unit3();
      for (int i = 0; i < 3; ++i) t.m.m[4 * i + 3] = std::ldexp(u[i], static_cast<int>(e));
      t.sweep_name = "log2_translation";
      t.sweep = static_cast<double>(e);
      break;
    }
    case TransformKind::condition: {
      const long e = r.range(0, 50);
      permutation_of(r, p);
      const double s[3] = {1.0, 1.0, std::ldexp(1.0, -static_cast<int>(e))};
      const int id[3] = {0, 1, 2};
      t.m = compose(rotation(r), compose(diagonal(s, id), rotation(r)));
      t.sweep_name = "log2_condition";
      t.sweep = static_cast<double>(e);
      break;
    }
    case TransformKind::chain: {
      const long n = r.range(2, 3);
      for (long i = 0; i < n; ++i) {
        MadeTransform part;
        switch (r.range(0, 3)) {
          case 0: part = make_transform(TransformKind::rotation, r); break;
          case 1: {
            const long e = r.range(0, 20);
            permutation_of(r, p);
            const double s[3] = {std::ldexp(1.0, static_cast<int>(e)), 1.0 + r.uniform01(), std::ldexp(1.0, -static_cast<int>(e))};
            part.m = diagonal(s, p);
            break;
          }
          case 2: part = make_transform(TransformKind::shear, r); break;
          default: {
            part.m = rotation(r);
            const auto u = r.unit3();
            const int e = static_cast<int>(r.range(0, 20));
            for (int k2 = 0; k2 < 3; ++k2) part.m.m[4 * k2 + 3] = std::ldexp(u[k2], e);
          }
        }
        t.m = compose(part.m, t.m);
      }
      t.sweep_name = "chain_length";
      t.sweep = static_cast<double>(n);
      break;
    }
  }
  return t;
}

Case transformed(const Case& base, const exact::Affine& M) {
  Case c = base;
  Ray* ray = c.family->ray(c);
  if (!ray || !c.family->transformable()) throw std::logic_error("a transform on a case without a ray");
  const Vec3d o = apply_rounded(M, ray->o, true), d = apply_rounded(M, ray->d, false);
  ray->o = o;
  ray->d = d;
  c.transform = M;
  return c;
}

const std::vector<std::string>& audited_transforms() {
  static const std::vector<std::string> v = {"sphere/far@translate",  "quadric/uniform@condition",
                                             "plane/near-parallel@scale", "polygon/edges@rotation",
                                             "mesh/seams@chain",      "polyhedron/uniform@shear",
                                             "implicit/torus-uniform@scale"};
  return v;
}

std::optional<Generator> transformed_generator(const std::string& name, std::string& error) {
  const auto at = name.rfind('@');
  if (at == std::string::npos) return std::nullopt;
  const std::string base_name = name.substr(0, at), kind_name = name.substr(at + 1);
  const auto kind = transform_kind(kind_name);
  if (!kind) {
    error = "generator '" + name + "': unknown transform '" + kind_name + "' (expected " + transform_kind_names() + ")";
    return std::nullopt;
  }
  const Generator* base = find_generator(base_name);
  if (!base) {
    error = "generator '" + name + "': " + generator_error();
    return std::nullopt;
  }
  if (!base->family->transformable()) {
    error = "generator '" + name + "': a " + std::string(base->family->name()) + " case takes no transform (only the ray families do)";
    return std::nullopt;
  }
  Generator g;
  g.name = name;
  g.family = base->family;
  g.summary = base->summary + ", under a " + std::string(to_string(*kind)) + " transform";
  const auto make = base->make;
  const TransformKind k = *kind;
  g.make = [make, k](Rng& r) {
    Case c = make(r);
    // The base case's ray may be zero after mapping only if d underflows:
    // then the base ray is kept and M is the identity.
    const MadeTransform t = make_transform(k, r);
    Case out = transformed(c, t.m);
    if (!validate(out).empty()) out = transformed(c, make_transform(TransformKind::identity, r).m);
    if (!t.sweep_name.empty()) out.sweep_name = t.sweep_name, out.sweep = t.sweep;
    return out;
  };
  return g;
}

}  // namespace graze::gen
