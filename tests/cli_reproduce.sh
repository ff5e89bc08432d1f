#!/usr/bin/env bash
# CLI tests of `wrsim reproduce`: a --quick run writes every expected file, every PNG decodes
# to its stated size, the claims table parses with a verdict for every claim, the HTML report
# embeds the figures, the result directory is atomic (bad paths, foreign directories,
# replacement, interruption), gnuplot-absent mode writes data and scripts and says how to
# render them, and the same seed gives the same numbers.
# Usage: bash tests/cli_reproduce.sh <path-to-wrsim> <source-dir>
set -u
W="$1"; SRC="$2"
. "$SRC/tests/clilib.sh"   # T, ok, bad, expect_fail, finish
FIGS="fig02 fig03 fig04 fig05 fig06 fig07 fig08 fig09 fig10 fig11 fig12 fig13 fig14 fig15"
EXTRA="fig06_harmonics.csv fig09_static.csv fig10_td.csv table2.csv table2.md report.md \
report.html claims.csv figures.csv .wrsim-reproduce"

# ---- usage errors: exit 1, the parameter named ----
"$W" reproduce --help | grep -q -- "--realisations N" && ok || bad "reproduce --help"
expect_fail 1 "--realisations 0: must be 1..1000" "$W" reproduce --realisations 0 --out "$T/u"
expect_fail 1 "is not a seed" "$W" reproduce --seed -3 --out "$T/u"
expect_fail 1 "unknown figure 'fig99'" "$W" reproduce --figures fig04,fig99 --out "$T/u"
expect_fail 1 "unknown option '--bogus'" "$W" reproduce --bogus
[ ! -e "$T/u" ] && ok || bad "a usage error left $T/u"

# ---- the quick run ----
if "$W" reproduce --quick --out "$T/res" >"$T/run.out" 2>"$T/run.err"; then ok; else
  bad "reproduce --quick failed: $(cat "$T/run.err")"; fi
grep -q "claims agree" "$T/run.out" && ok || bad "no summary line: $(cat "$T/run.out")"
# stderr not a tty: progress lines only (cli/progress.h), each "wrsim reproduce: [T s] ..."
! grep -qv '^wrsim reproduce: \[[0-9.]* s\] ' "$T/run.err" && ok || bad "stderr holds more than progress lines: $(head -c 300 "$T/run.err")"
missing=""
for f in $FIGS; do for x in csv gp png svg; do [ -s "$T/res/$f.$x" ] || missing="$missing $f.$x"; done; done
for f in $EXTRA; do [ -s "$T/res/$f" ] || missing="$missing $f"; done
[ -z "$missing" ] && ok || bad "missing or empty:$missing"
# PDF beside PNG and SVG when gnuplot has pdfcairo (Debian gnuplot-nox does)
if gnuplot -e 'print GPVAL_TERMINALS' 2>&1 | grep -qw pdfcairo; then
  nopdf=""
  for f in $FIGS; do [ "$(head -c 5 "$T/res/$f.pdf" 2>/dev/null)" = "%PDF-" ] || nopdf="$nopdf $f.pdf"; done
  [ -z "$nopdf" ] && ok || bad "not a PDF:$nopdf"
fi
left=$(ls -a "$T" | grep -E '\.(tmp|old)\.' ; ls "$T/res" | grep -E '\.log$')
[ -z "$left" ] && ok || bad "left behind: $left"

# every PNG: signature, IHDR, IDAT inflates to height*(1+width*bpp), row filters 0..4, the
# size stated in figures.csv, not a blank image; SVGs are SVG; scripts read existing CSVs
r=$(python3 - "$T/res" <<'PY'
import csv, os, re, struct, sys, zlib
d = sys.argv[1]
bad = []
figs = list(csv.DictReader(open(os.path.join(d, "figures.csv"))))
if len(figs) != 14: bad.append("figures.csv has %d rows" % len(figs))
for f in figs:
    if f["computed"] != "1" or f["rendered"] != "1":
        bad.append("%s computed=%s rendered=%s" % (f["id"], f["computed"], f["rendered"])); continue
    b = open(os.path.join(d, f["id"] + ".png"), "rb").read()
    if b[:8] != b"\x89PNG\r\n\x1a\n": bad.append(f["id"] + ": no PNG signature"); continue
    pos, idat, ihdr = 8, b"", None
    while pos < len(b):
        n, typ = struct.unpack(">I4s", b[pos:pos + 8]); data = b[pos + 8:pos + 8 + n]
        if zlib.crc32(typ + data) != struct.unpack(">I", b[pos + 8 + n:pos + 12 + n])[0]:
            bad.append(f["id"] + ": CRC error in " + typ.decode()); break
        if typ == b"IHDR": ihdr = struct.unpack(">IIBBBBB", data)
        elif typ == b"IDAT": idat += data
        pos += 12 + n
    w, h, depth, ctype = ihdr[:4]
    chans = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}[ctype]
    bpp = max(1, chans * depth // 8)
    raw = zlib.decompress(idat)
    stride = (w * chans * depth + 7) // 8
    if len(raw) != h * (1 + stride): bad.append("%s: IDAT %d != %d" % (f["id"], len(raw), h * (1 + stride)))
    if any(raw[i * (1 + stride)] > 4 for i in range(h)): bad.append(f["id"] + ": bad row filter")
    if (w, h) != (int(f["png_width_px"]), int(f["png_height_px"])): bad.append("%s: %dx%d" % (f["id"], w, h))
    if len(set(raw)) < 8: bad.append(f["id"] + ": blank image")
    if b"<svg" not in open(os.path.join(d, f["id"] + ".svg"), "rb").read(4096): bad.append(f["id"] + ".svg not SVG")
    gp = open(os.path.join(d, f["id"] + ".gp")).read()
    for name in set(re.findall(r"'(fig\d\d\w*\.csv)'", gp)):
        if not os.path.exists(os.path.join(d, name)): bad.append(f["id"] + ".gp reads missing " + name)
    if "RECONSTRUCTED" not in gp and f["id"] == "fig11": bad.append("fig11 title lacks RECONSTRUCTED")
print("ok" if not bad else "; ".join(bad))
PY
)
[ "$r" = ok ] && ok || bad "PNG/SVG/script checks: $r"

# unit-bearing CSV headers
for spec in "fig02.csv:_m_N" "fig05.csv:_N" "fig06.csv:_kN" "fig11.csv:dB_re_1um" \
            "fig13.csv:dB_re_1N" "fig15.csv:rms_over_u0" "table2.csv:unit"; do
  f=${spec%%:*}; u=${spec#*:}
  head -1 "$T/res/$f" | grep -q -- "$u" && ok || bad "$f header lacks $u: $(head -1 "$T/res/$f" | cut -c1-120)"
done

# claims: claims.csv and the report.md table agree, 17 claims, every verdict stated
r=$(python3 - "$T/res" <<'PY'
import csv, os, sys
d = sys.argv[1]
rows = list(csv.reader(open(os.path.join(d, "claims.csv"))))
bad = []
if rows[0][:6] != ["id", "claim", "paper", "wrsim", "tolerance", "verdict"]: bad.append("header %r" % rows[0])
body = rows[1:]
if [r[0] for r in body] != [str(i) for i in range(1, 18)]: bad.append("ids %r" % [r[0] for r in body])
for r in body:
    if r[5] not in ("agrees", "differs"): bad.append("claim %s verdict %r" % (r[0], r[5]))
    # claims 1-11 do not depend on random phases: their reproduction must agree (claims 12-17
    # depend on the realisations and the reconstructed spectra, README "Claims")
    if int(r[0]) <= 11 and r[5] != "agrees": bad.append("claim %s: %r, expected agrees" % (r[0], r[5]))
    if not r[3] or r[3] == "-": bad.append("claim %s has no wrsim value" % r[0])
    if not r[4]: bad.append("claim %s has no tolerance" % r[0])
md = open(os.path.join(d, "report.md"), encoding="utf-8").read().splitlines()
hdr = "| id | claim | paper | wrsim | tolerance | verdict | notes |"
if hdr not in md: bad.append("report.md lacks the claims table header")
else:
    i = md.index(hdr) + 2
    cells = []
    while i < len(md) and md[i].startswith("| "):
        line = md[i].replace("\\|", "\x00")
        cells.append([c.strip().replace("\x00", "|") for c in line.strip("|").split("|")]); i += 1
    if len(cells) != 17: bad.append("report.md table has %d rows" % len(cells))
    for c, r in zip(cells, body):
        # report.md adds " — reconstructed input" to a verdict resting on the Fig. 11 spectra
        v, _, rec = c[5].partition(" — ") if len(c) == 7 else ("", "", "")
        if len(c) != 7 or c[0] != r[0] or v != r[5] or rec not in ("", "reconstructed input"):
            bad.append("md row %s != csv" % c[:1])
        if (int(r[0]) >= 11) != (rec == "reconstructed input"):
            bad.append("claim %s: reconstructed-input mark %r (claims 11-17 rest on Fig. 11)" % (r[0], rec))
rep = open(os.path.join(d, "report.md"), encoding="utf-8").read()
for need in ("wall time", "seeds 1 to 2", "RECONSTRUCTED", "wrsim version"):
    if need not in rep: bad.append("report.md lacks %r" % need)
for k in (13, 14, 15, 16, 17):
    if "spread over realisations" not in body[k - 1][6]: bad.append("claim %d: no spread note" % k)
print("ok" if not bad else "; ".join(bad))
PY
)
[ "$r" = ok ] && ok || bad "claims table: $r"

# the HTML report is self-contained: every figure embedded as a PNG data URI
r=$(python3 - "$T/res/report.html" <<'PY'
import base64, re, sys
h = open(sys.argv[1], encoding="utf-8").read()
imgs = re.findall(r'src="data:image/png;base64,([A-Za-z0-9+/=]+)"', h)
ok = len(imgs) == 14 and all(base64.b64decode(i)[:8] == b"\x89PNG\r\n\x1a\n" for i in imgs)
ok = ok and "<table>" in h and h.rstrip().endswith("</html>") and 'src="fig' not in h
print("ok" if ok else "bad: %d images" % len(imgs))
PY
)
[ "$r" = ok ] && ok || bad "report.html: $r"

# ---- atomicity ----
expect_fail 2 "cannot create the temporary directory" "$W" reproduce --figures fig04 --out "$T/no/such/dir/res"
[ ! -e "$T/no" ] && ok || bad "failed run created $T/no"
mkdir "$T/foreign"; echo keep >"$T/foreign/data.txt"
expect_fail 2 "is not an earlier wrsim reproduce result" "$W" reproduce --figures fig04 --out "$T/foreign"
[ "$(cat "$T/foreign/data.txt")" = keep ] && [ "$(ls "$T/foreign")" = data.txt ] && ok || bad "foreign directory touched"
echo x >"$T/afile"
expect_fail 2 "exists and is not a directory" "$W" reproduce --figures fig04 --out "$T/afile"
# replacing an earlier result set: the old files go, nothing is left aside
WRSIM_GNUPLOT=none "$W" reproduce --figures fig04 --out "$T/res" >/dev/null 2>&1 && ok || bad "re-run into an existing result set failed"
[ -s "$T/res/fig04.csv" ] && [ ! -e "$T/res/fig05.csv" ] && [ ! -e "$T/res/fig04.png" ] && ok || bad "result set not replaced"
[ -z "$(ls -a "$T" | grep -E 'res\.(tmp|old)\.')" ] && ok || bad "replacement left $(ls -a "$T")"
# an interrupted run leaves neither the directory nor its temporary
# (the signal is sent once the run is under way, its temporary directory present; a run that
# finishes first fails the test rather than passing it unexercised)
WRSIM_GNUPLOT=none "$W" reproduce --quick --realisations 200 --out "$T/int" >/dev/null 2>&1 &
pid=$!
for i in $(seq 100); do ls -d "$T"/int.tmp.* >/dev/null 2>&1 && break; sleep 0.1; done
sleep 0.5; kill -INT $pid 2>/dev/null; wait $pid; rc=$?
if [ "$rc" -eq 0 ]; then bad "the run finished before the interrupt: interruption not exercised"
else
  [ "$rc" -eq 130 ] && ok || bad "interrupted run exit $rc, expected 130 (SIGINT)"
  [ ! -e "$T/int" ] && [ -z "$(ls -a "$T" | grep 'int\.tmp\.')" ] && ok || bad "interrupted run (exit $rc) left $(ls -a "$T" | grep int)"
fi

# ---- gnuplot absent: data and scripts, the report says how to render ----
WRSIM_GNUPLOT=/nonexistent/gnuplot "$W" reproduce --figures fig04,fig09 --out "$T/ng" >"$T/ng.out" 2>&1 && ok || bad "gnuplot-absent run failed: $(cat "$T/ng.out")"
[ -s "$T/ng/fig04.csv" ] && [ -s "$T/ng/fig04.gp" ] && [ -s "$T/ng/fig09_static.csv" ] && [ ! -e "$T/ng/fig04.png" ] && ok || bad "gnuplot-absent files"
grep -q "gnuplot fig04.gp" "$T/ng/report.md" && grep -q "not an executable" "$T/ng/report.md" && ok || bad "report does not say how to render"
grep -q "not rendered" "$T/ng.out" && ok || bad "stdout does not say figures were not rendered"
grep -q "^1,.*,not computed," "$T/ng/claims.csv" && ok || bad "claims of unselected figures should be 'not computed'"
env PATH=/nonexistent "$W" reproduce --figures fig04 --out "$T/np" >/dev/null 2>&1 && [ ! -e "$T/np/fig04.png" ] && grep -q "not found on PATH" "$T/np/report.md" && ok || bad "PATH without gnuplot"
# the written script renders on its own when gnuplot exists
if command -v gnuplot >/dev/null 2>&1; then
  (cd "$T/ng" && gnuplot fig04.gp) && python3 -c "
import struct,sys; b=open('$T/ng/fig04.png','rb').read(); w,h=struct.unpack('>II',b[16:24]); sys.exit(0 if (w,h)==(800,560) else 1)" && ok || bad "fig04.gp did not render by itself"
fi

# ---- same seed, same numbers; another seed, other numbers ----
WRSIM_GNUPLOT=none "$W" reproduce --figures fig12 --realisations 1 --seed 7 --out "$T/s1" >/dev/null 2>&1
WRSIM_GNUPLOT=none "$W" reproduce --figures fig12 --realisations 1 --seed 7 --out "$T/s2" >/dev/null 2>&1
WRSIM_GNUPLOT=none "$W" reproduce --figures fig12 --realisations 1 --seed 8 --out "$T/s3" >/dev/null 2>&1
cmp -s "$T/s1/fig12.csv" "$T/s2/fig12.csv" && ok || bad "same seed, different fig12.csv"
! cmp -s "$T/s1/fig12.csv" "$T/s3/fig12.csv" && ok || bad "seed 8 gave the same fig12.csv as seed 7"

finish
