#pragma once
// `rig-export` (run as `rig export ...` by the rig front end): the command line.

#include <ostream>
#include <string>
#include <vector>

namespace hilrig::exporter {

inline constexpr int kExitOk = 0;
inline constexpr int kExitError = 1;  ///< the log or the output file (named in the message)
inline constexpr int kExitUsage = 2;

std::string ExportUsage();

/// Runs `rig-export ARGS...` (args without the program name). Prints what was exported to
/// `out`, errors to `err`. @return kExitOk, kExitError or kExitUsage.
int RunExportCli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace hilrig::exporter
