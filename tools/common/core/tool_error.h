// The one error type the tools throw: a message for the user and the exit code to leave with
// (2 for bad usage, 1 for everything else).
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>

namespace hso_tools {

struct ToolError : std::runtime_error {
    int exit_code;
    explicit ToolError(const std::string &message, int code = 1)
        : std::runtime_error(message), exit_code(code) {}
};

struct UsageError : ToolError {
    explicit UsageError(const std::string &message) : ToolError(message, 2) {}
};

// A tool's main(): runs `run` and turns what it throws into "tool: message" on stderr and the
// error's exit code, so every tool fails the same way.
inline int run_tool(const char *tool, int (*run)(int, char **), int argc, char **argv) {
    try {
        return run(argc, argv);
    } catch (const ToolError &e) {
        std::fprintf(stderr, "%s: %s\n", tool, e.what());
        return e.exit_code;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "%s: %s\n", tool, e.what());
        return 1;
    }
}

}  // namespace hso_tools
