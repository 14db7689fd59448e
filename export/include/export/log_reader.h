#pragma once
// Reading an LCM log (lcm-logger's format) event by event through LCM's C API
// (lcm/eventlog.h), noticing what that API keeps quiet: a log cut off in the middle of an event
// (a logger killed, a full disk) and bytes it skipped to find the next event's sync word.

#include <lcm/eventlog.h>

#include <cstdint>
#include <string>
#include <vector>

namespace hilrig::exporter {

struct LogEvent {
  std::int64_t eventnum = 0;
  std::int64_t utime = 0;  ///< the logger's receive time, microseconds since the Unix epoch
  std::string channel;
  std::vector<std::uint8_t> data;
  std::uint64_t offset = 0;  ///< where the event starts in the file
};

class LogReader {
 public:
  /// Opens the log and checks that it starts with an event.
  /// @throws std::runtime_error "PATH: cannot open: <strerror>" or "PATH: not an LCM log (...)".
  explicit LogReader(const std::string& path);
  ~LogReader();
  LogReader(const LogReader&) = delete;
  LogReader& operator=(const LogReader&) = delete;

  /// Reads the next whole event; false at the end of the log or where it is cut off.
  bool Next(LogEvent& event);

  std::uint64_t file_size() const { return file_size_; }
  /// Where the last whole event read so far ends.
  std::uint64_t end_of_last_event() const { return end_of_last_; }
  /// After Next() returned false: the bytes after the last whole event (a truncated last
  /// event, or a corrupt header LCM refused); 0 for a complete log.
  std::uint64_t trailing_bytes() const { return file_size_ - end_of_last_; }
  /// Bytes LCM skipped inside the log while looking for the next event's sync word.
  std::uint64_t skipped_bytes() const { return skipped_; }

 private:
  std::string path_;
  lcm_eventlog_t* log_ = nullptr;
  std::uint64_t file_size_ = 0;
  std::uint64_t end_of_last_ = 0;
  std::uint64_t skipped_ = 0;
  bool at_end_ = false;
};

}  // namespace hilrig::exporter
