"""Plain OpenCV-Python peer: contact-patch length and width from footprint scans.

Written independently of the C++ footprint analyser, from a verbal description of
the task only (no C++ read): the pipeline a competent engineer would write with
cv2 and numpy in an afternoon.  It never reads the truth when measuring.

  1. cv2.imread as grey; ink polarity from the page median (paper is the majority),
     inverted scans are flipped back so ink is dark.
  2. Background flattening: grey-level closing with a ~110 mm box on a 1/8 image
     (removes all ink), blurred, upsampled; the scan is divided by it.
  3. Otsu threshold -> ink mask.
  4. Closing with a 6 mm disc (wider than the 2-4 mm grooves) merges the patch,
     opening with a 6 mm disc cuts thin bridges to nearby drops and spatter;
     largest connected component; holes filled.
  5. Heading from the component's second moments (principal axis); extents are
     the spread of its outer contour along / across that axis (+1 px: contour
     points are pixel centres).
  6. Sub-pixel: at each of the four extreme points the flattened grey profile
     along the axis (mean of 7 parallel lines, bilinear) is searched +-0.4 mm for
     the outermost crossing of the Otsu level, linearly interpolated.

Usage: /usr/bin/python3 footprint_opencv.py --scale 0.1mm/px FILE...
       /usr/bin/python3 footprint_opencv.py [--scale 0.1mm/px] --check TRUTH.yaml
Prints 'FILE length_mm width_mm'; --check prints per-file errors and, last,
'worst over N scans: |dL| X mm, |dW| Y mm'.
"""
import argparse
import os
import re
import sys

import cv2
import numpy as np


CLOSE_MM = 5.0   # closing disc: wider than the widest groove (4 mm)
OPEN_MM = 7.0    # opening disc: wider than a paint drop (<= 6 mm), narrower than
                 # twice the tip radius of the flattest patch (W^2/2L >= 3.6 mm)


def flatten(grey):
    """Ink-dark grey image divided by its paper background (1.0 = paper)."""
    g = grey.astype(np.float32)
    if np.median(g) < cv2.threshold(grey, 0, 255, cv2.THRESH_OTSU)[0]:
        g = 255.0 - g                                   # negative scan: ink was bright
    small = cv2.resize(g, None, fx=0.125, fy=0.125, interpolation=cv2.INTER_AREA)
    k = cv2.getStructuringElement(cv2.MORPH_RECT, (137, 137))    # ~110 mm at 0.8 mm/px
    bg = cv2.GaussianBlur(cv2.morphologyEx(small, cv2.MORPH_CLOSE, k), (0, 0), 8)
    bg = cv2.resize(bg, (g.shape[1], g.shape[0]), interpolation=cv2.INTER_LINEAR)
    return g / np.maximum(bg, 1.0)


def refine(flat, level, p, e, lines=3, reach=4.0, step=0.1):
    """Outermost crossing of `level` along unit vector e near point p (px)."""
    t = np.arange(-reach, reach + step / 2, step, dtype=np.float32)
    off = np.arange(-lines, lines + 1, dtype=np.float32)
    n = np.array([-e[1], e[0]], np.float32)
    mx = (p[0] + t[None, :] * e[0] + off[:, None] * n[0]).astype(np.float32)
    my = (p[1] + t[None, :] * e[1] + off[:, None] * n[1]).astype(np.float32)
    prof = cv2.remap(flat, mx, my, cv2.INTER_LINEAR).mean(axis=0)
    ink = np.nonzero(prof < level)[0]
    if len(ink) == 0 or ink[-1] == len(t) - 1:
        return 0.0
    i = ink[-1]                                        # last ink sample going outward
    f = (level - prof[i]) / (prof[i + 1] - prof[i])
    return float(t[i] + f * step)


def measure(path, scale):
    grey = cv2.imread(path, cv2.IMREAD_GRAYSCALE)
    if grey is None:
        raise SystemExit(f"cannot read {path}")
    flat = flatten(grey)
    f8 = np.clip(flat * 200.0, 0, 255).astype(np.uint8)
    level8, mask = cv2.threshold(f8, 0, 255, cv2.THRESH_BINARY_INV + cv2.THRESH_OTSU)
    def disc(d_mm):
        r = int(round(d_mm / 2 / scale))
        return cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * r + 1, 2 * r + 1))
    mask = cv2.morphologyEx(mask, cv2.MORPH_CLOSE, disc(CLOSE_MM))
    mask = cv2.morphologyEx(mask, cv2.MORPH_OPEN, disc(OPEN_MM))
    n, lab, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    if n < 2:
        return float("nan"), float("nan")
    big = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
    comp = (lab == big).astype(np.uint8)
    cont = max(cv2.findContours(comp, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)[0],
               key=cv2.contourArea)
    comp[:] = 0
    cv2.drawContours(comp, [cont], -1, 1, cv2.FILLED)  # fill holes
    m = cv2.moments(comp, binaryImage=True)
    c = np.array([m["m10"] / m["m00"], m["m01"] / m["m00"]])
    th = 0.5 * np.arctan2(2 * m["mu11"], m["mu20"] - m["mu02"])
    axes = [np.array([np.cos(th), np.sin(th)]), np.array([-np.sin(th), np.cos(th)])]
    pts = cont[:, 0, :].astype(np.float64)
    level = level8 / 200.0
    ext = []
    for e in axes:
        proj = (pts - c) @ e
        span = 0.0
        for sgn, k in ((1.0, proj.argmax()), (-1.0, proj.argmin())):
            near = np.abs(proj - proj[k]) < 0.75           # points on the extreme
            p = pts[near].mean(axis=0) + 0.5 * sgn * e   # outer edge of that pixel
            span += sgn * ((p - c) @ e) + refine(flat, level, p, sgn * e)
        ext.append(span * scale)
    L, W = max(ext), min(ext)
    return L, W


def parse_scale(text):
    m = re.fullmatch(r"\s*([0-9.eE+-]+)\s*(mm/px|mm)?\s*", text)
    if not m:
        raise SystemExit(f"bad --scale {text!r}, expected e.g. 0.1mm/px")
    return float(m.group(1))


def main(argv):
    ap = argparse.ArgumentParser(description="plain OpenCV footprint L/W peer")
    ap.add_argument("--scale", default="0.1mm/px")
    ap.add_argument("--check", metavar="TRUTH.yaml")
    ap.add_argument("files", nargs="*")
    a = ap.parse_args(argv[1:])
    scale = parse_scale(a.scale)
    if a.check:
        import yaml
        with open(a.check) as f:
            truth = yaml.safe_load(f)
        root = os.path.dirname(os.path.abspath(a.check))
        worst = [0.0, 0.0]
        for s in truth["scans"]:
            L, W = measure(os.path.join(root, s["file"]), scale)
            dL, dW = L - s["length_mm"], W - s["width_mm"]
            worst = [max(worst[0], abs(dL)), max(worst[1], abs(dW))]
            print(f"{s['file']} {L:.3f} {W:.3f} truth {s['length_mm']:.3f} {s['width_mm']:.3f}"
                  f" dL {dL:+.3f} dW {dW:+.3f}")
        print(f"worst over {len(truth['scans'])} scans: |dL| {worst[0]:.3f} mm, |dW| {worst[1]:.3f} mm")
        return 0
    if not a.files:
        ap.error("no files")
    for f in a.files:
        L, W = measure(f, scale)
        print(f"{f} {L:.3f} {W:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
