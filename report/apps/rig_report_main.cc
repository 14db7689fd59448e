// rig-report: thin entry point (`rig report ...` runs it); the logic is in hilrig_report.
#include <iostream>
#include <string>
#include <vector>

#include "report/cli.h"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  return hilrig::report::RunReport(args, std::cout, std::cerr);
}
