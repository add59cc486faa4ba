#pragma once
// Shared set-up for the plant tests: every parameter block with its defaults, editable before Build.
#include "swan/plant/plant.hpp"
#include "swan/wrist/wrist.hpp"

namespace swan::test {

struct PlantConfig {
  HullParams hull;
  PropellerParams propeller;
  DuctParams duct;
  DriveParams drives;
  EnvironmentParams environment;
  PlantNumerics numerics;
  WristParams wrist;

  PlantModel Build() const {
    return PlantModel::Build(hull, propeller, duct, drives, environment, numerics, WristModel::Build(wrist));
  }
};

/// Runs n steps with a constant command; fails the test on a non-ok status.
inline StepStatus RunSteps(const PlantModel& m, const ActuatorCommand& cmd, PlantState& s, PlantScratch& w, int n,
                           PlantOutputs* out = nullptr) {
  for (int k = 0; k < n; ++k) {
    const StepStatus st = StepPlant(m, cmd, s, w, out);
    if (st != StepStatus::kOk) return st;
  }
  return StepStatus::kOk;
}

}  // namespace swan::test
