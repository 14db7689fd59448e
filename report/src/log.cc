#include "report/log.h"

#include <lcm/eventlog.h>
#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string_view>

#include "lcmtypes/channels.h"

namespace hilrig::report {
namespace {

// lcm/eventlog.c: every event starts with this sync word, big-endian.
constexpr std::uint32_t kSyncWord = 0xEDA1DA01u;
// Sync word, event number, timestamp, channel length, data length.
constexpr std::int64_t kEventHeaderBytes = 4 + 8 + 8 + 4 + 4;
// Microsecond times above this are epoch times (2001-09-09); sim times from 0 stay far below.
constexpr std::int64_t kEpochUtimeThreshold = 1'000'000'000'000'000;

std::runtime_error FileError(const std::string& path, const std::string& what) {
  return std::runtime_error(path + ": " + what);
}

struct EventlogCloser {
  void operator()(lcm_eventlog_t* l) const { lcm_eventlog_destroy(l); }
};
struct EventCloser {
  void operator()(lcm_eventlog_event_t* e) const { lcm_eventlog_free_event(e); }
};

template <typename M>
bool Decode(const lcm_eventlog_event_t& ev, M* m) {
  return m->decode(ev.data, 0, ev.datalen) >= 0;
}

template <typename M>
void CheckHash(const hilrig::log_meta_t& meta, std::vector<std::string>* notes) {
  const std::string name = std::string("hilrig.") + M::getTypeName();
  for (std::size_t i = 0; i < meta.type_names.size() && i < meta.type_hashes.size(); ++i) {
    if (meta.type_names[i] == name && meta.type_hashes[i] != M::getHash()) {
      notes->push_back("the log's " + name + " has another fingerprint than this build's (" +
                       std::to_string(meta.type_hashes[i]) + " vs " + std::to_string(M::getHash()) +
                       "): its messages do not decode; rebuild rig-report from the log's "
                       "software version");
    }
  }
}

// Offset of the next sync word at or after `from`, or -1.
std::int64_t NextSyncWord(std::FILE* f, std::int64_t from) {
  if (fseeko(f, from, SEEK_SET) != 0) return -1;
  std::uint32_t w = 0;
  std::int64_t pos = from;
  for (int c; (c = std::fgetc(f)) != EOF; ++pos) {
    w = (w << 8) | static_cast<std::uint32_t>(c);
    if (pos - from >= 3 && w == kSyncWord) return pos - 3;
  }
  return -1;
}

std::string Hex32(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08X", v);
  return buf;
}

}  // namespace

std::optional<std::string> RunLog::FileContents(const std::string& role) const {
  if (!meta) return std::nullopt;
  for (std::size_t i = 0; i < meta->file_roles.size(); ++i) {
    if (meta->file_roles[i] == role && i < meta->file_contents.size()) {
      return meta->file_contents[i];
    }
  }
  return std::nullopt;
}

std::string RunLog::FilePath(const std::string& role) const {
  if (!meta) return "";
  for (std::size_t i = 0; i < meta->file_roles.size(); ++i) {
    if (meta->file_roles[i] == role && i < meta->file_paths.size()) return meta->file_paths[i];
  }
  return "";
}

RunLog ReadLog(const std::string& path) {
  RunLog log;
  log.path = path;

  struct stat st {};
  if (stat(path.c_str(), &st) != 0) {
    throw FileError(path, std::string("cannot open: ") + std::strerror(errno));
  }
  if (!S_ISREG(st.st_mode)) throw FileError(path, "not a regular file");
  log.file_bytes = static_cast<std::int64_t>(st.st_size);
  if (log.file_bytes == 0) throw FileError(path, "empty file, not an LCM log");

  std::unique_ptr<lcm_eventlog_t, EventlogCloser> el(lcm_eventlog_create(path.c_str(), "r"));
  if (!el) throw FileError(path, std::string("cannot open: ") + std::strerror(errno));

  // LCM's reader skips bytes until it finds a sync word, so a file of another kind would read as
  // an empty log: check the first word ourselves.
  unsigned char head[4] = {0, 0, 0, 0};
  const std::size_t got = std::fread(head, 1, sizeof head, el->f);
  if (got != sizeof head && std::ferror(el->f)) {
    throw FileError(path, std::string("read error: ") + std::strerror(errno));
  }
  const std::uint32_t word = (std::uint32_t{head[0]} << 24) | (std::uint32_t{head[1]} << 16) |
                             (std::uint32_t{head[2]} << 8) | std::uint32_t{head[3]};
  if (got != sizeof head || word != kSyncWord) {
    throw FileError(path, "not an LCM log (expected the event sync word " + Hex32(kSyncWord) +
                              " at byte 0, got " +
                              (got == sizeof head ? Hex32(word) : std::string("end of file")) +
                              ")");
  }
  if (std::fseek(el->f, 0, SEEK_SET) != 0) {
    throw FileError(path, std::string("cannot seek: ") + std::strerror(errno));
  }

  std::int64_t last_end = 0;
  std::vector<std::int64_t> ecu_utime, abs_utime, event_utime;
  for (;;) {
    const std::int64_t before = ftello(el->f);
    std::unique_ptr<lcm_eventlog_event_t, EventCloser> ev(lcm_eventlog_read_next_event(el.get()));
    if (!ev) break;
    const std::int64_t after = ftello(el->f);
    const std::int64_t expected = kEventHeaderBytes + ev->channellen + ev->datalen;
    if (after - before > expected) log.skipped_bytes += after - before - expected;
    last_end = after;
    ++log.events_read;

    const std::string_view ch(ev->channel, static_cast<std::size_t>(ev->channellen));
    bool ok = true;
    if (ch == hilrig::channels::kVehicleState) {
      hilrig::vehicle_state_t m;
      if ((ok = Decode(*ev, &m))) log.states.push_back(m);
    } else if (ch == hilrig::channels::kDriverInput) {
      hilrig::driver_input_t m;
      if ((ok = Decode(*ev, &m))) log.drivers.push_back(m);
    } else if (ch == hilrig::channels::kEcuBrake) {
      hilrig::ecu_brake_t m;
      if ((ok = Decode(*ev, &m))) {
        log.ecu.push_back(m);
        ecu_utime.push_back(m.utime);
      }
    } else if (ch == hilrig::channels::kAbsState) {
      hilrig::abs_state_t m;
      if ((ok = Decode(*ev, &m))) {
        log.abs.push_back(m);
        abs_utime.push_back(m.utime);
      }
    } else if (ch == hilrig::channels::kEvent) {
      hilrig::rig_event_t m;
      if ((ok = Decode(*ev, &m))) {
        log.events.push_back(m);
        event_utime.push_back(m.utime);
      }
    } else if (ch == hilrig::channels::kLogMeta) {
      hilrig::log_meta_t m;
      if ((ok = Decode(*ev, &m)) && !log.meta) log.meta = std::move(m);
    } else {
      ++log.other_channels[std::string(ch)];
    }
    if (!ok) ++log.undecodable[std::string(ch)];
  }
  if (std::ferror(el->f)) throw FileError(path, std::string("read error: ") + std::strerror(errno));
  if (log.events_read == 0) {
    throw FileError(path, "no whole LCM event: the first event is truncated or damaged (" +
                              std::to_string(log.file_bytes) + " bytes)");
  }
  log.trailing_bytes = log.file_bytes - last_end;

  if (log.truncated()) {
    // LCM 1.3.1's reader also refuses an event that is not followed by a sync word, and stops
    // there: tell a cut tail from damage with more events behind it.
    const std::int64_t more = NextSyncWord(el->f, last_end + 4);
    if (more < 0) {
      log.notes.push_back("truncated: the last " + std::to_string(log.trailing_bytes) +
                          " bytes are not a whole event (a writer that was stopped?); read " +
                          std::to_string(log.events_read) + " events up to byte " +
                          std::to_string(last_end));
    } else {
      log.notes.push_back("damaged at byte " + std::to_string(last_end) +
                          ": the event there is not followed by a sync word, and LCM's reader "
                          "stops at it; read " +
                          std::to_string(log.events_read) + " events, the " +
                          std::to_string(log.file_bytes - more) + " bytes from byte " +
                          std::to_string(more) + " (more events) are not read");
    }
  }
  if (log.skipped_bytes > 0) {
    log.notes.push_back("corrupt: " + std::to_string(log.skipped_bytes) +
                        " bytes between events were skipped to the next sync word");
  }
  for (const auto& [ch, n] : log.undecodable) {
    log.notes.push_back(std::to_string(n) + " messages on " + ch +
                        " did not decode (truncated, or another type version)");
  }
  if (log.meta) {
    CheckHash<hilrig::vehicle_state_t>(*log.meta, &log.notes);
    CheckHash<hilrig::driver_input_t>(*log.meta, &log.notes);
    CheckHash<hilrig::ecu_brake_t>(*log.meta, &log.notes);
    CheckHash<hilrig::abs_state_t>(*log.meta, &log.notes);
    CheckHash<hilrig::rig_event_t>(*log.meta, &log.notes);
  } else {
    log.notes.push_back("no HILRIG_LOG_META: scenario, vehicle and command unknown");
  }
  if (log.states.empty()) log.notes.push_back("no HILRIG_VEHICLE_STATE messages: nothing to plot");

  // The sim clock for the messages that do not carry sim_time_s.
  bool fast = log.meta && log.meta->mode == "fast";
  if (!log.meta && !log.states.empty()) fast = log.states.front().utime < kEpochUtimeThreshold;
  const std::int64_t u0 = log.states.empty() ? 0 : log.states.front().utime;
  const double t0 = log.states.empty() ? 0.0 : log.states.front().sim_time_s;
  auto to_sim = [&](const std::vector<std::int64_t>& u, std::vector<double>* t) {
    t->reserve(u.size());
    for (const std::int64_t v : u) {
      t->push_back(fast ? static_cast<double>(v) * 1e-6 : static_cast<double>(v - u0) * 1e-6 + t0);
    }
  };
  to_sim(ecu_utime, &log.ecu_t_s);
  to_sim(abs_utime, &log.abs_t_s);
  to_sim(event_utime, &log.event_t_s);
  return log;
}

}  // namespace hilrig::report
