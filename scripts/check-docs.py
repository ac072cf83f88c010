#!/usr/bin/env python3
"""Re-runs the commands quoted in docs/ and compares the figures they claim.

A figure is tied to its command in the page itself: an HTML comment

    <!-- expect
    /tmp/v1/full/fit.json parameters.c_y.value = 120006 +- 60
    /tmp/v1/base/fit.json channel_rms(fy) = 445 +- 5
    /tmp/z2/out/fit.json max_abs_z(/tmp/z2/truth.json) = 1.6 +- 0.1
    stdout "worst abs\\(dL\\) ([0-9.]+) mm" = 0.245 +- 0.01
    -->

after an indented command block makes this script run that block (from the
repository root, with bash) and check each line:
- a JSON file and a dotted path into it; channel_rms(CHANNEL), the pooled
  rms of that channel over the fitted experiments of a fit.json; or
  max_abs_z(TRUTH[,NAME,...]), the largest |value - truth| / std over the
  identified parameters (or the NAMEd ones) of a fit.json against synth's
  truth.json;
- or `FILE PATH == JSON`: the value at the path equals the JSON value
  exactly (a name, a list of names);
- or `stdout "REGEX"`: the first capture group of the REGEX's first match
  in what the block printed (stdout and stderr);
then the value the page states and its tolerance.

Every command block in docs/ (one whose first line runs build/..., scripts/,
mcswift, ctest, cmake, a loop, ...) must be either tied so, or marked by the
comment that follows it:
    <!-- timing -->  its figures are timings: medians of a noisy machine,
                     re-measured by hand in one run against their peer
    <!-- usage -->   a synopsis with placeholders, not a command
    <!-- slow N -->  tied, but takes about N minutes: run only with --slow
An unmarked command block is reported, so a page cannot quote a command
whose figures nobody re-checks.

Usage: scripts/check-docs.py [--slow] [--list] [docs/PAGE.md ...]
(default: every page). --list only checks that every block is tied or
marked. Exit status 1 when a figure no longer reproduces or a block is
unmarked, naming page, line and figure.
"""
import glob
import json
import math
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
COMMAND = re.compile(r"(build/|scripts/|bash |ctest|cmake|mcswift|for |python3? )")


def max_abs_z(doc, truth_path, names=None):
    with open(truth_path) as f:
        truth = json.load(f)["parameters"]
    worst = 0.0
    for name, p in doc["parameters"].items():
        if names and name not in names:
            continue
        if p.get("identified") and p.get("std") and name in truth:
            worst = max(worst, abs(p["value"] - truth[name]["value"]) / p["std"])
    return worst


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
    m = re.fullmatch(r"max_abs_z\(([^,)]+)((?:,\w+)*)\)", path)
    if m:
        return max_abs_z(doc, m.group(1), [n for n in m.group(2).split(",") if n])
    v = doc
    for part in path.split("."):
        v = v[int(part)] if isinstance(v, list) else v[part]
    return v


def blocks(page):
    """(command text, first line, marker, [(line, expectation)]) per command block.

    marker: "expect", "timing", "usage", "slow" or None (unmarked)."""
    lines = open(page, encoding="utf-8").read().split("\n")
    out, i = [], 0
    while i < len(lines):
        if not (lines[i].startswith("    ") and lines[i].strip() and (i == 0 or not lines[i - 1].strip())):
            i += 1
            continue
        first, code = i + 1, []
        while i < len(lines) and (lines[i].startswith("    ") or not lines[i].strip()):
            if lines[i].strip():
                code.append(lines[i][4:])
            if not lines[i].strip() and not (i + 1 < len(lines) and lines[i + 1].startswith("    ")):
                break
            i += 1
        while i < len(lines) and not lines[i].strip():
            i += 1
        if not COMMAND.match(code[0]) or code[0].startswith("<!--"):
            continue
        marker, checks, slow = None, [], False
        tag = lines[i].strip() if i < len(lines) else ""
        if tag in ("<!-- timing -->", "<!-- usage -->"):
            marker = tag[5:-4]
        m = re.fullmatch(r"<!-- (expect|slow (\d+))", tag)
        if m:
            marker, slow = "expect", m.group(1).startswith("slow")
            i += 1
            while lines[i].strip() != "-->":
                checks.append((i + 1, lines[i].strip()))
                i += 1
        out.append(("\n".join(code), first, "slow" if slow else marker, checks))
    return out


def check(page, line, expectation, output):
    """Returns (ok, message) for one expectation line."""
    m = re.fullmatch(r'stdout\s+"(.+)"\s*=\s*(\S+)\s*\+-\s*(\S+)', expectation)
    if m:
        found = re.search(m.group(1), output)
        if not found:
            return False, f"{page}:{line}: /{m.group(1)}/ not in the output"
        key, got = m.group(1), float(found.group(1))
        want, tol = float(m.group(2)), float(m.group(3))
    elif m := re.fullmatch(r"(\S+)\s+(\S+)\s*==\s*(.+)", expectation):
        # An exact value (a name, a list of names): FILE PATH == JSON.
        with open(m.group(1)) as f:
            got = value_of(json.load(f), m.group(2))
        want = json.loads(m.group(3))
        ok = got == want
        return ok, f"{page}:{line}: {m.group(2)} = {json.dumps(got)} (page: {json.dumps(want)}) {'ok' if ok else 'DOES NOT REPRODUCE'}"
    else:
        m = re.fullmatch(r"(\S+)\s+(\S+)\s*=\s*(\S+)\s*\+-\s*(\S+)", expectation)
        if not m:
            return False, f"{page}:{line}: cannot read the expectation '{expectation}'"
        with open(m.group(1)) as f:
            key, got = m.group(2), value_of(json.load(f), m.group(2))
        want, tol = float(m.group(3)), float(m.group(4))
    ok = abs(got - want) <= tol
    return ok, f"{page}:{line}: {key} = {got:.6g} (page: {want:g} +- {tol:g}) {'ok' if ok else 'DOES NOT REPRODUCE'}"


def main(args):
    slow, only_list = "--slow" in args, "--list" in args
    pages = [a for a in args if not a.startswith("--")] or sorted(glob.glob(os.path.join(ROOT, "docs", "*.md")))
    failed = 0
    for page in pages:
        for command, first, marker, checks in blocks(page):
            if marker is None:
                print(f"{page}:{first}: a command block neither tied to its figures nor marked timing/usage")
                failed += 1
                continue
            if only_list or marker in ("timing", "usage") or (marker == "slow" and not slow):
                continue
            print(f"{page}:{first}: running\n    " + command.replace("\n", "\n    "), flush=True)
            r = subprocess.run(["bash", "-c", command], cwd=ROOT, capture_output=True, text=True, timeout=7200)
            if r.returncode != 0:
                print(f"{page}:{first}: the command failed ({r.returncode}):\n{r.stderr[-2000:]}")
                failed += 1
                continue
            for line, expectation in checks:
                ok, message = check(page, line, expectation, r.stdout + r.stderr)
                failed += not ok
                print(message, flush=True)
    done = "every command block is tied or marked" if only_list else "every checked figure reproduces"
    print(f"check-docs: {failed} problem(s)" if failed else f"check-docs: {done}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
