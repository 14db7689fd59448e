// hilrig::logio: what is written is read back; a truncated log reads up to its last whole
// event; a full queue drops and counts instead of blocking; a killed writer loses at most the
// sync interval; the metadata names every LCM type with its fingerprint and the run's files.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "hilrig/log_meta_t.hpp"
#include "hilrig/vehicle_state_t.hpp"
#include "logio/log.h"

namespace hilrig::logio {
namespace {

namespace fs = std::filesystem;

std::string TempPath(const std::string& name) {
  return (fs::temp_directory_path() / ("hilrig_logio_" + std::to_string(getpid()) + "_" + name))
      .string();
}

std::vector<std::uint8_t> Payload(int k) {
  std::vector<std::uint8_t> p(static_cast<std::size_t>(10 + k % 50));
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = static_cast<std::uint8_t>(k * 31 + i);
  return p;
}

void WriteLog(const std::string& path, int n) {
  LogWriter w(path);
  for (int k = 0; k < n; ++k) {
    const auto p = Payload(k);
    ASSERT_TRUE(w.Write(k % 2 ? "CHAN_B" : "CHAN_A", p.data(), p.size(), 1000 + k));
  }
  w.Close();
  EXPECT_EQ(w.stats().written, n);
  EXPECT_EQ(w.stats().dropped, 0);
}

std::vector<LogEvent> ReadAll(const std::string& path, std::int64_t* trailing = nullptr) {
  LogReader r(path);
  std::vector<LogEvent> out;
  while (auto e = r.Next()) out.push_back(std::move(*e));
  if (trailing) *trailing = r.trailing_bytes();
  return out;
}

TEST(Log, WhatIsWrittenIsRead) {
  const std::string path = TempPath("rw.lcmlog");
  WriteLog(path, 200);
  std::int64_t trailing = -1;
  const auto events = ReadAll(path, &trailing);
  ASSERT_EQ(events.size(), 200u);
  EXPECT_EQ(trailing, 0);
  for (int k = 0; k < 200; ++k) {
    EXPECT_EQ(events[k].channel, k % 2 ? "CHAN_B" : "CHAN_A");
    EXPECT_EQ(events[k].utime, 1000 + k);
    EXPECT_EQ(events[k].eventnum, k);
    EXPECT_EQ(events[k].data, Payload(k));
  }
  fs::remove(path);
}

// Every cut inside the last two events: the events before the cut's event come back whole, the
// rest is reported as trailing bytes, nothing crashes.
TEST(Log, ATruncatedLogReadsUpToItsLastWholeEvent) {
  const std::string path = TempPath("full.lcmlog");
  WriteLog(path, 20);
  const auto full = ReadAll(path);
  ASSERT_EQ(full.size(), 20u);
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Each event: 4 sync + 8 eventnum + 8 utime + 4 channel length + 4 data length + channel +
  // data (lcm-logger's format).
  std::vector<std::size_t> ends;
  std::size_t at = 0;
  for (const LogEvent& e : full) {
    at += 28 + e.channel.size() + e.data.size();
    ends.push_back(at);
  }
  ASSERT_EQ(ends.back(), bytes.size()) << "the format's sizes as LCM writes them";
  const std::string cut_path = TempPath("cut.lcmlog");
  for (std::size_t cut = ends[17] + 1; cut < bytes.size(); ++cut) {
    std::ofstream(cut_path, std::ios::binary | std::ios::trunc)
        .write(bytes.data(), static_cast<long>(cut));
    std::int64_t trailing = -1;
    const auto got = ReadAll(cut_path, &trailing);
    const std::size_t whole = cut >= ends[18] ? 19u : 18u;
    ASSERT_EQ(got.size(), whole) << "cut at byte " << cut;
    EXPECT_EQ(got.back().data, full[whole - 1].data);
    EXPECT_EQ(static_cast<std::size_t>(trailing), cut - ends[whole - 1]) << "cut at byte " << cut;
  }
  fs::remove(path);
  fs::remove(cut_path);
}

TEST(Log, ANonLogIsRefusedByName) {
  const std::string path = TempPath("not_a_log.txt");
  std::ofstream(path) << "hello, not an LCM log\n";
  try {
    LogReader r(path);
    ADD_FAILURE() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not an LCM log"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LogReader(TempPath("missing.lcmlog")), std::runtime_error);
  fs::remove(path);
}

// The writer thread is stuck on a pipe nobody reads: the queue fills, and Write() drops and
// counts instead of blocking the publisher.
TEST(Log, AFullQueueDropsAndCountsWithoutBlocking) {
  const std::string fifo = TempPath("fifo");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const int reader = open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  WriterOptions o;
  o.max_queued_events = 16;
  auto w = std::make_unique<LogWriter>(fifo, o);
  const std::vector<std::uint8_t> big(8192, 0xAB);
  int accepted = 0, refused = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < 200; ++k) (w->Write("BIG", big.data(), big.size(), k) ? accepted : refused)++;
  const double took =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GT(refused, 0);
  EXPECT_EQ(w->stats().dropped, refused);
  EXPECT_LE(accepted, 16 + 64 * 1024 / 8192 + 2) << "the queue plus what the pipe holds";
  RecordProperty("write_loop_s", std::to_string(took));
  // Drain the pipe so the writer can finish.
  std::thread drain([&] {
    char buf[65536];
    for (;;) {
      const ssize_t n = read(reader, buf, sizeof buf);
      if (n == 0) break;
      if (n < 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });
  w->Close();
  w.reset();
  drain.join();
  close(reader);
  fs::remove(fifo);
}

// A writer killed with SIGKILL loses at most what it wrote since its last sync: the log holds
// whole events in order up to there.
TEST(Log, AKilledWriterLeavesTheEventsBeforeItsLastSync) {
  const std::string path = TempPath("killed.lcmlog");
  const std::string progress = TempPath("progress");
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    WriterOptions o;
    o.sync_interval_s = 0.05;
    LogWriter w(path, o);
    for (int k = 0;; ++k) {
      const auto p = Payload(k);
      w.Write("CHAN", p.data(), p.size(), k);
      if (k % 100 == 0) std::ofstream(progress, std::ios::trunc) << k << "\n";
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }
  // Wait until the child has written for a while (its progress file), then kill it.
  int seen = 0;
  for (int i = 0; i < 500 && seen < 1500; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::ifstream in(progress);
    in >> seen;
  }
  ASSERT_GE(seen, 1500) << "the writer did not make progress";
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  std::int64_t trailing = 0;
  const auto events = ReadAll(path, &trailing);
  // The progress file said >= `seen` events were queued; with a 50 ms sync interval nearly all
  // of them that are older than the interval are on disk.
  EXPECT_GT(static_cast<int>(events.size()), seen / 2);
  for (std::size_t k = 0; k < events.size(); ++k) {
    ASSERT_EQ(events[k].utime, static_cast<std::int64_t>(k));
    ASSERT_EQ(events[k].data, Payload(static_cast<int>(k)));
  }
  RecordProperty("events_on_disk", std::to_string(events.size()));
  RecordProperty("events_queued_at_least", std::to_string(seen));
  fs::remove(path);
  fs::remove(progress);
}

TEST(LogMeta, NamesEveryTypeWithItsFingerprintAndTheRunsFiles) {
  const std::string file = TempPath("scenario.toml");
  std::ofstream(file) << "name = \"x\"\n";
  const log_meta_t m =
      MakeLogMeta("fast", "rig sim ...", {{"scenario", file}, {"vehicle", TempPath("nope")}}, 7);
  EXPECT_EQ(m.version, 1);
  EXPECT_EQ(m.mode, "fast");
  EXPECT_EQ(m.utime, 7);
  EXPECT_NE(m.software.find("hilrig 0.1.0"), std::string::npos) << m.software;
  bool vs = false;
  for (int i = 0; i < m.n_types; ++i) {
    if (m.type_names[i] == "hilrig.vehicle_state_t") {
      vs = true;
      EXPECT_EQ(m.type_hashes[i], hilrig::vehicle_state_t::getHash());
      EXPECT_NE(m.type_sources[i].find("struct vehicle_state_t"), std::string::npos);
    }
  }
  EXPECT_TRUE(vs);
  EXPECT_GE(m.n_types, 14);
  ASSERT_EQ(m.n_files, 2);
  EXPECT_EQ(m.file_contents[0], "name = \"x\"\n");
  EXPECT_NE(m.file_contents[1].find("not readable"), std::string::npos);
  // It encodes and decodes (the first event of every log).
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(m.getEncodedSize()));
  ASSERT_GT(m.encode(buf.data(), 0, static_cast<int>(buf.size())), 0);
  log_meta_t back;
  ASSERT_GT(back.decode(buf.data(), 0, static_cast<int>(buf.size())), 0);
  EXPECT_EQ(back.type_sources, m.type_sources);
  fs::remove(file);
}

}  // namespace
}  // namespace hilrig::logio
