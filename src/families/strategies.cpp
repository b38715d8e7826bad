// src/families/strategies.cpp — every ray family's routines under the
// transform strategies (src/families/strategies.hpp).
#include "src/families/strategies.hpp"

#include <memory>
#include <optional>

#include "float/transform.hpp"
#include "src/families/adapters.hpp"

namespace graze {

namespace {

enum class Strategy { model, model_inverse, model_normalized, model_normalized_bug, normal_matrix, world };

struct StrategyInfo {
  Strategy s;
  const char* suffix;
  const char* summary;
};
constexpr StrategyInfo kStrategies[] = {
    {Strategy::model_inverse, "@model-inverse", "model space by the exact inverse rounded to T (both matrices stored)"},
    {Strategy::model_normalized, "@model-normalized", "model direction normalised, t rescaled by 1/|d'|"},
    {Strategy::model_normalized_bug, "@model-normalized-bug",
     "model direction normalised, t not rescaled (the classic mistake; known bad)"},
    {Strategy::normal_matrix, "@normal-matrix", "model space, the normal mapped by M, not by its inverse transpose (known bad)"},
    {Strategy::world, "@world", "the object carried into world space in T, then the routine there"},
};

template <class T> std::array<long double, 3> ld(fp::Vec3<T> v) { return {v.x, v.y, v.z}; }
template <class T> fp::Vec3<T> typed(const std::array<long double, 3>& v) {
  return {static_cast<T>(v[0]), static_cast<T>(v[1]), static_cast<T>(v[2])};
}

// M⁻¹ exactly, each entry rounded to T (M as T sees it: an f32 routine's
// case is rounded to float, transform and all).
// nullopt where M, as T sees it, is singular (an f32 routine's rounded
// matrix may be): no inverse to store, the strategy does not apply.
template <class T> std::optional<fp::Affine<T>> exact_inverse(const fp::Affine<T>& M) {
  exact::Affine m;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m.m[4 * i + j] = static_cast<double>(M.a[i][j]);
    m.m[4 * i + 3] = static_cast<double>(M.b[i]);
  }
  if (exact::determinant_sign(m) == 0) return std::nullopt;
  const unsigned f = std::is_same_v<T, float> ? exact::kF32 : std::is_same_v<T, double> ? exact::kF64 : exact::kF80;
  const auto r = exact::inverse(m, f);
  fp::Affine<T> R;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) R.a[i][j] = r[4 * i + j].get<T>();
    R.b[i] = r[4 * i + 3].get<T>();
  }
  return R;
}

template <class T> bool finite(fp::Vec3<T> v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// A strategy's work on one case, in two halves around the routine's call
// (so that a plugin's batch can run between them): the case as the routine
// sees it, and its answer carried back to world space.
template <class T> struct Prepared {
  Case v;
  bool call = true;   // false: `early` is the answer
  Answer early;
  bool direct = false;  // no transform: the routine on the case itself
  fp::Affine<T> M{}, Minv{};
  fp::Ray<T> r{};
  T len = 1;
};

template <class T> Prepared<T> prepare(const Family& f, Scalar type, Strategy st, const Case& c) {
  Prepared<T> p;
  if (!c.transform) {
    if (st == Strategy::model) p.direct = true;
    else p.call = false, p.early = adapt::not_applicable();
    return p;
  }
  p.M = fp::affine<T>(c.transform->m);
  p.v = c;
  const Ray own = *f.ray(p.v);
  const fp::Ray<T> world = adapt::ray<T>(own);
  std::shared_ptr<TypedView> view;
  p.r = world;
  if (st == Strategy::world) {
    auto w = f.world_view(c, type);
    if (!w) {
      p.call = false, p.early = adapt::not_applicable();
      return p;
    }
    view = std::make_shared<TypedView>(*w);
  } else {
    view = std::make_shared<TypedView>();
    if (st == Strategy::model_inverse) {
      const auto inv = exact_inverse(p.M);
      if (!inv) {
        p.call = false, p.early = adapt::not_applicable();
        return p;
      }
      p.Minv = *inv;
    } else {
      p.Minv = fp::inverse(p.M);
    }
    p.r = {fp::apply(p.Minv, world.o), fp::linear(p.Minv, world.d)};
    if (st == Strategy::model_normalized || st == Strategy::model_normalized_bug) {
      p.len = fp::length(p.r.d);
      p.r.d = fp::normalize(p.r.d);
    }
    view->has_ray = true;
    view->o = ld(p.r.o);
    view->d = ld(p.r.d);
  }
  view->det_sign = fp::determinant(p.M) < 0 ? -1 : 1;
  p.v.view = view;
  return p;
}

// The answer in world terms: t rescaled where the direction was normalised;
// the normal (graze's own, from the routine's t in its type) mapped back,
// for routines whose normal is judged (a plugin's is not: it answers none).
template <class T> Answer finish(const Family& f, Scalar type, Strategy st, const Prepared<T>& p, Answer a,
                                 bool normals) {
  if (p.direct || !a.applicable || !a.fault.empty() || !a.hit) return a;
  const T t = static_cast<T>(a.t);
  if (st == Strategy::model_normalized) {
    a.t = t / p.len;
    if (!std::isnan(a.t1)) a.t1 = static_cast<T>(a.t1) / p.len;
  }
  if (a.inside || !normals) return a;  // no entry point, no normal
  const fp::Vec3<T> pt = p.r.o + t * p.r.d;
  const auto n = f.float_normal(p.v, type, ld(pt), a);
  if (!n) return a;
  fp::Vec3<T> nw = typed<T>(*n);
  if (st == Strategy::normal_matrix) nw = fp::linear(p.M, nw);
  else if (st != Strategy::world) nw = fp::transpose_linear(p.Minv, nw);
  nw = fp::normalize(nw);
  if (!finite(nw)) return a;
  a.has_normal = true;
  a.normal[0] = nw.x, a.normal[1] = nw.y, a.normal[2] = nw.z;
  return a;
}

std::function<Answer(const Case&)> wrapped(const Family& f, Scalar type, std::function<Answer(const Case&)> base,
                                           Strategy st, bool normals) {
  return [&f, type, base = std::move(base), st, normals](const Case& c) {
    return adapt::with_type(type, [&]<class T>() {
      const Prepared<T> p = prepare<T>(f, type, st, c);
      if (!p.call) return p.early;
      return finish<T>(f, type, st, p, base(p.direct ? c : p.v), normals);
    });
  };
}

// The same for a plugin's batch: every case prepared, the ones to call sent
// in one batch, each answer finished.
using Batch = std::function<BatchAnswers(const std::vector<const Case*>&)>;
Batch wrapped_batch(const Family& f, Scalar type, Batch base, Strategy st) {
  return [&f, type, base = std::move(base), st](const std::vector<const Case*>& cs) {
    return adapt::with_type(type, [&]<class T>() {
      std::vector<Prepared<T>> ps;
      ps.reserve(cs.size());
      std::vector<const Case*> calls;
      for (const Case* c : cs) {
        ps.push_back(prepare<T>(f, type, st, *c));
        if (ps.back().call) calls.push_back(ps.back().direct ? c : &ps.back().v);
      }
      const BatchAnswers got = calls.empty() ? BatchAnswers{} : base(calls);
      BatchAnswers out;
      out.routine_ns = got.routine_ns;  // the routine's time is its calls' (the transforms are graze's)
      out.timed = got.timed;
      out.answers.reserve(cs.size());
      std::size_t k = 0;
      for (const auto& p : ps)
        out.answers.push_back(p.call ? finish<T>(f, type, st, p, got.answers.at(k++), false) : p.early);
      return out;
    });
  };
}

}  // namespace

std::vector<std::pair<std::string, std::string>> strategies() {
  std::vector<std::pair<std::string, std::string>> v;
  for (const auto& info : kStrategies) v.emplace_back(info.suffix, info.summary);
  return v;
}

void add_strategies(const Family& f, std::vector<Routine>& out, std::size_t first) {
  const std::size_t end = out.size();
  // Strategy by strategy, each over the routines in their order (a
  // variant's three types together, as `graze list` shows them).
  for (const auto& info : kStrategies)
    for (std::size_t i = first; i < end; ++i) {
      const Routine& base = out[i];
      if (info.s == Strategy::world && (!f.world_strategy() || !base.takes_world_object)) continue;
      // A plugin routine answers no normal: the normal matrix changes nothing of its answer.
      const bool plugin = !base.plugin.empty();
      if (plugin && info.s == Strategy::normal_matrix) continue;
      Routine r = base;
      r.variant = base.variant + info.suffix;
      r.name = std::string(f.name()) + "/" + r.variant + "/" + std::string(to_string(r.type));
      r.summary = base.summary + "; " + info.summary;
      r.run = wrapped(f, r.type, base.run, info.s, !plugin);
      if (base.run_batch) r.run_batch = wrapped_batch(f, r.type, base.run_batch, info.s);
      r.run_untransformed = nullptr;  // not applicable without a transform: `run` says so
      out.push_back(std::move(r));
    }
  for (std::size_t i = first; i < end; ++i) {
    const bool plugin = !out[i].plugin.empty();
    out[i].run_untransformed = out[i].run;  // what the model strategy runs on an untransformed case
    out[i].run = wrapped(f, out[i].type, out[i].run, Strategy::model, !plugin);
    if (out[i].run_batch) out[i].run_batch = wrapped_batch(f, out[i].type, out[i].run_batch, Strategy::model);
  }
}

}  // namespace graze
