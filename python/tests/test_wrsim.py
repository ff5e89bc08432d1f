"""The Python package against the CLI: the same settings through `wrsim ... --json` (or CSV)
and through wrsim.* must give the same numbers (both call libwrsim; the CLI links it
statically, the package loads libwrsim.so). Tolerances: 1e-12 relative where the CLI prints
17 significant digits (JSON), the printed precision otherwise (CSV %.8e / %.10e).
Environment: WRSIM_CLI (the wrsim executable; default `wrsim` on PATH) and WRSIM_LIBRARY."""
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import wrsim

CLI = os.environ.get("WRSIM_CLI", "wrsim")


def cli(*args):
    return subprocess.run([CLI, *args], check=True, capture_output=True, text=True).stdout


def cli_json(*args):
    return json.loads(cli(*args, "--json"))


def same(a, b, rel):
    if isinstance(a, dict):
        assert a.keys() == b.keys()
        for k in a:
            same(a[k], b[k], rel)
    elif isinstance(a, list):
        assert len(a) == len(b)
        for x, y in zip(a, b):
            same(x, y, rel)
    elif isinstance(a, (bool, str)) or a is None:
        assert a == b
    else:
        assert math.isclose(a, b, rel_tol=rel, abs_tol=1e-300), (a, b)


def test_library_version_is_the_package_version():
    assert wrsim.library_version() == wrsim.__version__


def test_harmonic_matches_cli_json_for_table2_track():
    got = wrsim.harmonic(180.0)
    want = cli_json("harmonic", "--freq", "180")
    same(got, want, 1e-12)
    assert got["max_dynamic_force_N"] > 2.5e4  # Fig. 5 at 180 Hz: above eq. (1)'s 25.0 kN


def test_harmonic_matches_cli_json_on_a_fitted_continuous_track_at_3x_roughness():
    got = wrsim.harmonic(93.7, load_N=50e3, amp_scale=3, track="continuous",
                         pad_stiffness_N_m2=7.21e8, steps_per_period=256)
    want = cli_json("harmonic", "--freq", "93.7", "--load", "50000", "--amp-scale", "3",
                    "--track", "continuous", "--pad-stiffness", "7.21e8",
                    "--steps-per-period", "256")
    same(got, want, 1e-12)


def test_receptance_matches_cli_csv_continuous_and_discrete():
    f = np.geomspace(50.0, 5000.0, 7)
    for track, extra in (("continuous", {}), ("discrete", {"position": "sleeper"})):
        got = wrsim.receptance(f, track=track, **extra)
        args = ["receptance", "--track", track, "--fmin", "50", "--fmax", "5000", "--points", "7"]
        if extra:
            args += ["--position", "sleeper"]
        rows = np.loadtxt(cli(*args).splitlines()[1:], delimiter=",")
        np.testing.assert_allclose(got.real, rows[:, 1], rtol=2e-8, atol=0)
        np.testing.assert_allclose(got.imag, rows[:, 2], rtol=2e-8, atol=0)


def test_causal_support_damping_matches_cli_and_is_refused_by_name():
    f = np.geomspace(10.0, 5000.0, 6)
    got = wrsim.receptance(f, track="discrete", support_damping="causal")
    args = ["receptance", "--track", "discrete", "--fmin", "10", "--fmax", "5000", "--points",
            "6", "--support-damping", "causal"]
    rows = np.loadtxt(cli(*args).splitlines()[1:], delimiter=",")
    np.testing.assert_allclose(got.real, rows[:, 1], rtol=2e-8, atol=0)
    np.testing.assert_allclose(got.imag, rows[:, 2], rtol=2e-8, atol=0)
    # the causal layers' static stiffness is below K (docs/track.md): softer at 10 Hz
    assert abs(got[0]) > 1.5 * abs(wrsim.receptance(10.0, track="discrete"))
    with pytest.raises(wrsim.WrsimValueError, match="hysteretic or causal"):
        wrsim.receptance(100.0, track="discrete", support_damping="viscous")


def test_receptance_of_mdof_is_its_own_rational_function():
    # H(s) = (b1 s + b2) / (s^2 + a1 s + a2) set through track_a/track_b, evaluated by numpy.
    a, b = [412.7, 3.93e7], [2.31e-6, 0.517]
    f = np.array([3.7, 287.0, 1913.0])
    s_ = 2j * np.pi * f
    want = (b[0] * s_ + b[1]) / (s_ ** 2 + a[0] * s_ + a[1])
    got = wrsim.receptance(f, track="mdof", track_a=a, track_b=b)
    np.testing.assert_allclose(got, want, rtol=1e-13)


def test_random_matches_cli_json_two_realisations():
    got = wrsim.random(load_N=50e3, spectrum="corrugated", seed=7, realisations=2)
    want = cli_json("random", "--load", "50000", "--spectrum", "corrugated", "--seed", "7",
                    "--realisations", "2")
    bands = got.pop("bands")
    wbands = want.pop("bands")
    got["roughness"] = want["roughness"]
    same(got, want, 1e-12)
    for j, row in enumerate(wbands):
        for k, v in row.items():
            g = bands[k]
            if isinstance(v, dict):
                for s, x in v.items():
                    assert math.isclose(g[s][j], x, rel_tol=1e-12)
            else:
                assert math.isclose(g[j], v, rel_tol=1e-12, abs_tol=1e-12)


def test_roughness_matches_cli_series():
    r = wrsim.roughness("iso3095", duration_s=0.01, fs_Hz=102400, seed=11, speed_m_s=30.0)
    rows = np.loadtxt(cli("roughness", "--spectrum", "iso3095", "--duration", "0.01", "--fs",
                          "102400", "--seed", "11", "--speed", "30").splitlines()[1:],
                      delimiter=",")
    assert r.shape == (1024,)
    np.testing.assert_allclose(r, rows[:, 1], rtol=1e-9, atol=1e-9 * np.abs(r).max())


def test_library_errors_become_exceptions_with_the_message():
    with pytest.raises(wrsim.WrsimValueError, match="wrsim harmonic has no option --no-such"):
        wrsim.harmonic(100.0, no_such=3)
    with pytest.raises(wrsim.WrsimValueError, match="freq_Hz = -5"):
        wrsim.harmonic(-5.0)
    with pytest.raises(wrsim.WrsimError, match="bumpy"):
        wrsim.random(spectrum="bumpy")
    with pytest.raises(wrsim.WrsimValueError, match="-1"):
        wrsim.set_num_threads(-1)


def test_random_refuses_what_the_cli_refuses():
    # a wheel that never returns to the rail: the CLI exits 2, the package raises (same rule,
    # wr_random_result_check), not band levels of -inf
    r = subprocess.run([CLI, "random", "--spectrum", "extreme", "--load", "100N", "--fs", "40960",
                        "--df", "10"], capture_output=True, text=True)
    assert r.returncode == 2 and "no steady response to report" in r.stderr
    with pytest.raises(wrsim.WrsimError, match="no steady response to report"):
        wrsim.random(load_N=100.0, spectrum="extreme", fs_Hz=40960.0, df_Hz=10.0)


def test_thread_setting_round_trips():
    wrsim.set_num_threads(1)
    assert wrsim.get_num_threads() == 1
    wrsim.set_num_threads(0)
    assert wrsim.get_num_threads() >= 1


def test_missing_library_names_what_was_tried():
    env = dict(os.environ, WRSIM_LIBRARY="/nonexistent/libwrsim.so")
    p = subprocess.run([sys.executable, "-c", "import wrsim"], env=env, capture_output=True,
                       text=True)
    assert p.returncode != 0
    assert "/nonexistent/libwrsim.so" in p.stderr and "WRSIM_LIBRARY" in p.stderr


def test_random_provenance_and_speed_of_a_wavelength_spectrum():
    # iso3095 is not one of the reconstructed TM 852 spectra; its speed is the one given
    got = wrsim.random(load_N=25e3, spectrum="iso3095", speed_m_s=30.0, seed=3)
    want = cli_json("random", "--spectrum", "iso3095", "--speed", "30", "--seed", "3")
    assert got["reconstructed_tm852_spectrum"] is False and got["speed_m_s"] == 30.0
    got.pop("bands")
    want.pop("bands")
    got["roughness"] = want["roughness"]
    same(got, want, 1e-12)


def test_results_do_not_depend_on_the_blas_thread_count():
    # The package makes OpenBLAS single-threaded on import (wr_blas_serial): a harmonic case on
    # a fitted discrete track (LAPACK least squares) gives the same bytes with 1 and 2 BLAS
    # and OpenMP threads, in fresh interpreters so that the environment is read at load.
    code = ("import wrsim; r = wrsim.harmonic(250.0, load_N=50e3, track='discrete'); "
            "print(repr(r['max_dynamic_force_N']), repr(r['deflection_over_roughness']))")
    out = []
    for n in ("1", "2"):
        env = dict(os.environ, OPENBLAS_NUM_THREADS=n, OMP_NUM_THREADS=n)
        out.append(subprocess.run([sys.executable, "-c", code], check=True, capture_output=True,
                                  text=True, env=env).stdout)
    assert out[0] == out[1] and out[0].strip()


def test_no_silent_nonsense_from_python_arguments():
    """Issue 20: values the CLI refuses are refused, not replaced by a default or cut short."""
    for amp in (0.0, -1e-5, float("nan"), float("inf")):
        with pytest.raises(wrsim.WrsimValueError, match="amplitude_m"):
            wrsim.harmonic(180.0, amplitude_m=amp)
    with pytest.raises(wrsim.WrsimValueError, match="duration_s = -1"):
        wrsim.roughness("corrugated", duration_s=-1)
    with pytest.raises(wrsim.WrsimValueError, match="duration_s"):
        wrsim.roughness("corrugated", duration_s=float("nan"))
    with pytest.raises(wrsim.WrsimValueError, match="NUL"):
        wrsim.harmonic(180.0, track="mdof\x00x")
    with pytest.raises(wrsim.WrsimValueError, match="NUL"):
        wrsim.roughness("corrugated\x00x")
    for n in (10 ** 9, 2 ** 32 + 3, -1, 1.5):
        with pytest.raises(wrsim.WrsimValueError, match="thread count"):
            wrsim.set_num_threads(n)
    wrsim.set_num_threads(0)
    # a positive amplitude still runs, and equals the CLI's
    same(wrsim.harmonic(180.0, amplitude_m=30e-6)["max_force_N"],
         cli_json("harmonic", "--freq", "180", "--amplitude", "30um")["max_force_N"], 1e-12)


def test_two_names_of_one_setting_are_refused_and_wheel_options_are_settings():
    """Issue 19: load=50e3 with load_N=30e3 silently took one; wheels=2 was 'unknown'."""
    with pytest.raises(wrsim.WrsimValueError, match="both set --load"):
        wrsim.harmonic(180.0, load=50e3, load_N=30e3)
    with pytest.raises(wrsim.WrsimValueError, match="both set --pad-stiffness"):
        wrsim.receptance(500.0, track="discrete", pad_stiffness=5e8, pad_stiffness_N_m2=3e8)
    same(wrsim.harmonic(180.0, load=50e3)["max_force_N"],
         cli_json("harmonic", "--freq", "180", "--load", "50kN")["max_force_N"], 1e-12)
    # the wheel options are settings now (issue 19), refused where the CLI refuses them
    for kw, msg in ((dict(wheels=2), "--wheels 2: give --axle-spacing L or --wheel-positions"),
                    (dict(moving=True), "--moving needs --speed V"),
                    (dict(wheel_modes="/nonexistent/m.csv"), "m.csv"),
                    (dict(wheels=2, axle_spacing=2.5, wheel_positions=[0, 2.5]), "not both")):
        with pytest.raises(wrsim.WrsimError, match=msg):
            wrsim.harmonic(180.0, track="continuous", **kw)


def _common(got, want, rel):
    """The keys of want that got has too, compared (dicts and lists recursively)."""
    keys = set(got) & set(want)
    assert len(keys) >= 8, keys
    for k in keys:
        same(got[k], want[k], rel)


def test_several_wheels_match_cli_json():
    """Issue 19: wheels=, axle_spacing=, excite=: every wheel's result equals the CLI's."""
    got = wrsim.harmonic(500.0, track="continuous", wheels=2, axle_spacing=2.5, excite=1,
                         contact="linear", amplitude_m=1e-6, load_N=50e3)
    want = cli_json("harmonic", "--freq", "500", "--track", "continuous", "--wheels", "2",
                    "--axle-spacing", "2.5", "--excite", "1", "--contact", "linear",
                    "--amplitude", "1e-6", "--load", "50kN")
    assert got["n_wheels"] == want["n_wheels"] == 2 and len(got["wheels"]) == 2
    for g, w in zip(got["wheels"], want["wheels"]):
        same(g, w, 1e-12)
    assert got["wheels"][1]["max_dynamic_force_N"] < 0.1 * got["wheels"][0]["max_dynamic_force_N"]
    got = wrsim.random(load_N=25e3, spectrum="corrugated", speed_m_s=40.0, wheels=2,
                       axle_spacing=2.5, track="continuous", seed=2)
    want = cli_json("random", "--spectrum", "corrugated", "--speed", "40", "--wheels", "2",
                    "--axle-spacing", "2.5", "--track", "continuous", "--seed", "2")
    for g, w in zip(got["wheels"], want["wheels"]):
        wb = w.pop("bands")
        _common(g, w, 1e-12)
        for i, row in enumerate(wb):
            for k, x in row.items():
                assert math.isclose(g["bands"][k][i], x, rel_tol=1e-12, abs_tol=1e-12)
    assert got["wheels"][0]["mean_abs_diff_dB"] != got["wheels"][1]["mean_abs_diff_dB"]


def test_rolling_wheel_matches_cli_sleeper_passing():
    got = wrsim.harmonic(500.0, track="discrete", moving=True, speed=20.0, amplitude_m=0.0)
    want = cli_json("harmonic", "--freq", "500", "--track", "discrete", "--moving", "--speed",
                    "20", "--amplitude", "0")
    same(got["sleeper_passing_Hz"], want["sleeper_passing_Hz"], 1e-12)
    same(got["sleeper_passing_harmonics"], want["sleeper_passing_harmonics"], 1e-12)
    same(got["max_dynamic_force_N"], want["max_dynamic_force_N"], 1e-12)
    assert got["sleeper_passing_harmonics"][0]["amplitude_N"] > 10.0  # V/d = 33.3 Hz excites


def _csv(text):
    lines = text.strip().splitlines()
    head = lines[0].split(",")
    rows = [[float(x) if x else math.nan for x in l.split(",")] for l in lines[1:]]
    return {h: np.array([r[i] for r in rows]) for i, h in enumerate(head)}


def test_harmonic_history_matches_cli_out(tmp_path):
    """Issue 19: time histories as arrays; the CLI's --out history printed with %.10e."""
    got = wrsim.harmonic(310.0, amp_scale=3, history=True)["history"]
    cli("harmonic", "--freq", "310", "--amp-scale", "3", "--out", str(tmp_path / "h.csv"))
    want = _csv((tmp_path / "h.csv").read_text())
    assert got["t_s"].shape == want["t_s"].shape and got["t_s"].size > 100
    for k in ("t_s", "roughness_m", "wheel_m", "rail_m", "deflection_m", "force_N"):
        np.testing.assert_allclose(got[k], want[k], rtol=1e-9, atol=1e-9 * np.abs(want[k]).max())
    assert got["force_N"].min() <= 0  # 3 x Fig. 4 at 310 Hz loses contact


def test_sweep_matches_cli_table_one_and_two_wheels():
    got = wrsim.sweep(100, 800)
    want = _csv(cli("sweep", "--fmin", "100", "--fmax", "800"))
    for k, x in want.items():  # %.6e forces and amplitudes, %.6f ratios and fractions
        fixed = k.startswith(("ratio", "loss", "deflection", "h2"))
        np.testing.assert_allclose(np.asarray(got[k], dtype=float), x, rtol=2e-6,
                                   atol=1e-6 if fixed else 1e-12, err_msg=k)
    got = wrsim.sweep(200, 400, track="continuous", wheels=2, axle_spacing=2.5, excite=1)
    want = _csv(cli("sweep", "--fmin", "200", "--fmax", "400", "--track", "continuous",
                    "--wheels", "2", "--axle-spacing", "2.5", "--excite", "1"))
    w2 = got["wheels"][1]
    for k in ("max_force_nl", "max_force_lin", "max_force_eq1"):
        np.testing.assert_allclose(w2[k + "_N"], want[k + "_2_N"], rtol=2e-6)
    np.testing.assert_allclose(got["max_force_nl_N"], want["max_force_nl_N"], rtol=2e-6)


def test_flat_matches_cli_json_and_history(tmp_path):
    got = wrsim.flat(30.0, rounded=True, length=0.06, history=True)
    want = cli_json("flat", "--speed", "30", "--rounded", "--length", "0.06")
    hist = got.pop("history")
    same(got, want, 1e-12)
    cli("flat", "--speed", "30", "--rounded", "--length", "0.06", "--out",
        str(tmp_path / "f.csv"))
    w = _csv((tmp_path / "f.csv").read_text())
    np.testing.assert_allclose(hist["force_N"], w["force_N"], rtol=1e-9,
                               atol=1e-9 * np.abs(w["force_N"]).max())
    assert abs(hist["force_N"].max() - got["max_force_N"]) < 1e-6 * got["max_force_N"]


def test_fit_saves_a_track_every_function_takes(tmp_path):
    path = tmp_path / "discrete.json"
    tm = wrsim.fit(track="discrete", save=path)
    assert tm["fit"]["rms_error_dB"] < 1.0 and tm["fit"]["n"] == 16 and path.exists()
    a = wrsim.harmonic(500.0, track="discrete")
    b = wrsim.harmonic(500.0, track=str(path))
    assert math.isclose(a["max_dynamic_force_N"], b["max_dynamic_force_N"], rel_tol=1e-12)
    want = cli_json("harmonic", "--freq", "500", "--track", str(path))
    assert math.isclose(b["max_dynamic_force_N"], want["max_dynamic_force_N"], rel_tol=1e-12)


def test_run_many_in_processes_and_threads_equals_serial():
    """Issue 19: many cases through a process pool (and threads: the GIL is released)."""
    cases = [dict(freq_Hz=f, load_N=W) for f in (100.0, 315.0) for W in (25e3, 50e3)]
    cases.append(dict(study="random", load_N=50e3, spectrum="corrugated", seed=3))
    serial = wrsim.run_many(cases)
    pooled = wrsim.run_many(cases, processes=2)
    for a, b in zip(serial, pooled):
        a = dict(a); b = dict(b)
        ab, bb = a.pop("bands", None), b.pop("bands", None)
        same(a, b, 0.0)
        if ab is not None:
            for k in ab:
                np.testing.assert_array_equal(ab[k], bb[k])
    import concurrent.futures
    import threading
    with concurrent.futures.ThreadPoolExecutor(4) as ex:
        threaded = list(ex.map(lambda c: wrsim.harmonic(**c), cases[:4]))
    for a, b in zip(serial[:4], threaded):
        same(a, b, 0.0)
    # the GIL is released while the library computes: this thread counts meanwhile
    done = threading.Event()
    t = threading.Thread(target=lambda: (wrsim.random(spectrum="corrugated", realisations=2),
                                         done.set()))
    t.start()
    n = 0
    while not done.is_set():
        n += 1
    t.join()
    assert n > 10000, n


def test_transfer_effective_and_wheel_receptances_match_cli(tmp_path):
    """Issue 19: receptance(transfer=, effective=, wheel=) as the CLI's --transfer,
    --effective and --wheel (CSV %.8e)."""
    modes = tmp_path / "modes.csv"
    modes.write_text("f_Hz,modal_mass_kg,damping_ratio\n350,90,0.002\n1500,60,0.001\n")
    f = np.array([63.0, 200.0, 700.0, 2500.0])
    fl = ",".join(repr(x) for x in f)
    for kw, args in (
            (dict(track="continuous", transfer=2.5), ["--track", "continuous", "--transfer", "2.5"]),
            (dict(track="discrete", effective=True, wheels=2, axle_spacing=2.5),
             ["--track", "discrete", "--effective", "--wheels", "2", "--axle-spacing", "2.5"]),
            (dict(wheel=True, wheel_modes=str(modes), suspension_stiffness=1e6, bogie_mass=2e3),
             ["--wheel", "--wheel-modes", str(modes), "--suspension-stiffness", "1e6",
              "--bogie-mass", "2000"])):
        got = wrsim.receptance(f, **kw)
        want = _csv(cli("receptance", "--freqs", fl, *args))
        np.testing.assert_allclose(got.real, want["re_m_N"], rtol=1e-8, atol=1e-20)
        np.testing.assert_allclose(got.imag, want["im_m_N"], rtol=1e-8, atol=1e-20)
    with pytest.raises(wrsim.WrsimValueError, match="one of transfer, effective and wheel"):
        wrsim.receptance(f, transfer=1.0, wheel=True)


def test_contact_matches_cli_table():
    """Issue 19: contact() as `wrsim contact` (Fig. 9): the Hertz law, its tangents and their
    ratio (%.6e and %.6f in the CSV; empty where the tangent force <= 0: NaN here)."""
    got = wrsim.contact(loads_N=(25e3, 80e3), umax_m=120e-6, points=61)
    want = _csv(cli("contact", "--loads", "25000,80000", "--umax", "120e-6", "--points", "61"))
    assert set(got) == set(want)
    for k, x in want.items():
        fixed = k.startswith("ratio")
        np.testing.assert_allclose(got[k], x, rtol=2e-6, atol=1e-6 if fixed else 1e-12,
                                   equal_nan=True, err_msg=k)
    assert np.isnan(got["ratio_nl_lin_80000N"][0])  # the tangent is negative at u = 0
