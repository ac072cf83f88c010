"""Timing input for issue 19: a static campaign whose loops are each repeated K times.

Writes CAMPAIGN's campaign.yaml and static/*.csv into OUT with every row block
repeated K times, the times shifted by the run's length (the same loops, K
times the rows). Usage: /usr/bin/python3 bench/peer/repeat_loops.py CAMPAIGN.yaml K OUT
"""
import os, shutil, sys
src, k, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
base = os.path.dirname(src)
shutil.rmtree(out, ignore_errors=True)
os.makedirs(os.path.join(out, "static"))
shutil.copy(src, os.path.join(out, "campaign.yaml"))
for f in os.listdir(os.path.join(base, "static")):
    lines = open(os.path.join(base, "static", f)).read().splitlines()
    head, rows = lines[0], [l.split(",") for l in lines[1:] if l]
    span = float(rows[-1][0]) - float(rows[0][0]) + (float(rows[1][0]) - float(rows[0][0]))
    with open(os.path.join(out, "static", f), "w") as o:
        o.write(head + "\n")
        for r in range(k):
            for row in rows:
                o.write(",".join([repr(float(row[0]) + r * span)] + row[1:]) + "\n")
