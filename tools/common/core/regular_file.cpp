#include "common/core/regular_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "common/core/tool_error.h"

namespace hso_tools {

const char *file_kind(unsigned mode) {
    if (S_ISREG(mode)) return "a regular file";
    if (S_ISDIR(mode)) return "a directory";
    if (S_ISFIFO(mode)) return "a FIFO";
    if (S_ISCHR(mode)) return "a character device";
    if (S_ISBLK(mode)) return "a block device";
    if (S_ISSOCK(mode)) return "a socket";
    return "an unknown kind of file";
}

namespace {

std::string not_regular(const std::string &path, unsigned mode) {
    return path + ": not a regular file (" + file_kind(mode) + ")";
}

}  // namespace

RegularFile open_regular_file(const std::string &path) {
    // O_NONBLOCK: opening a FIFO would otherwise wait for a writer, forever; on a regular file
    // it changes nothing.
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) throw ToolError(path + ": cannot open (" + std::strerror(errno) + ")");
    struct stat st;
    if (fstat(fd, &st) != 0) {
        const int e = errno;
        ::close(fd);
        throw ToolError(path + ": cannot open (" + std::strerror(e) + ")");
    }
    if (!S_ISREG(st.st_mode)) {
        ::close(fd);
        throw ToolError(not_regular(path, st.st_mode));
    }
    RegularFile r;
    r.file.reset(fdopen(fd, "rb"));
    if (!r.file) {
        ::close(fd);
        throw ToolError(path + ": cannot open (out of memory for a stream)");
    }
    r.size = uint64_t(st.st_size);
    return r;
}

uint64_t check_regular_file(const std::string &path) {
    struct stat st;
    if (stat(path.c_str(), &st) != 0)
        throw ToolError(path + ": cannot open (" + std::strerror(errno) + ")");
    if (!S_ISREG(st.st_mode)) throw ToolError(not_regular(path, st.st_mode));
    return uint64_t(st.st_size);
}

uint64_t volume_bytes_cap() {
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    if (pages <= 0 || page <= 0) return kMaxVolumeBytes;
    const uint64_t physical = uint64_t(pages) * uint64_t(page);
    return physical < kMaxVolumeBytes ? physical : kMaxVolumeBytes;
}

void check_volume_bytes(const std::string &path, uint64_t bytes) {
    const uint64_t cap = volume_bytes_cap();
    if (bytes > cap)
        throw ToolError(path + ": the voxels need " + std::to_string(bytes) +
                        " bytes, more than the " + std::to_string(cap) +
                        " a volume may take (the smaller of 32 GiB and this machine's memory)");
}

}  // namespace hso_tools
