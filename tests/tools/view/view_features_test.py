#!/usr/bin/env python3
"""What hso-view's controls ask of its server (issue 29), without a browser: frames in MIP and
MinIP, from the anatomical views, clipped and cropped, and of a label map, each equal to the
file its hso-render command writes, byte for byte; the camera axes sent with each frame; the
slice panes of a file with a patient frame and of one without (layout, letters, pixels, the
grey window, label colours and hidden labels); voxel values; presets sorted by the data; and
each new parameter's refusals.

usage: view_features_test.py HSO_VIEW HSO_RENDER DATA_DIR"""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from view_fixtures import LABEL_COLOURS, TOOTH_DIMS, label_map, oriented_tooth, raw_voxel  # noqa: E402
from view_server import View, png_pixels, render_with_hso_render  # noqa: E402

TF = b"0 1 1 1 0\n90 1 0.8 0.6 0\n160 1 0.8 0.6 0.2\n255 1 1 1 0.6\n"
GREY = b"0 0 0 0 1\n255 1 1 1 1\n"
failures = []


def check(what, ok, detail=""):
    print(("ok   " if ok else "FAIL ") + what + (f": {detail}" if detail and not ok else ""))
    if not ok:
        failures.append(what)


def frame_equals_command(v, hso_render, query, body, tmp, fragment=""):
    status, headers, png = v.request("/api/frame?" + query, body=body)
    status_c, _, command = v.request("/api/command?" + query)
    command = command.decode().strip()
    ok = status == 200 and status_c == 200 and fragment in command
    if ok:
        ok = png == render_with_hso_render(hso_render, command, body.decode(), tmp)
    check(f"frame {query} equals `{command}` byte for byte", ok, f"{status} {png[:60]!r}")
    return png, headers


def camera_of(headers):
    v = [float(x) for x in headers["X-HSO-Camera"].split(",")]
    return v[0:3], v[3:6], v[6:9]


def main():
    hso_view, hso_render, data = (os.path.abspath(a) for a in sys.argv[1:4])
    tooth = os.path.join(data, "tooth_103x94x161_uint8.raw.gz")
    if not os.path.exists(tooth):
        print(f"SKIP: {tooth} is missing")
        return 77
    with tempfile.TemporaryDirectory() as tmp:
        # --- the tooth as stored: no patient frame --------------------------------------------
        with View(hso_view, tooth) as v:
            info = json.loads(v.request("/api/info")[2])
            check("a file without a patient frame says so", info["orientation"]["patient"] is False, str(info["orientation"]))
            names = [p["name"] for p in info["panes"]]
            check("its panes are named by index axes", names == ["xy", "xz", "yz"], str(names))
            xy = info["panes"][0]
            check("the xy pane: x right, y down, letters of index axes",
                  (xy["normal"], xy["across"], xy["down"], xy["across_flip"], xy["down_flip"]) == (2, 0, 1, False, False)
                  and (xy["left"], xy["right"], xy["top"], xy["bottom"]) == ("-x", "+x", "-y", "+y"), str(xy))
            xz = info["panes"][1]
            check("the xz pane has z up", xz["down"] == 2 and xz["down_flip"] and xz["top"] == "+z", str(xz))
            fits = {p["name"]: p["fit"] for p in info["presets"]}
            check("presets: the tooth's own, the uint8 ones fit, CT in HU and cthead's do not",
                  fits["tooth"] == "own" and fits["tooth-iso"] == "own" and fits["ramp"] == "fits"
                  and fits["mip"] == "fits" and fits["ct-bone"] == "other" and fits["cthead-bone"] == "other",
                  str(fits))
            check("the values are described", info["value_kind"] == "uint8 values", info["value_kind"])
            corners = info["box"]["corners"]
            check("the box corners span the voxels' box", min(c[0] for c in corners) == -0.5
                  and max(c[2] for c in corners) == TOOTH_DIMS[2] - 0.5, str(corners[:2]))

            mip, _ = frame_equals_command(v, hso_render, "az=30&w=160&h=160&mode=mip", GREY, tmp, "--mode mip")
            minip, _ = frame_equals_command(v, hso_render, "az=30&w=160&h=160&mode=minip", GREY, tmp, "--mode minip")
            comp, _ = frame_equals_command(v, hso_render, "az=30&w=160&h=160", GREY, tmp)
            check("MIP, MinIP and composite are three pictures", len({mip, minip, comp}) == 3)
            _, headers = frame_equals_command(v, hso_render, "view=anterior&el=0&w=128&h=96", TF, tmp, "--view anterior")
            right, up, back = camera_of(headers)
            # Without a frame the index axes are taken as LPS: anterior looks from -y, head (+z) up.
            check("the anterior view's camera: eye at -y, +z up, +x to the right",
                  max(abs(a - b) for a, b in zip(back + up + right, [0, -1, 0, 0, 0, 1, 1, 0, 0])) < 1e-5,
                  headers["X-HSO-Camera"])
            clip_q = "view=anterior&el=0&w=128&h=128&clip=1,0,0,-51.25"
            png, _ = frame_equals_command(v, hso_render, clip_q, TF, tmp, "--clip 1 0 0 -51.25")
            w, h, ch, rows = png_pixels(png)
            left = all(rows[y][ch * x:ch * x + 3] == b"\0\0\0" for y in range(h) for x in range(w // 2 - 1))
            right_side = any(rows[y][ch * x:ch * x + 3] != b"\0\0\0" for y in range(h) for x in range(w // 2 + 1, w))
            check("a clip plane through the centre, normal +x, removes the image's left half", left and right_side)
            frame_equals_command(v, hso_render, "az=10&w=128&h=128&shade=1&clip=0,0.6,0.8,-70;1,1,0,-60&crop=10,90,0,93,20,120",
                                 TF, tmp, "--crop 10 90 0 93 20 120")

            # Slices: the xy pane at z = 80, windowed 0 .. 255, is the raw slice itself.
            status, _, png = v.request("/api/slice?pane=0&index=80&lo=0&hi=255", body=b"")
            w, h, ch, rows = png_pixels(png) if status == 200 else (0, 0, 0, [])
            check("a slice is a PNG of the pane's size", status == 200 and (w, h) == (103, 94), f"{status} {w}x{h}")
            samples = [(3, 5), (50, 47), (90, 20)]
            got = [rows[y][ch * x] for x, y in samples] if rows else []
            want = [raw_voxel(data, x, y, 80) for x, y in samples]
            check("the xy slice's pixels are the voxels, grey", got == want, f"{got} vs {want}")
            status, _, png = v.request("/api/slice?pane=0&index=80&lo=100&hi=101", body=b"")
            _, _, ch, rows = png_pixels(png)
            got = [rows[y][ch * x] for x, y in samples]
            check("a narrow window makes it black and white", got == [0 if g <= 100 else 255 for g in want], f"{got} {want}")
            status, _, body = v.request("/api/voxel?x=50&y=47&z=80")
            voxel = json.loads(body) if status == 200 else {}
            check("a voxel's value and world position", voxel.get("value") == want[1]
                  and voxel.get("world") == [50, 47, 80], str(voxel))

            for path, body, code, fragment in [
                    ("/api/frame?view=front", TF, 400, "parameter 'view': 'front' is not one of"),
                    ("/api/frame?mode=max", TF, 400, "parameter 'mode': 'max' is not one of composite|mip|minip"),
                    ("/api/frame?mode=mip&shade=1", TF, 400, "takes no shading"),
                    ("/api/frame?clip=1,0,0", TF, 400, "expected 4 values"),
                    ("/api/frame?clip=0,0,0,1", TF, 400, "normal is zero"),
                    ("/api/frame?clip=" + ";".join(["1,0,0,0"] * 7), TF, 400, "at most 6 planes"),
                    ("/api/frame?crop=0,102,0,93,0,161", TF, 400, "z voxels 0 .. 161 are not within 0 .. 160"),
                    ("/api/frame?crop=5,4,0,1,0,1", TF, 400, "x voxels 5 .. 4"),
                    ("/api/frame?crop=0.5,4,0,1,0,1", TF, 400, "whole voxel numbers"),
                    ("/api/frame?labelopacity=0.5", TF, 400, "for label maps"),
                    ("/api/slice?pane=3&index=0&lo=0&hi=1", b"", 400, "parameter 'pane'"),
                    ("/api/slice?pane=0&index=161&lo=0&hi=1", b"", 400, "outside 0 .. 160"),
                    ("/api/slice?pane=0&index=1", b"", 400, "'lo' and 'hi'"),
                    ("/api/slice?pane=0&index=1&lo=0&hi=1", TF, 400, "takes no body"),
                    ("/api/voxel?x=1&y=2", None, 400, "'x', 'y' and 'z'"),
                    ("/api/voxel?x=1&y=2&z=999", None, 400, "outside [0, 160]")]:
                status, _, text = v.request(path, body=body)
                check(f"{path} is refused", status == code and fragment.encode() in text, f"{status} {text!r}")

        # --- with a patient frame: x to the right, y to the front ---------------------------------
        nhdr = oriented_tooth(tmp, data)
        with View(hso_view, nhdr) as v:
            info = json.loads(v.request("/api/info")[2])
            check("the header's frame is the page's", info["orientation"]["patient"] is True
                  and info["orientation"]["axes"] == "RAS", str(info["orientation"]))
            panes = {p["name"]: p for p in info["panes"]}
            check("its panes are axial, coronal and sagittal", list(panes) == ["axial", "coronal", "sagittal"], str(list(panes)))
            a = panes.get("axial", {})
            # Radiological: the patient's right on the image's left; x runs to the right, so flipped.
            check("the axial pane: normal z, x flipped (R on the left), y flipped (A at the top)",
                  (a.get("normal"), a.get("across"), a.get("across_flip"), a.get("down"), a.get("down_flip")) == (2, 0, True, 1, True)
                  and (a["left"], a["right"], a["top"], a["bottom"]) == ("R", "L", "A", "P"), str(a))
            s = panes.get("sagittal", {})
            check("the sagittal pane: anterior on the left, head up",
                  (s.get("normal"), s.get("across"), s["left"], s["right"], s["top"], s["bottom"]) == (0, 1, "A", "P", "S", "I"),
                  str(s))
            status, _, png = v.request("/api/slice?pane=0&index=80&lo=0&hi=255", body=b"")
            _, _, ch, rows = png_pixels(png)
            # Pixel (col, row) of the flipped axial pane is voxel (102 - col, 93 - row).
            got = [rows[93 - y][ch * (102 - x)] for x, y in samples]
            check("the axial slice is the xy slice turned round", got == want, f"{got} vs {want}")
            _, headers = frame_equals_command(v, hso_render, "view=anterior&el=0&w=128&h=96", TF, tmp, "--view anterior")
            right, up, back = camera_of(headers)
            check("the anterior view's camera looks from the patient's front (world -y)",
                  max(abs(a - b) for a, b in zip(back + up + right, [0, -1, 0, 0, 0, 1, 1, 0, 0])) < 1e-5,
                  headers["X-HSO-Camera"])

        # --- a label map ----------------------------------------------------------------------------
        volume, table = label_map(tmp)
        with View(hso_view, volume, "--labels", table) as v:
            info = json.loads(v.request("/api/info")[2])
            entries = info.get("labels", {}).get("entries", [])
            check("the label table is listed with names, colours and visibility",
                  [(e["label"], e["name"], e["visible"]) for e in entries]
                  == [(0, "background", True), (1, "sphere", True), (2, "box", True), (3, "slab", True), (7, "unused", True)]
                  and tuple(round(c * 255) for c in entries[1]["rgba"][:3]) == LABEL_COLOURS[1] and "presets" not in info,
                  str(entries[:2]))
            lines = [f'{e["label"]} {" ".join(str(round(c * 255)) for c in e["rgba"][:3])} {e["rgba"][3]} 1 1 "{e["name"]}"'
                     for e in entries]
            page_table = ("\n".join(lines) + "\n").encode()
            shown, _ = frame_equals_command(v, hso_render, "az=30&w=128&h=128", page_table, tmp, "--labels view-labels.txt")
            hidden_table = page_table.replace(b' 1 1 "sphere"', b' 0 1 "sphere"')
            hidden, _ = frame_equals_command(v, hso_render, "az=30&w=128&h=128&labelopacity=0.5", hidden_table, tmp,
                                             "--label-opacity 0.5")
            # Slicer's own table gives the same picture as the page's ITK-SNAP form of it.
            subprocess.run([hso_render, volume, "--labels", table, "--azimuth", "30", "--size", "128x128",
                            "-o", os.path.join(tmp, "direct.png"), "--quiet"], check=True, timeout=120)
            with open(os.path.join(tmp, "direct.png"), "rb") as f:
                check("the page's table renders as the --labels file itself", f.read() == shown)

            def colours(png):
                _, _, ch, rows = png_pixels(png)
                return {tuple(r[i:i + 3]) for r in rows for i in range(0, len(r), ch)}
            check("hiding the sphere removes its colour", LABEL_COLOURS[1] in colours(shown)
                  and LABEL_COLOURS[1] not in colours(hidden))
            status, _, png = v.request("/api/slice?pane=0&index=16", body=page_table)
            _, _, ch, rows = png_pixels(png)
            # The xy pane at z = 16: the sphere's centre (14, 18), the box at (30, 18), background at (2, 2).
            got = [tuple(rows[y][ch * x:ch * x + 3]) for x, y in [(14, 18), (30, 18), (2, 2)]]
            check("a label map's slice shows each label's colour", got == [LABEL_COLOURS[1], LABEL_COLOURS[2], (0, 0, 0)], str(got))
            status, _, png = v.request("/api/slice?pane=0&index=16", body=hidden_table)
            _, _, ch, rows = png_pixels(png)
            check("and not a hidden label's", tuple(rows[18][ch * 14:ch * 14 + 3]) == (0, 0, 0))
            for path, body, fragment in [("/api/frame?mode=mip", page_table, "a label map is composited"),
                                         ("/api/frame", TF, "the page's label table"),
                                         ("/api/slice?pane=0&index=1&lo=0&hi=1", page_table, "coloured by its label table")]:
                status, _, text = v.request(path, body=body)
                check(f"label map: {path} is refused", status == 400 and fragment.encode() in text, f"{status} {text!r}")
        # An ITK-SNAP file's hidden label starts hidden, with its own opacity kept for showing it.
        itk = os.path.join(tmp, "labels.txt")
        with open(itk, "w") as f:
            f.write('1 230 80 60 1 1 1 "sphere"\n2 60 160 230 0.5 0 1 "box # hidden"\n')
        with View(hso_view, volume, "--labels", itk, "--label-opacity", "0.5") as v:
            info = json.loads(v.request("/api/info")[2])["labels"]
            check("an ITK-SNAP table: names with their '#', the visible flag, the file's opacity, the opacity scale",
                  [(e["name"], e["visible"], e["rgba"][3]) for e in info["entries"]]
                  == [("sphere", True, 1), ("box # hidden", False, 0.5)] and info["opacity"] == 0.5, str(info))
        for args, fragment in [([volume, "--labels", table, "--tf", "ramp"], "takes no --tf"),
                               ([volume, "--label-opacity", "0.5"], "needs --labels"),
                               ([volume, "--labels", os.path.join(tmp, "none.ctbl")], "none.ctbl")]:
            r = subprocess.run([hso_view, *args, "--no-browser"], capture_output=True, text=True, timeout=60)
            check(f"hso-view {' '.join(os.path.basename(a) for a in args[1:])} fails with a message",
                  r.returncode != 0 and fragment in r.stderr, f"{r.returncode} {r.stderr!r}")
    print(f"{len(failures)} failures" if failures else "all passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
