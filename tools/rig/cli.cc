#include "cli.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <exception>
#include <ostream>
#include <stdexcept>

#include "recording.h"
#include "sim_command.h"
#include "sim_core/config.h"

namespace rig {
namespace {

struct Subcommand {
  const char* name;
  const char* summary;
};
constexpr Subcommand kSubcommands[] = {
    {"sim", "run a scenario on the vehicle model (fast, realtime or lockstep)"},
    {"remote-brake", "example SPINE remote: computes one corner's caliper pressure"},
    {"bridge", "LCM <-> CAN bridge to the ABS ECU (SocketCAN, a DBC and its mapping file)"},
    {"ecu", "the mock ABS ECU on a SocketCAN interface"},
    {"replay", "publish a log on LCM again: speed, pause/step, seek, window, loop, filter, remap"},
    {"regress", "re-drive a recorded run (sim + mock ECU) and compare it with the recording"},
    {"demo", "split-mu stop with the mock ECU, ABS on and off, recorded, and their report"},
    {"record", "record a rig's LCM traffic to a self-describing log (lcm-logger's format)"},
    {"report", "HTML report of logs with KPIs and plots (runs rig-report)"},
    {"export", "export a log to MCAP for Foxglove (runs rig-export)"},
    {"can", "encode or decode frames of the rig's DBC (cansend / candump text)"},
};

}  // namespace

std::string MainUsage() {
  std::string s =
      "usage: rig <command> [options]\n"
      "\n"
      "Commands:\n";
  for (const Subcommand& c : kSubcommands) {
    s += "  ";
    s += c.name;
    s += std::string(c.name[0] && std::strlen(c.name) < 14 ? 14 - std::strlen(c.name) : 1, ' ');
    s += c.summary;
    s += '\n';
  }
  s += "\n"
       "Any other command X runs `rig-X` from the directory of this binary, if it exists.\n"
       "`rig <command> --help` describes a command.\n";
  return s;
}

std::string ExecutableDir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n < 0) {
    throw std::runtime_error(std::string("/proc/self/exe: readlink failed: ") +
                             std::strerror(errno));
  }
  std::string path(buf, static_cast<std::size_t>(n));
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

bool ExecExternal(const std::string& dir, const std::string& name,
                  const std::vector<std::string>& args, std::string* error, bool* not_found) {
  const std::string prog = dir + "/rig-" + name;
  *not_found = false;
  if (access(prog.c_str(), F_OK) != 0) {
    *not_found = true;
    *error = prog + ": not found";
    return false;
  }
  std::vector<std::string> storage;
  storage.reserve(args.size() + 1);
  storage.push_back("rig-" + name);
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  argv.reserve(storage.size() + 1);
  for (std::string& a : storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  execv(prog.c_str(), argv.data());
  *error = prog + ": exec failed: " + std::strerror(errno);
  return false;
}

int RunMain(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  if (args.empty()) {
    err << MainUsage();
    return kExitUsage;
  }
  const std::string& cmd = args[0];
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    out << MainUsage();
    return kExitOk;
  }
  if (cmd == "sim") {
    SimOptions opt;
    try {
      opt = ParseSimArgs(rest);
    } catch (const UsageError& e) {
      err << "rig sim: " << e.what() << "\n(see `rig sim --help`)\n";
      return kExitUsage;
    }
    if (opt.help) {
      out << SimUsage();
      return kExitOk;
    }
    try {
      return RunSim(opt, out, err);
    } catch (const UsageError& e) {
      err << "rig sim: " << e.what() << "\n";
      return kExitUsage;
    } catch (const std::exception& e) {  // ConfigError and any other set-up failure
      err << "rig sim: " << e.what() << "\n";
      return kExitError;
    }
  }
  if (cmd == "bridge" || cmd == "ecu") {
    try {
      return RunBusCommand(cmd, rest, out, err);
    } catch (const UsageError& e) {
      err << "rig " << cmd << ": " << e.what() << "\n";
      return kExitUsage;
    } catch (const std::exception& e) {
      err << "rig " << cmd << ": " << e.what() << "\n";
      return kExitError;
    }
  }
  if (cmd == "replay") {
    try {
      return RunReplayCommand(rest, out, err);
    } catch (const UsageError& e) {
      err << "rig replay: " << e.what() << "\n";
      return kExitUsage;
    } catch (const std::exception& e) {
      err << "rig replay: " << e.what() << "\n";
      return kExitError;
    }
  }
  if (cmd == "regress") {
    try {
      return RunRegressCommand(rest, out, err);
    } catch (const UsageError& e) {
      err << "rig regress: " << e.what() << "\n";
      return kExitUsage;
    } catch (const std::exception& e) {
      err << "rig regress: " << e.what() << "\n";
      return kExitFault;
    }
  }
  if (cmd == "demo") {
    try {
      return RunDemoCommand(rest, out, err);
    } catch (const UsageError& e) {
      err << "rig demo: " << e.what() << "\n";
      return kExitUsage;
    } catch (const std::exception& e) {
      err << "rig demo: " << e.what() << "\n";
      return kExitError;
    }
  }
  if (cmd == "record") {
    try {
      return RunRecordCommand(rest, out, err);
    } catch (const UsageError& e) {
      err << "rig record: " << e.what() << "\n";
      return kExitUsage;
    } catch (const std::exception& e) {
      err << "rig record: " << e.what() << "\n";
      return kExitError;
    }
  }
  if (cmd == "can") {
    try {
      return RunCanCommand(rest, out, err);
    } catch (const UsageError& e) {
      err << "rig can: " << e.what() << "\n";
      return kExitUsage;
    } catch (const std::exception& e) {
      err << "rig can: " << e.what() << "\n";
      return kExitError;
    }
  }
  if (cmd == "remote-brake") {
    try {
      return RunRemoteBrakeCommand(rest, out, err);
    } catch (const UsageError& e) {
      err << "rig remote-brake: " << e.what() << "\n";
      return kExitUsage;
    } catch (const std::exception& e) {
      err << "rig remote-brake: " << e.what() << "\n";
      return kExitError;
    }
  }
  if (!cmd.empty() && cmd[0] != '-') {
    std::string error;
    bool not_found = false;
    try {
      ExecExternal(ExecutableDir(), cmd, rest, &error, &not_found);
    } catch (const std::exception& e) {
      error = e.what();
    }
    if (!not_found) {
      err << "rig: " << error << "\n";
      return kExitError;
    }
  }
  err << "rig: unknown command '" << cmd << "'\n\n" << MainUsage();
  return kExitUsage;
}

}  // namespace rig
