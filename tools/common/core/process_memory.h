// This process's memory as the operating system counts it, for --max-memory's budget and its
// reports: what is resident now (/proc/self/statm) and the most that has been (getrusage, the
// figure /usr/bin/time -v prints as "Maximum resident set size").
#pragma once

#include <cstdint>

namespace hso_tools {

uint64_t resident_bytes();       // 0 where /proc is missing
uint64_t peak_resident_bytes();  // ru_maxrss

}  // namespace hso_tools
