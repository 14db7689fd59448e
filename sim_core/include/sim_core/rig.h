#pragma once
/// @file
/// A rig file (rigs/rigs/*.toml): how the real-time core runs on this machine and who its peers
/// are. Plain struct with defaults; LoadRig (config.h) reads it with the same rules as the other
/// files (unknown keys rejected, ranges checked, FILE:LINE: KEY messages).

#include <optional>
#include <string>
#include <vector>

#include "sim_core/supervision.h"

namespace sim_core {

/// One DBC signal and the LCM field it is filled from (TX: a vehicle_state_t field) or written
/// to (RX: an ecu_brake_t field). A field is "name" or "name[i]" for the per-wheel arrays.
/// TX: signal = (abs ? |field| : field) * scale + offset, or, with `above`, 1 when that value is
/// greater than `above` and 0 otherwise. RX: field = signal * scale + offset (booleans: > 0.5).
struct CanSignalMap {
  std::string signal;
  std::string field;
  double scale = 1.0;
  double offset = 0.0;
  bool absolute = false;
  std::optional<double> above;
  int line = 0;
};

/// How one DBC message is sent or received: its cycle, counter, checksum and signals.
struct CanMessageMap {
  std::string message;
  bool tx = true;  ///< [[tx]] (rig to ECU) or [[rx]] (ECU to rig)
  int line = 0;
  /// TX cycle: the DBC's GenMsgCycleTime, every vehicle state, or cycle_s.
  enum class Cycle { kDbc, kEveryFrame, kFixed } cycle = Cycle::kDbc;
  double cycle_s = 0.0;  ///< kFixed only
  /// RX: a message older than this is invalid; 0 = 10 of the DBC's cycles.
  double timeout_s = 0.0;
  std::string counter;  ///< the rolling counter's signal; empty = none (E2E: in the profile)
  /// Received: a counter may advance by 1 up to this (frames lost in between, AUTOSAR's
  /// MaxDeltaCounter); a repeat or a larger jump refuses the frame.
  int max_counter_jump = 2;
  std::string checksum = "none";  ///< none, crc8_sae_j1850, e2e_p01, xor8, sum8
  int checksum_byte = -1;         ///< -1 = the last byte of the payload
  int checksum_length = 0;        ///< bytes covered including the checksum byte; 0 = all
  // AUTOSAR E2E profile 1 (checksum = "e2e_p01").
  int e2e_data_id = 0;
  std::string e2e_data_id_mode = "both";  ///< both, alternating, low, nibble
  int e2e_crc_offset_bits = -1;           ///< -1 = the last byte
  int e2e_counter_offset_bits = 8;
  int e2e_nibble_offset_bits = 12;
  std::vector<CanSignalMap> signals;
};

/// A mapping file (rigs/dbc/*.map.toml): what the bridge sends and receives, beside its DBC.
struct CanMapping {
  std::string source_file;
  std::vector<CanMessageMap> tx, rx;
};

struct RigParams {
  std::string name = "default";
  std::string description;
  std::string source_file;

  /// Every LCM URL is explicit in the rig file; the default keeps traffic on this host.
  std::string lcm_url = "udpm://239.255.76.67:7667?ttl=0";

  // [realtime]
  int rt_priority = 0;      ///< SCHED_FIFO priority 1..99; 0 = normal scheduling
  int cpu = -1;             ///< CPU affinity of the real-time thread; -1 = any
  bool lock_memory = true;  ///< mlockall(MCL_CURRENT | MCL_FUTURE)
  enum class Overrun { kSkip, kCatchUp } overrun = Overrun::kSkip;
  int max_catch_up = 3;  ///< kCatchUp: at most this many missed steps run in one frame
  double stats_rate_hz = 10.0;

  // [driver]
  enum class DriverSource { kScenario, kLcm } driver_source = DriverSource::kScenario;
  double driver_period_s = 0.01;
  double driver_timeout_s = 0.1;
  DriverFallbackParams driver_fallback;

  // [ecu]
  bool ecu = false;  ///< take wheel-cylinder pressures from HILRIG_ECU_BRAKE
  double ecu_period_s = 0.01;
  double ecu_timeout_s = 0.1;  ///< 10x the cycle unless configured

  // [lockstep]
  std::vector<std::string> lockstep_peers;  ///< names that answer every frame on HILRIG_FRAME_ACK
  double lockstep_timeout_s = 2.0;          ///< a peer silent this long stops the run

  // [spine]
  bool spine = true;  ///< accept state claims on HILRIG_STATE_OVERRIDE
  double spine_observer_pole = 0.5;
  double spine_timeout_s = 0.1;  ///< a claimed state silent this long goes back to the model

  // [can] (rig bridge, rig ecu)
  bool can = false;  ///< the table is present
  std::string can_iface = "vcan0";
  std::string can_dbc_file;  ///< resolved against the rig file's folder
  int can_bitrate_bps = 500000;
  std::string can_mapping_file;  ///< the LCM <-> DBC mapping, resolved like can_dbc_file
  bool mock_ecu_abs = true;      ///< the mock ECU's ABS switch (rig ecu, rig sim --mode fast)
  bool can_raw = true;           ///< republish every bus frame on HILRIG_CAN_RAW_<IFACE>
  int can_rt_priority = 0;       ///< SCHED_FIFO of rig bridge and rig ecu; 0 = normal
};

}  // namespace sim_core
