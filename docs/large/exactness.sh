#!/usr/bin/env bash
# docs/LARGE.md's exactness and balance tables: on every dataset of ../shared/data, 256x256, the
# translucent preset, the default camera, with and without shading, the whole render
# (hso-render --termination 1) against hso-render --bricks N (cut by voxels and by work, one
# process) and hso-render-mpi -np N (cut by work, its default) at N = 2, 4, 8: the largest
# RGBA32F difference (hso-diff on EXR) and each run's work balance.
# usage: docs/large/exactness.sh BUILD_TOOLS_DIR DATA_DIR OUT_DIR [SHADINGS ("plain shade")] [DATASETS (all)]
set -euo pipefail
tools=$1 data=$2 out=$3 shadings=${4:-plain shade} only=${5:-}
mkdir -p "$out"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
err() { "$tools/hso-diff" "$1" "$2" | sed -n 's/.*max error \([^ ]*\) .*/\1/p'; }
balance() { python3 -c "import json, sys; print('%.3f' % json.load(open(sys.argv[1]))['work_balance'])" "$1"; }
echo "dataset shade bricks err_voxels err_work err_mpi balance_voxels balance_work balance_mpi"
for f in "$data"/*.raw.gz; do
  name=$(basename "$f" | sed 's/_[0-9]*x.*//')
  [ -z "$only" ] || [[ " $only " == *" $name "* ]] || continue
  for shading in $shadings; do
    shade=$([ "$shading" = shade ] && echo --shade || true)
    w="$out/$name$shade-whole.exr"
    "$tools/hso-render" "$f" --size 256x256 --termination 1 $shade -o "$w" --quiet
    for n in 2 4 8; do
      for cut in voxels work; do
        "$tools/hso-render" "$f" --size 256x256 --bricks $n --cut $cut $shade -o "$out/b-$cut.exr" --json > "$out/b-$cut.json"
      done
      mpirun -np $n --oversubscribe "$tools/hso-render-mpi" "$f" --size 256x256 $shade -o "$out/m.exr" --json > "$out/m.json"
      echo "$name ${shade:-plain} $n $(err "$w" "$out/b-voxels.exr") $(err "$w" "$out/b-work.exr") $(err "$w" "$out/m.exr")" \
           "$(balance "$out/b-voxels.json") $(balance "$out/b-work.json") $(balance "$out/m.json")"
    done
  done
done
