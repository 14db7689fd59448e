#pragma once
/// @file
/// TOML loaders for vehicle, road and scenario files (rigs/). One loader per struct; every key
/// of a vehicle or road file is required, unknown keys are rejected, values are range-checked.
/// Set-up only (throws); never called from the real-time cycle.

#include <stdexcept>
#include <string>

#include "sim_core/regression.h"
#include "sim_core/rig.h"
#include "sim_core/road.h"
#include "sim_core/scenario.h"
#include "sim_core/vehicle_params.h"

namespace sim_core {

/// A configuration error. what() reads "FILE:LINE: KEY: what was expected (got ...)".
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& file, int line, const std::string& key, const std::string& what);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
};

/// @throws ConfigError on a syntax error, unknown key, missing key or out-of-range value.
VehicleParams LoadVehicle(const std::string& path);
/// @throws ConfigError likewise.
RoadParams LoadRoad(const std::string& path);
/// Loads a scenario; its vehicle and road paths are resolved relative to the scenario file's
/// folder and stored resolved in the result (they are not loaded here).
/// @throws ConfigError likewise.
ScenarioParams LoadScenario(const std::string& path);
/// Loads a rig file. @throws ConfigError likewise.
RigParams LoadRig(const std::string& path);
/// A CAN mapping file. Signal and field names are checked later, against the DBC and the LCM
/// types (hil_bridge), with the lines recorded here.
CanMapping LoadCanMapping(const std::string& path);
/// A regression case (rigs/regression/*.toml). @throws ConfigError naming file, line and key.
RegressionCase LoadRegressionCase(const std::string& path);

}  // namespace sim_core
