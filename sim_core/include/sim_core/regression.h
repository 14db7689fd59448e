#pragma once
/// @file
/// A regression case (rigs/regression/*.toml): a scenario, how the brakes are driven (no ECU,
/// or the in-process mock ECU with ABS on or off) and its pass criteria, each a KPI of the run
/// with bounds. LoadRegressionCase (config.h) reads it with the other files' rules.

#include <optional>
#include <string>
#include <vector>

namespace sim_core {

struct Criterion {
  std::string kpi;            ///< one of RegressionKpiNames()
  std::optional<double> min;  ///< pass when value >= min
  std::optional<double> max;  ///< pass when value <= max
  std::string source;         ///< where the bound comes from (a standard, a figure), for reports
  int line = 0;
};

struct RegressionCase {
  std::string name;
  std::string description;
  std::string source_file;
  std::string scenario_file;  ///< resolved against the case file's folder
  enum class Ecu { kNone, kAbsOn, kAbsOff } ecu = Ecu::kAbsOn;
  std::vector<Criterion> criteria;
};

/// The KPIs a criterion may name.
const std::vector<std::string>& RegressionKpiNames();

}  // namespace sim_core
