// Where a volume sits in the tools' world, patient LPS (DICOM's: +x left, +y posterior,
// +z superior; hso.h ORIENTATION): the readers turn each format's index-to-world map into the
// engine's direction cosines and origin, and the cameras use the world box and the anatomical
// views.
#pragma once

#include <string>
#include <vector>

namespace hso_tools {

struct VolumeFile;

struct Orientation {
    bool given = false;        // the file said where its axes point (else identity, origin 0)
    double direction[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};  // row-major; column a: index axis a
    double origin[3] = {0, 0, 0};  // world position of voxel (0, 0, 0)
    std::string source;        // the header field it came from ("NIfTI sform", ...)
};

// The orientation an index-to-world map gives: axes[a] is the LPS world direction of index axis
// a (any length: only its direction counts; the spacing is the reader's business), origin the
// world position of voxel 0. Axes that are not at right angles (a sheared grid) are made so,
// keeping axis 0, then the plane of axes 0 and 1, with a note; unusable axes (zero, parallel,
// non-finite) or origin leave the identity, with a note.
Orientation make_orientation(const double axes[3][3], const double origin[3], const std::string &source,
                             std::vector<std::string> *notes);

// "LPS" for the identity: per index axis, the patient direction it points to most (L/R, P/A,
// S/I), the code DICOM and ITK use.
std::string axis_codes(const Orientation &o);

// One line for notes and --json: the source, the axis codes and the origin.
std::string orientation_text(const Orientation &o);

// The centre of the volume's box in the world, and the box's diagonal.
void world_centre(const VolumeFile &v, double centre[3], double *diagonal);

// The anatomical views of hso-render --view: from the centre towards the eye, and the image's
// up, in LPS. False for a name that is none of anterior, posterior, left, right, superior,
// inferior.
bool anatomical_view(const std::string &name, double toward_eye[3], double up[3]);

}  // namespace hso_tools
