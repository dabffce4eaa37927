#include "common/oiio/image_encode.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <fcntl.h>
#include <unistd.h>

#include <cctype>
#include <cstdio>
#include <memory>
#include <utility>

#include "common/core/tool_error.h"

namespace hso_tools {

std::string image_extension(const std::string &path) {
    const size_t dot = path.find_last_of('.');
    const size_t slash = path.find_last_of('/');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    std::string e = path.substr(dot + 1);
    for (char &c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
    return e;
}

namespace {

std::unique_ptr<OIIO::ImageOutput> create_encoder(const std::string &path) {
    const std::string e = image_extension(path);
    if (e.empty()) throw UsageError(path + ": give the output an extension (.png, .exr, .tif)");
    auto out = OIIO::ImageOutput::create(path);
    if (!out) throw UsageError(path + ": OpenImageIO cannot write ." + e + " files");
    if (!out->supports("ioproxy"))
        throw UsageError(path + ": OpenImageIO cannot write ." + e +
                         " files to memory, which writing them safely needs (use .png, .exr, .tif or .jpg)");
    return out;
}

// Opens an encoder for path's format that writes into *memory. The name given to open() only
// appears in OpenImageIO's messages: with an IOProxy no file is opened.
std::unique_ptr<OIIO::ImageOutput> open_encoder(const std::string &path, const ImageLayout &layout,
                                                OIIO::Filesystem::IOVecOutput *memory, std::string *error) {
    auto out = create_encoder(path);
    OIIO::ImageSpec spec(int(layout.width), int(layout.height), layout.channels,
                         layout.is_float ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
    if (layout.channels == 4) spec.alpha_channel = 3;
    void *proxy = memory;
    spec.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
    if (!out->open(path, spec)) {
        *error = out->geterror();
        return nullptr;
    }
    return out;
}

// fd 2 pointed at /dev/null for as long as this lives. check_image_encodable closes an image
// it wrote no rows of, on purpose, and libpng then prints "libpng error: No IDATs written into
// file" to stderr itself (an error about that empty image, not about the output). The check
// runs before the tools' work (hso-render: before the volume is read; hso-diff: before the
// diff), when no other thread of theirs prints, so nothing else is silenced with it.
class StderrSilenced {
   public:
    StderrSilenced() {
        std::fflush(stderr);
        const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
        saved_ = null < 0 ? -1 : ::fcntl(2, F_DUPFD_CLOEXEC, 3);
        if (saved_ >= 0 && ::dup2(null, 2) < 0) {
            ::close(saved_);
            saved_ = -1;
        }
        if (null >= 0) ::close(null);
    }
    ~StderrSilenced() {
        if (saved_ < 0) return;
        ::dup2(saved_, 2);
        ::close(saved_);
    }
    StderrSilenced(const StderrSilenced &) = delete;
    StderrSilenced &operator=(const StderrSilenced &) = delete;

   private:
    int saved_ = -1;
};

}  // namespace

void check_image_format(const std::string &path) { create_encoder(path); }

void check_image_encodable(const std::string &path, const ImageLayout &layout) {
    OIIO::Filesystem::IOVecOutput memory;
    std::string error;
    auto out = open_encoder(path, layout, &memory, &error);
    if (!out)
        throw UsageError(path + ": the ." + image_extension(path) + " format cannot hold this " +
                         std::to_string(layout.width) + "x" + std::to_string(layout.height) + " image of " +
                         std::to_string(layout.channels) + " channels (" + error + ")");
    const StderrSilenced quiet;
    out->close();  // an image with no pixels written: only the header mattered
    out.reset();
}

std::vector<unsigned char> encode_image(const std::string &path, const ImageLayout &layout, const void *pixels) {
    OIIO::Filesystem::IOVecOutput memory;
    std::string error;
    auto out = open_encoder(path, layout, &memory, &error);
    bool ok = out != nullptr;
    ok = ok && out->write_image(layout.is_float ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8, pixels);
    if (out) {
        ok = out->close() && ok;
        if (!ok) error = out->geterror();
    }
    if (ok && memory.buffer().empty()) {
        ok = false;
        error = "the encoder produced no bytes";
    }
    if (!ok) throw ToolError(path + ": cannot encode the image (" + error + ")");
    return std::move(memory.buffer());
}

}  // namespace hso_tools
