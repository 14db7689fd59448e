#pragma once
/// @file
/// The report as one self-contained HTML file: runs, key figures, the UN R13-H adhesion
/// utilisation, inline SVG plots (several logs overlaid, one colour per log), events and each
/// log's metadata (collapsible). No scripts, fonts, style sheets or images from elsewhere: the
/// file views offline.

#include <string>
#include <vector>

#include "report/kpi.h"
#include "report/log.h"

namespace hilrig::report {

struct ReportData {
  std::string title = "hilrig run report";
  std::string generator;  ///< "rig-report (hilrig 0.1.0)"
  std::string command;    ///< the command line that made the report
  std::vector<RunLog> logs;
  std::vector<ScenarioInfo> infos;  ///< one per log
  std::vector<RunKpis> kpis;        ///< one per log
  std::vector<EpsilonResult> epsilon;
};

struct RenderedReport {
  std::string html;
  int plots = 0;  ///< <svg> elements in html
};

/// The colour of log i in every plot and table.
std::string LogColor(std::size_t i);

RenderedReport RenderHtml(const ReportData& data);

}  // namespace hilrig::report
