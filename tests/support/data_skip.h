// A test case that cannot run for want of its data (a dataset of ../shared/data, a program the
// suite is pointed at) says so and marks the run, and the suite's main then exits 77 when
// nothing failed: ctest reports the binary as skipped (SKIP_RETURN_CODE 77), never as passed
// with the check quietly left out. The cases that need nothing missing still run, and a failure
// among them still fails the binary (exit_status below).
#pragma once

#include <doctest/doctest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace hso_test {

// Where the suites find the datasets: $HSO_TEST_DATA_DIR when set (another copy, or a directory
// that does not exist, to see what runs without them), else the directory CMake was configured
// with (HSO_DATA_DIR, ../shared/data).
#ifdef HSO_DATA_DIR
inline std::string data_dir() {
    const char *dir = std::getenv("HSO_TEST_DATA_DIR");
    return dir && *dir ? dir : HSO_DATA_DIR;
}
#endif

inline std::string &data_skip_reason() {
    static std::string first;  // the first skip, for the line main prints
    return first;
}

// Inside a test case: doctest's MESSAGE with `why`, and the run is marked skipped.
inline void skip_for_missing_data(const std::string &why) {
    MESSAGE(why);
    if (data_skip_reason().empty()) data_skip_reason() = why;
}

// What a suite's main returns after context.run(): doctest's status when it asked to stop (help,
// listing) or something failed; else 77 if a case skipped for data, else 0.
inline int exit_status(doctest::Context &context, int run_status) {
    if (context.shouldExit() || run_status != 0 || data_skip_reason().empty()) return run_status;
    std::printf("skipped (exit 77): %s\n", data_skip_reason().c_str());
    return 77;
}

}  // namespace hso_test
