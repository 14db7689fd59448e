#pragma once
/// @file
/// The two processes on the CAN bus:
/// - `rig ecu`: the mock ECU on a SocketCAN interface. It is clocked by the bus as an ABS ECU is
///   by its sensors: every WHEEL_SPEEDS frame is one control period (the DBC's cycle), in which
///   the ABS controller runs once and the hydraulic unit advances in 1 ms steps; it answers each
///   with ABS_PRESSURES (and ABS_STATUS at its own cycle), with counters and checksums.
/// - `rig bridge`: the rig side, as the mapping file says. In real time it sends the mapped
///   messages on its own clock at their cycle (the DBC's, or every vehicle state) with the latest
///   vehicle state from LCM, validates the ECU's frames and publishes the pressures and status
///   with their validity on HILRIG_ECU_BRAKE; when the ECU or the vehicle state goes silent it
///   says so on HILRIG_EVENT (ecu_timeout, vehicle_state_stale) and recovers when they return.
///   In lockstep it is the core's peer, on sim time: it answers a frame once the ECU has answered
///   the wheel speeds sent for it, so the three processes run deterministically at whatever
///   speed the machine allows. Either way every frame on the bus is republished on
///   HILRIG_CAN_RAW_<IFACE> (unless raw_frames is off) and the bus statistics on
///   HILRIG_CAN_STATS_<IFACE>.

#include <atomic>
#include <cstdint>
#include <ostream>
#include <string>

namespace hilrig {
class can_stats_t;
}

namespace hilrig::bridge {

struct BusProcessOptions {
  std::string iface = "vcan0";
  std::string dbc_path;
  std::string mapping_path;  ///< the LCM <-> DBC mapping (rigs/dbc/*.map.toml)
  std::string lcm_url;       ///< bridge only
  bool abs_enabled = true;   ///< ecu only
  bool lockstep = false;     ///< bridge only: answer frames on HILRIG_FRAME_ACK
  bool raw_frames = true;    ///< bridge only: every bus frame on HILRIG_CAN_RAW_<IFACE>
  std::string peer_name = "bridge";
  double seconds = 1e9;          ///< run at most this long
  double idle_exit_s = 3.0;      ///< leave after this long without traffic, once there was some
  double stats_period_s = 1.0;   ///< bridge only: bus statistics on HILRIG_CAN_STATS_<IFACE>
  double bitrate_bps = 500'000;  ///< bridge only: nominal bit rate for the bus load
  /// bridge only, real time: no vehicle state for this long stops the TX frames (the ECU sees
  /// its inputs time out, as it would with a broken sensor line) until states return.
  double state_timeout_s = 0.1;
  /// SCHED_FIFO priority of the process's thread (0: normal scheduling). A refusal is printed
  /// and the process runs on without it.
  int rt_priority = 0;
};

/// Bits of a classic data frame on the wire without stuffing: 47 + 8 len for 11-bit ids,
/// 67 + 8 len for 29-bit ids (SOF, arbitration, control, CRC, ACK, EOF and the 3-bit IFS).
int ClassicFrameBits(std::uint8_t len, bool extended);

/// "state=error-active load_pct=X frames_per_s=X bus=N tx=N tx_dropped=N backoffs=N rx=N
/// rx_dropped=N rejected=N (length=N checksum=N counter=N value=N) timeouts=N error_frames=N".
std::string FormatCanStats(const hilrig::can_stats_t& s);

/// The channel of an interface: prefix + upper-case iface ("HILRIG_CAN_STATS_", "vcan0" ->
/// "HILRIG_CAN_STATS_VCAN0").
std::string CanChannel(const char* prefix, const std::string& iface);

/// @throws std::runtime_error naming the interface or file on set-up failures.
int RunMockEcuProcess(const BusProcessOptions& opt, const std::atomic<bool>& stop,
                      std::ostream& out);
/// @throws std::runtime_error likewise.
int RunBridgeProcess(const BusProcessOptions& opt, const std::atomic<bool>& stop,
                     std::ostream& out);

}  // namespace hilrig::bridge
