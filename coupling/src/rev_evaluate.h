#pragma once
// Shared by the REV material point's files (rev_material_point.cc, rev_evaluate.cc).

namespace cosmic::coupling::detail {

/// Smallest pivot ratio, or smallest real part of an eigenvalue over the largest modulus, that
/// still counts as stable for a relaxed state: rattlers give +-1e-10 to 1e-8 (method.md 6.4).
constexpr double stability_round_off = 1e-5;

} // namespace cosmic::coupling::detail
