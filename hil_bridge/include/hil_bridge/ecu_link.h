#pragma once
/// @file
/// Both ends of the rig-to-ECU CAN interface, without a bus. `RigSide` packs the messages a
/// mapping file (rigs/dbc/*.map.toml) names from the vehicle state and validates the ECU's
/// frames (length, checksum, counter sequence, timeout; no partial update) into ecu_brake_t;
/// `MockEcu` (the reference DBC rigs/dbc/hilrig_abs.dbc) validates the rig's frames, runs the
/// ABS controller and the hydraulic unit and packs its own frames. `InProcessEcu` joins them frame
/// by frame for `rig sim --mode fast`, so the fast path goes through the same DBC encode/decode,
/// counters and checksums as the bus. Everything after construction is real-time safe (no
/// allocation, no exception).

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "hil_bridge/abs.h"
#include "hil_bridge/checksum.h"
#include "hil_bridge/dbc.h"
#include "hil_bridge/hydraulics.h"
#include "hilrig/abs_state_t.hpp"
#include "hilrig/ecu_brake_t.hpp"
#include "hilrig/vehicle_state_t.hpp"
#include "sim_core/rig.h"
#include "sim_core/runner.h"
#include "sim_core/vehicle_model.h"

namespace hilrig::bridge {

using ::hil_bridge::AbsController;
using ::hil_bridge::AbsInput;
using ::hil_bridge::AbsOutput;
using ::hil_bridge::AbsParams;
using ::hil_bridge::HydraulicInput;
using ::hil_bridge::HydraulicParams;
using ::hil_bridge::HydraulicUnit;

/// One CAN frame in flight (classic, 8 bytes at most for this interface).
struct BusFrame {
  std::uint32_t id = 0;
  bool extended = false;
  std::uint8_t len = 0;
  std::array<std::uint8_t, 64> data{};
};

/// How a received message is checked. Counts what was refused.
struct RxCounters {
  std::int64_t ok = 0, bad_length = 0, bad_checksum = 0, bad_counter = 0, bad_value = 0;
  std::int64_t timeouts = 0;  ///< the message went silent for longer than its timeout
  std::int64_t rejected() const { return bad_length + bad_checksum + bad_counter + bad_value; }
  RxCounters& operator+=(const RxCounters& o);
};

/// Where a mapped ECU signal goes in ecu_brake_t.
enum class RxTarget : std::uint8_t { kNone, kPressure, kAbsActive, kWarningLamp, kFaultCode };

/// A vehicle_state_t field by name ("speed_mps", "wheel_speed_mps[2]"), resolved at set-up.
struct StateField {
  double hilrig::vehicle_state_t::*scalar = nullptr;
  double (hilrig::vehicle_state_t::*wheels)[4] = nullptr;
  std::int8_t hilrig::vehicle_state_t::*small = nullptr;
  int wheel = 0;
  double Get(const hilrig::vehicle_state_t& s) const {
    if (scalar) return s.*scalar;
    if (wheels) return (s.*wheels)[wheel];
    return small ? static_cast<double>(s.*small) : 0.0;
  }
};
/// @returns false when `name` is not a numeric vehicle_state_t field (or its index is not 0..3).
bool FindStateField(std::string_view name, StateField* out);
/// The accepted names, for error messages.
std::string StateFieldNames();

/// One mapped signal of a linked message.
struct LinkedSignal {
  int index = 0;                      ///< in msg->signals()
  StateField source;                  ///< TX
  RxTarget target = RxTarget::kNone;  ///< RX
  int wheel = 0;                      ///< RX per-wheel targets
  double scale = 1.0, offset = 0.0;
  bool absolute = false, has_above = false;
  double above = 0.0;
};

/// A message of the DBC with its protection, cycle and signal mapping, sending or receiving.
struct LinkedMessage {
  const dbc::Message* msg = nullptr;
  checksum::MessageProtection protection;
  bool every_frame = false;  ///< TX: sent with every vehicle state rather than on a cycle
  double cycle_s = 0.01;
  double timeout_s = 0.1;              ///< RX: older than this it is invalid
  double next_s = 0.0;                 ///< TX: next send time
  std::uint32_t counter = 0;           ///< TX: next counter; RX: last counter
  bool has_counter = false;            ///< RX: a counter was seen
  std::uint32_t max_counter_jump = 2;  ///< RX: a counter may advance by 1 .. this (lost frames)
  double last_rx_s = -1.0;             ///< RX: time of the last valid frame
  bool was_fresh = false;              ///< RX: for counting timeouts
  RxCounters rx;
  std::array<double, 64> values{};
  std::array<bool, 64> valid{};
  std::array<LinkedSignal, 64> signals{};
  int signal_count = 0;

  bool fresh(double t_s) const { return last_rx_s >= 0 && t_s - last_rx_s <= timeout_s; }
};

/// Resolves one message of a mapping file against the database: the message, its counter and
/// checksum, and every signal with its LCM field.
/// @throws sim_core::ConfigError naming the mapping file, line and what the DBC or the LCM type
/// lacks.
LinkedMessage LinkMessage(const dbc::Database& db, const sim_core::CanMessageMap& map,
                          const std::string& map_file);
/// The mapping entry for `message` (TX or RX side). @throws std::runtime_error when absent.
const sim_core::CanMessageMap& FindMapped(const sim_core::CanMapping& map, bool tx,
                                          const char* message);

/// Validates a frame for `m` and, only when everything passes, decodes it into m.values.
/// Real-time safe.
bool ReceiveChecked(LinkedMessage* m, std::span<const std::uint8_t> payload, double t_s);

/// The rig's end of the interface, as a mapping file describes it: TX messages filled from the
/// vehicle state, RX messages validated into the ecu_brake_t fields.
class RigSide {
 public:
  static constexpr int kMaxMessages = 16;
  /// @throws sim_core::ConfigError (see LinkMessage), or when there are more than kMaxMessages.
  RigSide(const dbc::Database& db, const sim_core::CanMapping& map);

  /// The frames due at t_s: cyclic messages whose time has come and, when `new_state`, those
  /// sent with every state. `out` has room for kMaxMessages. Real-time safe.
  int Transmit(double t_s, const hilrig::vehicle_state_t& s, bool new_state, BusFrame* out);

  /// Cyclic TX messages are next due at t_s (a new clock, or after a pause). Real-time safe.
  void RestartSchedule(double t_s) {
    for (int k = 0; k < n_tx_; ++k) tx_[k].next_s = t_s;
  }

  enum class RxResult : std::uint8_t { kNotMapped, kAccepted, kRejected };
  /// A frame from the ECU. Real-time safe.
  RxResult Receive(const BusFrame& f, double t_s);
  /// Counts the RX messages that went silent since the last call; returns how many did.
  /// Real-time safe.
  int UpdateTimeouts(double t_s);
  /// The decoded values with their validity and the status (OFF: no fresh pressures; FAULT: a
  /// fault code; DEGRADED: some pressure or the status message invalid; else OK). utime, frame
  /// and rx_utime are the caller's. Real-time safe.
  void Fill(double t_s, hilrig::ecu_brake_t* out) const;

  /// Every wheel's pressure is carried by a fresh message.
  bool pressures_fresh(double t_s) const;
  /// Whether `id` is one of the RX messages carrying pressures.
  bool carries_pressures(std::uint32_t id) const;
  double pressure_bar(int wheel) const { return pressure_bar_[wheel]; }
  bool abs_active(int wheel) const { return abs_active_[wheel]; }
  bool warning_lamp() const { return lamp_; }
  std::int64_t frames_sent() const { return sent_; }
  std::int64_t frames_rejected() const;
  std::int64_t frames_received() const;
  RxCounters rx_totals() const;
  int tx_count() const { return n_tx_; }
  int rx_count() const { return n_rx_; }
  const LinkedMessage& tx(int i) const { return tx_[i]; }
  const LinkedMessage& rx(int i) const { return rx_[i]; }

 private:
  std::array<LinkedMessage, kMaxMessages> tx_{}, rx_{};
  int n_tx_ = 0, n_rx_ = 0;
  std::array<int, 4> pressure_msg_{-1, -1, -1, -1};  ///< rx_ index carrying each wheel
  int status_msg_ = -1;                              ///< rx_ index carrying the status fields
  std::array<double, 4> pressure_bar_{};
  std::array<bool, 4> abs_active_{};
  bool lamp_ = false;
  std::int32_t fault_code_ = 0;
  std::int64_t sent_ = 0;
};

class MockEcu {
 public:
  /// The ECU's firmware knows the reference DBC's signal names; the counters and checksums are
  /// the mapping's (its TX messages are what this ECU receives, its RX what it sends).
  /// @throws like LinkMessage, or std::runtime_error when a message is not mapped.
  MockEcu(const dbc::Database& db, const sim_core::CanMapping& map, const AbsParams& abs,
          const HydraulicParams& hydraulics, bool abs_enabled);
  void Receive(const BusFrame& f, double t_s);
  /// Advances the hydraulics by dt (plant rate) and the controller every control period.
  void Step(double t_s, double dt_s);
  /// The frames due at t_s (at most 2). Real-time safe.
  int Transmit(double t_s, BusFrame* out);
  const AbsOutput& abs() const { return abs_.output(); }
  bool abs_enabled() const { return abs_.enabled(); }
  const HydraulicUnit& hydraulics() const { return hu_; }
  /// The controller and hydraulic unit inside (utime and frame are the caller's).
  void FillAbsState(hilrig::abs_state_t* out) const;
  /// Control periods run so far.
  std::int64_t control_periods() const { return control_periods_; }
  std::int64_t frames_rejected() const;
  double active_time_s(int wheel) const { return active_s_[wheel]; }

 private:
  AbsController abs_;
  HydraulicUnit hu_;
  LinkedMessage wheel_speeds_, brake_demand_, pressures_, status_;
  std::array<int, 4> ws_index_{}, p_index_{}, active_index_{};
  int mc_index_ = 0, lamp_index_ = 0, state_index_ = 0, cycles_index_ = 0, vref_index_ = 0;
  AbsInput in_{};
  HydraulicInput hin_{};
  double next_control_s_ = 0.0;
  std::int64_t control_periods_ = 0;
  std::array<double, 4> active_s_{};
};

/// The mock ECU in the runner's loop: rig side -> frames -> ECU -> frames -> rig side, then the
/// ECU's pressures into the model (base brakes while they are not fresh).
class InProcessEcu : public sim_core::RunPeer {
 public:
  /// @throws std::runtime_error naming the DBC or mapping file and what is wrong in it.
  InProcessEcu(const std::string& dbc_path, const std::string& mapping_path, bool abs_enabled,
               const AbsParams& abs = AbsParams{});
  void BeforeStep(double t_s, const sim_core::VehicleModel& model,
                  sim_core::ModelInput* in) override;
  void Summarize(sim_core::EcuRunSummary* out) const override;
  const RigSide& rig() const { return rig_; }
  const MockEcu& ecu() const { return ecu_; }
  /// What the rig side decoded at t_s, as the bridge would publish it on HILRIG_ECU_BRAKE.
  void FillEcuBrake(double t_s, hilrig::ecu_brake_t* out) const { rig_.Fill(t_s, out); }

 private:
  dbc::Database db_;
  sim_core::CanMapping map_;
  RigSide rig_;
  hilrig::vehicle_state_t state_{};
  MockEcu ecu_;
  bool abs_enabled_;
  double last_t_ = 0.0;
};

}  // namespace hilrig::bridge
