#include "test_log.h"

#include <lcm/eventlog.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "hil_bridge/dbc_parser.h"
#include "hil_bridge/ecu_link.h"
#include "hilrig/abs_state_t.hpp"
#include "hilrig/driver_input_t.hpp"
#include "hilrig/ecu_brake_t.hpp"
#include "hilrig/log_meta_t.hpp"
#include "hilrig/rig_event_t.hpp"
#include "hilrig/vehicle_state_t.hpp"
#include "lcmtypes/channels.h"
#include "sim_core/config.h"
#include "sim_core/core/state_message.h"
#include "sim_core/driver.h"
#include "sim_core/vehicle_model.h"

namespace hilrig::report::testlog {
namespace {

std::string ReadText(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

class Log {
 public:
  explicit Log(const std::string& path) : path_(path), l_(lcm_eventlog_create(path.c_str(), "w")) {
    if (!l_) throw std::runtime_error(path + ": cannot create: " + std::strerror(errno));
  }
  ~Log() {
    if (l_) lcm_eventlog_destroy(l_);
  }
  Log(const Log&) = delete;
  Log& operator=(const Log&) = delete;

  template <typename M>
  void Write(const char* channel, const M& m, std::int64_t utime) {
    buf_.resize(static_cast<std::size_t>(m.getEncodedSize()));
    if (m.encode(buf_.data(), 0, static_cast<int>(buf_.size())) < 0) {
      throw std::runtime_error(path_ + ": cannot encode a message for " + channel);
    }
    lcm_eventlog_event_t ev{};
    ev.timestamp = utime;
    ev.channellen = static_cast<std::int32_t>(std::strlen(channel));
    ev.datalen = static_cast<std::int32_t>(buf_.size());
    ev.channel = const_cast<char*>(channel);
    ev.data = buf_.data();
    if (lcm_eventlog_write_event(l_, &ev) != 0) {
      throw std::runtime_error(path_ + ": write failed: " + std::strerror(errno));
    }
  }
  void Close() {
    if (std::fflush(l_->f) != 0) throw std::runtime_error(path_ + ": write failed");
    lcm_eventlog_destroy(l_);
    l_ = nullptr;
  }

 private:
  std::string path_;
  lcm_eventlog_t* l_;
  std::vector<std::uint8_t> buf_;
};

void Event(Log* log, std::int64_t utime, std::int64_t frame, std::int8_t severity,
           const std::string& kind, const std::string& text) {
  hilrig::rig_event_t e;
  e.utime = utime;
  e.frame = frame;
  e.source = "report test log writer";
  e.severity = severity;
  e.kind = kind;
  e.text = text;
  log->Write(hilrig::channels::kEvent, e, utime);
}

template <typename M>
void AddType(hilrig::log_meta_t* m, const std::string& source_dir) {
  const std::string name = M::getTypeName();
  m->type_names.push_back("hilrig." + name);
  m->type_hashes.push_back(M::getHash());
  std::string src;
  try {
    src = ReadText(source_dir + "/lcmtypes/" + name + ".lcm");
  } catch (const std::exception&) {
    src = "";
  }
  m->type_sources.push_back(src);
}

// The mock ECU joined to the model frame by frame, as hilrig::bridge::InProcessEcu does, with
// the controller's state visible for HILRIG_ABS_STATE.
class EcuPeer {
 public:
  EcuPeer(const std::string& dbc, const std::string& mapping, bool abs_on)
      : db_(hilrig::dbc::LoadDbcFile(dbc)),
        map_(sim_core::LoadCanMapping(mapping)),
        rig_(db_, map_),
        ecu_(db_, map_, hilrig::bridge::AbsParams{}, hilrig::bridge::HydraulicParams{}, abs_on),
        abs_on_(abs_on) {}

  // Returns true when the ECU ran a control period in this frame.
  bool BeforeStep(double t, const sim_core::VehicleModel& model, sim_core::ModelInput* in) {
    sim_core::core::FillVehicleState(model, in->driver, false, 0, &state_);
    hilrig::bridge::BusFrame frames[hilrig::bridge::RigSide::kMaxMessages];
    const int n_rig = rig_.Transmit(t, state_, true, frames);
    for (int i = 0; i < n_rig; ++i) ecu_.Receive(frames[i], t);
    // MockEcu::Step runs the controller when t reaches its next control time.
    const bool control = t + 1e-9 >= next_control_;
    if (control) next_control_ = t + hilrig::bridge::AbsParams{}.control_period_s;
    ecu_.Step(t, t > last_t_ ? t - last_t_ : model.integration().frame_period_s);
    last_t_ = t;
    const int n_ecu = ecu_.Transmit(t, frames);
    for (int i = 0; i < n_ecu; ++i) rig_.Receive(frames[i], t);
    const bool fresh = rig_.pressures_fresh(t);
    for (int i = 0; i < 4; ++i) {
      in->ecu_override[i] = fresh;
      in->ecu_pressure_bar[i] = rig_.pressure_bar(i);
    }
    return control;
  }

  void FillBrake(double t, hilrig::ecu_brake_t* out) const { rig_.Fill(t, out); }

  void FillAbs(hilrig::abs_state_t* s) const {
    const hilrig::bridge::AbsOutput& o = ecu_.abs();
    s->enabled = abs_on_ ? 1 : 0;
    s->reference_speed_mps = o.reference_speed_mps;
    for (int i = 0; i < 4; ++i) {
      const ::hil_bridge::AbsWheelOutput& w = o.wheel[i];
      s->phase[i] = static_cast<std::int8_t>(w.phase);
      s->active[i] = w.active ? 1 : 0;
      s->cycles[i] = static_cast<std::int32_t>(w.cycles);
      s->slip[i] = w.slip;
      s->wheel_accel_mps2[i] = w.accel_mps2;
      s->inlet_open[i] = w.valves.inlet_open ? 1 : 0;
      s->outlet_open[i] = w.valves.outlet_open ? 1 : 0;
      s->pressure_bar[i] = rig_.pressure_bar(i);
    }
    s->pump_on = o.status.pump_on ? 1 : 0;
    s->warning_lamp = o.status.warning_lamp ? 1 : 0;
  }

  bool warning_lamp() const { return ecu_.abs().status.warning_lamp; }

 private:
  hilrig::dbc::Database db_;
  sim_core::CanMapping map_;
  hilrig::bridge::RigSide rig_;
  hilrig::bridge::MockEcu ecu_;
  bool abs_on_;
  hilrig::vehicle_state_t state_{};
  double next_control_ = 0.0, last_t_ = 0.0;
};

}  // namespace

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
  f.close();
  if (!f) throw std::runtime_error(path + ": cannot write");
}

void CutTail(const std::string& path, std::int64_t bytes) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw std::runtime_error(path + ": cannot open");
  const std::int64_t size = in.tellg();
  if (bytes > size || truncate(path.c_str(), size - bytes) != 0) {
    throw std::runtime_error(path + ": cannot truncate");
  }
}

std::string StraightStopScenario(const std::string& name, double speed_kmh,
                                 const std::string& vehicle_file, const std::string& road_file,
                                 double pedal_force_n) {
  std::ostringstream s;
  s << "name = \"" << name << "\"\n"
    << "description = \"straight stop from " << speed_kmh << " km/h for the report's tests\"\n"
    << "vehicle = \"" << vehicle_file << "\"\n"
    << "road = \"" << road_file << "\"\n"
    << "duration_s = 15.0\nend = \"stopped\"\n\n[initial]\nspeed_kmh = " << speed_kmh
    << "\ngear = 0\n\n[[event]]\nt_s = 0.5\nchannel = \"brake_force_n\"\nvalue = " << pedal_force_n
    << "\nramp_s = 0.1\n";
  return s.str();
}

Result WriteTestLog(const Options& opt) {
  const sim_core::ScenarioParams sc = sim_core::LoadScenario(opt.scenario_path);
  const sim_core::VehicleParams vp = sim_core::LoadVehicle(sc.vehicle_file);
  const sim_core::RoadParams road = sim_core::LoadRoad(sc.road_file);
  const std::string dbc = opt.source_dir + "/rigs/dbc/hilrig_abs.dbc";
  const std::string mapping = opt.source_dir + "/rigs/dbc/hilrig_abs.map.toml";
  std::unique_ptr<EcuPeer> ecu;
  if (opt.ecu != Ecu::kNone) {
    ecu = std::make_unique<EcuPeer>(dbc, mapping, opt.ecu == Ecu::kAbsOn);
  }

  Log log(opt.out_path);
  hilrig::log_meta_t meta;
  meta.utime = 0;
  meta.version = 1;
  meta.software = "hilrig report test log writer";
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  meta.host = host;
  meta.command = opt.command;
  meta.mode = "fast";
  AddType<hilrig::vehicle_state_t>(&meta, opt.source_dir);
  AddType<hilrig::driver_input_t>(&meta, opt.source_dir);
  AddType<hilrig::ecu_brake_t>(&meta, opt.source_dir);
  AddType<hilrig::abs_state_t>(&meta, opt.source_dir);
  AddType<hilrig::rig_event_t>(&meta, opt.source_dir);
  AddType<hilrig::log_meta_t>(&meta, opt.source_dir);
  meta.n_types = static_cast<std::int32_t>(meta.type_names.size());
  auto file = [&](const std::string& role, const std::string& path) {
    meta.file_roles.push_back(role);
    meta.file_paths.push_back(path);
    meta.file_contents.push_back(ReadText(path));
  };
  file("scenario", opt.scenario_path);
  file("vehicle", sc.vehicle_file);
  file("road", sc.road_file);
  if (ecu) {
    file("dbc", dbc);
    file("mapping", mapping);
  }
  meta.n_files = static_cast<std::int32_t>(meta.file_roles.size());
  log.Write(hilrig::channels::kLogMeta, meta, 0);
  const char* brakes = opt.ecu == Ecu::kAbsOn    ? "mock ECU, ABS on"
                       : opt.ecu == Ecu::kAbsOff ? "mock ECU, ABS off"
                       : opt.axle >= 0           ? "pressure-controlled single axle"
                                                 : "base brakes";
  Event(&log, 0, -1, hilrig::rig_event_t::INFO, "run_start", "scenario " + sc.name + ", " + brakes);

  auto model = std::make_unique<sim_core::VehicleModel>(vp, road, sc.integration);
  model->Reset(sc.initial);
  sim_core::ScenarioDriver driver(sc, vp);
  const double period = sc.integration.frame_period_s;
  const auto n_frames = static_cast<std::int64_t>(std::ceil(sc.duration_s / period - 1e-9));
  hilrig::vehicle_state_t vs{};
  hilrig::driver_input_t di{};
  hilrig::ecu_brake_t eb{};
  hilrig::abs_state_t as{};
  Result r;
  bool braked = false, lamp_reported = false;
  double onset_t = 0;
  for (std::int64_t k = 0; k < n_frames; ++k) {
    const double t = static_cast<double>(k) * period;
    sim_core::ModelInput in;
    in.driver = driver.Update(t, *model);
    const bool pedal = in.driver.brake_pedal_force_n > 0.0 || in.driver.brake_pedal_travel > 0.0;
    if (pedal && !braked) {
      braked = true;
      onset_t = t;
      Event(&log, std::llround(t * 1e6), k - 1, hilrig::rig_event_t::INFO, "brake_onset",
            "pedal applied");
    }
    const bool control = ecu ? ecu->BeforeStep(t, *model, &in) : false;
    if (opt.axle >= 0) {
      const double p = braked ? opt.axle_pressure_bar * std::min(1.0, (t - onset_t) / 0.1) : 0.0;
      for (int i = 0; i < 4; ++i) {
        in.ecu_override[i] = true;
        in.ecu_pressure_bar[i] = sim_core::AxleOf(i) == opt.axle ? p : 0.0;
      }
    }
    const sim_core::StepStatus st = model->Step(in);
    if (st != sim_core::StepStatus::kOk) {
      Event(&log, std::llround(t * 1e6), k, hilrig::rig_event_t::ERROR, "model_fault",
            std::string("model fault '") + model->fault() + "'");
      break;
    }
    const std::int64_t utime = std::llround(model->time_s() * 1e6);
    const bool ecu_used = in.any_ecu_override();
    sim_core::core::FillVehicleState(*model, in.driver, ecu_used, utime, &vs);
    log.Write(hilrig::channels::kVehicleState, vs, utime);
    di.utime = utime;
    di.frame = vs.frame;
    di.steering_wheel_angle_rad = in.driver.steering_wheel_angle_rad;
    di.throttle = in.driver.throttle;
    di.brake_pedal_force_n = in.driver.brake_pedal_force_n;
    di.brake_pedal_travel = in.driver.brake_pedal_travel;
    di.parking_brake = in.driver.parking_brake;
    di.gear = static_cast<std::int8_t>(in.driver.gear);
    di.automatic = in.driver.automatic ? 1 : 0;
    log.Write(hilrig::channels::kDriverInput, di, utime);
    ++r.frames;
    if (ecu) {
      ecu->FillBrake(t, &eb);
      eb.utime = eb.rx_utime = utime;
      eb.frame = vs.frame;
      log.Write(hilrig::channels::kEcuBrake, eb, utime);
      if (control) {
        ecu->FillAbs(&as);
        as.utime = utime;
        as.frame = vs.frame;
        log.Write(hilrig::channels::kAbsState, as, utime);
        ++r.abs_states;
      }
      if (ecu->warning_lamp() && !lamp_reported) {
        lamp_reported = true;
        Event(&log, utime, vs.frame, hilrig::rig_event_t::WARNING, "abs_warning_lamp",
              "the ECU's ABS warning lamp is on");
      }
    } else if (opt.axle >= 0) {
      eb = hilrig::ecu_brake_t{};
      eb.utime = eb.rx_utime = utime;
      eb.frame = vs.frame;
      for (int i = 0; i < 4; ++i) {
        eb.pressure_bar[i] = in.ecu_pressure_bar[i];
        eb.pressure_valid[i] = 1;
      }
      eb.status = hilrig::ecu_brake_t::OK;
      eb.status_valid = 1;
      log.Write(hilrig::channels::kEcuBrake, eb, utime);
    }
    if (braked && model->output().speed_mps < sc.stopped_speed_mps) {
      r.stopped = true;
      if (sc.end == sim_core::EndCondition::kStopped) break;
    }
  }
  Event(&log, std::llround(model->time_s() * 1e6), vs.frame, hilrig::rig_event_t::INFO,
        "scenario_end", r.stopped ? "stopped" : "duration reached");
  log.Close();
  return r;
}

}  // namespace hilrig::report::testlog
