#include <algorithm>
#include <cmath>
#include <cosmic/coupling/homogenization.h>
#include <cosmic/micro/sample.h>
#include <limits>
#include <stdexcept>
#include <string>

namespace cosmic::coupling {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

/// What one boundary particle contributes, relative to the REV's provisional origin.
struct BoundaryEntry {
  Vec2 x;      ///< centre relative to the basis particle
  Vec2 f;      ///< f^(i), (49)
  double mbar; ///< mbar^(i), (51)
  double angle;
};

struct SortKey {
  double angle, distance;
  int index;
};

/// Per-thread scratch of one REV evaluation.
struct Scratch {
  std::vector<BoundaryEntry> boundary, sorted;
  std::vector<SortKey> keys;
  std::vector<Vec2> member_x, member_residual; ///< for the Love-Weber residual bound
};

/// A monotone function of the polar angle of v in [0, 4): orders like atan2, without it.
double pseudo_angle(const Vec2& v) {
  const double s = std::abs(v.x()) + std::abs(v.y());
  if (s == 0.0)
    return 0.0;
  const double p = v.x() / s; // in [-1, 1], decreasing with the angle on the upper half
  return v.y() >= 0 ? 1.0 - p : 3.0 + p;
}

/// Sums of force and moment over the contacts [a, e) of a member with grains outside the REV
/// (reference centre `centre`, squared radius `r2`) and walls; whether there was any. Without
/// branches on the member test: most contacts of a rim member are internal, unpredictably.
template <class Contact>
bool external_sums(const Contact* a, const Contact* e, const Vec2& centre, double r2, Vec2& f,
                   double& mbar) {
  double fx = 0, fy = 0, m = 0;
  int external = 0;
  for (; a != e; ++a) {
    const int out = !inside_rev(a->other_reference, centre, r2);
    const double w = out; // 0 or 1, no branch
    fx += w * a->force.x();
    fy += w * a->force.y();
    m += w * a->moment;
    external |= out;
  }
  f = Vec2(fx, fy);
  mbar = m;
  return external != 0;
}

void set_nan(RevResult& r) {
  r.volume = 0;
  r.centroid = Vec2(nan, nan);
  r.stress.setConstant(nan);
  r.couple_stress = Vec2(nan, nan);
  r.stress_moment = Vec2(nan, nan);
  r.moment_imbalance = nan;
  r.love_weber_stress.setConstant(nan);
  r.residual_bound = nan;
}

} // namespace

const char* to_string(RevStatus s) {
  switch (s) {
  case RevStatus::ok:
    return "ok";
  case RevStatus::too_few_boundary_particles:
    return "fewer than 3 boundary particles";
  case RevStatus::zero_area:
    return "boundary polygon of zero area";
  }
  return "?";
}

void Homogenizer::build_adjacency(const std::vector<Vec2>& centre,
                                  const std::vector<micro::SnapshotContact>& contacts) {
  const std::size_t grains = centre.size();
  adj_offset_.assign(grains + 1, 0);
  const int n = static_cast<int>(grains);
  for (const auto& c : contacts) {
    if (c.i < 0 || c.i >= n || c.j >= n || c.j < -4 || c.i == c.j)
      throw std::invalid_argument("Homogenizer: contact (" + std::to_string(c.i) + ", " +
                                  std::to_string(c.j) + ") out of range for " + std::to_string(n) +
                                  " grains");
    ++adj_offset_[c.i + 1];
    if (c.j >= 0)
      ++adj_offset_[c.j + 1];
  }
  for (std::size_t g = 0; g < grains; ++g)
    adj_offset_[g + 1] += adj_offset_[g];
  // Reach s_g: the largest reference distance from grain g to a grain it touches now (infinite
  // for a grain touching a wall). A member at reference distance rho from the basis particle
  // with rho + s_g < r_R has, by the triangle inequality, only members as partners: it cannot
  // be a boundary particle. Exact, whatever the deformation since the reference state.
  const std::vector<Vec2>& ref = revs_->reference_centre();
  constexpr double inf = std::numeric_limits<double>::infinity();
  reach_.assign(grains, 0.0);
  for (const auto& c : contacts) {
    if (c.j < 0) {
      reach_[c.i] = inf;
    } else {
      const double s = (ref[c.i] - ref[c.j]).norm();
      reach_[c.i] = std::max(reach_[c.i], s);
      reach_[c.j] = std::max(reach_[c.j], s);
    }
  }
  // The cap: a reach that bounds all grains but the 2 % reaching farthest (and the wall-touching
  // ones). Those are flagged; the evaluator stops its decreasing-distance scan of an REV's
  // members where rho + cap < r_R and picks up only flagged members beyond. A few far contacts
  // (large shear since the reference state) so do not slow down every REV.
  reach_work_.clear();
  for (double s : reach_)
    if (s < inf)
      reach_work_.push_back(s);
  reach_cap_ = 0;
  if (!reach_work_.empty()) {
    const auto q =
        reach_work_.begin() + static_cast<std::ptrdiff_t>(0.98 * (reach_work_.size() - 1));
    std::nth_element(reach_work_.begin(), q, reach_work_.end());
    reach_cap_ = *q;
  }
  far_reaching_.resize(grains);
  for (std::size_t g = 0; g < grains; ++g)
    far_reaching_[g] = reach_[g] > reach_cap_;

  adjacency_.resize(adj_offset_[grains]);
  links_.resize(adj_offset_[grains]);
  std::vector<std::int32_t> fill(adj_offset_.begin(), adj_offset_.end() - 1);
  // Each grain's view of its contacts, precomputed once per instant: the force on it and its
  // moment about the grain's own centre do not depend on the REV, only the member test does,
  // and that reads the partner's reference centre (a wall's is at infinity: never a member).
  const Vec2 wall_reference(inf, inf);
  for (const auto& c : contacts) {
    links_[fill[c.i]] = {c.j, c.i < c.j || c.j < 0};
    adjacency_[fill[c.i]++] = {c.j < 0 ? wall_reference : ref[c.j], -c.force,
                               micro::cross(c.point - centre[c.i], Vec2(-c.force))};
    if (c.j >= 0) {
      links_[fill[c.j]] = {c.i, c.j < c.i};
      adjacency_[fill[c.j]++] = {ref[c.i], c.force, micro::cross(c.point - centre[c.j], c.force)};
    }
  }
}

void Homogenizer::evaluate(const micro::Sample& sample, std::vector<RevResult>& results,
                           const HomogenizationOptions& options) {
  const int n = sample.size();
  live_centre_.resize(n);
  for (int g = 0; g < n; ++g)
    live_centre_[g] = sample.position(g);
  live_contacts_.clear();
  const auto& pairs = sample.pairs();
  const auto& res = sample.pair_results();
  for (std::size_t k = 0; k < res.size() && k < pairs.size(); ++k)
    if (res[k].area > 0.0)
      live_contacts_.push_back(
          {pairs[k].i, pairs[k].j, res[k].point, res[k].normal, res[k].force, res[k].area});
  evaluate(live_centre_, live_contacts_, results, options);
}

void Homogenizer::evaluate(const std::vector<Vec2>& centre,
                           const std::vector<micro::SnapshotContact>& contacts,
                           std::vector<RevResult>& results, const HomogenizationOptions& options) {
  const RevSet& revs = *revs_;
  if (static_cast<int>(centre.size()) != revs.grain_count())
    throw std::invalid_argument("Homogenizer: the state has " + std::to_string(centre.size()) +
                                " grains, the REVs were made on " +
                                std::to_string(revs.grain_count()));
  build_adjacency(centre, contacts);
  const int threads = std::max(1, options.threads);
  results.resize(revs.size());
  const int nrev = revs.size();
  const std::vector<Vec2>& ref = revs.reference_centre();

#pragma omp parallel num_threads(threads)
  {
    Scratch scratch;
#pragma omp for schedule(dynamic, 16)
    for (int r = 0; r < nrev; ++r) {
      RevResult& out = results[r];
      out = RevResult{};
      const Vec2 origin = centre[revs.basis(r)];
      const Vec2 ref_centre = ref[revs.basis(r)];
      const double r2 = revs.radius(r) * revs.radius(r);
      scratch.boundary.clear();
      scratch.member_x.clear();
      scratch.member_residual.clear();
      Eigen::Matrix2d lw = Eigen::Matrix2d::Zero();
      const std::int32_t* members = revs.members_begin(r);
      const double* rho = revs.member_distance_begin(r);
      const int nm = revs.member_count(r);
      const double radius_r = revs.radius(r) * (1 - 1e-12); // round-off margin
      // Member k: its sums over contacts with non-members; a boundary particle if it has any.
      auto visit = [&](int k) {
        const int g = members[k];
        Vec2 f(0, 0);
        double mbar = 0;
        if (external_sums(adjacency_.data() + adj_offset_[g],
                          adjacency_.data() + adj_offset_[g + 1], ref_centre, r2, f, mbar))
          scratch.boundary.push_back({centre[g] - origin, f, mbar, 0.0});
      };
      // Whether member k may touch a non-member (reach bound, see build_adjacency).
      auto may_touch_outside = [&](int k) { return rho[k] + reach_[members[k]] >= radius_r; };
      if (options.love_weber) {
        // All members, in member order (as the fast path below, so that the sums agree).
        for (int k = 0; k < nm; ++k) {
          visit(k);
          const int g = members[k];
          const Vec2 xg = centre[g];
          Vec2 residual(0, 0);
          for (int a = adj_offset_[g]; a < adj_offset_[g + 1]; ++a) {
            const GrainContact& c = adjacency_[a];
            residual += c.force;
            if (links_[a].first && inside_rev(c.other_reference, ref_centre, r2))
              lw += c.force * (centre[links_[a].other] - xg).transpose();
          }
          scratch.member_x.push_back(xg - origin);
          scratch.member_residual.push_back(residual);
        }
      } else {
        // The rim (angular order), then the decreasing-distance tail down to where no grain
        // within the reach cap can touch the outside, then the far-reaching grains below it.
        const int tail = revs.tail_begin(r);
        int k = 0;
        for (; k < tail; ++k)
          if (may_touch_outside(k))
            visit(k);
        for (; k < nm && rho[k] + reach_cap_ >= radius_r; ++k)
          if (may_touch_outside(k))
            visit(k);
        for (; k < nm; ++k)
          if (far_reaching_[members[k]] && may_touch_outside(k))
            visit(k);
      }
      out.members = revs.member_count(r);
      out.boundary_particles = static_cast<int>(scratch.boundary.size());
      auto& b = scratch.boundary;
      for (const auto& e : b) {
        out.force_imbalance += e.f;
        out.boundary_moment_sum += e.mbar;
        out.boundary_force_sum += e.f.norm();
      }
      if (b.size() < 3) {
        set_nan(out);
        out.status = RevStatus::too_few_boundary_particles;
        continue;
      }
      // Order by angle about the mean of the boundary centres: unlike the basis particle (which
      // may itself be a boundary particle, at angle "0" whatever the frame), this pole turns
      // with the packing, so the polygon does not depend on the frame.
      Vec2 pole(0, 0);
      for (const auto& e : b)
        pole += e.x;
      pole /= static_cast<double>(b.size());
      for (auto& e : b)
        e.angle = pseudo_angle(e.x - pole);
      // Sort (angle, index) keys, not the entries; ties (equal directions) are broken by
      // distance so the order is deterministic.
      auto& keys = scratch.keys;
      keys.resize(b.size());
      for (std::size_t k = 0; k < b.size(); ++k)
        keys[k] = {b[k].angle, (b[k].x - pole).squaredNorm(), static_cast<int>(k)};
      // Insertion sort: the rim members are stored in reference angular order (rev_set.h),
      // so the keys arrive nearly sorted (up to a cyclic shift of a few entries).
      auto less = [](const SortKey& p, const SortKey& q) {
        return p.angle != q.angle ? p.angle < q.angle : p.distance < q.distance;
      };
      for (std::size_t k = 1; k < keys.size(); ++k) {
        const SortKey key = keys[k];
        std::size_t j = k;
        for (; j > 0 && less(key, keys[j - 1]); --j)
          keys[j] = keys[j - 1];
        keys[j] = key;
      }
      auto& sorted = scratch.sorted;
      sorted.resize(b.size());
      for (std::size_t k = 0; k < b.size(); ++k)
        sorted[k] = b[keys[k].index];
      b.swap(sorted);
      double a2 = 0;
      Vec2 c6(0, 0);
      for (std::size_t k = 0; k < b.size(); ++k) {
        const Vec2& p = b[k].x;
        const Vec2& q = b[(k + 1) % b.size()].x;
        const double w = micro::cross(p, q);
        a2 += w;
        c6 += (p + q) * w;
      }
      const double area = 0.5 * a2;
      const double radius = revs.radius(r);
      if (!(area > 1e-12 * radius * radius)) {
        set_nan(out);
        out.status = RevStatus::zero_area;
        continue;
      }
      const Vec2 xc = c6 / (3.0 * a2); // centroid relative to the origin
      out.volume = area;
      out.centroid = origin + xc;
      Eigen::Matrix2d T = Eigen::Matrix2d::Zero();
      Vec2 mc(0, 0), sm(0, 0);
      double mimb = 0;
      for (const auto& e : b) {
        const Vec2 x = e.x - xc;
        T += e.f * x.transpose();
        mc += e.mbar * x;
        const double xf = micro::cross(x, e.f);
        sm += xf * x;
        mimb += xf + e.mbar;
      }
      out.stress = T / area;
      out.couple_stress = mc / area;
      out.stress_moment = sm / area;
      out.moment_imbalance = mimb;
      if (options.love_weber) {
        out.love_weber_stress = lw / area;
        double bound = 0;
        for (std::size_t k = 0; k < scratch.member_x.size(); ++k)
          bound += scratch.member_residual[k].norm() * (scratch.member_x[k] - xc).norm();
        out.residual_bound = bound / area;
      } else {
        out.love_weber_stress.setConstant(nan);
        out.residual_bound = nan;
      }
    }
  }
}

Eigen::Matrix2d particle_stress(int grain, const Vec2& centre, double area,
                                const std::vector<micro::SnapshotContact>& contacts) {
  if (!(area > 0.0))
    throw std::invalid_argument("particle_stress: the grain area must be > 0");
  Eigen::Matrix2d T = Eigen::Matrix2d::Zero();
  for (const auto& c : contacts) {
    if (c.i == grain)
      T += Vec2(-c.force) * (c.point - centre).transpose();
    else if (c.j == grain)
      T += c.force * (c.point - centre).transpose();
  }
  return T / area;
}

} // namespace cosmic::coupling
