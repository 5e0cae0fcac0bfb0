#include <cosmic/micro/polygon.h>
#include <gtest/gtest.h>

using namespace cosmic::micro;

TEST(Polygon, UnitSquareProperties) {
  const std::vector<Vec2> sq{{0, 0}, {2, 0}, {2, 1}, {0, 1}};
  EXPECT_DOUBLE_EQ(signed_area(view(sq)), 2.0);
  EXPECT_NEAR((centroid(view(sq)) - Vec2(1.0, 0.5)).norm(), 0.0, 1e-15);
  // J = b h (b^2 + h^2) / 12 for a rectangle.
  EXPECT_NEAR(polar_moment_about_centroid(view(sq)), 2.0 * (4.0 + 1.0) / 12.0, 1e-14);
  EXPECT_TRUE(is_convex_ccw(view(sq)));
  const std::vector<Vec2> cw{{0, 0}, {0, 1}, {2, 1}, {2, 0}};
  EXPECT_FALSE(is_convex_ccw(view(cw)));
}
