// `rig regress --r13h DIR`: the runs UN R13-H Annex 6 needs for the adhesion utilisation of the
// ABS (MODELS.md §7), each recorded in DIR, and epsilon from them:
//  - the ABS-on stop from 55 km/h (mock ECU, full pedal): z_AL = 0.849 / t_m, t_m the time from
//    45 to 15 km/h;
//  - one axle braked, ABS off, from 50 km/h, the wheel-cylinder pressure stepped up run by run:
//    t the time from 40 to 20 km/h, t_min the shortest; z_m = 0.566 / t averaged over the
//    (up to three) runs with t in [t_min, 1.05 t_min]; then k_f, k_r, k_M and
//    epsilon = z_AL / k_M, which passes at >= 0.75.
// The runs use the vehicle and road given (the road's mu is the test surface).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "hil_bridge/ecu_link.h"
#include "lcmtypes/channels.h"
#include "logio/log.h"
#include "recording.h"
#include "sim_command.h"
#include "sim_core/config.h"
#include "sim_core/runner.h"

namespace rig {
namespace {

namespace fs = std::filesystem;
constexpr double kG = 9.80665;

// Speeds after each frame, to read the times between two speeds.
class SpeedTrace : public sim_core::FrameSink {
 public:
  explicit SpeedTrace(sim_core::FrameSink* also) : also_(also) {}
  void AfterStep(double t_s, const sim_core::VehicleModel& model,
                 const sim_core::ModelInput& in) override {
    t.push_back(model.time_s());
    v.push_back(model.output().speed_mps);
    if (also_) also_->AfterStep(t_s, model, in);
  }
  /// Time from the first crossing of v_hi downwards to the first crossing of v_lo (linear
  /// interpolation between frames); NaN when not crossed.
  double Between(double v_hi, double v_lo) const {
    double t_hi = std::nan(""), t_lo = std::nan("");
    for (std::size_t k = 1; k < v.size(); ++k) {
      if (std::isnan(t_hi) && v[k - 1] >= v_hi && v[k] < v_hi)
        t_hi = t[k - 1] + (t[k] - t[k - 1]) * (v[k - 1] - v_hi) / (v[k - 1] - v[k]);
      if (!std::isnan(t_hi) && v[k - 1] >= v_lo && v[k] < v_lo) {
        t_lo = t[k - 1] + (t[k] - t[k - 1]) * (v[k - 1] - v_lo) / (v[k - 1] - v[k]);
        break;
      }
    }
    return t_lo - t_hi;
  }
  std::vector<double> t, v;

 private:
  sim_core::FrameSink* also_;
};

// One axle's wheel-cylinder pressure from t_on, the other axle unbraked (ABS off).
class AxleBrake : public sim_core::RunPeer {
 public:
  AxleBrake(int axle, double bar, double t_on) : axle_(axle), bar_(bar), t_on_(t_on) {}
  void BeforeStep(double t_s, const sim_core::VehicleModel&, sim_core::ModelInput* in) override {
    for (int c = 0; c < sim_core::kNumCorners; ++c) {
      in->ecu_override[c] = true;
      in->ecu_pressure_bar[c] = t_s >= t_on_ && sim_core::AxleOf(c) == axle_ ? bar_ : 0.0;
    }
  }
  void Summarize(sim_core::EcuRunSummary*) const override {}

 private:
  int axle_;
  double bar_, t_on_;
};

std::string WriteScenario(const fs::path& dir, const std::string& name, double kmh, double pedal_n,
                          const std::string& vehicle, const std::string& road) {
  const fs::path p = dir / (name + ".toml");
  std::ofstream f(p);
  f << "name = \"" << name << "\"\n"
    << "description = \"UN R13-H Annex 6 run (rig regress --r13h)\"\n"
    << "vehicle = \"" << vehicle << "\"\nroad = \"" << road << "\"\n"
    << "duration_s = 20.0\nend = \"stopped\"\n\n[initial]\nspeed_kmh = " << kmh << "\ngear = 0\n";
  if (pedal_n > 0) {
    f << "\n[[event]]\nt_s = 0.5\nchannel = \"brake_force_n\"\nvalue = " << pedal_n
      << "\nramp_s = 0.05\n";
  }
  return p.string();
}

// Runs one scenario, recorded to `log_path`; the speed trace back.
SpeedTrace RunRecorded(const std::string& scenario_path, sim_core::RunPeer* peer,
                       const hilrig::bridge::InProcessEcu* ecu, const std::string& log_path,
                       const std::vector<hilrig::logio::RunFile>& extra_files,
                       const std::string& note) {
  const sim_core::ScenarioParams sc = sim_core::LoadScenario(scenario_path);
  const sim_core::VehicleParams vp = sim_core::LoadVehicle(sc.vehicle_file);
  const sim_core::RoadParams road = sim_core::LoadRoad(sc.road_file);
  hilrig::logio::WriterOptions wo;
  wo.block_when_full = true;
  hilrig::logio::LogWriter log(log_path, wo);
  std::vector<hilrig::logio::RunFile> files = {
      {"scenario", scenario_path}, {"vehicle", sc.vehicle_file}, {"road", sc.road_file}};
  files.insert(files.end(), extra_files.begin(), extra_files.end());
  const hilrig::log_meta_t meta =
      hilrig::logio::MakeLogMeta("fast", "rig regress --r13h (" + note + ")", files, 0);
  log.WriteMessage(hilrig::channels::kLogMeta, meta, 0);
  WriteEvent(&log, 0, -1, 0, "r13h_run", note);
  LogSink sink(&log, ecu);
  SpeedTrace trace(&sink);
  sim_core::RunOptions ro;
  ro.peer = peer;
  ro.sink = &trace;
  const sim_core::RunResult r = sim_core::RunScenario(sc, vp, road, ro);
  WriteEvent(&log, static_cast<std::int64_t>(std::llround(r.sim_time_s * 1e6)),
             static_cast<std::int64_t>(r.frames) - 1, 0, "run_end", KpiJson(r));
  log.Close();
  return trace;
}

}  // namespace

int RunR13h(const std::string& dir, const std::string& vehicle_path, const std::string& road_path,
            const std::string& dbc_path, std::ostream& out) {
  fs::create_directories(dir);
  const fs::path work = fs::path(dir) / "scenarios";
  fs::create_directories(work);
  const std::string vehicle = fs::absolute(vehicle_path).lexically_normal().string();
  const std::string road = fs::absolute(road_path).lexically_normal().string();
  const sim_core::VehicleParams vp = sim_core::LoadVehicle(vehicle);
  const std::string mapping = fs::path(dbc_path).replace_extension(".map.toml").string();
  char line[256];

  // z_AL: the ABS-on stop from 55 km/h.
  const std::string abs_scn = WriteScenario(work, "r13h_abs_on_55kmh", 55.0, 1000.0, vehicle, road);
  hilrig::bridge::InProcessEcu ecu(dbc_path, mapping, true);
  const SpeedTrace abs_trace =
      RunRecorded(abs_scn, &ecu, &ecu, (fs::path(dir) / "r13h_abs_on_55kmh.lcmlog").string(),
                  {{"dbc", dbc_path}, {"mapping", mapping}}, "abs_on_55kmh");
  const double t_m = abs_trace.Between(45.0 / 3.6, 15.0 / 3.6);
  const double z_al = 0.849 / t_m;
  std::snprintf(line, sizeof line,
                "ABS on from 55 km/h: t_m (45 -> 15 km/h) = %.3f s, z_AL = %.3f\n", t_m, z_al);
  out << line;

  // z_m per axle: ABS off, one axle braked, pressure stepped up.
  // The pedal marks the brake onset for the KPIs (rig report, the runner); the calipers are the
  // peer's: one axle at the stepped pressure, the other at 0.
  const std::string off_scn =
      WriteScenario(work, "r13h_single_axle_50kmh", 50.0, 100.0, vehicle, road);
  double z_m[2] = {0, 0};
  for (int axle = 0; axle < 2; ++axle) {
    std::vector<double> ts;
    double best_bar = 0, t_min = 1e9;
    for (double bar = 5.0; bar <= 150.0 + 1e-9; bar += 5.0) {
      AxleBrake peer(axle, bar, 0.5);
      char note[64];
      std::snprintf(note, sizeof note, "%s_axle_%03.0fbar", axle == 0 ? "front" : "rear", bar);
      const SpeedTrace tr = RunRecorded(
          off_scn, &peer, nullptr,
          (fs::path(dir) / (std::string("r13h_") + note + ".lcmlog")).string(), {}, note);
      const double t = tr.Between(40.0 / 3.6, 20.0 / 3.6);
      if (!std::isfinite(t)) continue;
      ts.push_back(t);
      if (t < t_min) {
        t_min = t;
        best_bar = bar;
      }
    }
    std::sort(ts.begin(), ts.end());
    double sum = 0;
    int n = 0;
    for (double t : ts) {
      if (t > 1.05 * t_min || n == 3) break;
      sum += t;
      ++n;
    }
    z_m[axle] = 0.566 / (sum / n);
    std::snprintf(line, sizeof line,
                  "%s axle only, ABS off, from 50 km/h: t_min (40 -> 20 km/h) = %.3f s at %.0f "
                  "bar; %d run(s) within 5 %%; z_m = %.3f\n",
                  axle == 0 ? "front" : "rear", t_min, best_bar, n, z_m[axle]);
    out << line;
  }
  const double P = vp.chassis.mass_kg, E = vp.chassis.wheelbase_m, h = vp.chassis.cg_height_m;
  const double a = vp.chassis.cg_to_front_axle_m, b = E - a;
  const double Ff = P * kG * b / E, Fr = P * kG * a / E;
  const double kf = (z_m[0] * P * kG - 0.015 * Fr) / (Ff + h / E * z_m[0] * P * kG);
  const double kr = (z_m[1] * P * kG - 0.010 * Ff) / (Fr - h / E * z_m[1] * P * kG);
  const double Ffdyn = Ff + h / E * z_al * P * kG, Frdyn = Fr - h / E * z_al * P * kG;
  const double kM = (kf * Ffdyn + kr * Frdyn) / (P * kG);
  const double eps = z_al / kM;
  std::snprintf(line, sizeof line,
                "k_f = %.3f, k_r = %.3f, k_M = %.3f; epsilon = z_AL / k_M = %.3f (%s: >= 0.75)\n",
                kf, kr, kM, eps, eps >= 0.75 ? "passes" : "FAILS");
  out << line;
  std::ofstream j(fs::path(dir) / "r13h.json");
  j << "{\"t_m_s\":" << t_m << ",\"z_al\":" << z_al << ",\"z_m_front\":" << z_m[0]
    << ",\"z_m_rear\":" << z_m[1] << ",\"k_f\":" << kf << ",\"k_r\":" << kr << ",\"k_m\":" << kM
    << ",\"epsilon\":" << eps << ",\"pass\":" << (eps >= 0.75 ? "true" : "false") << "}\n";
  out << "logs and r13h.json in " << dir << "\n";
  return eps >= 0.75 ? kExitOk : kExitError;
}

}  // namespace rig
