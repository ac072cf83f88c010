"""Independent scipy peer of the static-loading fit (Flatplank, standstill).

Written from shared/design/MODEL.md and INTERFACES.md only, without reading the
C++ code.  It implements MODEL.md sections "Units, frames, signs", 1 (carcass
stiffness), 2 (cross-section contour) and 3 (static loading), load cases Z and R
(case C experiments are dropped), with both extensions on:
  elliptic_contour  - contour ellipse b_s (axial), c_s (radial): contact point t*,
                      h0(g), R0y, R0z;
  cambered_carcass  - radial and axial carcass springs rotating with the wheel.

Abscissa: the measured axle height h_a, inverted with the section-3 relation
  case Z: delta = h0(g) - h_a,     case R: delta = (h0(g) - h_a) / cos(g).
Negative delta (axle above first touch) means no contact: all forces zero.

Overturning moment mx (moment about the axle of F applied at the contact point).
Plane y-z with the axle at the origin, e_r = (sin g, -cos g), e_a = (cos g, sin g).
The contact point at first touch is P0 = R0z*e_r + R0y*e_a (section 2; for g > 0,
t* < 0 and R0y < 0: the point moves to the low side of the tilted ellipse).  The
contact point is stuck to the road while the axle moves by d relative to it, so
the contact point relative to the axle is P = P0 - d (P_z = -h_a in both cases).
With x forward, the x component of P x F is
  mx = P_y*Fz - P_z*Fy.
This sign was checked empirically on static_z_45 and static_r_30 of the seed-1
campaign (hand evaluation at the truth reproduces mx = +391 Nm and -135 Nm at
Fz = 3 kN); the opposite sign would not fit.

Fit: c_z0, c_z1, c_y, b_s, c_s by scipy.optimize.least_squares ('trf', bounds,
3-point finite-difference Jacobian), R0 held at tire.unloaded_radius.  Two passes:
pass 1 with nominal weights (1 N, 1 N, 0.1 Nm); pass 2 weights each channel by
1/rms of its pass-1 residual.  std = sqrt(diag(s^2 (J^T J)^-1)) from the final
weighted Jacobian, s^2 = sum(r^2)/(m - n).

Usage: /usr/bin/python3 static_scipy.py CAMPAIGN.yaml [-v]
"""
import os
import sys

import numpy as np
import yaml
from scipy.optimize import least_squares

# Unit text -> SI factor (the file boundary; the model sees SI only).
UNITS = {"m": 1.0, "mm": 1e-3, "cm": 1e-2, "deg": np.pi / 180.0, "rad": 1.0,
         "N": 1.0, "kN": 1e3, "Nm": 1.0, "kPa": 1e3, "Pa": 1.0, "bar": 1e5,
         "s": 1.0, "-": 1.0, "": 1.0}

# name, start (generic, not the truth), lower, upper bound
PARAMS = [("c_z0", 150e3, 1e3, 1e7),
          ("c_z1", 1e6, 0.0, 1e9),
          ("c_y", 100e3, 1e3, 1e7),
          ("b_s", 0.05, 0.005, 0.5),
          ("c_s", 0.05, 0.005, 0.5)]
CHANNELS = ("fz", "fy", "mx")


def si(value):
    """'0.299 m' -> 0.299, '5 deg' -> 0.0873; a bare number is already SI."""
    if isinstance(value, (int, float)):
        return float(value)
    num, _, unit = str(value).strip().partition(" ")
    return float(num) * UNITS[unit.strip()]


def read_channels(path):
    """CSV with header 'name[unit],...' -> dict name -> SI array."""
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    out = {}
    for j, col in enumerate(header):
        name, _, unit = col.partition("[")
        out[name.strip()] = data[:, j] * UNITS[unit.rstrip("]").strip()]
    return out


def load_campaign(path):
    """Stack every Z/R static_load experiment into flat sample arrays."""
    with open(path) as f:
        camp = yaml.safe_load(f)
    root = os.path.dirname(os.path.abspath(path))
    R0 = si(camp["tire"]["unloaded_radius"])
    cols = {k: [] for k in ("g", "is_r", "h_a", "exp") + CHANNELS}
    ids = []
    for e in camp["experiments"]:
        if e.get("type") != "static_load" or e.get("holdout", False):
            continue
        case = str(e["load_case"]).upper()
        if case not in ("Z", "R"):
            continue                      # case C: not modelled here
        ch = read_channels(os.path.join(root, e["data"]))
        n = len(ch["fz"])
        cols["g"].append(np.full(n, si(e["camber"])))
        cols["is_r"].append(np.full(n, case == "R"))
        cols["h_a"].append(ch["axle_height"])
        cols["exp"].append(np.full(n, len(ids)))
        for c in CHANNELS:
            cols[c].append(ch[c])
        ids.append(e["id"])
    return R0, {k: np.concatenate(v) for k, v in cols.items()}, ids


def predict(p, R0, g, is_r, h_a):
    """MODEL.md sec. 2-3: (fz, fy, mx) at measured axle heights h_a."""
    c_z0, c_z1, c_y, b_s, c_s = p
    sg, cg = np.sin(g), np.cos(g)
    # sec. 2: contact point on the ellipse, tan t* = -(b_s/c_s) tan g (beta_x = 0)
    t = np.arctan(-(b_s / c_s) * np.tan(g))
    R0z = R0 - c_s + c_s * np.cos(t)
    R0y = b_s * np.sin(t)
    h0 = (R0 - c_s) * cg + np.sqrt((c_s * cg) ** 2 + (b_s * sg) ** 2)
    # sec. 3: invert the axle-height relation; no contact above first touch
    delta = np.where(is_r, (h0 - h_a) / cg, h0 - h_a)
    delta = np.maximum(delta, 0.0)
    # displacement d of the axle relative to the stuck contact point
    dy = np.where(is_r, delta * sg, 0.0)          # case R: d = delta*e_r
    dz = np.where(is_r, -delta * cg, -delta)      # case Z: d = (0, -delta)
    rho_r = dy * sg - dz * cg                     # d . e_r
    rho_a = dy * cg + dz * sg                     # d . e_a
    F_r = np.where(rho_r > 0, c_z1 * rho_r ** 2 + c_z0 * rho_r, 0.0)   # sec. 1
    F_a = c_y * rho_a
    # F = -F_r e_r - F_a e_a  (road on tyre)
    fy = -F_r * sg - F_a * cg
    fz = F_r * cg - F_a * sg
    # moment about the axle of F at the contact point P = P0 - d
    Py = R0z * sg + R0y * cg - dy
    Pz = -R0z * cg + R0y * sg - dz
    mx = Py * fz - Pz * fy
    return fz, fy, mx


def fit(R0, s):
    x0 = np.array([p[1] for p in PARAMS])
    lo = np.array([p[2] for p in PARAMS])
    hi = np.array([p[3] for p in PARAMS])
    meas = [s[c] for c in CHANNELS]

    def raw(p):
        return [m - q for m, q in zip(predict(p, R0, s["g"], s["is_r"], s["h_a"]), meas)]

    def weighted(p, w):
        return np.concatenate([r / wi for r, wi in zip(raw(p), w)])

    w = np.array([1.0, 1.0, 0.1])                 # nominal noise: N, N, Nm
    for _ in range(2):
        res = least_squares(weighted, x0, args=(w,), method="trf", bounds=(lo, hi),
                            jac="3-point", x_scale="jac", xtol=1e-12, ftol=1e-12)
        x0 = res.x
        rms = np.array([np.sqrt(np.mean(r ** 2)) for r in raw(res.x)])
        w = rms
    J, r = res.jac, res.fun
    s2 = r @ r / (len(r) - len(res.x))
    std = np.sqrt(np.diag(s2 * np.linalg.inv(J.T @ J)))
    return res, std, raw(res.x)


def main(argv):
    if len(argv) < 2:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 1
    R0, s, ids = load_campaign(argv[1])
    res, std, r = fit(R0, s)
    for (name, *_), v, e in zip(PARAMS, res.x, std):
        print(f"{name} {v:.6g} {e:.3g}")
    print(f"R0 {R0:.6g} 0 (held)")
    for c, ri in zip(CHANNELS, r):
        print(f"rms_{c} {np.sqrt(np.mean(ri ** 2)):.4g}")
    if "-v" in argv:                              # per-experiment rms, to stderr
        for k, eid in enumerate(ids):
            m = s["exp"] == k
            print(eid, " ".join(f"{c}={np.sqrt(np.mean(ri[m] ** 2)):.3g}"
                                for c, ri in zip(CHANNELS, r)), file=sys.stderr)
        print(f"status {res.status} nfev {res.nfev} cost {res.cost:.6g}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
