// Opening the files the tools read. Every reader goes through here, so none of them can be
// handed a FIFO (which blocks on open and then never ends), a device (/dev/zero is endless),
// a directory or a socket: the file is opened without blocking, its descriptor is checked to
// be a regular file, and the reader reads through that same descriptor (no window between the
// check and the use). The size caps the readers apply are collected in docs/FORMATS.md,
// "Limits".
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

namespace hso_tools {

struct FileCloser {
    void operator()(std::FILE *f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

struct RegularFile {
    File file;          // positioned at the start
    uint64_t size = 0;  // from fstat of the same descriptor
};

// Opens path for reading with O_RDONLY | O_NONBLOCK | O_CLOEXEC and fstat()s the descriptor.
// Throws ToolError "PATH: cannot open (...)" if it cannot be opened and "PATH: not a regular
// file (a FIFO)" (a directory, a character device, ...) if it is something else.
RegularFile open_regular_file(const std::string &path);

// The same check by name, for libraries that open files themselves (OpenImageIO): stat()
// follows symbolic links as open would. Returns the size. Only as good as the moment it runs.
uint64_t check_regular_file(const std::string &path);

// "a regular file", "a FIFO", "a directory", ... for a st_mode.
const char *file_kind(unsigned mode);

// The largest voxel payload a reader takes, in bytes as stored (after decompression): the
// smaller of kMaxVolumeBytes and the machine's physical memory. Checked before allocating.
constexpr uint64_t kMaxVolumeBytes = uint64_t(32) << 30;
uint64_t volume_bytes_cap();
// Throws ToolError naming `path` when `bytes` (what a header or name claims) exceed the cap.
void check_volume_bytes(const std::string &path, uint64_t bytes);

}  // namespace hso_tools
