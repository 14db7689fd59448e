// rig-export: thin entry point (`rig export ...` runs it); the logic is in export/src/cli.cc.
#include <iostream>
#include <string>
#include <vector>

#include "export/cli.h"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  return hilrig::exporter::RunExportCli(args, std::cout, std::cerr);
}
