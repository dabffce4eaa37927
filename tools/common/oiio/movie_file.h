// Movies of a turntable (hso-render --turntable N -o spin.gif|spin.mp4): an animated GIF encoded
// by OpenImageIO, or an MP4 (H.264) encoded by Debian's ffmpeg, run as a process that reads the
// frames from a pipe and writes the file to another. Either way the file is built in memory and
// written whole or not at all (replace_file), like every image the tools write.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

namespace hso_tools {

// True if path names a movie: .gif or .mp4 (any case).
bool is_movie_path(const std::string &path);

// Before anything is rendered: ToolError when an .mp4 is asked for and no ffmpeg is on the PATH
// (with what to install, and that .gif needs nothing), or when the file could not be replaced.
void check_movie_output(const std::string &path);

class MovieWriter {
   public:
    // Starts a movie of width x height RGBA8 frames shown at fps (ffmpeg is started here).
    MovieWriter(const std::string &path, uint32_t width, uint32_t height, uint32_t fps);
    ~MovieWriter();  // without finish(): nothing is written (ffmpeg is stopped)
    MovieWriter(const MovieWriter &) = delete;
    MovieWriter &operator=(const MovieWriter &) = delete;

    // One frame: width * height RGBA8 pixels, rows top to bottom. Throws ToolError.
    void add_frame(const void *rgba8);
    // Ends the movie and writes the file. Throws ToolError naming the path.
    void finish();

    struct Encoder;

   private:
    std::string path_;
    std::unique_ptr<Encoder> encoder_;
};

}  // namespace hso_tools
