#!/usr/bin/env bash
# Unpacks IceT from Debian's ParaView packages into DIR without installing ParaView (whose
# dependencies come to about a gigabyte of Qt, VTK and more): apt-get download fetches the two
# .debs, dpkg -x unpacks them. IceT's core library needs only libc and libm, its MPI layer
# libmpi (libopenmpi-dev), so nothing else of ParaView is used. Then configure with
# -DHSO_BUILD_MPI=ON -DHSO_ICET_ROOT=DIR.
set -euo pipefail
dir=${1:?usage: unpack_icet.sh DIR}
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
if compgen -G "$dir/usr/lib/*/libvtkIceTMPI-pv*.so" >/dev/null; then echo "unpack_icet: IceT already in $dir"; exit 0; fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# apt-get download writes to the current directory; as root, apt's sandbox user cannot, which
# is only a warning.
(cd "$work" && apt-get download -q paraview paraview-dev 2>&1 | grep -v "^W: Download is performed unsandboxed" || true)
compgen -G "$work/paraview_*.deb" >/dev/null && compgen -G "$work/paraview-dev_*.deb" >/dev/null ||
  { echo "unpack_icet: apt-get download paraview paraview-dev failed" >&2; exit 1; }
for deb in "$work"/paraview*.deb; do dpkg -x "$deb" "$work/x"; done
# Keep IceT only: its headers and its libraries (the rest of ParaView is ~560 MB unpacked).
mkdir -p "$dir/usr/lib" "$dir/usr/include"
for lib in "$work"/x/usr/lib/*/libvtkIceT*; do
  arch=$(basename "$(dirname "$lib")")
  mkdir -p "$dir/usr/lib/$arch"
  cp -P "$lib" "$dir/usr/lib/$arch/"
done
for inc in "$work"/x/usr/include/paraview-*/vtkicet; do
  mkdir -p "$dir/usr/include/$(basename "$(dirname "$inc")")"
  cp -r "$inc" "$dir/usr/include/$(basename "$(dirname "$inc")")/"
done
echo "unpack_icet: IceT unpacked into $dir"
