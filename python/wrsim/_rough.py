"""Roughness, measured roughness and the track decay rate (wrsim/api.h, "roughness, measured
roughness, decay"; src/api/api_rough.c): `wrsim roughness` (the series, --bands, --analyse),
the measured series of `wrsim random --roughness-file` and `wrsim decay`, each through one
library call on a handle of the settings (the numbers are the CLI's)."""
import ctypes
import math

import numpy as np

from . import (_D, _DP, _EP, _P, _S, WrsimValueError, _as_result, _check, _dptr, _Error,
               _Handle, _lib, _positive, _text, _WR_EINVAL)
from ._units import quantity

_SZ = ctypes.c_size_t
_IP = ctypes.POINTER(ctypes.c_int)
for _name, _res, _args in [
    ("wr_api_roughness_synth", ctypes.c_int, [_P, _S, _D, _D, _D, _S, _D, _DP, _SZ,
                                              ctypes.POINTER(_SZ), _EP]),
    ("wr_api_roughness_bands", ctypes.c_int, [_P, _S, _D, _D, _D, _DP, ctypes.c_int, _IP, _DP,
                                              ctypes.c_char_p, _SZ, _EP]),
    ("wr_api_roughness_bands_key", _S, [ctypes.c_int]),
    ("wr_api_roughness_analyse", ctypes.c_int, [_P, _S, _D, _D, _S, _S, ctypes.c_int, _S, _DP,
                                                _DP, ctypes.c_int, _IP, _DP, ctypes.c_char_p,
                                                _EP]),
    ("wr_api_roughness_analyse_key", _S, [ctypes.c_int]),
    ("wr_api_random_from_file", ctypes.c_int, [_P]),
    ("wr_api_random_file_info", ctypes.c_int, [_P, _DP, ctypes.c_char_p, _SZ, _EP]),
    ("wr_api_random_file_key", _S, [ctypes.c_int]),
    ("wr_api_decay", ctypes.c_int, [_P, _D, _D, _D, _D, _D, _DP, ctypes.c_int, _IP, _DP, _EP]),
]:
    _f = getattr(_lib, _name)
    _f.restype = _res
    _f.argtypes = _args

_MAX_BANDS = 64  # WR_MAX_BANDS (wrsim/bands.h)
_ANALYSE_COLS, _MAX_LINES, _LINE_NAME = 35, 32, 48  # wrsim/api.h, wrsim/roughness.h
_DECAY_PPB = 5  # wr_decay_params_default's points per band (wrsim/decay.h)


def _keys(fn):
    out, i = [], 0
    while fn(i) is not None:
        out.append(fn(i).decode())
        i += 1
    return out


def _none(x):
    return None if isinstance(x, float) and math.isnan(x) else x


def _q(name, value, kind):
    """None as NaN (the library's "not given"), else the value in SI (units allowed)."""
    return math.nan if value is None else quantity(name, value, kind)


def _str(name, value):
    return None if value is None else _text(name, str(value))


# ---- wrsim roughness -------------------------------------------------------------------------

_SYNTH_ONLY = ("spectrum", "speed_m_s", "duration_s", "seed", "fs_Hz", "df_Hz", "low_mode",
               "fmin_Hz", "fmax_Hz", "bands")
_ANALYSE_ONLY = ("lambda_min", "lambda_max", "average", "format", "resample", "save")


def roughness(kw):
    """wrsim.roughness's three modes (its docstring): kw its keyword arguments."""
    given = {k for k, v in kw.items() if v is not None and v is not False}
    if kw["analyse"] is not None:
        for k in _SYNTH_ONLY:
            if k in given:
                raise WrsimValueError(_WR_EINVAL, "%s does not apply to analyse (a measured "
                                      "profile is analysed, not synthesised)" % k)
        return _analyse(kw)
    for k in _ANALYSE_ONLY:
        if k in given:
            raise WrsimValueError(_WR_EINVAL, "%s applies to analyse=PROFILE.csv only" % k)
    if kw["spectrum"] is None:
        raise WrsimValueError(_WR_EINVAL, "spectrum is required (a built-in name or a "
                              "spectrum CSV), or analyse=PROFILE.csv")
    settings = {k: kw[k] for k in ("seed", "fs_Hz", "df_Hz") if kw[k] is not None}
    h = _Handle(settings)
    spec = _text("spectrum", kw["spectrum"])
    speed = _q("speed_m_s", kw["speed_m_s"], "speed")
    fmin = 50.0 if kw["fmin_Hz"] is None else quantity("fmin_Hz", kw["fmin_Hz"], "freq")
    fmax = 5000.0 if kw["fmax_Hz"] is None else quantity("fmax_Hz", kw["fmax_Hz"], "freq")
    if kw["bands"]:
        return _bands(h, spec, speed, fmin, fmax)
    dur = math.nan
    if kw["duration_s"] is not None:
        dur = _positive("duration_s", kw["duration_s"], "s")
    err, n = _Error(), _SZ(0)
    low = _str("low_mode", kw["low_mode"])
    _check(_lib.wr_api_roughness_synth(h.p, spec, speed, fmin, fmax, low, dur, None, 0,
                                       ctypes.byref(n), ctypes.byref(err)), err)
    r = np.empty(max(n.value, 1))
    _check(_lib.wr_api_roughness_synth(h.p, spec, speed, fmin, fmax, low, dur, _dptr(r), r.size,
                                       ctypes.byref(n), ctypes.byref(err)), err)
    return r[:n.value]


def _bands(h, spec, speed, fmin, fmax):
    keys = _keys(_lib.wr_api_roughness_bands_key)
    v, b = np.empty(len(keys)), np.empty((_MAX_BANDS, 2))
    nb, err, name = ctypes.c_int(0), _Error(), ctypes.create_string_buffer(256)
    _check(_lib.wr_api_roughness_bands(h.p, spec, speed, fmin, fmax, _dptr(b), _MAX_BANDS,
                                       ctypes.byref(nb), _dptr(v), name, 256, ctypes.byref(err)),
           err)
    raw = dict(zip(keys, v.tolist()))
    out = {"spectrum": name.value.decode(), "speed_m_s": _none(raw["speed_m_s"]),
           "reconstructed_tm852_spectrum": bool(raw["reconstructed_tm852_spectrum"]),
           "rms_250Hz_up_m": _none(raw["rms_250Hz_up_m"]),
           "rms_all_bands_m": _none(raw["rms_all_bands_m"]),
           "bands_extrapolated": int(raw["bands_extrapolated"]),
           "bands": {"f_Hz": b[:nb.value, 0].copy(), "level_dB_re_1um": b[:nb.value, 1].copy()}}
    return _as_result(out)


def _analyse(kw):
    import os
    file = os.fspath(kw["analyse"])
    keys = _keys(_lib.wr_api_roughness_analyse_key)
    v, b = np.empty(len(keys)), np.empty((_MAX_BANDS, _ANALYSE_COLS))
    rms, names = np.empty(_MAX_LINES), ctypes.create_string_buffer(_MAX_LINES * _LINE_NAME)
    nb, err = ctypes.c_int(0), _Error()
    save = None if kw["save"] is None else _text("save", os.fspath(kw["save"]))
    h = _Handle({})
    _check(_lib.wr_api_roughness_analyse(
        h.p, _text("analyse", file), _q("lambda_min", kw["lambda_min"], "length"),
        _q("lambda_max", kw["lambda_max"], "length"), _str("average", kw["average"]),
        _str("format", kw["format"]), int(bool(kw["resample"])), save, _dptr(v), _dptr(b),
        _MAX_BANDS, ctypes.byref(nb), _dptr(rms), names, ctypes.byref(err)), err)
    raw = dict(zip(keys, v.tolist()))
    nl, b = int(raw["lines"]), b[:nb.value]
    line_names = [names.raw[i * _LINE_NAME:(i + 1) * _LINE_NAME].split(b"\0", 1)[0].decode()
                  for i in range(nl)]
    out = {"command": "roughness --analyse", "file": file, "lines": nl,
           "samples": int(raw["samples"]), "dx_m": raw["dx_m"], "length_m": raw["length_m"],
           "resampled": bool(raw["resampled"]),
           "max_interval_deviation": raw["max_interval_deviation"],
           "average": kw["average"] or "energy", "line_names": line_names,
           "line_rms_um": 1e6 * rms[:nl],
           "bands": {"lambda_mm": 1e3 * b[:, 0], "lambda_centre_mm": 1e3 * b[:, 1],
                     "level_dB_re_1um": b[:, 2].copy(),
                     "lines_dB_re_1um": b[:, 3:3 + nl].copy()},
           "spike_removal": False}
    return _as_result(out)


# ---- wrsim random --roughness-file ------------------------------------------------------------

def from_file(h):
    """1 if the handle's roughness-file setting is set (random runs that record)."""
    return bool(_lib.wr_api_random_from_file(h.p))


def file_result(h, out):
    """out (a random result of a roughness-file run) with the CLI's keys of a measured record:
    roughness (the file), roughness_sampled ("time" | "distance"), roughness_resampled and
    roughness_max_interval_deviation (resampled only), seed None, welch_segments (not
    periodic), speed_m_s None for a time record."""
    keys = _keys(_lib.wr_api_random_file_key)
    v, err, name = np.empty(len(keys)), _Error(), ctypes.create_string_buffer(4096)
    _check(_lib.wr_api_random_file_info(h.p, _dptr(v), name, 4096, ctypes.byref(err)), err)
    raw = dict(zip(keys, v.tolist()))
    out["roughness"] = name.value.decode()
    out["roughness_sampled"] = "distance" if raw["distance_sampled"] else "time"
    if raw["resampled"]:
        out["roughness_resampled"] = True
        out["roughness_max_interval_deviation"] = raw["max_interval_deviation"]
    out["seed"] = None
    out["speed_m_s"] = _none(out.get("speed_m_s"))
    if not out["periodic"]:
        out["welch_segments"] = int(raw["welch_segments"])
    return out


# ---- wrsim decay ------------------------------------------------------------------------------

def decay(track="continuous", fmin=50.0, fmax=5000.0, step=None, max_distance=None,
          points_per_band=None, **track_params):
    """The track decay rate per 1/3-octave band (dB/m), as ``wrsim decay --json``: the rail
    wave's 8.686 |Im k| (continuous track) and the summation over the transfer receptances
    along the rail (any exact track: EN 15461's formula on a uniform grid, band-averaged),
    for a unit force at the track's position.

    track: continuous (default), discrete or finite, or a :class:`Track` of one; fmin, fmax
    (Hz): the nominal band centres; step (m, default d/8 with sleepers, 0.05 m continuous),
    max_distance (m, default 200), points_per_band (default 5; 1: the centre); track_params:
    the track's parameters (pad_stiffness, position, rail, ...); values may carry units
    ('500Hz', '0.1m'). Returns track, force_position_m, points_per_band and bands: numpy
    arrays f_Hz, decay_wave_dB_m (NaN off the continuous track, where the CLI prints null),
    decay_sum_dB_m, reach_m (how far each sum went). The discrete track takes seconds per
    band.
    """
    h = _Handle(dict(track_params, track=track))
    name = getattr(track, "track", track)
    rows, nb, x, err = np.empty((_MAX_BANDS, 4)), ctypes.c_int(0), ctypes.c_double(0), _Error()
    ppb = math.nan if points_per_band is None else float(points_per_band)
    _check(_lib.wr_api_decay(h.p, quantity("fmin", fmin, "freq"), quantity("fmax", fmax, "freq"),
                             _q("step", step, "length"), _q("max_distance", max_distance,
                                                            "length"),
                             ppb, _dptr(rows), _MAX_BANDS, ctypes.byref(nb), ctypes.byref(x),
                             ctypes.byref(err)), err)
    t = rows[:nb.value]
    return {"track": name, "force_position_m": x.value,
            "points_per_band": _DECAY_PPB if points_per_band is None else int(points_per_band),
            "bands": {"f_Hz": t[:, 0].copy(), "decay_wave_dB_m": t[:, 1].copy(),
                      "decay_sum_dB_m": t[:, 2].copy(), "reach_m": t[:, 3].copy()}}

