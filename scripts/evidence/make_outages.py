#!/usr/bin/python3
"""Cut GNSS outages out of a kfgins GNSS file: every PERIOD s an outage of LENGTH s, the
first one starting FIRST s after the end of the static start (default 243296 + 30).
usage: make_outages.py IN.txt OUT.txt --length 15 --period 60 [--first SOW] [--end SOW]"""
import argparse

ap = argparse.ArgumentParser()
ap.add_argument('inp'); ap.add_argument('out')
ap.add_argument('--length', type=float, default=15.0)
ap.add_argument('--period', type=float, default=60.0)
ap.add_argument('--first', type=float, default=243326.0)
ap.add_argument('--end', type=float, default=1e9, help='no outage starts after this sow')
a = ap.parse_args()
n_cut = 0
with open(a.inp) as f, open(a.out + '.partial', 'w') as o:
    for line in f:
        s = float(line.split()[0])
        k = (s - a.first) // a.period
        start = a.first + k * a.period
        if s >= a.first and start <= a.end and s - start < a.length:
            n_cut += 1
            continue
        o.write(line)
import os
os.replace(a.out + '.partial', a.out)
print(f"cut {n_cut} epochs")
