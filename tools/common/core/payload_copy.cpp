#include "common/core/payload_copy.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <sys/vfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "common/core/byte_size.h"
#include "common/core/tool_error.h"

namespace hso_tools {

namespace {

constexpr long kTmpfsMagic = 0x01021994, kRamfsMagic = 0x858458f6;

std::string errno_text(int e) { return std::strerror(e); }

// The descriptor's own path when /proc shows it (Linux), else "" (then the name must stay).
std::string descriptor_path(int fd) {
    const std::string path = "/proc/self/fd/" + std::to_string(fd);
    struct stat by_path, by_fd;
    if (stat(path.c_str(), &by_path) != 0 || fstat(fd, &by_fd) != 0) return "";
    return by_path.st_ino == by_fd.st_ino && by_path.st_dev == by_fd.st_dev ? path : "";
}

}  // namespace

std::string default_temporary_directory() {
    const char *dir = std::getenv("TMPDIR");
    return dir && *dir ? dir : "/tmp";
}

DirectoryRoom directory_room(const std::string &dir) {
    struct stat st;
    if (stat(dir.c_str(), &st) != 0) throw ToolError(dir + ": cannot use it for a temporary file (" + errno_text(errno) + ")");
    if (!S_ISDIR(st.st_mode)) throw ToolError(dir + ": not a directory (a temporary file needs one)");
    struct statvfs vfs;
    if (statvfs(dir.c_str(), &vfs) != 0)
        throw ToolError(dir + ": cannot tell its free space (" + errno_text(errno) + ")");
    DirectoryRoom room;
    room.free_bytes = uint64_t(vfs.f_bavail) * uint64_t(vfs.f_frsize);
    struct statfs fs;
    if (statfs(dir.c_str(), &fs) == 0) room.in_memory = long(fs.f_type) == kTmpfsMagic || long(fs.f_type) == kRamfsMagic;
    return room;
}

void check_room(const std::string &dir, const DirectoryRoom &room, uint64_t bytes, const std::string &what) {
    const uint64_t reserve = bytes / 64 > (uint64_t(64) << 20) ? bytes / 64 : uint64_t(64) << 20;
    if (room.free_bytes >= bytes && room.free_bytes - bytes >= reserve) return;
    throw ToolError(what + " needs " + byte_size_text(bytes) + " of temporary disk in " + dir + " (plus " +
                    byte_size_text(reserve) + " kept free), which has " + byte_size_text(room.free_bytes) +
                    " free; give --temp-dir DIR on a disk with room, or decompress the file first (gzip -dk)");
}

PayloadCopy::PayloadCopy(const std::string &dir, uint64_t bytes, const std::string &what, bool shared)
    : dir_(dir), bytes_(bytes) {
    const DirectoryRoom room = directory_room(dir);
    check_room(dir, room, bytes, what);
    in_memory_ = room.in_memory;
    std::vector<char> name(dir.begin(), dir.end());
    const std::string tail = "/hso-decoded-XXXXXX";
    name.insert(name.end(), tail.begin(), tail.end());
    name.push_back('\0');
    fd_ = mkstemp(name.data());
    if (fd_ < 0) throw ToolError(dir + ": cannot create a temporary file (" + errno_text(errno) + ")");
    name_ = name.data();
    (void)fcntl(fd_, F_SETFD, FD_CLOEXEC);
    if (bytes > 0) {
        const int rc = posix_fallocate(fd_, 0, off_t(bytes));
        if (rc != 0 && rc != EOPNOTSUPP && rc != EINVAL) {
            const std::string why = errno_text(rc);
            remove_name();
            close(fd_);
            fd_ = -1;
            throw ToolError(what + ": cannot reserve " + byte_size_text(bytes) + " of temporary disk in " + dir + " (" +
                            why + "); give --temp-dir DIR on a disk with room");
        }
    }
    if (!shared && !descriptor_path(fd_).empty()) remove_name();
}

PayloadCopy::~PayloadCopy() {
    remove_name();
    if (fd_ >= 0) close(fd_);
}

void PayloadCopy::append(const unsigned char *data, uint64_t n) {
    if (written_ + n > bytes_) throw ToolError(dir_ + ": internal error: more written to a temporary file than reserved");
    while (n > 0) {
        const ssize_t w = pwrite(fd_, data, size_t(n), off_t(written_));
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0)
            throw ToolError(dir_ + ": cannot write the temporary file (" + errno_text(w < 0 ? errno : ENOSPC) + ")");
        data += w;
        n -= uint64_t(w);
        written_ += uint64_t(w);
    }
}

void PayloadCopy::finish() {
    if (written_ != bytes_)
        throw ToolError(dir_ + ": internal error: the temporary file holds " + std::to_string(written_) + " of " +
                        std::to_string(bytes_) + " bytes");
}

std::string PayloadCopy::read_path() const {
    const std::string path = descriptor_path(fd_);
    return path.empty() ? name_ : path;
}

void PayloadCopy::remove_name() {
    if (!name_.empty()) unlink(name_.c_str());
    name_.clear();
}

PayloadCopyReader::PayloadCopyReader(const std::string &name) : name_(name) {
    fd_ = open(name.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) throw ToolError(name + ": cannot open the shared temporary file (" + errno_text(errno) + ")");
}

PayloadCopyReader::~PayloadCopyReader() {
    if (fd_ >= 0) close(fd_);
}

std::string PayloadCopyReader::read_path() const {
    const std::string path = descriptor_path(fd_);
    return path.empty() ? name_ : path;
}

}  // namespace hso_tools
