#pragma once
/// @file
/// LCM logs (lcm-logger's format, which Debian's lcm-logplayer plays) written and read by hilrig.
/// - LogWriter: a bounded queue in front of a writer thread. A full queue drops the event and
///   counts it (live recording: a publisher is never blocked) or, for offline writers
///   (`rig sim --record`), waits. The file is synced to disk every sync interval, so a killed
///   recorder loses at most that interval.
/// - LogReader: every event up to the last whole one; a truncated tail (a killed writer) is
///   reported, not an error.
/// - MakeLogMeta: the first event of a log (HILRIG_LOG_META, log_meta_t): the LCM types with
///   their fingerprints and sources, the run's files, the software and the host.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "hilrig/log_meta_t.hpp"

struct _lcm_eventlog_t;

namespace hilrig::logio {

struct WriterOptions {
  std::size_t max_queued_events = 200'000;
  std::size_t max_queued_bytes = 256u << 20;
  double sync_interval_s = 0.5;  ///< fflush + fdatasync at least this often while writing
  bool block_when_full = false;  ///< offline writers wait for room instead of dropping
};

struct WriterStats {
  std::int64_t queued = 0, written = 0, dropped = 0, bytes = 0, syncs = 0;
};

class LogWriter {
 public:
  /// Creates (truncates) `path`. @throws std::runtime_error naming the file and the reason.
  LogWriter(const std::string& path, const WriterOptions& options = {});
  ~LogWriter();
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;

  /// Queues one event (utime: the event's timestamp, microseconds). Returns false when it was
  /// dropped (queue full and !block_when_full, or the writer closed). Thread-safe.
  bool Write(const std::string& channel, const void* data, std::size_t size, std::int64_t utime);
  /// Encodes an LCM message and queues it.
  template <typename M>
  bool WriteMessage(const std::string& channel, const M& m, std::int64_t utime) {
    std::vector<std::uint8_t> buf(static_cast<std::size_t>(m.getEncodedSize()));
    if (m.encode(buf.data(), 0, static_cast<int>(buf.size())) < 0) return false;
    return Write(channel, buf.data(), buf.size(), utime);
  }
  /// Writes what is queued, syncs and closes; later writes are dropped. Idempotent.
  /// @throws std::runtime_error when the disk refused the data (named with the file).
  void Close();
  WriterStats stats() const;
  const std::string& path() const { return path_; }

 private:
  struct Event {
    std::string channel;
    std::vector<std::uint8_t> data;
    std::int64_t utime = 0;
  };
  void Run();

  std::string path_;
  WriterOptions opt_;
  _lcm_eventlog_t* log_ = nullptr;
  mutable std::mutex mu_;
  std::condition_variable cv_, room_;
  std::deque<Event> queue_;
  std::size_t queued_bytes_ = 0;
  bool closing_ = false;
  std::string error_;
  WriterStats stats_;
  std::thread thread_;
};

struct LogEvent {
  std::int64_t eventnum = 0;
  std::int64_t utime = 0;
  std::string channel;
  std::vector<std::uint8_t> data;
};

class LogReader {
 public:
  /// @throws std::runtime_error naming the file when it cannot be opened or is not an LCM log.
  explicit LogReader(const std::string& path);
  ~LogReader();
  LogReader(const LogReader&) = delete;
  LogReader& operator=(const LogReader&) = delete;

  /// The next whole event, or nullopt at the end (or at a truncated last event).
  std::optional<LogEvent> Next();
  /// After Next() returned nullopt: bytes after the last whole event (a truncated tail, or
  /// bytes LCM skipped looking for the next sync word).
  std::int64_t trailing_bytes() const { return trailing_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  _lcm_eventlog_t* log_ = nullptr;
  std::int64_t size_ = 0, last_end_ = 0, trailing_ = 0;
};

/// A file of the run for the metadata: role ("rig", "vehicle", "road", "scenario", "dbc",
/// "mapping") and path; MakeLogMeta reads the contents.
struct RunFile {
  std::string role, path;
};

/// The log's first event. utime: when the log starts (microseconds). Unreadable files are
/// recorded with the reason as their contents (the log is still written).
hilrig::log_meta_t MakeLogMeta(const std::string& mode, const std::string& command,
                               const std::vector<RunFile>& files, std::int64_t utime);

/// The LCM types of this build: name ("hilrig.vehicle_state_t"), fingerprint, .lcm source.
struct LcmTypeInfo {
  const char* name;
  std::int64_t hash;
  const char* source;
};
const std::vector<LcmTypeInfo>& LcmTypes();

/// "hilrig <version> (git <describe>)" as configured at build time.
std::string SoftwareVersion();

}  // namespace hilrig::logio
