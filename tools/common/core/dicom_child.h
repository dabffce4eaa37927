// GDCM in a separate process. Debian's GDCM is built with assertions on, and it asserts (aborts
// the whole program) on many damaged files instead of reporting them. So the DICOM reader runs
// in a helper executable, hso-dicom-reader, that sends the volume back over a pipe; a damaged
// file kills the helper, and the tool turns that into a message naming the file GDCM was parsing.
//
// The helper is started with posix_spawn (a fresh exec, nothing run between fork and exec):
// the tools are multithreaded by the time they read a volume, and a forked copy of a
// multithreaded process may only do async-signal-safe work (a forked child running the reader
// deadlocked on the allocator lock another thread held at fork time, under ASan).
#pragma once

#include <string>

#include "common/core/volume.h"

namespace hso_tools {

using IsolatedLoader = VolumeFile (*)(const std::string &path, const VolumeOverrides &overrides,
                                      void (*progress)(double, void *), void *user);

// Runs hso-dicom-reader on path and returns its volume, or throws its ToolError/UsageError, or
// a ToolError saying GDCM crashed on the file last passed to GdcmSection, or that the helper
// cannot be found. The helper is looked for next to the running executable
// (/proc/self/exe), then at $HSO_DICOM_READER (how the test executables, built elsewhere, find
// it), then in the install bin directory.
VolumeFile load_in_child(const std::string &path, const VolumeOverrides &overrides,
                         void (*progress)(double, void *), void *user);

// hso-dicom-reader's main(): reads `hso-dicom-reader [--progress] [--series S] [--dims X Y Z]
// [--type T] [--spacing X Y Z] -- PATH` with loader and writes the volume, or its error, to
// standard output in the stream load_in_child() reads.
int serve_isolated_read(IsolatedLoader loader, int argc, char **argv);

// In the helper, around every use of GDCM: GDCM is parsing `file` from construction to
// destruction (named if it crashes). A death outside such a section is the reader's own bug and
// is reported as one. A no-op outside the helper.
struct GdcmSection {
    explicit GdcmSection(const std::string &file);
    ~GdcmSection();
    GdcmSection(const GdcmSection &) = delete;
    GdcmSection &operator=(const GdcmSection &) = delete;
};

}  // namespace hso_tools
