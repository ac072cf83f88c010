"""mcswift footprint against the plain OpenCV-Python peer on scans with a truth.

Runs, alternated `--repeat` times, whole processes on the same files:
  MCSWIFT footprint --scale S FILES... --json OUT
  /usr/bin/python3 footprint_opencv.py --scale S FILES...
and prints each tool's worst |dL| and |dW| against TRUTH.yaml (as written by
footprint_scans.py) and its median wall time.

Usage: /usr/bin/python3 footprint_compare.py TRUTH.yaml [--mcswift build/app/mcswift]
       [--repeat 3] [--threads N]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import yaml


def run(cmd):
    t = time.perf_counter()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return time.perf_counter() - t, p


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("truth")
    ap.add_argument("--mcswift", default="build/app/mcswift")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--threads", type=int, default=0, help="mcswift --threads (0: its default)")
    a = ap.parse_args(argv[1:])
    with open(a.truth) as f:
        truth = yaml.safe_load(f)
    root = os.path.dirname(os.path.abspath(a.truth))
    scans = truth["scans"]
    files = [os.path.join(root, s["file"]) for s in scans]
    scale = "%gmm/px" % scans[0]["scale_mm_per_px"]
    peer = os.path.join(os.path.dirname(os.path.abspath(__file__)), "footprint_opencv.py")
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "fp.json")
        mc = [a.mcswift, "footprint", "--scale", scale, *files, "--json", out]
        if a.threads:
            mc += ["--threads", str(a.threads)]
        py = ["/usr/bin/python3", peer, "--scale", scale, *files]
        times = {"mcswift": [], "peer": []}
        for _ in range(a.repeat):
            t, p = run(mc)
            times["mcswift"].append(t)
            mc_out = p
            t, p = run(py)
            times["peer"].append(t)
            py_out = p
        with open(out) as f:
            mine = {os.path.basename(r["image"]): r for r in json.load(f)}
    theirs = {}
    for line in py_out.stdout.splitlines():
        name, length, width = line.rsplit(" ", 2)
        theirs[os.path.basename(name)] = (float(length), float(width))
    worst = {"mcswift": [0.0, 0.0], "peer": [0.0, 0.0]}
    for s in scans:
        m = mine[s["file"]]
        if "error" in m:
            print(f"{s['file']}: mcswift error: {m['error']}")
            worst["mcswift"] = [float("inf")] * 2
            continue
        got = {"mcswift": (m["length_mm"], m["width_mm"]), "peer": theirs[s["file"]]}
        row = [s["file"]]
        for tool, (length, width) in got.items():
            dl, dw = length - s["length_mm"], width - s["width_mm"]
            worst[tool] = [max(worst[tool][0], abs(dl)), max(worst[tool][1], abs(dw))]
            row.append(f"{tool} dL {dl:+.3f} dW {dw:+.3f}")
        print("  ".join(row))
    if mc_out.returncode not in (0, 1):
        print(mc_out.stderr, file=sys.stderr)
    for tool in ("mcswift", "peer"):
        print(f"{tool}: worst over {len(scans)} scans: |dL| {worst[tool][0]:.3f} mm, |dW| {worst[tool][1]:.3f} mm; "
              f"median wall {statistics.median(times[tool]):.3f} s over {a.repeat} "
              f"({' '.join('%.3f' % t for t in times[tool])})")
    print(f"peer / mcswift time: {statistics.median(times['peer']) / statistics.median(times['mcswift']):.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
