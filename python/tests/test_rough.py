"""Issue 19: Python parity for `wrsim roughness` (the series, --bands, --analyse), the measured
roughness of `wrsim random` (--roughness-file with --resample, --period, --transient,
--welch-segment) and --contact-filter, and `wrsim decay`: each against the CLI's --json
(1e-12 relative) or its CSV (the printed precision), and refused where the CLI refuses.
Environment as test_wrsim.py (WRSIM_CLI, WRSIM_LIBRARY, WRSIM_DATA)."""
import json
import math
import os
import re
import subprocess

import numpy as np
import pytest

import wrsim

CLI = os.environ.get("WRSIM_CLI", "wrsim")
FS, V = 20480.0, 27.5  # the records' sampling rate (Hz) and the distance record's speed (m/s)


def cli(*args, cwd=None):
    return subprocess.run([CLI, *args], check=True, capture_output=True, text=True,
                          cwd=cwd).stdout


def cli_json(*args, cwd=None):
    return json.loads(cli(*args, "--json", cwd=cwd))


def cli_refuses(*args, cwd=None):
    """The CLI's exit 1 and its message (after "error: ")."""
    r = subprocess.run([CLI, *args], capture_output=True, text=True, cwd=cwd)
    assert r.returncode == 1, (args, r.returncode, r.stderr)
    return r.stderr.split("error: ", 1)[-1].strip()


def same(got, want, rel=1e-12, path=""):
    """got (a Result: numpy arrays, NaN) equals want (the CLI's JSON: lists, null)."""
    if isinstance(want, dict):
        assert set(got) == set(want), (path, set(got) ^ set(want))
        for k in want:
            same(got[k], want[k], rel, path + "." + k)
    elif isinstance(want, list):
        assert len(got) == len(want), path
        for i, (g, w) in enumerate(zip(got, want)):
            same(g, w, rel, "%s[%d]" % (path, i))
    elif want is None:
        assert got is None or (isinstance(got, float) and math.isnan(got)), (path, got)
    elif isinstance(want, (bool, str)):
        assert got == want, (path, got, want)
    else:
        assert math.isclose(got, want, rel_tol=rel, abs_tol=1e-300), (path, got, want)


def rows(table):
    """A Result's table of arrays (bands) as the CLI's list of rows."""
    n = len(next(iter(table.values())))
    return [{k: v[i] for k, v in table.items()} for i in range(n)]


def random_same(got, want):
    got = dict(got)
    got["bands"] = rows(got["bands"])
    same(got, want)


# ---- fixtures: measured series and a profile, written in tmp_path -----------------------------

def write_series(d, name, n, kind="t", period=None, jitter=0.0):
    """A two-line roughness record of n samples at FS: time (t_s, m) or distance (x_m at V, um);
    lines at 215 Hz and 1330 Hz (whole cycles in 0.2 s); jitter: the abscissa's relative
    irregularity (a non-uniform record)."""
    rng = np.random.default_rng(7)
    t = 0.125 + np.arange(n) / FS + jitter / FS * rng.uniform(-1, 1, n) * (np.arange(n) % 3 == 1)
    ti = np.arange(n) / FS if period is None else (np.arange(n) % round(period * FS)) / FS
    r = 18e-6 * np.sin(2 * np.pi * 215 * ti) + 4e-6 * np.sin(2 * np.pi * 1330 * ti + 0.3)
    with open(os.path.join(d, name), "w") as f:
        if kind == "t":
            f.write("t_s,roughness_m\n")
            f.writelines("%.17g,%.17g\n" % (a, b) for a, b in zip(t, r))
        else:
            f.write("x_m,roughness_um\n")
            f.writelines("%.17g,%.17g\n" % (a * V, 1e6 * b) for a, b in zip(t, r))
    return name


def write_profile(d, name, n=1200, dx_mm=1.0, jitter=0.0):
    """A two-line rail profile (x_mm, head_um, gauge_um): a 31.4 mm and a 5.2 mm wavelength
    with a trend; jitter: irregular x (a non-uniform record)."""
    x = dx_mm * np.arange(n)
    x[1::4] += jitter * dx_mm
    a = 3.0 * np.sin(2 * np.pi * x / 31.4) + 0.8 * np.sin(2 * np.pi * x / 5.2) + 1e-3 * x
    b = 2.0 * np.sin(2 * np.pi * x / 31.4 + 1.0) + 1.1 * np.sin(2 * np.pi * x / 12.7)
    with open(os.path.join(d, name), "w") as f:
        f.write("# a test profile\nx_mm,head_um,gauge_um\n")
        f.writelines("%.6f,%.6f,%.6f\n" % v for v in zip(x, a, b))
    return name


@pytest.fixture
def here(tmp_path, monkeypatch):
    """tmp_path as the working directory: the file names the CLI prints are the names given."""
    monkeypatch.chdir(tmp_path)
    return str(tmp_path)


# ---- random on a measured series ------------------------------------------------------------------

WELCH = ("--transient", "0.05", "--welch-segment", "0.1")


def test_time_sampled_file_matches_cli(here):
    f = write_series(here, "t.csv", 4096)
    got = wrsim.random(roughness_file=f, transient=0.05, welch_segment_s=0.1)
    want = cli_json("random", "--roughness-file", f, *WELCH)
    assert got["roughness_sampled"] == "time" and got["seed"] is None and not got["periodic"]
    assert got["welch_segments"] == want["welch_segments"] == 2
    random_same(got, want)
    # a load and a track of one's own, units in the values
    got = wrsim.random(load="50kN", track="continuous", roughness_file=f, transient="50ms",
                       welch_segment="0.1s", duration_s=0.16)
    want = cli_json("random", "--roughness-file", f, "--load", "50kN", "--track", "continuous",
                    "--duration", "0.16", *WELCH)
    random_same(got, want)
    # one model, its track fitted once, for several records: each run the CLI's
    m = wrsim.Model(track="continuous", load="50kN", transient=0.05, welch_segment=0.1)
    g = write_series(here, "t2.csv", 3800)
    for name, extra in ((g, []), (f, ["--duration", "0.16"])):
        got = m.random(roughness_file=name, duration_s=0.16 if extra else None)
        want = cli_json("random", "--roughness-file", name, "--load", "50kN", "--track",
                        "continuous", *extra, *WELCH)
        random_same(got, want)


def test_distance_sampled_file_matches_cli(here):
    f = write_series(here, "x.csv", 4096, kind="x")
    for speed in (V, "99km/h"):
        got = wrsim.random(roughness_file=f, speed=speed, transient=0.05, welch_segment=0.1)
        want = cli_json("random", "--roughness-file", f, "--speed", str(speed), *WELCH)
        assert got["roughness_sampled"] == "distance"
        random_same(got, want)
    with pytest.raises(wrsim.WrsimValueError, match="a train speed is needed"):
        wrsim.random(roughness_file=f, transient=0.05, welch_segment=0.1)
    assert "a train speed is needed" in cli_refuses("random", "--roughness-file", f, *WELCH)


def test_non_uniform_file_is_refused_and_resampled(here):
    f = write_series(here, "j.csv", 4096, jitter=0.05)
    msg = cli_refuses("random", "--roughness-file", f, *WELCH)
    assert "j.csv:3" in msg
    with pytest.raises(wrsim.WrsimError, match="j.csv:3") as e:  # WR_EFORMAT: the file's
        wrsim.random(roughness_file=f, transient=0.05, welch_segment=0.1)
    assert msg.split("j.csv:3", 1)[1] in str(e.value)
    got = wrsim.random(roughness_file=f, resample=True, transient=0.05, welch_segment=0.1)
    want = cli_json("random", "--roughness-file", f, "--resample", *WELCH)
    assert got["roughness_resampled"] is True and got["roughness_max_interval_deviation"] > 0.01
    random_same(got, want)


def test_periodic_file_with_period_matches_cli(here):
    f = write_series(here, "p.csv", 8192, period=0.2)
    for extra, kw in (((), {}), (("--duration", "0.4", "--tol-dB", "0.05"),
                                 dict(duration_s=0.4, tol_dB=0.05))):
        got = wrsim.random(roughness_file=f, period=0.2, **kw)
        want = cli_json("random", "--roughness-file", f, "--period", "0.2", *extra)
        assert got["periodic"] and "welch_segments" not in got
        random_same(got, want)
    with pytest.raises(wrsim.WrsimValueError, match="whole"):
        wrsim.random(roughness_file=f, period=0.15)
    assert cli_refuses("random", "--roughness-file", f, "--period", "0.15")


def test_contact_filter_hertz_matches_cli():
    for load, spec in ((25e3, "corrugated"), (50e3, "iso3095")):
        kw = dict(speed_m_s=30.0) if spec == "iso3095" else {}
        got = wrsim.random(load_N=load, spectrum=spec, contact_filter="hertz", fs_Hz=51200.0,
                           df_Hz=10.0, **kw)
        args = ["random", "--load", str(load), "--spectrum", spec, "--contact-filter", "hertz",
                "--fs", "51200", "--df", "10"] + (["--speed", "30"] if kw else [])
        want = cli_json(*args)
        random_same(got, want)
        plain = wrsim.random(load_N=load, spectrum=spec, contact_filter="none", fs_Hz=51200.0,
                             df_Hz=10.0, **kw)
        # the patch averages the short wavelengths out: less roughness at 5 kHz
        assert got["bands"]["roughness_level_dB_re_1um"][-1] < \
            plain["bands"]["roughness_level_dB_re_1um"][-1] - 3


def test_measured_roughness_refusals_are_the_clis(here):
    f = write_series(here, "t.csv", 4096)
    fspec = os.path.join(here, "fspec.csv")  # a frequency spectrum that states no speed
    with open(fspec, "w") as o:
        o.write("f_Hz,level_dB_re_1um\n50,10\n5000,-10\n")
    cases = [  # (Python keywords, CLI options, a phrase of both messages)
        (dict(roughness_file=f, seed=3), ["--roughness-file", f, "--seed", "3"],
         "applies to a synthesised"),
        (dict(roughness_file=f, fs_Hz=51200.0), ["--roughness-file", f, "--fs", "51200"],
         "applies to a synthesised"),
        (dict(roughness_file=f, realisations=2), ["--roughness-file", f, "--realisations", "2"],
         "applies to a synthesised"),
        (dict(roughness_file=f, contact_filter="hertz"),
         ["--roughness-file", f, "--contact-filter", "hertz"], "applies to a synthesised"),
        (dict(roughness_file=f, spectrum="corrugated"),
         ["--roughness-file", f, "--spectrum", "corrugated"], "exactly one of"),
        (dict(roughness_file=f, tol_dB=0.1), ["--roughness-file", f, "--tol-dB", "0.1"],
         "apply to periodic roughness"),
        (dict(roughness_file=f, period=0.2, transient=0.05),
         ["--roughness-file", f, "--period", "0.2", "--transient", "0.05"],
         "it is analysed in whole periods"),
        (dict(spectrum="corrugated", welch_segment=0.1),
         ["--spectrum", "corrugated", "--welch-segment", "0.1"], "apply to a non-periodic"),
        (dict(spectrum="corrugated", period=0.2), ["--spectrum", "corrugated", "--period", "0.2"],
         "applies to"),
        (dict(spectrum="corrugated", contact_filter="soft"),
         ["--spectrum", "corrugated", "--contact-filter", "soft"], "unknown (none or hertz)"),
        (dict(spectrum=fspec, contact_filter="hertz"),
         ["--spectrum", fspec, "--contact-filter", "hertz"], "needs a train speed"),
        (dict(roughness_file=f, wheels=2, axle_spacing=2.5),
         ["--roughness-file", f, "--wheels", "2", "--axle-spacing", "2.5"],
         "synthesises the roughness of each wheel from a spectrum"),
        (dict(roughness_file="nodir/none.csv"), ["--roughness-file", "nodir/none.csv"],
         "cannot open 'nodir/none.csv'"),
    ]
    for kw, args, phrase in cases:
        r = subprocess.run([CLI, "random", *args], capture_output=True, text=True)
        assert r.returncode in (1, 2) and phrase in r.stderr, (args, r.stderr)
        with pytest.raises(wrsim.WrsimError, match=re.escape(phrase)) as e:
            wrsim.random(**kw)
        assert isinstance(e.value, wrsim.WrsimValueError) == (r.returncode == 1), (kw, e.value)
    # a model that ran a spectrum keeps its synthesis settings (fs, df): a file on it is
    # refused, a new model runs
    m = wrsim.Model()
    m.random(fs_Hz=51200.0, df_Hz=10.0)
    with pytest.raises(wrsim.WrsimValueError, match="applies to a synthesised"):
        m.random(roughness_file=f, transient=0.05, welch_segment=0.1)
    assert wrsim.Model(roughness_file=f).random(transient=0.05, welch_segment=0.1)["roughness"] == f


# ---- wrsim roughness ----------------------------------------------------------------------------

def test_roughness_bands_match_cli_meta_and_csv(here):
    for spec, args, kw in (("iso3095", ["--speed", "30"], dict(speed=30)),
                           ("corrugated", ["--fmin", "100", "--fmax", "2000"],
                            dict(fmin=100, fmax="2kHz")),
                           ("cnossos-disc+iso3095", ["--speed", "100km/h"],
                            dict(speed_m_s="100km/h"))):
        got = wrsim.roughness(spec, bands=True, **kw)
        cli("roughness", "--spectrum", spec, "--bands", "--out", "b.csv", *args)
        meta = json.load(open("b.meta.json"))
        for k in ("spectrum", "speed_m_s", "reconstructed_tm852_spectrum", "rms_250Hz_up_m",
                  "rms_all_bands_m", "bands_extrapolated"):
            same(got[k], meta[k], path=k)
        table = np.loadtxt("b.csv", delimiter=",", skiprows=1)
        np.testing.assert_array_equal(got["bands"]["f_Hz"], table[:, 0])
        np.testing.assert_allclose(got["bands"]["level_dB_re_1um"], table[:, 1], rtol=0,
                                   atol=5e-5)
        assert got.to_dict()["bands"][0]["f_Hz"] == table[0, 0]


def test_roughness_series_fmin_fmax_and_low_mode_match_cli():
    for kw, args in ((dict(low_mode="zero"), ["--low-mode", "zero"]),
                     (dict(low_mode="redistribute", fmin_Hz=63, fmax=1000),
                      ["--low-mode", "redistribute", "--fmin", "63", "--fmax", "1000"]),
                     (dict(duration="25ms", fmax_Hz=2500), ["--duration", "0.025",
                                                           "--fmax", "2500"])):
        r = wrsim.roughness("corrugated", fs_Hz=25600, df_Hz=10, seed=4, **kw)
        out = cli("roughness", "--spectrum", "corrugated", "--fs", "25600", "--df", "10",
                  "--seed", "4", *args)
        want = np.loadtxt(out.splitlines()[1:], delimiter=",")[:, 1]
        assert r.shape == want.shape
        np.testing.assert_allclose(r, want, rtol=1e-10, atol=1e-10 * np.abs(want).max())
    a = wrsim.roughness("corrugated", fs_Hz=25600, df="5Hz", seed=4)
    z = wrsim.roughness("corrugated", fs_Hz=25600, df="5Hz", seed=4, low_mode="zero")
    assert not np.array_equal(a, z)  # the 45 Hz line of the 50 Hz band is gone
    with pytest.raises(wrsim.WrsimValueError, match="low-mode sideways: unknown"):
        wrsim.roughness("corrugated", low_mode="sideways")
    with pytest.raises(wrsim.WrsimValueError, match="more than the 5e7"):
        wrsim.roughness("corrugated", duration_s=1000.0)
    assert "more than the 5e7" in cli_refuses("roughness", "--spectrum", "corrugated",
                                              "--duration", "1000")


def test_roughness_analyse_matches_cli_json(here):
    f = write_profile(here, "prof.csv")
    for kw, args in (({}, []), (dict(average="level", lambda_min="2mm", lambda_max=0.2),
                                ["--average", "level", "--lambda-min", "2mm",
                                 "--lambda-max", "0.2"])):
        got = wrsim.roughness(analyse=f, **kw)
        want = cli_json("roughness", "--analyse", f, *args)
        assert got["bands"]["lines_dB_re_1um"].shape == (len(want["bands"]), 2)
        g = dict(got)
        g["line_rms_um"] = list(g["line_rms_um"])
        g["bands"] = [dict(r, lines_dB_re_1um=list(r["lines_dB_re_1um"]))
                      for r in rows(g["bands"])]
        same(g, want)


def test_roughness_analyse_resample_and_save_match_cli(here):
    j = write_profile(here, "jit.csv", jitter=0.3)
    msg = cli_refuses("roughness", "--analyse", j)
    with pytest.raises(wrsim.WrsimError, match="jit.csv:") as e:  # WR_EFORMAT: the file's
        wrsim.roughness(analyse=j)
    assert msg.split("jit.csv:", 1)[1] in str(e.value)
    got = wrsim.roughness(analyse=j, resample=True)
    want = cli_json("roughness", "--analyse", j, "--resample")
    assert got["resampled"] is True
    same(got["bands"]["level_dB_re_1um"].tolist(), [b["level_dB_re_1um"] for b in want["bands"]])
    same(got["max_interval_deviation"], want["max_interval_deviation"])
    f = write_profile(here, "prof.csv")
    for fmt in ("spectrum", "cnossos"):
        wrsim.roughness(analyse=f, format=fmt, save="py_%s.csv" % fmt)
        cli("roughness", "--analyse", f, "--format", fmt, "--out", "cli_%s.csv" % fmt)
        assert open("py_%s.csv" % fmt).read() == open("cli_%s.csv" % fmt).read()
    # the saved spectrum is one every function reads
    assert wrsim.roughness("py_spectrum.csv", speed=30, bands=True)["spectrum"] == "py_spectrum"


def test_roughness_refusals_are_the_clis(here):
    f = write_profile(here, "prof.csv")
    cases = [(dict(analyse=f, seed=2), ["--analyse", f, "--seed", "2"], "does not apply to"),
             (dict(analyse=f, bands=True), ["--analyse", f, "--bands"], "does not apply to"),
             (dict(spectrum="corrugated", average="level"),
              ["--spectrum", "corrugated", "--average", "level"], "only"),
             (dict(analyse=f, average="median"), ["--analyse", f, "--average", "median"],
              "average median: unknown (energy or level)"),
             (dict(analyse=f, format="xml"), ["--analyse", f, "--format", "xml"],
              "format xml: unknown (spectrum or cnossos)"),
             (dict(analyse=f, lambda_min=0.5, lambda_max=0.1),
              ["--analyse", f, "--lambda-min", "0.5", "--lambda-max", "0.1"],
              "must exceed lambda_min"),
             (dict(spectrum="iso3095", bands=True), ["--spectrum", "iso3095", "--bands"],
              "speed")]
    for kw, args, phrase in cases:
        assert phrase in cli_refuses("roughness", *args), args
        with pytest.raises(wrsim.WrsimValueError, match=re.escape(phrase)):
            wrsim.roughness(**kw)


# ---- wrsim decay -----------------------------------------------------------------------------

def decay_same(got, want):
    g = dict(got)
    g["bands"] = rows(g["bands"])
    same(g, want)


def test_decay_continuous_matches_cli():
    for kw, args in (({}, []), (dict(fmin=500, fmax="1kHz", points_per_band=3,
                                     pad_stiffness="600MN/m^2", step=0.1),
                                ["--fmin", "500", "--fmax", "1000", "--points-per-band", "3",
                                 "--pad-stiffness", "600MN/m^2", "--step", "0.1"])):
        got = wrsim.decay(**kw)
        want = cli_json("decay", *args)
        decay_same(got, want)
    assert np.all(np.isfinite(got["bands"]["decay_wave_dB_m"]))


def test_decay_discrete_and_finite_match_cli():
    for track, extra, kw in (
            ("discrete", ["--position", "sleeper", "--step", "0.15"],
             dict(position="sleeper", step="15cm")),
            ("discrete", ["--pad-stiffness-per-support", "150MN/m", "--max-distance", "60"],
             dict(pad_stiffness_per_support="150MN/m", max_distance=60)),
            ("finite", ["--max-distance", "20"], dict(max_distance="20m"))):
        args = ["decay", "--track", track, "--fmin", "500", "--fmax", "630",
                "--points-per-band", "1", *extra]
        got = wrsim.decay(track=track, fmin=500, fmax=630, points_per_band=1, **kw)
        decay_same(got, cli_json(*args))
        assert np.all(np.isnan(got["bands"]["decay_wave_dB_m"]))  # no wave off the continuous
    t = wrsim.Track("discrete", sleeper_spacing=0.65)
    decay_same(wrsim.decay(track=t, fmin=800, fmax=800, points_per_band=1),
               cli_json("decay", "--track", "discrete", "--sleeper-spacing", "0.65", "--fmin",
                        "800", "--fmax", "800", "--points-per-band", "1"))


def test_decay_refusals_are_the_clis():
    for kw, args, phrase in (
            (dict(track="mdof"), ["--track", "mdof"], "needs an exact track"),
            (dict(fmin=2000, fmax=500), ["--fmin", "2000", "--fmax", "500"],
             "need 0 < fmin <= fmax"),
            (dict(fmin=1e-3, fmax=1e9), ["--fmin", "1e-3", "--fmax", "1e9"], "at most 64"),
            (dict(points_per_band=0), ["--points-per-band", "0"], "must be 1..64"),
            (dict(track="continuous", sleeper_spacing=0.6), ["--sleeper-spacing", "0.6"],
             "sleeper-spacing")):
        assert phrase in cli_refuses("decay", *args), args
        with pytest.raises(wrsim.WrsimValueError, match=re.escape(phrase)):
            wrsim.decay(**kw)
