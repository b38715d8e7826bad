// exact/polyhedron.cpp — the exact oracle for convex polyhedra: the ray
// clipped halfspace by halfspace in exact integers.
//
// Coefficients are scaled to integers over one power of two 2^Ek, the ray's
// coordinates over 2^Ex (Ex ≤ 0), so that for every halfspace
//   N = n·o + d = (A X + B Y + C Z + D' 2^-Ex) 2^(Ek+Ex),
//   D = n·u     = (A UX + B UY + C UZ) 2^(Ek+Ex)
// share one power of two and t* = −N/D is a ratio of integers. Bounds are
// compared by cross-multiplication, never divided.
#include <stdexcept>
#include <vector>

#include "exact/real.hpp"
#include "exact/affine.hpp"
#include "exact/integers.hpp"
#include "exact/normals.hpp"
#include "exact/oracle.hpp"
#include "exact/filter.hpp"
#include "exact/preconditions.hpp"
#include "exact/rounding.hpp"

namespace graze::exact {

// The filters' decisions made here, counted by name (exact/filter/decisions.hpp).
namespace decision {
const filter::Decision polyhedron_signs{"polyhedron.signs"};  // the signs of each halfspace's N and D
const filter::Decision polyhedron_order{"polyhedron.order"};  // which halfspaces bound t0 and t1, and t0, t1 against 0
const filter::Decision polyhedron_round{"polyhedron.round"};  // t0, t1 rounded, the cancellation and the grazing
}  // namespace decision

std::string_view to_string(PolyVerdict v) {
  switch (v) {
    case PolyVerdict::miss: return "miss";
    case PolyVerdict::hit: return "hit";
    case PolyVerdict::touch: return "touch";
    case PolyVerdict::inside: return "inside";
    case PolyVerdict::inside_unbounded: return "inside-unbounded";
  }
  return "?";
}

std::string_view to_string(Contact c) {
  switch (c) {
    case Contact::none: return "none";
    case Contact::face: return "face";
    case Contact::edge: return "edge";
    case Contact::vertex: return "vertex";
  }
  return "?";
}

namespace {

using detail::Mpfr;

// A ray parameter p / q with q > 0.
struct Frac {
  mpz_class p, q;
};
int compare(const Frac& a, const Frac& b) { return sgn(mpz_class(a.p * b.q - b.p * a.q)); }

struct Plane {
  mpz_class a, b, c;  // the normal, scaled
  mpz_class N, D;     // N + t D ≤ 0 along the ray, scaled
  // N's four terms (n·o's three, d) and D's three (n·u's), for the
  // cancellation, which is formed only for the deciding halfspaces (each is
  // an MPFR quotient: formed for every halfspace, they were a fifth of a
  // polyhedron/edges campaign).
  mpz_class terms[7];
};
double cancellation_of(const Plane& p) {
  return std::max(detail::sum_cancellation(p.terms, 4), detail::sum_cancellation(p.terms + 4, 3));
}

// The rank of the normals of a set of planes: 1, 2 or 3.
int normal_rank(const std::vector<Plane>& pl, const std::vector<int>& idx) {
  int rank = idx.empty() ? 0 : 1;
  for (std::size_t i = 0; i < idx.size(); ++i)
    for (std::size_t j = i + 1; j < idx.size(); ++j) {
      const Plane &p = pl[idx[i]], &q = pl[idx[j]];
      const mpz_class cx = p.b * q.c - p.c * q.b, cy = p.c * q.a - p.a * q.c, cz = p.a * q.b - p.b * q.a;
      if (sgn(cx) == 0 && sgn(cy) == 0 && sgn(cz) == 0) continue;
      rank = std::max(rank, 2);
      for (std::size_t k = j + 1; k < idx.size(); ++k) {
        const Plane& r = pl[idx[k]];
        if (sgn(mpz_class(cx * r.a + cy * r.b + cz * r.c)) != 0) return 3;
      }
    }
  return rank;
}

Contact contact_of(int rank) {
  return rank >= 3 ? Contact::vertex : rank == 2 ? Contact::edge : rank == 1 ? Contact::face : Contact::none;
}

Rounded infinite(unsigned formats) {
  Rounded r;
  if (formats & kF32) r.f32 = std::numeric_limits<float>::infinity();
  if (formats & kF64) r.f64 = std::numeric_limits<double>::infinity();
  if (formats & kF80) r.f80 = std::numeric_limits<long double>::infinity();
  return r;
}

}  // namespace

// ================================================================ filtered
//
// The filtered stage (exact/filter.hpp), which answers a case whole or not
// at all: each halfspace's N = n·o + d and D = n·u as bounded double-word
// values (each product exact, the sums bounded), D's sign (and N's where
// D = 0) decided, t* = −N/D bounded; T0 and T1 the maximum and minimum by
// disjoint enclosures, and where they overlap by the exact comparison
// (expansions), so that the halfspaces tied at T0 or T1 (an edge or
// vertex), a touch (T0 = T1) and a t equal to 0 are decided too; then the
// verdict as the exact stage reaches it, the contact from the rank of the
// tied normals, t0 and t1 rounded, the deciding halfspaces' cancellation
// and the gap (T0 − T1) / max(|T0|, |T1|) rounded as the exact stage rounds
// them. The exact t and the normal are left to the exact stage.
namespace {

using filter::BV;

struct FPlane {
  BV N, D, t, terms[7];  // terms: n·o's three, d, n·u's three
  int sd = 0, sn = 0;
  filter::QuickQuotient quick;  // t* in plain double, for the order (filter::quick_div)
  bool has_t = false;   // t computed (only for the halfspaces compared closely, and T0, T1)
};

// The rank of a set of halfspaces' normals (1, 2 or 3), as normal_rank
// takes it from the integers, from exact signs of the doubles' cross and
// triple products (expansions); 0 for no halfspace, −1 on overflow.
int filtered_rank(const PolyhedronInput& in, const std::vector<int>& idx) {
  using filter::Expansion;
  int rank = idx.empty() ? 0 : 1;
  for (std::size_t i = 0; i < idx.size(); ++i)
    for (std::size_t j = i + 1; j < idx.size(); ++j) {
      const auto &p = in.halfspaces[idx[i]], &q = in.halfspaces[idx[j]];
      Expansion c[3];
      bool zero = true;
      for (int k = 0; k < 3; ++k) {
        const int u = (k + 1) % 3, v = (k + 2) % 3;
        c[k].add_product(p[u], q[v]), c[k].add_product(-p[v], q[u]);
        if (c[k].sign() == 2) return -1;
        zero = zero && c[k].sign() == 0;
      }
      if (zero) continue;
      rank = std::max(rank, 2);
      for (std::size_t l = j + 1; l < idx.size(); ++l) {
        const auto& r = in.halfspaces[idx[l]];
        Expansion t;
        for (int k = 0; k < 3; ++k)
          for (int e = 0; e < c[k].n; ++e) t.add_product(c[k].e[e], r[k]);
        if (t.sign() == 2) return -1;
        if (t.sign() != 0) return 3;
      }
    }
  return rank;
}

bool filtered_polyhedron(const PolyhedronInput& in, unsigned formats, PolyhedronResult& out) {
  using namespace filter;
  using filter::sign;
  if (formats & (kExactT | kNormal)) return false;
  if (!all_in_range(in.o[0], in.o[1], in.o[2], in.d[0], in.d[1], in.d[2])) return decided(decision::polyhedron_signs, false);
  std::vector<FPlane> pl(in.count);
  // Each halfspace's N and D exactly (expansions), formed where a bounded
  // value cannot tell: a sign that may be 0, a tie between two t*.
  thread_local std::vector<Expansion> xN, xD;
  std::vector<char> formed;
  auto exact_of = [&](int i) {
    if (formed.empty()) {
      formed.assign(in.count, 0);
      if (xN.size() < static_cast<std::size_t>(in.count)) xN.resize(in.count), xD.resize(in.count);
    }
    if (!formed[i]) {
      const auto& h = in.halfspaces[i];
      xN[i] = Expansion{}, xD[i] = Expansion{};
      for (int k = 0; k < 3; ++k) xN[i].add_product(h[k], in.o[k]), xD[i].add_product(h[k], in.d[k]);
      xN[i].add(h[3]);
      formed[i] = 1;
    }
  };
  // sign(t*_i − t*_j), t* = −N/D: sign(N_j D_i − N_i D_j) sign(D_i) sign(D_j), exactly.
  auto exact_compare = [&](int i, int j) {
    exact_of(i), exact_of(j);
    const int s = combined(product(xN[j], xD[i]), 1, product(xN[i], xD[j]), -1).sign();
    return s == 2 ? 2 : s * pl[i].sd * pl[j].sd;
  };
  std::vector<int> lower, upper, cutting;  // the halfspaces deciding T0 and T1, in order
  int lo = -1, up = -1;
  bool in_face_plane = false;
  for (int i = 0; i < in.count; ++i) {
    const auto& h = in.halfspaces[i];
    if (!all_in_range(h[0], h[1], h[2], h[3])) return decided(decision::polyhedron_signs, false);
    FPlane& p = pl[i];
    for (int k = 0; k < 3; ++k) p.terms[k] = prod_exact(h[k], in.o[k]), p.terms[4 + k] = prod_exact(h[k], in.d[k]);
    p.terms[3] = exact(h[3]);
    p.N = add(add(add(p.terms[0], p.terms[1]), p.terms[2]), p.terms[3]);
    p.D = add(add(p.terms[4], p.terms[5]), p.terms[6]);
    p.sd = sign(p.D);
    p.sn = sign(p.N);
    if (p.sd == 2 || p.sn == 2) {
      exact_of(i);
      if (p.sd == 2) p.sd = xD[i].sign();
      if (p.sn == 2) p.sn = xN[i].sign();
    }
    if (p.sd == 2 || p.sn == 2) return decided(decision::polyhedron_signs, false);
    if (p.sd == 0) {
      if (p.sn > 0) cutting.push_back(i);
      else if (p.sn == 0) in_face_plane = true;
      continue;
    }
    p.quick = quick_div(neg(p.N), p.D);
  }
  // t* in double-word, with its bounded residual, where the order or the
  // answer needs it.
  auto t_of = [&](FPlane& p) -> const BV& {
    if (!p.has_t) p.t = div(neg(p.N), p.D), p.has_t = true;
    return p.t;
  };
  count(decision::polyhedron_signs, true);
  PolyhedronResult r;
  // A halfspace's cancellation (its N's four terms, its D's three): bounded,
  // else from its exact terms and sums.
  auto cancellation_of = [&](int i, double& m) {
    const BV* terms[2] = {pl[i].terms, pl[i].terms + 4};
    const int n[2] = {4, 3};
    const BV* sums[2] = {&pl[i].N, &pl[i].D};
    if (max_cancellation(terms, n, sums, 2, m)) return true;
    exact_of(i);
    const auto& h = in.halfspaces[i];
    Expansion t[7];
    for (int k = 0; k < 3; ++k) t[k].add_product(h[k], in.o[k]), t[4 + k].add_product(h[k], in.d[k]);
    t[3].add(h[3]);
    const Expansion* et[2] = {t, t + 4};
    const Expansion* es[2] = {&xN[i], &xD[i]};
    return exact_cancellation(et, n, es, 2, m);
  };
  auto max_cancellation_of = [&](const std::vector<int>& a, const std::vector<int>& b, double& m) {
    m = 0;
    for (const auto* set : {&a, &b})
      for (int i : *set) {
        double c = 0;
        if (!cancellation_of(i, c)) return false;
        m = std::max(m, c);
      }
    return true;
  };
  if (!cutting.empty()) {
    // A parallel halfspace excludes the whole line: a miss.
    if (!decided(decision::polyhedron_round, max_cancellation_of(cutting, {}, r.cancellation_bits))) return false;
    out = std::move(r);
    return true;
  }
  // T0 and T1 and the halfspaces at each (ties: an edge or vertex), as the
  // exact stage gathers them: plain-double enclosures first, then
  // double-word, then exactly.
  for (int i = 0; i < in.count; ++i) {
    const FPlane& p = pl[i];
    if (p.sd == 0) continue;
    int& best = p.sd < 0 ? lo : up;
    auto& set = p.sd < 0 ? lower : upper;
    if (best < 0) {
      best = i;
      set.assign(1, i);
      continue;
    }
    int c = quick_compare(p.quick, pl[best].quick);
    if (c == 2) c = sign(sub(t_of(pl[i]), t_of(pl[best])));
    if (c == 2) c = exact_compare(i, best);
    if (c == 2) return decided(decision::polyhedron_order, false);
    if ((p.sd < 0 && c > 0) || (p.sd > 0 && c < 0)) {
      best = i;
      set.assign(1, i);
    } else if (c == 0) {
      set.push_back(i);
    }
  }
  const BV* T0 = lo >= 0 ? &t_of(pl[lo]) : nullptr;
  const BV* T1 = up >= 0 ? &t_of(pl[up]) : nullptr;
  // sign(T) = −sign(N) sign(D), exact where N's sign is; T0 against T1.
  const int s0 = T0 ? -pl[lo].sn * pl[lo].sd : -1, s1 = T1 ? -pl[up].sn * pl[up].sd : 1;
  int s01 = T0 && T1 ? sign(sub(*T0, *T1)) : -1;
  if (s01 == 2) s01 = exact_compare(lo, up);
  if (s01 == 2) return decided(decision::polyhedron_order, false);
  count(decision::polyhedron_order, true);
  // t* rounded: bounded, else by the exact ratio −N/D.
  auto round_t = [&](int i, Rounded& t) {
    if (pl[i].sn == 0) return round_all(exact(0), formats, t);
    if (round_all(t_of(pl[i]), formats, t)) return true;
    exact_of(i);
    Expansion minus_n;
    for (int e = 0; e < xN[i].n; ++e) minus_n.add(-xN[i].e[e]);
    return round_all_exactly(t_of(pl[i]), formats, ratio_comparison(minus_n, xD[i]), t);
  };
  bool ok = true;
  if (T0 && T1) {
    // (T0 − T1) / max(|T0|, |T1|), rounded to double: 0 at a touch.
    if (s01 == 0) {
      r.grazing = 0.0;
    } else {
      int c = sign(sub(abs(*T0), abs(*T1)));
      if (c == 2) {  // |N0| |D1| − |N1| |D0|, exactly
        exact_of(lo), exact_of(up);
        c = combined(product(xN[lo], xD[up]), pl[lo].sn * pl[up].sd, product(xN[up], xD[lo]),
                     -pl[up].sn * pl[lo].sd).sign();
      }
      const int m = c >= 0 ? lo : up;
      if (c == 2) {
        ok = false;
      } else if (!round<double>(div(sub(*T0, *T1), c >= 0 ? abs(*T0) : abs(*T1)), r.grazing)) {
        // (N1 D0 − N0 D1) |D_m| / (D0 D1 |N_m|), exactly.
        exact_of(lo), exact_of(up);
        Expansion absD, absN;
        for (int e = 0; e < xD[m].n; ++e) absD.add(pl[m].sd * xD[m].e[e]);
        for (int e = 0; e < xN[m].n; ++e) absN.add(pl[m].sn * xN[m].e[e]);
        const Expansion gap = product(combined(product(xN[up], xD[lo]), 1, product(xN[lo], xD[up]), -1), absD);
        ok = round_ratio_d(gap, product(product(xD[lo], xD[up]), absN), r.grazing);
      }
    }
  }
  ok = ok && max_cancellation_of(lower, upper, r.cancellation_bits);
  if (s01 > 0 || s1 < 0) return decided(decision::polyhedron_round, ok) && (out = std::move(r), true);  // empty, behind
  // The contact: the rank of the deciding halfspaces' normals.
  auto contact = [&](const std::vector<int>& set, Contact& c) {
    const int rank = set.size() == 1 ? 1 : filtered_rank(in, set);
    if (rank < 0) return false;
    c = contact_of(rank);
    return true;
  };
  if (s0 > 0) {
    const bool touch = T1 && s01 == 0;
    r.verdict = touch ? PolyVerdict::touch : PolyVerdict::hit;
    r.has_t0 = true;
    ok = ok && round_t(lo, r.t0);
    r.enter = lower;
    if (touch) {
      std::vector<int> both = lower;
      both.insert(both.end(), upper.begin(), upper.end());
      ok = ok && contact(both, r.enter_on);
      r.leave_on = r.enter_on;
    } else {
      ok = ok && contact(lower, r.enter_on);
    }
  } else {
    r.verdict = T1 ? PolyVerdict::inside : PolyVerdict::inside_unbounded;
    r.origin_on_boundary = (T0 && s0 == 0) || (T1 && s1 == 0);
  }
  r.has_t1 = true;
  if (T1) {
    ok = ok && round_t(up, r.t1);
    r.leave = upper;
    if (r.leave_on == Contact::none) ok = ok && contact(upper, r.leave_on);
  } else {
    r.t1 = infinite(formats);
  }
  r.in_face_plane = in_face_plane;
  r.boundary = r.verdict == PolyVerdict::touch || in_face_plane || (r.verdict == PolyVerdict::inside && T1 && s1 == 0);
  if (!decided(decision::polyhedron_round, ok)) return false;
  out = std::move(r);
  return true;
}

}  // namespace

PolyhedronResult polyhedron(const PolyhedronInput& in, unsigned formats, Method m) {
  pre::ray(in.o, in.d);
  if (in.count <= 0) throw BadInput("field \"halfspaces\": a polyhedron needs at least one halfspace");
  for (int i = 0; i < in.count; ++i) {
    for (double x : in.halfspaces[i]) pre::finite(x, "halfspaces");
    if (in.halfspaces[i][0] == 0 && in.halfspaces[i][1] == 0 && in.halfspaces[i][2] == 0)
      throw BadInput("field \"halfspaces\": a halfspace has a zero normal");
  }
  if (m == Method::filtered && !in.transform) {
    PolyhedronResult r;
    if (filtered_polyhedron(in, formats, r)) return r;
  }
  // Step 1: integers. Without a transform over common powers of two; under
  // one, each halfspace's terms exactly in dyadics (exact/affine.hpp) over
  // its own power of two (each t* = −N/D is a ratio of one halfspace's
  // integers, and the rank of the normals does not see a row's scale).
  // The thread's planes, kept between calls: each integer keeps its limbs,
  // so that the products below are formed in place, not allocated per case
  // (docs/performance.md, "Why the code is shaped so").
  thread_local std::vector<Plane> planes;
  if (planes.size() < static_cast<std::size_t>(in.count)) planes.resize(static_cast<std::size_t>(in.count));
  std::vector<Plane>& pl = planes;
  std::vector<detail::D3> normals;  // the world normal directions, under a transform
  if (!in.transform) {
    std::vector<double> coefs;
    coefs.reserve(4 * in.count);
    for (int i = 0; i < in.count; ++i)
      for (int k = 0; k < 4; ++k) coefs.push_back(in.halfspaces[i][k]);
    const long Ek = detail::common_exponent(coefs.begin(), coefs.end());
    const long Ex = std::min(0L, detail::common_exponent({in.o[0], in.o[1], in.o[2], in.d[0], in.d[1], in.d[2]}));
    const mpz_class s = detail::pow2(-Ex);
    const mpz_class ox = detail::scaled(in.o[0], Ex), oy = detail::scaled(in.o[1], Ex), oz = detail::scaled(in.o[2], Ex);
    const mpz_class ux = detail::scaled(in.d[0], Ex), uy = detail::scaled(in.d[1], Ex), uz = detail::scaled(in.d[2], Ex);
    for (int i = 0; i < in.count; ++i) {
      Plane& p = pl[i];
      detail::scale_into(p.a, in.halfspaces[i][0], Ek);
      detail::scale_into(p.b, in.halfspaces[i][1], Ek);
      detail::scale_into(p.c, in.halfspaces[i][2], Ek);
      mpz_class* z = p.terms;
      detail::scale_into(z[3], in.halfspaces[i][3], Ek);
      z[3] *= s;
      z[0] = p.a * ox, z[1] = p.b * oy, z[2] = p.c * oz;
      z[4] = p.a * ux, z[5] = p.b * uy, z[6] = p.c * uz;
      mpz_add(p.N.get_mpz_t(), z[0].get_mpz_t(), z[1].get_mpz_t());
      mpz_add(p.N.get_mpz_t(), p.N.get_mpz_t(), z[2].get_mpz_t());
      mpz_add(p.N.get_mpz_t(), p.N.get_mpz_t(), z[3].get_mpz_t());
      mpz_add(p.D.get_mpz_t(), z[4].get_mpz_t(), z[5].get_mpz_t());
      mpz_add(p.D.get_mpz_t(), p.D.get_mpz_t(), z[6].get_mpz_t());
    }
  } else {
    const detail::ExactAffine X = detail::checked_affine(*in.transform);
    detail::D3 O, U;
    if (in.space == Space::model) detail::model_ray(X, in.o, in.d, O, U);
    else O = detail::d3(in.o), U = detail::d3(in.d);
    for (int i = 0; i < in.count; ++i) {
      const auto& h = in.halfspaces[i];
      detail::D3 n{detail::dyadic(h[0]), detail::dyadic(h[1]), detail::dyadic(h[2])};
      detail::Dyadic d = X.abs_det * detail::dyadic(h[3]);
      // Model: s n·y'' + |det| d ≤ 0. World: n_w = s adjᵀ n, d_w = |det| d − n_w·b.
      const detail::D3 nw = detail::inverse_transpose(X, n);
      if (in.space == Space::model) {
        if (X.det_sign < 0) n = {-n[0], -n[1], -n[2]};
      } else {
        n = nw;
        d = d - detail::dot(nw, {X.b[0], X.b[1], X.b[2]});
      }
      normals.push_back(nw);
      const detail::Dyadic terms[7] = {n[0] * O[0], n[1] * O[1], n[2] * O[2], d, n[0] * U[0], n[1] * U[1], n[2] * U[2]};
      const long E = detail::common_exponent(terms, terms + 7);
      Plane& p = pl[i];
      mpz_class* z = p.terms;
      for (int k = 0; k < 7; ++k) z[k] = detail::scaled(terms[k], E);
      const long En = detail::common_exponent(n.begin(), n.end());
      p.a = detail::scaled(n[0], En), p.b = detail::scaled(n[1], En), p.c = detail::scaled(n[2], En);
      p.N = z[0] + z[1] + z[2] + z[3];
      p.D = z[4] + z[5] + z[6];
    }
  }

  // Step 2: the lower bounds (D < 0), the upper bounds (D > 0), the
  // parallel ones (D = 0).
  std::vector<int> lower, upper, cutting;
  bool in_face_plane = false;
  std::optional<Frac> T0, T1;
  for (int i = 0; i < in.count; ++i) {
    const Plane& p = pl[i];
    const int sd = sgn(p.D);
    if (sd == 0) {
      if (sgn(p.N) > 0) cutting.push_back(i);
      else if (sgn(p.N) == 0) in_face_plane = true;
      continue;
    }
    // t* = −N / D, as p / q with q = |D| > 0.
    Frac t{sd > 0 ? mpz_class(-p.N) : p.N, abs(p.D)};
    auto& set = sd < 0 ? lower : upper;
    auto& best = sd < 0 ? T0 : T1;
    const int c = best ? compare(t, *best) : (sd < 0 ? 1 : -1);
    if ((sd < 0 && c > 0) || (sd > 0 && c < 0)) {
      best = t;
      set.assign(1, i);
    } else if (c == 0) {
      set.push_back(i);
    }
  }

  // Step 3: the verdict.
  PolyhedronResult r;
  const Frac zero{0, 1};
  auto deciding_cancellation = [&](const std::vector<int>& a, const std::vector<int>& b) {
    double m = 0;
    for (const auto* set : {&a, &b})
      for (int i : *set) m = std::max(m, cancellation_of(pl[i]));
    return m;
  };
  if (!cutting.empty()) {
    r.cancellation_bits = deciding_cancellation(cutting, {});
    return r;  // a parallel halfspace excludes the whole line
  }
  if (T0 && T1) {
    const Frac gap_num{mpz_class(T0->p * T1->q - T1->p * T0->q), 1};
    const mpz_class scale = std::max(mpz_class(abs(T0->p) * T1->q), mpz_class(abs(T1->p) * T0->q));
    r.grazing = sgn(scale) == 0 ? 0.0 : detail::ratio_rn(gap_num.p, scale);
  }
  r.cancellation_bits = deciding_cancellation(lower, upper);
  if ((T0 && T1 && compare(*T0, *T1) > 0) || (T1 && compare(*T1, zero) < 0)) return r;  // empty, or behind
  if (T0 && compare(*T0, zero) > 0) {
    const bool touch = T1 && compare(*T0, *T1) == 0;
    r.verdict = touch ? PolyVerdict::touch : PolyVerdict::hit;
    r.has_t0 = true;
    r.t0 = detail::round_ratio(T0->p, T0->q, formats);
    if (formats & kExactT) r.t0_exact = detail::rational_real(T0->p, T0->q, r.t0);
    r.enter = lower;
    if (touch) {
      std::vector<int> both = lower;
      both.insert(both.end(), upper.begin(), upper.end());
      r.enter_on = r.leave_on = contact_of(normal_rank(pl, both));
    } else {
      r.enter_on = contact_of(normal_rank(pl, lower));
    }
    // The normal of the halfspace through which the ray enters, when one
    // face (or several with one normal direction) decides t0.
    if ((formats & kNormal) && r.enter_on == Contact::face) {
      if (normals.empty()) {
        const mpz_class n[3] = {pl[lower[0]].a, pl[lower[0]].b, pl[lower[0]].c};
        r.normal = detail::unit_normal(n, formats);
      } else {
        const auto& nw = normals[lower[0]];
        const long En = detail::common_exponent(nw.begin(), nw.end());
        const mpz_class n[3] = {detail::scaled(nw[0], En), detail::scaled(nw[1], En), detail::scaled(nw[2], En)};
        r.normal = detail::unit_normal(n, formats);
      }
    }
  } else {
    r.verdict = T1 ? PolyVerdict::inside : PolyVerdict::inside_unbounded;
    r.origin_on_boundary = (T0 && compare(*T0, zero) == 0) || (T1 && compare(*T1, zero) == 0);
  }
  r.has_t1 = true;
  if (T1) {
    r.t1 = detail::round_ratio(T1->p, T1->q, formats);
    if (formats & kExactT) r.t1_exact = detail::rational_real(T1->p, T1->q, r.t1);
    r.leave = upper;
    if (r.leave_on == Contact::none) r.leave_on = contact_of(normal_rank(pl, upper));
  } else {
    r.t1 = infinite(formats);
  }
  r.in_face_plane = in_face_plane;
  const bool only_origin = r.verdict == PolyVerdict::inside && T1 && compare(*T1, zero) == 0;
  r.boundary = r.verdict == PolyVerdict::touch || in_face_plane || only_origin;
  return r;
}

}  // namespace graze::exact
