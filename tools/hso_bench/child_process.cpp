#include "child_process.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "common/core/tool_error.h"

extern char **environ;

namespace hso_bench {
namespace {

std::string read_all(int fd) {
    std::string s;
    char buf[65536];
    for (;;) {
        const ssize_t n = read(fd, buf, sizeof buf);
        if (n > 0) s.append(buf, size_t(n));
        else if (n == 0 || errno != EINTR) break;
    }
    return s;
}

}  // namespace

ProcessResult run_process(const std::vector<std::string> &argv) {
    if (argv.empty()) throw hso_tools::ToolError("run_process: no program");
    // Standard error goes to a file rather than a second pipe, so reading one pipe to its end
    // cannot deadlock against a child blocked writing the other.
    char err_path[] = "/tmp/hso-bench-stderr-XXXXXX";
    const int err_fd = mkstemp(err_path);
    if (err_fd < 0) throw hso_tools::ToolError(std::string("cannot create a temporary file: ") + std::strerror(errno));
    unlink(err_path);
    int out_pipe[2];
    if (pipe(out_pipe) != 0) {
        close(err_fd);
        throw hso_tools::ToolError(std::string("pipe: ") + std::strerror(errno));
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, out_pipe[1], 1);
    posix_spawn_file_actions_adddup2(&actions, err_fd, 2);
    posix_spawn_file_actions_addclose(&actions, out_pipe[0]);
    std::vector<char *> args;
    for (const std::string &a : argv) args.push_back(const_cast<char *>(a.c_str()));
    args.push_back(nullptr);
    pid_t pid = 0;
    const int spawned = posix_spawn(&pid, argv[0].c_str(), &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    close(out_pipe[1]);
    if (spawned != 0) {
        close(out_pipe[0]);
        close(err_fd);
        throw hso_tools::ToolError("cannot run " + argv[0] + ": " + std::strerror(spawned));
    }
    ProcessResult r;
    r.out = read_all(out_pipe[0]);
    close(out_pipe[0]);
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    lseek(err_fd, 0, SEEK_SET);
    r.err = read_all(err_fd);
    close(err_fd);
    return r;
}

std::string executable_directory() {
    std::error_code ec;
    const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
    return ec ? std::string() : self.parent_path().string();
}

}  // namespace hso_bench
