// The in-process closed loop of `rig sim --mode fast --abs on` per frame: the vehicle model, the
// rig side packing wheel speeds and brake demand through the DBC with counters and CRCs, the mock
// ECU validating them, running the ABS and the hydraulic unit and packing its pressures, and the
// rig side validating those. Also a whole split-mu stop from 100 km/h per iteration (the issue's
// goal: a 10 s stop in under 20 ms, i.e. 500x real time).
#include <benchmark/benchmark.h>

#include <string>

#include "hil_bridge/ecu_link.h"
#include "sim_core/config.h"
#include "sim_core/runner.h"

namespace {

const std::string kSrc = HILRIG_SOURCE_DIR;

void BM_FastLoopFrame(benchmark::State& state) {
  const sim_core::ScenarioParams sc =
      sim_core::LoadScenario(kSrc + "/rigs/scenarios/split_mu_stop_100kmh.toml");
  const sim_core::VehicleParams vp = sim_core::LoadVehicle(sc.vehicle_file);
  const sim_core::RoadParams road = sim_core::LoadRoad(sc.road_file);
  hilrig::bridge::InProcessEcu ecu(kSrc + "/rigs/dbc/hilrig_abs.dbc",
                                   kSrc + "/rigs/dbc/hilrig_abs.map.toml", true);
  sim_core::VehicleModel model(vp, road, sc.integration);
  model.Reset(sc.initial);
  sim_core::ModelInput in;
  in.driver.brake_pedal_force_n = 500.0;
  double t = 0.0;
  for (auto _ : state) {
    ecu.BeforeStep(t, model, &in);
    benchmark::DoNotOptimize(model.Step(in));
    t += sc.integration.frame_period_s;
    if (model.output().speed_mps < 0.5) {  // start the stop again
      model.Reset(sc.initial);
    }
  }
}
BENCHMARK(BM_FastLoopFrame);

void BM_SplitMuStopWithAbs(benchmark::State& state) {
  const sim_core::ScenarioParams sc =
      sim_core::LoadScenario(kSrc + "/rigs/scenarios/split_mu_stop_100kmh.toml");
  const sim_core::VehicleParams vp = sim_core::LoadVehicle(sc.vehicle_file);
  const sim_core::RoadParams road = sim_core::LoadRoad(sc.road_file);
  double sim_s = 0;
  for (auto _ : state) {
    hilrig::bridge::InProcessEcu ecu(kSrc + "/rigs/dbc/hilrig_abs.dbc",
                                     kSrc + "/rigs/dbc/hilrig_abs.map.toml", true);
    sim_core::RunOptions ro;
    ro.peer = &ecu;
    const sim_core::RunResult r = sim_core::RunScenario(sc, vp, road, ro);
    sim_s = r.sim_time_s;
    benchmark::DoNotOptimize(r.stopping_distance_m);
  }
  state.counters["sim_s_per_run"] = sim_s;
}
BENCHMARK(BM_SplitMuStopWithAbs)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
