"""Seeded generator of synthetic tyre-footprint scans with a known truth.

Written independently of the C++ footprint analyser, from a verbal description of
the task only (painted motorcycle tyre pressed on paper, A4 scan at 0.1 mm/px).

Truth.  The contact patch is the super-ellipse  |2u/L|^n + |2v/W|^n <= 1  in the
patch frame (u along the rolling direction, v across, origin at the patch centre).
length_mm = L and width_mm = W are the full extents of that contact boundary along
u and v.  Ink exists only where the tyre touched (rho <= 1, rho = super-ellipse
radius); outside the boundary the paper is bare except for separate stray paint.
heading_deg is the angle of the u axis (an axis, so mod 180) from the image +x
axis (columns, to the right), counter-clockwise as the image is viewed, i.e. the
direction vector in pixel coordinates (col, row) is (cos h, -sin h); nominal 90
(rolling direction along the page's long side) +- 15.  Pixel (row r, col c)
covers x in [c, c+1), y in [r, r+1) px; x_mm = 0.1 x, y_mm = 0.1 y, centre_mm is
in that frame (origin at the top-left corner of the page).

Faded edge.  With d = the distance (mm) inside the boundary, the ink transfer is
  t(d) = t_edge + (1 - t_edge) * smoothstep(d / b),   0 < d;   t = 0 outside,
with band width b = b_u (tips, 3-9 mm) blended to b_v (sides, 2-5 mm) by the
normal's direction and modulated +-30 % around the outline, and t_edge (the
transfer right at the boundary) 0.20-0.50, also modulated around the outline
(clipped to [0.2, 0.6]).  On top, patchy ink: multiplicative blotches (1.5 mm and
0.5 mm noise, +-25..40 % in the band, +-6 % in the core, clipped to [0.75, 1.3])
and a paper-grain dot screen (half the coverage is a soft binary dot at grain
0.12 mm), so the band looks speckled and uneven.  The mean transfer never drops
below 0.15 of full ink at the boundary (0.10 within 0.4 mm of a groove mouth,
see shoulders below): a careful human sees a faint but definite
speckled rim that ends abruptly on bare paper, and that end is the truth.  The
boundary is anti-aliased analytically (signed distance / pixel).  Grooves (ink 0,
with 35 % fainter 0.4 mm shoulders) cut through the patch and may cross the
outline, but the pattern offset is drawn (up to 60 tries) so that no groove
covers the four extremes of the outline: params.grooves.printed_length_mm /
printed_width_mm give the extents of the outline parts that lie on land (a
human's printed extents) and equal L, W to < 0.005 mm unless a scan notes
otherwise (a groove at a tip could hide up to ~0.5 mm of L).

Tread: chevron, staggered-V or slanted (parallel across the tread) groove families,
2-4 mm wide, slightly curved, 27-63 deg to the cross direction, reaching or
stopping short of the edge, optional short shoulder grooves; the pitch is solved
for a target void ratio 0.15-0.4 (params.grooves, with the achieved void_ratio).

Clutter: drops (1-6 mm) near the patch (gap 1.5-12 mm from the boundary, half of
them aimed at the four extremes), drops elsewhere, spatter fans of tiny dots, 0-2
large faint streaky smears and occasionally a large blob; every stray pixel is at
least 1 mm (smears 3 mm) outside the contact boundary.  Paper: off-white with
fibre texture, a mild (3-8 %) lighting gradient, Gaussian scanner blur (0.6-1.4
px, slightly anisotropic), sensor noise, 8-bit; grey, colour (ink colour on
off-white paper, BGR) or inverted (negative) scans; some saved as JPEG (q 70-92).

Usage: /usr/bin/python3 footprint_scans.py OUTDIR --count N --seed S
"""
import argparse
import math
import os

import cv2
import numpy as np
import yaml
from scipy.special import ndtr

S = 0.1                      # mm per px
PAGE_W, PAGE_H = 2100, 2970  # px: A4 portrait at 0.1 mm/px
INKS = {                     # per-channel absorbance factor, BGR order
    "black": (0.92, 0.92, 0.90), "dark_blue": (0.55, 0.85, 0.92),
    "blue": (0.25, 0.70, 0.88), "red": (0.85, 0.80, 0.12),
    "green": (0.80, 0.35, 0.75), "purple": (0.35, 0.85, 0.55),
    "brown": (0.90, 0.75, 0.55),
}


def smooth_noise(rng, shape, sigma):
    """Zero-mean unit-std white noise low-passed with a Gaussian of sigma px."""
    h, w = shape
    k = max(1, int(sigma / 2.5))            # generate coarse and upsample if wide
    hc, wc = h // k + 3, w // k + 3
    z = rng.standard_normal((hc, wc)).astype(np.float32)
    z = cv2.GaussianBlur(z, (0, 0), sigma / k, borderType=cv2.BORDER_REFLECT)
    if k > 1:
        z = cv2.resize(z, (wc * k, hc * k), interpolation=cv2.INTER_CUBIC)
    z = z[:h, :w]
    return (z - z.mean()) / (z.std() + 1e-12)


def smoothstep(x):
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


class Patch:
    """Super-ellipse geometry; u, v in mm in the patch frame."""

    def __init__(self, L, W, n, heading_deg, cx, cy):
        self.L, self.W, self.n, self.cx, self.cy = L, W, n, cx, cy
        h = math.radians(heading_deg)
        self.c, self.s = math.cos(h), math.sin(h)

    def uv(self, x, y):
        dx, dy = x - self.cx, y - self.cy
        # u along (cos h, -sin h), v along (sin h, cos h)  (pixel coordinates)
        return dx * self.c - dy * self.s, dx * self.s + dy * self.c

    def xy(self, u, v):
        return self.cx + u * self.c + v * self.s, self.cy - u * self.s + v * self.c

    def fields(self, u, v):
        """rho, approximate signed distance d (mm, > 0 inside), normal angle."""
        n = self.n
        a = np.abs(u) * (2.0 / self.L)
        b = np.abs(v) * (2.0 / self.W)
        rho = (a ** n + b ** n) ** (1.0 / n)
        k = np.maximum(rho, 1e-9) ** (1.0 - n)
        gu = k * a ** (n - 1) * (2.0 / self.L)
        gv = k * b ** (n - 1) * (2.0 / self.W)
        g = np.maximum(np.hypot(gu, gv), 1e-9)
        return rho, (1.0 - rho) / g, np.arctan2(gv, gu)

    def dist(self, x, y):
        return self.fields(*self.uv(x, y))[1]

    def boundary(self, theta):
        """Boundary point (u, v) at parameter angle theta."""
        ct, st = np.cos(theta), np.sin(theta)
        return (self.L / 2 * np.sign(ct) * np.abs(ct) ** (2.0 / self.n),
                self.W / 2 * np.sign(st) * np.abs(st) ** (2.0 / self.n))


def groove_distance(u, v, fams, pitch):
    """Distance (mm) to the nearest groove centre line, minus its half width."""
    out = np.full(u.shape, np.inf)
    for f in fams:
        vv = np.abs(v) if f["side"] == "both" else (v if f["side"] == "+" else -v)
        fp = f["tan"] + 2.0 * f["curv"] * vv
        q = u - (f["tan"] * vv + f["curv"] * vv * vv) - f["phase"]
        qm = np.mod(q + pitch / 2, pitch) - pitch / 2
        dperp = np.abs(qm) / np.sqrt(1.0 + fp * fp)
        ex = np.maximum(0.0, np.maximum(vv - f["v_out"], f["v_in"] - vv))
        out = np.minimum(out, np.hypot(dperp, ex) - f["width"] / 2)
    return out


def make_grooves(rng, patch):
    L, W = patch.L, patch.W
    kind = rng.choice(["chevron", "staggered_v", "slanted"])
    w = rng.uniform(2.0, 4.0)
    tan = rng.uniform(0.5, 2.0) * rng.choice([-1, 1])
    curv = tan * rng.uniform(-0.6, 0.6) / W

    def fam(side, phase, v_in, v_out, t=tan, c=curv):
        return dict(side=side, tan=float(t), curv=float(c), phase=float(phase),
                    v_in=float(v_in), v_out=float(v_out),
                    width=float(w * rng.uniform(0.9, 1.1)))
    v_out = W * rng.uniform(0.35, 0.6)
    short = rng.random() < 0.4                   # short shoulder grooves in between
    s_in, s_out = W * rng.uniform(0.25, 0.33), W * rng.uniform(0.5, 0.6)
    if kind == "chevron":
        v_in = 0.0 if rng.random() < 0.5 else W * rng.uniform(0.04, 0.12)
        fams = [fam("both", 0.0, v_in, v_out)]
        if short:
            fams.append(fam("both", 0.5, s_in, s_out))
    else:                                        # one family per side, staggered
        t2 = tan if kind == "staggered_v" else -tan   # same tan on "-" side mirrors: a V
        v_in = W * rng.uniform(0.0, 0.2)
        fams = [fam("+", 0.0, v_in, v_out), fam("-", 0.5, v_in, W * rng.uniform(0.35, 0.6), t2)]
        if short:
            fams += [fam("+", 0.5, s_in, s_out), fam("-", 0.0, s_in, s_out, t2)]
    target = rng.uniform(0.15, 0.4)
    # void ratio on a 0.5 mm grid; phases are in units of pitch
    uu, vv = np.meshgrid(np.arange(-L / 2, L / 2, 0.5), np.arange(-W / 2, W / 2, 0.5))
    inside = patch.fields(uu, vv)[0] < 1.0
    pitch = 20.0
    for _ in range(6):
        fs = [dict(f, phase=f["phase"] * pitch) for f in fams]
        void = float(np.mean(groove_distance(uu[inside], vv[inside], fs, pitch) < 0))
        pitch = float(np.clip(pitch * void / target, 2.2 * w, 80.0))
    # pattern offset: keep the four extremes of the outline on land when possible
    bu, bv = patch.boundary(np.linspace(0, 2 * math.pi, 8000, endpoint=False))
    best = None
    for _ in range(60):
        off = rng.uniform(0, pitch)
        fs = [dict(f, phase=f["phase"] * pitch + off) for f in fams]
        land = groove_distance(bu, bv, fs, pitch) > 0.05
        pl = float(bu[land].max() - bu[land].min()) if land.any() else 0.0
        pw = float(bv[land].max() - bv[land].min()) if land.any() else 0.0
        if best is None or (L - pl) + (W - pw) < best[0]:
            best = ((L - pl) + (W - pw), fs, pl, pw)
        if best[0] < 0.005:
            break
    _, fams, pl, pw = best
    void = float(np.mean(groove_distance(uu[inside], vv[inside], fams, pitch) < 0))
    return dict(kind=str(kind), pitch_mm=pitch, width_mm=float(w), void_ratio=void,
                void_target=float(target), printed_length_mm=pl, printed_width_mm=pw,
                families=fams)


def angle_harmonics(rng, kmax=4):
    c = [(rng.normal(0, 0.5 / k), rng.uniform(0, 2 * math.pi)) for k in range(1, kmax + 1)]
    return lambda th: sum(a * np.cos(k * th + p) for k, (a, p) in enumerate(c, 1))


def render_patch(rng, A, patch, gro, ink_full, fade):
    """Adds the patch absorbance into A (full page, float32)."""
    # bounding box of the patch
    bu, bv = patch.boundary(np.linspace(0, 2 * math.pi, 721))
    bx, by = patch.xy(bu, bv)
    c0, c1 = int(bx.min() / S) - 10, int(bx.max() / S) + 11
    r0, r1 = int(by.min() / S) - 10, int(by.max() / S) + 11
    x = ((np.arange(c0, c1) + 0.5) * S)[None, :]
    y = ((np.arange(r0, r1) + 0.5) * S)[:, None]
    u, v = patch.uv(x, y)
    rho, d, nang = patch.fields(u, v)
    th = np.arctan2(v / patch.W, u / patch.L)
    b = (fade["b_u_mm"] * np.cos(nang) ** 2 + fade["b_v_mm"] * np.sin(nang) ** 2) \
        * np.exp(0.3 * fade["hb"](th))
    te = np.clip(fade["t_edge"] + 0.12 * fade["ht"](th), 0.2, 0.6)
    s = smoothstep(d / b)
    t = te + (1.0 - te) * s
    shape = u.shape
    blot = 0.6 * smooth_noise(rng, shape, 15.0) + 0.4 * smooth_noise(rng, shape, 5.0)
    amp = fade["patchiness"] * (1.0 - s) + 0.06 * s
    tm = np.clip(t * np.clip(1.0 + amp * blot, 0.75, 1.3), 0.0, 1.0)
    grain = ndtr(smooth_noise(rng, shape, 1.2))           # uniform-ish, 0.12 mm grain
    dot = 1.0 / (1.0 + np.exp(-(tm - grain) / 0.06))
    cov = 0.5 * tm + 0.5 * dot
    inside = np.clip(0.5 + d / S, 0.0, 1.0)
    dg = groove_distance(u, v, gro["families"], gro["pitch_mm"])
    land = np.clip(0.5 + dg / S, 0.0, 1.0)
    shoulder = 1.0 - 0.35 * np.exp(-np.maximum(dg, 0.0) / 0.4)
    core = 1.0 + 0.06 * smooth_noise(rng, shape, 100.0)
    a = ink_full * core * inside * land * shoulder * cov
    sub = A[r0:r1, c0:c1]
    np.maximum(sub, a.astype(np.float32), out=sub)


def render_blob(A, patch, cx, cy, a, b, ang, dens, harm, rim, clear):
    """Irregular elliptic drop; returns False (nothing drawn) if not clear of patch."""
    R = max(a, b) * 1.5 + 0.3
    c0, c1 = max(int((cx - R) / S), 0), min(int((cx + R) / S) + 2, PAGE_W)
    r0, r1 = max(int((cy - R) / S), 0), min(int((cy + R) / S) + 2, PAGE_H)
    if c1 <= c0 or r1 <= r0:
        return False
    x = ((np.arange(c0, c1) + 0.5) * S)[None, :]
    y = ((np.arange(r0, r1) + 0.5) * S)[:, None]
    ca, sa = math.cos(ang), math.sin(ang)
    p, q = (x - cx) * ca + (y - cy) * sa, -(x - cx) * sa + (y - cy) * ca
    phi = np.arctan2(q / b, p / a)
    rr = 1.0 + sum(e * np.cos(k * phi + ph) for k, (e, ph) in enumerate(harm, 2))
    d = (rr - np.hypot(p / a, q / b)) * min(a, b)
    cov = np.clip(0.5 + d / S, 0.0, 1.0)
    m = cov > 0
    if not m.any():
        return False
    if (patch.dist(np.broadcast_to(x, cov.shape)[m], np.broadcast_to(y, cov.shape)[m]) > -clear).any():
        return False
    val = dens * cov * (1.0 + rim * np.exp(-np.maximum(d, 0) / 0.3))
    sub = A[r0:r1, c0:c1]
    np.maximum(sub, np.minimum(val, 1.0).astype(np.float32), out=sub)
    return True


def render_smear(rng, A, patch, x0, y0, psi, length, width, dens, bend):
    R = length + width
    c0, c1 = max(int((x0 - R) / S), 0), min(int((x0 + R) / S) + 2, PAGE_W)
    r0, r1 = max(int((y0 - R) / S), 0), min(int((y0 + R) / S) + 2, PAGE_H)
    x = ((np.arange(c0, c1) + 0.5) * S)[None, :]
    y = ((np.arange(r0, r1) + 0.5) * S)[:, None]
    c, s_ = math.cos(psi), math.sin(psi)
    sl = (x - x0) * c + (y - y0) * s_
    tl = -(x - x0) * s_ + (y - y0) * c - bend * sl * sl
    half = width / 2 * (1.0 - 0.6 * np.clip(sl / length, 0, 1))      # tail thins
    across = np.clip(0.5 + (half - np.abs(tl)) / 0.3, 0, 1)
    along = smoothstep(sl / 2.0) * smoothstep((length - sl) / (0.3 * length))
    grid = np.arange(-width, width + 0.15, 0.15)
    streak = cv2.GaussianBlur(rng.standard_normal((1, grid.size)).astype(np.float32), (0, 0), 1.5)[0]
    streak = np.clip(0.8 + 0.9 * streak / (streak.std() + 1e-9), 0.0, 1.4)
    st = np.interp(tl, grid, streak)
    dry = np.clip(0.7 + 0.5 * np.sin(sl / rng.uniform(2, 6) + rng.uniform(0, 6)), 0.2, 1.0)
    val = dens * across * along * st * dry
    m = val > 0.003
    if not m.any():
        return False
    xs, ys = np.broadcast_to(x, val.shape)[m], np.broadcast_to(y, val.shape)[m]
    if (patch.dist(xs, ys) > -3.0).any():
        return False
    sub = A[r0:r1, c0:c1]
    np.maximum(sub, np.minimum(val, 1.0).astype(np.float32), out=sub)
    return True


def render_clutter(rng, A, patch, ink_full):
    W_mm, H_mm = PAGE_W * S, PAGE_H * S
    stats = dict(near_drops=0, far_drops=0, spatter_dots=0, smears=0, big_blobs=0)

    def harm():
        return [(rng.normal(0, 0.06 / k), rng.uniform(0, 6.3)) for k in range(1, 5)]

    def drop(cx, cy, r, clear=1.0):
        e = rng.uniform(0.7, 1.0)
        return render_blob(A, patch, cx, cy, r, r * e, rng.uniform(0, math.pi),
                           ink_full * rng.uniform(0.75, 1.05), harm(),
                           rng.uniform(0, 0.25) if r > 1.0 else 0.0, clear)
    # drops near the patch, half of them aimed at the four extremes
    for i in range(int(rng.integers(2, 7))):
        for _ in range(20):
            if i % 2 == 0:
                th = rng.choice([0, 0.5, 1, 1.5]) * math.pi + rng.normal(0, 0.15)
            else:
                th = rng.uniform(0, 2 * math.pi)
            bu, bv = patch.boundary(th)
            _, _, nang = patch.fields(np.array(bu), np.array(bv))
            nu = math.cos(float(nang)) * (1 if bu >= 0 else -1)
            nv = math.sin(float(nang)) * (1 if bv >= 0 else -1)
            r = rng.uniform(0.5, 3.0)
            gap = rng.uniform(1.5, 12.0)
            x, y = patch.xy(bu + nu * (gap + r), bv + nv * (gap + r))
            if drop(x, y, r):
                stats["near_drops"] += 1
                break
    # drops anywhere on the page
    for _ in range(int(rng.integers(3, 11))):
        for _ in range(20):
            if drop(rng.uniform(5, W_mm - 5), rng.uniform(5, H_mm - 5), rng.uniform(0.5, 3.0)):
                stats["far_drops"] += 1
                break
    # spatter fans of tiny dots; the first one starts near the patch
    for j in range(int(rng.integers(1, 4))):
        if j == 0:
            bu, bv = patch.boundary(rng.uniform(0, 2 * math.pi))
            fx, fy = patch.xy(bu * 1.15, bv * 1.15)
        else:
            fx, fy = rng.uniform(10, W_mm - 10), rng.uniform(10, H_mm - 10)
        dirn, spread = rng.uniform(0, 2 * math.pi), rng.uniform(0.3, 1.2)
        for _ in range(int(rng.integers(15, 70))):
            rr = rng.exponential(15.0)
            a = dirn + rng.normal(0, spread)
            r = rng.uniform(0.1, 0.6)
            if drop(fx + rr * math.cos(a), fy + rr * math.sin(a), r):
                stats["spatter_dots"] += 1
    # large faint smears and the odd big blob
    for _ in range(int(rng.choice([0, 1, 1, 2]))):
        for _ in range(30):
            ok = render_smear(rng, A, patch, rng.uniform(10, W_mm - 10), rng.uniform(10, H_mm - 10),
                              rng.uniform(0, 2 * math.pi), rng.uniform(15, 60), rng.uniform(3, 10),
                              ink_full * rng.uniform(0.2, 0.6), rng.uniform(-0.01, 0.01))
            if ok:
                stats["smears"] += 1
                break
    if rng.random() < 0.3:
        for _ in range(20):
            if drop(rng.uniform(15, W_mm - 15), rng.uniform(15, H_mm - 15), rng.uniform(4, 8), 3.0):
                stats["big_blobs"] += 1
                break
    return stats


def make_scan(rng, kind, jpeg):
    L = rng.uniform(80, 170)
    W = L * rng.uniform(0.3, 0.5)
    n = rng.uniform(2.0, 3.0)
    heading = 90.0 + rng.uniform(-15, 15)
    tmp = Patch(L, W, n, heading, 0.0, 0.0)
    bx, by = tmp.xy(*tmp.boundary(np.linspace(0, 2 * math.pi, 721)))
    hx, hy = np.abs(bx).max(), np.abs(by).max()
    W_mm, H_mm = PAGE_W * S, PAGE_H * S
    cx = float(np.clip(W_mm / 2 + rng.uniform(-20, 20), hx + 15, W_mm - hx - 15))
    cy = float(np.clip(H_mm / 2 + rng.uniform(-30, 30), hy + 15, H_mm - hy - 15))
    patch = Patch(L, W, n, heading, cx, cy)
    gro = make_grooves(rng, patch)
    fade = dict(b_u_mm=float(rng.uniform(3, 9)), b_v_mm=float(rng.uniform(2, 5)),
                t_edge=float(rng.uniform(0.2, 0.5)), patchiness=float(rng.uniform(0.25, 0.4)))
    fade_f = dict(fade, hb=angle_harmonics(rng), ht=angle_harmonics(rng))
    ink_full = float(rng.uniform(0.75, 1.0))

    A = np.zeros((PAGE_H, PAGE_W), np.float32)
    render_patch(rng, A, patch, gro, ink_full, fade_f)
    clutter = render_clutter(rng, A, patch, ink_full)

    colour = kind == "colour" or (kind == "inverted" and rng.random() < 0.5)
    if colour:
        ink_name = str(rng.choice([k for k in INKS if k != "black"] if kind == "colour" else list(INKS)))
        k = np.array(INKS[ink_name], np.float32) * rng.uniform(0.85, 1.0)
        pr = rng.uniform(236, 250)                       # off-white, slightly warm: R >= G >= B
        pg = pr - rng.uniform(0, 6)
        paper = np.array([pg - rng.uniform(0, 12), pg, pr], np.float32)
    else:
        ink_name = "black"
        k = np.array([rng.uniform(0.7, 0.9)], np.float32)
        paper = np.array([rng.uniform(220, 245)], np.float32)
    tex = 1.0 + 0.012 * smooth_noise(rng, A.shape, 1.0) + 0.008 * smooth_noise(rng, A.shape, 6.0) \
        + 0.006 * smooth_noise(rng, A.shape, 40.0)
    gx, gy = np.meshgrid(np.linspace(-0.5, 0.5, PAGE_W, dtype=np.float32),
                         np.linspace(-0.5, 0.5, PAGE_H, dtype=np.float32))
    grad = rng.uniform(0.03, 0.08)
    ga = rng.uniform(0, 2 * math.pi)
    light = 1.0 + grad * (math.cos(ga) * gx + math.sin(ga) * gy) - rng.uniform(0, 0.04) * (gx * gx + gy * gy)
    base = (tex * light)[..., None] * paper[None, None, :]
    img = base * (1.0 - A[..., None] * k[None, None, :])
    sx = rng.uniform(0.6, 1.4)
    sy = sx * rng.uniform(0.85, 1.15)
    img = cv2.GaussianBlur(img, (0, 0), sigmaX=sx, sigmaY=sy)
    if img.ndim == 2:
        img = img[..., None]
    noise = rng.uniform(1.0, 2.5)
    common = rng.standard_normal(A.shape).astype(np.float32)
    for ch in range(img.shape[2]):
        own = rng.standard_normal(A.shape).astype(np.float32) if img.shape[2] > 1 else 0.0
        img[..., ch] += noise * (0.7 * common + 0.7 * own if img.shape[2] > 1 else common)
    img = np.clip(np.rint(img), 0, 255).astype(np.uint8)
    if img.shape[2] == 1:
        img = img[..., 0]
    if kind == "inverted":
        img = 255 - img
    quality = int(rng.integers(70, 93)) if jpeg else None
    params = dict(kind=kind, colour=bool(colour), ink=ink_name, ink_strength=ink_full,
                  n=float(n), centre_mm=[cx, cy], grooves=gro, fade=fade,
                  blur_sigma_px=[float(sx), float(sy)], noise_sigma=float(noise),
                  light_gradient=float(grad), jpeg_quality=quality, clutter=clutter)
    return img, dict(scale_mm_per_px=S, length_mm=float(L), width_mm=float(W),
                     heading_deg=float(heading), params=params)


def plain(o):
    """numpy scalars/arrays -> python types for yaml.safe_dump."""
    if isinstance(o, dict):
        return {str(k): plain(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [plain(v) for v in o]
    if isinstance(o, np.ndarray):
        return plain(o.tolist())
    if isinstance(o, np.generic):
        return o.item()
    return o


def main():
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    ap.add_argument("outdir")
    ap.add_argument("--count", type=int, default=8)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    os.makedirs(a.outdir, exist_ok=True)
    rng0 = np.random.default_rng([a.seed, 0])
    kinds, jpegs = [], []
    while len(kinds) < a.count:    # every block of 8: 3 grey, 4 colour, 1 inverted, 2 JPEG
        kinds += list(rng0.permutation(["grey"] * 3 + ["colour"] * 4 + ["inverted"]))
        jpegs += list(rng0.permutation([True] * 2 + [False] * 6))
    scans = []
    for i in range(a.count):
        rng = np.random.default_rng([a.seed, i + 1])
        img, truth = make_scan(rng, str(kinds[i]), bool(jpegs[i]))
        q = truth["params"]["jpeg_quality"]
        name = f"scan_{i:02d}." + ("jpg" if q else "png")
        cv2.imwrite(os.path.join(a.outdir, name), img,
                    [cv2.IMWRITE_JPEG_QUALITY, q] if q else [cv2.IMWRITE_PNG_COMPRESSION, 3])
        scans.append(dict(file=name, **truth))
        print(f"{name} L={truth['length_mm']:.3f} W={truth['width_mm']:.3f} "
              f"heading={truth['heading_deg']:.2f} {truth['params']['kind']}")
    doc = dict(generator="footprint_scans.py", seed=a.seed, count=a.count,
               definition=__doc__.split("Clutter:")[0].strip(), scans=scans)
    yaml.SafeDumper.add_representer(str, lambda d, v: d.represent_scalar(
        "tag:yaml.org,2002:str", v, style="|" if "\n" in v else None))
    with open(os.path.join(a.outdir, "truth.yaml"), "w") as f:
        yaml.safe_dump(plain(doc), f, sort_keys=False, default_flow_style=None, width=100)


if __name__ == "__main__":
    main()
