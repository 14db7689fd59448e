// log_meta_dump LOG: what a log says about itself, as lines for the record test:
//   first channel <CHANNEL>
//   software <...> / host <...> / mode <...> / command <...>
//   type <name> <hash hex>            (per LCM type in the metadata)
//   file <role> <path> <bytes>        (per file)
//   last state utime <us>             (the last HILRIG_VEHICLE_STATE's utime)
//   trailing <bytes> bytes after the last whole event
// log_meta_dump --write-gap-log OUT: writes a test log of 40 vehicle states, 10 ms apart, with a
// 2 s gap after the 20th (for rig replay's gap notice).
#include <cinttypes>
#include <cstdio>
#include <string>

#include "hilrig/log_meta_t.hpp"
#include "hilrig/vehicle_state_t.hpp"
#include "logio/log.h"

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--write-gap-log") {
    hilrig::logio::LogWriter w(argv[2]);
    hilrig::vehicle_state_t s{};
    for (int k = 0; k < 40; ++k) {
      s.frame = k;
      s.utime = 1'000'000 + k * 10'000 + (k >= 20 ? 2'000'000 : 0);
      s.sim_time_s = static_cast<double>(s.utime) / 1e6;
      w.WriteMessage("HILRIG_VEHICLE_STATE", s, s.utime);
    }
    w.Close();
    return 0;
  }
  if (argc != 2) {
    std::fprintf(stderr, "usage: log_meta_dump LOG\n");
    return 2;
  }
  try {
    hilrig::logio::LogReader r(argv[1]);
    bool first = true, meta = false;
    std::int64_t last_state = -1;
    while (auto e = r.Next()) {
      if (first) std::printf("first channel %s\n", e->channel.c_str());
      first = false;
      if (e->channel == "HILRIG_LOG_META") {
        hilrig::log_meta_t m;
        if (m.decode(e->data.data(), 0, static_cast<int>(e->data.size())) < 0) return 1;
        meta = true;
        std::printf("software %s\nhost %s\nmode %s\ncommand %s\n", m.software.c_str(),
                    m.host.c_str(), m.mode.c_str(), m.command.c_str());
        for (int i = 0; i < m.n_types; ++i)
          std::printf("type %s %016" PRIx64 "\n", m.type_names[i].c_str(),
                      static_cast<std::uint64_t>(m.type_hashes[i]));
        for (int i = 0; i < m.n_files; ++i)
          std::printf("file %s %s %zu\n", m.file_roles[i].c_str(), m.file_paths[i].c_str(),
                      m.file_contents[i].size());
      } else if (e->channel == "HILRIG_VEHICLE_STATE") {
        hilrig::vehicle_state_t s;
        if (s.decode(e->data.data(), 0, static_cast<int>(e->data.size())) >= 0)
          last_state = s.utime;
      }
    }
    if (last_state >= 0) std::printf("last state utime %" PRId64 "\n", last_state);
    std::printf("trailing %" PRId64 " bytes after the last whole event\n", r.trailing_bytes());
    return meta ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "log_meta_dump: %s\n", e.what());
    return 1;
  }
}
