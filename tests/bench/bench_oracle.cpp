// The exact oracle's cost per case, beside the routine it judges and beside
// straightforward exact evaluations, on uniform and on grazing spheres:
//   textbook f64        the floating-point routine (the unit of cost)
//   oracle/M_verdict    graze's oracle, verdict only (no rounding), M = fast
//                       (scaled integers + MPFR filter), filtered (the
//                       double-word filters in front of fast) or reference
//                       (mpq + CGAL Root_of_2, every decision exact)
//   oracle/M_f64        verdict and t correctly rounded to double
//   oracle/M_all        t correctly rounded to f32, f64 and f80
//   mpq discriminant    the sign of b² − 4ac in plain GMP rationals
//   epeck do_intersect  CGAL Epeck Ray_3 × Sphere_3, built from doubles
// Run: build/tests/graze_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <CGAL/Algebraic_kernel_d_1.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Gmpz.h>
#include <CGAL/intersections.h>
#include <gmpxx.h>

#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "exact/oracle.hpp"
#include "float/quadric.hpp"
#include "src/families/implicit.hpp"
#include "src/families/mesh.hpp"
#include "src/families/sphere.hpp"
#include "host/plugin.hpp"
#include "gen/generators.hpp"
#include "src/judgement.hpp"
#include "campaign/runner.hpp"
#include "campaign/stats.hpp"
#include "src/evaluate.hpp"
#include "src/routines.hpp"

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;

const std::vector<graze::Case>& cases(const char* generator) {
  static std::map<std::string, std::vector<graze::Case>> cache;
  auto& v = cache[generator];
  if (v.empty()) {
    const auto* g = graze::gen::find_generator(generator);
    if (!g) return v;  // the caller says why (generator_error)
    for (int i = 0; i < 1024; ++i) v.push_back(graze::gen::generate(*g, 1, i));
  }
  return v;
}

// The sphere cases' own structs, so that the loops below read plain doubles.
const std::vector<graze::SphereCase>& spheres(const char* generator) {
  static std::map<std::string, std::vector<graze::SphereCase>> cache;
  auto& v = cache[generator];
  if (v.empty())
    for (const auto& c : cases(generator)) v.push_back(c.as<graze::SphereCase>());
  return v;
}

graze::exact::SphereInput input(const graze::SphereCase& c) { return graze::sphere_input(c); }

void textbook(benchmark::State& st, const char* gen) {
  const auto& cs = spheres(gen);
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& c = cs[i++ & 1023];
    graze::fp::Ray<double> r{{c.ray.o[0], c.ray.o[1], c.ray.o[2]}, {c.ray.d[0], c.ray.d[1], c.ray.d[2]}};
    graze::fp::Sphere<double> s{{c.center[0], c.center[1], c.center[2]}, c.radius};
    benchmark::DoNotOptimize(graze::fp::sphere_textbook(r, s));
  }
}

void oracle(benchmark::State& st, const char* gen, unsigned formats, graze::exact::Method m) {
  const auto& cs = spheres(gen);
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(graze::exact::sphere(input(cs[i++ & 1023]), formats, m));
}

void mpq_discriminant(benchmark::State& st, const char* gen) {
  const auto& cs = spheres(gen);
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& c = cs[i++ & 1023];
    mpq_class f[3], d[3];
    for (int k = 0; k < 3; ++k) {
      f[k] = mpq_class(c.ray.o[k]) - mpq_class(c.center[k]);
      d[k] = c.ray.d[k];
    }
    mpq_class a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    mpq_class b = 2 * (d[0] * f[0] + d[1] * f[1] + d[2] * f[2]);
    mpq_class r(c.radius);
    mpq_class cc = f[0] * f[0] + f[1] * f[1] + f[2] * f[2] - r * r;
    benchmark::DoNotOptimize(sgn(mpq_class(b * b - 4 * a * cc)));
  }
}

void epeck(benchmark::State& st, const char* gen) {
  const auto& cs = spheres(gen);
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& c = cs[i++ & 1023];
    K::Ray_3 ray(K::Point_3(c.ray.o[0], c.ray.o[1], c.ray.o[2]), K::Vector_3(c.ray.d[0], c.ray.d[1], c.ray.d[2]));
    K::FT r(c.radius);
    K::Sphere_3 s(K::Point_3(c.center[0], c.center[1], c.center[2]), r * r);
    benchmark::DoNotOptimize(CGAL::do_intersect(ray, s));
  }
}

using graze::exact::kAllFormats;
using graze::exact::kF64;
BENCHMARK_CAPTURE(textbook, uniform, "sphere/uniform");
BENCHMARK_CAPTURE(textbook, grazing, "sphere/grazing");
BENCHMARK_CAPTURE(oracle, integer_verdict_uniform, "sphere/uniform", 0u, graze::exact::Method::integer);
BENCHMARK_CAPTURE(oracle, integer_verdict_grazing, "sphere/grazing", 0u, graze::exact::Method::integer);
BENCHMARK_CAPTURE(oracle, integer_f64_uniform, "sphere/uniform", kF64, graze::exact::Method::integer);
BENCHMARK_CAPTURE(oracle, integer_f64_grazing, "sphere/grazing", kF64, graze::exact::Method::integer);
BENCHMARK_CAPTURE(oracle, integer_all_uniform, "sphere/uniform", kAllFormats, graze::exact::Method::integer);
BENCHMARK_CAPTURE(oracle, integer_all_grazing, "sphere/grazing", kAllFormats, graze::exact::Method::integer);
BENCHMARK_CAPTURE(oracle, filtered_verdict_uniform, "sphere/uniform", 0u, graze::exact::Method::filtered);
BENCHMARK_CAPTURE(oracle, filtered_verdict_grazing, "sphere/grazing", 0u, graze::exact::Method::filtered);
BENCHMARK_CAPTURE(oracle, filtered_f64_uniform, "sphere/uniform", kF64, graze::exact::Method::filtered);
BENCHMARK_CAPTURE(oracle, filtered_f64_grazing, "sphere/grazing", kF64, graze::exact::Method::filtered);
BENCHMARK_CAPTURE(oracle, filtered_all_uniform, "sphere/uniform", kAllFormats, graze::exact::Method::filtered);
BENCHMARK_CAPTURE(oracle, filtered_all_grazing, "sphere/grazing", kAllFormats, graze::exact::Method::filtered);
BENCHMARK_CAPTURE(oracle, reference_verdict_uniform, "sphere/uniform", 0u, graze::exact::Method::reference);
BENCHMARK_CAPTURE(oracle, reference_verdict_grazing, "sphere/grazing", 0u, graze::exact::Method::reference);
BENCHMARK_CAPTURE(oracle, reference_f64_uniform, "sphere/uniform", kF64, graze::exact::Method::reference);
BENCHMARK_CAPTURE(oracle, reference_f64_grazing, "sphere/grazing", kF64, graze::exact::Method::reference);
BENCHMARK_CAPTURE(oracle, reference_all_uniform, "sphere/uniform", kAllFormats, graze::exact::Method::reference);
BENCHMARK_CAPTURE(oracle, reference_all_grazing, "sphere/grazing", kAllFormats, graze::exact::Method::reference);
BENCHMARK_CAPTURE(mpq_discriminant, uniform, "sphere/uniform");
BENCHMARK_CAPTURE(mpq_discriminant, grazing, "sphere/grazing");
BENCHMARK_CAPTURE(epeck, uniform, "sphere/uniform");
BENCHMARK_CAPTURE(epeck, grazing, "sphere/grazing");

}  // namespace


// The other families' oracles, per case, beside a floating-point routine.
namespace {

const std::vector<graze::Case>& cases_of(const char* generator) { return cases(generator); }

void family_oracle(benchmark::State& st, const char* gen) {
  const auto& cs = cases_of(gen);
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(graze::oracle(cs[i++ & 1023], graze::exact::kF64));
}

// The family's oracle by a given method, t rounded to all three formats
// (what a run asks when f32, f64 and f80 routines are judged).
void family_oracle_all(benchmark::State& st, const char* gen, graze::exact::Method m) {
  const auto& cs = cases_of(gen);
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(graze::oracle(cs[i++ & 1023], graze::exact::kAllFormats, m));
}

void family_routine(benchmark::State& st, const char* gen, const char* routine) {
  const auto& cs = cases_of(gen);
  const graze::Routine* r = graze::select_routines(routine).front();
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(r->run(cs[i++ & 1023]));
}

// Under modelling transforms (NAME@KIND): the oracle's t, and with the
// world normal (what a run's transformed cases cost), beside the plain case
// and beside the routine under the model strategy.
void family_oracle_normal(benchmark::State& st, const char* gen) {
  const auto& cs = cases_of(gen);
  std::size_t i = 0;
  for (auto _ : st)
    benchmark::DoNotOptimize(graze::oracle(cs[i++ & 1023], graze::exact::kAllFormats | graze::exact::kNormal));
}
BENCHMARK_CAPTURE(family_oracle_all, quadric_uniform_fast, "quadric/uniform", graze::exact::Method::integer);
BENCHMARK_CAPTURE(family_oracle_all, quadric_uniform_filtered, "quadric/uniform", graze::exact::Method::filtered);
BENCHMARK_CAPTURE(family_oracle_all, quadric_grazing_fast, "quadric/grazing", graze::exact::Method::integer);
BENCHMARK_CAPTURE(family_oracle_all, quadric_grazing_filtered, "quadric/grazing", graze::exact::Method::filtered);
BENCHMARK_CAPTURE(family_routine, quadric_textbook_f64_uniform, "quadric/uniform", "quadric/textbook/f64");
BENCHMARK_CAPTURE(family_routine, quadric_textbook_f64_grazing, "quadric/grazing", "quadric/textbook/f64");
BENCHMARK_CAPTURE(family_oracle_all, polyhedron_uniform_fast, "polyhedron/uniform", graze::exact::Method::integer);
BENCHMARK_CAPTURE(family_oracle_all, polyhedron_uniform_filtered, "polyhedron/uniform", graze::exact::Method::filtered);
BENCHMARK_CAPTURE(family_oracle_all, polygon_uniform_fast, "polygon/uniform", graze::exact::Method::integer);
BENCHMARK_CAPTURE(family_oracle_all, polygon_uniform_filtered, "polygon/uniform", graze::exact::Method::filtered);
BENCHMARK_CAPTURE(family_oracle_all, mesh_seams_fast, "mesh/seams", graze::exact::Method::integer);
BENCHMARK_CAPTURE(family_oracle_all, mesh_seams_filtered, "mesh/seams", graze::exact::Method::filtered);
BENCHMARK_CAPTURE(family_oracle, sphere_uniform, "sphere/uniform");
BENCHMARK_CAPTURE(family_oracle, sphere_uniform_rotation, "sphere/uniform@rotation");
BENCHMARK_CAPTURE(family_oracle_normal, sphere_uniform_rotation, "sphere/uniform@rotation");
BENCHMARK_CAPTURE(family_routine, sphere_geometric_stable_f64_rotation, "sphere/uniform@rotation", "sphere/geometric-stable/f64");
BENCHMARK_CAPTURE(family_oracle, polygon_uniform_rotation, "polygon/uniform@rotation");
BENCHMARK_CAPTURE(family_oracle_normal, polygon_uniform_rotation, "polygon/uniform@rotation");
BENCHMARK_CAPTURE(family_routine, polygon_winding_f64_rotation, "polygon/uniform@rotation", "polygon/winding/f64");
BENCHMARK_CAPTURE(family_oracle, mesh_seams_rotation, "mesh/seams@rotation");
BENCHMARK_CAPTURE(family_oracle_normal, implicit_torus_uniform_rotation, "implicit/torus-uniform@rotation");
BENCHMARK_CAPTURE(family_oracle, polyhedron_uniform, "polyhedron/uniform");
BENCHMARK_CAPTURE(family_routine, polyhedron_lecture_f64, "polyhedron/uniform", "polyhedron/lecture/f64");
BENCHMARK_CAPTURE(family_oracle, polygon_uniform, "polygon/uniform");
BENCHMARK_CAPTURE(family_routine, polygon_winding_f64, "polygon/uniform", "polygon/winding/f64");
BENCHMARK_CAPTURE(family_oracle, mesh_seams, "mesh/seams");
BENCHMARK_CAPTURE(family_routine, mesh_watertight_f64, "mesh/seams", "mesh/watertight/f64");

// Implicit surfaces: graze's oracle (exact p(t), Yun + Sturm isolation,
// every root ≥ 0 rounded, grazing and cancellation) beside CGAL's
// Algebraic_kernel_d_1 isolating the real roots of the same p(t) alone
// (Descartes, with multiplicities; the polynomials are built before the
// loop), and beside three of its routines.
void implicit_cgal_solve(benchmark::State& st, const char* gen) {
  using AK = CGAL::Algebraic_kernel_d_1<CGAL::Gmpz>;
  std::vector<AK::Polynomial_1> ps;
  for (const auto& c : cases_of(gen)) {
    const auto in = graze::implicit_input(c.as<graze::ImplicitCase>());
    std::vector<mpq_class> q;
    for (const auto& s : graze::exact::implicit_polynomial(in)) q.emplace_back(s);
    mpz_class l = 1;
    for (const auto& x : q) mpz_lcm(l.get_mpz_t(), l.get_mpz_t(), x.get_den_mpz_t());
    std::vector<CGAL::Gmpz> z;
    for (const auto& x : q) {
      const mpz_class v = x.get_num() * (l / x.get_den());
      z.emplace_back(v.get_mpz_t());
    }
    ps.emplace_back(z.begin(), z.end());
  }
  AK ak;
  std::size_t i = 0;
  for (auto _ : st) {
    std::vector<std::pair<AK::Algebraic_real_1, AK::Multiplicity_type>> roots;
    ak.solve_1_object()(ps[i++ & 1023], std::back_inserter(roots));
    benchmark::DoNotOptimize(roots.size());
  }
}

// The mesh oracle on real models (mesh/file:), per ray, with its index: the
// files are read from $GRAZE_BENCH_MESHES (default ./meshes, where
// bootstrap.sh puts CGAL's elephant; docs/measure/mesh-oracle-scale.sh
// fetches the others and a subdivided model of 1.4 million triangles). A
// file that is not there is skipped, not failed. The file's loading and
// index are made before the loop.
void mesh_file_oracle(benchmark::State& st, const char* file) {
  const char* dir = std::getenv("GRAZE_BENCH_MESHES");
  const std::string path = std::string(dir ? dir : "meshes") + "/" + file;
  if (!std::ifstream(path)) {
    st.SkipWithError(("no " + path).c_str());
    return;
  }
  const std::string name = "mesh/file:" + path;
  const auto& cs = cases_of(name.c_str());
  if (cs.empty()) {
    st.SkipWithError(graze::gen::generator_error().c_str());
    return;
  }
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(graze::oracle(cs[i++ & 1023], graze::exact::kF64 | graze::exact::kF32));
  st.counters["triangles"] = static_cast<double>(cs[0].as<graze::MeshCase>().triangles.size());
}
BENCHMARK_CAPTURE(mesh_file_oracle, elephant, "elephant.off");
BENCHMARK_CAPTURE(mesh_file_oracle, armadillo, "armadillo.off");
BENCHMARK_CAPTURE(mesh_file_oracle, bunny00, "bunny00.off");
BENCHMARK_CAPTURE(mesh_file_oracle, refined_elephant, "refined_elephant.off");
BENCHMARK_CAPTURE(mesh_file_oracle, refined_elephant_x16, "refined_elephant-x16.off");

// The campaign's bookkeeping per routine and case, apart from the routine
// and the oracle: judging an answer against the exact one (judge_answer),
// and adding the outcome to the routine's figures (RoutineStats::add, a
// chunk's statistics: counters, histograms, buckets, worst cases), over
// 1 024 sphere/uniform cases the textbook routine answered beforehand.
struct Judged {
  std::vector<graze::CaseResult> results;  // the oracle's answers and the routine's, per case
  const graze::Routine* routine = nullptr;
};
const Judged& judged() {
  static const Judged j = [] {
    Judged out;
    out.routine = graze::select_routines("sphere/textbook/f64").front();
    for (const auto& c : cases_of("sphere/uniform"))
      out.results.push_back(graze::evaluate_case(c, {out.routine}, graze::exact::Method::filtered));
    return out;
  }();
  return j;
}
void bookkeeping_judge(benchmark::State& st) {
  const auto& j = judged();
  const auto& cs = cases_of("sphere/uniform");
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t k = i++ & 1023;
    benchmark::DoNotOptimize(graze::judge_answer(*j.routine, cs[k], j.results[k].per_routine[0].answer,
                                                 j.results[k].exact64, graze::exact::Method::filtered));
  }
}
void bookkeeping_add(benchmark::State& st) {
  const auto& j = judged();
  const auto& cs = cases_of("sphere/uniform");
  graze::RoutineStats stats;
  stats.keep_case_json = false;  // as a campaign's chunk keeps them
  std::uint64_t i = 0;
  for (auto _ : st) {
    const std::size_t k = i & 1023;
    stats.add(i++, cs[k], j.results[k].per_routine[0].outcome, j.results[k].exact64, *j.routine);
  }
  benchmark::DoNotOptimize(stats.cases);
}
BENCHMARK(bookkeeping_judge);
BENCHMARK(bookkeeping_add);

BENCHMARK_CAPTURE(family_oracle, implicit_torus_uniform, "implicit/torus-uniform");
BENCHMARK_CAPTURE(implicit_cgal_solve, torus_uniform, "implicit/torus-uniform");
BENCHMARK_CAPTURE(family_oracle, implicit_torus_silhouette, "implicit/torus-silhouette");
BENCHMARK_CAPTURE(implicit_cgal_solve, torus_silhouette, "implicit/torus-silhouette");
BENCHMARK_CAPTURE(family_oracle, implicit_superellipsoid, "implicit/superellipsoid-uniform");
BENCHMARK_CAPTURE(implicit_cgal_solve, superellipsoid, "implicit/superellipsoid-uniform");
BENCHMARK_CAPTURE(family_routine, implicit_closed_form_f64, "implicit/torus-uniform", "implicit/closed-form/f64");
BENCHMARK_CAPTURE(family_routine, implicit_newton_f64, "implicit/torus-uniform", "implicit/newton/f64");
BENCHMARK_CAPTURE(family_routine, implicit_bisection64_f64, "implicit/torus-uniform", "implicit/bisection-64/f64");
BENCHMARK_CAPTURE(family_routine, implicit_interval_f64, "implicit/torus-uniform", "implicit/interval/f64");

}  // namespace

BENCHMARK_MAIN();

// Plugin routines (include/graze/plugin.h), per case: in process (a direct
// call, with the floating-point environment checked around it) against out
// of process (a worker process fed a batch of 5000 cases, as the runner
// does), for a fast routine (the example's textbook sphere, ~5 ns) and a
// slow one (its Moller-Trumbore mesh over 2-128 triangles).
namespace {

const graze::Routine& plugin_routine(const char* name, bool in_process) {
  static bool loaded = false;
  if (!loaded) {
    graze::plugins::set_worker_command({GRAZE_BINARY, "__worker"});
    graze::plugins::Options in, out;
    in.in_process = true;
    in.prefix = "inproc";
    out.prefix = "worker";
    graze::plugins::load(GRAZE_EXAMPLE_PLUGIN, in);
    graze::plugins::load(GRAZE_EXAMPLE_PLUGIN, out);
    loaded = true;
  }
  const std::string full = std::string(name).replace(std::string(name).find('*'), 1, in_process ? "inproc" : "worker");
  return *graze::find_routine(full);
}

void plugin_in_process(benchmark::State& st, const char* gen, const char* routine) {
  const auto& cs = cases_of(gen);
  const graze::Routine& r = plugin_routine(routine, true);
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(r.run(cs[i++ & 1023]));
}

void plugin_out_of_process(benchmark::State& st, const char* gen, const char* routine) {
  const auto& cs = cases_of(gen);
  const graze::Routine& r = plugin_routine(routine, false);
  std::vector<const graze::Case*> batch;
  for (int k = 0; k < 5000; ++k) batch.push_back(&cs[k & 1023]);
  for (auto _ : st) benchmark::DoNotOptimize(r.run_batch(batch));
  st.SetItemsProcessed(st.iterations() * 5000);
}

BENCHMARK_CAPTURE(plugin_in_process, sphere_fast, "sphere/uniform", "sphere/*.textbook/f64");
BENCHMARK_CAPTURE(plugin_out_of_process, sphere_fast, "sphere/uniform", "sphere/*.textbook/f64")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(plugin_in_process, mesh_slow, "mesh/seams", "mesh/*.mt/f64");
BENCHMARK_CAPTURE(plugin_out_of_process, mesh_slow, "mesh/seams", "mesh/*.mt/f64")->Unit(benchmark::kMillisecond);

}  // namespace
