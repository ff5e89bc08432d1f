"""Simulated impacts and the threshold study (``wrsim impact``, ``wrsim threshold``): thin calls
of the library's binding interface (wr_api_impact, wr_api_threshold in wrsim/api.h,
src/api/api_impact.c), which parse, check and run exactly what the CLI does
(wr_impact_from_options + wr_model_impact_run, wr_threshold_study_from_options +
wr_threshold_study_run); this module only names and arranges their numbers as the CLI prints
them."""
import ctypes
import math

import numpy as np

from . import _DP, _EP, _P, _S, _WR_EINVAL, WrsimValueError, _check, _dptr, _Error, _lib, _model
from ._units import quantity as _qty

_D, _I = ctypes.c_double, ctypes.c_int
for _name, _res, _args in [
    ("wr_api_impact", _I, [_P, _DP, _S, _S, _S, _DP, _DP, _DP, ctypes.c_char_p, ctypes.c_size_t,
                           _EP]),
    ("wr_api_impact_nparams", _I, []), ("wr_api_impact_param", _S, [_I]),
    ("wr_api_impact_nkeys", _I, []), ("wr_api_impact_key", _S, [_I]),
    ("wr_api_impact_nbands", _I, []), ("wr_api_impact_ncols", _I, []),
    ("wr_api_impact_col", _S, [_I]), ("wr_api_impact_nlambda", _I, []),
    ("wr_api_impact_nlcols", _I, []), ("wr_api_impact_lcol", _S, [_I]),
    ("wr_api_threshold", _I, [_P, _S, _S, _S, _DP, _DP, ctypes.POINTER(_S), _EP]),
    ("wr_api_threshold_nparams", _I, []), ("wr_api_threshold_param", _S, [_I]),
    ("wr_api_threshold_nkeys", _I, []), ("wr_api_threshold_key", _S, [_I]),
    ("wr_api_threshold_ntexts", _I, []), ("wr_api_threshold_text", _S, [_I]),
]:
    _f = getattr(_lib, _name)
    _f.restype = _res
    _f.argtypes = _args


def _names(n, name):
    return [name(i).decode() for i in range(n())]


_IMP_PARAMS = _names(_lib.wr_api_impact_nparams, _lib.wr_api_impact_param)
_IMP_KEYS = _names(_lib.wr_api_impact_nkeys, _lib.wr_api_impact_key)
_IMP_COLS = _names(_lib.wr_api_impact_ncols, _lib.wr_api_impact_col)
_IMP_LCOLS = _names(_lib.wr_api_impact_nlcols, _lib.wr_api_impact_lcol)
_TH_PARAMS = _names(_lib.wr_api_threshold_nparams, _lib.wr_api_threshold_param)
_TH_KEYS = _names(_lib.wr_api_threshold_nkeys, _lib.wr_api_threshold_key)
_TH_TEXTS = _names(_lib.wr_api_threshold_ntexts, _lib.wr_api_threshold_text)
_DESC_CAP = 256


def _params(names, given):
    """The study's parameters in the library's order, NaN where not given (the CLI's
    default); given: {CLI option name: float or None}."""
    unknown = set(given) - set(names)
    assert not unknown, unknown  # this module's own names: a mismatch is a bug here
    return np.array([math.nan if given.get(k) is None else float(given[k]) for k in names])


def _text_of(name, value):
    if value is None:
        return None
    if not isinstance(value, str) or "\0" in value:
        raise WrsimValueError(_WR_EINVAL, "%s = %r: text expected (as --%s takes it)"
                              % (name, value, name.replace("_", "-")))
    return value.encode()


def _refuse(params, command, names):
    """Settings of the handle that the command has no option for, refused as the CLI refuses
    the option (it would be ignored otherwise)."""
    for k in params:
        bare = k.replace("_", "-")
        for n in names:
            if bare == n or bare.startswith(n + "-") and bare[len(n) + 1:] in (
                    "s", "m", "Hz", "N", "kg"):
                raise WrsimValueError(_WR_EINVAL, "%s: wrsim %s has no option --%s"
                                      % (k, command, n))


# the study settings of the handle that these commands do not take (the CLI's other commands')
_NOT_IMPACT = ("seed", "fs", "df", "realisations", "tol-dB", "max-transient-periods",
               "duration", "periods", "steps-per-period", "tol", "t-max", "length")
_NOT_THRESHOLD = ("realisations", "tol-dB", "max-transient-periods", "duration", "periods",
                  "steps-per-period", "length", "depth", "wheel-radius", "tail", "rounded")


def impact(flat_m=None, speed_m_s=None, load_N=None, joint=None, dip=None, joint_density=None,
           rounded=False, depth_m=None, wheel_radius_m=None, tail_s=None, contact_filter=None,
           contact="hertz", track="mdof", **params):
    """One passage of a wheel flat, a step joint or a dipped joint, its force spectrum and the
    equivalent roughness in the CNOSSOS impact-roughness layout, as ``wrsim impact --json``
    (docs/noise.md section 3).

    The impact, as the CLI's options (exactly one of flat, joint, dip; joint with dip: a
    dipped joint with a step at its centre): flat (flat_m; m, or text with a unit: '50mm'),
    rounded (bool) and depth (depth_m, a rounded flat's), joint ('step:H[:GAP]', e.g.
    'step:2mm' or 'step:-1mm:8mm'), dip ('D:L', e.g. '1mm:0.6m'), joint_density (joints per
    100 m; joints and dips, default 1), wheel_radius (m, default 0.46), speed (speed_m_s, m/s
    or '80km/h'; required), tail (tail_s, s after the impact, default 0.1), contact_filter (a
    CNOSSOS A_3 row such as 'cnossos:6', subtracted from the wavelength-band values). load
    (load_N; default 25 kN), contact ('hertz' or 'linear'), track and params: the model
    settings (wheel_mass, hertz_constant, dt, track parameters). The library refuses what the
    CLI refuses, with its message (WrsimValueError).

    Returns a dict with the keys of the CLI's JSON: description, speed_m_s, load_N,
    impacts_per_100m, rate_per_s, max_force_N, max_force_over_load, min_force_N,
    loss_of_contact_s, separations (int), dt_s, and two tables as dicts of numpy arrays:
    ``bands`` over the 24 CNOSSOS 1/3-octave bands 50 Hz .. 10 kHz (f_Hz,
    force_level_dB_re_1N: dB re 1 N, energy_N2s: N^2 s per passage, transfer_dB_re_1N_m: the
    band-averaged |F/R|^2 of eq. (1) in dB re 1 N/m, roughness_eq_dB_re_1um: dB re 1 um) and
    ``wavelength_bands`` over the 35 CNOSSOS wavelength bands (lambda_mm, f_image_Hz,
    roughness_eq_single_dB_re_1um for one impact per 100 m, computed: bool). ``to_dict()`` of
    the result gives the tables as the CLI's lists of rows.
    """
    _refuse(params, "impact", _NOT_IMPACT)
    p = _params(_IMP_PARAMS, {
        "flat": _qty("flat", flat_m, "length"), "rounded": 1.0 if rounded else None,
        "depth": _qty("depth", depth_m, "length"), "joint-density": joint_density,
        "wheel-radius": _qty("wheel_radius", wheel_radius_m, "length"),
        "speed": _qty("speed", speed_m_s, "speed"), "tail": _qty("tail", tail_s, "time")})
    h = _model(load_N, track, contact, params)
    values = np.empty(len(_IMP_KEYS))
    bands = np.empty((_lib.wr_api_impact_nbands(), len(_IMP_COLS)))
    lam = np.empty((_lib.wr_api_impact_nlambda(), len(_IMP_LCOLS)))
    desc, err = ctypes.create_string_buffer(_DESC_CAP), _Error()
    _check(_lib.wr_api_impact(h.p, _dptr(p), _text_of("joint", joint), _text_of("dip", dip),
                              _text_of("contact_filter", contact_filter), _dptr(values),
                              _dptr(bands), _dptr(lam), desc, _DESC_CAP, ctypes.byref(err)), err)
    out = {"description": desc.value.decode()}
    out.update(zip(_IMP_KEYS, values.tolist()))
    out["separations"] = int(out["separations"])
    out["bands"] = {c: bands[:, j].copy() for j, c in enumerate(_IMP_COLS)}
    wl = {c: lam[:, j].copy() for j, c in enumerate(_IMP_LCOLS)}
    wl["computed"] = wl["computed"].astype(bool)
    out["wavelength_bands"] = wl
    return out


def threshold(quantity=None, over=None, freq_Hz=None, wavelength_m=None, amplitude_m=None,
              amp_scale=None, spectrum=None, speed_m_s=None, level=None, from_value=None,
              to=None, scan_points=None, tol=None, max_runs=None, seed=None, fs_Hz=None,
              df_Hz=None, t_max_s=None, load_N=None, contact="hertz", track="mdof", **params):
    """Where loss of contact, or a non-linear/linear difference, begins as the roughness
    amplitude, the load or the speed varies, as ``wrsim threshold --json``
    (wrsim/threshold_study.h): a geometric scan from ``from`` to ``to``, then bisection to
    ``tol``.

    quantity ('loss-of-contact' or 'nl-difference') and over ('amplitude',
    'load' or 'speed') are required. level: % of the time (loss of contact; default 0, the
    onset) or dB (nl-difference; default 1). The scan: from_value (``from``, a Python keyword,
    also as ``**{"from": x}``; SI units of over),
    to, scan_points (default 9), tol (relative width of the final bracket, default 1e-3),
    max_runs (default 100). Harmonic roughness: freq (freq_Hz), or wavelength (wavelength_m)
    with over='speed'; amplitude (amplitude_m) or amp_scale (on Fig. 4's); t_max (t_max_s).
    Random roughness: spectrum, speed (speed_m_s) for a wavelength-domain spectrum, seed, fs,
    df. load (load_N), contact ('linear': where the linear force first reaches zero), track and
    params: the model settings. Values with units may be text ('200Hz', '5um', '80km/h').
    The library refuses what the CLI refuses, with its message (WrsimValueError).

    Returns a dict with the keys of the CLI's JSON: quantity, over, unit (of the parameter),
    roughness ('harmonic' or 'random'), level, level_unit, found, bracket_lo, bracket_hi,
    value, measure_lo, measure_hi (None when not found), scan_from, scan_to, tol_rel,
    holds_above, runs, scan_runs, simulations.
    """
    if "from" in params:  # the CLI's name, a Python keyword: from_value (or **{"from": x})
        if from_value is not None:
            raise WrsimValueError(_WR_EINVAL, "from and from_value both given: give one")
        from_value = params.pop("from")
    _refuse(params, "threshold", _NOT_THRESHOLD)
    p = _params(_TH_PARAMS, {
        "level": level, "from": from_value, "to": to, "scan-points": scan_points, "tol": tol,
        "max-runs": max_runs, "freq": _qty("freq", freq_Hz, "freq"),
        "wavelength": _qty("wavelength", wavelength_m, "length"),
        "amplitude": _qty("amplitude", amplitude_m, "length"), "amp-scale": amp_scale,
        "speed": _qty("speed", speed_m_s, "speed"), "seed": seed,
        "fs": _qty("fs", fs_Hz, "freq"), "df": _qty("df", df_Hz, "freq"),
        "t-max": _qty("t_max", t_max_s, "time")})
    h = _model(load_N, track, contact, params)
    values, err = np.empty(len(_TH_KEYS)), _Error()
    texts = (_S * len(_TH_TEXTS))()
    _check(_lib.wr_api_threshold(h.p, _text_of("quantity", quantity), _text_of("over", over),
                                 _text_of("spectrum", spectrum), _dptr(p), _dptr(values), texts,
                                 ctypes.byref(err)), err)
    out = {k: texts[i].decode() for i, k in enumerate(_TH_TEXTS)}
    v = dict(zip(_TH_KEYS, values.tolist()))
    order = ["quantity", "over", "unit", "roughness", "level", "level_unit"] + _TH_KEYS[1:]
    out.update(v)
    for k in ("found", "holds_above"):
        out[k] = bool(out[k])
    for k in ("runs", "scan_runs", "simulations"):
        out[k] = int(out[k])
    return {k: None if isinstance(out[k], float) and math.isnan(out[k]) else out[k]
            for k in order}
