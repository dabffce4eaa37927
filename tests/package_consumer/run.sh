#!/usr/bin/env bash
# Installs hso from BUILD_DIR into a scratch prefix, then, as a user's project would: builds and
# runs the consumers (libhso alone, and libhso_io reading a small NRRD) once with CMake's
# find_package(hso) and once with pkg-config, and runs the installed hso-render, hso-info and
# hso-diff from the prefix's bin/ on the same NRRD (and checks hso-dicom-reader is installed with
# them when built).
# usage: tests/package_consumer/run.sh BUILD_DIR SCRATCH_DIR
set -euo pipefail
build=$1
scratch=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$scratch"
mkdir -p "$scratch"
cmake --install "$build" --prefix "$scratch/prefix" >/dev/null
prefix=$scratch/prefix

# A 16^3 uint8 ball (200 inside, 0 outside) as an attached NRRD, spacing 1 x 1 x 1.5.
ball=$scratch/ball.nrrd
{ printf 'NRRD0004\ntype: uchar\ndimension: 3\nsizes: 16 16 16\nspacings: 1 1 1.5\nencoding: raw\n\n'
  for ((z = 0; z < 16; ++z)); do for ((y = 0; y < 16; ++y)); do for ((x = 0; x < 16; ++x)); do
    if (( (x - 8) * (x - 8) + (y - 8) * (y - 8) + (z - 8) * (z - 8) < 30 )); then printf '\310'; else printf '\0'; fi
  done; done; done
} > "$ball"

cmake -S "$here" -B "$scratch/cmake-build" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$scratch/cmake-build" >/dev/null
"$scratch/cmake-build/hso_consumer"
"$scratch/cmake-build/hso_io_consumer" "$ball"

export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
# shellcheck disable=SC2046
cc -std=c99 -Wall -Wextra -Werror -o "$scratch/pkg-config-consumer" "$here/consumer.c" $(pkg-config --cflags --libs hso) \
  -Wl,-rpath,"$prefix/lib"  # finds libhso.so too, if HSO_BUILD_SHARED installed one
"$scratch/pkg-config-consumer"
# shellcheck disable=SC2046
cc -std=c99 -Wall -Wextra -Werror -o "$scratch/pkg-config-io-consumer" "$here/io_consumer.c" \
  $(pkg-config --cflags --libs hso_io) -Wl,-rpath,"$prefix/lib"
"$scratch/pkg-config-io-consumer" "$ball"

# The installed tools, from the prefix alone.
for tool in hso-render hso-info hso-diff; do test -x "$prefix/bin/$tool"; done
# The DICOM reader's helper process goes beside them when the build has it (GDCM found).
if [ -e "$build/tools/hso-dicom-reader" ]; then test -x "$prefix/bin/hso-dicom-reader"; fi
"$prefix/bin/hso-render" "$ball" --size 32x24 --quiet -o "$scratch/ball.png"
test -s "$scratch/ball.png"
# (Outputs read whole, then searched: under pipefail `tool | grep -q` fails if grep stops first.)
grep -q "dims        16 x 16 x 16" <<< "$("$prefix/bin/hso-info" "$ball")"
grep -q "RMSE 0, PSNR inf dB, max error 0" <<< "$("$prefix/bin/hso-diff" "$scratch/ball.png" "$scratch/ball.png")"
echo "package consumer: find_package and pkg-config builds (hso, hso_io) and the installed tools passed"
