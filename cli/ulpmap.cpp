// cli/ulpmap.cpp — `graze ulpmap` (cli/ulpmap.hpp).
//
// Grid point (i, j) is the case with its two stepped inputs moved i − N/2
// and j − N/2 steps of one ulp of the routine's grid type (nextafter: the
// adjacent numbers, not a multiple of an ulp, so that a binade's edge is
// crossed as the numbers do), evaluated as a campaign evaluates a case: the
// exact oracle, then each routine judged. Plugin routines are asked for the
// whole grid in one batch (one round trip), as a campaign asks for a chunk.
#include "cli/ulpmap.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <ostream>
#include <thread>

#include "cli/image.hpp"
#include "src/case_fields.hpp"
#include "src/evaluate.hpp"
#include "src/families/point_in_polygon.hpp"
#include "src/families/scene.hpp"

namespace graze {

using nlohmann::json;

namespace {

constexpr int kMaxSize = 1024;

bool is_point_in_polygon(const Case& c) { return c.family == &PointInPolygonCase::family(); }

// The stepped input `axis` of case c.
double& coordinate(Case& c, int axis) {
  if (is_point_in_polygon(c)) return c.as<PointInPolygonCase>().point[static_cast<std::size_t>(axis)];
  return c.family->ray(c)->o[static_cast<std::size_t>(axis)];
}

// x moved k adjacent numbers of type T (x first rounded to T).
template <class T> double stepped(double x, int k) {
  T v = static_cast<T>(x);
  const T towards = k < 0 ? -std::numeric_limits<T>::infinity() : std::numeric_limits<T>::infinity();
  for (int n = 0; n < std::abs(k); ++n) v = std::nextafter(v, towards);
  return static_cast<double>(v);
}

// What a grid point shows in one routine's map.
enum class Cell { correct, boundary, false_hit, false_miss, wrong_boundary, fault, invalid };
constexpr const char* kCellNames[] = {"correct", "boundary", "false_hit", "false_miss", "wrong_boundary", "fault", "invalid"};
Cell cell_of(const Outcome& o) {
  if (o.cls == Outcome::faulted) return Cell::fault;
  if (o.cls == Outcome::invalid) return Cell::invalid;
  if (o.cls == Outcome::boundary) return Cell::boundary;
  if (o.false_hit) return Cell::false_hit;
  if (o.false_miss) return Cell::false_miss;
  if (o.misclassified()) return Cell::wrong_boundary;  // a boundary said off it, or not said on it
  return Cell::correct;
}
Rgb cell_colour(Cell c) {
  switch (c) {
    case Cell::false_hit: return palette::kFalseHit;
    case Cell::false_miss: return palette::kFalseMiss;
    case Cell::wrong_boundary: return palette::kWrongOther;
    case Cell::fault: return palette::kFault;
    case Cell::invalid: return palette::kInvalid;
    case Cell::boundary: return palette::kNotJudged;
    case Cell::correct: break;
  }
  return {};
}
// An answer's colour (the exact one's or a routine's): inside or hit blue,
// outside or miss dark, on the boundary white.
constexpr Rgb kInside{0, 114, 178}, kOutside{40, 40, 52}, kOn = kWhite, kNoAnswer = palette::kInvalid;

// One routine's map: its grid type's exact colours and its own.
struct Map {
  const Routine* r = nullptr;
  std::vector<Rgb> exact, answer;
  std::vector<Cell> cells;
};

}  // namespace

UlpmapAxes ulpmap_axes(const Case& c) {
  if (is_point_in_polygon(c)) return {0, 1, "x", "y"};
  if (c.family == &SceneCase::family())
    throw UlpmapError("a scene is drawn by 'graze render'; map one of its objects instead");
  const Ray* r = c.family->ray(c);
  if (!r) throw UlpmapError("the " + std::string(c.family->name()) + " family has no point or ray origin to step");
  // The two axes the direction has least of: the origin moves across the
  // ray, in the plane it crosses.
  int axes[3] = {0, 1, 2};
  std::stable_sort(axes, axes + 3, [&](int p, int q) { return std::fabs(r->d[p]) < std::fabs(r->d[q]); });
  const int a = std::min(axes[0], axes[1]), b = std::max(axes[0], axes[1]);
  static const char* names[] = {"o.x", "o.y", "o.z"};
  return {a, b, names[a], names[b]};
}

json ulpmap(const Case& c, const std::string& id, const std::vector<const Routine*>& all, const UlpmapOptions& opt,
            std::ostream& log) {
  if (opt.size < 2 || opt.size > kMaxSize)
    throw UlpmapError("--size " + std::to_string(opt.size) + ": expected 2 to " + std::to_string(kMaxSize));
  const UlpmapAxes ax = ulpmap_axes(c);
  if (std::string e = validate(c); !e.empty()) throw UlpmapError("the case is not valid: " + e);
  std::vector<const Routine*> rs;
  for (const Routine* r : all)
    if (r->family == c.family) rs.push_back(r);
  if (rs.empty()) throw UlpmapError("--routines: no routine of the case's family (" + std::string(c.family->name()) + ")");
  std::error_code ec;
  std::filesystem::create_directories(opt.png_dir, ec);
  if (ec) throw UlpmapError("cannot make '" + opt.png_dir + "': " + ec.message());

  const int N = opt.size, half = N / 2;
  const double a0 = coordinate(const_cast<Case&>(c), ax.a), b0 = coordinate(const_cast<Case&>(c), ax.b);
  std::vector<Map> maps(rs.size());
  const unsigned threads = opt.threads ? opt.threads : std::max(1u, std::thread::hardware_concurrency());
  // One pass per grid type: the f32 routines' floats, the others' doubles.
  for (const bool f32 : {true, false}) {
    std::vector<std::size_t> mine;
    for (std::size_t k = 0; k < rs.size(); ++k)
      if ((rs[k]->type == Scalar::f32) == f32) mine.push_back(k);
    if (mine.empty()) continue;
    std::vector<double> as(N), bs(N);
    for (int i = 0; i < N; ++i) {
      as[i] = f32 ? stepped<float>(a0, i - half) : stepped<double>(a0, i - half);
      bs[i] = f32 ? stepped<float>(b0, i - half) : stepped<double>(b0, i - half);
    }
    // The grid's cases: row j (b from its top, larger first) and column i.
    std::vector<Case> grid(static_cast<std::size_t>(N) * N, c);
    for (int j = 0; j < N; ++j)
      for (int i = 0; i < N; ++i) {
        Case& g = grid[static_cast<std::size_t>(j) * N + i];
        coordinate(g, ax.a) = as[i];
        coordinate(g, ax.b) = bs[N - 1 - j];
      }
    // Plugin routines: the grid in one batch (an f32 routine is sent only
    // the cases that survive rounding to float; evaluate_case counts the
    // rest invalid).
    std::vector<std::vector<Answer>> batch(rs.size());
    for (std::size_t k : mine) {
      if (!rs[k]->run_batch) continue;
      std::vector<const Case*> sent;
      std::vector<std::size_t> slot(grid.size(), static_cast<std::size_t>(-1));
      for (std::size_t p = 0; p < grid.size(); ++p)
        if (!f32 || validate(rounded_to_float(grid[p])).empty()) slot[p] = sent.size(), sent.push_back(&grid[p]);
      BatchAnswers got = rs[k]->run_batch(sent);
      batch[k].resize(grid.size());
      for (std::size_t p = 0; p < grid.size(); ++p)
        if (slot[p] != static_cast<std::size_t>(-1) && slot[p] < got.answers.size()) batch[k][p] = std::move(got.answers[slot[p]]);
        else batch[k][p].applicable = false;
    }
    std::vector<const Routine*> group;
    for (std::size_t k : mine) {
      group.push_back(rs[k]);
      maps[k].r = rs[k];
      maps[k].exact.resize(grid.size());
      maps[k].answer.resize(grid.size());
      maps[k].cells.resize(grid.size());
    }
    for_each_parallel(grid.size(), threads, [&](std::size_t p) {
      std::vector<const Answer*> given(group.size(), nullptr);
      for (std::size_t q = 0; q < mine.size(); ++q) given[q] = batch[mine[q]].empty() ? nullptr : &batch[mine[q]][p];
      const CaseResult cr = evaluate_case(grid[p], group, opt.method, &given);
      const ExactAnswer& e = f32 && cr.f32_computed ? cr.exact32 : cr.exact64;
      const bool e_valid = f32 ? cr.f32_valid && e.valid : e.valid;
      const Rgb exact = !e_valid ? kNoAnswer : e.boundary ? kOn : (e.has_t || e.verdict == "inside") ? kInside : kOutside;
      for (std::size_t q = 0; q < mine.size(); ++q) {
        const auto& pr = cr.per_routine[q];
        Map& m = maps[mine[q]];
        m.exact[p] = exact;
        m.cells[p] = cell_of(pr.outcome);
        m.answer[p] = pr.outcome.cls == Outcome::faulted ? kWhite
                      : !pr.answer.applicable || pr.outcome.cls == Outcome::invalid ? kNoAnswer
                      : pr.answer.on_boundary ? kOn
                      : pr.answer.hit ? kInside
                                      : kOutside;
      }
    }, "graze ulpmap: ");
  }

  // The images: three panels of N × N cells, each cell s × s pixels.
  const int s = std::max(1, 256 / N), side = N * s, gap = 8, band = 64;
  json out = {{"schema", "graze.ulpmap/1"},
              {"case", id},
              {"family", std::string(c.family->name())},
              {"size", N},
              {"axes", json::array({{{"name", ax.name_a}, {"center", hex(a0)}},
                                    {{"name", ax.name_b}, {"center", hex(b0)}}})},
              {"routines", json::array()}};
  for (const Map& m : maps) {
    const Routine& r = *m.r;
    Image im(3 * side + 4 * gap, side + 2 * gap + band);
    long counts[std::size(kCellNames)] = {0};
    for (int j = 0; j < N; ++j)
      for (int i = 0; i < N; ++i) {
        const std::size_t p = static_cast<std::size_t>(j) * N + i;
        ++counts[static_cast<int>(m.cells[p])];
        const Cell cl = m.cells[p];
        im.rect(gap + i * s, gap + j * s, s, s, m.exact[p]);
        im.rect(2 * gap + side + i * s, gap + j * s, s, s, m.answer[p]);
        im.rect(3 * gap + 2 * side + i * s, gap + j * s, s, s, cl == Cell::correct ? grey(m.exact[p], 0.45) : cell_colour(cl));
      }
    // The case itself: ticks at its row and column on each panel's edges.
    for (int q = 0; q < 3; ++q) {
      const int x0 = gap + q * (side + gap);
      im.rect(x0 + half * s, gap - 4, s, 3, kWhite);
      im.rect(x0 + half * s, gap + side + 1, s, 3, kWhite);
      im.rect(x0 - 4, gap + (N - 1 - half) * s, 3, s, kWhite);
      im.rect(x0 + side + 1, gap + (N - 1 - half) * s, 3, s, kWhite);
    }
    const int ly = side + 2 * gap;
    const Rgb dim{200, 200, 200};
    im.text(gap, ly, r.name, kWhite);
    im.text(gap, ly + 14, id, dim);
    const std::string grid_type = r.type == Scalar::f32 ? "f32" : "f64";
    im.text(gap, ly + 28,
            ax.name_a + " (right) and " + ax.name_b + " (up): " + std::to_string(N) + " adjacent " + grid_type +
                " numbers each",
            dim);
    int x = gap;
    for (const auto& [label, colour] : std::vector<std::pair<std::string, Rgb>>{
             {"inside/hit", kInside}, {"boundary", kOn}, {"false hit", cell_colour(Cell::false_hit)},
             {"false miss", cell_colour(Cell::false_miss)}, {"wrong boundary", cell_colour(Cell::wrong_boundary)},
             {"not judged", cell_colour(Cell::boundary)}}) {
      im.rect(x, ly + 44, 10, 10, colour);
      x = im.text(x + 14, ly + 44, label, dim) + 10;
    }
    const std::string file = file_part(id) + "__" + file_part(r.name) + ".png";
    if (auto e = write_png(im, (std::filesystem::path(opt.png_dir) / file).string()); !e.empty()) throw UlpmapError(e);
    json jr = {{"routine", r.name}, {"png", file}, {"grid", grid_type}};
    for (std::size_t k = 0; k < std::size(kCellNames); ++k) jr["pixels"][kCellNames[k]] = counts[k];
    out["routines"].push_back(jr);
    log << "  " << r.name << ": " << counts[static_cast<int>(Cell::false_hit)] << " false hits, "
        << counts[static_cast<int>(Cell::false_miss)] << " false misses, "
        << counts[static_cast<int>(Cell::wrong_boundary)] << " wrong boundaries, "
        << counts[static_cast<int>(Cell::boundary)] << " not judged of " << N * N << " -> " << file << "\n";
  }
  return out;
}

}  // namespace graze
