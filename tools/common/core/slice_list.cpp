#include "common/core/slice_list.h"

#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>

#include "hso/hso.h"
#include "common/core/header_text.h"
#include "common/core/regular_file.h"
#include "common/core/tool_error.h"

namespace hso_tools {

namespace {

bool is_directory(const std::string &path) {
    struct stat st;
    return stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// Anything at all: a pattern's numbers run while the names exist, so a FIFO or a directory in
// the middle of a stack is reported (by check_regular_file) instead of ending it quietly.
bool exists(const std::string &path) {
    struct stat st;
    return stat(path.c_str(), &st) == 0;
}

// Where the one conversion sits: [begin, end) of "%0Nd"; false if the pattern has none.
bool find_conversion(const std::string &p, size_t *begin, size_t *end, int *width, bool *zero, std::string *error) {
    bool found = false;
    for (size_t i = 0; i < p.size(); ++i) {
        if (p[i] != '%') continue;
        if (i + 1 < p.size() && p[i + 1] == '%') {
            ++i;
            continue;
        }
        size_t j = i + 1;
        const bool z = j < p.size() && p[j] == '0';
        while (j < p.size() && std::isdigit(static_cast<unsigned char>(p[j]))) ++j;
        if (j >= p.size() || p[j] != 'd' || j - i > 4) {
            *error = "'" + p + "': only %d, %Nd or %0Nd (N below 100) may appear in a slice pattern";
            return false;
        }
        if (found) {
            *error = "'" + p + "': a slice pattern holds one %d, not several";
            return false;
        }
        found = true;
        *begin = i;
        *end = j + 1;
        *zero = z;
        *width = j > i + 1 ? std::atoi(p.substr(i + 1, j - i - 1).c_str()) : 0;
        i = j;
    }
    if (!found) *error = "'" + p + "' holds no %d";
    return found;
}

std::string unescape_percent(const std::string &s) {
    std::string out;
    for (size_t i = 0; i < s.size(); ++i) {
        out += s[i];
        if (s[i] == '%' && i + 1 < s.size() && s[i + 1] == '%') ++i;
    }
    return out;
}

bool is_slice_image(const std::string &name) {
    for (const char *ext : {".png", ".tif", ".tiff"})
        if (ends_with_ci(name, ext)) return true;
    return false;
}

// Natural order: runs of digits compare by value, everything else by character.
bool natural_less(const std::string &a, const std::string &b) {
    size_t i = 0, j = 0;
    while (i < a.size() && j < b.size()) {
        if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
            size_t ie = i, je = j;
            while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
            while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
            std::string na = a.substr(i, ie - i), nb = b.substr(j, je - j);
            na.erase(0, std::min(na.find_first_not_of('0'), na.size()));
            nb.erase(0, std::min(nb.find_first_not_of('0'), nb.size()));
            if (na.size() != nb.size()) return na.size() < nb.size();
            if (na != nb) return na < nb;
            i = ie;
            j = je;
        } else {
            if (a[i] != b[j]) return a[i] < b[j];
            ++i;
            ++j;
        }
    }
    return a.size() - i < b.size() - j;
}

}  // namespace

bool is_slice_stack_path(const std::string &path) {
    // Any '%' in a name that is not a file means a pattern; expand_slice_pattern explains a
    // malformed one.
    // A trailing '/' says "directory" as plainly as an extension says "file"; list_slices
    // refuses it if it is not one.
    return is_directory(path) || (!path.empty() && path.back() == '/') ||
           (path.find('%') != std::string::npos && !exists(path));
}

std::string expand_slice_pattern(const std::string &pattern, long index) {
    size_t b = 0, e = 0;
    int width = 0;
    bool zero = false;
    std::string error;
    if (!find_conversion(pattern, &b, &e, &width, &zero, &error)) throw ToolError(error);
    std::string number = std::to_string(index);
    if (int(number.size()) < width) number.insert(0, size_t(width) - number.size(), zero ? '0' : ' ');
    return unescape_percent(pattern.substr(0, b)) + number + unescape_percent(pattern.substr(e));
}

std::vector<std::string> list_slices(const std::string &path) {
    std::vector<std::string> files;
    if (!path.empty() && path.back() == '/' && !is_directory(path)) {
        // stat("file/") only says ENOTDIR; the name without its slashes says what it is.
        std::string bare = path;
        while (bare.size() > 1 && bare.back() == '/') bare.pop_back();
        struct stat st;
        if (stat(bare.c_str(), &st) != 0) throw ToolError(path + ": cannot open (" + std::strerror(errno) + ")");
        throw ToolError(path + ": not a directory (" + file_kind(st.st_mode) + ")");
    }
    if (is_directory(path)) {
        DIR *dir = opendir(path.c_str());
        if (!dir) throw ToolError(path + ": cannot list the directory (" + std::strerror(errno) + ")");
        std::vector<std::string> names;
        while (const dirent *entry = readdir(dir))
            if (entry->d_name[0] != '.' && is_slice_image(entry->d_name)) names.push_back(entry->d_name);
        closedir(dir);
        std::sort(names.begin(), names.end(), natural_less);
        const std::string prefix = path.back() == '/' ? path : path + "/";
        for (const std::string &n : names) files.push_back(prefix + n);
        if (files.empty()) throw ToolError(path + ": the directory holds no .png, .tif or .tiff slices");
    } else {
        long first = 0;
        if (!exists(expand_slice_pattern(path, 0))) first = 1;
        for (long i = first; exists(expand_slice_pattern(path, i)); ++i) {
            if (files.size() > HSO_MAX_DIM) break;  // reported below
            files.push_back(expand_slice_pattern(path, i));
        }
        if (files.empty())
            throw ToolError("slice pattern '" + path + "': neither " + expand_slice_pattern(path, 0) + " nor " +
                            expand_slice_pattern(path, 1) + " exists");
    }
    if (files.size() > HSO_MAX_DIM)
        throw ToolError(path + ": " + std::to_string(files.size()) + " slices, more than " + std::to_string(HSO_MAX_DIM));
    // Every slice must be a regular file: a FIFO or a device would hang the image reader, and
    // skipping it would lose a slice without a word.
    for (const std::string &f : files) check_regular_file(f);
    return files;
}

}  // namespace hso_tools
