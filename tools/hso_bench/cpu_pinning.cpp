#include "cpu_pinning.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>

#include "stats.h"

#ifdef __linux__
#include <sched.h>
#endif

namespace hso_bench {
namespace {

#ifdef __linux__
std::vector<int> allowed_cpus() {
    cpu_set_t set;
    CPU_ZERO(&set);
    std::vector<int> cpus;
    if (sched_getaffinity(0, sizeof set, &set) != 0) return cpus;
    for (int c = 0; c < CPU_SETSIZE; ++c)
        if (CPU_ISSET(c, &set)) cpus.push_back(c);
    return cpus;
}

bool set_cpus(const std::vector<int> &cpus) {
    cpu_set_t set;
    CPU_ZERO(&set);
    for (int c : cpus) CPU_SET(c, &set);
    return sched_setaffinity(0, sizeof set, &set) == 0;
}
#endif

// Four independent multiply-xorshift chains: integer multiplies and shifts, both the latency of
// a chain and the throughput of four, and nothing in memory.
double calibration_ms() {
    uint64_t x[4] = {1, 2, 3, 4};
    const auto t0 = std::chrono::steady_clock::now();
    for (uint32_t i = 0; i < 20000000; ++i)
        for (uint64_t &v : x) v = (v ^ (v >> 29)) * 0xbf58476d1ce4e5b9ull + i;
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    // Used, so the loop is not optimised away.
    if ((x[0] ^ x[1] ^ x[2] ^ x[3]) == 0x5eed) std::fputc(' ', stderr);
    return ms;
}

}  // namespace

std::vector<CpuSpeed> calibrate_cpus() {
    std::vector<CpuSpeed> speeds;
#ifdef __linux__
    const std::vector<int> cpus = allowed_cpus();
    std::vector<std::vector<double>> ms(cpus.size());
    // Rounds alternate the CPUs, so a burst of other work lands on each of them alike.
    for (int round = 0; round < 3; ++round)
        for (size_t i = 0; i < cpus.size(); ++i) {
            PinnedThread pin(cpus[i]);
            if (!pin.pinned()) return {};
            ms[i].push_back(calibration_ms());
        }
    for (size_t i = 0; i < cpus.size(); ++i) speeds.push_back(CpuSpeed{cpus[i], median_of(ms[i])});
#endif
    return speeds;
}

int fastest_cpu(const std::vector<CpuSpeed> &speeds) {
    const auto best = std::min_element(speeds.begin(), speeds.end(),
                                       [](const CpuSpeed &a, const CpuSpeed &b) { return a.ms < b.ms; });
    return best == speeds.end() ? -1 : best->cpu;
}

std::string cpu_speeds_text(const std::vector<CpuSpeed> &speeds) {
    if (speeds.empty()) return "not measured (threads cannot be pinned here)";
    std::string text;
    for (const CpuSpeed &s : speeds) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%scpu %d %.1f ms", text.empty() ? "" : ", ", s.cpu, s.ms);
        text += buf;
    }
    return text;
}

std::string pinning_text(const std::vector<CpuSpeed> &speeds, int cpu, const std::string &who) {
    if (cpu < 0) return who + " are not pinned: threads cannot be pinned here.";
    return who + " run pinned to cpu " + std::to_string(cpu) + ", the fastest of this machine's CPUs by a "
           "calibration loop at the section's start (a fixed integer loop pinned to each CPU, median of 3: " +
           cpu_speeds_text(speeds) + "; cpu_pinning.h says why).";
}

PinnedThread::PinnedThread(int cpu) {
#ifdef __linux__
    if (cpu < 0 || cpu >= CPU_SETSIZE) return;
    previous_ = allowed_cpus();
    if (previous_.empty()) return;
    pinned_ = set_cpus({cpu});
#else
    (void)cpu;
#endif
}

PinnedThread::~PinnedThread() {
#ifdef __linux__
    if (pinned_) set_cpus(previous_);
#endif
}

}  // namespace hso_bench
