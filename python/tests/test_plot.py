"""wrsim.plot: each helper draws what the result holds (line data against the result's arrays,
shaded spans against the zero-force runs of the history, legend totals against the result's
A-weighted levels) and saves a PNG. matplotlib is optional: without it these tests skip, except
the ones that check the package imports and the clear ImportError. Agg backend (no display).
Environment: as test_wrsim.py (WRSIM_LIBRARY, WRSIM_CLI, WRSIM_DATA)."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import wrsim
from wrsim import plot

try:
    import matplotlib
    matplotlib.use("Agg")  # tests only: the module itself chooses no backend
    import matplotlib.pyplot as plt
except ImportError:
    plt = None

needs_mpl = pytest.mark.skipif(plt is None, reason="matplotlib not installed "
                                                    "(Debian python3-matplotlib)")
CLI = os.environ.get("WRSIM_CLI", "wrsim")
PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    if plt is not None:
        plt.close("all")


def saved_png(ax, tmp_path, name):
    path = tmp_path / name
    ax.figure.savefig(path, dpi=60)
    data = path.read_bytes()
    assert data[:8] == PNG and len(data) > 2000, name
    return path


def lines(ax, gid):
    found = [ln for ln in ax.get_lines() if ln.get_gid() == gid]
    assert found, "no line %r in %s" % (gid, [ln.get_gid() for ln in ax.get_lines()])
    return found


def line(ax, gid):
    ln, = lines(ax, gid)
    return ln


def spans(ax, gid):
    """The x extents (data coordinates) of the axvspan patches tagged gid, in time order."""
    out = []
    for p in ax.patches:
        if p.get_gid() == gid:
            v = p.get_patch_transform().transform(p.get_path().vertices)
            out.append((v[:, 0].min(), v[:, 0].max()))
    return np.array(sorted(out)).reshape(-1, 2)


def collection(ax, gid):
    found = [c for c in ax.collections if c.get_gid() == gid]
    assert len(found) == 1, [c.get_gid() for c in ax.collections]
    return found[0].get_paths()[0].vertices


def has_points(vertices, x, y):
    """Every (x[i], y[i]) is a vertex of the polygon."""
    for xi, yi in zip(x, y):
        assert np.any(np.isclose(vertices[:, 0], xi, rtol=1e-12)
                      & np.isclose(vertices[:, 1], yi, rtol=1e-12)), (xi, yi)


def check_zero_runs(t, force, iv):
    """iv are the runs of force == 0 samples: inside a span every sample is 0, the samples
    just outside are not, and together they cover every zero sample."""
    inside = np.zeros(t.shape, bool)
    for a, b in iv:
        k = (t > a) & (t < b)
        assert k.any() and np.all(force[k] == 0)
        inside |= k
        before, after = np.flatnonzero(t < a), np.flatnonzero(t > b)
        if before.size:
            assert force[before[-1]] > 0
        if after.size:
            assert force[after[0]] > 0
    np.testing.assert_array_equal(inside, force == 0)


# -- the package without matplotlib ------------------------------------------------------------

def test_import_wrsim_does_not_import_matplotlib():
    code = "import sys, wrsim, wrsim.plot; assert 'matplotlib' not in sys.modules, 'imported'"
    subprocess.run([sys.executable, "-c", code], check=True)


def test_without_matplotlib_a_helper_raises_importerror_naming_the_debian_package(monkeypatch):
    for name in ("matplotlib", "matplotlib.pyplot"):
        monkeypatch.setitem(sys.modules, name, None)  # import fails as if not installed
    with pytest.raises(ImportError, match="python3-matplotlib"):
        plot.receptance([100.0, 200.0], [1e-9 + 1e-9j, 2e-9 + 0j])


def test_loss_of_contact_intervals_are_the_zero_runs_with_half_steps_either_side():
    t = np.arange(10) * 0.1
    f = np.array([1.0, 0, 0, 1, 0, 1, 1, 0, 0, 0])
    np.testing.assert_allclose(plot.loss_of_contact_intervals(t, f),
                               [[0.05, 0.25], [0.35, 0.45], [0.65, 0.95]], rtol=1e-12)
    assert plot.loss_of_contact_intervals(t, np.ones(10)).shape == (0, 2)


# -- bands ---------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def random3():
    return wrsim.random(25e3, spectrum="corrugated", realisations=3)


@needs_mpl
def test_bands_draws_the_nl_linear_and_eq1_levels_with_the_p05_p95_spread(random3, tmp_path):
    r = random3
    b = r["bands"]
    ax = plot.bands(r)
    for c, key in (("nl", "level_nl_dB_re_1N"), ("lin", "level_lin_dB_re_1N"),
                   ("eq1", "level_eq1_dB_re_1N")):
        ln = line(ax, "level_" + c)
        np.testing.assert_array_equal(ln.get_xdata(), b["f_Hz"])
        np.testing.assert_array_equal(ln.get_ydata(), b[key])
    for c in ("nl", "lin"):
        sp = b["level_%s_dB_re_1N_spread" % c]
        v = collection(ax, "spread_" + c)
        has_points(v, b["f_Hz"], sp["p05"])
        has_points(v, b["f_Hz"], sp["p95"])
    assert ax.get_xscale() == "log"
    assert ax.get_ylabel() == "force level (dB re 1 N)"
    assert ax.get_xlabel() == "1/3-octave band centre frequency (Hz)"
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "non-linear (Hertz)" in labels and "eq. (1)" in labels
    assert any("p05..p95 of 3 realisations" in s for s in labels)
    saved_png(ax, tmp_path, "bands.png")


@needs_mpl
def test_bands_of_one_realisation_shade_nothing_and_take_the_cli_json_form(tmp_path):
    r = wrsim.random(25e3, spectrum="corrugated", realisations=1)
    ax = plot.bands(r, curves=("nl", "lin"))
    assert not ax.collections
    assert {ln.get_gid() for ln in ax.get_lines()} == {"level_nl", "level_lin"}
    # the CLI's --json: bands as a list of one dict per band, spreads as dicts per band
    js = json.loads(subprocess.run([CLI, "random", "--spectrum", "corrugated",
                                    "--realisations", "2", "--json"], check=True,
                                   capture_output=True, text=True).stdout)
    ax = plot.bands(js)
    np.testing.assert_array_equal(line(ax, "level_nl").get_ydata(),
                                  [row["level_nl_dB_re_1N"] for row in js["bands"]])
    has_points(collection(ax, "spread_nl"), [row["f_Hz"] for row in js["bands"]],
               [row["level_nl_dB_re_1N_spread"]["p95"] for row in js["bands"]])
    saved_png(ax, tmp_path, "bands_cli.png")


@needs_mpl
def test_bands_of_two_wheels_one_line_set_per_wheel_or_the_chosen_wheel(tmp_path):
    r = wrsim.random(25e3, spectrum="corrugated", wheels=2, axle_spacing=2.5,
                     track="continuous")
    ax = plot.bands(r)
    for j in (0, 1):
        w = r["wheels"][j]["bands"]
        np.testing.assert_array_equal(line(ax, "level_nl_%d" % (j + 1)).get_ydata(),
                                      w["level_nl_dB_re_1N"])
        np.testing.assert_array_equal(line(ax, "level_lin_%d" % (j + 1)).get_ydata(),
                                      w["level_lin_dB_re_1N"])
    assert line(ax, "level_nl_1").get_color() != line(ax, "level_nl_2").get_color()
    assert line(ax, "level_nl_2").get_label() == "non-linear (Hertz), wheel 2"
    saved_png(ax, tmp_path, "bands_wheels.png")
    ax = plot.bands(r, wheel=1)
    assert {ln.get_gid() for ln in ax.get_lines()} == {"level_nl_2", "level_lin_2",
                                                       "level_eq1_2"}
    with pytest.raises(ValueError, match="wheel"):
        plot.bands(r, wheel=2)
    with pytest.raises(ValueError, match="random"):
        plot.bands(wrsim.harmonic(180.0))


# -- history -------------------------------------------------------------------------------------

@needs_mpl
def test_history_shades_the_zero_force_intervals_and_draws_the_static_load(tmp_path):
    r = wrsim.harmonic(310.0, amp_scale=3, history=True)  # loses contact once a period
    h = r["history"]
    t, force = h["t_s"], h["force_N"]
    ax = plot.history(r)
    ln = line(ax, "force")
    np.testing.assert_array_equal(ln.get_xdata(), t)
    np.testing.assert_allclose(ln.get_ydata(), force / 1e3, rtol=1e-15)
    iv = spans(ax, "loss_of_contact")
    assert len(iv) >= 2
    np.testing.assert_allclose(iv, plot.loss_of_contact_intervals(t, force), rtol=1e-12)
    check_zero_runs(t, force, iv)
    dt = np.diff(t).mean()
    np.testing.assert_allclose((iv[:, 1] - iv[:, 0]).sum() / (t.size * dt),
                               r["loss_of_contact_fraction"], rtol=1e-9)
    assert line(ax, "static_load").get_ydata()[0] == pytest.approx(25.0)
    assert ax.get_ylabel() == "contact force (kN)" and ax.get_xlabel() == "time (s)"
    saved_png(ax, tmp_path, "history.png")
    ax = plot.history(h, load_N=25e3, shade=False)  # the history dict alone
    assert not spans(ax, "loss_of_contact").size
    assert line(ax, "static_load").get_ydata()[0] == pytest.approx(25.0)


@needs_mpl
def test_history_of_a_flat_per_wheel_spans_add_up_to_the_loss_of_contact_time(tmp_path):
    r = wrsim.flat(20.0, history=True, load_N=40e3)  # one wheel: the result has no load_N
    h = r["history"]
    ax = plot.history(r)
    iv = spans(ax, "loss_of_contact")
    check_zero_runs(h["t_s"], h["force_N"], iv)
    assert (iv[:, 1] - iv[:, 0]).sum() == pytest.approx(r["loss_of_contact_s"], rel=1e-9)
    assert line(ax, "static_load").get_ydata()[0] == pytest.approx(40.0)
    saved_png(ax, tmp_path, "flat.png")

    r = wrsim.flat(20.0, history=True, wheels=2, axle_spacing=2.5, track="continuous")
    h = r["history"]
    ax = plot.history(r, wheel=None)
    for j in (0, 1):
        np.testing.assert_allclose(line(ax, "force_%d" % (j + 1)).get_ydata(),
                                   h["force_N"][j] / 1e3, rtol=1e-15)
        iv = spans(ax, "loss_of_contact_%d" % (j + 1))
        if iv.size:
            check_zero_runs(h["t_s"], h["force_N"][j], iv)
        assert (iv[:, 1] - iv[:, 0]).sum() == pytest.approx(r["wheels"][j]["loss_of_contact_s"],
                                                            rel=1e-9, abs=1e-15)
        assert line(ax, "static_load_%d" % (j + 1)).get_ydata()[0] == \
            pytest.approx(r["wheels"][j]["load_N"] / 1e3)
    assert r["wheels"][0]["loss_of_contact_s"] > 0
    saved_png(ax, tmp_path, "flat_wheels.png")
    ax = plot.history(r, wheel=1)
    assert [ln.get_gid() for ln in ax.get_lines()] == ["force_2", "static_load_2"]
    with pytest.raises(ValueError, match="wheel"):
        plot.history(r, wheel=2)


# -- receptance ----------------------------------------------------------------------------------

@needs_mpl
def test_receptance_magnitude_is_20_log10_abs_alpha_and_phase_its_angle(tmp_path):
    f = np.geomspace(20.0, 5000.0, 60)
    a = wrsim.receptance(f, track="discrete")
    b = wrsim.receptance(f, track="discrete", position="sleeper")
    am, ap = plot.receptance(f, [a, b], label=["midspan", "sleeper"])
    mags, phases = lines(am, "magnitude"), lines(ap, "phase")
    for ln, x in zip(mags, (a, b)):
        np.testing.assert_array_equal(ln.get_xdata(), f)
        np.testing.assert_allclose(ln.get_ydata(), 20 * np.log10(np.abs(x)), rtol=1e-14)
    for ln, x in zip(phases, (a, b)):
        np.testing.assert_allclose(ln.get_ydata(), np.degrees(np.angle(x)), rtol=1e-14)
    assert [ln.get_label() for ln in mags] == ["midspan", "sleeper"]
    assert am.get_ylabel() == "receptance magnitude (dB re 1 m/N)"
    assert ap.get_ylabel() == "phase (degrees)" and ap.get_xlabel() == "frequency (Hz)"
    assert am.get_xscale() == "log" and am.figure is ap.figure
    saved_png(am, tmp_path, "receptance.png")
    # m/N on a log axis; more curves onto the same axes
    am, ap = plot.receptance(f, np.vstack([a, b]), db=False)
    np.testing.assert_allclose(lines(am, "magnitude")[1].get_ydata(), np.abs(b), rtol=1e-15)
    assert am.get_yscale() == "log" and am.get_ylabel() == "receptance magnitude (m/N)"
    plot.receptance(f, a, ax=(am, ap), label="again")
    assert len(lines(am, "magnitude")) == 3 and len(lines(ap, "phase")) == 3


# -- emission ------------------------------------------------------------------------------------

def synthetic_emission():
    """An emission result in the form wrsim.emission() returns: bands a dict of arrays keyed
    by the --json band keys, the A-weighted totals at the top level."""
    f = np.array([50.0, 63, 80, 100, 125, 160, 200, 250])
    track = np.array([73.0, 78, 84, 91, 92, 94, 97, 102])
    vehicle = np.array([98.0, 99, 101, 102, 99, 98, 97, 103])
    lin = 10 * np.log10(10 ** (track / 10) + 10 ** (vehicle / 10))
    delta = np.array([-0.01, -0.02, 0.0, 0.01, 0.3, 0.5, np.nan, np.nan])
    rolling = np.where(np.isnan(delta), lin, lin + delta)
    return {"speed_m_s": 80 / 3.6, "speed_km_h": 80.0, "axles": 4,
            "bands": {"f_Hz": f, "roughness_total_dB_re_1um": np.linspace(17, 10, 8),
                      "lw_track_dB_re_1pW": track, "lw_vehicle_dB_re_1pW": vehicle,
                      "lw_rolling_linear_dB_re_1pW": lin, "delta_LF_dB": delta,
                      "delta_LF_p05_dB": delta - 0.05, "delta_LF_p95_dB": delta + 0.05,
                      "lw_rolling_dB_re_1pW": rolling},
            "lw_track_dBA_re_1pW": 116.52, "lw_vehicle_dBA_re_1pW": 114.43,
            "lw_rolling_linear_dBA_re_1pW": 118.61, "lw_rolling_dBA_re_1pW": 118.74,
            "nonlinear": {"load_N": 25000, "realisations": 2}}


@needs_mpl
def test_emission_draws_each_source_nl_vs_linear_rolling_and_the_dba_totals(tmp_path):
    e = synthetic_emission()
    b = e["bands"]
    ax = plot.emission(e)
    for k in ("lw_track", "lw_vehicle", "lw_rolling", "lw_rolling_linear"):
        ln = line(ax, k)
        np.testing.assert_array_equal(ln.get_xdata(), b["f_Hz"])
        np.testing.assert_array_equal(ln.get_ydata(), b[k + "_dB_re_1pW"])
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "track (rail, sleepers): 116.5 dB(A)" in labels
    assert "vehicle (wheels): 114.4 dB(A)" in labels
    assert "rolling, non-linear correction: 118.7 dB(A)" in labels
    assert "rolling, linear: 118.6 dB(A)" in labels
    v = collection(ax, "delta_LF_spread")  # linear + dL_F p05..p95 where dL_F is given
    ok = ~np.isnan(b["delta_LF_dB"])
    has_points(v, b["f_Hz"][ok], (b["lw_rolling_linear_dB_re_1pW"] + b["delta_LF_p95_dB"])[ok])
    assert ax.get_ylabel() == "sound power level (dB re 1 pW)"
    assert ax.get_xlabel() == "1/3-octave band centre frequency (Hz)"
    assert ax.get_xscale() == "log"
    saved_png(ax, tmp_path, "emission.png")
    # the list-of-dicts form (the CLI's --json), None for an undefined band
    rows = [{k: (None if np.isnan(v[i]) else float(v[i])) for k, v in b.items()}
            for i in range(len(b["f_Hz"]))]
    ax = plot.emission(dict(e, bands=rows), sources=["lw_rolling", "lw_rolling_linear"])
    assert {ln.get_gid() for ln in ax.get_lines()} == {"lw_rolling", "lw_rolling_linear"}
    np.testing.assert_array_equal(line(ax, "lw_rolling").get_ydata(), b["lw_rolling_dB_re_1pW"])


@needs_mpl
def test_emission_of_the_cli_json_linear_and_nonlinear(tmp_path):
    run = [CLI, "emission", "--speed", "80km/h", "--json"]
    lin = json.loads(subprocess.run(run, check=True, capture_output=True, text=True).stdout)
    ax = plot.emission(lin)
    assert {ln.get_gid() for ln in ax.get_lines()} == {"lw_track", "lw_vehicle", "lw_rolling"}
    assert line(ax, "lw_rolling").get_label() == \
        "rolling: %.1f dB(A)" % lin["lw_rolling_dBA_re_1pW"]
    nl = json.loads(subprocess.run(run + ["--nonlinear", "--load", "25kN", "--realisations",
                                          "2"], check=True, capture_output=True,
                                   text=True).stdout)
    ax = plot.emission(nl)
    np.testing.assert_array_equal(line(ax, "lw_rolling_linear").get_ydata(),
                                  [r["lw_rolling_linear_dB_re_1pW"] for r in nl["bands"]])
    assert line(ax, "lw_rolling").get_label() == \
        "rolling, non-linear correction: %.1f dB(A)" % nl["lw_rolling_dBA_re_1pW"]
    collection(ax, "delta_LF_spread")
    saved_png(ax, tmp_path, "emission_cli.png")


@needs_mpl
def test_emission_of_a_real_wrsim_emission_result(tmp_path):
    try:
        e = wrsim.emission(speed="80km/h", nonlinear=True, load="25kN", realisations=2)
    except NotImplementedError:
        pytest.skip("wrsim.emission() not written yet")
    ax = plot.emission(e)
    b = e["bands"]
    f = b["f_Hz"] if isinstance(b, dict) else [r["f_Hz"] for r in b]
    lw = b["lw_rolling_linear_dB_re_1pW"] if isinstance(b, dict) else \
        [r["lw_rolling_linear_dB_re_1pW"] for r in b]
    np.testing.assert_array_equal(line(ax, "lw_rolling_linear").get_xdata(), f)
    np.testing.assert_array_equal(line(ax, "lw_rolling_linear").get_ydata(), lw)
    saved_png(ax, tmp_path, "emission_real.png")


# -- sweep ---------------------------------------------------------------------------------------

@needs_mpl
def test_sweep_draws_the_max_forces_and_their_ratios(tmp_path):
    s = wrsim.sweep(50, 5000, load_N=50e3)
    ax = plot.sweep(s)
    for gid, key in (("nl", "max_force_nl_N"), ("lin", "max_force_lin_N"),
                     ("eq1", "max_force_eq1_N")):
        np.testing.assert_array_equal(line(ax, gid).get_xdata(), s["f_Hz"])
        np.testing.assert_allclose(line(ax, gid).get_ydata(), s[key] / 1e3, rtol=1e-15)
    assert ax.get_ylabel() == "maximum dynamic force (kN)"
    saved_png(ax, tmp_path, "sweep.png")
    ax = plot.sweep(s, kind="ratio")
    np.testing.assert_allclose(line(ax, "nl_lin").get_ydata(), s["ratio_nl_lin"], rtol=1e-12)
    np.testing.assert_allclose(line(ax, "nl_eq1").get_ydata(),
                               s["max_force_nl_N"] / s["max_force_eq1_N"], rtol=1e-15)
    saved_png(ax, tmp_path, "sweep_ratio.png")
