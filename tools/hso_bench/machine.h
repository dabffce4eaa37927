// Where and when a benchmark ran: the CPU line of `lscpu`, the UTC date, the source commit.
#pragma once

#include <string>

namespace hso_bench {

struct MachineInfo {
    std::string cpu;      // "Model name: ..." from lscpu, or "unknown"
    std::string date;     // YYYY-MM-DD HH:MM UTC
    std::string commit;   // short hash of the checkout, "(modified)" if the engine differs from it
};

MachineInfo machine_info();

// "1.23 0.98 0.50" from /proc/loadavg (1, 5 and 15 minute load), or "unknown": other work on
// the machine shows in the timings, so the report states it.
std::string load_average();

}  // namespace hso_bench
