#pragma once
/// @file basis_particles.h
/// Choice of the REVs' basis particles (seed Fig. 7a): a regular subset of the grains, away
/// from the walls.

#include <cosmic/micro/conventions.h>
#include <vector>

namespace cosmic::coupling {

/// The ids of the grains whose centre lies in the box [x_left + margin, x_right - margin] x
/// [y_bottom + margin, y_top - margin] (bounds included), ascending; `wall_position` is
/// {x left, x right, y bottom, y top} [m], margin [m] >= 0.
std::vector<int> grains_inside(const std::vector<micro::Vec2>& centre,
                               const double wall_position[4], double margin);

/// About `count` grain ids, spread regularly: the grains nearest to the nodes of a square grid
/// over the box [x_left + margin, x_right - margin] x [y_bottom + margin, y_top - margin], the
/// spacing adjusted until the number of distinct picks is as close to `count` as it gets.
/// If fewer grains than `count` lie in the inner box, all of them are returned. Sorted by id.
/// `wall_position` is {x left, x right, y bottom, y top} [m]; margin [m] >= 0.
std::vector<int> select_basis_particles(const std::vector<micro::Vec2>& centre,
                                        const double wall_position[4], int count, double margin);

} // namespace cosmic::coupling
