#!/usr/bin/env bash
# Command-line tests of hso-info, hso-render --turntable and hso-diff: exit codes, messages,
# and that every output file appears whole or not at all.
# usage: cli_test.sh TOOLS_DIR
set -uo pipefail
tools=$(cd "$1" && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/hso-cli-XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
failures=0
passes=0
check() {  # check "what" command...: the command must succeed
    local what=$1; shift
    if "$@"; then passes=$((passes + 1)); else echo "FAIL: $what" >&2; failures=$((failures + 1)); fi
}
exits_with() {  # exits_with CODE "stderr fragment" command...
    local code=$1 fragment=$2; shift 2
    "$@" >out.txt 2>err.txt
    local rc=$?
    if [ "$rc" -eq "$code" ] && grep -qF -- "$fragment" err.txt; then passes=$((passes + 1)); else
        echo "FAIL: '$*' exited $rc (wanted $code) with stderr: $(cat err.txt)" >&2; failures=$((failures + 1)); fi
}

# A 16^3 uint8 ball as an attached NRRD.
{ printf 'NRRD0004\ntype: uchar\ndimension: 3\nsizes: 16 16 16\nspacings: 1 1 1.5\nencoding: raw\n\n'
  python3 -c "import sys; sys.stdout.buffer.write(bytes(200 if (x-8)**2+(y-8)**2+(z-8)**2 < 30 else 0 for z in range(16) for y in range(16) for x in range(16)))"
} > ball.nrrd

"$tools/hso-info" ball.nrrd > info.txt
check "hso-info exits 0" test $? -eq 0
check "hso-info reports dims" grep -q "dims        16 x 16 x 16" info.txt
check "hso-info reports spacing" grep -q "spacing     1 x 1 x 1.5" info.txt
check "hso-info reports the distance-map memory" grep -q "accel distance-map" info.txt
check "hso-info --json" bash -c "'$tools/hso-info' ball.nrrd --json | grep -q '\"format\": \"nrrd\"'"

printf 'NRRD0004\ntype: uchar\ndimension: 3\nsizes: 16 16\nencoding: raw\n\n' > bad.nrrd
exits_with 1 "hso-info: " "$tools/hso-info" bad.nrrd
exits_with 1 "gives 2 numbers" "$tools/hso-render" bad.nrrd -o never.png
check "no image for a bad volume" test ! -e never.png
exits_with 2 "no volume given" "$tools/hso-info"
exits_with 1 "cannot open" "$tools/hso-info" missing.nii.gz

# Turntable: N numbered frames, whole, no temporary files left behind, no unnumbered file.
"$tools/hso-render" ball.nrrd --tf ramp --turntable 3 --size 24x20 -o spin.png 2>bar.txt >/dev/null
check "turntable exits 0" test $? -eq 0
for f in spin_0000.png spin_0001.png spin_0002.png; do check "$f written" test -s "$f"; done
check "no unnumbered frame" test ! -e spin.png
check "no frame 3" test ! -e spin_0003.png
check "no temporary files" bash -c '! ls -a | grep -q hso-tmp'
check "progress bar on stderr" grep -q "turntable \[#*\] 3/3" bar.txt
exits_with 2 "--turntable needs -o" "$tools/hso-render" ball.nrrd --turntable 3
exits_with 2 "drop --frames" "$tools/hso-render" ball.nrrd --turntable 3 --frames 2 -o x.png
exits_with 2 "outside" "$tools/hso-render" ball.nrrd --turntable 0 -o x.png
exits_with 1 "cannot" "$tools/hso-render" ball.nrrd --tf ramp --turntable 2 --size 8x8 -o no/such/dir/f.png
check "nothing written into a missing directory" test ! -e no

# Movies: --turntable N -o OUT.gif is one animated GIF of N frames (its frame 0 is frame 0's
# picture, up to the palette); -o OUT.mp4 one H.264 movie through ffmpeg when it is on the PATH,
# otherwise exit 1 with what to install, before anything is rendered. The progress bar stays.
gif_frames() {  # gif_frames FILE: "WIDTHxHEIGHT FRAMES", walking the GIF's blocks
    python3 - "$1" <<'PY'
import struct, sys
d = open(sys.argv[1], "rb").read()
assert d[:6] in (b"GIF87a", b"GIF89a"), d[:6]
w, h, flags = struct.unpack("<HHB", d[6:11])
at = 13 + (3 << ((flags & 7) + 1) if flags & 0x80 else 0)
frames = 0
def skip_sub_blocks(at):
    while d[at]:
        at += d[at] + 1
    return at + 1
while d[at] != 0x3B:
    if d[at] == 0x21:
        at = skip_sub_blocks(at + 2)
    else:
        assert d[at] == 0x2C
        frames += 1
        local = d[at + 9]
        at += 10 + (3 << ((local & 7) + 1) if local & 0x80 else 0)
        at = skip_sub_blocks(at + 1)
print(f"{w}x{h} {frames}")
PY
}
"$tools/hso-render" ball.nrrd --tf ramp --turntable 5 --size 24x20 -o spin.gif 2>gif-bar.txt >/dev/null
check "animated GIF written" test -s spin.gif
check "the GIF holds 5 frames of 24x20" test "$(gif_frames spin.gif)" = "24x20 5"
check "no numbered frames for a movie" test ! -e spin_0004.png
check "the movie keeps the progress bar" grep -q "turntable \[#*\] 5/5" gif-bar.txt
"$tools/hso-render" ball.nrrd --tf ramp --turntable 1 --size 24x20 -o first.png --quiet
check "the GIF's first frame is frame 0 (within the palette's error)" "$tools/hso-diff" first_0000.png spin.gif --max-error 0.15
check "--json lists the one movie file" bash -c "'$tools/hso-render' ball.nrrd --tf ramp --turntable 2 --size 8x8 -o j.gif --json 2>/dev/null | grep -q '\"outputs\": \[\"j.gif\"\]'"
exits_with 1 "writing MP4 needs ffmpeg, which is not on the PATH (apt-get install ffmpeg); an animated GIF needs nothing more: -o spin.gif" \
    env PATH=/nonexistent "$tools/hso-render" ball.nrrd --turntable 3 -o spin.mp4
exits_with 2 "an MP4 is a movie; add --turntable N" "$tools/hso-render" ball.nrrd -o still.mp4
exits_with 2 "--fps is the frame rate of a movie" "$tools/hso-render" ball.nrrd --fps 10 -o still.png
if command -v ffmpeg >/dev/null && command -v ffprobe >/dev/null; then
    "$tools/hso-render" ball.nrrd --tf ramp --turntable 4 --size 25x19 --fps 12 -o spin.mp4 2>/dev/null >/dev/null
    check "MP4 written" test -s spin.mp4
    check "the MP4 is H.264, 4 frames at 12 fps, padded to 26x20" bash -c "[ \"\$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=codec_name,width,height,r_frame_rate,nb_read_frames -of csv=p=0 spin.mp4)\" = 'h264,26,20,12/1,4' ]"
else
    echo "cli: ffmpeg not on the PATH: the MP4 encoding itself is not tested here (its refusal is)"
fi
check "no temporary files after the movies" bash -c '! ls -a | grep -q "\.tmp$"'

# hso-diff: identical images, differing ones, a heat map, a threshold, mismatched sizes.
"$tools/hso-diff" spin_0000.png spin_0000.png > same.txt
check "identical images exit 0" test $? -eq 0
check "identical images: RMSE 0" grep -q "RMSE 0, PSNR inf dB, max error 0" same.txt
"$tools/hso-diff" spin_0000.png spin_0001.png --heatmap heat.png > diff.txt
check "different images exit 0 without --max-error" test $? -eq 0
check "heat map written" test -s heat.png
check "pixels differ" grep -q "pixels differ" diff.txt
"$tools/hso-diff" spin_0000.png spin_0001.png --max-error 0 >/dev/null
check "--max-error 0 fails on different images" test $? -eq 1
"$tools/hso-render" ball.nrrd --tf ramp --size 10x10 -o small.png --quiet
exits_with 1 "but spin_0001.png is 24x20x4" "$tools/hso-diff" small.png spin_0001.png
exits_with 1 "cannot read the image" "$tools/hso-diff" ball.nrrd small.png
exits_with 2 "give two images" "$tools/hso-diff" small.png

# Work bound: --max-samples stops a frame that needs more (exit 1, a message, no output); a
# needle seen end on at step 1/1024 would take ~1.7e13 samples at 512x512 (hours) and must stop
# at the default bound or the one given. The exact sample count of a render is its own limit.
python3 -c "import sys; sys.stdout.buffer.write(bytes(100 + i % 100 for i in range(2048)))" > needle_2048x1x1_uint8.raw
needle=(needle_2048x1x1_uint8.raw --step 0.0009765625 --azimuth 0 --elevation 0 --fov 0.01 --termination 1 --accel none)
exits_with 1 "needs more than 100000000 samples" "$tools/hso-render" "${needle[@]}" --size 128x128 --max-samples 1e8 -o needle.png
check "no image for a stopped render" test ! -e needle.png
exits_with 1 "needs more than 3 samples" "$tools/hso-render" ball.nrrd --tf ramp --size 10x10 --max-samples 3 --turntable 2 -o t.png
check "no frame of a stopped turntable" bash -c '! ls | grep -q "^t_"'
samples=$("$tools/hso-render" ball.nrrd --tf ramp --size 10x10 --json | sed -n 's/.*"samples": \([0-9]*\).*/\1/p')
check "the ball render takes samples" test "${samples:-0}" -gt 0
check "a limit of exactly its samples renders" "$tools/hso-render" ball.nrrd --tf ramp --size 10x10 --max-samples "$samples" --quiet
exits_with 1 "needs more than $((samples - 1)) samples" "$tools/hso-render" ball.nrrd --tf ramp --size 10x10 --max-samples $((samples - 1))
exits_with 2 "whole number" "$tools/hso-render" ball.nrrd --max-samples 2.5
exits_with 2 "--max-samples" "$tools/hso-render" ball.nrrd --max-samples -1

# --pan: 0 0 is the plain view bit for bit; a pan moves the picture; bad values are refused.
# Without -o the frame is rendered and a note says nothing was written.
"$tools/hso-render" ball.nrrd --tf ramp --size 24x24 -o plain.png --quiet
"$tools/hso-render" ball.nrrd --tf ramp --size 24x24 --pan 0 0 -o pan0.png --quiet
"$tools/hso-render" ball.nrrd --tf ramp --size 24x24 --pan 0.2 -0.1 -o pan.png --quiet
check "--pan 0 0 is the plain view" cmp -s plain.png pan0.png
"$tools/hso-diff" plain.png pan.png --max-error 0 >/dev/null
check "--pan moves the picture" test $? -eq 1
exits_with 2 "--pan" "$tools/hso-render" ball.nrrd --pan 0.1
exits_with 2 "is outside" "$tools/hso-render" ball.nrrd --pan 0 5000
exits_with 0 "no -o given, so the image was not written" "$tools/hso-render" ball.nrrd --tf ramp --size 8x8

# --preintegrate: a different picture from plain classification at a coarse step, the same one
# with every accelerator, and reported in --json.
"$tools/hso-render" ball.nrrd --tf ramp --size 24x24 --step 2 --no-jitter -o coarse.png --quiet
for accel in none octree half-skewed distance-map; do
  "$tools/hso-render" ball.nrrd --tf ramp --size 24x24 --step 2 --no-jitter --preintegrate --accel $accel \
      -o "pre-$accel.png" --quiet
  check "--preintegrate --accel $accel is --accel none's image" cmp -s pre-none.png "pre-$accel.png"
done
"$tools/hso-diff" coarse.png pre-none.png --max-error 0 >/dev/null
check "--preintegrate changes a step-2 picture" test $? -eq 1
check "--json reports preintegrate" bash -c "'$tools/hso-render' ball.nrrd --tf ramp --size 8x8 --preintegrate --json | grep -q '\"preintegrate\": true'"

# --mode mip|minip, --clip and --crop: the same picture with every accelerator, different from
# composite and from each other, reported in --json; bad values refused with a message.
for mode in mip minip; do
  for accel in none octree half-skewed distance-map; do
    "$tools/hso-render" ball.nrrd --tf ramp --size 24x24 --mode $mode --clip 1 0.3 0 -4 --crop 1 13 0 15 2 12 \
        --accel $accel -o "$mode-$accel.png" --quiet
    check "--mode $mode --clip --crop --accel $accel is --accel none's image" cmp -s "$mode-none.png" "$mode-$accel.png"
  done
done
"$tools/hso-render" ball.nrrd --tf ramp --size 24x24 --clip 1 0.3 0 -4 --crop 1 13 0 15 2 12 -o composite-clipped.png --quiet
"$tools/hso-diff" mip-none.png minip-none.png --max-error 0 >/dev/null
check "--mode mip and minip differ" test $? -eq 1
"$tools/hso-diff" mip-none.png composite-clipped.png --max-error 0 >/dev/null
check "--mode mip differs from composite" test $? -eq 1
"$tools/hso-render" ball.nrrd --tf ramp --size 24x24 -o whole.png --quiet
"$tools/hso-diff" whole.png composite-clipped.png --max-error 0 >/dev/null
check "--clip and --crop change the picture" test $? -eq 1
check "--json reports the mode, planes and crop" bash -c "'$tools/hso-render' ball.nrrd --tf ramp --size 8x8 --mode minip --clip 0 1 0 -2 --crop 0 3 0 4 0 5 --json | tr -d ' \n' | grep -q '\"mode\":\"minip\".*\"clip_planes\":\[\[0,1,0,-2\]\],\"crop\":\[0,3,0,4,0,5\]'"
exits_with 2 "is not one of composite|mip|minip" "$tools/hso-render" ball.nrrd --mode max
exits_with 2 "takes neither --shade" "$tools/hso-render" ball.nrrd --mode mip --shade
exits_with 2 "takes neither --preintegrate" "$tools/hso-render" ball.nrrd --mode minip --preintegrate
exits_with 2 "the normal NX NY NZ is zero" "$tools/hso-render" ball.nrrd --clip 0 0 0 1
exits_with 2 "at most 6 planes" "$tools/hso-render" ball.nrrd --clip 1 0 0 0 --clip 1 0 0 0 --clip 1 0 0 0 --clip 1 0 0 0 --clip 1 0 0 0 --clip 1 0 0 0 --clip 1 0 0 0
exits_with 2 "is after the last" "$tools/hso-render" ball.nrrd --crop 5 4 0 1 0 1
exits_with 2 "is outside the volume" "$tools/hso-render" ball.nrrd --crop 0 1 0 1 0 999
exits_with 2 "--clip" "$tools/hso-render" ball.nrrd --clip 1 0 0

# Orientation (hso.h, ORIENTATION): a NRRD and its x-flipped twin whose header says so give
# the same picture from every anatomical view; hso-info and --json report the orientation; bad
# --view and --up are usage errors.
/usr/bin/env python3 -c "
n = 16
def v(x, y, z): return 200 if (x - 5) ** 2 + (y - 8) ** 2 + (z - 9) ** 2 < 12 else (60 if x > 11 else 0)
for name, direction, origin, flip in (('plain', '(1,0,0)', '(0,0,0)', False), ('flipped', '(-1,0,0)', '(15,0,0)', True)):
    header = 'NRRD0004\\ntype: uchar\\ndimension: 3\\nsizes: 16 16 16\\nspace: LPS\\nspace directions: %s (0,1,0) (0,0,1.5)\\nspace origin: %s\\nencoding: raw\\n\\n' % (direction, origin)
    data = bytes(v(n - 1 - x if flip else x, y, z) for z in range(n) for y in range(n) for x in range(n))
    open(name + '.nrrd', 'wb').write(header.encode() + data)"
for view in anterior posterior left right superior inferior; do
    "$tools/hso-render" plain.nrrd --tf ramp --view "$view" --size 32x32 -o "plain-$view.png" --quiet
    "$tools/hso-render" flipped.nrrd --tf ramp --view "$view" --size 32x32 -o "flipped-$view.png" --quiet
    "$tools/hso-diff" "plain-$view.png" "flipped-$view.png" --max-error 0.004 >/dev/null
    check "--view $view: the flipped twin gives the same picture" test $? -eq 0
done
"$tools/hso-diff" plain-anterior.png plain-left.png --max-error 0 >/dev/null
check "--view anterior and left differ" test $? -eq 1
"$tools/hso-render" plain.nrrd --tf ramp --view anterior --up 1 0 0 --size 32x32 -o plain-up.png --quiet
"$tools/hso-diff" plain-anterior.png plain-up.png --max-error 0 >/dev/null
check "--up turns the picture" test $? -eq 1
check "hso-info reports the orientation" bash -c "'$tools/hso-info' flipped.nrrd | grep -qF 'index axes point RPS, x along (-1, 0, 0), y along (0, 1, 0), z along (0, 0, 1), voxel 0 at (15, 0, 0)'"
check "--json reports the orientation" bash -c "'$tools/hso-render' flipped.nrrd --tf ramp --size 8x8 --view left --json | tr -d ' \n' | grep -q '\"orientation\":{\"from_file\":true,\"source\":\"NRRD.spacedirections.\",\"axes\":\"RPS\",\"direction\":\[-1,0,0,0,1,0,0,0,1\],\"origin\":\[15,0,0\]}'"
exits_with 2 "is not one of anterior|posterior|left|right|superior|inferior" "$tools/hso-render" plain.nrrd --view front
exits_with 2 "points along the view direction" "$tools/hso-render" plain.nrrd --view anterior --up 0 2 0
exits_with 2 "--up: the vector is zero" "$tools/hso-render" plain.nrrd --up 0 0 0

# Upright by default: a raw file named like a dataset of ../shared/data gets the orbit that shows
# that dataset upright (bonsai's up is +y, the teapot's -y seen from +z, cthead's -z seen from
# -y), the same camera --view/--up name; --index-orbit keeps the orbit of earlier versions; --view
# on a file without orientation says its index axes are taken as LPS; hso-info --json gives the
# direction and origin as fields.
python3 -c "import sys; sys.stdout.buffer.write(bytes(200 if (x-5)**2+(y-9)**2+(z-8)**2 < 20 else (90 if y < 3 else 0) for z in range(16) for y in range(16) for x in range(16)))" > shape.bin
cp shape.bin bonsai_16x16x16_uint8.raw && cp shape.bin boston_teapot_16x16x16_uint8.raw && cp shape.bin shape_16x16x16_uint8.raw
python3 -c "import sys; d = open('shape.bin', 'rb').read(); sys.stdout.buffer.write(bytes(b for v in d for b in ((v * 10) & 255, (v * 10) >> 8)))" > cthead_16x16x16_uint16.raw
cp cthead_16x16x16_uint16.raw shape_16x16x16_uint16.raw
up=(--size 24x24 --quiet)
"$tools/hso-render" bonsai_16x16x16_uint8.raw "${up[@]}" -o up-bonsai.png
"$tools/hso-render" shape_16x16x16_uint8.raw --tf bonsai --up 0 1 0 "${up[@]}" -o up-bonsai-named.png
check "bonsai: its own orbit, up +y" cmp -s up-bonsai.png up-bonsai-named.png
"$tools/hso-render" boston_teapot_16x16x16_uint8.raw "${up[@]}" -o up-teapot.png
"$tools/hso-render" shape_16x16x16_uint8.raw --tf teapot --view superior --elevation 20 "${up[@]}" -o up-teapot-named.png
check "teapot: its own orbit, from +z, up -y" cmp -s up-teapot.png up-teapot-named.png
"$tools/hso-render" cthead_16x16x16_uint16.raw "${up[@]}" -o up-cthead.png
"$tools/hso-render" shape_16x16x16_uint16.raw --spacing 1 1 2 --tf cthead-bone --view anterior --up 0 0 -1 --elevation 20 \
    "${up[@]}" -o up-cthead-named.png
check "cthead: its own orbit, from -y, up -z, and cthead-bone" cmp -s up-cthead.png up-cthead-named.png
"$tools/hso-render" bonsai_16x16x16_uint8.raw --index-orbit "${up[@]}" -o up-bonsai-index.png
"$tools/hso-render" shape_16x16x16_uint8.raw --tf bonsai "${up[@]}" -o up-bonsai-plain.png
check "--index-orbit: the orbit of earlier versions" cmp -s up-bonsai-index.png up-bonsai-plain.png
check "the upright orbit differs from it" bash -c "! cmp -s up-bonsai.png up-bonsai-index.png"
exits_with 2 "--index-orbit is the orbit of earlier versions" "$tools/hso-render" bonsai_16x16x16_uint8.raw --index-orbit --view left
exits_with 0 "--view left: shape_16x16x16_uint8.raw gives no orientation, so its index axes are taken as patient LPS" \
    "$tools/hso-render" shape_16x16x16_uint8.raw --view left --size 8x8 -o view-note.png
check "no LPS note for a file that gives its orientation" bash -c "! '$tools/hso-render' plain.nrrd --view left --size 8x8 -o view-nrrd.png 2>&1 | grep -q 'taken as patient LPS'"
check "hso-info --json: direction and origin" bash -c "'$tools/hso-info' flipped.nrrd --json | tr -d ' \n' | grep -q '\"direction\":\[-1,0,0,0,1,0,0,0,1\],\"origin\":\[15,0,0\]'"
check "hso-info --json: the identity for a raw file" bash -c "'$tools/hso-info' shape_16x16x16_uint8.raw --json | tr -d ' \n' | grep -q '\"orientation\":{\"from_file\":false,\"source\":\"\",\"axes\":\"LPS\"},\"direction\":\[1,0,0,0,1,0,0,0,1\],\"origin\":\[0,0,0\]'"

# CT/MR conventions: --mode mip without --tf is a grey ramp over the data's values; --colormap
# over --window/--level is the colormap's own points there; --window/--level moves a --tf
# function's points onto the window; each equals the hand-written function, PNG byte for byte.
mip=(--mode mip --size 24x24 --quiet)
"$tools/hso-render" ball.nrrd "${mip[@]}" -o mip-default.png
printf '0 0 0 0 1\n200 1 1 1 1\n' > grey-0-200.tf
"$tools/hso-render" ball.nrrd "${mip[@]}" --tf grey-0-200.tf -o mip-grey.png
check "--mode mip without --tf: grey over the data's values" cmp -s mip-default.png mip-grey.png
"$tools/hso-render" ball.nrrd "${mip[@]}" --colormap hot --window 100 --level 150 -o mip-hot.png
printf '100 0.0416 0 0 1\n136.5079 1 0 0 1\n174.6032 1 1 0 1\n200 1 1 1 1\n' > hot-100-200.tf
"$tools/hso-render" ball.nrrd "${mip[@]}" --tf hot-100-200.tf -o mip-hot-file.png
check "--colormap hot --window 100 --level 150: hot's points over 100 .. 200" cmp -s mip-hot.png mip-hot-file.png
"$tools/hso-render" ball.nrrd --tf ramp --window 100 --level 100 --size 24x24 --quiet -o ramp-window.png
python3 -c "print('50 0 0 0 0'); print('%.17g 0 0 0 0' % (50 + 32 * 100 / 255)); print('150 1 1 1 0.3')" > ramp-moved.tf
"$tools/hso-render" ball.nrrd --tf ramp-moved.tf --size 24x24 --quiet -o ramp-moved.png
check "--window/--level moves the points of --tf onto the window" cmp -s ramp-window.png ramp-moved.png
"$tools/hso-render" ball.nrrd --colormap grey --size 24x24 --quiet -o composite-grey.png
printf '0 0 0 0 0\n200 1 1 1 0.3\n' > grey-ramp.tf
"$tools/hso-render" ball.nrrd --tf grey-ramp.tf --size 24x24 --quiet -o composite-grey-file.png
check "--colormap in composite: transparent at the bottom, opacity 0.3 at the top" cmp -s composite-grey.png composite-grey-file.png
check "--json names the colormap" bash -c "'$tools/hso-render' ball.nrrd --mode mip --size 8x8 --json | grep -q '\"colormap\": \"grey\", \"transfer_function\": \"colormap grey over the data.s values 0 .. 200, opaque\"'"
check "--list-presets says what each preset is for" bash -c "'$tools/hso-render' --list-presets | grep -Eq '^ct-bone +CT in HU \(int16\) '"
check "--list-presets lists the colormaps" bash -c "'$tools/hso-render' --list-presets | grep -q 'colormaps (--colormap, .*): grey, bone, hot, viridis'"
exits_with 2 "--window W needs --level L" "$tools/hso-render" ball.nrrd --window 10 -o never-wl.png
exits_with 2 "--level L needs --window W" "$tools/hso-render" ball.nrrd --level 10 -o never-wl.png
exits_with 2 "--colormap: 'jet' is not one of grey|bone|hot|viridis|inferno|magma|plasma" "$tools/hso-render" ball.nrrd --colormap jet
exits_with 2 "--colormap makes the transfer function; it takes no --tf" "$tools/hso-render" ball.nrrd --colormap hot --tf ramp
exits_with 2 "--window: 0 is outside" "$tools/hso-render" ball.nrrd --window 0 --level 1

# float32 (hso.h, FLOAT VOXELS): a raw float ball named NAME_XxYxZ_float32.raw with a NaN corner
# and an inf voxel; hso-info reports the finite range and the non-finite counts, every
# accelerator renders --accel none's PNG, and --type float32 reads the same file renamed.
python3 -c "
import math, struct, sys
v = []
for z in range(16):
    for y in range(16):
        for x in range(16):
            v.append(float('nan') if x < 4 and y < 4 else (float('inf') if (x, y, z) == (12, 12, 12) else 1.0 - math.sqrt((x - 7.5) ** 2 + (y - 7.5) ** 2 + (z - 7.5) ** 2) / 8.0))
sys.stdout.buffer.write(struct.pack('<%df' % len(v), *v))" > fball_16x16x16_float32.raw
printf '%s\n' '-1 1 1 1 0' '0.2 1 1 1 0' '0.6 1 0.6 0.3 0.4' '1 1 1 0.8 0.9' > fball.tf
"$tools/hso-info" fball_16x16x16_float32.raw > finfo.txt
check "hso-info: float32 type" grep -q "type        float32" finfo.txt
check "hso-info: float32 non-finite counts" grep -q "non-finite  256 NaN, 1 infinite" finfo.txt
for accel in none octree half-skewed distance-map; do
    "$tools/hso-render" fball_16x16x16_float32.raw --tf fball.tf --size 24x24 --accel "$accel" -o "f-$accel.png" >/dev/null 2>&1
    check "float32 --accel $accel renders" test -s "f-$accel.png"
    check "float32 --accel $accel is --accel none's image" cmp -s f-none.png "f-$accel.png"
done
cp fball_16x16x16_float32.raw fball.bin
"$tools/hso-render" fball.bin --dims 16 16 16 --type float32 --tf fball.tf --size 24x24 -o f-typed.png >/dev/null 2>&1
check "--type float32 reads the raw file" cmp -s f-none.png f-typed.png

# The turntable frames as a slice stack (RGBA PNGs: the first channel is used).
mkdir stack && cp spin_000*.png stack/
"$tools/hso-info" stack > stack.txt
check "slice directory read" grep -q "dims        24 x 20 x 3" stack.txt
check "channel note" grep -q "slices have 4 channels" stack.txt
check "slice pattern read" bash -c "'$tools/hso-info' 'stack/spin_%04d.png' | grep -q 'format      slices'"

# --labels: a label map (a ball of label 2 around a core of label 1, in a uint8 NRRD) coloured by
# a 3D Slicer colour table and by an ITK-SNAP label file; bad tables get the file and line and
# exit 1 before any image is written; --json reports the table.
{ printf 'NRRD0004\ntype: uchar\ndimension: 3\nsizes: 16 16 16\nencoding: raw\n\n'
  python3 -c "import sys; sys.stdout.buffer.write(bytes((1 if (x-8)**2+(y-8)**2+(z-8)**2 < 9 else 2) if (x-8)**2+(y-8)**2+(z-8)**2 < 36 else 0 for z in range(16) for y in range(16) for x in range(16)))"
} > labels.nrrd
printf '# a Slicer colour table\n0 background 0 0 0 0\n1 core 255 0 0 255\n2 shell 0 0 255 40 # translucent\n' > labels.ctbl
"$tools/hso-render" labels.nrrd --labels labels.ctbl --shade --size 24x24 -o labels.png --json > labels.json
check "--labels exits 0" test $? -eq 0
check "--labels image written" test -s labels.png
check "--json reports the label table" grep -q '"labels": {"file": "labels.ctbl", "entries": 3, "listed": 3, "visible": 2' labels.json
printf '# ITK-SNAP\n0 0 0 0 0 0 0 "Clear Label"\n1 255 0 0 1 1 1 "core #1"\n2 0 0 255 0.157 1 1 "shell" # a comment\n' > labels.txt
"$tools/hso-render" labels.nrrd --labels labels.txt --shade --size 24x24 -o labels-itk.png >/dev/null 2>&1
check "ITK-SNAP label file read" test -s labels-itk.png
printf '1 core 255 0 0 255\n' > core.ctbl
"$tools/hso-render" labels.nrrd --labels core.ctbl --size 24x24 -o core.png >/dev/null 2>&1
check "labels missing from the file are transparent (the shell is not drawn)" bash -c "! cmp -s core.png labels.png"
printf '0 background 0 0 0 0\n1 core 255 0 0\n' > short.ctbl
exits_with 1 "short.ctbl:2: expected 'index name R G B A'" "$tools/hso-render" labels.nrrd --labels short.ctbl -o never-labels.png
printf '1 core 255 0 0 255\n2 shell 0 0 300 40\n' > range.ctbl
exits_with 1 "range.ctbl:2: colour 300 is outside 0 .. 255" "$tools/hso-render" labels.nrrd --labels range.ctbl -o never-labels.png
printf '1 core 255 0 0 255\n1 again 0 0 255 40\n' > twice.ctbl
exits_with 1 "twice.ctbl:2: label 1 is listed twice (first on line 1)" "$tools/hso-render" labels.nrrd --labels twice.ctbl -o never-labels.png
printf '5000 far 255 0 0 255\n' > far.ctbl
exits_with 1 "far.ctbl:1: label 5000 is outside 0 .. 4095" "$tools/hso-render" labels.nrrd --labels far.ctbl -o never-labels.png
printf '# nothing\n' > empty.ctbl
exits_with 1 "empty.ctbl: no labels" "$tools/hso-render" labels.nrrd --labels empty.ctbl -o never-labels.png
exits_with 1 "cannot open" "$tools/hso-render" labels.nrrd --labels missing.ctbl -o never-labels.png
exits_with 2 "takes no --tf" "$tools/hso-render" labels.nrrd --labels labels.ctbl --tf ramp -o never-labels.png
exits_with 2 "--labels takes neither --mode" "$tools/hso-render" labels.nrrd --labels labels.ctbl --mode mip -o never-labels.png
exits_with 2 "--labels takes neither --preintegrate" "$tools/hso-render" labels.nrrd --labels labels.ctbl --preintegrate -o never-labels.png
check "no image for a bad label table" test ! -e never-labels.png
check "no temporary files after the label failures" bash -c '! ls -a | grep -q hso-tmp'

echo "cli: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
