#!/usr/bin/env python3
"""Calibration of the standard deviations over planted campaigns.

For each campaign directory DIR (written by `mcswift synth`, so with a
truth.json) and its fit DIR/FIT/fit.json, every identified parameter gives
z = (estimate - truth) / std, and every relaxation run's sigma_y gives one
against the truth's length law (PTY1, PTY2 and, when camber_relaxation was
planted, p_tyg). A rig artefact's parameters count only where synth
planted that artefact (truth.json `artefacts`). The z are pooled per parameter family and summarised: how
many, the share within 2 (95 % for calibrated Gaussian stds) and within 3,
the largest |z| and where it is; for the ring's frequencies and damping
ratios also the worst relative error; then, per parameter, the rms and the
mean of its z.

Usage: scripts/calibration.py [--fit NAME] DIR...   (NAME defaults to f)
"""
import json
import math
import os
import re
import sys

FAMILIES = [
    ("static", {"c_z0", "c_z1", "c_y", "b_s", "c_s", "BREFF", "DREFF", "FREFF", "R0"}),
    ("contact patch", {"q_a1", "q_a2", "q_b1", "q_b2", "q_ag1", "q_ag2"}),
    ("tandem", {"p_ae", "p_be", "c_e", "p_ls"}),
    ("relaxation law", {"PTY1", "PTY2", "p_tyg"}),
    ("relaxation runs' sigma_y", set()),
    ("rig artefacts", {"camber_offset_ZC", "camber_offset_R", "hysteresis", "hysteresis_flat", "plank_unevenness"}),
    ("ring frequencies", {"f_xz", "f_y", "f_gp", "f_theta"}),
    ("ring damping", {"zeta_xz", "zeta_y", "zeta_gp", "zeta_theta"}),
]
# Families whose relative errors are also summarised (issue 17's 2 % and 10 %).
RELATIVE = ("ring frequencies", "ring damping")


def family_of(name):
    for fam, names in FAMILIES:
        if name in names:
            return fam
    return None


def value(truth, name):
    v = truth["parameters"][name]
    return v["value"] if isinstance(v, dict) else v


def sigma_law(truth, fz, camber_rad, fz0):
    s = value(truth, "PTY1") * value(truth, "R0") * math.sin(2 * math.atan(fz / (value(truth, "PTY2") * fz0)))
    if "camber_relaxation" in truth.get("extensions", []):
        s *= 1 + value(truth, "p_tyg") * abs(camber_rad)
    return s


def campaign_conditions(path):
    """id -> (load N, camber rad) of the relaxation runs of campaign.yaml."""
    out, current = {}, None
    for line in open(path):
        m = re.match(r"\s*- id: (\S+)", line)
        if m:
            current = {"id": m.group(1)}
            continue
        if current is None:
            continue
        m = re.match(r"\s*type: (\S+)", line)
        if m:
            current["type"] = m.group(1)
        m = re.match(r"\s*load: ([-0-9.e]+) N", line)
        if m:
            current["load"] = float(m.group(1))
        m = re.match(r"\s*camber: ([-0-9.e]+) deg", line)
        if m:
            current["camber"] = math.radians(float(m.group(1)))
        if current.get("type") == "relaxation" and "load" in current and "camber" in current:
            out[current["id"]] = (current["load"], current["camber"])
    return out


def main(argv):
    fit_name = "f"
    if len(argv) > 2 and argv[1] == "--fit":
        fit_name = argv[2]
        argv = argv[:1] + argv[3:]
    z = {fam: [] for fam, _ in FAMILIES}
    rel = {fam: [] for fam in RELATIVE}
    by_name = {}
    for d in argv[1:]:
        fit_path = os.path.join(d, fit_name, "fit.json")
        if not os.path.exists(fit_path):
            print(f"{d}: no {fit_name}/fit.json, skipped", file=sys.stderr)
            continue
        truth = json.load(open(os.path.join(d, "truth.json")))
        fit = json.load(open(fit_path))
        for name, p in fit["parameters"].items():
            fam = family_of(name)
            if fam is None or not p.get("identified") or not p.get("std") or name not in truth["parameters"]:
                continue
            # A rig artefact's parameters only where synth planted it in the
            # registry's form (the rig's own loop is noise, not `hysteresis`).
            if fam == "rig artefacts" and not any(name.startswith(a) for a in truth.get("artefacts", [])):
                continue
            z[fam].append(((p["value"] - value(truth, name)) / p["std"], f"{d} {name}"))
            if fam in rel:
                rel[fam].append((100 * (p["value"] / value(truth, name) - 1), f"{d} {name}"))
            by_name.setdefault(name, []).append(z[fam][-1][0])
        conditions = campaign_conditions(os.path.join(d, "campaign.yaml"))
        fz0 = fit.get("nominal_load_N") or 1300.0
        for e in fit["experiments"]:
            if e["id"] not in conditions or "sigma_y" not in e.get("estimates", {}):
                continue
            est = e["estimates"]["sigma_y"]
            if not est.get("std"):
                continue
            fz, camber = conditions[e["id"]]
            z["relaxation runs' sigma_y"].append(
                ((est["value"] - sigma_law(truth, fz, camber, fz0)) / est["std"], f"{d} {e['id']}"))
    print(f"{'family':28s} {'n':>5s} {'|z|<=2':>8s} {'|z|<=3':>8s} {'max|z|':>8s}  where")
    pooled = []
    for fam, _ in FAMILIES:
        v = z[fam]
        if not v:
            continue
        pooled += v
        a = [abs(x) for x, _ in v]
        worst = max(v, key=lambda t: abs(t[0]))
        print(f"{fam:28s} {len(v):5d} {100 * sum(x <= 2 for x in a) / len(a):7.1f}% "
              f"{100 * sum(x <= 3 for x in a) / len(a):7.1f}% {max(a):8.2f}  {worst[1]}")
    if pooled:
        a = [abs(x) for x, _ in pooled]
        print(f"{'all':28s} {len(a):5d} {100 * sum(x <= 2 for x in a) / len(a):7.1f}% "
              f"{100 * sum(x <= 3 for x in a) / len(a):7.1f}% {max(a):8.2f}")
    for fam in RELATIVE:
        if rel[fam]:
            worst = max(rel[fam], key=lambda t: abs(t[0]))
            print(f"{fam:28s} worst relative error {worst[0]:+.2f}%  {worst[1]}")
    print(f"{'parameter':28s} {'n':>5s} {'rms z':>8s} {'mean z':>8s}")
    for name, v in by_name.items():
        print(f"{name:28s} {len(v):5d} {math.sqrt(sum(x * x for x in v) / len(v)):8.2f} {sum(v) / len(v):+8.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
