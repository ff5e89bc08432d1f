"""wrsim.emission and wrsim.study against the CLI (`wrsim emission --json`, `wrsim study` and
its --out files): both run the same library routines (wr_api_emission / wr_api_study over
wr_emission_rows_load, wr_cnossos_emission, wr_model_emission_corrected, wr_random_spectrum_list
and the study entries), so the numbers agree to the JSON's 17 digits (1e-12 relative) and to
every printed digit of the study's CSV files, and the refusals carry the library's message.
Environment as test_wrsim.py: WRSIM_CLI, WRSIM_LIBRARY, WRSIM_DATA."""
import csv
import io
import json
import math
import os
import re
import subprocess

import numpy as np
import pytest

import wrsim

CLI = os.environ.get("WRSIM_CLI", "wrsim")
FAST = ["--fs", "102400", "--df", "10"]  # a 0.1 s period: a few ms per run
FAST_KW = {"fs": 102400, "df": 10}


def cli(*args):
    return subprocess.run([CLI, *args], check=True, capture_output=True, text=True).stdout


def cli_refusal(*args):
    """The CLI's exit code and error message (after "wrsim CMD: error: ")."""
    p = subprocess.run([CLI, *args], capture_output=True, text=True)
    m = re.search(r"^wrsim \w+: error: (.*)$", p.stderr, re.M)
    assert p.returncode != 0 and m, p.stderr
    return p.returncode, m.group(1)


def same(got, want, rel=1e-12):
    """got (the package's dict, numpy band arrays) equals want (the CLI's JSON)."""
    if isinstance(want, dict):
        assert set(got) == set(want), (sorted(got), sorted(want))
        for k in want:
            same(got[k], want[k], rel)
    elif isinstance(want, list):  # the CLI's bands: one dict per band, ours a dict of arrays
        assert isinstance(got, dict) and set(got) == set(want[0]), (got, want[0])
        for k in want[0]:
            col = np.array([math.nan if r[k] is None else r[k] for r in want], dtype=float)
            np.testing.assert_allclose(got[k], col, rtol=rel, atol=0, equal_nan=True,
                                       err_msg=k)
    elif isinstance(want, (bool, str)) or want is None:
        assert got == want
    else:
        assert math.isclose(got, want, rel_tol=rel, abs_tol=1e-300), (got, want)


EMISSION_CASES = [
    # (CLI options, the package's keywords)
    (["--speed", "80km/h"], {"speed": "80km/h"}),
    (["--speed", "120km/h", "--axles", "2", "--wheel-roughness", "cnossos:1",
      "--rail-roughness", "cnossos:2", "--contact-filter", "cnossos:3", "--vehicle-transfer",
      "cnossos:2", "--track-transfer", "cnossos:1"],
     {"speed": 120 / 3.6, "axles": 2, "wheel_roughness": "cnossos:1",
      "rail_roughness": "cnossos:2", "contact_filter": "cnossos:3",
      "vehicle_transfer": "cnossos:2", "track_transfer": "cnossos:1"}),
    (["--speed", "100km/h", "--impact", "cnossos:2", "--joint-density", "3"],
     {"speed_m_s": 100 / 3.6, "impact": "cnossos:2", "joint_density": 3}),
    (["--speed", "90km/h", "--impact", "cnossos:1"], {"speed": "90km/h", "impact": "cnossos:1"}),
    (["--speed", "100km/h", "--flow", "12", "--superstructure-transfer", "cnossos:3", "--bridge",
      "cnossos:4"],
     {"speed": "100km/h", "flow": 12, "superstructure_transfer": "cnossos:3",
      "bridge": "cnossos:4"}),
    (["--speed", "70km/h", "--bridge", "cnossos:2", "--flow", "30"],
     {"speed": "70km/h", "bridge": "cnossos:2", "flow": 30}),
    (["--speed", "60km/h", "--interp", "level"], {"speed": "60km/h", "interp": "level"}),
    (["--speed", "140km/h", "--wheel-roughness", "cnossos-disc", "--rail-roughness",
      "iso3095"],
     {"speed": "140km/h", "wheel_roughness": "cnossos-disc", "rail_roughness": "iso3095"}),
]


@pytest.mark.parametrize("args,kw", EMISSION_CASES)
def test_emission_matches_cli_json(args, kw):
    same(wrsim.emission(**kw), json.loads(cli("emission", *args, "--json")))


def test_emission_nonlinear_on_a_continuous_track_matches_cli_json():
    args = ["--speed", "100km/h", "--nonlinear", "--load", "50kN", "--realisations", "2",
            "--track", "continuous", "--threshold", "0.5", "--fmax", "4000"] + FAST
    got = wrsim.emission(speed="100km/h", nonlinear=True, load="50kN", realisations=2,
                         track="continuous", threshold=0.5, fmax=4000, **FAST_KW)
    want = json.loads(cli("emission", *args, "--json"))
    same(got, want)
    assert got["nonlinear"]["realisations"] == 2 and got["nonlinear"]["load_N"] == 50e3
    assert np.isnan(got["bands"]["delta_LF_dB"][-1])  # above fmax: no correction


def test_emission_nonlinear_with_its_defaults_matches_cli_json():
    want = json.loads(cli("emission", "--speed", "80km/h", "--nonlinear", "--realisations", "1",
                          *FAST, "--json"))
    same(wrsim.emission(speed="80km/h", nonlinear=True, realisations=1, **FAST_KW), want)


def test_emission_warns_where_the_speed_holds_end_values():
    p = subprocess.run([CLI, "emission", "--speed", "5", "--json"], capture_output=True,
                       text=True, check=True)
    with pytest.warns(UserWarning) as w:
        got = wrsim.emission(speed=5)
    assert str(w[0].message) == p.stderr.strip()
    same(got, json.loads(p.stdout))


def test_emission_result_is_a_result_with_the_cli_json_as_dict():
    r = wrsim.emission(speed="80km/h", flow=10)
    want = json.loads(cli("emission", "--speed", "80km/h", "--flow", "10", "--json"))
    assert r.lw_per_metre_dBA_re_1pW_m == want["lw_per_metre_dBA_re_1pW_m"]
    assert r.to_dict()["bands"] == want["bands"]


@pytest.mark.parametrize("args,kw", [
    (["--speed", "-3"], {"speed": -3}),
    (["--speed", "1e300"], {"speed": 1e300}),
    (["--speed", "80", "--axles", "1.5"], {"speed": 80, "axles": 1.5}),
    (["--speed", "80", "--track-transfer", "cnossos:42"], {"speed": 80,
                                                            "track_transfer": "cnossos:42"}),
    (["--speed", "80", "--wheel-roughness", "cnossos:abc"], {"speed": 80,
                                                              "wheel_roughness": "cnossos:abc"}),
    (["--speed", "80", "--wheel-roughness", "nosuch"], {"speed": 80, "wheel_roughness": "nosuch"}),
    (["--speed", "80", "--impact", "cnossos:0"], {"speed": 80, "impact": "cnossos:0"}),
    (["--speed", "80", "--impact", "cnossos:3", "--joint-density", "1e300"],
     {"speed": 80, "impact": "cnossos:3", "joint_density": 1e300}),
    (["--speed", "80", "--joint-density", "2"], {"speed": 80, "joint_density": 2}),
    (["--speed", "80", "--interp", "cubic"], {"speed": 80, "interp": "cubic"}),
    (["--speed", "80", "--nonlinear", "--fmax", "100"], {"speed": 80, "nonlinear": True,
                                                         "fmax": 100}),
])
def test_emission_refuses_what_the_cli_refuses_with_the_library_message(args, kw):
    rc, msg = cli_refusal("emission", *args)
    assert rc == 1  # malformed content (WR_EFORMAT, a WrsimError) or a bad value (WR_EINVAL)
    with pytest.raises(wrsim.WrsimError) as e:
        wrsim.emission(**kw)
    assert str(e.value) == msg
    assert isinstance(e.value, wrsim.WrsimValueError) == (e.value.status == -1)


def test_emission_of_an_unreadable_row_is_an_io_error_naming_the_option(tmp_path):
    path = str(tmp_path / "none.csv")
    rc, msg = cli_refusal("emission", "--speed", "80", "--impact", path)
    assert rc == 2
    with pytest.raises(wrsim.WrsimError) as e:
        wrsim.emission(speed=80, impact=path)
    assert not isinstance(e.value, wrsim.WrsimValueError)
    assert str(e.value) == msg and msg.startswith("--impact: cannot open")


@pytest.mark.parametrize("kw", [{"load": "50kN"}, {"realisations": 2}, {"threshold": 0.5},
                                {"fmax": 4000}, {"seed": 3}, {"track": "continuous"},
                                {"wheel_mass": 500}])
def test_emission_refuses_the_correction_s_settings_without_nonlinear(kw):
    opt = "--" + next(iter(kw)).replace("_", "-")
    rc, msg = cli_refusal("emission", "--speed", "80", opt, str(next(iter(kw.values()))))
    assert rc == 1 and "applies to the non-linear correction" in msg
    with pytest.raises(wrsim.WrsimValueError, match="applies to the non-linear correction"):
        wrsim.emission(speed=80, **kw)


def test_emission_refuses_contact_and_wheel_settings():
    with pytest.raises(wrsim.WrsimValueError, match="wrsim emission has no option --contact"):
        wrsim.emission(speed=80, contact="linear")
    with pytest.raises(wrsim.WrsimValueError, match="wrsim emission has no option --wheels"):
        wrsim.emission(speed=80, nonlinear=True, wheels=2, axle_spacing=2.5)


# ---- study ----------------------------------------------------------------------------------

def fmt_case(c):
    """A case of wrsim.study as the CLI's table.csv row (its printf formats)."""
    nreal = c["realisations"]

    def spread(k):
        return "".join(",%.6g" % c["%s_%s" % (k, s)] for s in ("mean", "min", "max", "p05",
                                                                "p95")) if nreal > 1 else ""
    return ("%s,%.6g,%.6g,%.6e,%.6e,%.6f,%.6f" % (c["spectrum"], c["speed_m_s"], c["load_N"],
                                                 c["rms_roughness_m"], c["u0_m"],
                                                 c["rms_over_u0"], c["mean_abs_diff_dB"])
            + spread("mean_abs_diff_dB") + ",%.6f" % c["loss_of_contact_percent"]
            + spread("loss_of_contact_percent") + ",%.6f" % c["max_force_over_load"]
            + spread("max_force_over_load")
            + ",%.6f,%g,%d,%d,%d,%d,%d,%s" % (c["max_abs_diff_dB"], c["f_max_abs_diff_Hz"],
                                              c["separations"], c["transient_periods"],
                                              c["transient_converged"], c["seed"],
                                              c["realisations"], c["status"]))


def fmt_bands(b):
    """A case's bands as the CLI's bands_<spectrum>_<load>N.csv rows."""
    spread = [k for k in ("diff_mean_dB", "diff_min_dB", "diff_max_dB", "diff_p05_dB",
                          "diff_p95_dB", "level_nl_mean_dB_re_1N", "level_lin_mean_dB_re_1N",
                          "level_nl_p05_dB_re_1N", "level_nl_p95_dB_re_1N") if k in b]
    rows = []
    for i in range(b["f_Hz"].size):
        rows.append("%g,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f" % tuple(
            b[k][i] for k in ("f_Hz", "f_centre_Hz", "level_nl_dB_re_1N", "level_lin_dB_re_1N",
                              "level_eq1_dB_re_1N", "diff_dB", "roughness_level_dB_re_1um"))
            + "".join(",%.6f" % b[k][i] for k in spread))
    return rows


def check_study(got, outdir, nloads):
    """got against the CLI's --out directory: every printed digit of every file."""
    table = open(os.path.join(outdir, "table.csv")).read().splitlines()
    assert table[1:] == [fmt_case(c) for c in got["cases"]]
    meta = json.load(open(os.path.join(outdir, "study.json")))
    for k in ("seed_first", "seed_last", "realisations", "df_Hz", "fs_Hz", "spectra"):
        assert got[k] == meta[k], k
    for c in got["cases"]:
        name = "bands_%s_%.0fN.csv" % (c["spectrum"], c["load_N"])
        lines = open(os.path.join(outdir, name)).read().splitlines()
        assert lines[0].split(",") == list(c["bands"])
        assert lines[1:] == fmt_bands(c["bands"])
    assert len(got["cases"]) == len(got["spectra"]) * nloads


def test_study_on_two_spectra_and_two_loads_matches_the_cli_files(tmp_path):
    out = str(tmp_path / "s")
    cli("study", "--spectra", "corrugated,tread-braked", "--speed", "40", "--loads",
        "25kN,50kN", "--seed", "2", *FAST, "--out", out)
    got = wrsim.study(spectra="corrugated,tread-braked", speed=40, loads=["25kN", 50e3],
                      seed=2, **FAST_KW)
    check_study(got, out, 2)
    assert [c["spectrum"] for c in got["cases"]] == ["corrugated"] * 2 + ["tread-braked"] * 2
    assert got["spectra"][0]["reconstructed_tm852_spectrum"] is True


def test_study_with_realisations_duration_and_a_fitted_track_matches_the_cli_files(tmp_path):
    out = str(tmp_path / "s")
    cli("study", "--spectra", "corrugated+iso3095", "--loads", "50kN", "--realisations", "3",
        "--duration", "0.2", "--track", "continuous", *FAST, "--out", out)
    got = wrsim.study(spectra="corrugated+iso3095", loads=[50e3], realisations=3,
                      duration=0.2, track="continuous", **FAST_KW)
    check_study(got, out, 1)
    assert got["cases"][0]["mean_abs_diff_dB_p95"] >= got["cases"][0]["mean_abs_diff_dB_p05"]


def test_study_on_two_wheels_matches_the_cli_wheels_csv(tmp_path):
    out = str(tmp_path / "s")
    args = ["--spectra", "corrugated", "--loads", "50kN", "--wheels", "2", "--axle-spacing",
            "2.5", "--track", "continuous"] + FAST
    cli("study", *args, "--out", out)
    got = wrsim.study(spectra="corrugated", loads=[50e3], wheels=2, axle_spacing=2.5,
                      track="continuous", **FAST_KW)
    check_study(got, out, 1)
    rows = list(csv.reader(io.StringIO(open(os.path.join(out, "wheels.csv")).read())))[1:]
    c = got["cases"][0]
    mine = [["%s" % c["spectrum"], "%.6g" % c["load_N"], "%d" % w["wheel"], "%.6g" %
             w["position_m"], "%.6f" % w["mean_abs_diff_dB"], "%.6f" %
             w["loss_of_contact_percent"], "%.6f" % w["max_force_over_load"], "%.6e" %
             w["rms_dynamic_force_N"], "", ""] for w in c["wheels"]]
    assert rows == mine  # fixed wheels: no sleeper passing (empty cells, None here)


def test_a_study_case_is_the_random_case_of_its_load_and_spectrum_to_the_last_digit():
    """The grid's lanes against `wrsim random --json` of one case: 17 digits, not 6."""
    got = wrsim.study(spectra="corrugated", loads=["35kN"], realisations=2, **FAST_KW)
    want = json.loads(cli("random", "--spectrum", "corrugated", "--load", "35kN",
                          "--realisations", "2", *FAST, "--json"))
    c = got["cases"][0]
    for k in ("rms_roughness_m", "u0_m", "rms_over_u0", "mean_abs_diff_dB",
              "loss_of_contact_percent", "max_force_over_load", "transient_periods",
              "separations"):
        same(c[k], want[k])
    for s in ("mean", "min", "max", "p05", "p95"):
        same(c["mean_abs_diff_dB_" + s], want["mean_abs_diff_dB_spread"][s])
    b = {k: [r[k] for r in want["bands"]] for k in want["bands"][0]}
    for k in ("f_Hz", "level_nl_dB_re_1N", "level_lin_dB_re_1N", "level_eq1_dB_re_1N",
              "diff_dB", "roughness_level_dB_re_1um"):
        np.testing.assert_allclose(c["bands"][k], b[k], rtol=1e-12, atol=0, err_msg=k)


@pytest.mark.parametrize("args,kw", [
    (["--spectra", "corrugated,,x"], {"spectra": "corrugated,,x"}),
    (["--spectra", ","], {"spectra": ","}),
    (["--spectra", "nosuch"], {"spectra": "nosuch"}),
    (["--spectra", "cnossos-rail"], {"spectra": "cnossos-rail"}),
    (["--spectra", ",".join(["corrugated"] * 17)], {"spectra": ",".join(["corrugated"] * 17)}),
    (["--spectra", "corrugated", "--speed", "-4"], {"spectra": "corrugated", "speed": -4}),
])
def test_study_refuses_the_spectra_the_cli_refuses_with_its_message(args, kw):
    rc, msg = cli_refusal("study", *args)
    assert rc == 1
    with pytest.raises(wrsim.WrsimValueError) as e:
        wrsim.study(loads=[25e3], **kw)
    assert str(e.value) == msg


@pytest.mark.parametrize("args,kw", [
    (["--loads", "-5"], {"loads": [-5]}),
    (["--loads", "25kN,25kN"], {"loads": [25e3, 25e3]}),
    (["--duration", "-1"], {"duration": -1}),
    (["--realisations", "0"], {"realisations": 0}),
    (["--wheels", "2"], {"wheels": 2}),
    (["--load", "25kN"], {"load": 25e3}),
    (["--contact", "linear"], {"contact": "linear"}),
])
def test_study_refuses_where_the_cli_refuses(args, kw):
    p = subprocess.run([CLI, "study", "--spectra", "corrugated", *args], capture_output=True,
                       text=True)
    assert p.returncode == 1, p.stderr
    kw = dict({"spectra": "corrugated", "loads": [25e3]}, **kw)
    with pytest.raises(wrsim.WrsimValueError):
        wrsim.study(**kw)
