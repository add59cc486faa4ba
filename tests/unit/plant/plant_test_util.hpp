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

/// A built plant with its state, scratch, a command and the last outputs: the usual test set-up.
struct PlantRig {
  PlantModel model;
  PlantState state;
  PlantScratch scratch;
  ActuatorCommand cmd{};
  PlantOutputs out{};

  explicit PlantRig(const PlantConfig& c, const InitialConditions& ic = {})
      : model(c.Build()), state(MakeInitialState(model, ic)), scratch(MakeScratch(model, state)) {}

  /// Runs n steps with the current command into `out`; fails on the first non-ok status.
  StepStatus RunSteps(int n) { return test::RunSteps(model, cmd, state, scratch, n, &out); }
};

}  // namespace swan::test
