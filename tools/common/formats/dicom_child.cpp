#include "dicom_child.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>

#include "../tool_error.h"

namespace hso_tools {

namespace {

// The isolation of GDCM (see dicom_child.h): the reading child tells its parent over this pipe
// which file GDCM is about to parse, its progress, and the volume or the error at the end.
int g_report_fd = -1;

void write_all(int fd, const void *data, size_t n) {
    const char *p = static_cast<const char *>(data);
    while (n > 0) {
        const ssize_t w = ::write(fd, p, n);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) ::_exit(3);  // the parent is gone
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

// The volume as the child sends it: fixed fields, then name, notes and voxels.
void send_volume(const VolumeFile &v) {
    struct {
        int32_t type;
        uint32_t dims[3];
        float spacing[3];
    } head{int32_t(v.type), {v.dims[0], v.dims[1], v.dims[2]}, {v.spacing[0], v.spacing[1], v.spacing[2]}};
    send('H', &head, sizeof head);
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

}  // namespace

GdcmSection::GdcmSection(const std::string &file) {
    if (g_report_fd >= 0) send_text('F', file);
}

GdcmSection::~GdcmSection() {
    if (g_report_fd >= 0) send('D', nullptr, 0);
}

VolumeFile load_in_child(IsolatedLoader loader, const std::string &path, const VolumeOverrides &ov,
                         void (*progress)(double, void *), void *user) {
    // Debian's GDCM is built with assertions on, and it asserts (aborts the whole program) on
    // many damaged files instead of reporting them. So GDCM runs in a child process: a damaged
    // file kills the child, and the parent turns that into a message naming the file.
    int fds[2];
    if (::pipe(fds) != 0) throw ToolError(path + ": cannot create a pipe (" + std::strerror(errno) + ")");
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid < 0) {
        ::close(fds[0]);
        ::close(fds[1]);
        throw ToolError(path + ": cannot fork the DICOM reader (" + std::strerror(errno) + ")");
    }
    if (pid == 0) {
        ::close(fds[0]);
        g_report_fd = fds[1];
        // A crash must end the child, not run the parent's handlers (a test framework's, say).
        for (int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL}) std::signal(sig, SIG_DFL);
        // GDCM's assertion text would only confuse; the parent says what happened.
        const int null = ::open("/dev/null", O_WRONLY);
        if (null >= 0) ::dup2(null, 2);
        try {
            send_volume(loader(path, ov, progress ? child_progress : nullptr, nullptr));
        } catch (const UsageError &e) {
            send_text('U', e.what());
        } catch (const std::exception &e) {
            send_text('E', e.what());
        }
        ::close(fds[1]);
        ::_exit(0);  // no atexit handlers, no destructors of the parent's objects
    }
    ::close(fds[1]);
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
        if (!read_all(fds[0], &kind, 1) || !read_all(fds[0], &n, sizeof n)) break;
        if (kind == 'V') {
            if (n % 2 || n / 2 > v.voxel_count() + 1) break;
            v.storage.resize(size_t(n / 2));
            if (!read_all(fds[0], v.storage.data(), size_t(n))) break;
            complete = true;
            continue;
        }
        if (n > (1u << 20)) break;
        std::string payload(size_t(n), '\0');
        if (n && !read_all(fds[0], &payload[0], size_t(n))) break;
        if (kind == 'F') last_file = payload, in_gdcm = true;
        else if (kind == 'D') in_gdcm = false;
        else if (kind == 'P' && n == sizeof(double) && progress) {
            double fraction;
            std::memcpy(&fraction, payload.data(), sizeof fraction);
            try {
                progress(fraction, user);
            } catch (...) {
                // The child would block on a full pipe forever: end it before passing this on.
                ::close(fds[0]);
                ::kill(pid, SIGKILL);
                while (::waitpid(pid, nullptr, 0) < 0 && errno == EINTR) {
                }
                throw;
            }
        } else if (kind == 'H' && n == sizeof(int32_t) + 3 * sizeof(uint32_t) + 3 * sizeof(float)) {
            int32_t type;
            std::memcpy(&type, payload.data(), 4);
            std::memcpy(v.dims, payload.data() + 4, 12);
            std::memcpy(v.spacing, payload.data() + 16, 12);
            v.type = hso_voxel_type(type);
        } else if (kind == 'N') v.name = payload;
        else if (kind == 'T') v.notes.push_back(payload);
        else if (kind == 'U' || kind == 'E') error_kind = kind, error = payload;
    }
    ::close(fds[0]);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (error_kind == 'U') throw UsageError(error);
    if (error_kind == 'E') throw ToolError(error);
    if (complete && WIFEXITED(status) && WEXITSTATUS(status) == 0) return v;
    const std::string how = WIFSIGNALED(status) ? "crashed (signal " + std::to_string(WTERMSIG(status)) + ")"
                                                : "failed (exit status " + std::to_string(WEXITSTATUS(status)) + ")";
    if (!in_gdcm)
        throw ToolError(path + ": the DICOM reader " + how + " outside GDCM" +
                        (last_file.empty() ? "" : " (after reading " + last_file + ")") +
                        ": a bug in hso, please report it");
    throw ToolError((last_file.empty() ? path : last_file) + ": GDCM " + how +
                    " while reading this file: it is damaged, or uses something GDCM cannot parse");
}

}  // namespace hso_tools
