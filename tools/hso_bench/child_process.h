// Running another program and collecting what it prints: the baseline section times an older
// build's hso-render and this build's as separate processes, side by side.
#pragma once

#include <string>
#include <vector>

namespace hso_bench {

struct ProcessResult {
    int exit_code = -1;      // -1 if it did not exit normally (a signal)
    std::string out, err;    // standard output and standard error, whole
};

// Runs argv[0] (a path) with argv, no shell in between (nothing is interpreted or quoted). Throws
// ToolError only if it cannot be started.
ProcessResult run_process(const std::vector<std::string> &argv);

// The directory of the running executable (from /proc/self/exe), "" if unknown.
std::string executable_directory();

}  // namespace hso_bench
