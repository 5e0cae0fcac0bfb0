// The force loop's overlap path (precomputed normals and bounding circles) agrees with the plain
// polygon path that the CGAL comparison checks.
#include "shapes.h"

#include <cosmic/micro/overlap.h>
#include <cosmic/micro/polygon.h>
#include <gtest/gtest.h>

using namespace cosmic::micro;

TEST(OverlapPaths, ShapeFormEqualsPolygonForm) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int touching = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const auto a = test::random_convex(rng, Vec2(0, 0), 1.0);
    const auto b = test::random_convex(rng, Vec2(1.5 * u(rng), 1.5 * u(rng)), 1.0);
    Vec2 na[max_polygon_vertices], nb[max_polygon_vertices];
    edge_normals(view(a), na);
    edge_normals(view(b), nb);
    const Vec2 ca = centroid(view(a)), cb = centroid(view(b));
    const ConvexShape sa{a.data(), na, static_cast<int>(a.size()), ca,
                         circumradius(view(a), ca) * (1 + 1e-12)};
    const ConvexShape sb{b.data(), nb, static_cast<int>(b.size()), cb,
                         circumradius(view(b), cb) * (1 + 1e-12)};
    Overlap o1, o2;
    const bool t1 = convex_overlap(view(a), view(b), cb - ca, o1);
    const bool t2 = convex_overlap(sa, sb, cb - ca, o2);
    ASSERT_EQ(t1, t2) << "trial " << trial;
    if (!t1)
      continue;
    ++touching;
    EXPECT_NEAR(o1.area, o2.area, 1e-13);
    EXPECT_NEAR((o1.centroid - o2.centroid).norm(), 0.0, 1e-12);
    EXPECT_NEAR((o1.normal - o2.normal).norm(), 0.0, 1e-9);
  }
  EXPECT_GT(touching, 500);
}
