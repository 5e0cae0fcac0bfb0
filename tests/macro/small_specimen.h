#pragma once
/// The 1 x 2 biaxial specimen on 2 x 4 cells that the macro solver tests load: under a side
/// pressure and a platen displacement, with rough (non-homogeneous field) or smooth
/// (homogeneous) platens.
#include "cosmic/macro/biaxial_scenario.h"

namespace cosmic::macro::fixtures {
inline BiaxialSpecimen small_specimen(bool rough_platens, double confining_pressure = 0.1,
                                      double platen_displacement = -0.02) {
  BiaxialSpecimen bp;
  bp.width = 1.0;
  bp.height = 2.0;
  bp.cells_x = 2;
  bp.cells_y = 4;
  bp.rough_platens = rough_platens;
  bp.confining_pressure = confining_pressure;
  bp.platen_displacement = platen_displacement;
  return bp;
}
} // namespace cosmic::macro::fixtures
