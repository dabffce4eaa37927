#include "common/core/byte_size.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "common/core/tool_error.h"

namespace hso_tools {

uint64_t parse_byte_size(const std::string &text, const std::string &what) {
    const auto refuse = [&] {
        return UsageError(what + ": '" + text + "' is not a size (e.g. 512MiB, 8GiB, 1.5G or a number of bytes)");
    };
    const char *start = text.c_str();
    char *end = nullptr;
    const double number = std::strtod(start, &end);
    if (end == start || !std::isfinite(number) || number <= 0 || std::isspace(static_cast<unsigned char>(*start)))
        throw refuse();
    std::string unit(end);
    for (char &c : unit) c = char(std::toupper(static_cast<unsigned char>(c)));
    double scale = 1;
    if (!unit.empty() && unit != "B") {
        const std::string prefixes = "KMGT";
        const size_t p = prefixes.find(unit[0]);
        const std::string rest = unit.substr(1);
        if (p == std::string::npos || !(rest.empty() || rest == "B" || rest == "IB")) throw refuse();
        scale = std::ldexp(1.0, 10 * int(p + 1));
    }
    const double bytes = std::floor(number * scale);
    if (bytes < 1) throw refuse();
    if (bytes > std::ldexp(1.0, 62)) throw UsageError(what + ": " + text + " is more than 4 EiB");
    return uint64_t(bytes);
}

std::string byte_size_text(uint64_t bytes) {
    if (bytes < 1024) return std::to_string(bytes) + (bytes == 1 ? " byte" : " bytes");
    const char *units[] = {"KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    double v = double(bytes);
    int u = -1;
    while (v >= 1024 && u < 5) {
        v /= 1024;
        ++u;
    }
    char text[32];
    std::snprintf(text, sizeof text, v < 10 ? "%.2f %s" : (v < 100 ? "%.1f %s" : "%.0f %s"), v, units[u]);
    return text;
}

}  // namespace hso_tools
