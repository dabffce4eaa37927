// Replacing a file all or nothing. The new bytes go to a fresh temporary in the target's
// directory, created with O_CREAT|O_EXCL|O_NOFOLLOW under an unpredictable name (so nothing
// planted there, file or symlink, is followed or overwritten); every write, the fsync and the
// close are checked; only then is the temporary renamed over the target and the directory
// synced. On any failure the target is untouched, the temporary is gone and ToolError names
// the target (never the temporary).
//
// A target that is a symlink is replaced itself (rename replaces the link, not its target):
// the tools write the name they were given, and never write through a link into another file.
#pragma once

#include <cstddef>
#include <string>

namespace hso_tools {

// Throws ToolError naming path unless replace_file(path) could create its temporary (the
// directory exists and takes new files) and rename it there (path is not a directory). It
// creates and removes one temporary: the real test, where access() would not do (root passes
// it, and it cannot see a read-only file system or a name that is too long). `what` names the
// content in messages ("image").
void check_replaceable(const std::string &path, const char *what);

// Throws ToolError naming path if it is a directory (rename could not replace it).
void check_not_directory(const std::string &path, const char *what);

// Replaces path with size bytes of data as described above; throws ToolError on failure.
void replace_file(const std::string &path, const void *data, size_t size, const char *what);

}  // namespace hso_tools
