// The bridge's bus statistics: frame bit counts for the load figure, the stats text, the channel.
#include <gtest/gtest.h>

#include "hil_bridge/bus_processes.h"
#include "hilrig/can_stats_t.hpp"
#include "lcmtypes/channels.h"

namespace hilrig::bridge {
namespace {

// Classic CAN without stuff bits: 47 bits of overhead with an 11-bit id (SOF, id, RTR, IDE, r0,
// DLC 4, CRC 15 + delimiter, ACK 2, EOF 7, IFS 3) and 67 with a 29-bit id, plus 8 per byte.
TEST(BusStats, FrameBits) {
  EXPECT_EQ(ClassicFrameBits(8, false), 111);
  EXPECT_EQ(ClassicFrameBits(0, false), 47);
  EXPECT_EQ(ClassicFrameBits(8, true), 131);
}

TEST(BusStats, TextAndChannel) {
  hilrig::can_stats_t s{};
  s.state = hilrig::can_stats_t::ERROR_PASSIVE;
  s.load_pct = 12.345;
  s.frames_per_s = 600.04;
  s.bus_frames = 30;
  s.tx_frames = 10;
  s.tx_dropped = 1;
  s.tx_backoffs = 5;
  s.rx_frames = 20;
  s.rx_dropped = 4;
  s.rx_rejected = 10;
  s.rx_bad_length = 1;
  s.rx_bad_checksum = 2;
  s.rx_bad_counter = 3;
  s.rx_bad_value = 4;
  s.rx_timeouts = 6;
  s.error_frames = 7;
  EXPECT_EQ(FormatCanStats(s),
            "state=error-passive load_pct=12.35 frames_per_s=600.0 bus=30 tx=10 tx_dropped=1 "
            "backoffs=5 rx=20 rx_dropped=4 rejected=10 (length=1 checksum=2 counter=3 value=4) "
            "timeouts=6 error_frames=7");
  EXPECT_EQ(CanChannel(hilrig::channels::kCanStatsPrefix, "vcan0"), "HILRIG_CAN_STATS_VCAN0");
  EXPECT_EQ(CanChannel(hilrig::channels::kCanRawPrefix, "can1"), "HILRIG_CAN_RAW_CAN1");
}

}  // namespace
}  // namespace hilrig::bridge
