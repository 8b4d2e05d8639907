#!/usr/bin/python3
"""What one step of reuse along the shot costs, without noise: the reference of frame F − 1 (from
scripts/bench-flicker.sh, hundreds of passes per frame) carried to frame F the way
shaders/accumulate_reproject.comp carries an estimate, against frame F's own reference.

Whatever error this leaves is the floor of reuse along a moving camera: the history of a pixel
is always such a resampled image, whatever the samples. The reprojection is restated here from
the shader's comments (a second implementation, so the two can be checked against each other):
the new hit projected into the old camera, the four texels around it kept where they saw the
same point (normal within ~25°, on the tangent plane within 2 pixel footprints, and, with
--distance, within that many footprints of the point), the bilinear weights renormalized over
those kept. The surface-id test is left out (the EXR position layer has no id): the normal test
stands in for it. Nearest-tap and Catmull-Rom resampling are measured beside it.

Needs Debian's python3-numpy, python3-openimageio and python3-yaml, for Debian's own Python
(/usr/bin/python3; not the project's setup: a diagnosis, not a test). Renders the two frames'
G-buffers itself.

Usage: scripts/diagnose-reprojection.py [--size 96] [--frame 24] [--out out/flicker/96]
"""
import argparse
import os
import subprocess
import sys
import tempfile

try:
    import numpy as np
    import OpenImageIO as oiio
    import yaml
except ImportError as e:
    sys.exit(f"diagnose-reprojection: {e.name} is missing from {sys.executable}: apt-get install "
             "python3-numpy python3-openimageio python3-yaml, and run it with /usr/bin/python3")

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
STRATA = os.path.join(ROOT, "build", "app", "strata")
SHOT = os.path.join(ROOT, "graphs", "shot-orbit.yaml")


def read(path):
    inp = oiio.ImageInput.open(path)
    if not inp:
        sys.exit(f"diagnose-reprojection: cannot read {path}")
    spec = inp.spec()
    data = inp.read_image(0, 0, 0, spec.nchannels, oiio.FLOAT)
    attrs = {a.name: a.value for a in spec.extra_attribs}
    inp.close()
    return data, list(spec.channelnames), attrs


def layer(path, name):
    data, names, _ = read(path)
    idx = [i for i, n in enumerate(names) if n.startswith(name + ".")][:3]
    if not idx:
        sys.exit(f"diagnose-reprojection: no layer {name} in {path}")
    return data[:, :, idx]


def camera(graph, attrs):
    """The orbit camera of frame attrs (its tracks) over the graph's own values
    (nodes/camera.cpp's convention, restated)."""
    cam = graph["nodes"]["cam"]

    def value(name, default):
        key = f"strata:track:cam.{name}"
        return float(attrs[key]) if key in attrs else float(cam.get(name, default))

    az, el = np.radians(value("azimuth", 0)), np.radians(value("elevation", 0))
    target = np.array(cam.get("target", [0, 0, 0]), float)
    pos = target + value("distance", 2.4) * np.array(
        [np.cos(el) * np.sin(az), np.cos(el) * np.cos(az), np.sin(el)])
    forward = (target - pos) / np.linalg.norm(target - pos)
    right = np.cross(forward, [0, 0, 1])
    right /= np.linalg.norm(right)
    return pos, forward, right, np.cross(right, forward), np.tan(np.radians(value("fov", 30)) / 2)


def catmull_rom(t):
    t2, t3 = t * t, t * t * t
    return [-0.5 * t3 + t2 - 0.5 * t, 1.5 * t3 - 2.5 * t2 + 1, -1.5 * t3 + 2 * t2 + 0.5 * t,
            0.5 * t3 - 0.5 * t2]


def reproject(prev, geo_prev, geo_new, cam_prev, size, distance, kind, prev_var=None):
    """prev (H×W×3) carried to the new frame; returns the image, where it has history and, with
    prev_var (the per-pixel variance of prev as an estimate), the carried image's variance."""
    P, N = geo_new
    Pp, Np = geo_prev
    pos, forward, right, up, tan_half = cam_prev
    hit = np.abs(N).sum(axis=2) > 0.5
    hit_prev = np.abs(Np).sum(axis=2) > 0.5
    d = P - pos
    z = d @ forward
    z = np.where(z > 0, z, np.nan)
    sx, sy = (d @ right) / (z * tan_half), (d @ up) / (z * tan_half)
    f = np.stack([(sx + 1) * 0.5, (1 - sy) * 0.5], axis=2) * size - 0.5
    i0 = np.floor(np.nan_to_num(f, nan=-10)).astype(int)
    t = f - i0
    footprint = 2 * z * tan_half / size

    def tap(ox, oy):
        qx, qy = i0[:, :, 0] + ox, i0[:, :, 1] + oy
        inside = (qx >= 0) & (qy >= 0) & (qx < size) & (qy < size) & hit
        cx, cy = np.clip(qx, 0, size - 1), np.clip(qy, 0, size - 1)
        Q, M = Pp[cy, cx], Np[cy, cx]
        ok = inside & hit_prev[cy, cx] & ((N * M).sum(axis=2) >= 0.9)
        ok &= np.abs(((Q - P) * N).sum(axis=2)) <= 2 * footprint
        if distance:
            ok &= np.linalg.norm(Q - P, axis=2) <= distance * footprint
        return ok, prev[cy, cx], var[cy, cx]

    var = prev_var if prev_var is not None else np.zeros_like(prev)
    bilinear_sum, weight = np.zeros_like(prev), np.zeros(prev.shape[:2])
    var_sum = np.zeros_like(prev)
    nearest, nearest_var = np.zeros_like(prev), np.zeros_like(prev)
    nearest_w = np.zeros(prev.shape[:2])
    for ox in (0, 1):
        for oy in (0, 1):
            ok, v, vv = tap(ox, oy)
            w = (t[:, :, 0] if ox else 1 - t[:, :, 0]) * (t[:, :, 1] if oy else 1 - t[:, :, 1])
            w = np.where(ok & (w > 0), w, 0)
            bilinear_sum += w[:, :, None] * v
            var_sum += (w * w)[:, :, None] * vv
            weight += w
            better = w > nearest_w
            nearest = np.where(better[:, :, None], v, nearest)
            nearest_var = np.where(better[:, :, None], vv, nearest_var)
            nearest_w = np.where(better, w, nearest_w)
    has = weight > 1e-4
    if kind == "nearest":
        return nearest, has, nearest_var
    W = np.maximum(weight, 1e-4)[:, :, None]
    out = np.where(has[:, :, None], bilinear_sum / W, 0)
    out_var = np.where(has[:, :, None], var_sum / (W * W), 0)
    if kind == "catmull-rom":
        # Where all 16 texels saw the point; elsewhere the bilinear result, as TAA falls back.
        wx, wy = catmull_rom(t[:, :, 0]), catmull_rom(t[:, :, 1])
        cubic, cubic_var, all_ok = np.zeros_like(prev), np.zeros_like(prev), has.copy()
        for j in range(4):
            for i in range(4):
                ok, v, vv = tap(i - 1, j - 1)
                all_ok &= ok
                cubic += (wx[i] * wy[j])[:, :, None] * v
                cubic_var += ((wx[i] * wy[j]) ** 2)[:, :, None] * vv
        out = np.where(all_ok[:, :, None], cubic, out)
        out_var = np.where(all_ok[:, :, None], cubic_var, out_var)
    return out, has, out_var


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--size", type=int, default=96)
    ap.add_argument("--frame", type=int, default=24)
    ap.add_argument("--out", default=None, help="bench-flicker's folder (out/flicker/SIZE)")
    a = ap.parse_args()
    out = a.out or os.path.join(ROOT, "out", "flicker", str(a.size))
    ref = os.path.join(out, "ref", "f.%04d.exr")
    for f in (a.frame - 1, a.frame):
        if not os.path.exists(ref % f):
            sys.exit(f"diagnose-reprojection: no {ref % f}: run scripts/bench-flicker.sh first")
    graph = yaml.safe_load(open(SHOT))
    with tempfile.TemporaryDirectory() as tmp:
        # The shot's G-buffers at the same frames and size as the reference.
        text = open(SHOT).read().splitlines()
        text = [("    layers: [{input: hit.position, name: P}, {input: hit.normal, name: N}]"
                 if line.startswith("    layers: [diffuse_dn") else line) for line in text]
        text = [("    path: g.exr" if line.startswith("    path: shot-orbit.exr") else line)
                for line in text]
        g = os.path.join(tmp, "geo.yaml")
        open(g, "w").write("\n".join(l for l in text if not l.startswith("    png:")) + "\n")
        subprocess.run([STRATA, "render", g, "--shot", "--range", f"{a.frame - 1}-{a.frame}",
                        "--size", f"{a.size}x{a.size}", "--no-mp4", "--reuse", "0", "--passes",
                        "1", "-o", tmp], check=True, stdout=subprocess.DEVNULL)
        geo = {f: (layer(os.path.join(tmp, "g.%04d.exr" % f), "P"),
                   layer(os.path.join(tmp, "g.%04d.exr" % f), "N")) for f in (a.frame - 1, a.frame)}
        attrs = read(os.path.join(tmp, "g.%04d.exr" % (a.frame - 1)))[2]
    cam_prev = camera(graph, attrs)
    print(f"Frame {a.frame - 1}'s reference carried to frame {a.frame} at {a.size}², against "
          f"frame {a.frame}'s, on the pixels that keep history: the RMSE with both references'\n"
          f"noise taken out (their variance layers; in brackets, the noise taken out) and the "
          f"ratio of the means.")
    print(f"{'layer':10} {'resampling':12} {'distance':>8} {'pixels':>7} {'RMSE':>17} {'mean':>7}")

    def rmse(e2, noise):
        return f"{np.sqrt(max(e2 - noise, 0)):8.4f} ({np.sqrt(noise):6.4f})"

    for name in ("diffuse", "specular", "ao", "scatter"):
        prev, cur = layer(ref % (a.frame - 1), name), layer(ref % a.frame, name)
        prev_var, cur_var = layer(ref % (a.frame - 1), name + "_var"), layer(ref % a.frame,
                                                                             name + "_var")
        hit = np.abs(geo[a.frame][1]).sum(axis=2) > 0.5
        same = ((prev - cur)[hit] ** 2).mean()
        print(f"{name:10} {'none (same pixel)':21} {hit.sum():7d} "
              f"{rmse(same, (prev_var + cur_var)[hit].mean())}")
        for kind in ("bilinear", "nearest", "catmull-rom"):
            for distance in (0, 1.5):
                img, has, var = reproject(prev, geo[a.frame - 1], geo[a.frame], cam_prev, a.size,
                                          distance, kind, np.maximum(prev_var, 0))
                e2 = ((img - cur)[has] ** 2).mean()
                noise = (var + np.maximum(cur_var, 0))[has].mean()
                print(f"{name:10} {kind:12} {distance or '-':>8} {has.sum():7d} {rmse(e2, noise)} "
                      f"{img[has].sum() / cur[has].sum():7.4f}")


if __name__ == "__main__":
    main()
