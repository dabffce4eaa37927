#include "common/core/replace_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>

#include "common/core/tool_error.h"

namespace hso_tools {

namespace {

// "dir/out.png" -> "dir", "out.png" -> ".", "/out.png" -> "/".
std::string directory_of(const std::string &path) {
    const size_t slash = path.find_last_of('/');
    if (slash == std::string::npos) return ".";
    return slash == 0 ? "/" : path.substr(0, slash);
}

std::string why(int error) { return std::strerror(error); }

// 64 bits from the kernel's random source: the temporary's name cannot be guessed in advance
// (O_EXCL makes a planted name harmless anyway; unguessable names make it not even a nuisance).
std::string random_suffix() {
    uint64_t r = 0;
    if (getrandom(&r, sizeof r, 0) != ssize_t(sizeof r)) {
        std::random_device device;
        r = (uint64_t(device()) << 32) ^ device();
    }
    char text[24];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(r));
    return text;
}

// The temporary: open until closed, removed on destruction unless it was renamed into place.
struct Temporary {
    std::string path;
    int fd = -1;
    Temporary() = default;
    Temporary(const Temporary &) = delete;
    Temporary &operator=(const Temporary &) = delete;
    ~Temporary() {
        if (fd >= 0) ::close(fd);
        if (!path.empty()) ::unlink(path.c_str());
    }
};

// DIR/.NAME.hso-RANDOM.tmp, mode 0666 less the umask (as any new file: mkstemp's 0600 would
// leave the image unreadable to others). O_EXCL fails on anything already there, so a planted
// file or link is never opened; O_NOFOLLOW says the same for links in so many words.
void create_temporary(const std::string &path, const char *what, Temporary *t) {
    const size_t slash = path.find_last_of('/');
    const std::string prefix = slash == std::string::npos ? "" : path.substr(0, slash + 1);
    // At most 100 bytes of the name, so the temporary's name stays within NAME_MAX (255).
    const std::string base = path.substr(slash == std::string::npos ? 0 : slash + 1, 100);
    for (int attempt = 0; attempt < 32; ++attempt) {
        const std::string name = prefix + "." + base + ".hso-" + random_suffix() + ".tmp";
        const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
        if (fd >= 0) {
            t->path = name;
            t->fd = fd;
            return;
        }
        if (errno == EINTR || errno == EEXIST) continue;
        throw ToolError(path + ": cannot write " + what + " (cannot create a file in " + directory_of(path) + ": " +
                        why(errno) + ")");
    }
    throw ToolError(path + ": cannot write " + what + " (no free temporary name in " + directory_of(path) + ")");
}

// Under RLIMIT_FSIZE (ulimit -f) a write past the limit raises SIGXFSZ, whose default action
// kills the process: no message, and the temporary left behind. Ignored, the write fails with
// EFBIG instead, which replace_file reports and cleans up after. It is ignored only while
// replace_file's own checked writes run: the tools do not check every other write (stdout),
// and for those being killed is still better than a silent short write.
class IgnoreFileSizeSignal {
   public:
    IgnoreFileSizeSignal() {
        struct sigaction ignore {};
        ignore.sa_handler = SIG_IGN;
        sigemptyset(&ignore.sa_mask);
        restore_ = sigaction(SIGXFSZ, &ignore, &old_) == 0;
    }
    ~IgnoreFileSizeSignal() {
        if (restore_) sigaction(SIGXFSZ, &old_, nullptr);
    }
    IgnoreFileSizeSignal(const IgnoreFileSizeSignal &) = delete;
    IgnoreFileSizeSignal &operator=(const IgnoreFileSizeSignal &) = delete;

   private:
    struct sigaction old_ {};
    bool restore_ = false;
};

void write_all(int fd, const unsigned char *p, size_t left, const std::string &path, const char *what) {
    while (left > 0) {
        const ssize_t n = ::write(fd, p, std::min(left, size_t(1) << 30));
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) throw ToolError(path + ": cannot write " + what + " (" + (n < 0 ? why(errno) : "nothing written") + ")");
        p += n;
        left -= size_t(n);
    }
}

}  // namespace

void check_not_directory(const std::string &path, const char *what) {
    // lstat: a symlink to a directory is no obstacle, since rename replaces the link itself.
    struct stat st {};
    if (::lstat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
        throw ToolError(path + ": cannot move the finished " + what + " there: it is a directory");
}

void check_replaceable(const std::string &path, const char *what) {
    check_not_directory(path, what);
    Temporary t;
    create_temporary(path, what, &t);
}

void replace_file(const std::string &path, const void *data, size_t size, const char *what) {
    const IgnoreFileSizeSignal no_kill;
    Temporary t;
    create_temporary(path, what, &t);
    write_all(t.fd, static_cast<const unsigned char *>(data), size, path, what);
    // fsync before the rename: otherwise a crash can leave the new name on empty or partial data.
    if (::fsync(t.fd) != 0) throw ToolError(path + ": cannot write " + what + " (fsync: " + why(errno) + ")");
    const int fd = t.fd;
    t.fd = -1;  // closed below whatever close returns: retrying a failed close is never right
    if (::close(fd) != 0) throw ToolError(path + ": cannot write " + what + " (close: " + why(errno) + ")");
    if (std::rename(t.path.c_str(), path.c_str()) != 0)
        throw ToolError(path + ": cannot move the finished " + what + " into place (" + why(errno) + ")");
    t.path.clear();  // it is the target now
    // The rename itself lasts only once the directory is synced. File systems that cannot sync
    // a directory say EINVAL; that is no failure of this write.
    const int dir = ::open(directory_of(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir < 0) return;  // the image is in place; nothing to sync through
    const int synced = ::fsync(dir), error = errno;
    ::close(dir);
    if (synced != 0 && error != EINVAL)
        throw ToolError(path + ": the " + what + " is in place, but its directory could not be synced (" + why(error) + ")");
}

}  // namespace hso_tools
