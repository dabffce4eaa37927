#include "machine.h"

#include <cstdio>
#include <ctime>

namespace hso_bench {
namespace {

// The first line of a command's output (without its newline); empty if it cannot run.
std::string first_line(const std::string &command, const std::string &starting_with = "") {
    FILE *p = popen((command + " 2>/dev/null").c_str(), "r");
    if (!p) return "";
    char buf[512];
    std::string found;
    while (std::fgets(buf, sizeof buf, p)) {
        std::string line = buf;
        while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
        if (line.compare(0, starting_with.size(), starting_with) == 0) {
            found = line;
            break;
        }
    }
    pclose(p);
    return found;
}

std::string collapse_spaces(const std::string &s) {
    std::string out;
    for (char c : s)
        if (!(c == ' ' && !out.empty() && out.back() == ' ')) out += c;
    return out;
}

}  // namespace

MachineInfo machine_info() {
    MachineInfo m;
    m.cpu = collapse_spaces(first_line("lscpu", "Model name:"));
    if (m.cpu.empty()) m.cpu = "unknown";
    char date[64];
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&now, &utc);
    std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", &utc);
    m.date = date;
    const std::string src = HSO_BENCH_SOURCE_DIR;
    m.commit = first_line("git -C '" + src + "' rev-parse --short HEAD");
    if (m.commit.empty()) m.commit = "unknown";
    else if (!first_line("git -C '" + src + "' status --porcelain -- engine platform").empty())
        m.commit += " (engine or platform modified)";
    return m;
}

std::string load_average() {
    FILE *f = std::fopen("/proc/loadavg", "r");
    if (!f) return "unknown";
    double a = 0, b = 0, c = 0;
    const int n = std::fscanf(f, "%lf %lf %lf", &a, &b, &c);
    std::fclose(f);
    if (n != 3) return "unknown";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.2f %.2f %.2f", a, b, c);
    return buf;
}

}  // namespace hso_bench
