#include "common/core/dicom_child.h"

#include <dlfcn.h>
#include <fcntl.h>
#include <limits.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "common/core/tool_error.h"

extern char **environ;

namespace hso_tools {

namespace {

const char kReaderName[] = "hso-dicom-reader";

// The isolation of GDCM (see dicom_child.h): hso-dicom-reader tells the tool over this pipe
// which file GDCM is about to parse, its progress, and the volume or the error at the end.
// Each message is a kind byte, a uint64 length and that many bytes:
//   F file   GDCM starts parsing it      D        GDCM is done with it
//   P double progress fraction           H        type, dims, spacing
//   N name   T note                      V        the voxels (the last message of a volume)
//   O 12 doubles: direction, origin      S        the orientation's source (after O)
//   U text   a UsageError                E text   a ToolError (or another exception)
int g_report_fd = -1;

void write_all(int fd, const void *data, size_t n) {
    const char *p = static_cast<const char *>(data);
    while (n > 0) {
        const ssize_t w = ::write(fd, p, n);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) ::_exit(3);  // the tool is gone
        p += w;
        n -= size_t(w);
    }
}

void send(char kind, const void *data, uint64_t n) {
    write_all(g_report_fd, &kind, 1);
    write_all(g_report_fd, &n, sizeof n);
    if (n) write_all(g_report_fd, data, size_t(n));
}

void send_text(char kind, const std::string &s) { send(kind, s.data(), s.size()); }

void child_progress(double fraction, void *) {
    if (g_report_fd >= 0) send('P', &fraction, sizeof fraction);
}

// The volume as the helper sends it: fixed fields, then name, notes and voxels.
void send_volume(const VolumeFile &v) {
    struct {
        int32_t type;
        uint32_t dims[3];
        float spacing[3];
    } head{int32_t(v.type), {v.dims[0], v.dims[1], v.dims[2]}, {v.spacing[0], v.spacing[1], v.spacing[2]}};
    send('H', &head, sizeof head);
    if (v.orientation.given) {
        double o[12];
        for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c) o[3 * r + c] = v.orientation.direction[r][c];
            o[9 + r] = v.orientation.origin[r];
        }
        send('O', o, sizeof o);
        send_text('S', v.orientation.source);
    }
    send_text('N', v.name);
    for (const std::string &n : v.notes) send_text('T', n);
    send('V', v.storage.data(), uint64_t(v.storage.size()) * 2);
}

bool read_all(int fd, void *data, size_t n) {
    char *p = static_cast<char *>(data);
    while (n > 0) {
        const ssize_t r = ::read(fd, p, n);
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) return false;
        p += r;
        n -= size_t(r);
    }
    return true;
}

bool executable(const std::string &file) { return ::access(file.c_str(), X_OK) == 0; }

std::string beside(const std::string &file) {
    const size_t slash = file.rfind('/');
    return file.substr(0, slash == std::string::npos ? 0 : slash + 1) + kReaderName;
}

// Where hso-dicom-reader is: next to the running executable (the installed tools and the build
// tree's tools/ both have it there), else next to the shared library holding this code
// (libhso_io.so in the Python package, which carries the helper beside it), else
// $HSO_DICOM_READER (set by CTest for the test executables, which are built in tests/), else
// the install bin directory this was configured for (a tool copied elsewhere).
std::string find_reader(const std::string &volume) {
    std::string self = "the running program";
    char buf[PATH_MAX];
    const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n > 0) {
        self.assign(buf, size_t(n));
        if (executable(beside(self))) return beside(self);
    }
    Dl_info where_this_is{};
    if (::dladdr(reinterpret_cast<void *>(&find_reader), &where_this_is) && where_this_is.dli_fname &&
        std::strchr(where_this_is.dli_fname, '/') && executable(beside(where_this_is.dli_fname)))
        return beside(where_this_is.dli_fname);
    if (const char *env = std::getenv("HSO_DICOM_READER")) {
        if (*env && executable(env)) return env;
        if (*env) {
            const std::string why = std::strerror(errno);
            throw ToolError(volume + ": HSO_DICOM_READER=" + env + " is not an executable file (" + why +
                            "); it should name hso-dicom-reader");
        }
    }
    std::string where = "next to " + self;
#ifdef HSO_DICOM_READER_INSTALL_DIR
    const std::string installed = std::string(HSO_DICOM_READER_INSTALL_DIR) + "/" + kReaderName;
    if (executable(installed)) return installed;
    where += " or in " HSO_DICOM_READER_INSTALL_DIR;
#endif
    throw ToolError(volume + ": cannot find " + kReaderName + " (the DICOM reader's helper) " + where +
                    "; reinstall hso (or set HSO_DICOM_READER to its path)");
}

// A pipe end at fd 3 or above, so that posix_spawn's dup2 onto stdout never meets the same fd
// (dup2 of an fd onto itself would leave close-on-exec set) when the tool runs with 0-2 closed.
int above_stdio(int fd) {
    if (fd > 2) return fd;
    const int moved = ::fcntl(fd, F_DUPFD_CLOEXEC, 3);
    const int saved = errno;
    ::close(fd);
    errno = saved;
    return moved;
}

// The helper while it runs: killed and reaped if the tool leaves early (an exception from the
// progress callback, an allocation failure), so it neither blocks on a full pipe nor stays a
// zombie.
struct Helper {
    pid_t pid = -1;
    int fd = -1;
    ~Helper() {
        if (fd >= 0) ::close(fd);
        if (pid > 0) {
            ::kill(pid, SIGKILL);
            wait();
        }
    }
    int wait() {
        int status = 0;
        while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
        }
        pid = -1;
        return status;
    }
};

std::string float_text(float f) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%a", double(f));  // hexadecimal: exact both ways
    return buf;
}

}  // namespace

GdcmSection::GdcmSection(const std::string &file) {
    if (g_report_fd >= 0) send_text('F', file);
}

GdcmSection::~GdcmSection() {
    if (g_report_fd >= 0) send('D', nullptr, 0);
}

VolumeFile load_in_child(const std::string &path, const VolumeOverrides &ov, void (*progress)(double, void *),
                         void *user) {
    const std::string reader = find_reader(path);
    std::vector<std::string> args{reader};
    if (progress) args.push_back("--progress");
    if (!ov.series.empty()) args.insert(args.end(), {"--series", ov.series});
    if (ov.has_dims)
        args.insert(args.end(), {"--dims", std::to_string(ov.dims[0]), std::to_string(ov.dims[1]),
                                 std::to_string(ov.dims[2])});
    if (ov.has_type) args.insert(args.end(), {"--type", voxel_type_name(ov.type)});
    if (ov.max_voxels != kDefaultMaxVoxels) args.insert(args.end(), {"--max-voxels", std::to_string(ov.max_voxels)});
    if (ov.has_spacing)
        args.insert(args.end(), {"--spacing", float_text(ov.spacing[0]), float_text(ov.spacing[1]),
                                 float_text(ov.spacing[2])});
    args.insert(args.end(), {"--", path});
    std::vector<char *> argv;
    for (std::string &a : args) argv.push_back(&a[0]);
    argv.push_back(nullptr);

    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw ToolError(path + ": cannot create a pipe (" + std::strerror(errno) + ")");
    fds[0] = above_stdio(fds[0]);
    fds[1] = above_stdio(fds[1]);
    if (fds[0] < 0 || fds[1] < 0) {
        const int e = errno;
        for (int fd : fds)
            if (fd >= 0) ::close(fd);
        throw ToolError(path + ": cannot create a pipe (" + std::strerror(e) + ")");
    }

    // The helper's stdout is the pipe; its stdin and stderr are /dev/null (GDCM's assertion
    // text would only confuse; the tool says what happened). Every other descriptor is
    // close-on-exec (the pipe) or closed here, so nothing of the tool's leaks into it.
    posix_spawn_file_actions_t actions;
    posix_spawnattr_t attr;
    if (const int e = posix_spawn_file_actions_init(&actions)) {
        ::close(fds[0]), ::close(fds[1]);
        throw ToolError(path + ": cannot start the DICOM reader (" + std::strerror(e) + ")");
    }
    if (const int e = posix_spawnattr_init(&attr)) {
        posix_spawn_file_actions_destroy(&actions);
        ::close(fds[0]), ::close(fds[1]);
        throw ToolError(path + ": cannot start the DICOM reader (" + std::strerror(e) + ")");
    }
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 34))
    posix_spawn_file_actions_addclosefrom_np(&actions, 3);
#endif
    // Default dispositions and no blocked signals: a crash must end the helper, whatever the
    // tool (or a test framework) ignores or blocks.
    sigset_t all, none;
    sigfillset(&all);
    sigemptyset(&none);
    posix_spawnattr_setsigdefault(&attr, &all);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
    // (No fflush first, as a fork needed: exec does not copy stdio buffers.)
    Helper h;
    const int err = ::posix_spawn(&h.pid, reader.c_str(), &actions, &attr, argv.data(), environ);
    posix_spawnattr_destroy(&attr);
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[1]);
    if (err != 0) {
        h.pid = -1;
        ::close(fds[0]);
        throw ToolError(path + ": cannot start the DICOM reader " + reader + " (" + std::strerror(err) + ")");
    }
    h.fd = fds[0];

    VolumeFile v;
    v.path = path;
    v.format = "dicom";
    std::string last_file, error;
    bool in_gdcm = false;
    char error_kind = 0;
    bool complete = false;
    for (;;) {
        char kind;
        uint64_t n;
        if (!read_all(h.fd, &kind, 1) || !read_all(h.fd, &n, sizeof n)) break;
        if (kind == 'V') {
            if (n % 2 || n > v.voxel_count() * v.voxel_bytes() + 1) break;  // after H: the type is known
            v.storage.resize(size_t(n / 2));
            if (!read_all(h.fd, v.storage.data(), size_t(n))) break;
            complete = true;
            continue;
        }
        if (n > (1u << 20)) break;
        std::string payload(size_t(n), '\0');
        if (n && !read_all(h.fd, &payload[0], size_t(n))) break;
        if (kind == 'F') last_file = payload, in_gdcm = true;
        else if (kind == 'D') in_gdcm = false;
        else if (kind == 'P' && n == sizeof(double) && progress) {
            double fraction;
            std::memcpy(&fraction, payload.data(), sizeof fraction);
            progress(fraction, user);  // if it throws, h kills and reaps the helper
        } else if (kind == 'H' && n == sizeof(int32_t) + 3 * sizeof(uint32_t) + 3 * sizeof(float)) {
            int32_t type;
            std::memcpy(&type, payload.data(), 4);
            std::memcpy(v.dims, payload.data() + 4, 12);
            std::memcpy(v.spacing, payload.data() + 16, 12);
            v.type = hso_voxel_type(type);
        } else if (kind == 'O' && n == 12 * sizeof(double)) {
            double o[12];
            std::memcpy(o, payload.data(), sizeof o);
            v.orientation.given = true;
            for (int r = 0; r < 3; ++r) {
                for (int c = 0; c < 3; ++c) v.orientation.direction[r][c] = o[3 * r + c];
                v.orientation.origin[r] = o[9 + r];
            }
        } else if (kind == 'S') v.orientation.source = payload;
        else if (kind == 'N') v.name = payload;
        else if (kind == 'T') v.notes.push_back(payload);
        else if (kind == 'U' || kind == 'E') error_kind = kind, error = payload;
    }
    // Closed first: a helper still writing (a stream cut short above) gets EPIPE and ends.
    ::close(h.fd);
    h.fd = -1;
    const int status = h.wait();
    if (error_kind == 'U') throw UsageError(error);
    if (error_kind == 'E') throw ToolError(error);
    if (complete && WIFEXITED(status) && WEXITSTATUS(status) == 0) return v;
    // 127 before any message: the dynamic loader could not start it.
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127 && last_file.empty())
        throw ToolError(path + ": the DICOM reader " + reader + " could not start (exit status 127: a shared "
                        "library it needs, GDCM's, is missing; apt-get install libgdcm3.0)");
    const std::string how = WIFSIGNALED(status) ? "crashed (signal " + std::to_string(WTERMSIG(status)) + ")"
                                                : "failed (exit status " + std::to_string(WEXITSTATUS(status)) + ")";
    if (!in_gdcm)
        throw ToolError(path + ": the DICOM reader " + how + " outside GDCM" +
                        (last_file.empty() ? "" : " (after reading " + last_file + ")") +
                        ": a bug in hso, please report it");
    throw ToolError((last_file.empty() ? path : last_file) + ": GDCM " + how +
                    " while reading this file: it is damaged, or uses something GDCM cannot parse");
}

int serve_isolated_read(IsolatedLoader loader, int argc, char **argv) {
    // A crash must end the helper with its signal (which the tool reports), not run a
    // sanitizer's or anyone's handler first.
    for (int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL}) std::signal(sig, SIG_DFL);
    const char *usage =
        "usage: hso-dicom-reader [--progress] [--series S] [--dims X Y Z] [--type T] [--spacing X Y Z] [--max-voxels N] -- PATH\n"
        "  (run by hso-render, hso-info and hso-view to read DICOM with GDCM in a process of its own;\n"
        "  it writes a binary stream to its standard output)\n";
    if (::isatty(1)) {
        std::fputs(usage, stderr);
        return 2;
    }
    VolumeOverrides ov;
    bool want_progress = false;
    std::string path;
    bool have_path = false;
    try {
        for (int i = 1; i < argc; ++i) {
            const std::string a = argv[i];
            auto need = [&](int k) {
                if (i + k >= argc) throw UsageError(a + " needs " + std::to_string(k) + " value(s)");
            };
            if (a == "--progress") want_progress = true;
            else if (a == "--series") need(1), ov.series = argv[++i];
            else if (a == "--dims") {
                need(3);
                ov.has_dims = true;
                for (int k = 0; k < 3; ++k) ov.dims[k] = uint32_t(std::strtoul(argv[++i], nullptr, 10));
            } else if (a == "--type") need(1), ov.has_type = true, ov.type = parse_voxel_type(argv[++i]);
            else if (a == "--max-voxels") need(1), ov.max_voxels = std::strtoull(argv[++i], nullptr, 10);
            else if (a == "--spacing") {
                need(3);
                ov.has_spacing = true;
                for (int k = 0; k < 3; ++k) ov.spacing[k] = std::strtof(argv[++i], nullptr);
            } else if (a == "--" && i + 2 == argc) path = argv[++i], have_path = true;
            else throw UsageError("unexpected argument '" + a + "'");
        }
        if (!have_path) throw UsageError("no -- PATH");
    } catch (const std::exception &e) {
        std::fprintf(stderr, "hso-dicom-reader: %s\n%s", e.what(), usage);
        return 2;
    }
    // The stream goes to a copy of stdout; stdout itself becomes /dev/null, so nothing printed
    // by a library can corrupt the stream.
    g_report_fd = ::fcntl(1, F_DUPFD_CLOEXEC, 3);
    if (g_report_fd < 0) return 3;
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (null >= 0) ::dup2(null, 1), ::close(null);
    try {
        send_volume(loader(path, ov, want_progress ? child_progress : nullptr, nullptr));
    } catch (const UsageError &e) {
        send_text('U', e.what());
    } catch (const std::exception &e) {
        send_text('E', e.what());
    }
    ::close(g_report_fd);
    // No atexit handlers or static destructors (GDCM's): the volume is sent, and a failure
    // after this point would turn a good read into an error.
    ::_exit(0);
}

}  // namespace hso_tools
