// The Homogenizer's per-instant and per-RevSet acceleration structures: each grain's contacts
// (adjacency and fixed slots), the reach bound, and the index of the members beyond the rim
// that may touch the outside. The per-REV evaluation is in homogenization.cc.
#include <algorithm>
#include <cosmic/coupling/homogenization.h>
#include <limits>
#include <stdexcept>
#include <string>

namespace cosmic::coupling {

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
  // The same, in fixed slots (the evaluator's hot loop); empty slots: NaN partner, no force.
  slots_.resize(grains);
  for (std::size_t g = 0; g < grains; ++g) {
    GrainSlots& s = slots_[g];
    const int begin = adj_offset_[g];
    const int count = std::min(adj_offset_[g + 1] - begin, GrainSlots::size);
    for (int k = 0; k < GrainSlots::size; ++k) {
      const bool used = k < count;
      const GrainContact* c = used ? &adjacency_[begin + k] : nullptr;
      s.x[k] = used ? c->other_reference.x() : std::numeric_limits<double>::quiet_NaN();
      s.y[k] = used ? c->other_reference.y() : std::numeric_limits<double>::quiet_NaN();
      s.fx[k] = used ? c->force.x() : 0.0;
      s.fy[k] = used ? c->force.y() : 0.0;
      s.m[k] = used ? c->moment : 0.0;
    }
  }
}

void Homogenizer::build_membership_index() {
  const RevSet& revs = *revs_;
  const int grains = revs.grain_count(), nrev = revs.size();
  membership_offset_.assign(grains + 1, 0);
  for (int r = 0; r < nrev; ++r)
    for (const std::int32_t* m = revs.members_begin(r) + revs.tail_begin(r);
         m != revs.members_end(r); ++m)
      ++membership_offset_[*m + 1];
  for (int g = 0; g < grains; ++g)
    membership_offset_[g + 1] += membership_offset_[g];
  memberships_.resize(membership_offset_[grains]);
  std::vector<std::int64_t> fill(membership_offset_.begin(), membership_offset_.end() - 1);
  for (int r = 0; r < nrev; ++r) {
    const std::int32_t* m = revs.members_begin(r);
    const double* rho = revs.member_distance_begin(r);
    for (int k = revs.tail_begin(r); k < revs.member_count(r); ++k)
      memberships_[fill[m[k]]++] = {r, k, rho[k], scan_radius(revs.radius(r))};
  }
  for (int g = 0; g < grains; ++g)
    std::sort(memberships_.begin() + membership_offset_[g],
              memberships_.begin() + membership_offset_[g + 1],
              [](const Membership& a, const Membership& b) {
                return a.depth() != b.depth() ? a.depth() < b.depth() : a.rev < b.rev;
              });
  max_radius_ = 0;
  max_members_ = 0;
  for (int r = 0; r < nrev; ++r) {
    max_radius_ = std::max(max_radius_, revs.radius(r));
    max_members_ = std::max(max_members_, revs.member_count(r));
  }
  indexed_revs_ = nrev;
}

void Homogenizer::select_far_reaching_members() {
  const int nrev = revs_->size(), grains = static_cast<int>(reach_.size());
  // Grain g (reach s) in the tail of REV r at distance rho must be visited iff rho + s >=
  // scan radius, i.e. about depth <= s: a prefix of its depth-sorted index entries, searched a
  // little wider and decided with the evaluator's own test.
  const double margin = 1e-9 * max_radius_;
  far_pairs_.clear();
  far_offset_.assign(nrev + 1, 0);
  for (int g = 0; g < grains; ++g) {
    const double s = reach_[g];
    const Membership* e = memberships_.data() + membership_offset_[g + 1];
    for (const Membership* m = memberships_.data() + membership_offset_[g];
         m != e && m->depth() <= s + margin; ++m)
      if (m->rho + s >= m->radius) {
        far_pairs_.push_back({m->rev, m->k});
        ++far_offset_[m->rev + 1];
      }
  }
  for (int r = 0; r < nrev; ++r)
    far_offset_[r + 1] += far_offset_[r];
  far_.resize(far_pairs_.size());
  std::vector<std::int32_t>& fill = far_fill_;
  fill.assign(far_offset_.begin(), far_offset_.end() - 1);
  for (const auto& p : far_pairs_)
    far_[fill[p.first]++] = p.second;
  // In member order, as the Love-Weber path visits them.
  for (int r = 0; r < nrev; ++r)
    std::sort(far_.begin() + far_offset_[r], far_.begin() + far_offset_[r + 1]);
}

} // namespace cosmic::coupling
