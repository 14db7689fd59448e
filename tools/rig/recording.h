#pragma once
/// @file
/// Recording for `rig sim --record` (fast mode: the run written straight to an LCM log, on sim
/// time) and `rig record` (a rig's live LCM traffic).

#include <atomic>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "hil_bridge/ecu_link.h"
#include "hilrig/abs_state_t.hpp"
#include "hilrig/driver_input_t.hpp"
#include "hilrig/ecu_brake_t.hpp"
#include "hilrig/vehicle_state_t.hpp"
#include "logio/log.h"
#include "sim_core/runner.h"

namespace rig {

/// Writes every frame of a fast run: HILRIG_VEHICLE_STATE, HILRIG_DRIVER_INPUT and, with the
/// mock ECU, HILRIG_ECU_BRAKE every frame and HILRIG_ABS_STATE every control period. utime is
/// sim time in microseconds from 0, so the same inputs give the same log.
class LogSink : public sim_core::FrameSink {
 public:
  LogSink(hilrig::logio::LogWriter* writer, const hilrig::bridge::InProcessEcu* ecu)
      : w_(writer), ecu_(ecu) {}
  void AfterStep(double t_s, const sim_core::VehicleModel& model,
                 const sim_core::ModelInput& in) override;

 private:
  hilrig::logio::LogWriter* w_;
  const hilrig::bridge::InProcessEcu* ecu_;
  hilrig::vehicle_state_t vs_{};
  hilrig::driver_input_t di_{};
  hilrig::ecu_brake_t eb_{};
  hilrig::abs_state_t as_{};
  std::int64_t last_control_period_ = -1;
};

/// The run's KPIs as one JSON object, without the wall-clock figures (the run_end event's text,
/// so that the same inputs give the same log).
std::string KpiJson(const sim_core::RunResult& r);

/// Writes a rig_event_t on HILRIG_EVENT.
void WriteEvent(hilrig::logio::LogWriter* w, std::int64_t utime, std::int64_t frame,
                std::int8_t severity, const std::string& kind, const std::string& text);

struct RecordOptions {
  std::string lcm_url;
  std::string out_path;
  std::string channels = ".*";  ///< LCM subscription regex
  double sync_interval_s = 0.5;
  double seconds = 0.0;  ///< > 0: stop after this long
  std::vector<hilrig::logio::RunFile> files;
  std::string command;
};

/// `rig record`: the metadata first, then every matching LCM message as lcm-logger writes it.
/// Returns 0, or 1 when messages were dropped. @throws std::runtime_error on set-up failures.
int RunRecorder(const RecordOptions& opt, const std::atomic<bool>& stop, std::ostream& out);

/// `rig record ...` (argument parsing, signals).
int RunRecordCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace rig
