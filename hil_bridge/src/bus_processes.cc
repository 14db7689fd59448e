#include "hil_bridge/bus_processes.h"

#include <lcm/lcm.h>
#include <poll.h>
#include <time.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <vector>

#include "hil_bridge/dbc_parser.h"
#include "hil_bridge/ecu_link.h"
#include "hil_bridge/socketcan.h"
#include "hilrig/can_frames_t.hpp"
#include "hilrig/can_stats_t.hpp"
#include "hilrig/ecu_brake_t.hpp"
#include "hilrig/frame_ack_t.hpp"
#include "hilrig/rig_event_t.hpp"
#include "hilrig/vehicle_state_t.hpp"
#include "lcmtypes/channels.h"
#include "rt/clock.h"
#include "rt/mailbox.h"
#include "rt/realtime.h"
#include "sim_core/config.h"

namespace hilrig::bridge {
namespace {

std::int64_t MonoNs() { return rt::MonotonicNs(); }
std::int64_t WallUs() { return rt::WallUs(); }
double SecondsSince(std::int64_t t0_ns) { return static_cast<double>(MonoNs() - t0_ns) / 1e9; }
void SleepUs(long us) {
  timespec d{0, us * 1000L};
  nanosleep(&d, nullptr);
}

hil_bridge::CanFrame ToCan(const BusFrame& b) {
  hil_bridge::CanFrame f;
  f.id = b.id;
  f.extended = b.extended;
  f.len = b.len;
  std::memcpy(f.data, b.data.data(), b.len);
  return f;
}
BusFrame FromCan(const hil_bridge::CanFrame& f) {
  BusFrame b;
  b.id = f.id;
  b.extended = f.extended;
  b.len = f.len;
  std::memcpy(b.data.data(), f.data, f.len);
  return b;
}

// Sends, retrying a short while on back-off (the device queue is full).
bool SendFrame(hil_bridge::CanSocket& s, const BusFrame& b) {
  const hil_bridge::CanFrame f = ToCan(b);
  for (int i = 0; i < 50; ++i) {
    const hil_bridge::SendStatus st = s.Send(f, MonoNs());
    if (st == hil_bridge::SendStatus::kOk) return true;
    if (st != hil_bridge::SendStatus::kBackoff) return false;
    SleepUs(200);
  }
  return false;
}

// SCHED_FIFO for a bus process when the rig file asks; memory locked with it.
void ApplyPriority(const BusProcessOptions& opt, const char* who, std::ostream& out) {
  if (opt.rt_priority <= 0) return;
  rt::RtConfig rc;
  rc.priority = opt.rt_priority;
  rc.lock_memory = true;
  const rt::RtReport r = rt::ApplyToCurrentThread(rc);
  if (!r.ok())
    out << who << ": real-time set-up partly refused, running on:\n" << r.ToString() << "\n";
}

template <typename M>
void Publish(lcm_t* lcm, const char* channel, const M& m, std::vector<std::uint8_t>* buf) {
  buf->resize(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(buf->data(), 0, static_cast<int>(buf->size()));
  lcm_publish(lcm, channel, buf->data(), static_cast<unsigned int>(buf->size()));
}

}  // namespace

int ClassicFrameBits(std::uint8_t len, bool extended) {
  return (extended ? 67 : 47) + 8 * std::min<int>(len, 8);
}

std::string FormatCanStats(const hilrig::can_stats_t& s) {
  static const char* kStates[] = {"error-active", "error-warning", "error-passive", "bus-off"};
  char text[400];
  std::snprintf(text, sizeof text,
                "state=%s load_pct=%.2f frames_per_s=%.1f bus=%lld tx=%lld tx_dropped=%lld "
                "backoffs=%lld rx=%lld rx_dropped=%lld rejected=%lld (length=%lld checksum=%lld "
                "counter=%lld value=%lld) timeouts=%lld error_frames=%lld",
                kStates[std::clamp<int>(s.state, 0, 3)], s.load_pct, s.frames_per_s,
                static_cast<long long>(s.bus_frames), static_cast<long long>(s.tx_frames),
                static_cast<long long>(s.tx_dropped), static_cast<long long>(s.tx_backoffs),
                static_cast<long long>(s.rx_frames), static_cast<long long>(s.rx_dropped),
                static_cast<long long>(s.rx_rejected), static_cast<long long>(s.rx_bad_length),
                static_cast<long long>(s.rx_bad_checksum), static_cast<long long>(s.rx_bad_counter),
                static_cast<long long>(s.rx_bad_value), static_cast<long long>(s.rx_timeouts),
                static_cast<long long>(s.error_frames));
  return text;
}

std::string CanChannel(const char* prefix, const std::string& iface) {
  std::string ch = prefix;
  for (char c : iface) ch += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return ch;
}

int RunMockEcuProcess(const BusProcessOptions& opt, const std::atomic<bool>& stop,
                      std::ostream& out) {
  const dbc::Database db = dbc::LoadDbcFile(opt.dbc_path);
  const sim_core::CanMapping map = sim_core::LoadCanMapping(opt.mapping_path);
  MockEcu ecu(db, map, AbsParams{}, HydraulicParams{}, opt.abs_enabled);
  const dbc::Message* ws = db.FindMessage("WHEEL_SPEEDS");
  const dbc::Message* bd = db.FindMessage("BRAKE_DEMAND");
  if (!ws || !bd)
    throw std::runtime_error(opt.dbc_path + ": expected WHEEL_SPEEDS and BRAKE_DEMAND");
  hil_bridge::CanSocketOptions so;
  so.filters = {{ws->id, CAN_SFF_MASK | CAN_EFF_FLAG}, {bd->id, CAN_SFF_MASK | CAN_EFF_FLAG}};
  hil_bridge::CanSocket sock(opt.iface, so);
  ApplyPriority(opt, "rig ecu", out);
  const double period = ws->cycle_time_ms.value_or(5.0) / 1000.0;
  double t = 0.0;
  std::int64_t cycles = 0, sent = 0, send_failures = 0, backlog_skipped = 0;
  const std::int64_t start = MonoNs();
  std::int64_t last_traffic = start;
  // Frames are taken in batches of what is queued. Within a batch, a WHEEL_SPEEDS frame that
  // waited more than 3 cycles with a newer WHEEL_SPEEDS behind it is a backlog (this process
  // was stopped or starved): an ECU acts on its sensors' present, so it skips to the newest one
  // rather than answering every stale frame in a burst. In lockstep only one is ever queued, so
  // every frame is answered however late.
  constexpr int kBatch = 64;
  std::array<hil_bridge::CanFrame, kBatch> batch;
  std::array<std::int64_t, kBatch> batch_ts{};
  BusFrame txf[2];
  const std::int64_t stale_ns = static_cast<std::int64_t>(3 * period * 1e9);
  while (!stop.load() && SecondsSince(start) < opt.seconds) {
    int n_batch = 0;
    while (n_batch < kBatch) {
      const hil_bridge::RecvStatus st = sock.Receive(&batch[n_batch], &batch_ts[n_batch]);
      if (st == hil_bridge::RecvStatus::kFrame) {
        ++n_batch;
      } else if (st != hil_bridge::RecvStatus::kErrorFrame) {
        break;
      }
    }
    if (n_batch == 0) {
      if (cycles > 0 && SecondsSince(last_traffic) > opt.idle_exit_s) break;
      pollfd pfd{sock.fd(), POLLIN, 0};
      poll(&pfd, 1, 50);  // until a frame comes (or 50 ms, to see stop and the idle limit)
      continue;
    }
    last_traffic = MonoNs();
    int last_ws = -1;
    for (int k = 0; k < n_batch; ++k)
      if (batch[k].id == ws->id) last_ws = k;
    const std::int64_t now_ns = WallUs() * 1000;
    for (int k = 0; k < n_batch; ++k) {
      const BusFrame b = FromCan(batch[k]);
      if (b.id == ws->id && k != last_ws && batch_ts[k] > 0 && now_ns - batch_ts[k] > stale_ns) {
        ++backlog_skipped;
        continue;
      }
      ecu.Receive(b, t);
      if (b.id != ws->id) continue;
      // One control period per wheel-speed frame: the controller once, the hydraulics in 1 ms.
      const int sub = std::max(1, static_cast<int>(std::lround(period / 0.001)));
      for (int j = 0; j < sub; ++j) ecu.Step(t + j * (period / sub), period / sub);
      t += period;
      ++cycles;
      const int n = ecu.Transmit(t - period, txf);
      for (int i = 0; i < n; ++i) (SendFrame(sock, txf[i]) ? sent : send_failures)++;
    }
  }
  out << "mock ECU on " << opt.iface << ": ABS " << (opt.abs_enabled ? "on" : "off") << ", "
      << cycles << " control periods, frames sent " << sent << " (" << send_failures
      << " failed), rejected " << ecu.frames_rejected() << ", stale backlog frames skipped "
      << backlog_skipped << ", bus " << ToString(sock.bus_state().state) << "\n";
  return 0;
}

namespace {

// rig bridge: one object so the loop's parts share the sockets, LCM and counters.
class Bridge {
 public:
  Bridge(const BusProcessOptions& opt, const std::atomic<bool>& stop)
      : opt_(opt),
        stop_(stop),
        db_(dbc::LoadDbcFile(opt.dbc_path)),
        map_(sim_core::LoadCanMapping(opt.mapping_path)),
        rig_(db_, map_),
        ctl_(opt.iface, ControlOptions(rig_)),
        mon_(opt.iface, MonitorOptions()),
        raw_channel_(CanChannel(hilrig::channels::kCanRawPrefix, opt.iface)),
        stats_channel_(CanChannel(hilrig::channels::kCanStatsPrefix, opt.iface)) {
    lcm_ = lcm_create(opt.lcm_url.c_str());
    if (!lcm_) throw std::runtime_error("rig bridge: cannot open LCM at \"" + opt.lcm_url + "\"");
    lcm_subscribe(lcm_, hilrig::channels::kVehicleState, &Bridge::OnState, this);
    states_.reserve(4096);
    buf_.reserve(16384);
    ResetRaw();
    for (int k = 0; k < rig_.tx_count(); ++k) {
      tx_ids_[k] = rig_.tx(k).msg->id;
      // Lockstep: the mock ECU runs one control period per WHEEL_SPEEDS frame and answers it.
      if (k == 0 || rig_.tx(k).msg->name == "WHEEL_SPEEDS") clock_id_ = tx_ids_[k];
    }
    for (int k = 0; k < rig_.rx_count(); ++k) {
      if (rig_.carries_pressures(rig_.rx(k).msg->id))
        pressure_cycle_s_ = std::min(pressure_cycle_s_, rig_.rx(k).cycle_s);
    }
    start_ = MonoNs();
    stats_.iface = opt.iface;
  }
  ~Bridge() {
    if (lcm_) lcm_destroy(lcm_);
  }
  Bridge(const Bridge&) = delete;
  Bridge& operator=(const Bridge&) = delete;

  int Run(std::ostream& out);

 private:
  static hil_bridge::CanSocketOptions ControlOptions(const RigSide& rig) {
    hil_bridge::CanSocketOptions so;
    for (int k = 0; k < rig.rx_count(); ++k) {
      const dbc::Message& m = *rig.rx(k).msg;
      so.filters.push_back(
          {m.extended ? (m.id | CAN_EFF_FLAG) : m.id,
           (m.extended ? CAN_EFF_MASK : CAN_SFF_MASK) | CAN_EFF_FLAG | CAN_RTR_FLAG});
    }
    if (so.filters.empty()) so.filters.push_back({0, CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_SFF_MASK});
    return so;
  }
  static hil_bridge::CanSocketOptions MonitorOptions() {
    hil_bridge::CanSocketOptions so;  // every id; error frames go to the control socket
    so.error_mask = 0;
    so.rcvbuf_bytes = 1 << 20;
    return so;
  }
  static void OnState(const lcm_recv_buf_t* rb, const char*, void* user) {
    auto* b = static_cast<Bridge*>(user);
    hilrig::vehicle_state_t m{};
    if (m.decode(rb->data, 0, static_cast<int>(rb->data_size)) < 0) {
      ++b->bad_states_;
      return;
    }
    b->states_.push_back(m);
  }

  template <typename M>
  void Publish(const char* channel, const M& m) {
    hilrig::bridge::Publish(lcm_, channel, m, &buf_);
  }
  void Event(std::int8_t severity, const char* kind, const std::string& text) {
    hilrig::rig_event_t ev{};
    ev.utime = WallUs();
    ev.frame = last_frame_;
    ev.source = "hil_bridge";
    ev.severity = severity;
    ev.kind = kind;
    ev.text = text;
    Publish(hilrig::channels::kEvent, ev);
  }
  double Now() const { return static_cast<double>(MonoNs() - start_) / 1e9; }
  bool IsTxId(std::uint32_t id) const {
    for (int k = 0; k < rig_.tx_count(); ++k)
      if (tx_ids_[k] == id) return true;
    return false;
  }

  void Send(const BusFrame& b) {
    if (SendFrame(ctl_, b)) {
      ++stats_.tx_frames;
    } else {
      ++stats_.tx_dropped;
    }
  }
  // At most this many frames per socket per pass, so that a flooded bus cannot keep the loop
  // from its cycle (the kernel queues the rest; SO_RXQ_OVFL counts what it drops).
  static constexpr int kMaxFramesPerPass = 64;
  static constexpr int kRawBatch = 64;

  // Every frame on the bus: load, count and the raw channel.
  void DrainMonitor() {
    hil_bridge::CanFrame f;
    std::int64_t ts = 0;
    for (int k = 0; k < kMaxFramesPerPass; ++k) {
      const hil_bridge::RecvStatus st = mon_.Receive(&f, &ts);
      if (st == hil_bridge::RecvStatus::kErrorFrame) continue;
      if (st != hil_bridge::RecvStatus::kFrame) break;
      ++stats_.bus_frames;
      ++window_frames_;
      window_bits_ += ClassicFrameBits(f.len, f.extended);
      if (!opt_.raw_frames) continue;
      if (raw_.n == 0) raw_start_ns_ = MonoNs();
      raw_.t_us[raw_.n] = ts > 0 ? ts / 1000 : WallUs();
      raw_.id[raw_.n] = static_cast<std::int32_t>(f.id);
      raw_.flags[raw_.n] = static_cast<std::int8_t>(
          (f.extended ? hilrig::can_frames_t::EXTENDED : 0) |
          (f.fd ? hilrig::can_frames_t::FD : 0) | (f.brs ? hilrig::can_frames_t::BRS : 0) |
          (IsTxId(f.id) ? hilrig::can_frames_t::TX : 0));
      raw_.len[raw_.n] = static_cast<std::int8_t>(f.len);
      std::memcpy(raw_.data.data() + raw_.n_data, f.data, f.len);
      raw_.n_data += f.len;
      if (++raw_.n == kRawBatch) FlushRaw(true);
    }
    FlushRaw(false);
  }
  // Publishes the batch of raw frames when it is full, 10 ms old, or `now`.
  void FlushRaw(bool now) {
    if (raw_.n == 0 || (!now && MonoNs() - raw_start_ns_ < 10'000'000)) return;
    raw_.utime = WallUs();
    raw_.frame = last_frame_;
    // The vectors keep their capacity (kRawBatch frames); the encoder reads n and n_data.
    const int n = raw_.n, bytes = raw_.n_data;
    raw_.t_us.resize(static_cast<std::size_t>(n));
    raw_.id.resize(static_cast<std::size_t>(n));
    raw_.flags.resize(static_cast<std::size_t>(n));
    raw_.len.resize(static_cast<std::size_t>(n));
    raw_.data.resize(static_cast<std::size_t>(bytes));
    Publish(raw_channel_.c_str(), raw_);
    ResetRaw();
  }
  void ResetRaw() {
    raw_.n = 0;
    raw_.n_data = 0;
    raw_.t_us.resize(kRawBatch);
    raw_.id.resize(kRawBatch);
    raw_.flags.resize(kRawBatch);
    raw_.len.resize(kRawBatch);
    raw_.data.resize(kRawBatch * 64);
  }

  // The ECU's frames; returns whether a pressure message was accepted.
  bool DrainControl(double t) {
    bool pressures = false;
    hil_bridge::CanFrame f;
    std::int64_t ts = 0;
    for (int k = 0; k < kMaxFramesPerPass; ++k) {
      const hil_bridge::RecvStatus st = ctl_.Receive(&f, &ts);
      if (st == hil_bridge::RecvStatus::kErrorFrame) continue;  // bus_state() is updated
      if (st != hil_bridge::RecvStatus::kFrame) break;
      const BusFrame b = FromCan(f);
      if (rig_.Receive(b, t) == RigSide::RxResult::kAccepted && rig_.carries_pressures(b.id)) {
        pressures = true;
        last_pressure_rx_us_ = ts > 0 ? ts / 1000 : WallUs();
      }
    }
    CheckBusState();
    return pressures;
  }
  void DrainBus(double t, bool* pressures) {
    DrainMonitor();
    if (DrainControl(t)) *pressures = true;
    DrainMonitor();
  }
  void PublishPressures(std::int64_t frame, double t) {
    eb_.utime = opt_.lockstep ? static_cast<std::int64_t>(std::llround(t * 1e6)) : WallUs();
    eb_.frame = frame;
    rig_.Fill(t, &eb_);
    eb_.rx_utime = opt_.lockstep ? eb_.utime : last_pressure_rx_us_;
    Publish(hilrig::channels::kEcuBrake, eb_);
    ++published_;
  }
  // ECU silence and its end, said on LCM.
  void CheckEcu(double t) {
    if (rig_.UpdateTimeouts(t) > 0) {
      char text[160];
      for (int k = 0; k < rig_.rx_count(); ++k) {
        const LinkedMessage& m = rig_.rx(k);
        if (!m.fresh(t) && m.rx.timeouts > reported_timeouts_[k]) {
          reported_timeouts_[k] = m.rx.timeouts;
          std::snprintf(
              text, sizeof text, "%s: no valid %s for %.3f s (timeout %.3f s)%s",
              opt_.iface.c_str(), m.msg->name.c_str(), t - m.last_rx_s, m.timeout_s,
              rig_.carries_pressures(m.msg->id) ? ": pressures invalid, base brakes" : "");
          Event(hilrig::rig_event_t::WARNING, "ecu_timeout", text);
        }
      }
    }
    const bool fresh = rig_.pressures_fresh(t);
    if (fresh && ecu_lost_) {
      Event(hilrig::rig_event_t::INFO, "ecu_fresh", opt_.iface + ": ECU pressures valid again");
    }
    if (!fresh && ever_pressures_ && !ecu_lost_) next_off_s_ = t;  // say it at once
    ecu_lost_ = !fresh && ever_pressures_;
    ever_pressures_ = ever_pressures_ || fresh;
  }
  void CheckBusState() {
    const hil_bridge::CanBusState& bs = ctl_.bus_state();
    if (bs.state == last_bus_state_) return;
    const std::int8_t severity =
        bs.state == hil_bridge::CanBusState::State::kBusOff        ? hilrig::rig_event_t::ERROR
        : bs.state == hil_bridge::CanBusState::State::kErrorActive ? hilrig::rig_event_t::INFO
                                                                   : hilrig::rig_event_t::WARNING;
    char text[160];
    std::snprintf(text, sizeof text, "%s: %s -> %s (tec=%u rec=%u bus_off_events=%lld)",
                  opt_.iface.c_str(), hil_bridge::ToString(last_bus_state_),
                  hil_bridge::ToString(bs.state), bs.tx_errors, bs.rx_errors,
                  static_cast<long long>(bs.bus_off_events));
    last_bus_state_ = bs.state;
    Event(severity, "can_bus_state", text);
    PublishStats(MonoNs());
  }
  void FillStats(std::int64_t now) {
    const hil_bridge::CanBusState& bs = ctl_.bus_state();
    stats_.utime = WallUs();
    stats_.frame = last_frame_;
    stats_.state = static_cast<std::int8_t>(bs.state);
    stats_.tx_error_counter = bs.tx_errors;
    stats_.rx_error_counter = bs.rx_errors;
    stats_.window_s = static_cast<double>(now - window_start_) / 1e9;
    stats_.load_pct =
        stats_.window_s > 0 && opt_.bitrate_bps > 0
            ? 100.0 * static_cast<double>(window_bits_) / (stats_.window_s * opt_.bitrate_bps)
            : 0.0;
    stats_.frames_per_s =
        stats_.window_s > 0 ? static_cast<double>(window_frames_) / stats_.window_s : 0.0;
    stats_.tx_backoffs = ctl_.tx_backoffs();
    stats_.rx_dropped = static_cast<std::int64_t>(ctl_.rx_dropped()) + mon_.rx_dropped();
    const RxCounters rx = rig_.rx_totals();
    stats_.rx_frames = rx.ok;
    stats_.rx_rejected = rx.rejected();
    stats_.rx_bad_length = rx.bad_length;
    stats_.rx_bad_checksum = rx.bad_checksum;
    stats_.rx_bad_counter = rx.bad_counter;
    stats_.rx_bad_value = rx.bad_value;
    stats_.rx_timeouts = rx.timeouts;
    stats_.error_frames = bs.error_frames;
    stats_.bus_off_events = bs.bus_off_events;
  }
  void PublishStats(std::int64_t now) {
    FillStats(now);
    Publish(stats_channel_.c_str(), stats_);
    window_bits_ = 0;
    window_frames_ = 0;
    window_start_ = now;
  }
  // Sleeps until a socket has something or `deadline_ns` (CLOCK_MONOTONIC) passes.
  void WaitUntil(std::int64_t deadline_ns) {
    const std::int64_t wait = std::clamp<std::int64_t>(deadline_ns - MonoNs(), 0, 10'000'000);
    pollfd fds[3] = {
        {lcm_get_fileno(lcm_), POLLIN, 0}, {ctl_.fd(), POLLIN, 0}, {mon_.fd(), POLLIN, 0}};
    const timespec ts{0, static_cast<long>(wait)};
    ppoll(fds, 3, &ts, nullptr);
  }
  void HandleLcm() {
    while (lcm_handle_timeout(lcm_, 0) > 0) {
    }
  }
  void MaybeStats() {
    const std::int64_t now = MonoNs();
    if (now < next_stats_) return;
    PublishStats(now);
    next_stats_ += stats_period_ns_;
    if (next_stats_ <= now) next_stats_ = now + stats_period_ns_;  // resynchronise, no burst
  }
  void Hello() {
    if (MonoNs() < next_hello_) return;
    hilrig::frame_ack_t hello{};
    hello.utime = WallUs();
    hello.frame = -1;
    hello.peer = opt_.peer_name;
    Publish(hilrig::channels::kFrameAck, hello);
    next_hello_ = MonoNs() + 50'000'000;
  }
  void Ack(std::int64_t frame) {
    hilrig::frame_ack_t ack{};
    ack.utime = WallUs();
    ack.frame = frame;
    ack.peer = opt_.peer_name;
    Publish(hilrig::channels::kFrameAck, ack);
  }
  void LockstepStep();
  void RealtimeStep();

  const BusProcessOptions& opt_;
  const std::atomic<bool>& stop_;
  dbc::Database db_;
  sim_core::CanMapping map_;
  RigSide rig_;
  hil_bridge::CanSocket ctl_, mon_;
  lcm_t* lcm_ = nullptr;
  std::string raw_channel_, stats_channel_;
  std::array<std::uint32_t, RigSide::kMaxMessages> tx_ids_{};
  std::uint32_t clock_id_ = 0;
  std::array<std::int64_t, RigSide::kMaxMessages> reported_timeouts_{};
  std::vector<hilrig::vehicle_state_t> states_;
  std::vector<std::uint8_t> buf_;
  hilrig::can_frames_t raw_{};
  std::int64_t raw_start_ns_ = 0;
  hilrig::can_stats_t stats_{};
  hilrig::ecu_brake_t eb_{};
  hilrig::vehicle_state_t latest_{};
  BusFrame txf_[RigSide::kMaxMessages];
  std::int64_t start_ = 0, last_state_ns_ = 0, next_hello_ = 0, next_reack_ = 0;
  std::int64_t stats_period_ns_ = 1'000'000'000, next_stats_ = 0, window_start_ = 0;
  std::int64_t window_bits_ = 0, window_frames_ = 0;
  std::int64_t states_seen_ = 0, bad_states_ = 0, published_ = 0, ecu_timeouts_ = 0;
  std::int64_t last_frame_ = -1, last_pressure_rx_us_ = 0;
  double last_t_ = 0.0, next_off_s_ = 0.0, pressure_cycle_s_ = 0.1;
  bool state_fresh_ = false, ever_state_ = false, ecu_lost_ = false, ever_pressures_ = false,
       done_ = false;
  hil_bridge::CanBusState::State last_bus_state_ = hil_bridge::CanBusState::State::kErrorActive;
};

// Lockstep, on sim time: per state, the frames due, then (after wheel speeds) the ECU's answer.
void Bridge::LockstepStep() {
  if (states_seen_ == 0) Hello();
  WaitUntil(MonoNs() + 2'000'000);
  HandleLcm();
  bool pressures = false;
  DrainBus(last_t_, &pressures);
  MaybeStats();
  if (states_.empty()) {
    // A lost ack would stall the core until its timeout; after 100 ms without a new state,
    // answer the last frame again (idempotent).
    if (states_seen_ > 0 && MonoNs() - last_state_ns_ > 100'000'000 && MonoNs() >= next_reack_) {
      Ack(last_frame_);
      next_reack_ = MonoNs() + 100'000'000;
    }
    if (states_seen_ > 0 && static_cast<double>(MonoNs() - last_state_ns_) / 1e9 > opt_.idle_exit_s)
      done_ = true;
    return;
  }
  for (const hilrig::vehicle_state_t& s : states_) {
    ++states_seen_;
    last_state_ns_ = MonoNs();
    const double t = s.sim_time_s;
    last_t_ = t;
    last_frame_ = s.frame;
    const int n = rig_.Transmit(t, s, true, txf_);
    bool wheel_speeds_sent = false;
    for (int i = 0; i < n; ++i) {
      Send(txf_[i]);
      if (txf_[i].id == clock_id_) wheel_speeds_sent = true;
    }
    bool fresh = false;
    DrainBus(t, &fresh);
    if (wheel_speeds_sent) {
      // The ECU answers every wheel-speed frame; wait for that answer (bounded).
      const std::int64_t deadline = MonoNs() + 2'000'000'000LL;
      while (!fresh && MonoNs() < deadline && !stop_.load()) {
        SleepUs(50);
        DrainBus(t, &fresh);
      }
      if (!fresh) ++ecu_timeouts_;
    }
    CheckEcu(t);
    PublishPressures(s.frame, t);
    Ack(s.frame);
  }
  states_.clear();
}

// Real time, on this process's clock: the mapped messages at their cycle with the latest state;
// the ECU's pressures forwarded as they come; silence on either side said and survived.
void Bridge::RealtimeStep() {
  std::int64_t deadline = MonoNs() + 10'000'000;
  if (state_fresh_) {
    for (int k = 0; k < rig_.tx_count(); ++k) {
      if (rig_.tx(k).every_frame) continue;  // sent when a state comes, no deadline
      const double due = std::min(rig_.tx(k).next_s, Now() + 0.01);
      deadline = std::min<std::int64_t>(deadline, start_ + static_cast<std::int64_t>(due * 1e9));
    }
  }
  WaitUntil(std::min(deadline, next_stats_));
  HandleLcm();
  const double t = Now();
  const bool new_state = !states_.empty();
  if (new_state) {
    latest_ = states_.back();
    states_seen_ += static_cast<std::int64_t>(states_.size());
    states_.clear();
    last_state_ns_ = MonoNs();
    last_frame_ = latest_.frame;
    if (!state_fresh_) {
      if (ever_state_)
        Event(hilrig::rig_event_t::INFO, "vehicle_state_fresh",
              "vehicle state again: sending the ECU's inputs");
      rig_.RestartSchedule(t);  // the cycles start on this clock now
    }
    state_fresh_ = ever_state_ = true;
  }
  const double state_age = static_cast<double>(MonoNs() - last_state_ns_) / 1e9;
  if (state_fresh_ && state_age > opt_.state_timeout_s) {
    state_fresh_ = false;
    char text[160];
    std::snprintf(text, sizeof text,
                  "no vehicle state for %.3f s (timeout %.3f s): the ECU's inputs stopped",
                  state_age, opt_.state_timeout_s);
    Event(hilrig::rig_event_t::WARNING, "vehicle_state_stale", text);
  }
  if (state_fresh_) {
    const int n = rig_.Transmit(t, latest_, new_state, txf_);
    for (int i = 0; i < n; ++i) Send(txf_[i]);
  }
  bool pressures = false;
  DrainBus(t, &pressures);
  CheckEcu(t);
  if (pressures) {
    PublishPressures(last_frame_, t);
  } else if (ecu_lost_ && t >= next_off_s_) {
    // OFF, pressures invalid, at the pressures' own cycle: the core uses base brakes and sees
    // the bridge alive.
    PublishPressures(last_frame_, t);
    next_off_s_ = t + pressure_cycle_s_;
  }
  MaybeStats();
  if (states_seen_ > 0 && state_age > opt_.idle_exit_s) done_ = true;
}

int Bridge::Run(std::ostream& out) {
  stats_period_ns_ = std::max<std::int64_t>(1'000'000, std::llround(opt_.stats_period_s * 1e9));
  window_start_ = start_;
  next_stats_ = start_ + stats_period_ns_;
  next_hello_ = start_;
  while (!stop_.load() && !done_ && SecondsSince(start_) < opt_.seconds) {
    if (opt_.lockstep) {
      LockstepStep();
    } else {
      RealtimeStep();
    }
  }
  bool ignored = false;
  DrainBus(last_t_, &ignored);
  FlushRaw(true);
  FillStats(MonoNs());
  const std::string final_stats = FormatCanStats(stats_);
  PublishStats(MonoNs());
  out << "bridge on " << opt_.iface << " (" << (opt_.lockstep ? "lockstep" : "realtime")
      << "): states " << states_seen_ << " (" << bad_states_ << " undecodable), ECU pressures "
      << "published " << published_ << ", CAN frames sent " << rig_.frames_sent() << ", received "
      << rig_.frames_received() << ", rejected " << rig_.frames_rejected()
      << ", ECU answer timeouts " << ecu_timeouts_ << "\n"
      << "bus stats on " << stats_channel_ << ": " << final_stats << "\n";
  return ecu_timeouts_ == 0 || !opt_.lockstep ? 0 : 1;
}

}  // namespace

int RunBridgeProcess(const BusProcessOptions& opt, const std::atomic<bool>& stop,
                     std::ostream& out) {
  auto bridge = std::make_unique<Bridge>(opt, stop);  // large (the linked messages)
  ApplyPriority(opt, "rig bridge", out);
  return bridge->Run(out);
}

}  // namespace hilrig::bridge
