#!/usr/bin/env python3
"""Compare a command's output with its answer file (tests/answers, issue 18 section 4).

usage: answers_compare.py ANSWER NEW

JSON (the output starts with '{' or '['): the same keys, lengths and strings; every number
within RTOL |answer| + ATOL_SCALE max|answer under the same key path| (array indices do not
count in the path, so the harmonics of one run share a scale); a key ending in "residual" (a
convergence diagnostic) within RTOL_RESIDUAL. Anything else is read as lines:
the same number of lines, the text between numbers equal, the numbers within the same
tolerance, their scale taken per CSV column (the field's index on a comma-separated line) or,
on other lines, the number itself. Exit 0 when they agree, 1 with each difference listed.
"""
import json
import re
import sys

RTOL = 1e-6
ATOL_SCALE = 1e-9
# convergence diagnostics, not results: the period-to-period residual of a steady state is a
# difference of two nearly equal periods (1e-9 of the force), which another build's rounding
# (the sanitizer build's -O1) moves by 1e-6 of itself
RTOL_RESIDUAL = 1e-2
NUM = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|[-+]?(?:inf|nan)\b")


def walk(v, path, out):
    if isinstance(v, dict):
        out.append((path, "{}", tuple(v.keys())))
        for k, x in v.items():
            walk(x, path + "." + k, out)
    elif isinstance(v, list):
        out.append((path, "[]", len(v)))
        for x in v:
            walk(x, path + "[]", out)
    elif isinstance(v, bool) or v is None or isinstance(v, str):
        out.append((path, "=", v))
    else:
        out.append((path, "#", float(v)))


def text_items(s):
    out = []
    lines = s.split("\n")
    out.append(("lines", "=", len(lines)))
    for j, line in enumerate(lines):
        fields = line.split(",") if "," in line else [line]
        for c, field in enumerate(fields):
            key = "col%d" % c if len(fields) > 1 else "line%d" % j
            pos, k = 0, 0
            for m in NUM.finditer(field):
                out.append(("%d:%d:%s" % (j, c, key), "=", field[pos:m.start()]))
                out.append((key if len(fields) > 1 else "%d:%d" % (j, k), "#",
                            float(m.group(0))))
                pos, k = m.end(), k + 1
            out.append(("%d:%d:%s" % (j, c, key), "=", field[pos:]))
    return out


def items(s):
    t = s.lstrip()
    if t.startswith("{") or t.startswith("["):
        out = []
        walk(json.loads(s), "$", out)
        return out
    return text_items(s)


def main():
    if len(sys.argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    a = items(open(sys.argv[1], encoding="utf-8").read())
    b = items(open(sys.argv[2], encoding="utf-8").read())
    if len(a) != len(b) or any(x[0] != y[0] or x[1] != y[1] for x, y in zip(a, b)):
        for x, y in zip(a, b):
            if x[0] != y[0] or x[1] != y[1]:
                print("structure differs at %s (answer) / %s (new)" % (x[0], y[0]))
                break
        else:
            print("structure differs: %d items in the answer, %d new" % (len(a), len(b)))
        return 1
    scale = {}
    for path, kind, v in a:
        if kind == "#" and v == v and abs(v) != float("inf"):
            scale[path] = max(scale.get(path, 0.0), abs(v))
    bad = 0
    for (path, kind, v), (_, _, w) in zip(a, b):
        if kind != "#":
            ok = v == w
        elif v != v or w != w or abs(v) == float("inf") or abs(w) == float("inf"):
            ok = repr(v) == repr(w)
        else:
            rtol = RTOL_RESIDUAL if path.endswith("residual") else RTOL
            ok = abs(v - w) <= rtol * abs(v) + ATOL_SCALE * scale.get(path, 0.0)
        if not ok:
            bad += 1
            if bad <= 20:
                print("%s: answer %r, new %r" % (path, v, w))
    if bad:
        print("%d differences" % bad)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
