#include "rank_agreement.h"

#include <cstdint>
#include <cstdio>
#include <cstring>

#include "common/core/regular_file.h"
#include "common/core/tool_error.h"

namespace hso_mpi {

using hso_tools::ToolError;

namespace {

int rank_of(MPI_Comm comm) {
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    return rank;
}

// Rank 0's bytes on every rank: its length first, so every rank joins the same second call.
std::string broadcast_from_first(const std::string &mine, MPI_Comm comm) {
    uint64_t size = mine.size();
    MPI_Bcast(&size, 1, MPI_UINT64_T, 0, comm);
    std::string first = rank_of(comm) == 0 ? mine : std::string(size_t(size), '\0');
    MPI_Bcast(&first[0], int(size), MPI_BYTE, 0, comm);
    return first;
}

std::string join(const std::vector<std::string> &args) {
    std::string out;
    for (const std::string &a : args) out += a + '\0';
    return out;
}

std::vector<std::string> split(const std::string &joined) {
    std::vector<std::string> out;
    size_t start = 0;
    for (size_t i = 0; i < joined.size(); ++i)
        if (joined[i] == '\0') {
            out.push_back(joined.substr(start, i - start));
            start = i + 1;
        }
    return out;
}

// FNV-1a, 64 bits: enough to tell two headers apart, not a defence against forgery.
uint64_t fnv1a(const unsigned char *p, size_t n, uint64_t h = 14695981039346656037ull) {
    for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
    return h;
}

// What a rank's volume looks like, as text lines "field: value" in a fixed order. Reading the
// file's head cannot throw: an unreadable file is a value that differs like any other.
std::vector<std::pair<std::string, std::string>> describe(const hso_tools::VolumeFile &v) {
    char text[512];  // twelve %.17g numbers and their separators
    std::vector<std::pair<std::string, std::string>> d;
    std::snprintf(text, sizeof text, "%ux%ux%u", v.dims[0], v.dims[1], v.dims[2]);
    d.emplace_back("dims", text);
    d.emplace_back("type", hso_tools::voxel_type_name(v.type));
    std::snprintf(text, sizeof text, "%.9g %.9g %.9g", double(v.spacing[0]), double(v.spacing[1]), double(v.spacing[2]));
    d.emplace_back("spacing", text);
    const hso_tools::Orientation &o = v.orientation;
    std::snprintf(text, sizeof text, "%.17g %.17g %.17g / %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g",
                  o.origin[0], o.origin[1], o.origin[2], o.direction[0][0], o.direction[0][1], o.direction[0][2],
                  o.direction[1][0], o.direction[1][1], o.direction[1][2], o.direction[2][0], o.direction[2][1],
                  o.direction[2][2]);
    d.emplace_back("orientation (origin / direction)", text);
    std::string size = "unreadable", hash = "unreadable";
    try {
        const hso_tools::RegularFile f = hso_tools::open_regular_file(v.path);
        std::vector<unsigned char> head(size_t(f.size < (64u << 10) ? f.size : (64u << 10)));
        if (std::fread(head.data(), 1, head.size(), f.file.get()) == head.size()) {
            std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(fnv1a(head.data(), head.size())));
            hash = text;
        }
        size = std::to_string(f.size) + " bytes";
    } catch (const std::exception &) {
    }
    d.emplace_back("file size", size);
    d.emplace_back("hash of the first 64 KiB", hash);
    return d;
}

// The first difference between a rank's arguments and rank 0's, as a message ("" if none).
std::string argument_difference(const std::vector<std::string> &mine, const std::vector<std::string> &first) {
    const size_t n = mine.size() > first.size() ? mine.size() : first.size();
    for (size_t i = 0; i < n; ++i) {
        const bool have = i < mine.size(), theirs = i < first.size();
        if (have && theirs && mine[i] == first[i]) continue;
        // The option the differing word belongs to, as rank 0 has it (the reference): the word
        // itself, or the nearest option before it (a value), or none (the volume path).
        const std::vector<std::string> &words = theirs ? first : mine;
        std::string option;
        for (size_t k = i + 1; k-- > 0;)
            if (!words[k].empty() && words[k][0] == '-') {
                option = words[k];
                break;
            }
        auto quoted = [](bool given, const std::vector<std::string> &w, size_t k) {
            return given ? "'" + w[k] + "'" : std::string("nothing");
        };
        return "the command line differs from rank 0's " +
               (option.empty() ? std::string("at the volume path") : "at " + option) + ": " + quoted(have, mine, i) +
               " here, " + quoted(theirs, first, i) + " on rank 0 (every rank must be given the same options)";
    }
    return "";
}

}  // namespace

void check_same_arguments(const std::vector<std::string> &args, MPI_Comm comm) {
    const std::vector<std::string> first = split(broadcast_from_first(join(args), comm));
    const std::string difference = argument_difference(args, first);
    if (!difference.empty()) throw ToolError(difference);
}

void check_same_volume(const hso_tools::VolumeFile &info, MPI_Comm comm) {
    const auto mine = describe(info);
    std::string joined;
    for (const auto &field : mine) joined += field.second + '\0';
    const std::vector<std::string> first = split(broadcast_from_first(joined, comm));
    for (size_t i = 0; i < mine.size(); ++i)
        if (i >= first.size() || first[i] != mine[i].second)
            throw ToolError(info.path + ": not the volume rank 0 reads: " + mine[i].first + " " + mine[i].second +
                            " here, " + (i < first.size() ? first[i] : std::string("?")) +
                            " on rank 0 (every rank must read the same file)");
}

}  // namespace hso_mpi
