#pragma once
// Every hilrig LCM type, by name, with its generated C++ class (hilrig_lcmtypes_cpp). A type
// added to lcmtypes/ must be added here: TypeList.CoversEveryShippedLcmFile fails until it is.

#include <cstdint>
#include <string>
#include <vector>

#include "hilrig/abs_state_t.hpp"
#include "hilrig/can_frames_t.hpp"
#include "hilrig/can_stats_t.hpp"
#include "hilrig/driver_input_t.hpp"
#include "hilrig/ecu_brake_t.hpp"
#include "hilrig/frame_ack_t.hpp"
#include "hilrig/frame_stats_t.hpp"
#include "hilrig/heartbeat_t.hpp"
#include "hilrig/log_meta_t.hpp"
#include "hilrig/rig_event_t.hpp"
#include "hilrig/state_override_status_t.hpp"
#include "hilrig/state_override_t.hpp"
#include "hilrig/steering_feedback_t.hpp"
#include "hilrig/vehicle_state_t.hpp"

namespace hilrig::exporter::testing {

struct GeneratedType {
  std::string name;    // "hilrig.vehicle_state_t"
  std::uint64_t hash;  // the generated getHash()
};

#define HILRIG_EXPORT_TEST_TYPE(T) \
  { "hilrig." #T, static_cast<std::uint64_t>(hilrig::T::getHash()) }

inline std::vector<GeneratedType> AllGeneratedTypes() {
  return {
      HILRIG_EXPORT_TEST_TYPE(abs_state_t),
      HILRIG_EXPORT_TEST_TYPE(can_frames_t),
      HILRIG_EXPORT_TEST_TYPE(can_stats_t),
      HILRIG_EXPORT_TEST_TYPE(driver_input_t),
      HILRIG_EXPORT_TEST_TYPE(ecu_brake_t),
      HILRIG_EXPORT_TEST_TYPE(frame_ack_t),
      HILRIG_EXPORT_TEST_TYPE(frame_stats_t),
      HILRIG_EXPORT_TEST_TYPE(heartbeat_t),
      HILRIG_EXPORT_TEST_TYPE(log_meta_t),
      HILRIG_EXPORT_TEST_TYPE(rig_event_t),
      HILRIG_EXPORT_TEST_TYPE(state_override_status_t),
      HILRIG_EXPORT_TEST_TYPE(state_override_t),
      HILRIG_EXPORT_TEST_TYPE(steering_feedback_t),
      HILRIG_EXPORT_TEST_TYPE(vehicle_state_t),
  };
}

#undef HILRIG_EXPORT_TEST_TYPE

}  // namespace hilrig::exporter::testing
