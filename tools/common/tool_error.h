// The one error type the tools throw: a message for the user and the exit code to leave with
// (2 for bad usage, 1 for everything else).
#pragma once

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

}  // namespace hso_tools
