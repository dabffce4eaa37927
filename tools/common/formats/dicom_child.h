// GDCM in a child process. Debian's GDCM is built with assertions on, and it asserts (aborts
// the whole program) on many damaged files instead of reporting them. So the DICOM reader runs
// in a forked child that sends the volume back over a pipe; a damaged file kills the child, and
// the parent turns that into a message naming the file GDCM was parsing.
#pragma once

#include <string>

#include "../volume_file.h"

namespace hso_tools {

using IsolatedLoader = VolumeFile (*)(const std::string &path, const VolumeOverrides &overrides,
                                      void (*progress)(double, void *), void *user);

// Runs loader in a child process and returns its volume, or throws its ToolError/UsageError,
// or a ToolError saying GDCM crashed on the file last passed to report_file().
VolumeFile load_in_child(IsolatedLoader loader, const std::string &path, const VolumeOverrides &overrides,
                         void (*progress)(double, void *), void *user);

// In the child, around every use of GDCM: GDCM is parsing `file` from construction to
// destruction (named if it crashes). A death outside such a section is the reader's own bug and
// is reported as one. A no-op outside the child.
struct GdcmSection {
    explicit GdcmSection(const std::string &file);
    ~GdcmSection();
    GdcmSection(const GdcmSection &) = delete;
    GdcmSection &operator=(const GdcmSection &) = delete;
};

}  // namespace hso_tools
