#pragma once
// Writes LCM logs of real runs for the report's tests, in the format `rig sim --mode fast
// --record` writes: HILRIG_LOG_META first, then per frame HILRIG_VEHICLE_STATE,
// HILRIG_DRIVER_INPUT and (with an ECU) HILRIG_ECU_BRAKE, HILRIG_ABS_STATE every control period,
// and HILRIG_EVENT; utime is sim time in microseconds. The model is stepped here in a loop of
// its own (the recorder's per-frame hook is being written alongside), with the mock ECU joined
// as InProcessEcu joins it (RigSide -> DBC frames -> MockEcu -> frames -> RigSide).

#include <cstdint>
#include <string>

namespace hilrig::report::testlog {

enum class Ecu { kNone, kAbsOn, kAbsOff };

struct Options {
  std::string scenario_path;  ///< a scenario file (its vehicle and road files are recorded too)
  Ecu ecu = Ecu::kNone;
  /// UN R13-H k test: from brake onset the wheel-cylinder pressure is commanded to
  /// axle_pressure_bar on this axle (0 front, 1 rear) and 0 on the other, ramped over 0.1 s,
  /// as a pressure-controlled rig would; the commands are logged on HILRIG_ECU_BRAKE, ABS off.
  int axle = -1;
  double axle_pressure_bar = 0;
  std::string out_path;
  std::string source_dir;  ///< the source tree (rigs/dbc for the mock ECU)
  std::string command;     ///< for the metadata
};

struct Result {
  std::int64_t frames = 0;
  std::int64_t abs_states = 0;
  bool stopped = false;
};

/// Runs the scenario and writes the log. @throws std::runtime_error naming the file on failure.
Result WriteTestLog(const Options& options);

/// A straight stop on `road_file` from speed_kmh with pedal_force_n ramped in 0.1 s at 0.5 s.
std::string StraightStopScenario(const std::string& name, double speed_kmh,
                                 const std::string& vehicle_file, const std::string& road_file,
                                 double pedal_force_n);

/// Writes a text file. @throws std::runtime_error naming it.
void WriteText(const std::string& path, const std::string& text);
/// Cuts `bytes` off the end of a file (a writer killed mid-event). @throws on failure.
void CutTail(const std::string& path, std::int64_t bytes);

}  // namespace hilrig::report::testlog
