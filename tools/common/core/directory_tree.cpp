#include "common/core/directory_tree.h"

#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <set>
#include <utility>
#include <vector>

#include "common/core/tool_error.h"

namespace hso_tools {

namespace {

struct Walk {
    const std::function<bool(const std::string &)> &visit;
    std::string *example;
    std::set<std::pair<dev_t, ino_t>> seen;  // directories already searched (links may loop)
    size_t entries = 0, skipped = 0;
    const std::string &top;

    void skip(const std::string &path) {
        if (skipped++ == 0 && example) *example = path.substr(top.size() + (top.back() == '/' ? 0 : 1));
    }

    // False once visit said stop.
    bool directory(const std::string &dir, int depth) {
        DIR *d = opendir(dir.c_str());
        if (!d) {
            if (depth == 0) throw ToolError(dir + ": cannot list the directory (" + std::strerror(errno) + ")");
            skip(dir);
            return true;
        }
        std::vector<std::string> names;
        while (const dirent *e = readdir(d)) {
            if (e->d_name[0] == '.') continue;
            if (++entries > kMaxDirectoryEntries) {
                closedir(d);
                throw ToolError(top + ": more than " + std::to_string(kMaxDirectoryEntries) +
                                " entries in it and its subdirectories; name the series' own folder");
            }
            names.push_back(e->d_name);
        }
        closedir(d);
        std::sort(names.begin(), names.end());  // listing order is arbitrary
        const std::string prefix = dir.back() == '/' ? dir : dir + "/";
        std::vector<std::string> subdirectories;
        for (const std::string &n : names) {
            const std::string path = prefix + n;
            struct stat st;
            if (stat(path.c_str(), &st) != 0) skip(path);
            else if (S_ISREG(st.st_mode)) {
                if (!visit(path)) return false;
            } else if (S_ISDIR(st.st_mode) && depth < kMaxDirectoryDepth && seen.insert({st.st_dev, st.st_ino}).second)
                subdirectories.push_back(path);
            else if (!S_ISDIR(st.st_mode) || depth >= kMaxDirectoryDepth)
                skip(path);
        }
        for (const std::string &sub : subdirectories)
            if (!directory(sub, depth + 1)) return false;
        return true;
    }
};

}  // namespace

size_t walk_directory(const std::string &dir, const std::function<bool(const std::string &path)> &visit,
                      std::string *example) {
    Walk w{visit, example, {}, 0, 0, dir};
    struct stat st;
    if (stat(dir.c_str(), &st) == 0) w.seen.insert({st.st_dev, st.st_ino});
    w.directory(dir, 0);
    return w.skipped;
}

}  // namespace hso_tools
