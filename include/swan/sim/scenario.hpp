#pragma once
/// A whole scenario: every parameter block of the YAML file (docs/scenario.md), the validated
/// models built from it, and the controller it asks for.
#include <memory>
#include <string>

#include "swan/common/params.hpp"
#include "swan/control/attitude.hpp"
#include "swan/control/control_params.hpp"
#include "swan/control/controller.hpp"
#include "swan/control/guidance.hpp"
#include "swan/control/min_speed.hpp"
#include "swan/control/mission_params.hpp"
#include "swan/control/speed.hpp"
#include "swan/control/tvc_params.hpp"
#include "swan/nav/nav_params.hpp"
#include "swan/plant/plant.hpp"
#include "swan/plant/plant_params.hpp"
#include "swan/sim/metrics.hpp"
#include "swan/sim/scheduler_params.hpp"
#include "swan/sim/sensors.hpp"
#include "swan/wrist/wrist.hpp"

namespace swan {

/// YAML block `simulation`: scheduler rates and limits plus the plant's numerics, in one block.
struct SimulationParams {
  SchedulerParams scheduler{};
  PlantNumerics numerics{};

  template <class V>
  void Visit(V& v) {
    scheduler.Visit(v);
    numerics.Visit(v);
  }
};

/// YAML block `outputs`.
struct OutputParams {
  bool telemetry{true};  ///< write telemetry.csv

  template <class V>
  void Visit(V& v) {
    v.Field("telemetry", telemetry,
            {.doc = "write telemetry.csv (summary.json and scenario.resolved.yaml are always written)"});
  }
};

/// The scenario file, block by block. Every member default is the paper's value or the math.md
/// default, so an empty mapping is the paper's vehicle on its example docking mission.
struct ScenarioParams {
  std::string name{"scenario"};
  std::string description{};
  HullParams vehicle{};
  PropellerParams propeller{};
  DuctParams duct{};
  WristParams wrist{};
  DriveParams drives{};
  EnvironmentParams environment{};
  SensorParams sensors{};
  NavParams navigation{};
  InitialConditions initial{};
  ControlParams controller{};
  MissionParams mission{};
  SimulationParams simulation{};
  MetricsParams metrics{};
  CriteriaParams criteria{};
  OutputParams outputs{};

  template <class V>
  void Visit(V& v) {
    v.Field("name", name, {.doc = "scenario name, copied into summary.json"});
    v.Field("description", description, {.doc = "free text"});
    v.Group("vehicle", vehicle);
    v.Group("propeller", propeller);
    v.Group("duct", duct);
    v.Group("wrist", wrist);
    v.Group("drives", drives);
    v.Group("environment", environment);
    v.Group("sensors", sensors);
    v.Group("navigation", navigation);
    v.Group("initial", initial);
    v.Group("controller", controller);
    v.Group("mission", mission);
    v.Group("simulation", simulation);
    v.Group("metrics", metrics);
    v.Group("criteria", criteria);
    v.Group("outputs", outputs);
  }
};

/// Validated models of a scenario. Build() throws ConfigError listing every violation of every
/// block (rates that do not divide, geometry the wrist cannot reach, inconsistent plant, missions
/// the vehicle cannot fly).
struct ScenarioModel {
  ScenarioParams params;
  WristModel wrist;
  PlantModel plant;
  long servo_every{1};     ///< plant steps per servo tick
  long vehicle_every{10};  ///< plant steps per vehicle tick
  long record_every{20};   ///< plant steps per telemetry row
  long total_steps{0};     ///< plant steps in the full duration

  static ScenarioModel Build(const ScenarioParams& p, const std::string& file_for_messages = "");
};

/// The controller the scenario asks for (open loop, or autopilot + thrust-vector control).
std::unique_ptr<Controller> MakeController(const ScenarioModel& m);

}  // namespace swan
