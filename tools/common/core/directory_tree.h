// The regular files under a directory, its subdirectories searched too: how a DICOM study
// folder (series in folders of their own, a DICOMDIR tree) is read. Bounded, so a path that
// names a home directory ends with a message instead of a walk through everything.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

namespace hso_tools {

constexpr int kMaxDirectoryDepth = 8;            // levels below the directory given
constexpr size_t kMaxDirectoryEntries = 200000;  // entries looked at, all levels together

// Calls visit(path) for each regular file under dir (following symbolic links, each directory
// once), in path order, files of a directory before its subdirectories, until visit returns
// false. Names starting with '.' are skipped. Returns how many entries were neither regular
// files nor searched directories (sockets, FIFOs, dangling links, directories past the depth),
// and one of them in *example. Throws ToolError if dir cannot be listed or holds more than
// kMaxDirectoryEntries entries.
size_t walk_directory(const std::string &dir, const std::function<bool(const std::string &path)> &visit,
                      std::string *example = nullptr);

}  // namespace hso_tools
