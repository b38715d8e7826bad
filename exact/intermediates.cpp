// exact/intermediates.cpp — the exact values of the quantities where
// floating-point routines lose their bits, for `graze replay`.
//
// Each quantity is a sum of exact terms; its cancellation is
// log2(max |term| / |sum|) over the terms of its last subtraction (b² and
// 4ac for the discriminant), as in the metrics.
#include <array>
#include <cmath>

#include "exact/integers.hpp"
#include "exact/oracle.hpp"

namespace graze::exact {

namespace {

using detail::Q;

Quantity quantity(std::string name, const Q& value, double cancellation = 0) {
  Quantity q;
  q.name = std::move(name);
  q.sign = sgn(value);
  q.value = detail::to_double_rn(value);
  q.cancellation_bits = cancellation;
  return q;
}

// log2(max |term| / |sum|) of exact rational terms (0 when they add).
double cancellation_of(std::initializer_list<Q> terms) {
  Q sum = 0, big = 0;
  for (const auto& t : terms) {
    sum += t;
    if (abs(t) > big) big = abs(t);
  }
  if (sgn(big) == 0) return 0.0;
  if (sgn(sum) == 0) return std::numeric_limits<double>::infinity();
  return detail::cancellation_bits(big, Q(big - abs(sum)));  // big / (big − (big − |sum|)) = big / |sum|
}

std::vector<Quantity> from_abc(const Q& a, const Q& b, const Q& c, std::initializer_list<Q> c_terms) {
  const Q b2 = b * b, ac4 = 4 * a * c;
  return {quantity("a", a), quantity("b", b), quantity("c", c, cancellation_of(c_terms)),
          quantity("b^2", b2), quantity("4ac", ac4),
          quantity("discriminant", Q(b2 - ac4), detail::cancellation_bits(b2, ac4))};
}

}  // namespace

std::vector<Quantity> sphere_intermediates(const SphereInput& in) {
  Q f[3], d[3];
  for (int k = 0; k < 3; ++k) {
    f[k] = Q(in.o[k]) - Q(in.center[k]);
    d[k] = in.d[k];
  }
  const Q a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  const Q b = 2 * (d[0] * f[0] + d[1] * f[1] + d[2] * f[2]);
  const Q ff = f[0] * f[0] + f[1] * f[1] + f[2] * f[2], rr = Q(in.radius) * Q(in.radius);
  return from_abc(a, b, Q(ff - rr), {ff, Q(-rr)});
}

std::vector<Quantity> quadric_intermediates(const QuadricInput& in) {
  Q K[10], o[3], d[3];
  for (int i = 0; i < 10; ++i) K[i] = in.coef[i];
  for (int k = 0; k < 3; ++k) o[k] = in.o[k], d[k] = in.d[k];
  const auto& [A, B, C, D, E, F, G, H, J, KK] = K;
  const Q a = A * d[0] * d[0] + B * d[0] * d[1] + C * d[0] * d[2] + D * d[1] * d[1] + E * d[1] * d[2] + F * d[2] * d[2];
  const Q b = 2 * (A * o[0] * d[0] + D * o[1] * d[1] + F * o[2] * d[2]) + B * (o[0] * d[1] + o[1] * d[0]) +
              C * (o[0] * d[2] + o[2] * d[0]) + E * (o[1] * d[2] + o[2] * d[1]) + G * d[0] + H * d[1] + J * d[2];
  const Q quad = A * o[0] * o[0] + B * o[0] * o[1] + C * o[0] * o[2] + D * o[1] * o[1] + E * o[1] * o[2] + F * o[2] * o[2];
  const Q lin = G * o[0] + H * o[1] + J * o[2];
  return from_abc(a, b, Q(quad + lin + KK), {quad, lin, KK});
}

std::vector<Quantity> quadratic_intermediates(double a, double b, double c) {
  return from_abc(Q(a), Q(b), Q(c), {Q(c)});
}

std::vector<Quantity> polygon_intermediates(const PolygonInput& in) {
  // Newell's normal n, the numerator n·(v0 − o) and the denominator n·u.
  Q n[3] = {0, 0, 0};
  for (int i = 0; i < in.count; ++i) {
    const auto& p = in.vertices[i];
    const auto& q = in.vertices[(i + 1) % in.count];
    n[0] += (Q(p[1]) - Q(q[1])) * (Q(p[2]) + Q(q[2]));
    n[1] += (Q(p[2]) - Q(q[2])) * (Q(p[0]) + Q(q[0]));
    n[2] += (Q(p[0]) - Q(q[0])) * (Q(p[1]) + Q(q[1]));
  }
  Q w[3], u[3];
  for (int k = 0; k < 3; ++k) {
    w[k] = Q(in.vertices[0][k]) - Q(in.o[k]);
    u[k] = in.d[k];
  }
  const Q t0 = n[0] * w[0], t1 = n[1] * w[1], t2 = n[2] * w[2];
  const Q s0 = n[0] * u[0], s1 = n[1] * u[1], s2 = n[2] * u[2];
  std::vector<Quantity> out = {quantity("n.x", n[0]), quantity("n.y", n[1]), quantity("n.z", n[2]),
                               quantity("numerator n.(v0-o)", Q(t0 + t1 + t2), cancellation_of({t0, t1, t2})),
                               quantity("denominator n.u", Q(s0 + s1 + s2), cancellation_of({s0, s1, s2}))};
  if (sgn(Q(s0 + s1 + s2)) != 0) out.push_back(quantity("t", Q(Q(t0 + t1 + t2) / Q(s0 + s1 + s2))));
  return out;
}

std::vector<Quantity> mesh_intermediates(const MeshInput& in, const std::vector<int>& triangles) {
  using V = std::array<Q, 3>;
  auto sub = [](const V& a, const V& b) { return V{a[0] - b[0], a[1] - b[1], a[2] - b[2]}; };
  auto cross = [](const V& a, const V& b) {
    return V{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  };
  auto point = [&](long long i) { return V{Q(in.vertices[i][0]), Q(in.vertices[i][1]), Q(in.vertices[i][2])}; };
  const V o{Q(in.o[0]), Q(in.o[1]), Q(in.o[2])}, d{Q(in.d[0]), Q(in.d[1]), Q(in.d[2])};
  const V m = cross(o, d);
  std::vector<Quantity> out;
  for (int t : triangles) {
    if (t < 0 || t >= in.triangle_count) continue;
    const auto& tri = in.triangles[t];
    const V v[3] = {point(tri[0]), point(tri[1]), point(tri[2])};
    const std::string k = "tri[" + std::to_string(t) + "] ";
    const V e1 = sub(v[1], v[0]), e2 = sub(v[2], v[0]), p = cross(d, e2), w = sub(o, v[0]), q = cross(w, e1);
    const Q det_terms[3] = {e1[0] * p[0], e1[1] * p[1], e1[2] * p[2]};
    const Q det = det_terms[0] + det_terms[1] + det_terms[2];
    out.push_back(quantity(k + "det e1.(d x e2)", det, cancellation_of({det_terms[0], det_terms[1], det_terms[2]})));
    if (sgn(det) != 0) {
      out.push_back(quantity(k + "u", Q((w[0] * p[0] + w[1] * p[1] + w[2] * p[2]) / det)));
      out.push_back(quantity(k + "v", Q((d[0] * q[0] + d[1] * q[1] + d[2] * q[2]) / det)));
    }
    for (int e = 0; e < 3; ++e) {
      const V& a = v[e];
      const V& b = v[(e + 1) % 3];
      const V ab = cross(a, b), ba = sub(b, a);
      const Q t1 = d[0] * ab[0] + d[1] * ab[1] + d[2] * ab[2], t2 = m[0] * ba[0] + m[1] * ba[1] + m[2] * ba[2];
      out.push_back(quantity(k + "side " + std::to_string(tri[e]) + "-" + std::to_string(tri[(e + 1) % 3]), Q(t1 + t2),
                             cancellation_of({t1, t2})));
    }
  }
  return out;
}

std::vector<Quantity> polyhedron_intermediates(const PolyhedronInput& in) {
  std::vector<Quantity> out;
  for (int i = 0; i < in.count; ++i) {
    const auto& h = in.halfspaces[i];
    Q nt[3], dt[3];
    for (int k = 0; k < 3; ++k) {
      nt[k] = Q(h[k]) * Q(in.o[k]);
      dt[k] = Q(h[k]) * Q(in.d[k]);
    }
    const Q N = nt[0] + nt[1] + nt[2] + Q(h[3]), D = dt[0] + dt[1] + dt[2];
    std::string k = "[";
    k.append(std::to_string(i)).append("]");
    out.push_back(quantity("N" + k + " = H.o", N, cancellation_of({nt[0], nt[1], nt[2], Q(h[3])})));
    out.push_back(quantity("D" + k + " = H.u", D, cancellation_of({dt[0], dt[1], dt[2]})));
    if (sgn(D) != 0) out.push_back(quantity("t*" + k, Q(-N / D)));
  }
  return out;
}

}  // namespace graze::exact
