#pragma once
/// @file synthetic_snapshot.h
/// Hand-made contact-network snapshots for the output tests (no DEM involved).

#include <cmath>
#include <cosmic/micro/snapshot.h>
#include <cstdint>
#include <random>

namespace cosmic::test {

using cosmic::micro::ContactNetworkSnapshot;
using cosmic::micro::SnapshotContact;
using cosmic::micro::Vec2;

/// Appends a regular n-gon of circumradius r about c, turned by angle a, as the next grain.
inline void add_ngon(ContactNetworkSnapshot& s, const Vec2& c, double r, int n, double a) {
  if (s.vertex_offset.empty())
    s.vertex_offset.push_back(0);
  s.centre.push_back(c);
  for (int k = 0; k < n; ++k) {
    const double t = a + 2 * M_PI * k / n;
    s.vertices.push_back(c + r * Vec2(std::cos(t), std::sin(t)));
  }
  s.vertex_offset.push_back(static_cast<std::int32_t>(s.vertices.size()));
}

inline SnapshotContact make_contact(int i, int j, const Vec2& point, const Vec2& normal, double f,
                                    double area) {
  SnapshotContact c;
  c.i = i;
  c.j = j;
  c.point = point;
  c.normal = normal.normalized();
  c.force = f * c.normal;
  c.overlap_area = area;
  return c;
}

/// Three grains (square, triangle, pentagon), two grain contacts and two wall contacts,
/// with awkward values (negative zero, a subnormal, 1/3) to test bit-exactness.
inline ContactNetworkSnapshot small_snapshot() {
  ContactNetworkSnapshot s;
  s.run_id = 0x0123456789ABCDEFull;
  s.step = 123456789012LL;
  s.time = 1.0 / 3.0;
  s.wall_position[0] = -0.0;
  s.wall_position[1] = 3.0;
  s.wall_position[2] = -1e-300;
  s.wall_position[3] = 2.0;
  add_ngon(s, {0.5, 0.5}, 0.5 * std::sqrt(2.0), 4, M_PI / 4);
  add_ngon(s, {1.5, 0.5}, 0.55, 3, 0.1);
  add_ngon(s, {1.0, 1.4}, 0.5, 5, -0.3);
  s.rotation = {0.0, -1.25, 4.9e-324};
  s.velocity = {{1e-3, -2e-3}, {0.0, -0.0}, {7.0, 8.0}};
  s.angular_velocity = {0.5, -0.25, 1.0 / 7.0};
  s.contacts.push_back(make_contact(0, 1, {1.0, 0.5}, {1, 0}, 10.0, 1e-4));
  s.contacts.push_back(make_contact(2, 0, {0.75, 1.0}, {-0.3, -1}, 2.5, 3e-5));
  s.contacts.push_back(make_contact(0, -1, {0.0, 0.5}, {-1, 0}, 4.0, 2e-5));     // left wall
  s.contacts.push_back(make_contact(1, -3, {1.5, 0.0}, {0, -1}, 1.0 / 3, 1e-6)); // bottom
  s.contacts[1].force += Vec2(0.01, -0.02); // a tangential part
  return s;
}

/// A biaxial-sized network: nx * ny hexagons on a grid with contacts to the right, upper and
/// upper-right neighbours (about 3 per grain) and wall contacts on all four sides.
inline ContactNetworkSnapshot grid_snapshot(int nx, int ny, std::uint32_t seed = 1) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ContactNetworkSnapshot s;
  s.run_id = 42;
  s.step = 1000;
  s.time = 0.5;
  const double d = 1e-3;
  s.wall_position[0] = 0;
  s.wall_position[1] = nx * d;
  s.wall_position[2] = 0;
  s.wall_position[3] = ny * d;
  auto id = [nx](int x, int y) { return y * nx + x; };
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      const Vec2 c((x + 0.5) * d, (y + 0.5) * d);
      const double a = 0.3 * u(gen);
      add_ngon(s, c, 0.55 * d, 6, a);
      s.rotation.push_back(a + 0.05 * u(gen) * (std::abs(x - y) < 4 ? 10 : 1));
      s.velocity.push_back(Vec2(u(gen), u(gen)) * 1e-3);
      s.angular_velocity.push_back(u(gen));
    }
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      const int i = id(x, y);
      const Vec2 c = s.centre[i];
      auto link = [&](int j) {
        const Vec2 n = s.centre[j] - c;
        s.contacts.push_back(make_contact(i, j, c + 0.5 * n, n, 1 + u(gen), 1e-9 * (1.5 + u(gen))));
      };
      if (x + 1 < nx)
        link(id(x + 1, y));
      if (y + 1 < ny)
        link(id(x, y + 1));
      if (x + 1 < nx && y + 1 < ny)
        link(id(x + 1, y + 1));
      auto wall = [&](int w, const Vec2& n) {
        s.contacts.push_back(make_contact(i, -1 - w, c + 0.5 * d * n, n, 2.0, 1e-9));
      };
      if (x == 0)
        wall(0, {-1, 0});
      if (x + 1 == nx)
        wall(1, {1, 0});
      if (y == 0)
        wall(2, {0, -1});
      if (y + 1 == ny)
        wall(3, {0, 1});
    }
  return s;
}

} // namespace cosmic::test
