#!/usr/bin/env bash
# Installs the library from BUILD_DIR into a scratch prefix, then builds and runs the consumer
# twice, as a user's project would: once with CMake's find_package(hso), once with pkg-config.
# usage: tests/package_consumer/run.sh BUILD_DIR SCRATCH_DIR
set -euo pipefail
build=$1
scratch=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$scratch"
mkdir -p "$scratch"
cmake --install "$build" --prefix "$scratch/prefix" >/dev/null

cmake -S "$here" -B "$scratch/cmake-build" -G Ninja -DCMAKE_PREFIX_PATH="$scratch/prefix" >/dev/null
cmake --build "$scratch/cmake-build" >/dev/null
"$scratch/cmake-build/hso_consumer"

export PKG_CONFIG_PATH="$scratch/prefix/lib/pkgconfig"
# shellcheck disable=SC2046
cc -std=c99 -Wall -Wextra -Werror -o "$scratch/pkg-config-consumer" "$here/consumer.c" $(pkg-config --cflags --libs hso) \
  -Wl,-rpath,"$scratch/prefix/lib"  # finds libhso.so too, if HSO_BUILD_SHARED installed one
"$scratch/pkg-config-consumer"
echo "package consumer: find_package and pkg-config builds passed"
