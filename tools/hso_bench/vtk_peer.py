#!/usr/bin/python3
"""hso-bench's VTK peer: renders one hso-bench scene with VTK 9 and reports its images and times.

hso-bench (experiment_peers.cpp) runs this as a child process, under xvfb-run with Debian's
/usr/bin/python3 (which has python3-vtk9):

    vtk_peer.py SCENE.json OUT_DIR

SCENE.json (written by hso-bench, see peer_scene.cpp) holds the volume (its .raw.gz path, dims,
voxel type, spacing), the transfer function's control points, the camera hso renders with,
image size, threads, shading, the mapper and the steps. For each step this renders `warmup`
untimed frames and `frames` timed ones, then writes OUT_DIR/step_<i>.f32: the last frame as
width x height x RGBA float32, row 0 at the top, colour PREMULTIPLIED by alpha (hso's format),
and prints one JSON object on standard output with the times in milliseconds per step.

Times: `raycast_ms` is the mapper's own work, from its VolumeMapperRenderStartEvent to its
VolumeMapperRenderEndEvent (for the fixed-point mapper that is the ray casting and the
compositing of its image into the window); `frame_ms` is the wall time of the whole
vtkRenderWindow.Render() call.

Image: the window holds 8-bit RGB. Alpha is recovered by rendering the last frame twice,
over black (rgb = premultiplied colour) and over white (rgb = colour + (1 - alpha)), so
alpha = 1 - (white - black). Both are 8-bit, so the image carries quantisation noise of
about 1/255 in lit pixels; hso-bench reports it as the image's floor.
"""
import gzip
import json
import os
import sys
import time


def fail(message):
    sys.stderr.write("vtk_peer.py: " + message + "\n")
    sys.exit(1)


try:
    import numpy as np
    import vtk
    from vtk.util import numpy_support
except ImportError as e:  # hso-bench turns this into its "install python3-vtk9" message
    fail("cannot import VTK or numpy (%s); install python3-vtk9" % e)


def load_volume(scene):
    v = scene["volume"]
    dtype = {"uint8": np.uint8, "uint16": "<u2"}[v["type"]]
    nx, ny, nz = v["dims"]
    with gzip.open(v["path"], "rb") as f:
        raw = np.frombuffer(f.read(), dtype=dtype)
    if raw.size != nx * ny * nz:
        fail("%s holds %d voxels, not %d" % (v["path"], raw.size, nx * ny * nz))
    image = vtk.vtkImageData()
    image.SetDimensions(nx, ny, nz)
    # Voxel (i, j, k) at (i, j, k) * spacing, as in hso (hso's box reaches half a voxel
    # further on each side; VTK's ends at the outer voxel centres).
    image.SetSpacing(*v["spacing"])
    image.SetOrigin(0.0, 0.0, 0.0)
    array = numpy_support.numpy_to_vtk(raw.astype(raw.dtype.newbyteorder("=")), deep=True)
    image.GetPointData().SetScalars(array)  # x fastest, then y, then z: VTK's point order
    return image


def volume_property(scene):
    colour = vtk.vtkColorTransferFunction()
    opacity = vtk.vtkPiecewiseFunction()
    # hso's control points: linear between them, constant outside (VTK clamps likewise).
    for s, r, g, b, a in scene["control_points"]:
        colour.AddRGBPoint(s, r, g, b)
        opacity.AddPoint(s, a)
    p = vtk.vtkVolumeProperty()
    p.SetColor(colour)
    p.SetScalarOpacity(opacity)
    p.SetInterpolationTypeToLinear()
    # hso's opacity is per reference voxel (the smallest spacing) and corrected for the step
    # as 1 - (1 - a)^step: VTK's unit distance does the same correction.
    p.SetScalarOpacityUnitDistance(scene["opacity_unit_distance"])
    sh = scene["shading"]
    if sh["enabled"]:
        p.ShadeOn()
        p.SetAmbient(sh["ambient"])
        p.SetDiffuse(sh["diffuse"])
        p.SetSpecular(sh["specular"])
        p.SetSpecularPower(sh["specular_power"])
    else:
        p.ShadeOff()
    return p


def make_mapper(scene, image):
    kind = scene["mapper"]
    if kind == "fixed-point":
        m = vtk.vtkFixedPointVolumeRayCastMapper()
        m.SetNumberOfThreads(scene["threads"])
        m.SetImageSampleDistance(1.0)   # one ray per pixel, as hso
        m.SetAutoAdjustSampleDistances(0)
        m.SetLockSampleDistanceToInputSpacing(0)
    elif kind == "gpu":
        m = vtk.vtkGPUVolumeRayCastMapper()
        m.SetAutoAdjustSampleDistances(0)
        m.SetLockSampleDistanceToInputSpacing(0)
        m.SetUseJittering(0)
    else:
        fail("unknown mapper " + kind)
    m.SetBlendModeToComposite()
    m.SetInputData(image)
    return m


def set_camera(renderer, cam):
    c = renderer.GetActiveCamera()
    c.SetPosition(*cam["position"])
    c.SetFocalPoint(*cam["focal_point"])
    c.SetViewUp(*cam["view_up"])
    c.SetViewAngle(cam["view_angle"])      # vertical, as hso's fov_y
    c.SetParallelProjection(1 if cam["parallel"] else 0)
    c.SetParallelScale(cam["parallel_scale"])  # half the image height, as hso's view_height / 2
    c.OrthogonalizeViewUp()
    renderer.ResetCameraClippingRange()


def read_rgb(window, width, height):
    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.SetInputBufferTypeToRGB()
    grab.ReadFrontBufferOff()
    grab.Update()
    out = grab.GetOutput()
    pixels = numpy_support.vtk_to_numpy(out.GetPointData().GetScalars())
    rgb = pixels.reshape(height, width, 3).astype(np.float64) / 255.0
    return rgb[::-1]  # VTK's row 0 is the bottom; hso's is the top


def main():
    if len(sys.argv) != 3:
        fail("usage: vtk_peer.py SCENE.json OUT_DIR")
    with open(sys.argv[1]) as f:
        scene = json.load(f)
    out_dir = sys.argv[2]
    width = height = scene["size"]

    t0 = time.perf_counter()
    image = load_volume(scene)
    load_ms = (time.perf_counter() - t0) * 1e3

    mapper = make_mapper(scene, image)
    volume = vtk.vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(volume_property(scene))
    renderer = vtk.vtkRenderer()
    renderer.AddVolume(volume)
    renderer.SetBackground(0.0, 0.0, 0.0)
    renderer.SetBackgroundAlpha(0.0)
    # A headlight, as hso's shading (the light sits at the eye).
    renderer.RemoveAllLights()
    light = vtk.vtkLight()
    light.SetLightTypeToHeadlight()
    light.SetIntensity(1.0)
    # hso adds ambient 0.25 of a white light; the fixed-point mapper scales its ambient term by
    # the light's ambient colour (VTK's default black: 25% darker surfaces), the GPU mapper ignores it.
    light.SetAmbientColor(1.0, 1.0, 1.0)
    renderer.AddLight(light)
    renderer.SetTwoSidedLighting(1)  # hso lights |n.v| (two-sided)
    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetMultiSamples(0)
    window.SetSize(width, height)
    window.AddRenderer(renderer)
    set_camera(renderer, scene["camera"])

    span = {}

    def started(obj, event):
        span["start"] = time.perf_counter()

    def ended(obj, event):
        span["end"] = time.perf_counter()

    mapper.AddObserver(vtk.vtkCommand.VolumeMapperRenderStartEvent, started)
    mapper.AddObserver(vtk.vtkCommand.VolumeMapperRenderEndEvent, ended)

    results = []
    for index, step in enumerate(scene["steps"]):
        mapper.SetSampleDistance(step * scene["opacity_unit_distance"])  # steps are in reference voxels
        frame_ms, raycast_ms = [], []
        for frame in range(scene["warmup"] + scene["frames"]):
            span.clear()
            renderer.SetBackground(0.0, 0.0, 0.0)
            t = time.perf_counter()
            window.Render()
            elapsed = (time.perf_counter() - t) * 1e3
            if frame >= scene["warmup"]:
                frame_ms.append(elapsed)
                if "start" in span and "end" in span:
                    raycast_ms.append((span["end"] - span["start"]) * 1e3)
        black = read_rgb(window, width, height)
        renderer.SetBackground(1.0, 1.0, 1.0)
        window.Render()
        white = read_rgb(window, width, height)
        alpha = np.clip(1.0 - (white - black).mean(axis=2), 0.0, 1.0)
        rgba = np.concatenate([black, alpha[:, :, None]], axis=2).astype(np.float32)
        path = os.path.join(out_dir, "step_%d.f32" % index)
        rgba.tofile(path)
        results.append({"step": step, "frame_ms": frame_ms, "raycast_ms": raycast_ms, "image": path})

    print(json.dumps({"vtk_version": vtk.vtkVersion.GetVTKVersion(), "mapper": scene["mapper"],
                      "renderer": window.ReportCapabilities().splitlines()[0:3] if scene["mapper"] == "gpu" else [],
                      "load_ms": load_ms, "steps": results}))


if __name__ == "__main__":
    main()
