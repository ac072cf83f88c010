#!/usr/bin/env python3
"""Re-runs the commands quoted in docs/ and compares the figures they claim.

A figure is tied to its command in the page itself: an HTML comment

    <!-- expect
    /tmp/v1/full/fit.json parameters.c_y.value = 120006 +- 60
    /tmp/v1/base/fit.json channel_rms(fy) = 445 +- 5
    -->

after an indented command block makes this script run that block (from the
repository root, with bash) and check each line: a JSON file, a dotted path
into it (or channel_rms(CHANNEL): the pooled rms of that channel over the
experiments of a fit.json), the value the page states and its tolerance.
Blocks without an expect comment (timings, benchmarks) are not run: their
figures are medians of a noisy machine, re-measured by hand.

Usage: scripts/check-docs.py [docs/PAGE.md ...]   (default: every page)
Exit status 1 when a figure no longer reproduces, naming page, line, figure.
"""
import glob
import json
import math
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def value_of(doc, path):
    m = re.fullmatch(r"channel_rms\((\w+)\)", path)
    if m:
        acc, n = 0.0, 0
        for e in doc["experiments"]:
            for c in e["channels"]:
                if c["channel"] == m.group(1) and e.get("fitted", True):
                    acc += c["rms"] ** 2 * c["n"]
                    n += c["n"]
        return math.sqrt(acc / n)
    v = doc
    for part in path.split("."):
        v = v[int(part)] if isinstance(v, list) else v[part]
    return v


def blocks(page):
    """(command text, first line, [(line, expectation)]) for each checked block."""
    lines = open(page, encoding="utf-8").read().split("\n")
    code, code_line, out, i = [], 0, [], 0
    while i < len(lines):
        line = lines[i]
        if line.startswith("    ") and line.strip():
            if not code:
                code_line = i + 1
            code.append(line[4:])
        elif line.strip() == "<!-- expect":
            checks = []
            i += 1
            while lines[i].strip() != "-->":
                checks.append((i + 1, lines[i].strip()))
                i += 1
            out.append(("\n".join(code), code_line, checks))
            code = []
        elif line.strip():
            code = []
        i += 1
    return out


def main(pages):
    failed = 0
    for page in pages:
        for command, first, checks in blocks(page):
            print(f"{page}:{first}: running\n    " + command.replace("\n", "\n    "), flush=True)
            r = subprocess.run(["bash", "-c", command], cwd=ROOT, capture_output=True, text=True, timeout=1800)
            if r.returncode != 0:
                print(f"{page}:{first}: the command failed ({r.returncode}):\n{r.stderr[-2000:]}")
                failed += 1
                continue
            for line, check in checks:
                m = re.fullmatch(r"(\S+)\s+(\S+)\s*=\s*(\S+)\s*\+-\s*(\S+)", check)
                if not m:
                    print(f"{page}:{line}: cannot read the expectation '{check}'")
                    failed += 1
                    continue
                path, key, want, tol = m.group(1), m.group(2), float(m.group(3)), float(m.group(4))
                with open(path) as f:
                    got = value_of(json.load(f), key)
                ok = abs(got - want) <= tol
                failed += not ok
                print(f"{page}:{line}: {key} = {got:.6g} (page: {want:g} +- {tol:g}) {'ok' if ok else 'DOES NOT REPRODUCE'}")
    print(f"check-docs: {failed} figure(s) off" if failed else "check-docs: every checked figure reproduces")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:] or sorted(glob.glob(os.path.join(ROOT, "docs", "*.md")))))
