// rig report end to end on logs of real runs (the model and the mock ECU, test_log.h): its
// figures agree with `rig sim`'s summary of the same run, the HTML holds one <svg> per plot and
// nothing from elsewhere, a truncated log is reported, the UN R13-H adhesion utilisation comes
// out of the runs it needs, and the command's exit codes and messages.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "hil_bridge/ecu_link.h"
#include "report/cli.h"
#include "report/html.h"
#include "report/kpi.h"
#include "report/log.h"
#include "sim_core/config.h"
#include "sim_core/runner.h"
#include "test_log.h"

namespace hilrig::report {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

const std::string kSrc = HILRIG_SOURCE_DIR;

std::string ReadText(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

int Count(const std::string& s, const std::string& what) {
  int n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

struct Cli {
  int code = -1;
  std::string out, err;
};
Cli RunCli(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  Cli c;
  c.code = RunReport(args, out, err);
  c.out = out.str();
  c.err = err.str();
  return c;
}

class Report : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(
        (std::filesystem::temp_directory_path() / ("report_test_" + std::to_string(getpid())))
            .string());
    std::filesystem::create_directories(*dir_);
    Write("split_mu_stop_100kmh.toml", testlog::Ecu::kAbsOn, "split_on.lcm");
    Write("split_mu_stop_100kmh.toml", testlog::Ecu::kAbsOff, "split_off.lcm");
    Write("double_lane_change_iso3888.toml", testlog::Ecu::kNone, "dlc.lcm");
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
  }
  static void Write(const std::string& scenario, testlog::Ecu ecu, const std::string& out) {
    testlog::Options o;
    o.scenario_path = kSrc + "/rigs/scenarios/" + scenario;
    o.ecu = ecu;
    o.out_path = P(out);
    o.source_dir = kSrc;
    o.command = "report_tests " + scenario;
    testlog::WriteTestLog(o);
  }
  static std::string P(const std::string& name) { return *dir_ + "/" + name; }

  static std::string* dir_;
};
std::string* Report::dir_ = nullptr;

sim_core::RunResult RunnerSummary(bool abs_on) {
  const sim_core::ScenarioParams sc =
      sim_core::LoadScenario(kSrc + "/rigs/scenarios/split_mu_stop_100kmh.toml");
  hilrig::bridge::InProcessEcu ecu(kSrc + "/rigs/dbc/hilrig_abs.dbc",
                                   kSrc + "/rigs/dbc/hilrig_abs.map.toml", abs_on);
  sim_core::RunOptions ro;
  ro.peer = &ecu;
  return sim_core::RunScenario(sc, sim_core::LoadVehicle(sc.vehicle_file),
                               sim_core::LoadRoad(sc.road_file), ro);
}

// The log of a run and the runner's summary of the same run (sim_core/src/runner.cc with the
// in-process mock ECU) are two paths to the same figures. The runner stops at 0.05 m/s, the
// report at 0.1 m/s: (0.1^2 - 0.05^2) / (2 * 5 m/s^2) < 1 mm apart, plus the frames between.
TEST_F(Report, FiguresAgreeWithTheRunnersSummaryOfTheSameRun) {
  for (const bool abs_on : {true, false}) {
    SCOPED_TRACE(abs_on ? "ABS on" : "ABS off");
    const sim_core::RunResult ref = RunnerSummary(abs_on);
    ASSERT_TRUE(ref.ok() && ref.stopped) << ref.status;
    const RunLog log = ReadLog(P(abs_on ? "split_on.lcm" : "split_off.lcm"));
    const RunKpis dut = ComputeKpis(log, LoadScenarioInfo(log));
    EXPECT_EQ(dut.scenario, "split_mu_stop_100kmh");
    EXPECT_EQ(dut.abs, abs_on ? AbsMode::kOn : AbsMode::kOff);
    EXPECT_NEAR(dut.brake_onset_time_s, ref.brake_onset_time_s, 1e-9);
    EXPECT_NEAR(dut.brake_onset_speed_mps, ref.brake_onset_speed_mps, 1e-9);
    EXPECT_NEAR(dut.stopping_distance_m, ref.stopping_distance_m, 0.01);
    EXPECT_NEAR(dut.mfdd_mps2, ref.mfdd_mps2, 1e-9);
    EXPECT_NEAR(dut.locked_above_15kmh_s, ref.locked_above_15kmh_s, 1e-6);
    for (int w = 0; w < 4; ++w) {
      EXPECT_DOUBLE_EQ(dut.wheel[w].peak_slip, ref.max_slip[w]) << w;
      EXPECT_EQ(dut.wheel[w].abs_cycles, ref.ecu.abs_cycles[w]) << w;
      EXPECT_EQ(dut.wheel[w].abs_cycles_from_phases, dut.wheel[w].abs_cycles) << w;
      EXPECT_NEAR(dut.wheel[w].abs_active_s, ref.ecu.abs_active_s[w], 0.0051) << w;
    }
    EXPECT_TRUE(dut.split_mu);
    // The largest yaw over the stop is at least the final one the runner reports (which it
    // counts from t = 0, the report from brake onset: the car drifts a little before it).
    EXPECT_GE(dut.yaw_deviation_deg, std::fabs(ref.yaw_change_deg) - 0.5);
  }
}

TEST_F(Report, AbsOnStopsShorterWithoutLockingOnSplitMu) {
  const RunLog on = ReadLog(P("split_on.lcm")), off = ReadLog(P("split_off.lcm"));
  const RunKpis k_on = ComputeKpis(on, LoadScenarioInfo(on));
  const RunKpis k_off = ComputeKpis(off, LoadScenarioInfo(off));
  EXPECT_EQ(k_on.locked_above_15kmh_s, 0.0);
  EXPECT_GT(k_off.locked_above_15kmh_s, 1.0);
  EXPECT_LT(k_on.stopping_distance_m, k_off.stopping_distance_m);
  // MODELS.md §6: 5-12 control cycles per second (the high-mu front wheel).
  EXPECT_GE(k_on.wheel[0].abs_cycles_per_s, 5.0);
  EXPECT_LE(k_on.wheel[0].abs_cycles_per_s, 12.0);
}

TEST_F(Report, HtmlHasOneSvgPerPlotAndNothingFromElsewhere) {
  const std::string html = P("split.html");
  const Cli c = RunCli({P("split_on.lcm"), P("split_off.lcm"), "-o", html});
  ASSERT_EQ(c.code, 0) << c.err;
  const std::string text = ReadText(html);
  // Speeds, slip, pressures, mu: four each; the ABS phase bands; yaw rate and angle; the
  // handwheel; the trajectory (no course, so no lateral-position plot).
  const int plots = 4 * 4 + 1 + 2 + 1 + 1;
  EXPECT_EQ(Count(text, "<svg"), plots);
  EXPECT_EQ(Count(text, "</svg>"), plots);
  EXPECT_THAT(c.out, HasSubstr(std::to_string(plots) + " plots"));
  EXPECT_EQ(text.find("http"), std::string::npos) << "no URL of any kind";
  EXPECT_EQ(text.find("<script"), std::string::npos);
  EXPECT_EQ(text.find("<link"), std::string::npos);
  EXPECT_EQ(text.find("@import"), std::string::npos);
  EXPECT_EQ(text.find("<img"), std::string::npos);
  EXPECT_EQ(Count(text, "<html"), 1);
  EXPECT_EQ(Count(text, "</html>"), 1);
  EXPECT_EQ(Count(text, "<table id=\"kpi-table\""), 1);
  // Legends name each log by scenario and ABS mode.
  EXPECT_THAT(text, HasSubstr("split_mu_stop_100kmh \u00b7 ABS on"));
  EXPECT_THAT(text, HasSubstr("split_mu_stop_100kmh \u00b7 ABS off"));
  // No R13-H runs here: said, not faked.
  EXPECT_THAT(text, HasSubstr("epsilon: not computable from these logs (needs "));
  // Events and the metadata, collapsible.
  EXPECT_THAT(text, HasSubstr("abs_warning_lamp"));
  EXPECT_THAT(text, HasSubstr("<details class=\"meta\">"));
  EXPECT_THAT(text, HasSubstr("split_mu.toml"));
}

TEST_F(Report, LaneChangeShowsTheConesAndTheClearance) {
  const std::string html = P("dlc.html"), json = P("dlc.json");
  const Cli c = RunCli({P("dlc.lcm"), "-o", html, "--json", json});
  ASSERT_EQ(c.code, 0) << c.err;
  const std::string text = ReadText(html);
  EXPECT_THAT(text, HasSubstr("ISO 3888-1 cones"));
  EXPECT_THAT(text, HasSubstr("Lateral position along the course"));
  EXPECT_THAT(text, HasSubstr("no ABS state in these logs"));
  const RunLog log = ReadLog(P("dlc.lcm"));
  const ScenarioInfo info = LoadScenarioInfo(log);
  ASSERT_EQ(info.gates.size(), 3u);
  const RunKpis k = ComputeKpis(log, info);
  // tests/physics/lane_change_test.cc: at 70 km/h the body stays inside the cones.
  EXPECT_TRUE(k.has_course);
  EXPECT_GE(k.min_cone_clearance_m, 0.0);
  EXPECT_LT(k.min_cone_clearance_m, 0.5);
  EXPECT_THAT(ReadText(json), HasSubstr("\"iso3888_min_cone_clearance_m\":"));
}

TEST_F(Report, TruncatedLogIsReadAndSaidSo) {
  const std::string cut = P("split_on_cut.lcm");
  std::filesystem::copy_file(P("split_on.lcm"), cut,
                             std::filesystem::copy_options::overwrite_existing);
  testlog::CutTail(cut, 300);
  const std::string html = P("cut.html");
  const Cli c = RunCli({cut, "-o", html});
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_THAT(c.err, HasSubstr("warning: " + cut + ": truncated"));
  const std::string text = ReadText(html);
  EXPECT_THAT(text, HasSubstr("id=\"warnings\""));
  EXPECT_THAT(text, HasSubstr("<b>truncated</b>"));
}

TEST_F(Report, CsvPerLogAndJsonOfTheFigures) {
  const std::string csv = P("csv"), json = P("k.json");
  const Cli c = RunCli(
      {P("split_on.lcm"), P("split_off.lcm"), "-o", P("k.html"), "--csv", csv, "--json", json});
  ASSERT_EQ(c.code, 0) << c.err;
  const RunLog on = ReadLog(P("split_on.lcm"));
  const std::string rows = ReadText(csv + "/split_on.csv");
  EXPECT_EQ(rows.rfind("t_s,frame,x_m,", 0), 0u);
  EXPECT_EQ(Count(rows, "\n"), static_cast<int>(on.states.size()) + 1);
  EXPECT_TRUE(std::filesystem::exists(csv + "/split_off.csv"));
  const std::string j = ReadText(json);
  const RunKpis k = ComputeKpis(on, LoadScenarioInfo(on));
  EXPECT_THAT(j, HasSubstr("\"stopping_distance_m\":"));
  EXPECT_THAT(j, HasSubstr("\"scenario\":\"split_mu_stop_100kmh\""));
  EXPECT_THAT(j, HasSubstr("\"abs_cycles\":" + std::to_string(k.wheel[0].abs_cycles)));
  EXPECT_THAT(j, HasSubstr("\"adhesion_utilisation\":[{\"group\":\"\",\"computable\":false"));
}

TEST(ReportCli, UsageErrorsExitTwo) {
  EXPECT_EQ(RunCli({}).code, kExitUsage);
  const Cli bad = RunCli({"a.lcm", "--bogus"});
  EXPECT_EQ(bad.code, kExitUsage);
  EXPECT_THAT(bad.err, HasSubstr("unknown option '--bogus'"));
  EXPECT_EQ(RunCli({"a.lcm", "-o"}).code, kExitUsage);
  const Cli help = RunCli({"--help"});
  EXPECT_EQ(help.code, kExitOk);
  EXPECT_THAT(help.out, HasSubstr("usage: rig report LOG..."));
}

TEST_F(Report, UnreadableLogsAreNamedAndNothingIsWritten) {
  const std::string text = P("not_a_log.txt"), html = P("none.html");
  std::ofstream(text) << "hello\n";
  const Cli c = RunCli({P("split_on.lcm"), text, P("missing.lcm"), "-o", html});
  EXPECT_EQ(c.code, kExitError);
  EXPECT_THAT(c.err, HasSubstr(text + ": not an LCM log"));
  EXPECT_THAT(c.err, HasSubstr(P("missing.lcm") + ": cannot open"));
  EXPECT_FALSE(std::filesystem::exists(html));
}

TEST_F(Report, UnwritableOutputIsNamed) {
  const std::string html = P("no/such/dir/r.html");
  const Cli c = RunCli({P("split_on.lcm"), "-o", html});
  EXPECT_EQ(c.code, kExitError);
  EXPECT_THAT(c.err, HasSubstr(html + ": cannot open for writing"));
}

// UN R13-H Annex 6 from real runs of the model: ABS-on stops from 55 km/h, and single-axle
// stops from 50 km/h at stepped pressures (test_log.h: a pressure-controlled rig). The
// regulation asks an ABS to use at least 75 % of the adhesion, and epsilon above 1 only within
// the k tests' resolution: with 10 bar steps this model's ABS gives 1.013 (with 2 bar steps
// 1.003: the k tests find the peak closer).
TEST_F(Report, AdhesionUtilisationFromRealRuns) {
  const std::string road = kSrc + "/rigs/roads/flat_dry.toml";
  const std::string vehicle = kSrc + "/rigs/vehicles/sedan.toml";
  std::vector<std::string> args;
  auto run = [&](const std::string& name, double kmh, double pedal, testlog::Ecu ecu, int axle,
                 double bar) {
    const std::string sc = P(name + ".toml");
    testlog::WriteText(sc, testlog::StraightStopScenario(name, kmh, vehicle, road, pedal));
    testlog::Options o;
    o.scenario_path = sc;
    o.ecu = ecu;
    o.axle = axle;
    o.axle_pressure_bar = bar;
    o.out_path = P(name + ".lcm");
    o.source_dir = kSrc;
    o.command = "report_tests " + name + (axle >= 0 ? " --abs off" : " --abs on");
    testlog::WriteTestLog(o);
    args.push_back(o.out_path);
  };
  for (const double pedal : {450.0, 500.0, 550.0}) {
    run("r13h_abs_on_55kmh_" + std::to_string(static_cast<int>(pedal)) + "n", 55, pedal,
        testlog::Ecu::kAbsOn, -1, 0);
  }
  for (int bar = 40; bar <= 140; bar += 10) {
    run("r13h_front_50kmh_" + std::to_string(bar) + "bar", 50, 100, testlog::Ecu::kNone, 0, bar);
    run("r13h_rear_50kmh_" + std::to_string(bar) + "bar", 50, 100, testlog::Ecu::kNone, 1, bar);
  }
  std::vector<RunLog> logs;
  std::vector<ScenarioInfo> infos;
  std::vector<RunKpis> kpis;
  for (const std::string& a : args) {
    logs.push_back(ReadLog(a));
    infos.push_back(LoadScenarioInfo(logs.back()));
    kpis.push_back(ComputeKpis(logs.back(), infos.back()));
  }
  int on = 0, front = 0, rear = 0;
  for (const RunKpis& k : kpis) {
    on += k.r13h == R13hKind::kAbsOn55;
    front += k.r13h == R13hKind::kFrontAxle50;
    rear += k.r13h == R13hKind::kRearAxle50;
  }
  EXPECT_EQ(on, 3);
  EXPECT_EQ(front, 11);
  EXPECT_EQ(rear, 11);
  const std::vector<EpsilonResult> eps = ComputeEpsilons(logs, infos, kpis);
  ASSERT_EQ(eps.size(), 1u);
  const EpsilonResult& e = eps[0];
  ASSERT_TRUE(e.computable) << e.missing;
  // Dry asphalt, mu 1.0 with Dugoff's speed reduction: k is the tyre's usable peak there.
  EXPECT_GT(e.front.k, 0.7);
  EXPECT_LT(e.front.k, 1.05);
  EXPECT_GT(e.rear.k, 0.7);
  EXPECT_LT(e.rear.k, 1.05);
  EXPECT_GE(e.epsilon, 0.75);
  EXPECT_LE(e.epsilon, 1.05);
  RecordProperty("epsilon", std::to_string(e.epsilon));
  RecordProperty("k_f", std::to_string(e.front.k));
  RecordProperty("k_r", std::to_string(e.rear.k));
  RecordProperty("z_al", std::to_string(e.z_al));

  args.insert(args.end(), {"-o", P("r13h.html")});
  const Cli c = RunCli(args);
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_THAT(ReadText(P("r13h.html")), HasSubstr("<b id=\"epsilon-value\">"));
  EXPECT_THAT(ReadText(P("r13h.html")), Not(HasSubstr("not computable")));
}

}  // namespace
}  // namespace hilrig::report
