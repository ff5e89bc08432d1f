#!/usr/bin/env python3
"""Figures of docs/noise.md: runs `wrsim emission` and `wrsim impact`, writes each figure as
data (CSV with unit-bearing headers) + an editable gnuplot script <id>.gp + <id>.png/<id>.svg,
as `wrsim reproduce` does.

    python3 scripts/noise_figures.py [--wrsim build/wrsim] [--out docs/noise]

noise1  sound power per part (CNOSSOS, 80 km/h, with and without one joint per 100 m)
noise2  corrected against linear rolling noise for TM 852's corrugated case (140 km/h, 25 kN)
noise3  impact noise of a 50 mm flat against rolling noise over speed (loads 25/50/100 kN)
noise4  rail joints (step down, step up, dip) against rolling noise over speed
The corrugated case needs the rail-roughness row corrugated-rail-140kmh.csv (written here from
data/roughness/corrugated.csv: the RECONSTRUCTED TM 852 spectrum, model.md 5.4).
"""
import argparse, csv, io, json, math, os, subprocess, sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LAMBDA_MM = [2000, 1600, 1250, 1000, 800, 630, 500, 400, 315, 250, 200, 160, 125, 100, 80, 63, 50,
             40, 31.5, 25, 20, 16, 12.5, 10, 8, 6.3, 5, 4, 3.15, 2.5, 2, 1.6, 1.25, 1, 0.8]


def run(args, wrsim):
    r = subprocess.run([wrsim] + args, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"wrsim {' '.join(args)} failed ({r.returncode}): {r.stderr}")
    return r.stdout


def emission(wrsim, *a):
    return json.loads(run(["emission", "--json"] + list(a), wrsim))


def write_csv(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(header)
        for r in rows:
            w.writerow([("%.4f" % x if isinstance(x, float) else x) for x in r])


GP_HEAD = """# {id}.gp: {title}
# Written by scripts/noise_figures.py. Edit freely, then render it in this directory with:
#   gnuplot {id}.gp      (reads {data}, writes {id}.png and {id}.svg)
W = {w}; H = {h}
png_term = strstrt(GPVAL_TERMINALS, "pngcairo") > 0 ? "pngcairo" : "png"
do for [fmt in "png svg"] {{
if (fmt eq "png") {{
  eval sprintf("set terminal %s size %d,%d enhanced font 'DejaVu Sans,10'", png_term, W, H)
}} else {{
  eval sprintf("set terminal svg size %d,%d enhanced font 'DejaVu Sans,10' background rgb 'white'", W, H)
}}
set output '{id}.'.fmt
reset
set datafile separator ','
set grid lc rgb '#d0d0d0'
set key box opaque samplen 3
set linetype 1 lc rgb '#0b3d91' lw 2 dt 1
set linetype 2 lc rgb '#c0392b' lw 2 dt 1
set linetype 3 lc rgb '#1e8449' lw 2 dt 1
set linetype 4 lc rgb '#7d3c98' lw 2 dt 2
set linetype 5 lc rgb '#b9770e' lw 2 dt 2
set linetype 6 lc rgb '#555555' lw 1 dt 3
"""


def figure(out, fid, title, data, body, w=800, h=520):
    with open(os.path.join(out, fid + ".gp"), "w") as f:
        f.write(GP_HEAD.format(id=fid, title=title, data=data, w=w, h=h))
        f.write(body.strip() + "\nunset output\n}\n")
    subprocess.run(["gnuplot", fid + ".gp"], cwd=out, check=True)


def corrugated_row(out):
    """TM 852's corrugated spectrum (frequency bands at 140 km/h) as a CNOSSOS rail row."""
    pts = []
    with open(os.path.join(ROOT, "data/roughness/corrugated.csv")) as f:
        for line in f:
            if line.startswith("#") or line.startswith("f_Hz"):
                continue
            fn, L = line.strip().split(",")
            k = round(10 * math.log10(float(fn) / 1000))
            pts.append((math.log10(1000 * 10 ** (k / 10)), float(L)))
    V = 140 / 3.6
    vals = []
    for i in range(35):
        x = math.log10(V / (10 ** ((33 - i) / 10) * 1e-3))
        if x <= pts[0][0]:
            vals.append(pts[0][1])
        elif x >= pts[-1][0]:
            vals.append(pts[-1][1])
        else:
            j = max(n for n in range(len(pts)) if pts[n][0] <= x)
            t = (x - pts[j][0]) / (pts[j + 1][0] - pts[j][0])
            vals.append(pts[j][1] + t * (pts[j + 1][1] - pts[j][1]))
    path = os.path.join(out, "corrugated-rail-140kmh.csv")
    write_csv(path, ["id", "Description", "Reference", "RoughnessCode"] +
              ["lambda_%gmm" % l for l in LAMBDA_MM],
              [[1, "TM 852 corrugated spectrum (RECONSTRUCTED, model.md 5.4) mapped to wavelength at 140 km/h",
                "wrsim data/roughness/corrugated.csv", "corrugated"] + [float("%.2f" % v) for v in vals]])
    return path


def fig1(wrsim, out):
    a = emission(wrsim, "--speed", "80km/h", "--superstructure-transfer", "cnossos:3")
    b = emission(wrsim, "--speed", "80km/h", "--impact", "cnossos:3")
    rows = [[x["f_Hz"], x["roughness_total_dB_re_1um"], x["lw_track_dB_re_1pW"], x["lw_vehicle_dB_re_1pW"],
             x["lw_superstructure_dB_re_1pW"], x["lw_rolling_dB_re_1pW"], y["lw_rolling_dB_re_1pW"]]
            for x, y in zip(a["bands"], b["bands"])]
    write_csv(os.path.join(out, "noise1.csv"),
              ["f_Hz", "roughness_total_dB_re_1um", "lw_track_dB_re_1pW", "lw_vehicle_dB_re_1pW",
               "lw_superstructure_dB_re_1pW", "lw_rolling_dB_re_1pW", "lw_rolling_with_joint_dB_re_1pW"], rows)
    figure(out, "noise1", "CNOSSOS-EU sound power per part, 80 km/h", "noise1.csv", """
set logscale x
set xrange [40:12500]
set xlabel 'frequency (Hz)'
set ylabel 'sound power level per vehicle (dB re 1 pW)'
set title "CNOSSOS-EU, 80 km/h, 4 axles: cast-iron wheel, EN ISO 3095 rail, A_3 50 kN, vehicle 6, track 7\\nrolling @R@ dB(A); with one joint/100 m @J@ dB(A)"
set yrange [65:125]
set key right bottom
plot 'noise1.csv' skip 1 u 1:3 w lp lt 1 pt 7 ps 0.6 t 'track L_{W,0,TR}', \\
     '' skip 1 u 1:4 w lp lt 2 pt 5 ps 0.6 t 'vehicle L_{W,0,VEH}', \\
     '' skip 1 u 1:6 w l lt 3 lw 3 t 'rolling (sum)', \\
     '' skip 1 u 1:7 w l lt 4 t 'rolling + impact, 1 joint/100 m'
""".replace("@R@", "%.1f" % a["lw_rolling_dBA_re_1pW"]).replace("@J@", "%.1f" % b["lw_rolling_dBA_re_1pW"]))
    return a, b


def fig2(wrsim, out, rail):
    common = ["--speed", "140km/h", "--rail-roughness", rail, "--wheel-roughness", "cnossos:1",
              "--contact-filter", "cnossos:0", "--nonlinear", "--realisations", "5"]
    res = {}
    for W in ("25kN", "50kN"):
        res[W] = emission(wrsim, *(common + ["--load", W]))
    rows = []
    for x, y in zip(res["25kN"]["bands"], res["50kN"]["bands"]):
        if x["delta_LF_dB"] is None:
            continue
        rows.append([x["f_Hz"], x["roughness_linear_dB_re_1um"], x["lw_rolling_linear_dB_re_1pW"], x["lw_rolling_dB_re_1pW"],
                     x["delta_LF_dB"], x["delta_LF_p05_dB"], x["delta_LF_p95_dB"], y["lw_rolling_dB_re_1pW"],
                     y["delta_LF_dB"], y["delta_LF_p05_dB"], y["delta_LF_p95_dB"]])
    write_csv(os.path.join(out, "noise2.csv"),
              ["f_Hz", "roughness_dB_re_1um", "lw_rolling_linear_dB_re_1pW", "lw_rolling_nl_25kN_dB_re_1pW",
               "delta_LF_25kN_dB", "delta_LF_25kN_p05_dB", "delta_LF_25kN_p95_dB",
               "lw_rolling_nl_50kN_dB_re_1pW", "delta_LF_50kN_dB", "delta_LF_50kN_p05_dB",
               "delta_LF_50kN_p95_dB"], rows)
    n25, n50 = res["25kN"]["nonlinear"], res["50kN"]["nonlinear"]
    figure(out, "noise2", "corrected against linear rolling noise, corrugated rail, 140 km/h",
           "noise2.csv", """
set multiplot layout 2,1
set logscale x
set xrange [40:6300]
set lmargin 10
set ylabel 'L_W per vehicle (dB re 1 pW)'
set title "TM 852 corrugated roughness (reconstructed) at 140 km/h, CNOSSOS vehicle 6 / track 7, 4 axles\\nlinear @L@ dB(A); non-linear @N25@ dB(A) at 25 kN, @N50@ dB(A) at 50 kN (5 realisations)"
set key left top
plot 'noise2.csv' skip 1 u 1:3 w lp lt 1 pt 7 ps 0.6 t 'linear contact (CNOSSOS)', \\
     '' skip 1 u 1:4 w lp lt 2 pt 5 ps 0.6 t 'non-linear, 25 kN', \\
     '' skip 1 u 1:8 w lp lt 3 pt 9 ps 0.6 t 'non-linear, 50 kN'
set title "{/Symbol D}L_F = L_{F,NL} - L_{F,L}, mean and 5-95 % of 5 realisations; verdict at 1 dB: 25 kN @V25@, 50 kN @V50@"
set xlabel 'frequency (Hz)'
set ylabel '{/Symbol D}L_F (dB)'
set yrange [*:*]
plot 'noise2.csv' skip 1 u 1:5:6:7 w yerrorlines lt 2 pt 5 ps 0.6 t '25 kN', \\
     '' skip 1 u 1:9:10:11 w yerrorlines lt 3 pt 9 ps 0.6 t '50 kN', 0 w l lt 6 notitle
unset multiplot
""".replace("@L@", "%.1f" % res["25kN"]["lw_rolling_linear_dBA_re_1pW"]).replace(
        "@N25@", "%.1f" % res["25kN"]["lw_rolling_dBA_re_1pW"]).replace("@N50@", "%.1f" % res["50kN"]["lw_rolling_dBA_re_1pW"]).replace(
        "@V25@", "linear adequate" if n25["linear_adequate"] else "NOT adequate").replace(
        "@V50@", "linear adequate" if n50["linear_adequate"] else "NOT adequate"), h=760)
    return res


def impact_dBA(wrsim, out, kind, v, load, rolling_rows=False):
    path = os.path.join(out, "_impact.csv")
    run(["impact"] + kind + ["--speed", "%gkm/h" % v, "--load", load, "--contact-filter",
                             "cnossos:6", "--out", path], wrsim)
    # impact alone: wheel and rail at the "min" rows (-15 dB); the default contact filter 6 is
    # the one removed above, so the point-contact force is kept
    e = emission(wrsim, "--speed", "%gkm/h" % v, "--impact", path, "--wheel-roughness", "cnossos:1",
                 "--rail-roughness", "cnossos:1")
    both = emission(wrsim, "--speed", "%gkm/h" % v, "--impact", path)
    os.remove(path)
    return e["lw_rolling_dBA_re_1pW"], both["lw_rolling_dBA_re_1pW"]


def slope(xs, ys):
    lx = [math.log10(x) for x in xs]
    mx, my = sum(lx) / len(lx), sum(ys) / len(ys)
    return sum((a - mx) * (b - my) for a, b in zip(lx, ys)) / sum((a - mx) ** 2 for a in lx)


def fig3(wrsim, out):
    speeds = [30, 40, 50, 60, 80, 100, 120, 140, 160, 180, 200]
    rows = []
    for v in speeds:
        rc = emission(wrsim, "--speed", "%gkm/h" % v)["lw_rolling_dBA_re_1pW"]
        rd = emission(wrsim, "--speed", "%gkm/h" % v, "--wheel-roughness", "cnossos:5")["lw_rolling_dBA_re_1pW"]
        f = {W: impact_dBA(wrsim, out, ["--flat", "50mm"], v, W) for W in ("25kN", "50kN", "100kN")}
        rows.append([v, rc, rd, f["25kN"][0], f["50kN"][0], f["100kN"][0], f["50kN"][1]])
    write_csv(os.path.join(out, "noise3.csv"),
              ["speed_km_h", "rolling_cast_iron_dBA", "rolling_disc_dBA", "flat_25kN_dBA",
               "flat_50kN_dBA", "flat_100kN_dBA", "rolling_cast_iron_plus_flat_50kN_dBA"], rows)
    s = {k: slope(speeds, [r[i] for r in rows]) for k, i in
         (("rc", 1), ("rd", 2), ("f25", 3), ("f50", 4), ("f100", 5))}
    figure(out, "noise3", "impact noise of a 50 mm wheel flat against rolling noise over speed",
           "noise3.csv", """
set logscale x
set xrange [28:215]
set xtics (30, 40, 50, 60, 80, 100, 120, 160, 200)
set xlabel 'speed (km/h)'
set ylabel 'L_{WA} per vehicle (dB(A) re 1 pW)'
set title "CNOSSOS sound power, 4 axles, vehicle 6 / track 7: rolling (EN ISO 3095 rail) and the equivalent\\nroughness of a new 50 mm flat on every wheel (wrsim impact, one flat impact per revolution)"
set key left top
plot 'noise3.csv' skip 1 u 1:2 w lp lt 1 pt 7 t sprintf('rolling, cast-iron wheel (%%.0f lg V)', %f), \\
     '' skip 1 u 1:3 w lp lt 6 pt 6 t sprintf('rolling, disc-braked wheel (%%.0f lg V)', %f), \\
     '' skip 1 u 1:4 w lp lt 4 pt 4 t sprintf('flat, 25 kN (%%.0f lg V)', %f), \\
     '' skip 1 u 1:5 w lp lt 2 pt 5 t sprintf('flat, 50 kN (%%.0f lg V)', %f), \\
     '' skip 1 u 1:6 w lp lt 5 pt 13 t sprintf('flat, 100 kN (%%.0f lg V)', %f), \\
     '' skip 1 u 1:7 w l lt 3 t 'cast-iron rolling + flat, 50 kN'
""" % (s["rc"], s["rd"], s["f25"], s["f50"], s["f100"]))
    return rows, s


def fig4(wrsim, out):
    speeds = [40, 60, 80, 100, 140, 200]
    rows = []
    for v in speeds:
        rc = emission(wrsim, "--speed", "%gkm/h" % v)["lw_rolling_dBA_re_1pW"]
        tab = emission(wrsim, "--speed", "%gkm/h" % v, "--impact", "cnossos:3", "--wheel-roughness",
                       "cnossos:1", "--rail-roughness", "cnossos:1")["lw_rolling_dBA_re_1pW"]
        dn = impact_dBA(wrsim, out, ["--joint", "step:2mm"], v, "50kN")[0]
        up = impact_dBA(wrsim, out, ["--joint", "step:-1mm"], v, "50kN")[0]
        dp = impact_dBA(wrsim, out, ["--dip", "1mm:0.6m", "--joint", "step:0.5mm"], v, "50kN")[0]
        rows.append([v, rc, tab, dn, up, dp])
    write_csv(os.path.join(out, "noise4.csv"),
              ["speed_km_h", "rolling_cast_iron_dBA", "cnossos_joint_row3_dBA", "step_down_2mm_dBA",
               "step_up_1mm_dBA", "dipped_joint_1mm_0.6m_step_0.5mm_dBA"], rows)
    s = [slope(speeds, [r[i] for r in rows]) for i in range(1, 6)]
    figure(out, "noise4", "rail joints against rolling noise over speed", "noise4.csv", """
set logscale x
set xrange [38:210]
set xtics (40, 60, 80, 100, 140, 200)
set xlabel 'speed (km/h)'
set ylabel 'L_{WA} per vehicle (dB(A) re 1 pW)'
set title "One joint per 100 m, 50 kN wheels, 4 axles, vehicle 6 / track 7 (impact alone)\\nagainst rolling noise of a cast-iron wheel on EN ISO 3095 rail"
set key left top
plot 'noise4.csv' skip 1 u 1:2 w lp lt 1 pt 7 t sprintf('rolling (%%.0f lg V)', %f), \\
     '' skip 1 u 1:3 w lp lt 6 pt 6 t sprintf('CNOSSOS table, single joint (%%.0f lg V)', %f), \\
     '' skip 1 u 1:4 w lp lt 2 pt 5 t sprintf('step down 2 mm, 5 mm gap (%%.0f lg V)', %f), \\
     '' skip 1 u 1:5 w lp lt 3 pt 9 t sprintf('step up 1 mm, 5 mm gap (%%.0f lg V)', %f), \\
     '' skip 1 u 1:6 w lp lt 4 pt 4 t sprintf('dipped joint 1 mm / 0.6 m + 0.5 mm step (%%.0f lg V)', %f)
""" % tuple(s))
    return rows, s


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--wrsim", default=os.path.join(ROOT, "build/wrsim"))
    ap.add_argument("--out", default=os.path.join(ROOT, "docs/noise"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rail = corrugated_row(a.out)
    f1 = fig1(a.wrsim, a.out)
    print("noise1: rolling %.2f dB(A), with one joint/100 m %.2f dB(A)" % (f1[0]["lw_rolling_dBA_re_1pW"], f1[1]["lw_rolling_dBA_re_1pW"]))
    f2 = fig2(a.wrsim, a.out, rail)
    for W, r in f2.items():
        n = r["nonlinear"]
        print("noise2 %s: linear %.2f -> NL %.2f dB(A); max |dL_F| %.2f dB at %g Hz; rms/u0 %.3f; "
              "adequate %s; rms criterion %s; loss of contact %.2f %%" %
              (W, r["lw_rolling_linear_dBA_re_1pW"], r["lw_rolling_dBA_re_1pW"], n["max_abs_delta_LF_dB"],
               n["max_abs_delta_LF_f_Hz"], n["rms_over_u0"], n["linear_adequate"],
               n["rms_criterion_linear"], n["loss_of_contact_percent"]))
    rows, s = fig3(a.wrsim, a.out)
    print("noise3 slopes (dB per decade of speed):", {k: round(v, 1) for k, v in s.items()})
    for r in rows:
        print("  %5g km/h: rolling %.1f / disc %.1f; flat 25/50/100 kN %.1f %.1f %.1f" % tuple(r[:6]))
    rows, s = fig4(a.wrsim, a.out)
    print("noise4 slopes:", [round(x, 1) for x in s])
    for r in rows:
        print("  %5g km/h: rolling %.1f; CNOSSOS joint %.1f; down %.1f; up %.1f; dip %.1f" % tuple(r))


if __name__ == "__main__":
    main()
