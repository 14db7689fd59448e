// `rig demo`: the README's first command. A split-mu stop from 100 km/h with the mock ECU,
// ABS on and ABS off, each recorded as an LCM log, and the HTML report comparing the two
// (rig-report), with a short summary saying where the files are.
#include <spawn.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "cli.h"
#include "sim_command.h"

extern char** environ;

namespace rig {
namespace {

namespace fs = std::filesystem;

std::string DemoUsage() {
  return "usage: rig demo [-o DIR] [--scenario FILE]\n"
         "A split-mu stop from 100 km/h (rigs/scenarios/split_mu_stop_100kmh.toml) through the\n"
         "in-process mock ECU, ABS on and ABS off, each recorded (DIR/split_mu_abs_on.lcmlog,\n"
         "..._off.lcmlog, with summaries), then `rig report` on both: DIR/report.html (one\n"
         "self-contained page), DIR/report.json and DIR/csv/. DIR defaults to build/demo.\n";
}

// Runs `argv` and waits; its output goes to ours.
int Spawn(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, args[0], nullptr, nullptr, args.data(), environ) != 0) return 127;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string Field(const std::string& json_path, const std::string& key) {
  std::ifstream in(json_path);
  std::stringstream s;
  s << in.rdbuf();
  const std::string text = s.str();
  const std::string k = "\"" + key + "\":";
  const auto at = text.find(k);
  if (at == std::string::npos) return "?";
  auto end = text.find_first_of(",}\n", at + k.size());
  std::string v = text.substr(at + k.size(), end - at - k.size());
  while (!v.empty() && v.front() == ' ') v.erase(v.begin());
  char* end_ptr = nullptr;
  const double d = std::strtod(v.c_str(), &end_ptr);
  if (end_ptr == v.c_str()) return v;  // null or text
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", d);
  return b;
}

}  // namespace

int RunDemoCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::string dir = "build/demo";
  std::string scenario = "rigs/scenarios/split_mu_stop_100kmh.toml";
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= args.size()) throw UsageError(a + ": missing value");
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      out << DemoUsage();
      return kExitOk;
    } else if (a == "-o" || a == "--output") {
      dir = next();
    } else if (a == "--scenario") {
      scenario = next();
    } else {
      throw UsageError("unknown option '" + a + "'");
    }
  }
  if (!fs::is_regular_file(scenario)) {
    // Run from elsewhere than the source tree: the scenario beside the build's tree.
    const fs::path alt = fs::path(ExecutableDir()) / ".." / ".." / scenario;
    if (fs::is_regular_file(alt)) scenario = alt.lexically_normal().string();
  }
  fs::create_directories(dir);
  std::vector<std::string> logs;
  for (const char* abs : {"on", "off"}) {
    out << "== split-mu stop from 100 km/h, mock ECU, ABS " << abs << "\n";
    SimOptions o;
    o.scenario_path = scenario;
    o.abs = abs;
    o.record_path = dir + "/split_mu_abs_" + abs + ".lcmlog";
    o.summary_path = dir + "/split_mu_abs_" + abs + ".json";
    o.command_line = "rig demo (rig sim --scenario " + scenario + " --abs " + abs + " --record " +
                     o.record_path + ")";
    const int rc = RunSim(o, out, err);
    if (rc != kExitOk) return rc;
    logs.push_back(o.record_path);
  }
  const std::string report = ExecutableDir() + "/rig-report";
  std::vector<std::string> argv = {report};
  argv.insert(argv.end(), logs.begin(), logs.end());
  for (const std::string& s : {std::string("-o"), dir + "/report.html", std::string("--json"),
                               dir + "/report.json", std::string("--csv"), dir + "/csv"})
    argv.push_back(s);
  out << "== report" << std::endl;  // before the child's own output
  const int rc = Spawn(argv);
  if (rc != 0) {
    err << "rig demo: " << report << " failed (exit " << rc << ")\n";
    return kExitError;
  }
  const std::string on = dir + "/split_mu_abs_on.json", off = dir + "/split_mu_abs_off.json";
  out << "\n== summary\n"
      << "stopping distance: ABS on " << Field(on, "stopping_distance_m") << " m, ABS off "
      << Field(off, "stopping_distance_m") << " m\n"
      << "wheel locked above 15 km/h: ABS on " << Field(on, "locked_above_15kmh_s")
      << " s, ABS off " << Field(off, "locked_above_15kmh_s") << " s\n"
      << "files in " << dir << "/:\n"
      << "  split_mu_abs_on.lcmlog, split_mu_abs_off.lcmlog   the runs (lcm-logplayer plays them)\n"
      << "  split_mu_abs_on.json, split_mu_abs_off.json       the runs' summaries\n"
      << "  report.html                                       the report (open in a browser)\n"
      << "  report.json, csv/                                 its KPIs and signals\n";
  return kExitOk;
}

}  // namespace rig
