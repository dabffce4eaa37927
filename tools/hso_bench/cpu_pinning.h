// The CPUs a benchmark runs on are not always alike. On the shared VMs this project is measured
// on, one of the two vCPUs ran the same loop at 2.2x the time of the other (its host core busy
// with other work), and hso's one-worker frame and VolPack's one-thread render at 1.3-1.5x. A
// measurement on one thread then says as much about the CPU it landed on as about the code. So
// the one-thread comparisons (VolPack against hso's one-worker engine, one worker against two)
// pin their one-thread sides to the same CPU, the fastest by a calibration loop, and the report
// states every CPU's calibration. Multi-threaded runs use every CPU and are not pinned.
#pragma once

#include <string>
#include <vector>

namespace hso_bench {

struct CpuSpeed {
    int cpu;
    double ms;   // the calibration loop's median time there
};

// Each CPU this process may run on, with the median time of a fixed integer loop pinned there
// (about 25 ms on a 3.5 GHz core). Empty where threads cannot be pinned (not Linux).
std::vector<CpuSpeed> calibrate_cpus();

// The CPU of the smallest time; -1 for none.
int fastest_cpu(const std::vector<CpuSpeed> &speeds);

// "cpu 0 24.1 ms, cpu 1 53.0 ms", or "not measured (threads cannot be pinned here)".
std::string cpu_speeds_text(const std::vector<CpuSpeed> &speeds);

// A report's sentence: `who` ran pinned to `cpu`, the fastest by the calibration `speeds`.
std::string pinning_text(const std::vector<CpuSpeed> &speeds, int cpu, const std::string &who);

// Pins the calling thread to `cpu` for its lifetime and then restores the thread's previous
// CPUs; does nothing for cpu < 0 or where it cannot pin. A child process started while the
// thread is pinned inherits the pin (Linux keeps the affinity across fork and exec).
class PinnedThread {
public:
    explicit PinnedThread(int cpu);
    ~PinnedThread();
    PinnedThread(const PinnedThread &) = delete;
    PinnedThread &operator=(const PinnedThread &) = delete;
    bool pinned() const { return pinned_; }

private:
    bool pinned_ = false;
    std::vector<int> previous_;   // the CPUs the thread could run on before
};

}  // namespace hso_bench
