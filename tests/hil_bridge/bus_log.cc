// bus_log LOG: an LCM log (lcm-logger's format) of a rig with the CAN bridge, as text lines for
// the bus tests' awk checks, one per event, in log order:
//   STATE <utime> <frame> <sim_time_s> <abs_available>
//   ECU <utime> <status> <pressure_valid fl fr rl rr as 0/1 digits> <status_valid> <p_fl> <p_fr>
//   RAW <utime> <id hex> <TX|RX> <len> <data hex>            (HILRIG_CAN_RAW_*, per frame)
//   STATS <utime> <load_pct> <frames_per_s> <bus_frames> <tx> <rx> <rejected> <bad_length>
//         <bad_checksum> <bad_counter> <timeouts> <rx_dropped>   (HILRIG_CAN_STATS_*)
//   EVENT <utime> <source> <kind> <text>
// utime: the message's own (for RAW the kernel receive time), microseconds since the epoch.
#include <lcm/eventlog.h>

#include <cinttypes>
#include <cstdio>
#include <cstring>

#include "hilrig/can_frames_t.hpp"
#include "hilrig/can_stats_t.hpp"
#include "hilrig/ecu_brake_t.hpp"
#include "hilrig/rig_event_t.hpp"
#include "hilrig/vehicle_state_t.hpp"

namespace {

bool Starts(const char* s, const char* prefix) {
  return std::strncmp(s, prefix, std::strlen(prefix)) == 0;
}

template <class M>
bool Decode(const lcm_eventlog_event_t& e, M* m) {
  return m->decode(e.data, 0, static_cast<int>(e.datalen)) >= 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: bus_log LOG\n");
    return 2;
  }
  lcm_eventlog_t* log = lcm_eventlog_create(argv[1], "r");
  if (!log) {
    std::fprintf(stderr, "bus_log: cannot open %s\n", argv[1]);
    return 1;
  }
  int undecodable = 0;
  while (lcm_eventlog_event_t* e = lcm_eventlog_read_next_event(log)) {
    const char* ch = e->channel;
    if (std::strcmp(ch, "HILRIG_VEHICLE_STATE") == 0) {
      hilrig::vehicle_state_t m;
      if (!Decode(*e, &m)) {
        ++undecodable;
      } else {
        std::printf("STATE %" PRId64 " %" PRId64 " %.4f %d\n", m.utime, m.frame, m.sim_time_s,
                    m.abs_available);
      }
    } else if (std::strcmp(ch, "HILRIG_ECU_BRAKE") == 0) {
      hilrig::ecu_brake_t m;
      if (!Decode(*e, &m)) {
        ++undecodable;
      } else {
        std::printf("ECU %" PRId64 " %d %d%d%d%d %d %.2f %.2f\n", m.utime, m.status,
                    m.pressure_valid[0] ? 1 : 0, m.pressure_valid[1] ? 1 : 0,
                    m.pressure_valid[2] ? 1 : 0, m.pressure_valid[3] ? 1 : 0,
                    m.status_valid ? 1 : 0, m.pressure_bar[0], m.pressure_bar[1]);
      }
    } else if (Starts(ch, "HILRIG_CAN_RAW_")) {
      hilrig::can_frames_t m;
      if (!Decode(*e, &m)) {
        ++undecodable;
      } else {
        int at = 0;
        for (int k = 0; k < m.n; ++k) {
          std::printf("RAW %" PRId64 " %X %s %d ", m.t_us[k], static_cast<unsigned>(m.id[k]),
                      (m.flags[k] & hilrig::can_frames_t::TX) ? "TX" : "RX", m.len[k]);
          for (int i = 0; i < m.len[k] && at + i < m.n_data; ++i)
            std::printf("%02X", m.data[at + i]);
          at += m.len[k];
          std::printf("\n");
        }
      }
    } else if (Starts(ch, "HILRIG_CAN_STATS_")) {
      hilrig::can_stats_t m;
      if (!Decode(*e, &m)) {
        ++undecodable;
      } else {
        std::printf("STATS %" PRId64 " %.3f %.1f %" PRId64 " %" PRId64 " %" PRId64 " %" PRId64
                    " %" PRId64 " %" PRId64 " %" PRId64 " %" PRId64 " %" PRId64 "\n",
                    m.utime, m.load_pct, m.frames_per_s, m.bus_frames, m.tx_frames, m.rx_frames,
                    m.rx_rejected, m.rx_bad_length, m.rx_bad_checksum, m.rx_bad_counter,
                    m.rx_timeouts, m.rx_dropped);
      }
    } else if (std::strcmp(ch, "HILRIG_EVENT") == 0) {
      hilrig::rig_event_t m;
      if (!Decode(*e, &m)) {
        ++undecodable;
      } else {
        std::printf("EVENT %" PRId64 " %s %s %s\n", m.utime, m.source.c_str(), m.kind.c_str(),
                    m.text.c_str());
      }
    }
    lcm_eventlog_free_event(e);
  }
  lcm_eventlog_destroy(log);
  if (undecodable > 0) std::fprintf(stderr, "bus_log: %d undecodable messages\n", undecodable);
  return undecodable == 0 ? 0 : 1;
}
