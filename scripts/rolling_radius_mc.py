#!/usr/bin/env python3
"""Coverage of the rolling radius's stds when B, D, F are all there is.

The effective rolling radius law of model::EffectiveRollingRadius at
camber 0 with the vertical stiffness known, 100 loads (300-3000 N, ten
times over, as synth's sweep has them), 0.1 mm of white noise: BREFF,
DREFF, FREFF fitted by Gauss-Newton from the truth, 300 draws, and the
z = (estimate - truth) / std of J^T J's covariance pooled. An rms z near
1 says the law's nonlinearity over its std does not spoil the linearised
stds (docs/discovery.md, calibration benchmark). Pure Python (no numpy).

Usage: scripts/rolling_radius_mc.py [DRAWS]
"""
import math
import random
import sys

FZ0, CZ = 1300.0, 163e3
TRUTH = (8.4, 0.27, 0.07)  # BREFF, DREFF, FREFF (params.def defaults)
SIGMA = 1e-4  # m
RHO = [300.0 * k / FZ0 for k in range(1, 11)] * 10
K = -FZ0 / CZ


def model(p):
    b, d, f = p
    return [K * (d * math.atan(b * r) + f * r) for r in RHO]


def jacobian(p):
    b, d, f = p
    return [[K * d * r / (1 + (b * r) ** 2), K * math.atan(b * r), K * r] for r in RHO]


def solve(a, y):
    m = [a[i][:] + [y[i]] for i in range(3)]
    for i in range(3):
        piv = max(range(i, 3), key=lambda r: abs(m[r][i]))
        m[i], m[piv] = m[piv], m[i]
        for r in range(3):
            if r != i:
                f = m[r][i] / m[i][i]
                for c in range(i, 4):
                    m[r][c] -= f * m[i][c]
    return [m[i][3] / m[i][i] for i in range(3)]


def normal(j):
    return [[sum(row[a] * row[b] for row in j) for b in range(3)] for a in range(3)]


def main(argv):
    draws = int(argv[1]) if len(argv) > 1 else 300
    random.seed(1)
    z = [[], [], []]
    for _ in range(draws):
        y = [v + SIGMA * random.gauss(0, 1) for v in model(TRUTH)]
        p = list(TRUTH)
        for _ in range(30):
            r = [a - b for a, b in zip(model(p), y)]
            j = jacobian(p)
            step = solve(normal(j), [sum(row[i] * ri for row, ri in zip(j, r)) for i in range(3)])
            p = [p[i] - step[i] for i in range(3)]
        n = normal(jacobian(p))
        for i in range(3):
            var = solve(n, [1.0 if k == i else 0.0 for k in range(3)])[i] * SIGMA ** 2
            z[i].append((p[i] - TRUTH[i]) / math.sqrt(var))
    for i, name in enumerate(("BREFF", "DREFF", "FREFF")):
        v = z[i]
        print(f"{name} rms z {math.sqrt(sum(x * x for x in v) / len(v)):.2f}, "
              f"beyond 2: {sum(abs(x) > 2 for x in v)} of {len(v)}")


if __name__ == "__main__":
    main(sys.argv)
