#include "common/core/cli.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace hso_tools {

ArgReader::ArgReader(int argc, char **argv) : args_(argv + 1, argv + argc) {}

bool ArgReader::next(std::string *arg) {
    if (at_ >= args_.size()) return false;
    *arg = args_[at_++];
    return true;
}

std::string ArgReader::value(const std::string &option) {
    if (at_ >= args_.size()) throw UsageError(option + " needs a value");
    return args_[at_++];
}

double ArgReader::number(const std::string &option, double lo, double hi) {
    return parse_number(value(option), option, lo, hi);
}

uint32_t ArgReader::integer(const std::string &option, uint32_t lo, uint32_t hi) {
    return parse_integer(value(option), option, lo, hi);
}

bool read_volume_option(ArgReader &r, const std::string &option, VolumeOverrides *o,
                        std::vector<std::string> *given) {
    std::vector<std::string> values;
    auto next = [&] {
        values.push_back(r.value(option));
        return values.back();
    };
    if (option == "--dims") {
        for (uint32_t &d : o->dims) d = parse_integer(next(), option, 1, HSO_MAX_DIM);
        o->has_dims = true;
    } else if (option == "--type") {
        o->type = parse_voxel_type(next());
        o->has_type = true;
    } else if (option == "--spacing") {
        for (float &s : o->spacing) s = float(parse_number(next(), option, 1e-6, 1e6));
        o->has_spacing = true;
    } else if (option == "--series") {
        o->series = next();
    } else if (option == "--max-voxels") {
        const double n = parse_number(next(), option, 1, 281462092005375.0);  // 65535^3
        if (n != std::floor(n)) throw UsageError("--max-voxels takes a whole number");
        o->max_voxels = uint64_t(n);
    } else {
        return false;
    }
    if (given) {
        given->push_back(option);
        given->insert(given->end(), values.begin(), values.end());
    }
    return true;
}

double parse_number(const std::string &text, const std::string &what, double lo, double hi) {
    const char *begin = text.c_str();
    char *end = nullptr;
    errno = 0;
    const double v = std::strtod(begin, &end);
    if (text.empty() || end != begin + text.size() || errno == ERANGE || !std::isfinite(v))
        throw UsageError(what + ": '" + text + "' is not a number");
    if (v < lo || v > hi)
        throw UsageError(what + ": " + text + " is outside [" + std::to_string(lo) + ", " +
                         std::to_string(hi) + "]");
    return v;
}

uint32_t parse_integer(const std::string &text, const std::string &what, uint32_t lo, uint32_t hi) {
    if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
        throw UsageError(what + ": '" + text + "' is not a whole number");
    errno = 0;
    const unsigned long long v = std::strtoull(text.c_str(), nullptr, 10);
    if (errno == ERANGE || v < lo || v > hi)
        throw UsageError(what + ": " + text + " is outside [" + std::to_string(lo) + ", " +
                         std::to_string(hi) + "]");
    return uint32_t(v);
}

std::vector<double> parse_list(const std::string &text, char sep, size_t count,
                               const std::string &what, double lo, double hi) {
    std::vector<double> out;
    size_t start = 0;
    for (;;) {
        const size_t cut = text.find(sep, start);
        out.push_back(parse_number(text.substr(start, cut - start), what, lo, hi));
        if (cut == std::string::npos) break;
        start = cut + 1;
    }
    if (out.size() != count)
        throw UsageError(what + ": expected " + std::to_string(count) + " values separated by '" +
                         std::string(1, sep) + "', got '" + text + "'");
    return out;
}

}  // namespace hso_tools
