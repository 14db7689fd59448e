// The report's key figures against analytic cases: a constant-deceleration stop (stopping
// distance v0^2 / (2 a), MFDD = a, stop time v0 / a), a known locked interval, ABS cycles from a
// phase sequence, and the UN R13-H adhesion utilisation of a vehicle whose figures are solved
// backwards from a chosen k (MODELS.md §7).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "report/kpi.h"
#include "synthetic.h"

namespace hilrig::report {
namespace {

using synthetic::ConstantDecelStop;
using synthetic::StopSpec;

const std::string kSrc = HILRIG_SOURCE_DIR;

std::string ReadText(const std::string& path) {
  std::ifstream f(path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

RunKpis Kpis(const RunLog& log) { return ComputeKpis(log, LoadScenarioInfo(log)); }

TEST(StopKpis, ConstantDecelerationGivesTheAnalyticStop) {
  const StopSpec spec{27.0, 8.0, 0.5, 0.001, 0.2};
  const RunKpis dut = Kpis(ConstantDecelStop(spec));
  ASSERT_TRUE(dut.braked);
  ASSERT_TRUE(dut.stopped);
  EXPECT_DOUBLE_EQ(dut.brake_onset_time_s, 0.5);
  EXPECT_DOUBLE_EQ(dut.brake_onset_speed_mps, 27.0);
  // s = v0^2 / (2 a); the stop is the first frame below 0.1 m/s, so the figure is short by at
  // most 0.1^2 / (2 a).
  const double s = 27.0 * 27.0 / (2 * 8.0);
  EXPECT_NEAR(dut.stopping_distance_m, s, 0.1 * 0.1 / (2 * 8.0));
  EXPECT_LE(dut.stopping_distance_m, s);
  // t = v0 / a, within the threshold's 0.1 / a and one frame.
  EXPECT_NEAR(dut.stop_time_s, 27.0 / 8.0, 0.1 / 8.0 + 0.001);
}

TEST(StopKpis, MfddOfAConstantDecelerationIsThatDeceleration) {
  for (const double a : {3.0, 6.5, 9.5}) {
    const RunKpis dut = Kpis(ConstantDecelStop(StopSpec{100.0 / 3.6, a, 0.3, 0.001, 0.1}));
    EXPECT_NEAR(dut.mfdd_mps2, a, 1e-4 * a) << "a = " << a;
  }
}

TEST(StopKpis, NoBrakeNoStop) {
  RunLog log = ConstantDecelStop(StopSpec{});
  for (auto& m : log.states) m.brake_pedal_force_n = 0;
  const RunKpis dut = Kpis(log);
  EXPECT_FALSE(dut.braked);
  EXPECT_FALSE(dut.stopped);
  EXPECT_TRUE(std::isnan(dut.stopping_distance_m));
  EXPECT_TRUE(std::isnan(dut.mfdd_mps2));
}

TEST(StopKpis, BrakePedalTravelAloneIsAnOnset) {
  RunLog log = ConstantDecelStop(StopSpec{});
  for (auto& m : log.states) {
    hilrig::driver_input_t d{};
    d.frame = m.frame;
    d.brake_pedal_travel = m.brake_pedal_force_n > 0 ? 0.6 : 0.0;
    m.brake_pedal_force_n = 0;
    log.drivers.push_back(d);
  }
  const RunKpis dut = Kpis(log);
  ASSERT_TRUE(dut.braked);
  EXPECT_DOUBLE_EQ(dut.brake_onset_time_s, 0.5);
}

TEST(StopKpis, LockedTimeCountsOnlyAbove15kmh) {
  // v(t) = 20 - 8 (t - 0.5): 15 km/h (4.17 m/s) at t = 2.479 s. The rear left wheel locks from
  // 1.0 s to the stop, so the locked time above 15 km/h is 1.479 s (within a frame).
  RunLog log = ConstantDecelStop(StopSpec{20.0, 8.0, 0.5, 0.001, 0.1});
  for (auto& m : log.states) {
    if (m.sim_time_s > 1.0 && m.speed_mps > 0) {
      m.wheel_speed_mps[2] = 0.0;
      m.slip[2] = -1.0;
    }
  }
  const RunKpis dut = Kpis(log);
  const double t15 = 0.5 + (20.0 - 15.0 / 3.6) / 8.0;
  EXPECT_NEAR(dut.locked_above_15kmh_s, t15 - 1.0, 0.0015);
  EXPECT_DOUBLE_EQ(dut.wheel[2].peak_slip, 1.0);
  EXPECT_DOUBLE_EQ(dut.wheel[2].peak_slip_above_15kmh, 1.0);
  EXPECT_DOUBLE_EQ(dut.wheel[0].peak_slip, 0.0);
}

TEST(WheelLocked, MatchesTheModelsFivePercentRule) {
  // CornerOutput::locked: |w R| < 0.05 |V|; slip = (w R - V) / |V| then lies in (-1.05, -0.95).
  EXPECT_TRUE(WheelLocked(-1.0));
  EXPECT_TRUE(WheelLocked(-0.96));
  EXPECT_FALSE(WheelLocked(-0.94));
  EXPECT_TRUE(WheelLocked(0.99));  // reversing
  EXPECT_FALSE(WheelLocked(-0.2));
}

TEST(CrossingTime, InterpolatesBothCrossings) {
  const std::vector<double> t = {0, 1, 2, 3, 4};
  const std::vector<double> v = {50, 40, 30, 20, 10};
  EXPECT_DOUBLE_EQ(CrossingTime(t, v, 0, 45, 15), 3.5 - 0.5);
  EXPECT_TRUE(std::isnan(CrossingTime(t, v, 0, 55, 15))) << "starts below hi";
  EXPECT_TRUE(std::isnan(CrossingTime(t, v, 0, 45, 5))) << "never reaches lo";
}

// A phase sequence with a known number of cycles (hil_bridge/src/abs.cc: a dump that follows a
// build counts, the first dump counts, a second dump without a build in between does not).
const std::vector<int> kPhases = {
    0, 0, 1, 2, 2, 3, 4, 5, 6, 6,  // cycle 1 (first dump), then build, hold, pulse build
    2, 3, 6, 6,                    // cycle 2 (dump after the pulse build)
    2, 2, 3, 2, 3,                 // cycle 3, then a re-dump with no build: not a cycle
    6, 2, 3, 5, 6, 0, 0};          // cycle 4, then the wheel leaves control
constexpr int kPhaseCycles = 4;

TEST(AbsCycleCounter, CountsDumpsThatFollowABuild) {
  AbsCycleCounter dut;
  for (const int p : kPhases) dut.Add(p);
  EXPECT_EQ(dut.cycles(), kPhaseCycles);
}

TEST(AbsKpis, CyclesPerSecondOverTheTimeUnderControl) {
  RunLog log = ConstantDecelStop(StopSpec{});
  int active_samples = 0;
  AbsCycleCounter running;
  for (std::size_t j = 0; j < kPhases.size(); ++j) {
    hilrig::abs_state_t a{};
    a.utime = static_cast<std::int64_t>(500000 + 5000 * j);
    a.enabled = 1;
    running.Add(kPhases[j]);
    for (int w = 0; w < 4; ++w) {
      a.phase[w] = static_cast<std::int8_t>(w == 0 ? kPhases[j] : 0);
      a.active[w] = w == 0 && kPhases[j] != 0;
      a.cycles[w] = w == 0 ? static_cast<std::int32_t>(running.cycles()) : 0;
    }
    active_samples += a.active[0];
    log.abs.push_back(a);
    log.abs_t_s.push_back(static_cast<double>(a.utime) * 1e-6);
  }
  const RunKpis dut = Kpis(log);
  EXPECT_EQ(dut.abs, AbsMode::kOn);
  EXPECT_EQ(dut.wheel[0].abs_cycles, kPhaseCycles);
  EXPECT_EQ(dut.wheel[0].abs_cycles_from_phases, kPhaseCycles);
  EXPECT_NEAR(dut.wheel[0].abs_active_s, active_samples * 0.005, 1e-9);
  EXPECT_NEAR(dut.wheel[0].abs_cycles_per_s, kPhaseCycles / (active_samples * 0.005), 1e-6);
  EXPECT_EQ(dut.wheel[1].abs_cycles, 0);
  EXPECT_TRUE(std::isnan(dut.wheel[1].abs_cycles_per_s)) << "never under control";
}

TEST(AbsKpis, DisagreementBetweenEcuCountAndPhasesIsNoted) {
  RunLog log = ConstantDecelStop(StopSpec{});
  for (std::size_t j = 0; j < kPhases.size(); ++j) {
    hilrig::abs_state_t a{};
    a.enabled = 1;
    a.phase[0] = static_cast<std::int8_t>(kPhases[j]);
    a.cycles[0] = 9;
    log.abs.push_back(a);
    log.abs_t_s.push_back(0.5 + 0.005 * static_cast<double>(j));
  }
  const RunKpis dut = Kpis(log);
  ASSERT_FALSE(dut.notes.empty());
  EXPECT_NE(dut.notes.back().find("the ECU counted 9, the phases show 4"), std::string::npos)
      << dut.notes.back();
}

// --- UN R13-H adhesion utilisation ---------------------------------------------------------------

R13hVehicle Sedan() {
  R13hVehicle v;
  v.mass_kg = 1500;
  v.wheelbase_m = 2.78;
  v.cg_height_m = 0.55;
  const double pg = 1500 * 9.81;
  v.front_axle_load_n = pg * (2.78 - 1.25) / 2.78;
  v.rear_axle_load_n = pg * 1.25 / 2.78;
  return v;
}

// If the single-axle stops reach exactly k on each axle (the k_f / k_r formulas solved for
// z_m), k_f = k_r = k and k_M = k (F_fdyn + F_rdyn = P g); an ABS that reaches z_AL = 0.75 k
// has epsilon = 0.75 exactly.
TEST(Epsilon, RecoversTheAdhesionOfAVehicleSolvedBackwards) {
  const R13hVehicle v = Sedan();
  const double k = 0.8, pg = v.mass_kg * 9.81, he = v.cg_height_m / v.wheelbase_m;
  const double z_f = (k * v.front_axle_load_n + 0.015 * v.rear_axle_load_n) / (pg * (1 - k * he));
  const double z_r = (k * v.rear_axle_load_n + 0.010 * v.front_axle_load_n) / (pg * (1 + k * he));
  const double z_al = 0.75 * k;
  std::vector<R13hRun> runs;
  for (int i = 0; i < 3; ++i) runs.push_back({"on", R13hKind::kAbsOn55, 0.849 / z_al});
  // Stepped pressures: slower stops below the peak, the best three at t_min.
  for (const double f : {1.3, 1.1, 1.0, 1.0, 1.0, 1.2}) {
    runs.push_back({"front", R13hKind::kFrontAxle50, f * 0.566 / z_f});
    runs.push_back({"rear", R13hKind::kRearAxle50, f * 0.566 / z_r});
  }
  const EpsilonResult dut = ComputeEpsilon(runs, v);
  ASSERT_TRUE(dut.computable) << dut.missing;
  EXPECT_NEAR(dut.front.k, k, 1e-9);
  EXPECT_NEAR(dut.rear.k, k, 1e-9);
  EXPECT_NEAR(dut.k_m, k, 1e-9);
  EXPECT_NEAR(dut.z_al, z_al, 1e-12);
  EXPECT_NEAR(dut.epsilon, 0.75, 1e-9);
  EXPECT_TRUE(dut.passes);
  EXPECT_FALSE(dut.provisional);
  EXPECT_EQ(dut.front.used, 3);
  EXPECT_EQ(dut.front.runs, 6);
}

TEST(Epsilon, AveragesAtMostThreeRunsWithin5PercentOfTheFastest) {
  std::vector<R13hRun> runs = {{"on", R13hKind::kAbsOn55, 1.5}};
  for (const double t : {2.0, 2.06, 2.08, 2.09, 2.3, 2.11}) {
    runs.push_back({"f", R13hKind::kFrontAxle50, t});
  }
  runs.push_back({"r", R13hKind::kRearAxle50, 3.0});
  const EpsilonResult dut = ComputeEpsilon(runs, Sedan());
  ASSERT_TRUE(dut.computable);
  EXPECT_DOUBLE_EQ(dut.front.t_min_s, 2.0);
  EXPECT_EQ(dut.front.used, 3);
  EXPECT_NEAR(dut.front.t_mean_s, (2.0 + 2.06 + 2.08) / 3, 1e-12);
  EXPECT_EQ(dut.rear.used, 1);
  EXPECT_TRUE(dut.provisional) << "one ABS-on run and one rear run";
}

TEST(Epsilon, SaysWhatIsMissing) {
  const EpsilonResult dut = ComputeEpsilon({{"on", R13hKind::kAbsOn55, 1.5}}, Sedan());
  EXPECT_FALSE(dut.computable);
  EXPECT_NE(dut.missing.find("only the front axle braked"), std::string::npos) << dut.missing;
  EXPECT_NE(dut.missing.find("only the rear axle braked"), std::string::npos) << dut.missing;
  EXPECT_EQ(dut.missing.find("ABS-on stops"), std::string::npos) << dut.missing;
}

TEST(Epsilon, NoR13hRunsIsNotComputable) {
  const RunLog log = ConstantDecelStop(StopSpec{});
  const ScenarioInfo info = LoadScenarioInfo(log);
  const std::vector<RunKpis> k = {ComputeKpis(log, info)};
  const std::vector<EpsilonResult> dut = ComputeEpsilons({log}, {info}, k);
  ASSERT_EQ(dut.size(), 1u);
  EXPECT_FALSE(dut[0].computable);
  EXPECT_NE(dut[0].missing.find("55 km/h"), std::string::npos);
}

// Synthetic R13-H logs end to end: classified from their data, grouped by their vehicle file,
// and the deceleration recovered from the 45 -> 15 and 40 -> 20 km/h times.
RunLog R13hLog(double v0_kmh, double z, int axle, bool abs_on) {
  RunLog log = ConstantDecelStop(StopSpec{v0_kmh / 3.6, z * 9.81, 0.5, 0.001, 0.1});
  log.path = "synthetic/r13h_" + std::to_string(axle) + ".lcm";
  hilrig::log_meta_t meta{};
  meta.mode = "fast";
  meta.file_roles = {"vehicle", "road"};
  meta.file_paths = {"rigs/vehicles/sedan.toml", "rigs/roads/flat_dry.toml"};
  meta.file_contents = {ReadText(kSrc + "/rigs/vehicles/sedan.toml"),
                        ReadText(kSrc + "/rigs/roads/flat_dry.toml")};
  meta.n_files = 2;
  log.meta = meta;
  for (auto& m : log.states) {
    for (int w = 0; w < 4; ++w) {
      if (axle >= 0 && w / 2 != axle) m.caliper_pressure_bar[w] = 0;
    }
  }
  if (abs_on) {
    hilrig::abs_state_t a{};
    a.enabled = 1;
    log.abs.push_back(a);
    log.abs_t_s.push_back(0.0);
  }
  return log;
}

TEST(Epsilon, FromSyntheticLogs) {
  std::vector<RunLog> logs = {R13hLog(55, 0.72, -1, true), R13hLog(50, 0.55, 0, false),
                              R13hLog(50, 0.50, 0, false), R13hLog(50, 0.38, 1, false),
                              R13hLog(100, 0.9, -1, true)};
  std::vector<ScenarioInfo> infos;
  std::vector<RunKpis> kpis;
  for (const RunLog& l : logs) {
    infos.push_back(LoadScenarioInfo(l));
    ASSERT_TRUE(infos.back().vehicle) << infos.back().vehicle_error;
    kpis.push_back(ComputeKpis(l, infos.back()));
  }
  EXPECT_EQ(kpis[0].r13h, R13hKind::kAbsOn55);
  EXPECT_EQ(kpis[1].r13h, R13hKind::kFrontAxle50);
  EXPECT_EQ(kpis[3].r13h, R13hKind::kRearAxle50);
  EXPECT_EQ(kpis[4].r13h, R13hKind::kNone) << "an ABS stop from 100 km/h is not the R13-H test";
  // t = dv / (z g), sampled every millisecond.
  EXPECT_NEAR(kpis[0].t_45_15_s, (30 / 3.6) / (0.72 * 9.81), 1e-6);
  const std::vector<EpsilonResult> dut = ComputeEpsilons(logs, infos, kpis);
  ASSERT_EQ(dut.size(), 1u);
  ASSERT_TRUE(dut[0].computable) << dut[0].missing;
  EXPECT_NEAR(dut[0].z_al, 0.72, 0.001);
  EXPECT_NEAR(dut[0].front.z_m, 0.55, 0.001) << "the faster front run alone (0.50 is > 5 % slower)";
  EXPECT_EQ(dut[0].front.used, 1);
  EXPECT_NEAR(dut[0].rear.z_m, 0.38, 0.001);
  EXPECT_TRUE(dut[0].provisional);
  EXPECT_NE(dut[0].group.find("sedan.toml"), std::string::npos);
}

hilrig::log_meta_t MetaWith(const std::vector<std::pair<std::string, std::string>>& files,
                            const std::string& command = "") {
  hilrig::log_meta_t m{};
  m.mode = "fast";
  m.command = command;
  for (const auto& [role, path] : files) {
    m.file_roles.push_back(role);
    m.file_paths.push_back(path);
    m.file_contents.push_back(path.rfind("text:", 0) == 0 ? path.substr(5)
                                                          : ReadText(kSrc + "/" + path));
  }
  m.n_files = static_cast<std::int32_t>(m.file_roles.size());
  return m;
}

TEST(ScenarioInfo, TheEmbeddedScenarioLoadsWithItsVehicleAndRoad) {
  RunLog log;
  log.path = "x/dlc.lcm";
  log.meta = MetaWith({{"scenario", "rigs/scenarios/double_lane_change_iso3888.toml"},
                       {"vehicle", "rigs/vehicles/sedan.toml"},
                       {"road", "rigs/roads/flat_dry.toml"}});
  const ScenarioInfo dut = LoadScenarioInfo(log);
  ASSERT_TRUE(dut.params) << dut.load_error;
  ASSERT_TRUE(dut.vehicle) << dut.vehicle_error;
  EXPECT_EQ(dut.name, "double_lane_change_iso3888");
  // sim_core::Iso3888Gates of the sedan (w = 1.8 m) from x = 50 m: A 15 m, gap 30 m, B 25 m.
  ASSERT_EQ(dut.gates.size(), 3u);
  EXPECT_DOUBLE_EQ(dut.gates[0].x0, 50.0);
  EXPECT_DOUBLE_EQ(dut.gates[1].x0, 95.0);
  EXPECT_NEAR(dut.gates[0].y_max - dut.gates[0].y_min, 1.1 * 1.8 + 0.25, 1e-12);
}

TEST(ScenarioInfo, ARefusedScenarioIsNamedFromItsText) {
  RunLog log;
  log.path = "x/run.lcm";
  log.meta = MetaWith({{"scenario", "text:name = \"mine\"\nbogus_key = 1\n"}});
  const ScenarioInfo dut = LoadScenarioInfo(log);
  EXPECT_FALSE(dut.params);
  EXPECT_EQ(dut.name, "mine");
  EXPECT_THAT(dut.load_error, testing::HasSubstr("(log metadata: scenario text:name"));
  EXPECT_THAT(dut.vehicle_error, testing::HasSubstr("no vehicle file"));
}

TEST(AbsModeOf, StateThenCommandThenRigFile) {
  RunLog log = ConstantDecelStop(StopSpec{});
  EXPECT_EQ(DetectAbsMode(log), AbsMode::kNoEcu);
  log.ecu.emplace_back();
  EXPECT_EQ(DetectAbsMode(log), AbsMode::kUnknown);
  log.meta = MetaWith({{"rig", "text:[can]\nmock_ecu_abs = false # base\n"}});
  EXPECT_EQ(DetectAbsMode(log), AbsMode::kOff);
  log.meta = MetaWith({{"rig", "text:[can]\nmock_ecu_abs = false\n"}}, "rig sim --abs on --x");
  EXPECT_EQ(DetectAbsMode(log), AbsMode::kOn) << "the command line overrides the rig file";
  log.meta->command = "rig sim --absolutely on";
  EXPECT_EQ(DetectAbsMode(log), AbsMode::kOff);
  hilrig::abs_state_t a{};
  a.enabled = 1;
  log.abs.push_back(a);
  log.abs_t_s.push_back(0);
  EXPECT_EQ(DetectAbsMode(log), AbsMode::kOn);
}

TEST(Labels, DuplicatesGetTheFileName) {
  std::vector<RunKpis> runs(3);
  runs[0].scenario = runs[1].scenario = "split";
  runs[2].scenario = "other";
  runs[0].abs = runs[1].abs = AbsMode::kOn;
  runs[0].path = "a/run1.lcm";
  runs[1].path = "b/run2.lcm";
  AssignLabels(&runs);
  EXPECT_EQ(runs[0].label, "split \u00b7 ABS on (run1)");
  EXPECT_EQ(runs[1].label, "split \u00b7 ABS on (run2)");
  EXPECT_EQ(runs[2].label, "other \u00b7 ECU, ABS unknown");
}

}  // namespace
}  // namespace hilrig::report
