#pragma once
/// @file
/// `rig report LOG... [-o report.html] [--csv DIR] [--json FILE]` (the `rig-report` executable,
/// run by `rig report` git-style).

#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

namespace hilrig::report {

inline constexpr int kExitOk = 0;
inline constexpr int kExitError = 1;  ///< a log or an output file could not be read or written
inline constexpr int kExitUsage = 2;

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ReportOptions {
  std::vector<std::string> logs;
  std::string html_path = "report.html";
  std::string csv_dir;    ///< empty: no CSV
  std::string json_path;  ///< empty: no JSON
  std::string title = "hilrig run report";
  bool help = false;
};

std::string ReportUsage();
/// @throws UsageError naming the option and what was expected.
ReportOptions ParseReportArgs(const std::vector<std::string>& args);
/// The whole command (args without argv[0]). Returns the exit code; messages go to `err`,
/// a summary of what was written to `out`.
int RunReport(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace hilrig::report
