#pragma once
// Writing LCM logs for the tests with LCM's own C API (lcm_eventlog_write_event), as
// lcm-logger writes them, and a log_meta_t as `rig record` puts first.

#include <lcm/eventlog.h>

#include <cstdint>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "all_types.h"

namespace hilrig::exporter::testing {

template <class M>
std::vector<std::uint8_t> Encode(const M& m) {
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(m.getEncodedSize()));
  if (m.encode(buf.data(), 0, static_cast<int>(buf.size())) < 0) {
    throw std::runtime_error("encode failed");
  }
  return buf;
}

class TestLogWriter {
 public:
  explicit TestLogWriter(const std::string& path) : path_(path) {
    log_ = lcm_eventlog_create(path.c_str(), "w");
    if (log_ == nullptr) throw std::runtime_error(path + ": cannot create the log");
  }
  ~TestLogWriter() { Close(); }
  TestLogWriter(const TestLogWriter&) = delete;
  TestLogWriter& operator=(const TestLogWriter&) = delete;

  void Raw(const std::string& channel, std::int64_t utime, const std::vector<std::uint8_t>& data) {
    std::string ch = channel;
    std::vector<std::uint8_t> bytes = data;
    lcm_eventlog_event_t e{};
    e.timestamp = utime;
    e.channellen = static_cast<std::int32_t>(ch.size());
    e.datalen = static_cast<std::int32_t>(bytes.size());
    e.channel = ch.data();
    e.data = bytes.data();
    if (lcm_eventlog_write_event(log_, &e) != 0) throw std::runtime_error(path_ + ": write failed");
  }

  template <class M>
  void Write(const std::string& channel, std::int64_t utime, const M& m) {
    Raw(channel, utime, Encode(m));
  }

  void Close() {
    if (log_ != nullptr) lcm_eventlog_destroy(log_);
    log_ = nullptr;
  }

 private:
  std::string path_;
  lcm_eventlog_t* log_ = nullptr;
};

inline std::string ReadTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct RunFile {
  std::string role, path, contents;
};

/// A log_meta_t as `rig record` writes it: every type of this build, its source read from
/// `lcmtypes_dir` (the files on disk, not the exporter's embedded copy) and its fingerprint from
/// the generated getHash(); and the run's files.
inline hilrig::log_meta_t MakeLogMeta(const std::string& lcmtypes_dir,
                                      const std::vector<RunFile>& files) {
  hilrig::log_meta_t m{};
  m.utime = 1700000000000000;
  m.version = 1;
  m.software = "hilrig test (export)";
  m.host = "testhost";
  m.command = "rig sim --record test.lcmlog";
  m.mode = "fast";
  for (const GeneratedType& t : AllGeneratedTypes()) {
    m.type_names.push_back(t.name);
    m.type_hashes.push_back(static_cast<std::int64_t>(t.hash));
    m.type_sources.push_back(
        ReadTextFile(lcmtypes_dir + "/" + t.name.substr(t.name.find('.') + 1) + ".lcm"));
  }
  m.n_types = static_cast<std::int32_t>(m.type_names.size());
  for (const RunFile& f : files) {
    m.file_roles.push_back(f.role);
    m.file_paths.push_back(f.path);
    m.file_contents.push_back(f.contents);
  }
  m.n_files = static_cast<std::int32_t>(files.size());
  return m;
}

}  // namespace hilrig::exporter::testing
