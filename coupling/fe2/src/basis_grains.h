#pragma once
// The basis grain of each FE2 quadrature point (`Material model/Dem rev/Basis grains`,
// docs/fe2.md "Whole REVs at the walls"); deal.II-free.
#include <cosmic/micro/sample.h>
#include <cstddef>
#include <vector>

namespace cosmic::fe2 {

struct BasisChoice {
  std::vector<int> grain;    ///< the basis grain of each point
  std::size_t near_wall = 0; ///< `inside`: the points nearer a wall than the REV radius
};

/// For each point x (in the source's frame), the grain nearest to it: among all grains
/// (`inside` false), or among those whose circle of radius `radius` lies inside the source's
/// walls (without walls, the box of its centres). Throws std::invalid_argument naming the
/// entry if `inside` leaves no grain (`rev_size` for the message).
BasisChoice choose_basis_grains(const micro::Sample& s, const std::vector<micro::Vec2>& x,
                                double radius, bool inside, int rev_size);

} // namespace cosmic::fe2
