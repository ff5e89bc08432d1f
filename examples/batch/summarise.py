#!/usr/bin/env python3
"""Summarise the worked example of docs/batch.md: mean over the 5 seeds of mean |dL| (dB) and of
the time out of contact (%), per load, speed and pad stiffness, as a Markdown table.
Usage: python3 summarise.py STUDY_DIR/results.csv"""
import csv
import statistics as st
import sys
from collections import defaultdict

rows = list(csv.DictReader(open(sys.argv[1])))
bad = [r["row"] for r in rows if r["exit_code"] != "0"]
if bad:
    sys.exit("failed rows: " + ", ".join(bad))
cells = defaultdict(list)
for r in rows:
    key = (r["load"], r["speed"], r["pad-stiffness"])
    cells[key].append((float(r["mean_abs_diff_dB"]), float(r["loss_of_contact_percent"])))
pads = list(dict.fromkeys(r["pad-stiffness"] for r in rows))
print("| load | speed | " + " | ".join(f"pad {p} N/m²" for p in pads) + " |")
print("|---|---|" + "---|" * len(pads))
for load, speed in dict.fromkeys((r["load"], r["speed"]) for r in rows):
    out = []
    for p in pads:
        v = cells[(load, speed, p)]
        out.append("%.2f dB (%.1f %%)" % (st.mean(a for a, _ in v), st.mean(b for _, b in v)))
    print(f"| {load} | {speed} | " + " | ".join(out) + " |")
