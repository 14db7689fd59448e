// report_write_test_log: writes the LCM log of one real run for the report's tests (test_log.h).
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "test_log.h"

namespace {

const char* kUsage =
    "usage: report_write_test_log --scenario FILE --out LOG --source-dir DIR\n"
    "         [--ecu none|on|off] [--axle front|rear --pressure BAR] [--cut-tail BYTES]\n";

}  // namespace

int main(int argc, char** argv) {
  namespace tl = hilrig::report::testlog;
  const std::vector<std::string> args(argv + 1, argv + argc);
  tl::Options o;
  long long cut = 0;
  o.command = "report_write_test_log";
  try {
    for (std::size_t i = 0; i < args.size(); ++i) {
      const std::string& a = args[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= args.size()) throw std::invalid_argument(a + ": missing value");
        return args[++i];
      };
      o.command += " " + a;
      if (a == "--scenario") {
        o.scenario_path = value();
      } else if (a == "--out") {
        o.out_path = value();
      } else if (a == "--source-dir") {
        o.source_dir = value();
      } else if (a == "--ecu") {
        const std::string v = value();
        if (v != "none" && v != "on" && v != "off")
          throw std::invalid_argument("--ecu: none|on|off");
        o.ecu = v == "on" ? tl::Ecu::kAbsOn : v == "off" ? tl::Ecu::kAbsOff : tl::Ecu::kNone;
        o.command += " " + v;
      } else if (a == "--axle") {
        const std::string v = value();
        if (v != "front" && v != "rear") throw std::invalid_argument("--axle: front|rear");
        o.axle = v == "front" ? 0 : 1;
        o.command += " " + v + " --abs off";
      } else if (a == "--pressure") {
        o.axle_pressure_bar = std::stod(value());
        o.command += " " + args[i];
      } else if (a == "--cut-tail") {
        cut = std::stoll(value());
      } else {
        throw std::invalid_argument("unknown option '" + a + "'");
      }
      if (a == "--scenario" || a == "--out" || a == "--source-dir") o.command += " " + args[i];
    }
    if (o.scenario_path.empty() || o.out_path.empty() || o.source_dir.empty()) {
      throw std::invalid_argument("--scenario, --out and --source-dir are required");
    }
  } catch (const std::exception& e) {
    std::cerr << "report_write_test_log: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    const tl::Result r = tl::WriteTestLog(o);
    if (cut > 0) tl::CutTail(o.out_path, cut);
    std::cout << o.out_path << ": " << r.frames << " frames, " << r.abs_states << " ABS states"
              << (r.stopped ? ", stopped" : "") << "\n";
  } catch (const std::exception& e) {
    std::cerr << "report_write_test_log: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
