// Tests of the Voronoi packing (packing.h). Every property is checked against an independent
// computation (brute-force nearest seeds, shoelace areas, pairwise overlaps), not stored values.

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cosmic/micro/overlap.h>
#include <cosmic/micro/packing.h>
#include <cosmic/micro/polygon.h>
#include <cstdio>
#include <cstring>
#include <gtest/gtest.h>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

using namespace cosmic::micro;

namespace {

PackingParameters params(double w, double h, int n, double disorder, std::uint64_t seed) {
  PackingParameters p;
  p.width = w;
  p.height = h;
  p.target_grains = n;
  p.disorder = disorder;
  p.seed = seed;
  return p;
}

PolygonView cell_view(const Packing& pk, int g) {
  return {pk.cell(g), pk.cell_size(g)};
}

double cell_area(const Packing& pk, int g) {
  return signed_area(cell_view(pk, g));
}

/// True if some vertex of cell g lies on a side of the box.
bool touches_box(const Packing& pk, int g, double w, double h) {
  for (int i = 0; i < pk.cell_size(g); ++i) {
    const Vec2& x = pk.cell(g)[i];
    if (x.x() == 0.0 || x.x() == w || x.y() == 0.0 || x.y() == h)
      return true;
  }
  return false;
}

/// Smallest signed distance of x to the edge lines of convex CCW polygon p (positive inside).
double inside_distance(PolygonView p, const Vec2& x) {
  double d = 1e300;
  for (int i = 0; i < p.n; ++i) {
    const Vec2& a = p.v[i];
    const Vec2& b = p.v[(i + 1) % p.n];
    d = std::min(d, cross(b - a, x - a) / (b - a).norm());
  }
  return d;
}

/// Coefficient of variation of the areas of the cells whose seed is at least `gap` from the box.
double interior_area_cv(const Packing& pk, double w, double h, double gap) {
  std::vector<double> areas;
  for (int g = 0; g < pk.size(); ++g) {
    const Vec2& s = pk.seeds[g];
    if (s.x() > gap && s.x() < w - gap && s.y() > gap && s.y() < h - gap)
      areas.push_back(cell_area(pk, g));
  }
  double mean = 0.0;
  for (double a : areas)
    mean += a;
  mean /= areas.size();
  double var = 0.0;
  for (double a : areas)
    var += (a - mean) * (a - mean);
  var /= areas.size();
  return std::sqrt(var) / mean;
}

} // namespace

TEST(Packing, CellsAreConvexCcwInsideTheBoxWithBoundedVertexCount) {
  for (double disorder : {0.0, 0.4, 1.0})
    for (std::uint64_t seed : {1u, 2u}) {
      const double w = 1.0, h = 2.0;
      const Packing pk = voronoi_packing(params(w, h, 600, disorder, seed));
      ASSERT_EQ(pk.offset.size(), pk.seeds.size() + 1);
      ASSERT_EQ(pk.offset.back(), static_cast<int>(pk.vertices.size()));
      for (int g = 0; g < pk.size(); ++g) {
        EXPECT_TRUE(is_convex_ccw(cell_view(pk, g))) << "cell " << g << " disorder " << disorder;
        EXPECT_LE(pk.cell_size(g), max_polygon_vertices);
        for (int i = 0; i < pk.cell_size(g); ++i) {
          const Vec2& x = pk.cell(g)[i];
          EXPECT_TRUE(x.x() >= 0.0 && x.x() <= w && x.y() >= 0.0 && x.y() <= h);
        }
      }
    }
}

TEST(Packing, AreasSumToTheBoxAndSidesAreCoveredExactly) {
  for (double disorder : {0.0, 0.5, 1.0}) {
    const double w = 0.7, h = 1.9;
    const Packing pk = voronoi_packing(params(w, h, 2500, disorder, 7));
    // Long double accumulation: with N equal terms the rounding of a plain double sum grows
    // like N eps (2e-12 for 1e5 cells) and would mask the tiling error being tested.
    long double total = 0.0;
    // Lengths of the cell edges lying on each side (x = 0, x = w, y = 0, y = h).
    double side[4] = {0, 0, 0, 0};
    for (int g = 0; g < pk.size(); ++g) {
      total += cell_area(pk, g);
      const int m = pk.cell_size(g);
      for (int i = 0; i < m; ++i) {
        const Vec2& a = pk.cell(g)[i];
        const Vec2& b = pk.cell(g)[(i + 1) % m];
        const double len = (b - a).norm();
        if (a.x() == 0.0 && b.x() == 0.0)
          side[0] += len;
        if (a.x() == w && b.x() == w)
          side[1] += len;
        if (a.y() == 0.0 && b.y() == 0.0)
          side[2] += len;
        if (a.y() == h && b.y() == h)
          side[3] += len;
      }
    }
    EXPECT_NEAR(static_cast<double>(total), w * h, 1e-12 * w * h) << "disorder " << disorder;
    EXPECT_NEAR(side[0], h, 1e-12 * h);
    EXPECT_NEAR(side[1], h, 1e-12 * h);
    EXPECT_NEAR(side[2], w, 1e-12 * w);
    EXPECT_NEAR(side[3], w, 1e-12 * w);
  }
}

TEST(Packing, CellsDoNotOverlap) {
  for (double disorder : {0.0, 0.7, 1.0}) {
    const double w = 1.0, h = 1.0;
    const Packing pk = voronoi_packing(params(w, h, 800, disorder, 11));
    const int n = pk.size();
    const double mean_area = w * h / n;
    // Bounding boxes, then the exact overlap kernel on every pair whose boxes meet.
    std::vector<Eigen::AlignedBox2d> box(n);
    for (int g = 0; g < n; ++g)
      for (int i = 0; i < pk.cell_size(g); ++i)
        box[g].extend(pk.cell(g)[i]);
    int pairs = 0;
    double worst = 0.0;
    for (int g = 0; g < n; ++g)
      for (int k = g + 1; k < n; ++k) {
        if (!box[g].intersects(box[k]))
          continue;
        ++pairs;
        Overlap o;
        if (convex_overlap(cell_view(pk, g), cell_view(pk, k), pk.seeds[k] - pk.seeds[g], o))
          worst = std::max(worst, o.area);
      }
    EXPECT_GT(pairs, 2 * n); // the neighbours were really tested
    EXPECT_LT(worst, 1e-10 * mean_area) << "disorder " << disorder;
  }
}

TEST(Packing, CellsAreTheVoronoiCellsOfTheSeeds) {
  // Every point of the box belongs to the cell of its nearest seed (brute force).
  const double w = 1.3, h = 0.8;
  for (double disorder : {0.0, 0.6, 1.0}) {
    const Packing pk = voronoi_packing(params(w, h, 300, disorder, 5));
    std::mt19937_64 rng(99);
    auto u01 = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
    const double tol = 1e-12 * pk.spacing;
    for (int t = 0; t < 20000; ++t) {
      Vec2 x(w * u01(), h * u01());
      if (t % 4 == 0)
        x.x() = (t % 8 == 0) ? 0.0 : w; // on the sides, where the mirror trick matters
      else if (t % 4 == 1)
        x.y() = (t % 8 == 1) ? 0.0 : h;
      int best = 0;
      for (int g = 1; g < pk.size(); ++g)
        if ((pk.seeds[g] - x).squaredNorm() < (pk.seeds[best] - x).squaredNorm())
          best = g;
      ASSERT_GT(inside_distance(cell_view(pk, best), x), -tol)
          << "point " << x.transpose() << " nearest seed " << best;
    }
    for (const Vec2 corner : {Vec2(0, 0), Vec2(w, 0), Vec2(w, h), Vec2(0, h)}) {
      int best = 0;
      for (int g = 1; g < pk.size(); ++g)
        if ((pk.seeds[g] - corner).squaredNorm() < (pk.seeds[best] - corner).squaredNorm())
          best = g;
      bool is_vertex = false;
      for (int i = 0; i < pk.cell_size(best); ++i)
        is_vertex |= pk.cell(best)[i] == corner;
      EXPECT_TRUE(is_vertex) << "box corner " << corner.transpose();
    }
  }
}

TEST(Packing, EachSeedIsInsideItsCell) {
  for (double disorder : {0.0, 0.5, 1.0}) {
    const Packing pk = voronoi_packing(params(2.0, 1.0, 1000, disorder, 3));
    for (int g = 0; g < pk.size(); ++g)
      EXPECT_GT(inside_distance(cell_view(pk, g), pk.seeds[g]), 0.0) << "cell " << g;
  }
}

TEST(Packing, SameSeedSamePackingDifferentSeedDifferentPacking) {
  const Packing a = voronoi_packing(params(1.0, 2.0, 500, 0.8, 42));
  const Packing b = voronoi_packing(params(1.0, 2.0, 500, 0.8, 42));
  const Packing c = voronoi_packing(params(1.0, 2.0, 500, 0.8, 43));
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  EXPECT_EQ(a.offset, b.offset);
  // Bitwise identity (operator== on doubles would also accept -0 == +0).
  EXPECT_EQ(0, std::memcmp(a.vertices.data(), b.vertices.data(), a.vertices.size() * sizeof(Vec2)));
  EXPECT_EQ(0, std::memcmp(a.seeds.data(), b.seeds.data(), a.seeds.size() * sizeof(Vec2)));
  ASSERT_EQ(a.seeds.size(), c.seeds.size());
  int differing = 0;
  for (std::size_t g = 0; g < a.seeds.size(); ++g)
    differing += a.seeds[g] != c.seeds[g];
  EXPECT_GT(differing, static_cast<int>(a.seeds.size()) * 9 / 10);
  EXPECT_NE(a.vertices, c.vertices);
}

TEST(Packing, ZeroDisorderGivesRegularHexagonsInside) {
  const double w = 1.0, h = 2.0;
  const Packing pk = voronoi_packing(params(w, h, 2500, 0.0, 1));
  // Lattice spacing measured from the seeds: the smallest seed distance.
  double a2 = 1e300;
  for (int g = 0; g < pk.size(); ++g)
    for (int k = g + 1; k < pk.size(); ++k)
      a2 = std::min(a2, (pk.seeds[g] - pk.seeds[k]).squaredNorm());
  const double a = std::sqrt(a2);
  const double side = a / std::sqrt(3.0);            // hexagon side = circumradius
  const double hex_area = 0.5 * std::sqrt(3.0) * a2; // = (3 sqrt 3 / 2) side^2
  int interior = 0;
  for (int g = 0; g < pk.size(); ++g) {
    if (touches_box(pk, g, w, h))
      continue;
    ++interior;
    ASSERT_EQ(pk.cell_size(g), 6) << "cell " << g;
    for (int i = 0; i < 6; ++i) {
      const Vec2& x = pk.cell(g)[i];
      EXPECT_NEAR((pk.cell(g)[(i + 1) % 6] - x).norm(), side, 1e-9 * side);
      EXPECT_NEAR((x - pk.seeds[g]).norm(), side, 1e-9 * side);
    }
    EXPECT_NEAR(cell_area(pk, g), hex_area, 1e-9 * hex_area);
  }
  EXPECT_GT(interior, pk.size() * 8 / 10);
}

TEST(Packing, DisorderWidensTheSizeDistribution) {
  const double w = 1.0, h = 2.0;
  double previous = -1.0;
  for (double disorder : {0.0, 0.3, 0.6, 0.9}) {
    // Average over a few seeds so that the ordering is not a sampling accident.
    double cv = 0.0;
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      const Packing pk = voronoi_packing(params(w, h, 2500, disorder, seed));
      cv += interior_area_cv(pk, w, h, 2.0 * pk.spacing) / 3.0;
    }
    std::printf(
        "[ cv       ] disorder %.1f: coefficient of variation of interior cell areas %.4f\n",
        disorder, cv);
    if (disorder == 0.0)
      EXPECT_LT(cv, 1e-9);
    EXPECT_GT(cv, previous) << "disorder " << disorder;
    previous = cv;
  }
}

TEST(Packing, GrainCountIsCloseToTheTarget) {
  for (int n : {100, 500, 2500, 10000})
    for (double aspect : {0.5, 1.0, 2.0, 3.0}) {
      const Packing pk = voronoi_packing(params(1.0, aspect, n, 0.5, 1));
      // Whole rows of about sqrt(n) seeds: the granularity is ~1/sqrt(n), hence a looser bound
      // for small targets.
      const double count_tol = n < 500 ? 0.06 : 0.03;
      EXPECT_NEAR(pk.size(), n, count_tol * n) << "target " << n << " aspect " << aspect;
      int nx = 0, ny = 0;
      packing_lattice_size(params(1.0, aspect, n, 0.5, 1), nx, ny);
      EXPECT_EQ(nx * ny, pk.size());
      // Near-isotropic: the row and column spacings that would fill the box agree within 10 %.
      const double ax = 1.0 / nx, ay = aspect / (ny * 0.5 * std::sqrt(3.0));
      EXPECT_LT(std::abs(std::log(ax / ay)), n < 500 ? 0.2 : 0.1)
          << "target " << n << " aspect " << aspect;
    }
  // A small REV-sized sample still comes out close.
  const Packing small = voronoi_packing(params(1.0, 1.0, 20, 0.5, 1));
  EXPECT_NEAR(small.size(), 20, 2);
}

TEST(Packing, BadParametersAreRefusedNamingTheField) {
  auto message = [](const PackingParameters& p) -> std::string {
    try {
      voronoi_packing(p);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no exception";
  };
  const PackingParameters good = params(1.0, 1.0, 100, 0.5, 1);
  PackingParameters p = good;
  p.width = 0.0;
  EXPECT_NE(message(p).find("width"), std::string::npos) << message(p);
  p = good;
  p.width = -1.0;
  EXPECT_NE(message(p).find("width"), std::string::npos) << message(p);
  p = good;
  p.height = -2.0;
  EXPECT_NE(message(p).find("height"), std::string::npos) << message(p);
  p = good;
  p.height = std::nan("");
  EXPECT_NE(message(p).find("height"), std::string::npos) << message(p);
  p = good;
  p.target_grains = 0;
  EXPECT_NE(message(p).find("target_grains"), std::string::npos) << message(p);
  p = good;
  p.target_grains = -5;
  EXPECT_NE(message(p).find("target_grains"), std::string::npos) << message(p);
  p = good;
  p.disorder = -0.1;
  EXPECT_NE(message(p).find("disorder"), std::string::npos) << message(p);
  p = good;
  p.disorder = 1.5;
  EXPECT_NE(message(p).find("disorder"), std::string::npos) << message(p);
  p = good;
  p.disorder = std::nan("");
  EXPECT_NE(message(p).find("disorder"), std::string::npos) << message(p);
  EXPECT_NO_THROW(voronoi_packing(good));
  p = good;
  p.disorder = 1.0;
  EXPECT_NO_THROW(voronoi_packing(p));
}

TEST(Packing, TimingFor2500Grains) {
  const PackingParameters p = params(1.0, 2.0, 2500, 0.5, 1);
  voronoi_packing(p); // warm up
  const int repeats = 10;
  const auto t0 = std::chrono::steady_clock::now();
  int cells = 0;
  for (int r = 0; r < repeats; ++r)
    cells += voronoi_packing(p).size();
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() /
      repeats;
  std::printf("[ timing   ] voronoi_packing, %d cells: %.2f ms\n", cells / repeats, ms);
  EXPECT_LT(ms, 500.0); // generous: a regression guard, not a benchmark
}
