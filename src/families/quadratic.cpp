// src/families/quadratic.cpp — the quadratic family, whole: the bare
// quadratic a x² + b x + c = 0 and its real roots, and Herbie's quadp/quadm
// expressions on the same coefficients.
//
//   case      {"kind":"quadratic","coef":[a,b,c]}
//   oracle    exact::quadratic, exact::herbie_quadratic (exact/quadric.cpp)
//   routines  float/quadratic.hpp
//   judgement roots: none / one or linear / two against the exact ones (a
//             double root is boundary, as is a = b = c = 0); expressions: the
//             value against the exact one, left out where it is not real
//   generators gen/generators_quadric.cpp
#include "src/families/quadratic.hpp"

#include "float/quadratic.hpp"
#include "src/case_fields.hpp"
#include "src/families/adapters.hpp"
#include "src/families/plugin_calls.hpp"
#include "src/families/ray_quadric.hpp"
#include "src/judgement.hpp"

namespace graze {

namespace {

using nlohmann::json;

template <class T>
Answer roots_answer(const fp::Roots<T>& r) {
  Answer a;
  a.root_count = r.count;
  a.hit = r.count > 0;
  for (int i = 0; i < r.count; ++i) a.roots[i] = r.root[i];
  return a;
}

// The case's fields, once (src/case_fields.hpp).
struct QuadraticFields {
  template <class V, class C> static void visit(V& v, C& q) { v.numbers("coef", q.coef); }
};

class QuadraticFamily final : public FieldFamily<QuadraticCase, QuadraticFields, Family> {
 public:
  std::string_view name() const override { return "quadratic"; }
  std::string grazing_axis() const override { return "|grazing|: |discriminant| / max(b^2, |4ac|)"; }


  ExactAnswer oracle(const Case& c, unsigned formats, exact::Method m) const override {
    const auto& k = c.as<QuadraticCase>().coef;
    const auto q = exact::quadratic(k[0], k[1], k[2], formats, m);
    ExactAnswer e;
    e.verdict = std::string(exact::to_string(q.verdict));
    e.boundary = q.verdict == exact::QuadraticVerdict::one || q.verdict == exact::QuadraticVerdict::degenerate;
    e.root_count = q.root_count;
    e.roots[0] = q.roots[0];
    e.roots[1] = q.roots[1];
    e.cancellation_bits = q.cancellation_bits;
    e.grazing = q.grazing;
    return e;
  }
  void classify(const ExactAnswer& e, json& j) const override {
    json roots = json::array();
    for (int i = 0; i < e.root_count; ++i) roots.push_back(hex(e.roots[i].f64));
    j["roots"] = roots;
  }

  void add_routines(std::vector<Routine>& out) const override {
    auto solver = [&](const std::string& variant, const std::string& summary, auto fn) {
      each_type([&]<class T>() {
        out.push_back(make_routine<T>(*this, variant, Shape::roots, summary, [fn](const Case& c) {
          const auto& k = c.as<QuadraticCase>().coef;
          return roots_answer<T>(fn(static_cast<T>(k[0]), static_cast<T>(k[1]), static_cast<T>(k[2])));
        }));
      });
    };
    // An expression's sign (+1 quadp, −1 quadm) is the routine's param.
    auto expression = [&](const std::string& variant, int sign, const std::string& summary, auto fn) {
      each_type([&]<class T>() {
        out.push_back(make_routine<T>(
            *this, variant, Shape::expression, summary,
            [fn](const Case& c) {
              const auto& k = c.as<QuadraticCase>().coef;
              Answer a;
              a.value = fn(static_cast<T>(k[0]), static_cast<T>(k[1]), static_cast<T>(k[2]));
              a.hit = true;
              return a;
            },
            sign));
      });
    };
    solver("textbook", "(−b ± √(b² − 4ac)) / 2a", [](auto a, auto b, auto c) { return fp::quadratic_textbook(a, b, c); });
    solver("stable", "naive Δ; q = −(b + sign(b)√Δ)/2, roots q/a, c/q",
           [](auto a, auto b, auto c) { return fp::quadratic_stable(a, b, c); });
    solver("fma", "Kahan's FMA discriminant; stable roots", [](auto a, auto b, auto c) { return fp::quadratic_fma(a, b, c); });
    solver("robust", "FMA discriminant, stable roots, power-of-two scaling against overflow/underflow",
           [](auto a, auto b, auto c) { return fp::quadratic_robust(a, b, c); });
    expression("herbie-quadp", +1, "(−b + √(b·b − 4(a·c))) / (2a), as in Herbie/FPBench",
               [](auto a, auto b, auto c) { return fp::quadratic_herbie_quadp(a, b, c); });
    expression("herbie-quadm", -1, "(−b − √(b·b − 4(a·c))) / (2a), as in Herbie/FPBench",
               [](auto a, auto b, auto c) { return fp::quadratic_herbie_quadm(a, b, c); });
  }
  Outcome judge(const Routine& r, const Case& seen, const Answer& a, const ExactAnswer& ex,
                exact::Method m) const override {
    if (r.shape == Shape::expression) {
      const auto& k = seen.as<QuadraticCase>().coef;
      // Where the quadratic has two simple roots, Herbie's (−b ± √Δ)/2a is
      // one of them (exact::herbie_is_larger_root) and the family's exact
      // answer holds it already, rounded: the oracle is not asked again
      // (each expression routine asked it once more, which on bit-pattern
      // coefficients the filter leaves to the integers cost a quarter of
      // the campaign). A root not rounded to this type (NaN: a real root
      // never rounds to it) is asked for.
      if (ex.verdict == "two" && k[0] != 0) {
        const exact::Rounded& root = ex.roots[exact::herbie_is_larger_root(k[0], r.param) ? 1 : 0];
        if (!std::isnan(rounded_in(root, r.type))) return judge_value(r.type, a.value, root);
      }
      return judge_value(r.type, a.value, exact::herbie_quadratic(k[0], k[1], k[2], r.param, format_of(r.type), m));
    }
    if (auto o = settled_before_comparing(a, ex)) return *o;
    return judge_roots(r.type, a, ex);
  }

  std::vector<exact::Quantity> exact_intermediates(const Case& c, const ExactAnswer&) const override {
    const auto& k = c.as<QuadraticCase>().coef;
    return exact::quadratic_intermediates(k[0], k[1], k[2]);
  }
  std::vector<FloatQuantity> float_intermediates(const Case& c, Scalar t, const ExactAnswer&) const override {
    const auto& k = c.as<QuadraticCase>().coef;
    return adapt::with_type(t, [&]<class T>() {
      std::vector<FloatQuantity> out;
      ray_quadric::abc(out, static_cast<T>(k[0]), static_cast<T>(k[1]), static_cast<T>(k[2]));
      return out;
    });
  }

  // int f(T a, T b, T c, T roots[2]): the number of real roots, smaller first
  bool plugin_encode(const Case& c, PluginCase& p) const override {
    const auto& k = c.as<QuadraticCase>().coef;
    p.reals.assign(k.begin(), k.end());
    p.ints.clear();
    return true;
  }
  Answer plugin_call(const graze_routine& r, const PluginCase& in, PluginScratch&) const override {
    return plugin_abi::with_type(r.type, [&]<class T>() {
      const auto v = plugin_abi::as<T>(in.reals);
      T roots[2] = {0, 0};
      const int k = plugin_abi::function_of<int (*)(T, T, T, T*)>(r)(v[0], v[1], v[2], roots);
      if (k < 0 || k > 2) return plugin_abi::bad_return(k);
      Answer a;
      a.root_count = k;
      a.hit = k > 0;
      for (int i = 0; i < k; ++i) a.roots[i] = roots[i];
      return a;
    });
  }
  int plugin_shape() const override { return static_cast<int>(Shape::roots); }


};

}  // namespace

const Family& QuadraticCase::family() {
  static const QuadraticFamily f;
  return f;
}

}  // namespace graze
