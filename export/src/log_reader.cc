#include "export/log_reader.h"

#include <lcm/eventlog.h>
#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace hilrig::exporter {
namespace {

// lcm/eventlog.c: every event starts with this word, big-endian, then the event number (8),
// the timestamp (8), the channel length (4) and the data length (4).
constexpr std::uint8_t kSync[4] = {0xED, 0xA1, 0xDA, 0x01};
constexpr std::uint64_t kEventHeaderBytes = 4 + 8 + 8 + 4 + 4;

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

}  // namespace

LogReader::LogReader(const std::string& path) : path_(path) {
  // Opened here first for the error (LCM's create gives only NULL) and the first bytes.
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) Fail(path, std::string("cannot open: ") + std::strerror(errno));
  struct stat st {};
  if (fstat(fileno(f), &st) != 0) {
    const int e = errno;
    std::fclose(f);
    Fail(path, std::string("cannot stat: ") + std::strerror(e));
  }
  if (S_ISDIR(st.st_mode)) {
    std::fclose(f);
    Fail(path, "is a directory, not an LCM log");
  }
  file_size_ = static_cast<std::uint64_t>(st.st_size);
  std::uint8_t head[4] = {};
  const std::size_t n = std::fread(head, 1, sizeof head, f);
  const bool read_error = std::ferror(f) != 0;
  const int e = errno;
  std::fclose(f);
  if (read_error) Fail(path, std::string("read failed: ") + std::strerror(e));
  if (n > 0 && std::memcmp(head, kSync, n) != 0) {
    Fail(
        path, "not an LCM log (it does not start with an event's sync word ED A1 DA 01; got " +
                  [&] {
                    char hex[16];
                    std::string s;
                    for (std::size_t i = 0; i < n; ++i) {
                      std::snprintf(hex, sizeof hex, "%s%02X", i ? " " : "", head[i]);
                      s += hex;
                    }
                    return s;
                  }() +
                  ")");
  }
  log_ = lcm_eventlog_create(path.c_str(), "r");
  if (log_ == nullptr) Fail(path, std::string("cannot open: ") + std::strerror(errno));
}

LogReader::~LogReader() {
  if (log_ != nullptr) lcm_eventlog_destroy(log_);
}

bool LogReader::Next(LogEvent& event) {
  if (at_end_) return false;
  const off_t before = ftello(log_->f);
  lcm_eventlog_event_t* e = lcm_eventlog_read_next_event(log_);
  if (e == nullptr) {
    at_end_ = true;
    if (std::ferror(log_->f) != 0) Fail(path_, std::string("read failed: ") + std::strerror(errno));
    return false;
  }
  const off_t after = ftello(log_->f);
  const std::uint64_t length = kEventHeaderBytes + static_cast<std::uint64_t>(e->channellen) +
                               static_cast<std::uint64_t>(e->datalen);
  const auto consumed = static_cast<std::uint64_t>(after - before);
  if (consumed > length) skipped_ += consumed - length;  // LCM searched for the sync word
  event.eventnum = e->eventnum;
  event.utime = e->timestamp;
  event.channel.assign(e->channel, static_cast<std::size_t>(e->channellen));
  const auto* data = static_cast<const std::uint8_t*>(e->data);
  event.data.assign(data, data + e->datalen);
  event.offset = static_cast<std::uint64_t>(after) - length;
  end_of_last_ = static_cast<std::uint64_t>(after);
  lcm_eventlog_free_event(e);
  return true;
}

}  // namespace hilrig::exporter
