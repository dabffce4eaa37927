// hso-bench's one-thread comparisons run pinned to one CPU (cpu_pinning.h): the pin holds for the
// thread and for a process it starts, and it is undone afterwards. No timing is asserted: the
// calibration's times are only checked to be there, one per CPU.
#include <doctest/doctest.h>

#include <cstdio>
#include <string>

#include "hso_bench/cpu_pinning.h"

#ifdef __linux__
#include <sched.h>

namespace {

int allowed_count() {
    cpu_set_t set;
    CPU_ZERO(&set);
    REQUIRE(sched_getaffinity(0, sizeof set, &set) == 0);
    return CPU_COUNT(&set);
}

// The CPUs a child process may run on, as its kernel status says ("0-1", "1").
std::string child_cpus() {
    FILE *p = popen("grep Cpus_allowed_list /proc/self/status", "r");
    REQUIRE(p != nullptr);
    char buf[256] = {};
    const bool read = std::fgets(buf, sizeof buf, p) != nullptr;
    pclose(p);
    REQUIRE(read);
    std::string line = buf;
    line = line.substr(line.find(':') + 1);
    const size_t first = line.find_first_not_of(" \t"), last = line.find_last_not_of(" \t\n");
    return line.substr(first, last - first + 1);
}

}  // namespace

TEST_CASE("a pinned thread runs on its CPU, its children too, and is unpinned afterwards") {
    const int before = allowed_count();
    const std::string child_before = child_cpus();
    const std::vector<hso_bench::CpuSpeed> speeds = hso_bench::calibrate_cpus();
    REQUIRE(int(speeds.size()) == before);
    for (const hso_bench::CpuSpeed &s : speeds) {
        CHECK(s.ms > 0.0);
        hso_bench::PinnedThread pin(s.cpu);
        REQUIRE(pin.pinned());
        CHECK(allowed_count() == 1);
        CHECK(sched_getcpu() == s.cpu);
        CHECK(child_cpus() == std::to_string(s.cpu));
    }
    CHECK(allowed_count() == before);
    CHECK(child_cpus() == child_before);
}

TEST_CASE("cpu -1 pins nothing") {
    const int before = allowed_count();
    hso_bench::PinnedThread pin(-1);
    CHECK_FALSE(pin.pinned());
    CHECK(allowed_count() == before);
}

TEST_CASE("a CPU the thread may not run on is not pinned, and nothing changes") {
    const int before = allowed_count();
    hso_bench::PinnedThread pin(CPU_SETSIZE - 1);   // far beyond any CPU of these machines
    CHECK_FALSE(pin.pinned());
    CHECK(allowed_count() == before);
}
#endif

TEST_CASE("the fastest CPU is the one of the smallest time") {
    using hso_bench::CpuSpeed;
    CHECK(hso_bench::fastest_cpu({}) == -1);
    CHECK(hso_bench::fastest_cpu({CpuSpeed{0, 30.0}, CpuSpeed{1, 12.5}, CpuSpeed{3, 20.0}}) == 1);
    CHECK(hso_bench::cpu_speeds_text({CpuSpeed{0, 24.06}, CpuSpeed{1, 53.0}}) == "cpu 0 24.1 ms, cpu 1 53.0 ms");
}
