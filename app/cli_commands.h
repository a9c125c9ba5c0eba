#pragma once
// The CLI's sub-commands; each returns the process exit code.
#include <cstdio>
#include <string>
#include <vector>

namespace umf::cli {

void printUsage(std::FILE* out);
int runCommand(const std::string& command, const std::vector<std::string>& args);

}  // namespace umf::cli
