#include "logio/log.h"

#include <lcm/eventlog.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace hilrig::logio {
namespace {

std::string Errno(const std::string& what) { return what + ": " + std::strerror(errno); }

}  // namespace

// ------------------------------------------------------------------------------- writer

LogWriter::LogWriter(const std::string& path, const WriterOptions& options)
    : path_(path), opt_(options) {
  log_ = lcm_eventlog_create(path.c_str(), "w");
  if (!log_) throw std::runtime_error(Errno(path + ": cannot create the log"));
  thread_ = std::thread([this] { Run(); });
}

LogWriter::~LogWriter() {
  try {
    Close();
  } catch (...) {
    // The destructor cannot report; Close() called by the owner does.
  }
}

bool LogWriter::Write(const std::string& channel, const void* data, std::size_t size,
                      std::int64_t utime) {
  std::unique_lock<std::mutex> lock(mu_);
  auto full = [&] {
    return queue_.size() >= opt_.max_queued_events || queued_bytes_ + size > opt_.max_queued_bytes;
  };
  if (opt_.block_when_full) room_.wait(lock, [&] { return closing_ || !full(); });
  if (closing_ || full()) {
    ++stats_.dropped;
    return false;
  }
  Event e;
  e.channel = channel;
  e.data.assign(static_cast<const std::uint8_t*>(data),
                static_cast<const std::uint8_t*>(data) + size);
  e.utime = utime;
  queued_bytes_ += size;
  queue_.push_back(std::move(e));
  ++stats_.queued;
  lock.unlock();
  cv_.notify_one();
  return true;
}

void LogWriter::Run() {
  using Clock = std::chrono::steady_clock;
  const auto interval = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(opt_.sync_interval_s));
  auto last_sync = Clock::now();
  bool dirty = false;
  auto sync = [&] {
    // A pipe or a special file cannot be synced (EINVAL, EROFS): flushing is all there is.
    if (std::fflush(log_->f) != 0 ||
        (fdatasync(fileno(log_->f)) != 0 && errno != EINVAL && errno != EROFS)) {
      std::lock_guard<std::mutex> g(mu_);
      if (error_.empty()) error_ = Errno(path_ + ": write/sync failed");
    }
    last_sync = Clock::now();
    dirty = false;
    std::lock_guard<std::mutex> g(mu_);
    ++stats_.syncs;
  };
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    cv_.wait_for(lock, interval, [&] { return closing_ || !queue_.empty(); });
    while (!queue_.empty()) {
      Event e = std::move(queue_.front());
      queue_.pop_front();
      queued_bytes_ -= e.data.size();
      lock.unlock();
      room_.notify_one();
      lcm_eventlog_event_t ev{};
      ev.timestamp = e.utime;
      ev.channellen = static_cast<int32_t>(e.channel.size());
      ev.datalen = static_cast<int32_t>(e.data.size());
      ev.channel = e.channel.data();
      ev.data = e.data.data();
      const bool ok = lcm_eventlog_write_event(log_, &ev) == 0;
      dirty = true;
      if (Clock::now() - last_sync >= interval) sync();
      lock.lock();
      if (ok) {
        ++stats_.written;
        stats_.bytes += static_cast<std::int64_t>(e.data.size());
      } else if (error_.empty()) {
        error_ = Errno(path_ + ": write failed");
      }
    }
    if (dirty && Clock::now() - last_sync >= interval) {
      lock.unlock();
      sync();
      lock.lock();
    }
    if (closing_ && queue_.empty()) break;
  }
  lock.unlock();
  if (dirty) sync();
}

void LogWriter::Close() {
  {
    std::lock_guard<std::mutex> g(mu_);
    if (!log_) return;
    closing_ = true;
  }
  cv_.notify_all();
  room_.notify_all();
  if (thread_.joinable()) thread_.join();
  lcm_eventlog_destroy(log_);
  log_ = nullptr;
  if (!error_.empty()) throw std::runtime_error(error_);
}

WriterStats LogWriter::stats() const {
  std::lock_guard<std::mutex> g(mu_);
  return stats_;
}

// ------------------------------------------------------------------------------- reader

LogReader::LogReader(const std::string& path) : path_(path) {
  std::FILE* probe = std::fopen(path.c_str(), "rb");
  if (!probe) throw std::runtime_error(Errno(path + ": cannot open the log"));
  unsigned char magic[4] = {0, 0, 0, 0};
  const std::size_t got = std::fread(magic, 1, 4, probe);
  std::fseek(probe, 0, SEEK_END);
  size_ = std::ftell(probe);
  std::fclose(probe);
  // Every event starts with the sync word 0xEDA1DA01 (big-endian).
  if (size_ > 0 &&
      (got != 4 || magic[0] != 0xED || magic[1] != 0xA1 || magic[2] != 0xDA || magic[3] != 0x01)) {
    throw std::runtime_error(path + ": not an LCM log (no sync word 0xEDA1DA01 at the start)");
  }
  log_ = lcm_eventlog_create(path.c_str(), "r");
  if (!log_) throw std::runtime_error(Errno(path + ": cannot open the log"));
}

LogReader::~LogReader() {
  if (log_) lcm_eventlog_destroy(log_);
}

std::optional<LogEvent> LogReader::Next() {
  lcm_eventlog_event_t* e = lcm_eventlog_read_next_event(log_);
  if (!e) {
    trailing_ = size_ - last_end_;
    return std::nullopt;
  }
  LogEvent out;
  out.eventnum = e->eventnum;
  out.utime = e->timestamp;
  out.channel.assign(e->channel, static_cast<std::size_t>(e->channellen));
  out.data.assign(static_cast<const std::uint8_t*>(e->data),
                  static_cast<const std::uint8_t*>(e->data) + e->datalen);
  // The end of this event by the format (sync, eventnum, utime, two lengths, channel, data);
  // LCM's FILE position can already be past it.
  last_end_ += 28 + e->channellen + e->datalen;
  lcm_eventlog_free_event(e);
  return out;
}

// ------------------------------------------------------------------------------- metadata

hilrig::log_meta_t MakeLogMeta(const std::string& mode, const std::string& command,
                               const std::vector<RunFile>& files, std::int64_t utime) {
  hilrig::log_meta_t m{};
  m.utime = utime;
  m.version = 1;
  m.software = SoftwareVersion();
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) std::snprintf(host, sizeof host, "unknown");
  m.host = host;
  m.command = command;
  m.mode = mode;
  for (const LcmTypeInfo& t : LcmTypes()) {
    m.type_names.emplace_back(t.name);
    m.type_hashes.push_back(t.hash);
    m.type_sources.emplace_back(t.source);
  }
  m.n_types = static_cast<std::int32_t>(m.type_names.size());
  for (const RunFile& f : files) {
    std::ifstream in(f.path, std::ios::binary);
    std::ostringstream text;
    if (in) {
      text << in.rdbuf();
    } else {
      text << "(not readable when the log was written: " << std::strerror(errno) << ")";
    }
    m.file_roles.push_back(f.role);
    m.file_paths.push_back(f.path);
    m.file_contents.push_back(text.str());
  }
  m.n_files = static_cast<std::int32_t>(m.file_roles.size());
  return m;
}

}  // namespace hilrig::logio
