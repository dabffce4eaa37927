#!/usr/bin/env bash
# ab.sh ROUNDS "VOLUME ARGS" BIN1 BIN2 ...: ab_interleaved.sh at the view docs/DESIGN.md quotes
# as `ab.sh N`: ARGS plus --azimuth 30 --no-jitter --frames 7, each BIN's render median (ms)
# over the rounds.
set -euo pipefail
rounds=$1; args=$2; shift 2
exec "$(dirname "$0")/ab_interleaved.sh" "$rounds" "$args --azimuth 30 --no-jitter --frames 7" "$@"
