"""wrsim.impact and wrsim.threshold against the CLI: the same options through `wrsim impact
--json` / `wrsim threshold --json` and through the package must give the same numbers (both
run the library's wr_impact_from_options + wr_model_impact_run and
wr_threshold_study_from_options + wr_threshold_study_run; the CLI prints 17 significant
digits, which round-trip a double: the numbers agree bit for bit), and the package must
refuse what the CLI refuses, with the library's message (the CLI's text after "error: ").
Environment: WRSIM_CLI (the wrsim executable; default `wrsim` on PATH) and WRSIM_LIBRARY."""
import json
import os
import subprocess

import numpy as np
import pytest

import wrsim

CLI = os.environ.get("WRSIM_CLI", "wrsim")


def cli_json(*args):
    return json.loads(subprocess.run([CLI, *args, "--json"], check=True, capture_output=True,
                                     text=True).stdout)


def cli_refusal(*args):
    """The CLI's exit code and its error message (the text after "error: ")."""
    p = subprocess.run([CLI, *args], capture_output=True, text=True)
    line = [x for x in p.stderr.splitlines() if ": error: " in x][-1]
    return p.returncode, line.split(": error: ", 1)[1]


def same(got, want):
    """The package's result as the CLI's JSON: the same keys in the same order, and the same
    numbers bit for bit (the JSON's 17 digits round-trip a double)."""
    d = got.to_dict()
    assert list(d) == list(want)
    assert d == want, [(k, d[k], want[k]) for k in d if d[k] != want[k]]


# ---- impact --------------------------------------------------------------------------------

IMPACT_CASES = [
    # a new flat (the answer file's case), with the unit-less and unit-named keywords
    (dict(flat="50mm", speed=30), ["--flat", "50mm", "--speed", "30"]),
    # a rounded flat of a given depth on a heavier wheel at 50 kN
    (dict(flat_m=0.0385, rounded=True, depth="0.12mm", speed_m_s="60km/h", load="50kN",
          wheel_mass=722.5, tail=0.02),
     ["--flat", "38.5mm", "--rounded", "--depth", "0.12mm", "--speed", "60km/h", "--load",
      "50kN", "--wheel-mass", "722.5", "--tail", "0.02"]),
    # a step up after an 8 mm gap, two joints per 100 m, on a 0.5 m wheel
    (dict(joint="step:-1mm:8mm", speed="100km/h", joint_density=2.385, wheel_radius=0.5,
          tail=0.02),
     ["--joint", "step:-1mm:8mm", "--speed", "100km/h", "--joint-density", "2.385",
      "--wheel-radius", "0.5", "--tail", "0.02"]),
    # a dipped joint with a 1 mm step at its centre
    (dict(dip="1mm:0.6m", joint="step:1mm", speed=20, tail_s=0.02),
     ["--dip", "1mm:0.6m", "--joint", "step:1mm", "--speed", "20", "--tail", "0.02"]),
    # the contact filter subtracted from the wavelength bands
    (dict(flat=0.05, speed=20, tail=0.02, contact_filter="cnossos:6"),
     ["--flat", "50mm", "--speed", "20", "--tail", "0.02", "--contact-filter", "cnossos:6"]),
    # the linearised contact (no loss of contact)
    (dict(flat=0.05, speed=20, tail=0.02, contact="linear"),
     ["--flat", "50mm", "--speed", "20", "--tail", "0.02", "--contact", "linear"]),
    # the continuous track, fitted on load, with a stiffer pad
    (dict(joint="step:2mm", speed=25, tail=0.02, track="continuous", pad_stiffness=7.21e8),
     ["--joint", "step:2mm", "--speed", "25", "--tail", "0.02", "--track", "continuous",
      "--pad-stiffness", "7.21e8"]),
]


@pytest.mark.parametrize("kw,args", IMPACT_CASES)
def test_impact_matches_cli_json(kw, args):
    got = wrsim.impact(**kw)
    same(got, cli_json("impact", *args))
    assert isinstance(got.bands["f_Hz"], np.ndarray) and got.bands["f_Hz"].size == 24
    assert got.wavelength_bands["computed"].dtype == bool
    assert got.wavelength_bands["lambda_mm"].size == 35


def test_impact_linear_contact_differs_from_hertz_and_the_filter_only_moves_wavelength_bands():
    hz = wrsim.impact(flat=0.05, speed=20, tail=0.02)
    lin = wrsim.impact(flat=0.05, speed=20, tail=0.02, contact="linear")
    cf = wrsim.impact(flat=0.05, speed=20, tail=0.02, contact_filter="cnossos:6")
    assert lin.max_force_N != hz.max_force_N
    np.testing.assert_array_equal(cf.bands["roughness_eq_dB_re_1um"],
                                  hz.bands["roughness_eq_dB_re_1um"])
    # minus A_3 (<= 0 dB: an attenuation; 0 at the long wavelengths)
    d = (cf.wavelength_bands["roughness_eq_single_dB_re_1um"]
         - hz.wavelength_bands["roughness_eq_single_dB_re_1um"])
    assert np.all(d >= 0) and d[-1] > 10 and d[0] == 0


IMPACT_REFUSED = [
    (dict(speed=20), ["--speed", "20"]),
    (dict(flat="50mm", joint="step:1mm", speed=20), ["--flat", "50mm", "--joint", "step:1mm",
                                                     "--speed", "20"]),
    (dict(joint="2mm", speed=20), ["--joint", "2mm", "--speed", "20"]),
    (dict(joint="step:2kN", speed=20), ["--joint", "step:2kN", "--speed", "20"]),
    (dict(joint="step:1mm:x", speed=20), ["--joint", "step:1mm:x", "--speed", "20"]),
    (dict(dip="5mm", speed=20), ["--dip", "5mm", "--speed", "20"]),
    (dict(dip="5mm:0.2m", speed=20), ["--dip", "5mm:0.2m", "--speed", "20"]),
    (dict(flat="50mm"), ["--flat", "50mm"]),
    (dict(flat="50mm", speed=20, joint_density=2), ["--flat", "50mm", "--speed", "20",
                                                    "--joint-density", "2"]),
    (dict(joint="step:1mm", speed=20, rounded=True), ["--joint", "step:1mm", "--speed", "20",
                                                      "--rounded"]),
    (dict(flat="50mm", speed=20, rounded=True, depth=0), ["--flat", "50mm", "--speed", "20",
                                                          "--rounded", "--depth", "0"]),
    (dict(flat="50mm", speed=20, depth=1e-4), ["--flat", "50mm", "--speed", "20", "--depth",
                                               "1e-4"]),
    (dict(flat="50mm", speed=20, wheel_radius=1e300), ["--flat", "50mm", "--speed", "20",
                                                       "--wheel-radius", "1e300"]),
    (dict(flat="50mm", speed=20, tail=1e-300), ["--flat", "50mm", "--speed", "20", "--tail",
                                                "1e-300"]),
    (dict(flat="50mm", speed=20, load=1e-300), ["--flat", "50mm", "--speed", "20", "--load",
                                                "1e-300"]),
    (dict(joint="step:30mm", speed=20), ["--joint", "step:30mm", "--speed", "20"]),
    (dict(dip="1mm:0.6m", speed=20, joint_density=0), ["--dip", "1mm:0.6m", "--speed", "20",
                                                       "--joint-density", "0"]),
]


@pytest.mark.parametrize("kw,args", IMPACT_REFUSED)
def test_impact_refuses_what_the_cli_refuses_with_its_message(kw, args):
    rc, msg = cli_refusal("impact", *args)
    assert rc == 1
    with pytest.raises(wrsim.WrsimValueError) as e:
        wrsim.impact(**kw)
    assert str(e.value) == msg


def test_impact_unreadable_contact_filter_is_an_error_with_the_cli_message():
    rc, msg = cli_refusal("impact", "--flat", "50mm", "--speed", "20", "--json",
                          "--contact-filter", "no-such-filter.csv")
    assert rc == 2
    with pytest.raises(wrsim.WrsimError) as e:
        wrsim.impact(flat="50mm", speed=20, contact_filter="no-such-filter.csv")
    assert not isinstance(e.value, wrsim.WrsimValueError)
    assert str(e.value) == msg


def test_impact_refuses_settings_the_command_has_no_option_for():
    for kw in (dict(seed=2), dict(tol_dB=0.5), dict(length=0.04), dict(t_max=1.0)):
        with pytest.raises(wrsim.WrsimValueError, match="wrsim impact has no option"):
            wrsim.impact(flat="50mm", speed=20, **kw)
    # a wheel on its suspension: the impact runs one rigid wheel (the CLI has no wheel
    # options here)
    with pytest.raises(wrsim.WrsimValueError, match="wrsim impact has no option "
                                                    "--suspension-stiffness"):
        wrsim.impact(flat="50mm", speed=20, tail=0.02, suspension_stiffness=1e6,
                     suspension_damping=1e4, bogie_mass=1500)


# ---- threshold ---------------------------------------------------------------------------

THRESHOLD_CASES = [
    # loss-of-contact onset over the amplitude at 300 Hz (the answer file's case)
    (dict(quantity="loss-of-contact", over="amplitude", freq=300),
     ["--quantity", "loss-of-contact", "--over", "amplitude", "--freq", "300"]),
    # where the linear force first reaches zero (eq. (1)'s |F| = W), unit-named keywords
    (dict(quantity="loss-of-contact", over="amplitude", freq_Hz="237.5Hz", contact="linear",
          scan_points=3, tol=1e-3, load_N="38.5kN"),
     ["--quantity", "loss-of-contact", "--over", "amplitude", "--freq", "237.5", "--contact",
      "linear", "--scan-points", "3", "--tol", "1e-3", "--load", "38.5kN"]),
    # no crossing in the range: found = false, the bracket null
    (dict(quantity="loss-of-contact", over="amplitude", freq=200, from_value=1e-6, to=2e-6,
          scan_points=3),
     ["--quantity", "loss-of-contact", "--over", "amplitude", "--freq", "200", "--from", "1e-6",
      "--to", "2e-6", "--scan-points", "3"]),
    # over the speed for a wavelength, over the load with Fig. 4 x 2, 5 % of the time
    (dict(quantity="loss-of-contact", over="speed", wavelength=0.05, amplitude="100um",
          scan_points=3, **{"from": 10, "to": 60}),
     ["--quantity", "loss-of-contact", "--over", "speed", "--wavelength", "0.05",
      "--amplitude", "100um", "--scan-points", "3", "--from", "10", "--to", "60"]),
    (dict(quantity="loss-of-contact", over="load", freq=200, amp_scale=2, level=5,
          scan_points=3, max_runs=40),
     ["--quantity", "loss-of-contact", "--over", "load", "--freq", "200", "--amp-scale", "2",
      "--level", "5", "--scan-points", "3", "--max-runs", "40"]),
    # a 1 dB non-linear/linear difference over the load
    (dict(quantity="nl-difference", over="load", freq=200, tol=1e-2, scan_points=3),
     ["--quantity", "nl-difference", "--over", "load", "--freq", "200", "--tol", "1e-2",
      "--scan-points", "3"]),
    # random roughness: loss of contact over an amplitude factor on one realisation
    (dict(quantity="loss-of-contact", over="amplitude", spectrum="corrugated", df=10,
          fs="40960Hz", seed=3, scan_points=3),
     ["--quantity", "loss-of-contact", "--over", "amplitude", "--spectrum", "corrugated",
      "--df", "10", "--fs", "40960", "--seed", "3", "--scan-points", "3"]),
]


@pytest.mark.parametrize("kw,args", THRESHOLD_CASES)
def test_threshold_matches_cli_json(kw, args):
    same(wrsim.threshold(**kw), cli_json("threshold", *args))


def test_threshold_without_a_crossing_gives_nulls():
    r = wrsim.threshold(quantity="loss-of-contact", over="amplitude", freq=200, from_value=1e-6,
                        to=2e-6, scan_points=3)
    assert r.found is False and r.bracket_lo is None and r.value is None
    assert r.runs == 3 and r.scan_from == 1e-6


THRESHOLD_REFUSED = [
    dict(quantity="loss", over="amplitude", freq=200),
    dict(quantity="loss-of-contact", over="colour", freq=180),
    dict(over="amplitude", freq=180),
    dict(quantity="loss-of-contact", over="amplitude", freq=180, scan_points=1),
    dict(quantity="loss-of-contact", over="amplitude", freq=180, tol=0),
    dict(quantity="loss-of-contact", over="amplitude", freq=200, spectrum="corrugated"),
    dict(quantity="loss-of-contact", over="speed", freq=200),
    dict(quantity="loss-of-contact", over="amplitude", wavelength=0.1),
    dict(quantity="loss-of-contact", over="amplitude", freq=200, amplitude=1e-5),
    dict(quantity="loss-of-contact", over="load", freq=200, amplitude=1e-5, amp_scale=2),
    dict(quantity="loss-of-contact", over="amplitude", spectrum="corrugated", amplitude=1e-5),
    dict(quantity="loss-of-contact", over="amplitude", freq=200, seed=2),
    dict(quantity="loss-of-contact", over="amplitude", freq=200, fs=20480),
    dict(quantity="loss-of-contact", over="amplitude", freq=200, speed=20),
    dict(quantity="loss-of-contact", over="speed", spectrum="corrugated", speed=20),
    dict(quantity="nl-difference", over="load", freq=200, contact="linear"),
    dict(quantity="loss-of-contact", over="amplitude", spectrum="corrugated", contact="linear"),
    dict(quantity="loss-of-contact", over="amplitude", freq=200, level=100),
    dict(quantity="nl-difference", over="amplitude", freq=200, level=0),
    dict(quantity="loss-of-contact", over="amplitude", freq=200, from_value=0, to=1e-3),
    dict(quantity="loss-of-contact", over="amplitude", freq=-5),
    dict(quantity="loss-of-contact", over="speed", wavelength=-1),
    dict(quantity="loss-of-contact", over="load", freq=200, amp_scale=0),
    dict(quantity="loss-of-contact", over="amplitude", freq=200, max_runs=4),
    dict(quantity="loss-of-contact", over="amplitude", freq=200, t_max=0.001),
    dict(quantity="loss-of-contact", over="amplitude", freq=200, load=-5),
    dict(quantity="loss-of-contact", over="amplitude", spectrum="corrugated", seed=1.5),
]


def _threshold_args(kw):
    args = []
    for k, v in kw.items():
        args += ["--" + {"from_value": "from"}.get(k, k).replace("_", "-"), str(v)]
    return args


@pytest.mark.parametrize("kw", THRESHOLD_REFUSED)
def test_threshold_refuses_what_the_cli_refuses_with_its_message(kw):
    rc, msg = cli_refusal("threshold", *_threshold_args(kw))
    assert rc == 1
    with pytest.raises(wrsim.WrsimValueError) as e:
        wrsim.threshold(**kw)
    assert str(e.value) == msg


def test_threshold_refuses_a_spectrum_the_cli_refuses():
    # the CLI words it its own way ("give --speed"), the library refuses it the same
    kw = dict(quantity="loss-of-contact", over="amplitude", spectrum="no-such-spectrum")
    rc, msg = cli_refusal("threshold", *_threshold_args(kw))
    assert rc == 1
    with pytest.raises(wrsim.WrsimValueError) as e:
        wrsim.threshold(**kw)
    assert str(e.value) in msg


def test_threshold_over_load_leaves_the_model_at_its_load():
    # the study sets the handle model's load at each run and restores it: the next result on
    # the same settings is the same
    kw = dict(quantity="loss-of-contact", over="load", freq=200, scan_points=3, tol=1e-2)
    a, b = wrsim.threshold(**kw), wrsim.threshold(**kw)
    assert a == b and a.found
