#include "boundary_average.h"

#include <algorithm>
#include <cmath>
#include <cosmic/coupling/homogenization.h>
#include <cosmic/micro/sample.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif
#include <limits>
#include <stdexcept>
#include <string>

namespace cosmic::coupling {

using detail::average_boundary;
using detail::AverageScratch;
using detail::BoundaryEntry;
using detail::set_nan;

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

/// Per-thread scratch of one REV evaluation.
struct Scratch {
  std::vector<BoundaryEntry> boundary; ///< sized to the largest REV once
  std::vector<int> candidate;
  AverageScratch average;
  std::vector<Vec2> member_x, member_residual; ///< for the Love-Weber residual bound
};

/// Adds to f and mbar the force and moment of the contacts of one grain (its slots) with
/// grains outside the REV (reference centre `c`, squared radius `r2`) and walls; returns how
/// many there were. Without branches: whether a contact of a rim member is internal is
/// unpredictable. Empty slots (NaN partner) count as inside and carry no force.
double external_sums(const detail::GrainSlots& s, const Vec2& c, double r2, Vec2& f, double& mbar) {
  constexpr int n_slots = detail::GrainSlots::size;
#ifdef __SSE2__
  // Two slots per step; the lanes hold the even and the odd slots' partial sums. The test
  // rounds as outside_rev does (sub, mul, mul, add; no fused operations) and is false for NaN.
  const __m128d cx = _mm_set1_pd(c.x()), cy = _mm_set1_pd(c.y()), rr = _mm_set1_pd(r2);
  const __m128d one = _mm_set1_pd(1.0);
  __m128d fx = _mm_setzero_pd(), fy = fx, m = fx, n = fx;
  for (int k = 0; k < n_slots; k += 2) {
    const __m128d dx = _mm_sub_pd(_mm_load_pd(s.x + k), cx);
    const __m128d dy = _mm_sub_pd(_mm_load_pd(s.y + k), cy);
    const __m128d out = _mm_cmpge_pd(_mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)), rr);
    fx = _mm_add_pd(fx, _mm_and_pd(out, _mm_load_pd(s.fx + k)));
    fy = _mm_add_pd(fy, _mm_and_pd(out, _mm_load_pd(s.fy + k)));
    m = _mm_add_pd(m, _mm_and_pd(out, _mm_load_pd(s.m + k)));
    n = _mm_add_pd(n, _mm_and_pd(out, one));
  }
  auto lanes = [](__m128d v) { return _mm_cvtsd_f64(v) + _mm_cvtsd_f64(_mm_unpackhi_pd(v, v)); };
  f = Vec2(lanes(fx), lanes(fy));
  mbar = lanes(m);
  return lanes(n);
#else
  double fx[2] = {0, 0}, fy[2] = {0, 0}, m[2] = {0, 0}, n = 0;
  for (int k = 0; k < n_slots; ++k) {
    const double w = outside_rev(s.x[k], s.y[k], c.x(), c.y(), r2) ? 1.0 : 0.0;
    fx[k % 2] += w * s.fx[k];
    fy[k % 2] += w * s.fy[k];
    m[k % 2] += w * s.m[k];
    n += w;
  }
  f = Vec2(fx[0] + fx[1], fy[0] + fy[1]);
  mbar = m[0] + m[1];
  return n;
#endif
}

/// The same over contacts [a, e) of the full adjacency (the slots' overflow), added to f, mbar.
template <class Contact>
double external_sums(const Contact* a, const Contact* e, const Vec2& c, double r2, Vec2& f,
                     double& mbar) {
  double n = 0;
  for (; a != e; ++a) {
    const double w =
        outside_rev(a->other_reference.x(), a->other_reference.y(), c.x(), c.y(), r2) ? 1.0 : 0.0;
    f += w * a->force;
    mbar += w * a->moment;
    n += w;
  }
  return n;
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
  if (indexed_revs_ != revs.size())
    build_membership_index();
  if (!options.love_weber)
    select_far_reaching_members();
  const int threads = std::max(1, options.threads);
  results.resize(revs.size());
  const int nrev = revs.size();
  const std::vector<Vec2>& ref = revs.reference_centre();

#pragma omp parallel num_threads(threads)
  {
    Scratch scratch;
    scratch.boundary.resize(max_members_);

    scratch.candidate.resize(max_members_);
    scratch.average.reserve(max_members_);
#pragma omp for schedule(dynamic, 16)
    for (int r = 0; r < nrev; ++r) {
      RevResult& out = results[r];
      out = RevResult{};
      const Vec2 origin = centre[revs.basis(r)];
      const Vec2 ref_centre = ref[revs.basis(r)];
      const double r2 = revs.radius(r) * revs.radius(r);
      scratch.member_x.clear();
      scratch.member_residual.clear();
      Eigen::Matrix2d lw = Eigen::Matrix2d::Zero();
      const std::int32_t* members = revs.members_begin(r);
      const double* rho = revs.member_distance_begin(r);
      const int nm = revs.member_count(r);
      const int tail = revs.tail_begin(r);
      const double radius_r = scan_radius(revs.radius(r));
      // Member k: its sums over contacts with non-members, appended as an entry that counts
      // (nb grows) only if there is any, i.e. for a boundary particle. No branches.
      BoundaryEntry* const entry = scratch.boundary.data();
      int nb = 0;
      auto visit = [&](int k) {
        const int g = members[k];
        BoundaryEntry& e = entry[nb];
        double external = external_sums(slots_[g], ref_centre, r2, e.f, e.mbar);
        if (adj_offset_[g + 1] - adj_offset_[g] > GrainSlots::size) // rare: > 8 contacts
          external +=
              external_sums(adjacency_.data() + adj_offset_[g] + GrainSlots::size,
                            adjacency_.data() + adj_offset_[g + 1], ref_centre, r2, e.f, e.mbar);
        e.x = centre[g] - origin;
        nb += external > 0;
      };
      int n_rim = 0; // boundary entries from the rim: [0, n_rim)
      if (options.love_weber) {
        // All members, in member order (as the fast path below, so that the sums agree).
        for (int k = 0; k < nm; ++k) {
          if (k == tail)
            n_rim = nb;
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
        if (tail >= nm)
          n_rim = nb;
      } else {
        // The rim (angular order): first the members that may touch a non-member (reach bound,
        // see build_adjacency), gathered without branches; then the deeper members that do,
        // from the index (select_far_reaching_members), in member order.
        int* const candidate = scratch.candidate.data();
        int nc = 0;
        for (int k = 0; k < tail; ++k) {
          candidate[nc] = k;
          nc += rho[k] + reach_[members[k]] >= radius_r;
        }
        for (int c = 0; c < nc; ++c)
          visit(candidate[c]);
        n_rim = nb;
        for (int f = far_offset_[r]; f < far_offset_[r + 1]; ++f)
          visit(far_[f]);
      }
      out.members = nm;
      Vec2 xc;
      if (!average_boundary(entry, nb, n_rim, origin, revs.radius(r), scratch.average, out, xc))
        continue;
      const double area = out.volume;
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
