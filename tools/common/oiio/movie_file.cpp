#include "common/oiio/movie_file.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>
#include <vector>

#include "common/core/replace_file.h"
#include "common/core/tool_error.h"
#include "common/oiio/image_encode.h"

extern char **environ;

namespace hso_tools {

struct MovieWriter::Encoder {
    virtual ~Encoder() = default;
    virtual void add_frame(const void *rgba8) = 0;
    virtual std::vector<unsigned char> finish() = 0;  // the file's bytes
};

namespace {

// The executable `name` on $PATH, or "".
std::string find_in_path(const char *name) {
    const char *path = std::getenv("PATH");
    std::string dirs = path ? path : "/usr/bin:/bin";
    size_t start = 0;
    while (start <= dirs.size()) {
        size_t end = dirs.find(':', start);
        if (end == std::string::npos) end = dirs.size();
        const std::string dir = dirs.substr(start, end - start);
        const std::string file = (dir.empty() ? "." : dir) + "/" + name;
        struct stat st;
        if (::stat(file.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(file.c_str(), X_OK) == 0) return file;
        start = end + 1;
    }
    return "";
}

// An animated GIF through OpenImageIO's GIF writer (a palette per frame, dithered), in memory:
// one subimage per frame, FramesPerSecond giving each frame's delay.
class GifEncoder : public MovieWriter::Encoder {
   public:
    GifEncoder(const std::string &path, uint32_t width, uint32_t height, uint32_t fps)
        : path_(path), spec_(int(width), int(height), 4, OIIO::TypeDesc::UINT8), out_(OIIO::ImageOutput::create("movie.gif")) {
        if (!out_ || !out_->supports("ioproxy"))
            throw ToolError(path + ": this OpenImageIO cannot write animated GIFs to memory");
        spec_.alpha_channel = 3;
        const int rate[2] = {int(fps), 1};
        spec_.attribute("FramesPerSecond", OIIO::TypeRational, rate);
        void *proxy = &memory_;
        spec_.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
    }

    void add_frame(const void *rgba8) override {
        const bool first = frames_++ == 0;
        if (!out_->open("movie.gif", spec_, first ? OIIO::ImageOutput::Create : OIIO::ImageOutput::AppendSubimage) ||
            !out_->write_image(OIIO::TypeDesc::UINT8, rgba8))
            throw ToolError(path_ + ": cannot encode GIF frame " + std::to_string(frames_) + " (" + out_->geterror() + ")");
    }

    std::vector<unsigned char> finish() override {
        if (!out_->close() || memory_.buffer().empty())
            throw ToolError(path_ + ": cannot finish the GIF (" + out_->geterror() + ")");
        return std::move(memory_.buffer());
    }

   private:
    std::string path_;
    OIIO::ImageSpec spec_;
    OIIO::Filesystem::IOVecOutput memory_;
    std::unique_ptr<OIIO::ImageOutput> out_;
    uint32_t frames_ = 0;
};

void close_fd(int *fd) {
    if (*fd >= 0) ::close(*fd);
    *fd = -1;
}

// H.264 in MP4 by ffmpeg: raw RGBA frames into its stdin, a fragmented MP4 (which needs no seek,
// so it can go to a pipe) out of its stdout, read by a thread into memory; its messages go to a
// temporary file, quoted if it fails. Odd sizes are padded by one black row or column (4:2:0
// needs even ones).
class Mp4Encoder : public MovieWriter::Encoder {
   public:
    Mp4Encoder(const std::string &path, uint32_t width, uint32_t height, uint32_t fps)
        : path_(path), frame_bytes_(size_t(width) * height * 4) {
        const std::string ffmpeg = find_in_path("ffmpeg");
        if (ffmpeg.empty()) throw ToolError(no_ffmpeg(path));
        int in[2], out[2];
        if (::pipe2(in, O_CLOEXEC) != 0) throw ToolError(path + ": cannot create a pipe (" + std::strerror(errno) + ")");
        if (::pipe2(out, O_CLOEXEC) != 0) {
            ::close(in[0]), ::close(in[1]);
            throw ToolError(path + ": cannot create a pipe (" + std::strerror(errno) + ")");
        }
        to_ffmpeg_ = in[1];
        from_ffmpeg_ = out[0];
        std::FILE *log = std::tmpfile();
        log_ = log ? ::dup(::fileno(log)) : -1;
        if (log) std::fclose(log);
        const std::string size = std::to_string(width) + "x" + std::to_string(height), rate = std::to_string(fps);
        std::vector<std::string> args = {ffmpeg, "-nostdin", "-hide_banner", "-loglevel", "error", "-f", "rawvideo",
                                         "-pix_fmt", "rgba", "-s", size, "-r", rate, "-i", "pipe:0",
                                         "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt",
                                         "yuv420p", "-movflags", "frag_keyframe+empty_moov+default_base_moof",
                                         "-f", "mp4", "pipe:1"};
        std::vector<char *> argv;
        for (std::string &a : args) argv.push_back(&a[0]);
        argv.push_back(nullptr);
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_adddup2(&actions, in[0], 0);
        posix_spawn_file_actions_adddup2(&actions, out[1], 1);
        if (log_ >= 0) posix_spawn_file_actions_adddup2(&actions, log_, 2);
        // SIGPIPE is ignored here (below) and an ignored signal stays ignored across exec.
        posix_spawnattr_t attr;
        posix_spawnattr_init(&attr);
        sigset_t pipe_signal;
        sigemptyset(&pipe_signal);
        sigaddset(&pipe_signal, SIGPIPE);
        posix_spawnattr_setsigdefault(&attr, &pipe_signal);
        posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF);
        const int err = ::posix_spawn(&pid_, ffmpeg.c_str(), &actions, &attr, argv.data(), environ);
        posix_spawnattr_destroy(&attr);
        posix_spawn_file_actions_destroy(&actions);
        ::close(in[0]);
        ::close(out[1]);
        if (err != 0) {
            pid_ = -1;
            close_all();
            throw ToolError(path + ": cannot start " + ffmpeg + " (" + std::strerror(err) + ")");
        }
        // A dead ffmpeg must make write() fail with EPIPE, not kill the tool.
        std::signal(SIGPIPE, SIG_IGN);
        reader_ = std::thread([this] {
            unsigned char buf[1 << 16];
            for (;;) {
                const ssize_t n = ::read(from_ffmpeg_, buf, sizeof buf);
                if (n < 0 && errno == EINTR) continue;
                if (n <= 0) break;
                bytes_.insert(bytes_.end(), buf, buf + n);
            }
        });
    }

    ~Mp4Encoder() override {
        if (pid_ > 0) ::kill(pid_, SIGKILL);
        close_fd(&to_ffmpeg_);
        if (reader_.joinable()) reader_.join();
        if (pid_ > 0) wait();
        close_all();
    }

    void add_frame(const void *rgba8) override {
        const char *p = static_cast<const char *>(rgba8);
        size_t left = frame_bytes_;
        while (left > 0) {
            const ssize_t n = ::write(to_ffmpeg_, p, left);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) throw ToolError(path_ + ": ffmpeg stopped reading frames" + ffmpeg_says());
            p += n;
            left -= size_t(n);
        }
    }

    std::vector<unsigned char> finish() override {
        close_fd(&to_ffmpeg_);  // end of input: ffmpeg writes the rest and exits
        reader_.join();
        const int status = wait();
        if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || bytes_.empty())
            throw ToolError(path_ + ": ffmpeg failed (" +
                            (WIFSIGNALED(status) ? "signal " + std::to_string(WTERMSIG(status))
                                                 : "exit status " + std::to_string(WEXITSTATUS(status))) +
                            ")" + ffmpeg_says());
        return std::move(bytes_);
    }

    static std::string no_ffmpeg(const std::string &path) {
        return path + ": writing MP4 needs ffmpeg, which is not on the PATH (apt-get install ffmpeg); an animated "
                      "GIF needs nothing more: -o " + path.substr(0, path.find_last_of('.')) + ".gif";
    }

   private:
    int wait() {
        int status = 0;
        while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
        }
        pid_ = -1;
        return status;
    }

    // ffmpeg's last message, for errors.
    std::string ffmpeg_says() {
        if (log_ < 0) return "";
        char buf[2048];
        const ssize_t n = ::pread(log_, buf, sizeof buf - 1, 0);
        if (n <= 0) return "";
        std::string text(buf, size_t(n));
        while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
        const size_t line = text.find_last_of('\n');
        return ": " + (line == std::string::npos ? text : text.substr(line + 1));
    }

    void close_all() {
        close_fd(&to_ffmpeg_);
        close_fd(&from_ffmpeg_);
        close_fd(&log_);
    }

    std::string path_;
    size_t frame_bytes_;
    pid_t pid_ = -1;
    int to_ffmpeg_ = -1, from_ffmpeg_ = -1, log_ = -1;
    std::thread reader_;
    std::vector<unsigned char> bytes_;  // written by reader_ until it ends
};

}  // namespace

bool is_movie_path(const std::string &path) {
    const std::string e = image_extension(path);
    return e == "gif" || e == "mp4";
}

void check_movie_output(const std::string &path) {
    if (image_extension(path) == "mp4" && find_in_path("ffmpeg").empty()) throw ToolError(Mp4Encoder::no_ffmpeg(path));
    check_replaceable(path, "movie");
}

MovieWriter::MovieWriter(const std::string &path, uint32_t width, uint32_t height, uint32_t fps) : path_(path) {
    if (image_extension(path) == "mp4") encoder_ = std::make_unique<Mp4Encoder>(path, width, height, fps);
    else encoder_ = std::make_unique<GifEncoder>(path, width, height, fps);
}

MovieWriter::~MovieWriter() = default;

void MovieWriter::add_frame(const void *rgba8) { encoder_->add_frame(rgba8); }

void MovieWriter::finish() {
    const std::vector<unsigned char> bytes = encoder_->finish();
    replace_file(path_, bytes.data(), bytes.size(), "movie");
}

}  // namespace hso_tools
