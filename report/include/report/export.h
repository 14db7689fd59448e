#pragma once
/// @file
/// The report's machine-readable outputs: the main signals of a log per frame as CSV, and the
/// key figures of every log (and epsilon) as JSON.

#include <string>
#include <vector>

#include "report/kpi.h"
#include "report/log.h"

namespace hilrig::report {

/// CSV of one log, one row per vehicle state: time, pose, speeds, accelerations, driver inputs,
/// per wheel speed, slip, caliper pressure, mu, normal load and locked flag, the ECU's pressure
/// command (the message of the same frame) and the ABS phase, activity, cycles and valves (the
/// latest ABS state at or before the row's time). Empty cells where a log has no such message.
/// `geometry` (the log's vehicle) makes the locked flag the model's rule; without it the slip's.
std::string LogCsv(const RunLog& log, const CornerGeometry* geometry);

/// JSON object {"logs": [...], "adhesion_utilisation": [...]} (valid JSON: NaN is null).
std::string SummaryJson(const std::vector<RunKpis>& kpis,
                        const std::vector<EpsilonResult>& epsilon);

/// Writes `contents` to `path`. @throws std::runtime_error naming the file and the reason.
void WriteTextFile(const std::string& path, const std::string& contents);

}  // namespace hilrig::report
