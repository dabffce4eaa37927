#include "common/core/header_text.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "hso/hso.h"
#include "common/core/regular_file.h"
#include "common/core/tool_error.h"

namespace hso_tools {

std::string trim(const std::string &s) {
    const char *space = " \t\r\n\v\f";
    const size_t b = s.find_first_not_of(space);
    if (b == std::string::npos) return "";
    return s.substr(b, s.find_last_not_of(space) - b + 1);
}

std::string lower(std::string s) {
    for (char &c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::vector<std::string> split_words(const std::string &s) {
    std::vector<std::string> words;
    size_t i = 0;
    while (i < s.size()) {
        while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
        const size_t start = i;
        while (i < s.size() && !std::isspace(static_cast<unsigned char>(s[i]))) ++i;
        if (i > start) words.push_back(s.substr(start, i - start));
    }
    return words;
}

bool ends_with_ci(const std::string &s, const std::string &suffix) {
    return s.size() >= suffix.size() && lower(s.substr(s.size() - suffix.size())) == lower(suffix);
}

bool parse_int64(const std::string &word, int64_t *out) {
    if (word.empty() || word.size() > 19) return false;
    const size_t digits = word[0] == '-' || word[0] == '+' ? 1 : 0;
    if (digits == word.size() || word.find_first_not_of("0123456789", digits) != std::string::npos) return false;
    errno = 0;
    const long long v = std::strtoll(word.c_str(), nullptr, 10);
    if (errno == ERANGE) return false;
    *out = v;
    return true;
}

bool parse_finite(const std::string &word, double *out) {
    if (word.empty()) return false;
    char *end = nullptr;
    errno = 0;
    const double v = std::strtod(word.c_str(), &end);
    if (end != word.c_str() + word.size() || errno == ERANGE || !std::isfinite(v)) return false;
    *out = v;
    return true;
}

std::string directory_of(const std::string &path) {
    const size_t slash = path.find_last_of('/');
    return slash == std::string::npos ? "" : path.substr(0, slash + 1);
}

std::string path_relative_to(const std::string &directory, const std::string &file) {
    if (!file.empty() && file[0] == '/') return file;
    return directory + file;
}

std::string file_name_of(const std::string &path) {
    const size_t slash = path.find_last_of('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string read_file_prefix(const std::string &path, size_t max_bytes, uint64_t *file_size) {
    const RegularFile in = open_regular_file(path);
    if (file_size) *file_size = in.size;
    std::string text(size_t(in.size < max_bytes ? in.size : max_bytes), '\0');
    const size_t n = text.empty() ? 0 : std::fread(&text[0], 1, text.size(), in.file.get());
    if (std::ferror(in.file.get())) throw ToolError(path + ": read error");
    text.resize(n);
    return text;
}

std::string read_file_prefix(const std::string &path, size_t max_bytes, uint64_t *file_size,
                             bool (*complete)(const std::string &text)) {
    const RegularFile in = open_regular_file(path);
    if (file_size) *file_size = in.size;
    const size_t limit = size_t(in.size < max_bytes ? in.size : max_bytes);
    std::string text;
    for (size_t piece = 4096; text.size() < limit && !complete(text); piece *= 2) {
        const size_t old = text.size(), want = limit - old < piece ? limit - old : piece;
        text.resize(old + want);
        const size_t n = std::fread(&text[old], 1, want, in.file.get());
        if (std::ferror(in.file.get())) throw ToolError(path + ": read error");
        text.resize(old + n);
        if (n < want) break;  // the file shrank
    }
    return text;
}

uint32_t checked_dim(int64_t value, const std::string &what) {
    if (value < 1 || value > int64_t(HSO_MAX_DIM))
        throw ToolError(what + " " + std::to_string(value) + " is outside 1.." + std::to_string(HSO_MAX_DIM));
    return uint32_t(value);
}

}  // namespace hso_tools
