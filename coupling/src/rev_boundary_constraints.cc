#include "rev_boundary_constraints.h"

#include <algorithm>
#include <cmath>

namespace cosmic::coupling::detail {

namespace {

using Row = Eigen::Matrix<double, 1, 6>;
constexpr double kPi = 3.14159265358979323846;

/// The affine target of dof c (0: x, 1: y, 2: theta) of a particle at X: offset + rate . v.
double affine_offset(int c, const Vec2& X, const Vec2& origin) {
  return c < 2 ? origin(c) + X(c) : 0.0;
}
Row affine_rate(int c, const Vec2& X) {
  Row r = Row::Zero();
  r(2 * c) = X.x(); // x: gamma11, gamma12; y: gamma21, gamma22; theta: kappa1, kappa2
  r(2 * c + 1) = X.y();
  return r;
}

class Builder {
public:
  Builder(int dofs, const std::vector<int>& boundary, const std::vector<Vec2>& X,
          const Vec2& origin)
      : set_{micro::DofConstraints(dofs), {}, {}, {}}, boundary_(boundary), X_(X), origin_(origin) {
  }

  /// sum_p w_p q(p, c) = sum_p w_p (affine target of p): the weighted fluctuation vanishes.
  void weighted(int c, const std::vector<std::pair<int, double>>& weights) {
    std::vector<std::pair<int, double>> terms;
    double offset = 0;
    Row rate = Row::Zero();
    for (const auto& [b, w] : weights) {
      terms.emplace_back(3 * boundary_[b] + c, w);
      offset += w * affine_offset(c, X_[b], origin_);
      rate += w * affine_rate(c, X_[b]);
    }
    set_.constraints.add(terms);
    offsets_.push_back(offset);
    rates_.push_back(rate);
  }
  void hold(int b) {
    for (int c = 0; c < 3; ++c)
      weighted(c, {{b, 1.0}});
  }
  RevConstraintSet finish() {
    set_.constraints.close();
    const int m = static_cast<int>(offsets_.size());
    set_.offsets.resize(m);
    set_.rates.resize(m, 6);
    for (int r = 0; r < m; ++r) {
      set_.offsets(r) = offsets_[r];
      set_.rates.row(r) = rates_[r];
    }
    return std::move(set_);
  }
  RevConstraintSet& set() { return set_; }

private:
  RevConstraintSet set_;
  const std::vector<int>& boundary_;
  const std::vector<Vec2>& X_;
  Vec2 origin_;
  std::vector<double> offsets_;
  std::vector<Row> rates_;
};

/// Greedy pairing of opposite particles by angle about c: the pairs with the smallest mismatch
/// |angle(q) - angle(p) - pi| first, each particle once, mismatch below 45 degrees.
std::vector<std::pair<int, int>> opposite_pairs(const std::vector<Vec2>& X, const Vec2& c) {
  const int n = static_cast<int>(X.size());
  std::vector<double> angle(n);
  for (int p = 0; p < n; ++p)
    angle[p] = std::atan2(X[p].y() - c.y(), X[p].x() - c.x());
  struct Candidate {
    double mismatch;
    int p, q;
  };
  std::vector<Candidate> all;
  for (int p = 0; p < n; ++p)
    for (int q = p + 1; q < n; ++q) {
      const double d = std::remainder(angle[q] - angle[p] - kPi, 2 * kPi);
      if (std::abs(d) < 0.25 * kPi)
        all.push_back({std::abs(d), p, q});
    }
  std::sort(all.begin(), all.end(), [](const Candidate& a, const Candidate& b) {
    return a.mismatch < b.mismatch || (a.mismatch == b.mismatch && a.p < b.p);
  });
  std::vector<char> used(n, 0);
  std::vector<std::pair<int, int>> pairs;
  for (const Candidate& k : all)
    if (!used[k.p] && !used[k.q]) {
      used[k.p] = used[k.q] = 1;
      pairs.emplace_back(k.p, k.q);
    }
  return pairs;
}

} // namespace

RevConstraintSet rev_boundary_constraints(RevBoundary kind, int dofs,
                                          const std::vector<int>& boundary,
                                          const std::vector<Vec2>& X, const std::vector<char>& held,
                                          const Vec2& origin) {
  Builder build(dofs, boundary, X, origin);
  const int nb = static_cast<int>(boundary.size());
  Vec2 centroid(0, 0);
  for (const Vec2& x : X)
    centroid += x / nb;
  switch (kind) {
  case RevBoundary::affine:
    for (int b = 0; b < nb; ++b)
      build.hold(b);
    break;
  case RevBoundary::periodic: {
    std::vector<int> free; // the candidates for pairs: not at a wall
    std::vector<Vec2> free_X;
    for (int b = 0; b < nb; ++b)
      if (!held[b]) {
        free.push_back(b);
        free_X.push_back(X[b]);
      }
    std::vector<char> paired(nb, 0);
    for (const auto& [i, j] : opposite_pairs(free_X, centroid)) {
      const int p = free[i], q = free[j];
      paired[p] = paired[q] = 1;
      for (int c = 0; c < 3; ++c)
        build.weighted(c, {{p, 1.0}, {q, -1.0}});
      build.set().pairs.emplace_back(boundary[p], boundary[q]);
    }
    bool any_held = false;
    for (int b = 0; b < nb; ++b)
      if (!paired[b]) {
        build.hold(b);
        any_held = true;
      }
    if (!any_held) // the common fluctuation of all pairs (a rigid translation and rotation)
      for (int c = 0; c < 3; ++c) {
        std::vector<std::pair<int, double>> all;
        for (int b = 0; b < nb; ++b)
          all.emplace_back(b, 1.0);
        build.weighted(c, all);
      }
    break;
  }
  case RevBoundary::minimal: {
    int n_free = 0;
    for (int b = 0; b < nb; ++b) {
      if (held[b])
        build.hold(b);
      n_free += !held[b];
    }
    if (n_free == 0)
      break;
    // Over the free particles (the held ones have no fluctuation): with fewer than three of
    // them the moment equations would depend on the others, so they are dropped.
    Vec2 c_free(0, 0);
    for (int b = 0; b < nb; ++b)
      if (!held[b])
        c_free += X[b] / n_free;
    for (int c = 0; c < 3; ++c) {
      std::vector<std::pair<int, double>> mean, first, second;
      for (int b = 0; b < nb; ++b)
        if (!held[b]) {
          mean.emplace_back(b, 1.0);
          first.emplace_back(b, X[b].x() - c_free.x());
          second.emplace_back(b, X[b].y() - c_free.y());
        }
      build.weighted(c, mean);
      if (n_free >= 3) {
        build.weighted(c, first);
        build.weighted(c, second);
      }
    }
    break;
  }
  }
  return build.finish();
}

} // namespace cosmic::coupling::detail
