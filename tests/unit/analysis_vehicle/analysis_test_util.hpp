#pragma once
// The default plant and its level trim, shared by the analysis_vehicle tests.
#include "swan/analysis/trim.hpp"
#include "swan/analysis/vehicle_linear.hpp"
#include "swan/plant/plant.hpp"

namespace swan::test {

inline PlantModel DefaultPlant(PlantNumerics numerics = {}) {
  return PlantModel::Build(HullParams{}, PropellerParams{}, DuctParams{}, DriveParams{}, EnvironmentParams{}, numerics,
                           WristModel::Build(WristParams{}));
}

inline LinearModel LevelLinearModel(const PlantModel& m, double speed) {
  const TrimResult t = FindTrim(m, {.speed = speed, .climb = 0.0});
  return LinearizeVehicle(m, t.x, t.u);
}

}  // namespace swan::test
