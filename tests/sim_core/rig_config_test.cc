// Rig files (rigs/rigs/*.toml and the test rigs) load, and bad ones are refused by file, line
// and key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "sim_core/config.h"

namespace sim_core {
namespace {

const std::string kSrc = HILRIG_SOURCE_DIR;

TEST(ConfigRig, EveryShippedRigLoads) {
  for (const char* dir : {"/rigs/rigs", "/tests/core/rigs", "/tests/hil_bridge/rigs"}) {
    for (const auto& e : std::filesystem::directory_iterator(kSrc + dir)) {
      if (e.path().extension() != ".toml") continue;
      EXPECT_NO_THROW(LoadRig(e.path().string())) << e.path();
    }
  }
}

TEST(ConfigRig, TheMockEcuRigNamesItsBus) {
  const RigParams r = LoadRig(kSrc + "/rigs/rigs/vcan_mock_ecu.toml");
  EXPECT_TRUE(r.can);
  EXPECT_EQ(r.can_iface, "vcan0");
  EXPECT_TRUE(std::filesystem::exists(r.can_dbc_file)) << r.can_dbc_file;
  EXPECT_TRUE(std::filesystem::exists(r.can_mapping_file)) << r.can_mapping_file;
  EXPECT_TRUE(r.mock_ecu_abs);
  EXPECT_TRUE(r.can_raw);
  EXPECT_EQ(r.can_rt_priority, 70);
  // Without a mapping key the mapping beside the DBC is taken, and the ABS switch is read.
  const RigParams off = LoadRig(kSrc + "/tests/hil_bridge/rigs/vcan_abs_off.toml");
  EXPECT_FALSE(off.mock_ecu_abs);
  EXPECT_EQ(std::filesystem::path(off.can_mapping_file).filename(), "hilrig_abs.map.toml");
  EXPECT_TRUE(r.ecu);
  EXPECT_DOUBLE_EQ(r.ecu_timeout_s, 0.05);
  EXPECT_EQ(r.rt_priority, 80);
  const RigParams p = LoadRig(kSrc + "/rigs/rigs/can0_physical_ecu.toml");
  EXPECT_EQ(p.can_iface, "can0");
  EXPECT_EQ(p.driver_source, RigParams::DriverSource::kLcm);
}

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path) << text;
  return path;
}

const char* kBase = R"(name = "t"
[lcm]
url = "udpm://239.255.76.67:7667?ttl=0"
[realtime]
priority = 0
cpu = -1
lock_memory = true
overrun_policy = "skip"
[driver]
source = "scenario"
)";

TEST(ConfigRig, BadFilesAreRefusedByLineAndKey) {
  struct Case {
    std::string extra;
    int line;
    const char* key;
  };
  for (const Case& c :
       {Case{"[ecu]\nenabled = true\ntimeout_s = 0.001\nexpected_period_s = 0.01\n", 13,
             "ecu.timeout_s"},
        Case{"[spine]\nenabled = true\nobserver_pole = 1.5\n", 13, "spine.observer_pole"},
        Case{"[can]\niface = \"vcan0\"\ndbc = \"nope.dbc\"\n", 13, "can.dbc"},
        Case{"[can]\niface = \"vcan0\"\ndbc = \"" + kSrc +
                 "/rigs/dbc/hilrig_abs.dbc\"\nmapping = \"nope.map.toml\"\n",
             14, "can.mapping"},
        Case{"[can]\niface = \"vcan0\"\ndbc = \"" + kSrc +
                 "/rigs/dbc/hilrig_abs.dbc\"\npriority = 100\n",
             14, "can.priority"},
        Case{"[lockstep]\npeers = [\"\"]\n", 12, "lockstep.peers[0]"},
        Case{"[realtime2]\nx = 1\n", 11, "realtime2"}}) {
    const std::string path = Write("hilrig_bad_rig.toml", std::string(kBase) + c.extra);
    try {
      LoadRig(path);
      ADD_FAILURE() << "accepted: " << c.extra;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_EQ(e.key(), c.key) << e.what();
      EXPECT_THAT(e.what(), testing::HasSubstr("hilrig_bad_rig.toml")) << e.what();
    }
  }
  const std::string wrong_policy =
      Write("hilrig_bad_rig2.toml",
            std::string(kBase).replace(std::string(kBase).find("\"skip\""), 6, "\"sometimes\""));
  EXPECT_THROW(LoadRig(wrong_policy), ConfigError);
}

}  // namespace
}  // namespace sim_core
