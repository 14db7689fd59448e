#include "hil_bridge/ecu_link.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "hil_bridge/dbc_parser.h"
#include "sim_core/config.h"
#include "sim_core/core/state_message.h"

namespace hilrig::bridge {
namespace {

constexpr double kKmhPerMps = 3.6;

int Index(const dbc::Message& m, const char* signal) {
  const dbc::SignalRef s = m.FindSignal(signal);
  if (!s.valid()) {
    throw std::runtime_error("DBC message " + m.name + ": expected a signal " + signal);
  }
  return s.index();
}

// The per-wheel signals of the reference DBC, in corner order (fl, fr, rl, rr).
void WheelSignalIndices(const LinkedMessage& ws, const LinkedMessage& p, const LinkedMessage& st,
                        std::array<int, 4>* ws_index, std::array<int, 4>* p_index,
                        std::array<int, 4>* active_index) {
  static const char* kWs[4] = {"WheelSpeed_FL", "WheelSpeed_FR", "WheelSpeed_RL", "WheelSpeed_RR"};
  static const char* kP[4] = {"WheelCylPressure_FL", "WheelCylPressure_FR", "WheelCylPressure_RL",
                              "WheelCylPressure_RR"};
  static const char* kA[4] = {"AbsActive_FL", "AbsActive_FR", "AbsActive_RL", "AbsActive_RR"};
  for (int i = 0; i < 4; ++i) {
    (*ws_index)[i] = Index(*ws.msg, kWs[i]);
    (*p_index)[i] = Index(*p.msg, kP[i]);
    (*active_index)[i] = Index(*st.msg, kA[i]);
  }
}

bool Encoded(dbc::Status s) { return s == dbc::Status::kOk || s == dbc::Status::kClamped; }

// Packs m.values, then the counter and checksum; advances the counter and the schedule (on a
// fixed grid, so late calls do not stretch the cycle; more than a cycle late starts afresh).
// A value the DBC cannot carry (NaN, infinite) is not sent at all: false, counted as bad_value
// on the sender, and the receiver's timeout takes over rather than a frame of zeros.
bool Pack(LinkedMessage* m, double t_s, BusFrame* out) {
  m->next_s += m->cycle_s;
  if (m->next_s <= t_s + 1e-9) m->next_s = t_s + m->cycle_s;
  out->id = m->msg->id;
  out->extended = m->msg->extended;
  out->len = m->msg->length;
  std::span<std::uint8_t> payload(out->data.data(), out->len);
  std::fill(payload.begin(), payload.end(), std::uint8_t{0});
  if (!Encoded(m->msg->Encode(std::span<const double>(m->values.data(), m->msg->signal_count()),
                              payload))) {
    ++m->rx.bad_value;
    return false;
  }
  m->protection.Apply(m->counter, payload);
  m->counter = m->protection.rolling().Next(m->counter);
  return true;
}

// The vehicle_state_t fields a TX signal can be filled from.
struct NamedScalar {
  const char* name;
  double hilrig::vehicle_state_t::*field;
};
struct NamedWheels {
  const char* name;
  double (hilrig::vehicle_state_t::*field)[4];
};
using VS = hilrig::vehicle_state_t;
constexpr NamedScalar kScalars[] = {
    {"sim_time_s", &VS::sim_time_s},
    {"x_m", &VS::x_m},
    {"y_m", &VS::y_m},
    {"z_m", &VS::z_m},
    {"roll_rad", &VS::roll_rad},
    {"pitch_rad", &VS::pitch_rad},
    {"yaw_rad", &VS::yaw_rad},
    {"vx_mps", &VS::vx_mps},
    {"vy_mps", &VS::vy_mps},
    {"vz_mps", &VS::vz_mps},
    {"p_radps", &VS::p_radps},
    {"q_radps", &VS::q_radps},
    {"r_radps", &VS::r_radps},
    {"speed_mps", &VS::speed_mps},
    {"ax_mps2", &VS::ax_mps2},
    {"ay_mps2", &VS::ay_mps2},
    {"az_mps2", &VS::az_mps2},
    {"fx_cg_mps2", &VS::fx_cg_mps2},
    {"fy_cg_mps2", &VS::fy_cg_mps2},
    {"fz_cg_mps2", &VS::fz_cg_mps2},
    {"fx_head_mps2", &VS::fx_head_mps2},
    {"fy_head_mps2", &VS::fy_head_mps2},
    {"fz_head_mps2", &VS::fz_head_mps2},
    {"master_pressure_bar", &VS::master_pressure_bar},
    {"engine_rpm", &VS::engine_rpm},
    {"steering_wheel_angle_rad", &VS::steering_wheel_angle_rad},
    {"throttle", &VS::throttle},
    {"brake_pedal_force_n", &VS::brake_pedal_force_n},
};
constexpr NamedWheels kWheels[] = {
    {"wheel_omega_radps", &VS::wheel_omega_radps},
    {"wheel_speed_mps", &VS::wheel_speed_mps},
    {"slip", &VS::slip},
    {"slip_angle_rad", &VS::slip_angle_rad},
    {"fx_n", &VS::fx_n},
    {"fy_n", &VS::fy_n},
    {"fz_n", &VS::fz_n},
    {"caliper_pressure_bar", &VS::caliper_pressure_bar},
    {"brake_torque_nm", &VS::brake_torque_nm},
    {"suspension_travel_m", &VS::suspension_travel_m},
    {"steer_angle_rad", &VS::steer_angle_rad},
    {"mu_road", &VS::mu_road},
};

// "name[i]" -> name, i; "name" -> name, -1. False when the brackets are malformed.
bool SplitIndex(std::string_view s, std::string_view* name, int* index) {
  const std::size_t open = s.find('[');
  if (open == std::string_view::npos) {
    *name = s;
    *index = -1;
    return true;
  }
  if (s.size() != open + 3 || s.back() != ']' || s[open + 1] < '0' || s[open + 1] > '9')
    return false;
  *name = s.substr(0, open);
  *index = s[open + 1] - '0';
  return true;
}

checksum::ChecksumKind KindOf(const std::string& s) {
  if (s == "crc8_sae_j1850") return checksum::ChecksumKind::kCrc8SaeJ1850;
  if (s == "e2e_p01") return checksum::ChecksumKind::kE2eP01;
  if (s == "xor8") return checksum::ChecksumKind::kXor8;
  if (s == "sum8") return checksum::ChecksumKind::kSum8;
  return checksum::ChecksumKind::kNone;
}

checksum::DataIdMode ModeOf(const std::string& s) {
  if (s == "alternating") return checksum::DataIdMode::kAlternating;
  if (s == "low") return checksum::DataIdMode::kLow;
  if (s == "nibble") return checksum::DataIdMode::kNibble;
  return checksum::DataIdMode::kBoth;
}

std::string SignalNames(const dbc::Message& m) {
  std::string names;
  for (const dbc::Signal& s : m.signals()) names += (names.empty() ? "" : ", ") + s.name;
  return names;
}

}  // namespace

RxCounters& RxCounters::operator+=(const RxCounters& o) {
  ok += o.ok;
  bad_length += o.bad_length;
  bad_checksum += o.bad_checksum;
  bad_counter += o.bad_counter;
  bad_value += o.bad_value;
  timeouts += o.timeouts;
  return *this;
}

bool FindStateField(std::string_view name, StateField* out) {
  std::string_view base;
  int index = -1;
  if (!SplitIndex(name, &base, &index)) return false;
  *out = StateField{};
  if (index < 0) {
    for (const NamedScalar& f : kScalars) {
      if (base == f.name) {
        out->scalar = f.field;
        return true;
      }
    }
    if (base == "gear") out->small = &VS::gear;
    if (base == "abs_available") out->small = &VS::abs_available;
    return out->small != nullptr;
  }
  if (index > 3) return false;
  for (const NamedWheels& f : kWheels) {
    if (base == f.name) {
      out->wheels = f.field;
      out->wheel = index;
      return true;
    }
  }
  return false;
}

std::string StateFieldNames() {
  std::string s;
  for (const NamedScalar& f : kScalars) s += std::string(s.empty() ? "" : ", ") + f.name;
  s += ", gear, abs_available";
  for (const NamedWheels& f : kWheels) s += std::string(", ") + f.name + "[0..3]";
  return s;
}

LinkedMessage LinkMessage(const dbc::Database& db, const sim_core::CanMessageMap& map,
                          const std::string& map_file) {
  using sim_core::ConfigError;
  const std::string side = map.tx ? "tx" : "rx";
  LinkedMessage m;
  m.msg = db.FindMessage(map.message);
  if (!m.msg) {
    std::string names;
    for (const dbc::Message& o : db.messages()) names += (names.empty() ? "" : ", ") + o.name;
    throw ConfigError(map_file, map.line, side + ".message",
                      "expected a message of the DBC (" + names + "); got \"" + map.message + "\"");
  }
  const std::string where = side + " " + map.message;
  const double dbc_cycle = m.msg->cycle_time_ms.value_or(0.0) / 1000.0;
  m.every_frame = map.cycle == sim_core::CanMessageMap::Cycle::kEveryFrame;
  if (map.cycle == sim_core::CanMessageMap::Cycle::kFixed) {
    m.cycle_s = map.cycle_s;
  } else if (dbc_cycle > 0) {
    m.cycle_s = dbc_cycle;
  } else if (map.tx && !m.every_frame) {
    throw ConfigError(map_file, map.line, where + ".cycle",
                      "\"dbc\", but the DBC gives no GenMsgCycleTime for " + map.message +
                          "; expected \"frame\" or seconds");
  } else {
    m.cycle_s = 0.01;
  }
  m.timeout_s = map.timeout_s > 0 ? map.timeout_s : 10.0 * m.cycle_s;
  if (!map.tx && map.timeout_s <= 0 && dbc_cycle <= 0) {
    throw ConfigError(map_file, map.line, where + ".timeout_s",
                      "missing; the DBC gives no GenMsgCycleTime for " + map.message);
  }

  // Counter and checksum.
  const int len = m.msg->length;
  checksum::ChecksumConfig cs;
  cs.kind = KindOf(map.checksum);
  checksum::RollingCounter rolling;
  dbc::SignalRef counter;
  if (!map.counter.empty()) {
    counter = m.msg->FindSignal(map.counter);
    if (!counter.valid()) {
      throw ConfigError(map_file, map.line, where + ".counter",
                        "expected a signal of " + map.message + " (" + SignalNames(*m.msg) +
                            "); got \"" + map.counter + "\"");
    }
    const dbc::Signal& c = counter.signal();
    if (c.is_signed || c.value_type != dbc::ValueType::kInteger || c.length > 31 ||
        c.factor != 1.0 || c.offset != 0.0) {
      throw ConfigError(map_file, map.line, where + ".counter",
                        "expected an unsigned integer signal of at most 31 bits with factor 1 and "
                        "offset 0 (" +
                            map.counter + " is not)");
    }
    rolling.bits = static_cast<std::uint8_t>(c.length);
  }
  if (cs.kind != checksum::ChecksumKind::kNone) {
    const int byte = map.checksum_byte >= 0 ? map.checksum_byte : len - 1;
    const int covered = map.checksum_length > 0 ? map.checksum_length : len;
    // E2E places its CRC by crc_offset_bits (checked below); `byte` is for the other kinds.
    if (covered > len ||
        (cs.kind != checksum::ChecksumKind::kE2eP01 && (byte >= len || byte >= covered))) {
      throw ConfigError(map_file, map.line, where + ".checksum",
                        "expected the checksum byte (" + std::to_string(byte) +
                            ") inside the covered bytes (" + std::to_string(covered) + ") of the " +
                            std::to_string(len) + "-byte message");
    }
    cs.byte_index = static_cast<std::uint16_t>(byte);
    cs.length_bytes = static_cast<std::uint16_t>(map.checksum_length);
    if (cs.kind == checksum::ChecksumKind::kE2eP01) {
      cs.e2e.data_id = static_cast<std::uint16_t>(map.e2e_data_id);
      cs.e2e.mode = ModeOf(map.e2e_data_id_mode);
      cs.e2e.crc_offset_bits = static_cast<std::uint16_t>(
          map.e2e_crc_offset_bits >= 0 ? map.e2e_crc_offset_bits : (len - 1) * 8);
      cs.e2e.counter_offset_bits = static_cast<std::uint16_t>(map.e2e_counter_offset_bits);
      cs.e2e.nibble_offset_bits = static_cast<std::uint16_t>(map.e2e_nibble_offset_bits);
      cs.e2e.data_length_bits = static_cast<std::uint16_t>(covered * 8);
      if (cs.e2e.crc_offset_bits / 8 >= covered || cs.e2e.counter_offset_bits + 4 > covered * 8 ||
          (cs.e2e.mode == checksum::DataIdMode::kNibble &&
           cs.e2e.nibble_offset_bits + 4 > covered * 8)) {
        throw ConfigError(map_file, map.line, where + ".checksum",
                          "expected the E2E CRC and counter inside the " + std::to_string(covered) +
                              " covered bytes");
      }
    }
  }
  m.protection = checksum::MessageProtection(counter, cs, rolling);

  if (m.msg->signal_count() > m.values.size()) {
    throw ConfigError(map_file, map.line, where,
                      "the DBC gives " + map.message + " " + std::to_string(m.msg->signal_count()) +
                          " signals; at most 64 are supported");
  }
  m.max_counter_jump = static_cast<std::uint32_t>(map.max_counter_jump);
  // Start values for the signals nobody maps (GenSigStartValue, else 0).
  for (std::size_t k = 0; k < m.msg->signal_count(); ++k) {
    const dbc::Signal& sig = m.msg->signals()[k];
    m.values[k] = sig.start_value_raw ? *sig.start_value_raw * sig.factor + sig.offset : 0.0;
  }

  // Signals.
  if (map.signals.size() > m.signals.size()) {
    throw ConfigError(map_file, map.line, where + ".signals", "expected at most 64 signals");
  }
  for (const sim_core::CanSignalMap& sm : map.signals) {
    LinkedSignal ls;
    const dbc::SignalRef ref = m.msg->FindSignal(sm.signal);
    if (!ref.valid()) {
      throw ConfigError(map_file, sm.line, where + ".signal",
                        "expected a signal of " + map.message + " (" + SignalNames(*m.msg) +
                            "); got \"" + sm.signal + "\"");
    }
    if (sm.signal == map.counter) {
      throw ConfigError(map_file, sm.line, where + ".signal",
                        sm.signal + " is the message's counter; it is not mapped to a field");
    }
    ls.index = ref.index();
    ls.scale = sm.scale;
    ls.offset = sm.offset;
    ls.absolute = sm.absolute;
    ls.has_above = sm.above.has_value();
    ls.above = sm.above.value_or(0.0);
    if (map.tx) {
      if (!FindStateField(sm.field, &ls.source)) {
        throw ConfigError(map_file, sm.line, where + "." + sm.signal + ".field",
                          "expected a numeric vehicle_state_t field (" + StateFieldNames() +
                              "); got \"" + sm.field + "\"");
      }
    } else {
      std::string_view base;
      int index = -1;
      const bool split = SplitIndex(sm.field, &base, &index);
      if (split && base == "pressure_bar" && index >= 0 && index < 4) {
        ls.target = RxTarget::kPressure;
      } else if (split && base == "abs_active" && index >= 0 && index < 4) {
        ls.target = RxTarget::kAbsActive;
      } else if (split && base == "warning_lamp" && index < 0) {
        ls.target = RxTarget::kWarningLamp;
      } else if (split && base == "fault_code" && index < 0) {
        ls.target = RxTarget::kFaultCode;
      } else {
        throw ConfigError(map_file, sm.line, where + "." + sm.signal + ".field",
                          "expected an ecu_brake_t field (pressure_bar[0..3], abs_active[0..3], "
                          "warning_lamp, fault_code); got \"" +
                              sm.field + "\"");
      }
      ls.wheel = std::max(index, 0);
    }
    m.signals[static_cast<std::size_t>(m.signal_count++)] = ls;
  }
  return m;
}

const sim_core::CanMessageMap& FindMapped(const sim_core::CanMapping& map, bool tx,
                                          const char* message) {
  for (const sim_core::CanMessageMap& m : tx ? map.tx : map.rx) {
    if (m.message == message) return m;
  }
  throw std::runtime_error(map.source_file + ": expected a [[" + (tx ? "tx" : "rx") +
                           "]] message " + message);
}

bool ReceiveChecked(LinkedMessage* m, std::span<const std::uint8_t> payload, double t_s) {
  if (payload.size() != m->msg->length) {
    ++m->rx.bad_length;
    return false;
  }
  if (!m->protection.Verify(payload)) {
    ++m->rx.bad_checksum;
    return false;
  }
  const std::uint32_t c = m->protection.ReadCounter(payload);
  // A repeated counter, or a jump after a recent frame, is refused; after a silence longer
  // than the timeout any counter starts a new sequence. A message without a counter has no
  // sequence (its ReadCounter is always 0).
  const bool recent = m->fresh(t_s);
  if (m->has_counter && recent && m->protection.has_counter() &&
      (m->protection.rolling().Delta(m->counter, c) == 0 ||
       m->protection.rolling().Delta(m->counter, c) > m->max_counter_jump)) {
    ++m->rx.bad_counter;
    m->counter = c;  // resynchronise on the next one
    return false;
  }
  std::array<double, 64> tmp{};
  const std::size_t n = m->msg->signal_count();
  if (m->msg->Decode(payload, std::span<double>(tmp.data(), n),
                     std::span<bool>(m->valid.data(), n)) != dbc::Status::kOk) {
    ++m->rx.bad_value;
    return false;
  }
  std::copy(tmp.begin(), tmp.begin() + static_cast<long>(n),
            m->values.begin());  // whole or nothing
  m->counter = c;
  m->has_counter = true;
  m->last_rx_s = t_s;
  m->was_fresh = true;
  ++m->rx.ok;
  return true;
}

// ------------------------------------------------------------------------------- rig side

RigSide::RigSide(const dbc::Database& db, const sim_core::CanMapping& map) {
  if (map.tx.size() > kMaxMessages || map.rx.size() > kMaxMessages) {
    throw sim_core::ConfigError(
        map.source_file, 1, "",
        "expected at most " + std::to_string(kMaxMessages) + " [[tx]] and as many [[rx]] messages");
  }
  for (const sim_core::CanMessageMap& m : map.tx)
    tx_[n_tx_++] = LinkMessage(db, m, map.source_file);
  for (const sim_core::CanMessageMap& m : map.rx) {
    rx_[n_rx_] = LinkMessage(db, m, map.source_file);
    const LinkedMessage& l = rx_[n_rx_];
    for (int k = 0; k < l.signal_count; ++k) {
      const LinkedSignal& s = l.signals[k];
      const sim_core::CanSignalMap& sm = m.signals[static_cast<std::size_t>(k)];
      auto once = [&](int* slot, const char* what) {
        if (*slot >= 0 && *slot != n_rx_) {
          throw sim_core::ConfigError(map.source_file, sm.line, "rx " + m.message,
                                      std::string(what) + " is already mapped from " +
                                          rx_[*slot].msg->name +
                                          "; expected each ecu_brake_t field from one message");
        }
        *slot = n_rx_;
      };
      if (s.target == RxTarget::kPressure) once(&pressure_msg_[s.wheel], sm.field.c_str());
      if (s.target == RxTarget::kAbsActive || s.target == RxTarget::kWarningLamp ||
          s.target == RxTarget::kFaultCode)
        once(&status_msg_, "the status (abs_active, warning_lamp, fault_code)");
    }
    ++n_rx_;
  }
}

int RigSide::Transmit(double t_s, const hilrig::vehicle_state_t& s, bool new_state, BusFrame* out) {
  int n = 0;
  for (int k = 0; k < n_tx_; ++k) {
    LinkedMessage& m = tx_[k];
    if (m.every_frame ? !new_state : t_s + 1e-9 < m.next_s) continue;
    for (int j = 0; j < m.signal_count; ++j) {
      const LinkedSignal& ls = m.signals[j];
      double v = ls.source.Get(s);
      if (ls.absolute) v = std::fabs(v);
      v = v * ls.scale + ls.offset;
      if (ls.has_above) v = v > ls.above ? 1.0 : 0.0;
      m.values[ls.index] = v;
    }
    if (Pack(&m, t_s, &out[n])) ++n;
  }
  sent_ += n;
  return n;
}

RigSide::RxResult RigSide::Receive(const BusFrame& f, double t_s) {
  for (int k = 0; k < n_rx_; ++k) {
    LinkedMessage& m = rx_[k];
    if (f.id != m.msg->id || f.extended != m.msg->extended) continue;
    if (!ReceiveChecked(&m, std::span<const std::uint8_t>(f.data.data(), f.len), t_s))
      return RxResult::kRejected;
    for (int j = 0; j < m.signal_count; ++j) {
      const LinkedSignal& ls = m.signals[j];
      const double v = m.values[ls.index] * ls.scale + ls.offset;
      switch (ls.target) {
        case RxTarget::kPressure:
          pressure_bar_[ls.wheel] = v;
          break;
        case RxTarget::kAbsActive:
          abs_active_[ls.wheel] = v > 0.5;
          break;
        case RxTarget::kWarningLamp:
          lamp_ = v > 0.5;
          break;
        case RxTarget::kFaultCode:
          fault_code_ = static_cast<std::int32_t>(std::lround(v));
          break;
        case RxTarget::kNone:
          break;
      }
    }
    return RxResult::kAccepted;
  }
  return RxResult::kNotMapped;
}

int RigSide::UpdateTimeouts(double t_s) {
  int n = 0;
  for (int k = 0; k < n_rx_; ++k) {
    LinkedMessage& m = rx_[k];
    if (m.was_fresh && !m.fresh(t_s)) {
      m.was_fresh = false;
      ++m.rx.timeouts;
      ++n;
    }
  }
  return n;
}

void RigSide::Fill(double t_s, hilrig::ecu_brake_t* out) const {
  bool all = true, any = false;
  for (int i = 0; i < 4; ++i) {
    const bool valid = pressure_msg_[i] >= 0 && rx_[pressure_msg_[i]].fresh(t_s);
    out->pressure_bar[i] = pressure_bar_[i];
    out->pressure_valid[i] = valid && !(status_msg_ >= 0 && rx_[status_msg_].fresh(t_s) &&
                                        fault_code_ != 0);  // FAULT: not to be used
    out->abs_active[i] = abs_active_[i];
    all = all && valid;
    any = any || valid;
  }
  const bool status_valid = status_msg_ >= 0 && rx_[status_msg_].fresh(t_s);
  out->warning_lamp = lamp_;
  out->fault_code = fault_code_;
  out->status_valid = status_valid;
  out->status = !any                                          ? hilrig::ecu_brake_t::OFF
                : status_valid && fault_code_ != 0            ? hilrig::ecu_brake_t::FAULT
                : !all || (status_msg_ >= 0 && !status_valid) ? hilrig::ecu_brake_t::DEGRADED
                                                              : hilrig::ecu_brake_t::OK;
}

bool RigSide::pressures_fresh(double t_s) const {
  for (int i = 0; i < 4; ++i) {
    if (pressure_msg_[i] < 0 || !rx_[pressure_msg_[i]].fresh(t_s)) return false;
  }
  return true;
}

bool RigSide::carries_pressures(std::uint32_t id) const {
  for (int i = 0; i < 4; ++i) {
    if (pressure_msg_[i] >= 0 && rx_[pressure_msg_[i]].msg->id == id) return true;
  }
  return false;
}

RxCounters RigSide::rx_totals() const {
  RxCounters c;
  for (int k = 0; k < n_rx_; ++k) c += rx_[k].rx;
  return c;
}
std::int64_t RigSide::frames_rejected() const { return rx_totals().rejected(); }
std::int64_t RigSide::frames_received() const { return rx_totals().ok; }

// ------------------------------------------------------------------------------- mock ECU

MockEcu::MockEcu(const dbc::Database& db, const sim_core::CanMapping& map, const AbsParams& abs,
                 const HydraulicParams& hydraulics, bool abs_enabled)
    : abs_(abs),
      hu_(hydraulics),
      wheel_speeds_(LinkMessage(db, FindMapped(map, true, "WHEEL_SPEEDS"), map.source_file)),
      brake_demand_(LinkMessage(db, FindMapped(map, true, "BRAKE_DEMAND"), map.source_file)),
      pressures_(LinkMessage(db, FindMapped(map, false, "ABS_PRESSURES"), map.source_file)),
      status_(LinkMessage(db, FindMapped(map, false, "ABS_STATUS"), map.source_file)) {
  // This end sends on the DBC's cycle whatever the rig's mapping says of its own timing.
  for (LinkedMessage* m : {&pressures_, &status_}) m->every_frame = false;
  abs_.SetEnabled(abs_enabled);
  WheelSignalIndices(wheel_speeds_, pressures_, status_, &ws_index_, &p_index_, &active_index_);
  mc_index_ = Index(*brake_demand_.msg, "MasterCylPressure");
  lamp_index_ = Index(*status_.msg, "AbsWarningLamp");
  state_index_ = Index(*status_.msg, "EcuState");
  cycles_index_ = Index(*status_.msg, "AbsCycleCount");
  vref_index_ = Index(*status_.msg, "VehicleSpeedEst");
}

void MockEcu::Receive(const BusFrame& f, double t_s) {
  const std::span<const std::uint8_t> payload(f.data.data(), f.len);
  if (f.id == wheel_speeds_.msg->id && ReceiveChecked(&wheel_speeds_, payload, t_s)) {
    for (int i = 0; i < 4; ++i)
      in_.wheel_speed_mps[i] = wheel_speeds_.values[ws_index_[i]] / kKmhPerMps;
  } else if (f.id == brake_demand_.msg->id && ReceiveChecked(&brake_demand_, payload, t_s)) {
    in_.master_pressure_bar = brake_demand_.values[mc_index_];
  }
}

void MockEcu::Step(double t_s, double dt_s) {
  const double period = abs_.params().control_period_s;
  if (t_s + 1e-9 >= next_control_s_) {
    const AbsOutput& ao = abs_.Step(in_, period);
    for (int i = 0; i < 4; ++i) {
      hin_.valves[i] = ao.wheel[i].valves;
      if (ao.wheel[i].active) active_s_[i] += period;
    }
    hin_.pump_on = ao.status.pump_on;
    next_control_s_ = t_s + period;
    ++control_periods_;
  }
  hin_.master_pressure_bar = in_.master_pressure_bar;
  hu_.Step(hin_, dt_s);
}

int MockEcu::Transmit(double t_s, BusFrame* out) {
  int n = 0;
  if (t_s + 1e-9 >= pressures_.next_s) {
    for (int i = 0; i < 4; ++i) pressures_.values[p_index_[i]] = hu_.wheel_pressure_bar(i);
    if (Pack(&pressures_, t_s, &out[n])) ++n;
  }
  if (t_s + 1e-9 >= status_.next_s) {
    const AbsOutput& ao = abs_.output();
    std::uint32_t cycles = 0;
    for (int i = 0; i < 4; ++i) {
      status_.values[active_index_[i]] = ao.wheel[i].active ? 1.0 : 0.0;
      cycles += ao.wheel[i].cycles;
    }
    status_.values[lamp_index_] = ao.status.warning_lamp ? 1.0 : 0.0;
    status_.values[state_index_] = ao.status.faults ? 4.0 : (abs_.enabled() ? 1.0 : 3.0);
    status_.values[cycles_index_] = static_cast<double>(cycles % 256);
    status_.values[vref_index_] = std::min(127.0, ao.reference_speed_mps * kKmhPerMps);
    if (Pack(&status_, t_s, &out[n])) ++n;
  }
  return n;
}

static_assert(
    hilrig::abs_state_t::PASS_THROUGH == static_cast<int>(::hil_bridge::AbsPhase::kPassThrough) &&
        hilrig::abs_state_t::HOLD_DECEL == static_cast<int>(::hil_bridge::AbsPhase::kHoldDecel) &&
        hilrig::abs_state_t::DUMP == static_cast<int>(::hil_bridge::AbsPhase::kDump) &&
        hilrig::abs_state_t::HOLD_AFTER_DUMP ==
            static_cast<int>(::hil_bridge::AbsPhase::kHoldAfterDump) &&
        hilrig::abs_state_t::BUILD == static_cast<int>(::hil_bridge::AbsPhase::kBuild) &&
        hilrig::abs_state_t::HOLD_ACCEL == static_cast<int>(::hil_bridge::AbsPhase::kHoldAccel) &&
        hilrig::abs_state_t::PULSE_BUILD == static_cast<int>(::hil_bridge::AbsPhase::kPulseBuild),
    "abs_state_t's phase constants are hil_bridge::AbsPhase's values");

void MockEcu::FillAbsState(hilrig::abs_state_t* out) const {
  const AbsOutput& ao = abs_.output();
  out->enabled = abs_.enabled();
  out->reference_speed_mps = ao.reference_speed_mps;
  for (int i = 0; i < 4; ++i) {
    const ::hil_bridge::AbsWheelOutput& w = ao.wheel[i];
    out->phase[i] = static_cast<std::int8_t>(w.phase);
    out->active[i] = w.active;
    out->cycles[i] = static_cast<std::int32_t>(w.cycles);
    out->slip[i] = w.slip;
    out->wheel_accel_mps2[i] = w.accel_mps2;
    out->inlet_open[i] = w.valves.inlet_open;
    out->outlet_open[i] = w.valves.outlet_open;
    out->pressure_bar[i] = hu_.wheel_pressure_bar(i);
  }
  out->pump_on = ao.status.pump_on;
  out->warning_lamp = ao.status.warning_lamp;
}

std::int64_t MockEcu::frames_rejected() const {
  return wheel_speeds_.rx.rejected() + brake_demand_.rx.rejected();
}

// ------------------------------------------------------------------------------- in process

InProcessEcu::InProcessEcu(const std::string& dbc_path, const std::string& mapping_path,
                           bool abs_enabled, const AbsParams& abs)
    : db_(dbc::LoadDbcFile(dbc_path)),
      map_(sim_core::LoadCanMapping(mapping_path)),
      rig_(db_, map_),
      ecu_(db_, map_, abs, HydraulicParams{}, abs_enabled),
      abs_enabled_(abs_enabled) {}

void InProcessEcu::BeforeStep(double t_s, const sim_core::VehicleModel& model,
                              sim_core::ModelInput* in) {
  sim_core::core::FillVehicleState(model, in->driver, false, 0, &state_);
  BusFrame frames[RigSide::kMaxMessages];
  const int n_rig = rig_.Transmit(t_s, state_, true, frames);
  for (int i = 0; i < n_rig; ++i) ecu_.Receive(frames[i], t_s);
  ecu_.Step(t_s, t_s > last_t_ ? t_s - last_t_ : model.integration().frame_period_s);
  last_t_ = t_s;
  const int n_ecu = ecu_.Transmit(t_s, frames);
  for (int i = 0; i < n_ecu; ++i) rig_.Receive(frames[i], t_s);
  const bool fresh = rig_.pressures_fresh(t_s);
  for (int i = 0; i < 4; ++i) {
    in->ecu_override[i] = fresh;
    in->ecu_pressure_bar[i] = rig_.pressure_bar(i);
  }
}

void InProcessEcu::Summarize(sim_core::EcuRunSummary* out) const {
  out->present = true;
  out->abs_enabled = abs_enabled_;
  out->warning_lamp = rig_.warning_lamp();
  for (int i = 0; i < 4; ++i) {
    out->abs_cycles[i] = ecu_.abs().wheel[i].cycles;
    out->abs_active_s[i] = ecu_.active_time_s(i);
    out->cycles_per_s[i] =
        out->abs_active_s[i] > 0 ? out->abs_cycles[i] / out->abs_active_s[i] : 0.0;
  }
  out->frames_sent = rig_.frames_sent();
  out->frames_received = rig_.frames_received();
  out->frames_rejected = rig_.frames_rejected() + ecu_.frames_rejected();
}

}  // namespace hilrig::bridge
