#pragma once
// A periodic cell of the default specimen's kind, consolidated once per test program, for the
// cell material point's tests.
#include <cosmic/coupling/cell_material_point.h>

namespace cosmic::cell_fixture {

/// A cell 6 grains wide (36 grains) of the default specimen's kind, consolidated to its p.
inline const micro::PeriodicCell& consolidated_cell() {
  static const micro::PeriodicCell cell = [] {
    const micro::BiaxialParameters bp;
    micro::PeriodicCell c = coupling::cell_of_specimen_kind(bp, 6, 11);
    coupling::CellConsolidation control;
    control.pressure = bp.pressure;
    coupling::consolidate_cell(c, control);
    return c;
  }();
  return cell;
}

inline coupling::CosseratKinematics strain(double g11, double g12, double g21, double g22) {
  coupling::CosseratKinematics k;
  k.strain << g11, g12, g21, g22;
  return k;
}

} // namespace cosmic::cell_fixture
