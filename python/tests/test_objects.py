"""Issue 19: values with units, Track and Model objects, results with attributes, to_dict()
as the CLI's --json, to_frame() and params(), each against the CLI (1e-12 relative where the
CLI prints 17 digits) or against the same call with SI numbers (bit for bit)."""
import json
import math
import os
import subprocess

import numpy as np
import pytest

import wrsim

CLI = os.environ.get("WRSIM_CLI", "wrsim")


def cli_json(*args):
    return json.loads(subprocess.run([CLI, *args, "--json"], check=True, capture_output=True,
                                     text=True).stdout)


def same(a, b, rel=1e-12):
    if isinstance(a, dict):
        assert a.keys() == b.keys(), (sorted(a), sorted(b))
        for k in a:
            same(a[k], b[k], rel)
    elif isinstance(a, (list, tuple)):
        assert len(a) == len(b)
        for x, y in zip(a, b):
            same(x, y, rel)
    elif isinstance(a, (bool, str)) or a is None or b is None:
        assert a == b
    else:
        assert math.isclose(a, b, rel_tol=rel, abs_tol=1e-300), (a, b)


def test_unit_strings_are_the_cli_units_and_equal_si_numbers():
    si = wrsim.harmonic(180.0, load_N=50e3, track="continuous", pad_stiffness=5.83e8,
                        rail_mass=60.2, fit_fmax=4000.0)
    txt = wrsim.harmonic("180Hz", load="50kN", track="continuous",
                         pad_stiffness="583MN/m^2", rail_mass="60.2kg/m", fit_fmax="4kHz")
    assert txt == si  # the same bits: "50kN" is 50e3 exactly
    want = cli_json("harmonic", "--freq", "180Hz", "--load", "50kN", "--track", "continuous",
                    "--pad-stiffness", "583MN/m^2", "--rail-mass", "60.2kg/m",
                    "--fit-fmax", "4kHz")
    same(txt.to_dict(), want)
    f1 = wrsim.flat("80km/h", length="50mm", load="40kN")
    f2 = wrsim.flat(80 / 3.6, length=0.05, load_N=40e3)
    assert f1 == f2
    r1 = wrsim.receptance([100.0, 1000.0], track="discrete", transfer="0.6m",
                          sleeper_spacing="60cm")
    r2 = wrsim.receptance([100.0, 1000.0], track="discrete", transfer=0.6, sleeper_spacing=0.6)
    assert np.array_equal(r1, r2)


@pytest.mark.parametrize("kw, msg", [
    ({"load": "25kX"}, "'25kX': unknown unit 'kX' (expected N)"),
    ({"load": "25km/h"}, "'25km/h': unit 'km/h' is not a unit of N"),
    ({"dt": "0x10"}, "'0x10' is not a decimal number (expected s)"),
])
def test_a_bad_unit_is_refused_with_the_cli_message(kw, msg):
    with pytest.raises(wrsim.WrsimValueError, match="setting '%s': %s"
                       % (list(kw)[0], msg.replace("(", r"\(").replace(")", r"\)"))):
        wrsim.harmonic(100.0, **kw)
    cli = subprocess.run([CLI, "harmonic", "--freq", "100", "--%s" % list(kw)[0],
                          list(kw.values())[0]], capture_output=True, text=True)
    assert cli.returncode != 0 and msg in cli.stderr
    with pytest.raises(wrsim.WrsimValueError, match="freq_Hz: '1 kHz x'"):
        wrsim.harmonic("1 kHz x")


def test_a_model_is_reused_and_gives_the_functions_numbers():
    track = wrsim.Track("continuous", pad_stiffness="583MN/m^2")
    m = wrsim.Model(track, load="50kN")
    for f in (100.0, 400.0):
        assert m.harmonic(f) == wrsim.harmonic(f, track="continuous", load_N=50e3,
                                               pad_stiffness=5.83e8)
    a = m.random(seed=3, fs_Hz=51200.0, df_Hz=10.0)
    b = m.random(seed=4, fs_Hz=51200.0, df_Hz=10.0)
    assert a.mean_abs_diff_dB != b.mean_abs_diff_dB
    assert json.dumps(m.random(seed=3, fs_Hz=51200.0, df_Hz=10.0).to_dict()) == json.dumps(a.to_dict())
    assert m.n_wheels == 1 and m.track_model["track"] == "continuous"
    assert m.track_model == track.description


def test_a_track_is_its_settings_and_refuses_what_the_cli_refuses():
    t = wrsim.Track("discrete", rail="UIC60", sleeper_spacing="0.65m")
    f = np.array([100.0, 1070.0])
    assert np.array_equal(t.receptance(f), wrsim.receptance(f, track="discrete", rail="UIC60",
                                                            sleeper_spacing=0.65))
    assert t.fit()["fit"]["rms_error_dB"] == t.description["fit"]["rms_error_dB"]
    with pytest.raises(wrsim.WrsimValueError, match="sleeper_spacing given both"):
        wrsim.harmonic(100.0, track=t, sleeper_spacing=0.6)
    with pytest.raises(wrsim.WrsimValueError, match="pad-stiffness"):
        wrsim.Track("mdof", pad_stiffness=5e8)  # mdof does not use it, as --track mdof
    assert "UIC60" in repr(t)


def test_to_dict_is_the_cli_json_and_results_read_as_attributes():
    got = wrsim.random(load="50kN", spectrum="corrugated", seed=7, realisations=2)
    want = cli_json("random", "--load", "50kN", "--spectrum", "corrugated", "--seed", "7",
                    "--realisations", "2")
    d = got.to_dict()
    json.dumps(d)  # plain Python
    same(d, want)
    assert got.max_force_N == got["max_force_N"] and got.bands is got["bands"]
    with pytest.raises(AttributeError, match="no key 'nope'"):
        got.nope


def test_to_frame_is_long_format_over_bands_wheels_and_time():
    pd = pytest.importorskip("pandas", reason="python3-pandas is installed by make test")
    r = wrsim.random(seed=2, fs_Hz=51200.0, df_Hz=10.0, realisations=2)
    f = r.to_frame()
    assert len(f) == len(r.bands["f_Hz"])
    assert np.array_equal(f["level_nl_dB_re_1N"].to_numpy(), r.bands["level_nl_dB_re_1N"])
    assert np.array_equal(f["level_nl_dB_re_1N_spread_p95"].to_numpy(),
                          r.bands["level_nl_dB_re_1N_spread"]["p95"])
    s = wrsim.sweep(100.0, 400.0, track="continuous", wheels=2, axle_spacing=2.5,
                    excite=1)
    f = s.to_frame()
    n = len(s["f_Hz"])
    assert list(f["wheel"]) == [1] * n + [2] * n
    assert np.array_equal(f["max_force_nl_N"].to_numpy()[n:], s.wheels[1]["max_force_nl_N"])
    h = wrsim.harmonic(310.0, amp_scale=3, history=True)
    f = h.to_frame("history")
    assert list(f.columns) == ["t_s", "roughness_m", "wheel_m", "rail_m", "deflection_m",
                               "force_N"]
    assert np.array_equal(f["force_N"].to_numpy(), h.history["force_N"])
    one = wrsim.harmonic(100.0).to_frame()
    assert len(one) == 1 and one["max_force_N"][0] == wrsim.harmonic(100.0).max_force_N
    assert isinstance(one, pd.DataFrame)


def test_wheel_values_is_an_array_over_the_wheels():
    r = wrsim.harmonic(500.0, track="continuous", wheels=2, axle_spacing=2.5, excite=1,
                       contact="linear", amplitude_m=1e-6, load="50kN")
    v = r.wheel_values("max_dynamic_force_N")
    assert v.shape == (2,) and v[0] == r.wheels[0].max_dynamic_force_N
    assert v[1] == r.wheels[1]["max_dynamic_force_N"]


@pytest.mark.parametrize("args, kw", [
    ((), {}),
    (("--track", "discrete", "--rail", "UIC60"), {"track": "discrete", "rail": "UIC60"}),
    (("--load", "40kN", "--dt", "5us", "--contact", "linear"),
     {"load": "40kN", "dt": "5us", "contact": "linear"}),
])
def test_params_matches_cli_json(args, kw):
    same(wrsim.params(**kw).to_dict(), cli_json("params", *args))


def test_params_with_wheels_modes_and_bogie_matches_cli_json(tmp_path):
    modes = tmp_path / "modes.csv"
    modes.write_text("f_Hz,modal_mass_kg,damping_ratio\n1200,120,0.002\n2500,90,0.001\n")
    want = cli_json("params", "--track", "continuous", "--wheels", "2", "--axle-spacing",
                    "2.6", "--loads", "50kN,45kN", "--wheel-modes", str(modes),
                    "--suspension-stiffness", "1.2MN/m", "--suspension-damping", "10kNs/m",
                    "--bogie-mass", "1.5t")
    got = wrsim.params(track="continuous", wheels=2, axle_spacing="2.6m", loads=[50e3, 45e3],
                       wheel_modes=str(modes), suspension_stiffness="1.2MN/m",
                       suspension_damping="10kNs/m", bogie_mass="1.5t")
    same(got.to_dict(), want)


def test_unit_less_names_fit_options_and_the_single_contact_load():
    assert wrsim.flat(speed="80km/h") == wrsim.flat(80 / 3.6)
    with pytest.raises(wrsim.WrsimValueError, match="freq = 100 and freq_Hz = 200 both set --freq"):
        wrsim.harmonic(freq=100, freq_Hz=200)
    got = wrsim.contact(load="50kN", points=5)
    want = subprocess.run([CLI, "contact", "--load", "50kN", "--points", "5"], check=True,
                          capture_output=True, text=True).stdout.splitlines()
    assert want[0].split(",") == list(got)
    for line, i in zip(want[1:], range(5)):
        for x, k in zip(line.split(","), got):
            if x == "":  # the CLI leaves an undefined ratio empty: NaN here
                assert math.isnan(got[k][i])
            else:
                assert math.isclose(float(x), got[k][i], rel_tol=5e-7, abs_tol=1e-300)  # %.7g
    fitted = wrsim.fit("continuous", den=5, fmax="3kHz")
    same(fitted.to_dict(), cli_json("fit", "--den", "5", "--fmax", "3kHz")["track_model"])
    with pytest.raises(wrsim.WrsimValueError, match="wrsim fit has no option --fit-den"):
        wrsim.fit("continuous", fit_den=6)  # wrsim fit calls it --den


def test_periodic_sleeper_passing_of_a_bogie_matches_cli_json():
    got = wrsim.harmonic(method="periodic", moving=True, speed="72km/h", amplitude_m=0,
                         track="discrete", wheels=2, axle_spacing="2.5m", load="50kN")
    want = cli_json("harmonic", "--method", "periodic", "--moving", "--speed", "72km/h",
                    "--amplitude", "0", "--track", "discrete", "--wheels", "2",
                    "--axle-spacing", "2.5", "--load", "50kN")
    same(got.to_dict(), want)
    assert got.wheels[0].sleeper_passing_harmonics[0]["amplitude_N"] > 0
    with pytest.raises(wrsim.WrsimValueError, match="no roughness"):
        wrsim.harmonic(method="periodic", moving=True, speed=20, track="discrete")


def test_moving_split_matches_cli_and_is_refused_as_the_cli_refuses():
    kw = dict(track="continuous", moving=True, speed=30.0, amplitude_m=0.0, t_max=0.6)
    args = ["--track", "continuous", "--moving", "--speed", "30", "--amplitude", "0",
            "--t-max", "0.6"]
    for split in ("C", "SQRT"):
        got = wrsim.harmonic(300.0, moving_split=split, **kw)
        want = cli_json("harmonic", "--freq", "300", "--moving-split", split, *args)
        same(got.to_dict(), want)
    with pytest.raises(wrsim.WrsimValueError, match="--moving-split X: must be B, C or SQRT"):
        wrsim.harmonic(300.0, moving_split="X", **kw)
    with pytest.raises(wrsim.WrsimValueError, match="moving-split applies to a moving contact"):
        wrsim.harmonic(300.0, moving_split="C", track="continuous")


@pytest.mark.parametrize("fn, kw, args", [
    ("harmonic", dict(freq="500Hz", track="continuous", wheels=2, axle_spacing=2.5, excite=1,
                      contact="linear", amplitude_m=1e-6, load="50kN"),
     ["harmonic", "--freq", "500", "--track", "continuous", "--wheels", "2", "--axle-spacing",
      "2.5", "--excite", "1", "--contact", "linear", "--amplitude", "1e-6", "--load", "50kN"]),
    ("harmonic", dict(freq=250.0, track="discrete", moving=True, speed="72km/h", t_max=0.6),
     ["harmonic", "--freq", "250", "--track", "discrete", "--moving", "--speed", "72km/h",
      "--t-max", "0.6"]),
    ("flat", dict(speed=20.0, track="discrete", moving=True),
     ["flat", "--speed", "20", "--track", "discrete", "--moving"]),
    ("flat", dict(speed=20.0, wheels=2, axle_spacing=2.5, track="continuous", loads=[5e4, 4e4]),
     ["flat", "--speed", "20", "--wheels", "2", "--axle-spacing", "2.5", "--track",
      "continuous", "--loads", "50kN,40kN"]),
    ("random", dict(spectrum="corrugated", speed=40.0, wheels=2, axle_spacing=2.5,
                    track="continuous", seed=2, fs=51200.0, df=10.0),
     ["random", "--spectrum", "corrugated", "--speed", "40", "--wheels", "2", "--axle-spacing",
      "2.5", "--track", "continuous", "--seed", "2", "--fs", "51200", "--df", "10"]),
])
def test_wheels_and_rolling_results_are_the_whole_cli_json(fn, kw, args):
    """Every key of the CLI's --json, not only the common ones: the model's members
    (wheel, integrator, the time-domain track and its fit report, speed) included."""
    same(getattr(wrsim, fn)(**kw).to_dict(), cli_json(*args))


def test_wheel_modes_as_a_csv_or_an_array_match_cli_json(tmp_path):
    modes = [[1200.0, 120.0, 0.002], [2500.0, 90.0, 0.001]]
    csv = tmp_path / "modes.csv"
    csv.write_text("f_Hz,modal_mass_kg,damping_ratio\n"
                   + "".join("%r,%r,%r\n" % tuple(m) for m in modes))
    want = cli_json("harmonic", "--freq", "1000", "--wheel-modes", str(csv), "--amp-scale",
                    "0.3")
    from_csv = wrsim.harmonic(1000.0, wheel_modes=str(csv), amp_scale=0.3)
    from_array = wrsim.harmonic(1000.0, wheel_modes=np.array(modes), amp_scale=0.3)
    same(from_csv.to_dict(), want)
    assert from_array == from_csv
    assert from_csv.wheel["modes"][1] == {"f_Hz": 2500, "modal_mass_kg": 90,
                                          "damping_ratio": 0.001}
    f = np.array([500.0, 1200.0])
    assert np.array_equal(wrsim.receptance(f, wheel=True, wheel_modes=modes),
                          wrsim.receptance(f, wheel=True, wheel_modes=str(csv)))
    with pytest.raises(wrsim.WrsimValueError, match="wheel mode 1: 0.5 Hz, modal mass 120 kg"):
        wrsim.harmonic(1000.0, wheel_modes=[[0.5, 120.0, 0.002]])
    with pytest.raises(wrsim.WrsimValueError, match="3 per mode"):
        wrsim.harmonic(1000.0, wheel_modes=[1200.0, 120.0])


def test_run_many_gives_the_numbers_of_wrsim_batch(tmp_path):
    """run_many over a grid against `wrsim batch --grid` (lanes on, jobs 2): results.csv's
    flattened --json summary, cell by cell (printed with 17 digits)."""
    import csv
    out = tmp_path / "b"
    subprocess.run([CLI, "batch", "--grid", "load=25kN,50kN", "freq=180,310", "--command",
                    "harmonic", "--jobs", "2", "--out", str(out), "--", "--amp-scale", "3"],
                   check=True, capture_output=True, text=True)
    rows = list(csv.DictReader(open(out / "results.csv")))
    cases = [{"study": "harmonic", "load": r["load"], "freq": float(r["freq"]),
              "amp_scale": 3} for r in rows]
    got = wrsim.run_many(cases, processes=2)
    assert len(got) == len(rows) == 4
    for g, r in zip(got, rows):
        assert r["exit_code"] == "0"
        for k in ("max_dynamic_force_N", "max_force_N", "min_force_N",
                  "loss_of_contact_fraction", "max_force_eq1_N"):
            assert math.isclose(float(r[k]), g[k], rel_tol=1e-15), (k, r[k], g[k])
        assert math.isclose(float(r["harmonics_2_amplitude_N"]), g.harmonics[1]["amplitude_N"],
                            rel_tol=1e-15)


def test_a_fit_is_a_model_every_function_takes():
    fitted = wrsim.fit("continuous", rail="UIC60")
    on_fit = wrsim.harmonic(300.0, track=fitted, load="50kN")
    on_track = wrsim.harmonic(300.0, track="continuous", rail="UIC60", load="50kN")
    for k in ("max_force_N", "min_force_N", "max_force_eq1_N", "loss_of_contact_fraction"):
        assert on_fit[k] == on_track[k]  # the same H(s): the same bits
    assert on_fit.track_model["kind"] == "rational"
    with pytest.raises(wrsim.WrsimValueError, match="give one"):
        wrsim.harmonic(300.0, track=fitted, track_a=[1.0])


@pytest.mark.parametrize("kw, args", [
    (dict(wheels=2), ["--wheels", "2"]),
    (dict(wheels=1, wheel_positions=[0, 2.5]), ["--wheels", "1", "--wheel-positions", "0,2.5"]),
    (dict(wheel_positions=[0, 0]), ["--wheel-positions", "0,0"]),
    (dict(wheels=2, axle_spacing=2.5, loads=[5e4]), ["--wheels", "2", "--axle-spacing", "2.5",
                                                     "--loads", "50kN"]),
    (dict(axle_spacing=2.5), ["--axle-spacing", "2.5"]),
    (dict(moving_split="C"), ["--moving-split", "C"]),
    (dict(time_track="rings"), ["--time-track", "rings"]),
    (dict(integrator="rk5"), ["--integrator", "rk5"]),
    (dict(moving=True, moving_split="B", time_track="ring"),
     ["--moving", "--moving-split", "B", "--time-track", "ring"]),
    (dict(bogie_mass=1500), ["--bogie-mass", "1500"]),
    (dict(suspension_stiffness=-1.0), ["--suspension-stiffness", "-1"]),
])
def test_the_wheel_rules_are_the_clis_with_its_messages(kw, args):
    """One set of rules (wr_wheels_resolve) for the CLI's wheel options and the binding's."""
    cli = subprocess.run([CLI, "flat", "--speed", "20", "--track", "continuous", *args],
                         capture_output=True, text=True)
    assert cli.returncode == 1, cli.stderr
    msg = cli.stderr.split("error: ", 1)[1].strip()
    with pytest.raises(wrsim.WrsimValueError) as e:
        wrsim.flat(20.0, track="continuous", **kw)
    assert str(e.value) == msg


def test_one_model_shared_by_threads_gives_the_serial_results():
    """A Model's handle is one thread's at a time (its lock): four threads on one Model run
    its studies one after the other and give the serial numbers."""
    import concurrent.futures
    m = wrsim.Model(track="continuous")
    seeds = [1, 2, 3, 4, 5, 6, 7, 8]
    serial = [m.random(seed=s, fs=51200.0, df=10.0).mean_abs_diff_dB for s in seeds]
    with concurrent.futures.ThreadPoolExecutor(4) as pool:
        par = list(pool.map(lambda s: m.random(seed=s, fs=51200.0, df=10.0).mean_abs_diff_dB,
                            seeds))
    assert par == serial


def test_rail_spectrum_position_and_model_labels():
    got = wrsim.random(rail_spectrum="corrugated", wheels=2, axle_spacing=2.5, speed=30.0,
                       track="continuous", fs=51200.0, df=10.0, seed=3)
    want = cli_json("random", "--rail-spectrum", "corrugated", "--wheels", "2",
                    "--axle-spacing", "2.5", "--speed", "30", "--track", "continuous", "--fs",
                    "51200", "--df", "10", "--seed", "3")
    same(got.to_dict(), want)
    f = np.array([300.0, 1000.0])
    assert np.array_equal(wrsim.Track("discrete", position=0.15).receptance(f),
                          wrsim.receptance(f, track="discrete", position="0.15"))
    m = wrsim.Model()
    m.set(contact="linear", dt="5us", track="continuous")
    assert m.harmonic(180.0).contact == "linear"
    p = m.params()
    same(p.to_dict(), cli_json("params", "--contact", "linear", "--dt", "5us", "--track",
                               "continuous"))
    assert wrsim.Model(seed=3, realisations=2).random(fs=51200.0, df=10.0).seed == 3


def test_tracks_fits_and_modes_set_on_a_model_and_cli_only_options():
    fitted = wrsim.fit("continuous")
    assert wrsim.Track(fitted).track == "mdof"
    assert wrsim.Model(track=fitted).params()["track"] == "mdof"
    m = wrsim.Model()
    m.set(track=wrsim.Track("continuous", rail="UIC60"))
    assert m.params()["track"] == "continuous"
    assert m.track_model["rail"]["section"] == "UIC60"
    modes = [[1200.0, 120.0, 0.002]]
    m = wrsim.Model(wheel_modes=modes)
    a = m.harmonic(500.0)
    m.set(wheel_modes=np.array(modes + [[2500.0, 90.0, 0.001]]))  # the last wins
    assert m.harmonic(500.0).wheel["modes"][1]["f_Hz"] == 2500
    for call, msg in ((lambda: wrsim.harmonic(100.0, json=True), "--json is the CLI's"),
                      (lambda: wrsim.flat(20.0, speeds=[10, 20]), "one speed per call"),
                      (lambda: wrsim.harmonic(100.0, load="30kN", loads=[3e4]),
                       "give --load .* not both")):
        with pytest.raises(wrsim.WrsimValueError, match=msg):
            call()
    assert np.array_equal(wrsim.decay(fmin_Hz=500, fmax=2000)["bands"]["f_Hz"],
                          wrsim.decay(fmin=500, fmax=2000)["bands"]["f_Hz"])
    assert a.max_force_N > 0


@pytest.mark.parametrize("kw, args", [
    (dict(wheels=2, axle_spacing=2.5), ["--wheels", "2", "--axle-spacing", "2.5"]),
    (dict(wheels=2, axle_spacing=2.5, excite=3), ["--wheels", "2", "--axle-spacing", "2.5",
                                                  "--excite", "3"]),
    (dict(wheels=2, axle_spacing=2.5, excite=0), ["--wheels", "2", "--axle-spacing", "2.5",
                                                  "--excite", "0"]),
])
def test_excite_rules_are_the_clis(kw, args):
    cli = subprocess.run([CLI, "harmonic", "--freq", "300", "--track", "continuous", *args],
                         capture_output=True, text=True)
    assert cli.returncode == 1, cli.stderr
    msg = cli.stderr.split("error: ", 1)[1].strip()
    for fn in (lambda: wrsim.harmonic(300.0, track="continuous", **kw),
               lambda: wrsim.sweep(200.0, 400.0, track="continuous", **kw)):
        with pytest.raises(wrsim.WrsimValueError) as e:
            fn()
        assert str(e.value) == msg
