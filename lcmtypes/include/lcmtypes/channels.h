#pragma once
/// @file
/// The LCM channel names of the rig (lcmtypes/README.md: who publishes, who subscribes, rate).
/// The channel's message type is named beside each. There is no default LCM URL here on purpose:
/// every URL is explicit in the rig file.

namespace hilrig::channels {

inline constexpr char kVehicleState[] = "HILRIG_VEHICLE_STATE";          ///< vehicle_state_t
inline constexpr char kDriverInput[] = "HILRIG_DRIVER_INPUT";            ///< driver_input_t
inline constexpr char kEcuBrake[] = "HILRIG_ECU_BRAKE";                  ///< ecu_brake_t
inline constexpr char kSteeringFeedback[] = "HILRIG_STEERING_FEEDBACK";  ///< steering_feedback_t
inline constexpr char kFrameStats[] = "HILRIG_FRAME_STATS";              ///< frame_stats_t
inline constexpr char kHeartbeat[] = "HILRIG_HEARTBEAT";                 ///< heartbeat_t
inline constexpr char kStateOverride[] = "HILRIG_STATE_OVERRIDE";        ///< state_override_t
inline constexpr char kStateOverrideStatus[] =
    "HILRIG_STATE_OVERRIDE_STATUS";                      ///< state_override_status_t
inline constexpr char kEvent[] = "HILRIG_EVENT";         ///< rig_event_t
inline constexpr char kFrameAck[] = "HILRIG_FRAME_ACK";  ///< frame_ack_t
inline constexpr char kLogMeta[] = "HILRIG_LOG_META";    ///< log_meta_t (first event of a log)
inline constexpr char kAbsState[] = "HILRIG_ABS_STATE";  ///< abs_state_t
/// Per CAN interface: the prefix plus the upper-case interface name (HILRIG_CAN_RAW_VCAN0).
inline constexpr char kCanRawPrefix[] = "HILRIG_CAN_RAW_";      ///< can_frames_t
inline constexpr char kCanStatsPrefix[] = "HILRIG_CAN_STATS_";  ///< can_stats_t

}  // namespace hilrig::channels
