// The LCM <-> DBC mapping files (rigs/dbc/*.map.toml): the shipped one loads and links; the rig
// packs frames, keeps cycles and applies counters/checksums as the mapping (not the code) says;
// received frames set ecu_brake_t's validity and status; bad mapping files are refused by file,
// line and a message that says what was expected. Expected bytes are worked out by hand from
// the DBC (rigs/dbc/hilrig_abs.dbc), cycles from its GenMsgCycleTime.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <limits>
#include <string>

#include "hil_bridge/checksum.h"
#include "hil_bridge/dbc_parser.h"
#include "hil_bridge/ecu_link.h"
#include "sim_core/config.h"

namespace hilrig::bridge {
namespace {

using sim_core::CanMapping;
using sim_core::ConfigError;
using sim_core::LoadCanMapping;
using testing::HasSubstr;

const std::string kSrc = HILRIG_SOURCE_DIR;
const std::string kShippedMap = kSrc + "/rigs/dbc/hilrig_abs.map.toml";

constexpr std::uint32_t kWheelSpeedsId = 0x1A0;
constexpr std::uint32_t kBrakeDemandId = 0x1A4;
constexpr std::uint32_t kPressuresId = 0x220;
constexpr std::uint32_t kStatusId = 0x224;

const dbc::Database& Db() {
  static const dbc::Database db = dbc::LoadDbcFile(kSrc + "/rigs/dbc/hilrig_abs.dbc");
  return db;
}
const CanMapping& Shipped() {
  static const CanMapping map = LoadCanMapping(kShippedMap);
  return map;
}

std::string ShippedText() {
  std::ifstream in(kShippedMap);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The shipped mapping with the first `from` replaced by `to`.
std::string ShippedWith(const std::string& from, const std::string& to) {
  std::string s = ShippedText();
  const std::size_t at = s.find(from);
  if (at == std::string::npos) {
    ADD_FAILURE() << "the shipped mapping has no \"" << from << "\"";
    return s;
  }
  return s.replace(at, from.size(), to);
}

// A mapping file in the temp directory, named after the running test (and this process, so that
// the build directories' test runs do not share files); removed when it goes out of scope (a
// CanMapping keeps only the name).
class TempMapping {
 public:
  explicit TempMapping(const std::string& text)
      : path_((std::filesystem::temp_directory_path() /
               (std::string("hilrig_can_mapping_") +
                testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
                std::to_string(::getpid()) + ".map.toml"))
                  .string()) {
    std::ofstream(path_) << text;
  }
  ~TempMapping() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  TempMapping(const TempMapping&) = delete;
  TempMapping& operator=(const TempMapping&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

CanMapping LoadText(const std::string& text) { return LoadCanMapping(TempMapping(text).path()); }

int CountId(const BusFrame* f, int n, std::uint32_t id) {
  int c = 0;
  for (int i = 0; i < n; ++i) c += f[i].id == id ? 1 : 0;
  return c;
}

// A car rolling at 20 m/s, no brake.
hilrig::vehicle_state_t Rolling() {
  hilrig::vehicle_state_t s{};
  s.speed_mps = 20.0;
  for (double& v : s.wheel_speed_mps) v = 20.0;
  return s;
}

// ------------------------------------------------------------------------ the shipped mapping

TEST(ShippedMapping, LoadsAndLinks) {
  const CanMapping& map = Shipped();
  ASSERT_EQ(map.tx.size(), 2u);
  ASSERT_EQ(map.rx.size(), 2u);
  const RigSide dut(Db(), map);
  ASSERT_EQ(dut.tx_count(), 2);
  ASSERT_EQ(dut.rx_count(), 2);
  EXPECT_EQ(dut.tx(0).msg->name, "WHEEL_SPEEDS");
  EXPECT_EQ(dut.tx(1).msg->name, "BRAKE_DEMAND");
  EXPECT_EQ(dut.rx(0).msg->name, "ABS_PRESSURES");
  EXPECT_EQ(dut.rx(1).msg->name, "ABS_STATUS");
  // timeout_s = 0.05 in the file; ABS_STATUS has none, so 10 x its 20 ms DBC cycle.
  EXPECT_DOUBLE_EQ(dut.rx(0).timeout_s, 0.05);
  EXPECT_DOUBLE_EQ(dut.rx(1).timeout_s, 0.2);
}

// WHEEL_SPEEDS by the DBC rules: speeds |v| * 3.6 km/h, raw = km/h / 0.0625, 12-bit Intel
// fields at bits 0, 12, 24, 36 (bit k is bit k%8 of byte k/8), counter in bits 48..51.
//   FL  10 m/s  -> 36 km/h -> raw 576  = 0x240: byte0 = 0x40, byte1 low nibble = 0x2
//   FR |-10| m/s -> 36 km/h -> raw 576 = 0x240: byte1 high nibble = 0x0, byte2 = 0x24
//   RL  20 m/s  -> 72 km/h -> raw 1152 = 0x480: byte3 = 0x80, byte4 low nibble = 0x4
//   RR 27.5 m/s -> 99 km/h -> raw 1584 = 0x630: byte4 high nibble = 0x0, byte5 = 0x63
// CRC-8/SAE-J1850 of bytes 0..6 (poly 0x1D, init/xor-out 0xFF), by a separate bitwise
// implementation (Python, checked on "123456789" -> 0x4B): 0x54 with counter 0, 0x49 with 1.
TEST(RigTransmit, WheelSpeedsFrameByHand) {
  RigSide dut(Db(), Shipped());
  hilrig::vehicle_state_t s{};
  s.wheel_speed_mps[0] = 10.0;
  s.wheel_speed_mps[1] = -10.0;
  s.wheel_speed_mps[2] = 20.0;
  s.wheel_speed_mps[3] = 27.5;
  const std::uint8_t expected[7] = {0x40, 0x02, 0x24, 0x80, 0x04, 0x63, 0x00};
  for (int k = 0; k < 2; ++k) {
    BusFrame out[RigSide::kMaxMessages];
    const int n = dut.Transmit(k * 0.005, s, true, out);
    ASSERT_GE(n, 1);
    const BusFrame& f = out[0];
    ASSERT_EQ(f.id, kWheelSpeedsId);
    EXPECT_FALSE(f.extended);
    ASSERT_EQ(f.len, 8);
    for (int b = 0; b < 6; ++b) EXPECT_EQ(f.data[b], expected[b]) << "frame " << k << " byte " << b;
    EXPECT_EQ(f.data[6], k) << "counter nibble: 0 on the first frame, 1 on the next";
    EXPECT_EQ(f.data[7], checksum::Crc8SaeJ1850(std::span<const std::uint8_t>(f.data.data(), 7)));
    EXPECT_EQ(f.data[7], k == 0 ? 0x54 : 0x49);
  }
}

// A value the DBC cannot carry is not sent as a frame of zeros with a valid CRC: the frame is
// left out (counted), and the counter does not advance, so the receiver sees a gap.
TEST(RigTransmit, ANonFiniteValueSendsNoFrame) {
  RigSide dut(Db(), Shipped());
  hilrig::vehicle_state_t s{};
  s.wheel_speed_mps[0] = std::numeric_limits<double>::quiet_NaN();
  BusFrame out[RigSide::kMaxMessages];
  const int n = dut.Transmit(0.0, s, true, out);
  ASSERT_EQ(n, 1);
  EXPECT_EQ(out[0].id, kBrakeDemandId);
  EXPECT_EQ(dut.tx(0).rx.bad_value, 1);
  s.wheel_speed_mps[0] = 10.0;
  ASSERT_GE(dut.Transmit(0.005, s, true, out), 1);
  EXPECT_EQ(out[0].id, kWheelSpeedsId);
  EXPECT_EQ(out[0].data[6], 0) << "the counter of the frame left out was not used";
}

// Transmit every 1 ms for 100 ms (t = 0 .. 0.099): DBC cycles 5 ms and 10 ms give 20 and 10.
TEST(RigTransmit, DbcCycles) {
  RigSide dut(Db(), Shipped());
  int ws = 0, bd = 0;
  for (int k = 0; k < 100; ++k) {
    BusFrame out[RigSide::kMaxMessages];
    const int n = dut.Transmit(k * 0.001, Rolling(), true, out);
    ws += CountId(out, n, kWheelSpeedsId);
    bd += CountId(out, n, kBrakeDemandId);
  }
  EXPECT_EQ(ws, 20);
  EXPECT_EQ(bd, 10);
  EXPECT_EQ(dut.frames_sent(), 30);
}

TEST(RigTransmit, FrameCycleSendsOnlyWithANewState) {
  RigSide dut(Db(), LoadText(ShippedWith("cycle = \"dbc\"  # 5 ms", "cycle = \"frame\"")));
  int ws = 0, bd = 0;
  for (int k = 0; k < 100; ++k) {
    const bool new_state = k % 4 == 0;  // a vehicle state every 4 ms: 25 in 100 ms
    BusFrame out[RigSide::kMaxMessages];
    const int n = dut.Transmit(k * 0.001, Rolling(), new_state, out);
    const int here = CountId(out, n, kWheelSpeedsId);
    EXPECT_EQ(here, new_state ? 1 : 0) << "call " << k;
    ws += here;
    bd += CountId(out, n, kBrakeDemandId);
  }
  EXPECT_EQ(ws, 25);
  EXPECT_EQ(bd, 10) << "BRAKE_DEMAND keeps its 10 ms DBC cycle";
}

TEST(RigTransmit, FixedCycleInSeconds) {
  RigSide dut(Db(), LoadText(ShippedWith("cycle = \"dbc\"  # 5 ms", "cycle = 0.02")));
  int ws = 0;
  for (int k = 0; k < 100; ++k) {
    BusFrame out[RigSide::kMaxMessages];
    ws += CountId(out, dut.Transmit(k * 0.001, Rolling(), true, out), kWheelSpeedsId);
  }
  EXPECT_EQ(ws, 5) << "20 ms: t = 0, 20, 40, 60, 80 ms";
}

// ------------------------------------------------------------------------ protections

// Rig -> ECU -> rig every 1 ms for t = 0 .. 50 ms; counts the rig's WHEEL_SPEEDS frames and the
// ECU's ABS_PRESSURES frames.
struct Traffic {
  int wheel_speeds = 0, pressures = 0, status = 0;
};
Traffic Exchange(RigSide& rig, MockEcu& ecu) {
  Traffic n;
  for (int k = 0; k <= 50; ++k) {
    const double t = k * 0.001;
    BusFrame f[RigSide::kMaxMessages];
    const int n_rig = rig.Transmit(t, Rolling(), true, f);
    n.wheel_speeds += CountId(f, n_rig, kWheelSpeedsId);
    for (int i = 0; i < n_rig; ++i) ecu.Receive(f[i], t);
    ecu.Step(t, 0.001);
    const int n_ecu = ecu.Transmit(t, f);
    n.pressures += CountId(f, n_ecu, kPressuresId);
    n.status += CountId(f, n_ecu, kStatusId);
    for (int i = 0; i < n_ecu; ++i) rig.Receive(f[i], t);
  }
  return n;
}

const char* kCrcWheelSpeeds = "checksum = { kind = \"crc8_sae_j1850\", byte = 7 }";
const char* kSumWheelSpeeds = "checksum = { kind = \"sum8\", byte = 7 }";

TEST(MappingProtection, Sum8FramesCarryASum) {
  RigSide dut(Db(), LoadText(ShippedWith(kCrcWheelSpeeds, kSumWheelSpeeds)));
  BusFrame out[RigSide::kMaxMessages];
  ASSERT_GE(dut.Transmit(0.0, Rolling(), true, out), 1);
  ASSERT_EQ(out[0].id, kWheelSpeedsId);
  EXPECT_EQ(out[0].data[7], checksum::Sum8(std::span<const std::uint8_t>(out[0].data.data(), 7)));
}

TEST(MappingProtection, BothEndsOnOneMappingAgree) {
  const CanMapping map = LoadText(ShippedWith(kCrcWheelSpeeds, kSumWheelSpeeds));
  RigSide rig(Db(), map);
  MockEcu dut(Db(), map, AbsParams{}, HydraulicParams{}, true);
  const Traffic n = Exchange(rig, dut);
  EXPECT_EQ(n.wheel_speeds, 11) << "5 ms cycle over t = 0 .. 50 ms";
  EXPECT_EQ(dut.frames_rejected(), 0);
  EXPECT_GT(dut.abs().reference_speed_mps, 0.0) << "the ECU took the wheel speeds";
  EXPECT_EQ(rig.frames_rejected(), 0);
  EXPECT_EQ(rig.frames_received(), n.pressures + n.status);
  EXPECT_EQ(n.pressures + n.status, 11 + 3) << "5 ms and 20 ms cycles over t = 0 .. 50 ms";
}

TEST(MappingProtection, AnEcuOnTheShippedMappingRefusesSum8Frames) {
  RigSide rig(Db(), LoadText(ShippedWith(kCrcWheelSpeeds, kSumWheelSpeeds)));
  MockEcu dut(Db(), Shipped(), AbsParams{}, HydraulicParams{}, true);
  const Traffic n = Exchange(rig, dut);
  EXPECT_GT(dut.frames_rejected(), 0);
  EXPECT_EQ(dut.frames_rejected(), n.wheel_speeds) << "every WHEEL_SPEEDS frame, no other";
  EXPECT_EQ(dut.abs().reference_speed_mps, 0.0) << "no wheel speed reached the controller";
}

// `counter` is optional: without one there is no sequence to check, and every frame whose
// checksum is right is taken (not every other one as a "repeated counter 0").
TEST(MappingProtection, MessagesWithoutACounterAreTakenEveryFrame) {
  std::string text = ShippedWith("counter = \"AbsStatus_Counter\"\n", "");
  const std::string bd_counter = "counter = \"BrakeDemand_Counter\"\n";
  text.erase(text.find(bd_counter), bd_counter.size());
  const CanMapping map = LoadText(text);
  ASSERT_TRUE(FindMapped(map, false, "ABS_STATUS").counter.empty());
  ASSERT_TRUE(FindMapped(map, true, "BRAKE_DEMAND").counter.empty());
  RigSide dut(Db(), map);
  MockEcu ecu(Db(), map, AbsParams{}, HydraulicParams{}, true);
  const Traffic n = Exchange(dut, ecu);
  EXPECT_EQ(n.status, 3) << "20 ms cycle over t = 0 .. 50 ms";
  EXPECT_EQ(dut.rx_totals().bad_counter, 0);
  EXPECT_EQ(dut.rx_totals().ok, n.pressures + n.status);
  EXPECT_EQ(ecu.frames_rejected(), 0) << "BRAKE_DEMAND every 10 ms, no counter";
}

// With data_id_mode "both" the E2E CRC starts with the data ID's low byte (0x20 vs 0x21); the
// CRC register update is a bijection for the bytes that follow, so every frame's CRC differs.
TEST(MappingProtection, AnotherE2eDataIdRefusesEveryPressureFrame) {
  RigSide dut(Db(), LoadText(ShippedWith("data_id = 0x0220", "data_id = 0x0221")));
  MockEcu ecu(Db(), Shipped(), AbsParams{}, HydraulicParams{}, true);
  const Traffic n = Exchange(dut, ecu);
  EXPECT_EQ(n.pressures, 11);
  EXPECT_EQ(dut.rx_totals().bad_checksum, n.pressures);
  EXPECT_EQ(dut.rx_totals().ok, n.status) << "ABS_STATUS is still taken";
  EXPECT_FALSE(dut.pressures_fresh(0.05));
  EXPECT_EQ(ecu.frames_rejected(), 0) << "the rig's own frames are unchanged";
}

// ------------------------------------------------------------------------ ecu_brake_t

// A mock ECU on the shipped mapping feeding a rig side: ABS_PRESSURES every 5 ms, ABS_STATUS
// every 20 ms (DBC GenMsgCycleTime); a test chooses which of them reach the rig.
class RigFill : public testing::Test {
 protected:
  RigFill() : ecu_(Db(), Shipped(), AbsParams{}, HydraulicParams{}, true), dut_(Db(), Shipped()) {}

  // ECU frames due at k ms, those asked for passed to the rig.
  void Feed(int k, bool pressures, bool status) {
    const double t = k * 0.001;
    ecu_.Step(t, 0.001);
    BusFrame f[2];
    const int n = ecu_.Transmit(t, f);
    for (int i = 0; i < n; ++i) {
      if ((f[i].id == kPressuresId && pressures) || (f[i].id == kStatusId && status)) {
        EXPECT_EQ(dut_.Receive(f[i], t), RigSide::RxResult::kAccepted) << "at " << k << " ms";
      }
    }
  }
  hilrig::ecu_brake_t Filled(int k) const {
    hilrig::ecu_brake_t b{};
    dut_.Fill(k * 0.001, &b);
    return b;
  }

  MockEcu ecu_;
  RigSide dut_;
};

TEST_F(RigFill, OffBeforeAnyEcuFrame) {
  const hilrig::ecu_brake_t b = Filled(0);
  EXPECT_EQ(b.status, hilrig::ecu_brake_t::OFF);
  for (int i = 0; i < 4; ++i) EXPECT_FALSE(b.pressure_valid[i]) << i;
  EXPECT_FALSE(b.status_valid);
}

TEST_F(RigFill, OkWithPressuresAndStatus) {
  for (int k = 0; k <= 40; ++k) Feed(k, true, true);
  const hilrig::ecu_brake_t b = Filled(40);
  EXPECT_EQ(b.status, hilrig::ecu_brake_t::OK);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(b.pressure_valid[i]) << i;
  EXPECT_TRUE(b.status_valid);
  EXPECT_EQ(b.fault_code, 0);
}

// ABS_STATUS last arrives at 40 ms; its timeout is 10 x 20 ms, so it is stale after 240 ms.
TEST_F(RigFill, DegradedWhenOnlyTheStatusGoesStale) {
  for (int k = 0; k <= 40; ++k) Feed(k, true, true);
  for (int k = 41; k <= 230; ++k) Feed(k, true, false);
  EXPECT_EQ(Filled(230).status, hilrig::ecu_brake_t::OK) << "status 190 ms old";
  for (int k = 231; k <= 250; ++k) Feed(k, true, false);
  const hilrig::ecu_brake_t b = Filled(250);
  EXPECT_EQ(b.status, hilrig::ecu_brake_t::DEGRADED) << "status 210 ms old";
  EXPECT_FALSE(b.status_valid);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(b.pressure_valid[i]) << i;
}

// ABS_PRESSURES last arrives at 40 ms; timeout_s = 0.05 in the shipped file, so stale after
// 90 ms. ABS_STATUS keeps coming, so only the pressure message times out.
TEST_F(RigFill, OffWhenPressuresStopAndTheTimeoutCountsOnce) {
  for (int k = 0; k <= 40; ++k) Feed(k, true, true);
  int timeouts_by_85 = 0, timeouts = 0;
  for (int k = 41; k <= 200; ++k) {
    Feed(k, false, true);
    timeouts += dut_.UpdateTimeouts(k * 0.001);
    if (k == 85) {
      timeouts_by_85 = timeouts;
      EXPECT_EQ(Filled(85).status, hilrig::ecu_brake_t::OK) << "pressures 45 ms old";
    }
    if (k == 95) {
      const hilrig::ecu_brake_t b = Filled(95);
      EXPECT_EQ(b.status, hilrig::ecu_brake_t::OFF) << "pressures 55 ms old";
      for (int i = 0; i < 4; ++i) EXPECT_FALSE(b.pressure_valid[i]) << i;
      EXPECT_TRUE(b.status_valid);
      EXPECT_EQ(timeouts, 1);
    }
  }
  EXPECT_EQ(timeouts_by_85, 0);
  EXPECT_EQ(timeouts, 1) << "one silence, one timeout";
  EXPECT_EQ(dut_.rx_totals().timeouts, 1);
  EXPECT_FALSE(dut_.pressures_fresh(0.2));
}

// FaultCode is 16 bits Intel at bit 16: bytes 2 (low) and 3 (high). ABS_STATUS's checksum is
// the XOR of bytes 0..6 in byte 7 (the mapping's xor8).
TEST_F(RigFill, FaultWithAFaultCode) {
  for (int k = 0; k < 20; ++k) Feed(k, true, true);
  ASSERT_EQ(Filled(19).status, hilrig::ecu_brake_t::OK);
  ecu_.Step(0.020, 0.001);
  BusFrame f[2];
  const int n = ecu_.Transmit(0.020, f);  // both are due at 20 ms
  ASSERT_EQ(n, 2);
  ASSERT_EQ(f[1].id, kStatusId);
  BusFrame status = f[1];
  status.data[2] = 0x34;
  status.data[3] = 0x12;
  status.data[7] = checksum::Xor8(std::span<const std::uint8_t>(status.data.data(), 7));
  ASSERT_EQ(dut_.Receive(f[0], 0.020), RigSide::RxResult::kAccepted);
  ASSERT_EQ(dut_.Receive(status, 0.020), RigSide::RxResult::kAccepted);
  const hilrig::ecu_brake_t b = Filled(20);
  EXPECT_EQ(b.status, hilrig::ecu_brake_t::FAULT);
  EXPECT_EQ(b.fault_code, 0x1234);
  EXPECT_TRUE(b.status_valid);
  for (int i = 0; i < 4; ++i) {
    EXPECT_FALSE(b.pressure_valid[i]) << "ecu_brake_t.lcm: FAULT, pressures must not be used";
  }
}

// ------------------------------------------------------------------------ bad mapping files

struct Refusal {
  bool thrown = false;
  std::string what, file;
  int line = 0;
};

// Refused by LoadCanMapping (the file itself).
Refusal LoadRefusal(const std::string& text) {
  const TempMapping file(text);
  try {
    LoadCanMapping(file.path());
  } catch (const ConfigError& e) {
    return {true, e.what(), e.file(), e.line()};
  }
  return {};
}

// Loaded, then refused by RigSide (LinkMessage: against the DBC and the LCM types).
Refusal LinkRefusal(const std::string& text) {
  CanMapping map;
  try {
    map = LoadText(text);
  } catch (const ConfigError& e) {
    ADD_FAILURE() << "refused by the loader rather than at link time: " << e.what();
    return {};
  }
  try {
    RigSide rig(Db(), map);
  } catch (const ConfigError& e) {
    return {true, e.what(), e.file(), e.line()};
  }
  return {};
}

// A valid TX entry, line by line (the comments give the line numbers the cases expect).
std::string Tx(const std::string& message = "WHEEL_SPEEDS",
               const std::string& counter = "WheelSpeeds_Counter",
               const std::string& checksum = "{ kind = \"crc8_sae_j1850\", byte = 7 }",
               const std::string& signal = "WheelSpeed_FL",
               const std::string& field = "wheel_speed_mps[0]",
               const std::string& cycle = "\"dbc\"") {
  return "[[tx]]\n"  // 1
         "message = \"" +
         message +
         "\"\n"  // 2
         "cycle = " +
         cycle +
         "\n"  // 3
         "counter = \"" +
         counter +
         "\"\n"  // 4
         "checksum = " +
         checksum +
         "\n"             // 5
         "signals = [\n"  // 6
         "  { signal = \"" +
         signal + "\", field = \"" + field +
         "\" },\n"  // 7
         "]\n";     // 8
}
// Link-time errors about message, cycle, counter and checksum point at the entry's [[tx]]/[[rx]]
// line: CanMessageMap records that line only (signals record their own).
constexpr int kHeaderLine = 1, kSignalLine = 7;

#define EXPECT_REFUSED(r, line_no, text)                     \
  do {                                                       \
    ASSERT_TRUE((r).thrown) << "accepted";                   \
    EXPECT_THAT((r).what, HasSubstr("hilrig_can_mapping_")); \
    EXPECT_THAT((r).file, HasSubstr(".map.toml"));           \
    EXPECT_EQ((r).line, line_no) << (r).what;                \
    EXPECT_THAT((r).what, HasSubstr(text));                  \
  } while (0)

TEST(BadMapping, TheBaseEntryIsValid) {
  const std::string text = Tx();
  EXPECT_FALSE(LinkRefusal(text).thrown) << LinkRefusal(text).what;
}

TEST(BadMapping, UnknownMessage) {
  const Refusal r = LinkRefusal(Tx("WHEEL_SPEED"));
  EXPECT_REFUSED(r, kHeaderLine, "expected a message of the DBC");
  EXPECT_THAT(r.what, HasSubstr("got \"WHEEL_SPEED\""));
}

TEST(BadMapping, UnknownSignal) {
  const Refusal r = LinkRefusal(Tx("WHEEL_SPEEDS", "WheelSpeeds_Counter",
                                   "{ kind = \"crc8_sae_j1850\", byte = 7 }", "WheelSpeed_XX"));
  EXPECT_REFUSED(r, kSignalLine, "expected a signal of WHEEL_SPEEDS");
  EXPECT_THAT(r.what, HasSubstr("got \"WheelSpeed_XX\""));
}

TEST(BadMapping, UnknownStateFieldInTx) {
  for (const char* field : {"wheel_speed_mps[4]", "nonsense"}) {
    const Refusal r =
        LinkRefusal(Tx("WHEEL_SPEEDS", "WheelSpeeds_Counter",
                       "{ kind = \"crc8_sae_j1850\", byte = 7 }", "WheelSpeed_FL", field));
    EXPECT_REFUSED(r, kSignalLine, "expected a numeric vehicle_state_t field");
    EXPECT_THAT(r.what, HasSubstr(std::string("got \"") + field + "\""));
  }
}

TEST(BadMapping, UnknownEcuBrakeFieldInRx) {
  const std::string text =
      "[[rx]]\n"                                                         // 1
      "message = \"ABS_STATUS\"\n"                                       // 2
      "signals = [\n"                                                    // 3
      "  { signal = \"AbsActive_FL\", field = \"abs_active[0]\" },\n"    // 4
      "  { signal = \"AbsWarningLamp\", field = \"warning_light\" },\n"  // 5
      "]\n";
  const Refusal r = LinkRefusal(text);
  EXPECT_REFUSED(r, 5, "expected an ecu_brake_t field");
  EXPECT_THAT(r.what, HasSubstr("got \"warning_light\""));
}

TEST(BadMapping, CounterThatDoesNotExist) {
  const Refusal r = LinkRefusal(Tx("WHEEL_SPEEDS", "WheelSpeeds_Cnt"));
  EXPECT_REFUSED(r, kHeaderLine, "counter: expected a signal of WHEEL_SPEEDS");
  EXPECT_THAT(r.what, HasSubstr("got \"WheelSpeeds_Cnt\""));
}

TEST(BadMapping, CounterThatIsNotAnIntegerSignal) {
  // WheelSpeed_RR has factor 0.0625.
  const Refusal scaled = LinkRefusal(Tx("WHEEL_SPEEDS", "WheelSpeed_RR"));
  EXPECT_REFUSED(scaled, kHeaderLine, "expected an unsigned integer signal");
  EXPECT_THAT(scaled.what, HasSubstr("WheelSpeed_RR is not"));
  // ECU_IDENT.ControlPeriod is an IEEE float (SIG_VALTYPE_ 1).
  const std::string text =
      "[[rx]]\n"                       // 1
      "message = \"ECU_IDENT\"\n"      // 2
      "counter = \"ControlPeriod\"\n"  // 3
      "signals = [ { signal = \"SoftwareVersion\", field = \"fault_code\" } ]\n";
  const Refusal floating = LinkRefusal(text);
  EXPECT_REFUSED(floating, 1, "expected an unsigned integer signal");
  EXPECT_THAT(floating.what, HasSubstr("ControlPeriod is not"));
}

TEST(BadMapping, ChecksumByteOutsideTheMessage) {
  const Refusal r = LinkRefusal(
      Tx("WHEEL_SPEEDS", "WheelSpeeds_Counter", "{ kind = \"crc8_sae_j1850\", byte = 8 }"));
  EXPECT_REFUSED(r, kHeaderLine, "expected the checksum byte (8) inside");
  EXPECT_THAT(r.what, HasSubstr("8-byte message"));
}

TEST(BadMapping, DbcCycleWithoutACycleTimeInTheDbc) {
  // Straight through LinkMessage: ABS_DIAG has no GenMsgCycleTime.
  const CanMapping map =
      LoadText(Tx("ABS_DIAG", "DiagPage", "{ kind = \"none\" }", "SupplyVoltage", "engine_rpm"));
  ASSERT_EQ(map.tx.size(), 1u);
  try {
    LinkMessage(Db(), map.tx[0], map.source_file);
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("hilrig_can_mapping_"));
    EXPECT_EQ(e.line(), kHeaderLine) << e.what();
    EXPECT_THAT(e.what(), HasSubstr("the DBC gives no GenMsgCycleTime for ABS_DIAG"));
  }
  // "frame" is fine for it.
  EXPECT_FALSE(LinkRefusal(Tx("ABS_DIAG", "DiagPage", "{ kind = \"none\" }", "SupplyVoltage",
                              "engine_rpm", "\"frame\""))
                   .thrown);
}

TEST(BadMapping, SameMessageTwice) {
  const std::string text = Tx() + Tx();  // the second [[tx]] starts at line 9
  const Refusal r = LoadRefusal(text);
  EXPECT_REFUSED(r, 9, "message WHEEL_SPEEDS is mapped twice (first at line 1)");
}

TEST(BadMapping, SyntaxError) {
  const std::string text =
      "[[tx]]\n"                     // 1
      "message = \"WHEEL_SPEEDS\n";  // 2: unterminated string
  const Refusal r = LoadRefusal(text);
  EXPECT_REFUSED(r, 2, "TOML syntax error");
}

TEST(BadMapping, UnknownKeyInASignalTable) {
  const std::string text =
      "[[tx]]\n"                                                                           // 1
      "message = \"WHEEL_SPEEDS\"\n"                                                       // 2
      "signals = [\n"                                                                      // 3
      "  { signal = \"WheelSpeed_FL\", field = \"wheel_speed_mps[0]\" },\n"                // 4
      "  { signal = \"WheelSpeed_FR\", field = \"wheel_speed_mps[1]\", factor = 3.6 },\n"  // 5
      "]\n";
  const Refusal r = LoadRefusal(text);
  EXPECT_REFUSED(r, 5, "unknown key");
  EXPECT_THAT(r.what, HasSubstr("factor"));
  EXPECT_THAT(r.what, HasSubstr("scale"));  // the accepted keys are listed
}

TEST(BadMapping, ChecksumWithoutAKind) {
  const Refusal r = LoadRefusal(Tx("WHEEL_SPEEDS", "WheelSpeeds_Counter", "{ byte = 7 }"));
  EXPECT_REFUSED(r, 5, "missing");
  EXPECT_THAT(r.what, HasSubstr("checksum.kind"));
}

TEST(BadMapping, E2eWithACounterSignal) {
  const std::string text =
      "[[rx]]\n"                              // 1
      "message = \"ABS_PRESSURES\"\n"         // 2
      "counter = \"AbsPressures_Counter\"\n"  // 3
      "checksum = { kind = \"e2e_p01\", data_id = 0x0220, crc_offset_bits = 56, "
      "counter_offset_bits = 48 }\n"  // 4
      "signals = [ { signal = \"WheelCylPressure_FL\", field = \"pressure_bar[0]\" } ]\n";
  const Refusal r = LoadRefusal(text);
  EXPECT_REFUSED(r, 3, "expected no counter signal with checksum e2e_p01");
}

}  // namespace
}  // namespace hilrig::bridge
