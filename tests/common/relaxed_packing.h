#pragma once
/// @file relaxed_packing.h
/// A small biaxial packing consolidated to rest under the confining pressure, built once per
/// test binary (consolidation of 200 grains takes about a second).

#include <cosmic/micro/biaxial.h>
#include <cosmic/micro/snapshot.h>

namespace cosmic::test {

struct RelaxedPacking {
  micro::ContactNetworkSnapshot snapshot;
  double mean_diameter = 0;
  micro::Sample sample; ///< the live state the snapshot was taken from
};

/// Consolidated, then held with fixed walls for a while so the grains settle further.
inline const RelaxedPacking& relaxed_packing() {
  static const RelaxedPacking packing = [] {
    micro::BiaxialParameters p;
    p.grains = 200;
    p.width = 0.04 * std::sqrt(200 / 2500.0);
    p.threads = 1;
    p.consolidation_unbalanced_force = 2e-4;
    micro::Sample s = micro::relaxed_specimen(p, 2000);
    return RelaxedPacking{s.snapshot(7), s.mean_equal_area_diameter(), s};
  }();
  return packing;
}

} // namespace cosmic::test
