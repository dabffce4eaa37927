// hso-dicom-reader: GDCM in a process of its own. hso-render, hso-info and hso-view (and the
// tests) start it with posix_spawn for every DICOM load and read the volume, or the error, from
// its standard output; a damaged file that makes GDCM abort kills only this process, and the tool
// names the file (see common/core/dicom_child.h). Not meant to be run by hand.
#include "common/core/dicom_child.h"
#include "common/gdcm/dicom_reader.h"

int main(int argc, char **argv) {
    hso_tools::enable_dicom();  // GDCM's own warnings off
    return hso_tools::serve_isolated_read(hso_tools::load_dicom_in_process, argc, argv);
}
