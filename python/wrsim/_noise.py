"""The CNOSSOS-EU emission and the section 4 study (``wrsim emission``, ``wrsim study``):
thin calls of the library's binding interface (wr_api_emission, wr_api_study in wrsim/api.h,
src/api/api_noise.c), which run the routines the CLI runs; this module only names and
arranges their numbers as the CLI prints them."""
import ctypes
import json
import math
import warnings

import numpy as np

from . import (_DP, _EP, _P, _S, _UNIT, _WR_EINVAL, WrsimValueError, _check, _dptr, _Error,
               _lib, _model, _q, _text)

_D, _I, _Z = ctypes.c_double, ctypes.c_int, ctypes.c_size_t
_IP = ctypes.POINTER(ctypes.c_int)
for _name, _res, _args in [
    ("wr_api_emission", _I, [_P, _D, _D, ctypes.POINTER(_S), _D, _D, _S, _I, _D, _D, _DP, _DP,
                             ctypes.c_char_p, _Z, _EP]),
    ("wr_api_emission_nrows", _I, []),
    ("wr_api_emission_row", _S, [_I]),
    ("wr_api_emission_nkeys", _I, []),
    ("wr_api_emission_key", _S, [_I]),
    ("wr_api_emission_ncols", _I, []),
    ("wr_api_emission_col", _S, [_I]),
    ("wr_api_study", _I, [_P, _S, _I, _DP, _D, _DP, _Z, _DP, _Z, _IP, _IP, _IP,
                          ctypes.c_char_p, _Z, _EP]),
    ("wr_api_study_ncols", _I, []),
    ("wr_api_study_col", _S, [_I]),
]:
    _f = getattr(_lib, _name)
    _f.restype = _res
    _f.argtypes = _args

_TEXT_CAP = 1 << 16  # the rows' or spectra's JSON text: a few kB at most
_NBANDS = 24  # WR_CNOSSOS_NFREQ: 50 Hz .. 10 kHz
_ROWS = [_lib.wr_api_emission_row(i).decode() for i in range(_lib.wr_api_emission_nrows())]
_EM_KEYS = [_lib.wr_api_emission_key(i).decode() for i in range(_lib.wr_api_emission_nkeys())]
_EM_COLS = [_lib.wr_api_emission_col(j).decode() for j in range(_lib.wr_api_emission_ncols())]


def _refuse(params, what):
    """The settings the command has no option for (by name, with or without a unit: load,
    load_N), refused as the CLI refuses the option."""
    for k, x in params.items():
        why = what.get(_UNIT.sub("", k))
        if why and x is not None:
            raise WrsimValueError(_WR_EINVAL, "%s: %s" % (k, why))


def _emission(h, speed_m_s, axles, rows, joint_density, flow, interp, nonlinear, threshold,
              fmax_Hz):
    """wr_api_emission on handle h (its model and synthesis settings), as a dict."""
    spec = (_S * len(_ROWS))(*[None if rows.get(r) is None else _text(r, rows[r])
                               for r in _ROWS])
    values, bands = np.empty(len(_EM_KEYS)), np.empty((_NBANDS, len(_EM_COLS)))
    text, err = ctypes.create_string_buffer(_TEXT_CAP), _Error()
    nan = math.nan
    _check(_lib.wr_api_emission(
        h.p, _q("speed", speed_m_s, "speed"), float(axles), spec,
        nan if joint_density is None else float(joint_density),
        nan if flow is None else float(flow), _text("interp", interp), int(bool(nonlinear)),
        1.0 if threshold is None else float(threshold),
        5000.0 if fmax_Hz is None else _q("fmax", fmax_Hz, "freq"), _dptr(values), _dptr(bands),
        text, _TEXT_CAP, ctypes.byref(err)), err)
    v = dict(zip(_EM_KEYS, values.tolist()))
    txt = json.loads(text.value.decode())
    has = {k: bool(v.pop(k)) for k in ("has_impact", "has_superstructure", "has_bridge",
                                       "has_flow", "nonlinear")}
    if v["n_held"]:
        warnings.warn("wrsim emission: %d frequency band(s) lie beyond the wavelength table at "
                      "%.4g km/h: end values held" % (v["n_held"], v["speed_km_h"]))
    out = {k: v[k] for k in ("speed_m_s", "speed_km_h", "axles")}
    out["interpolation"] = txt["interpolation"]
    for r in ("wheel_roughness", "rail_roughness", "contact_filter", "vehicle_transfer",
              "track_transfer"):
        out[r] = txt[r]
    if has["has_impact"]:
        out["impact"] = txt["impact"]
        out["impact_joint_density_per_100m"] = v["impact_joint_density_per_100m"]
    for r in ("superstructure_transfer", "bridge"):
        if r in txt:
            out[r] = txt[r]
    if has["has_flow"]:
        out["flow_veh_h"] = v["flow_veh_h"]
    # the JSON's band members: a part without its row, and the correction without it, absent
    absent = {"lw_superstructure_dB_re_1pW": not has["has_superstructure"],
              "lw_bridge_dB_re_1pW": not has["has_bridge"],
              "lw_per_metre_dB_re_1pW_m": not has["has_flow"]}
    for c in ("roughness_linear_dB_re_1um", "lw_rolling_linear_dB_re_1pW", "delta_LF_dB",
              "delta_LF_p05_dB", "delta_LF_p95_dB"):
        absent[c] = not has["nonlinear"]
    out["bands"] = {c: bands[:, j].copy() for j, c in enumerate(_EM_COLS) if not absent.get(c)}
    for k, part in (("lw_track_dBA_re_1pW", True), ("lw_vehicle_dBA_re_1pW", True),
                    ("lw_superstructure_dBA_re_1pW", has["has_superstructure"]),
                    ("lw_bridge_dBA_re_1pW", has["has_bridge"]),
                    ("lw_per_metre_dBA_re_1pW_m", has["has_flow"]),
                    ("lw_rolling_linear_dBA_re_1pW", has["nonlinear"])):
        if part:
            out[k] = v[k]
    if has["nonlinear"]:
        nl = {k.split(".", 1)[1]: x for k, x in v.items() if k.startswith("nonlinear.")}
        for k in ("wheels_per_rail", "realisations", "first_seed"):
            nl[k] = int(nl[k])
        for k in ("linear_adequate", "rms_criterion_linear"):
            nl[k] = bool(nl[k])
        out["nonlinear"] = nl
    out["lw_rolling_dBA_re_1pW"] = v["lw_rolling_dBA_re_1pW"]
    return out


def emission(speed_m_s=None, axles=4, wheel_roughness="cnossos:3", rail_roughness="cnossos:3",
             contact_filter="cnossos:6", vehicle_transfer="cnossos:6",
             track_transfer="cnossos:7", impact=None, joint_density=None,
             superstructure_transfer=None, bridge=None, flow=None, interp="energy",
             nonlinear=False, threshold=None, fmax_Hz=None, load_N=None, realisations=None,
             seed=None, fs_Hz=None, df_Hz=None, track=None, **params):
    """The CNOSSOS-EU rolling and impact noise source per vehicle (Directive (EU) 2015/996
    Annex II 2.3.2), as ``wrsim emission --json``; docs/noise.md.

    speed (speed_m_s; '80km/h' accepted): the vehicle speed, required. axles: N_a. The rows,
    each ``cnossos:<id>`` or a CNOSSOS-layout ``FILE.csv[:<id>]`` (the roughness rows also a
    roughness spectrum: a built-in name such as ``iso3095``, ``cnossos-rail:<id>``, or a
    wavelength_m spectrum FILE.csv): wheel_roughness, rail_roughness, contact_filter,
    vehicle_transfer, track_transfer, impact (None: none; joint_density: joints per 100 m, None:
    the row's), superstructure_transfer, bridge. flow: vehicles per hour (per-metre levels);
    interp: 'energy' or 'level'.

    nonlinear=True adds wrsim's non-linear correction (one wheel on the rail, Hertz vs its
    linearisation on the same synthesised roughness): load (load_N; default 25 kN),
    realisations (default 5), seed, fs, df, threshold (dB, default 1: the verdict on
    max |dL_F|), fmax (Hz, default 5000: the top band simulated) and any model setting
    (wheel_mass, hertz_constant, dt, track and the track parameters) apply to it and only to
    it: given without nonlinear=True they are refused, as the CLI refuses the options.

    Returns the keys of the CLI's JSON: speed_m_s, speed_km_h, axles, interpolation, each row
    used as {"source", "description"} (impact_joint_density_per_100m with an impact row,
    flow_veh_h with a flow), ``bands``: a dict of numpy arrays over the 24 bands 50 Hz .. 10 kHz
    (f_Hz, roughness_total_dB_re_1um, lw_track_dB_re_1pW, lw_vehicle_dB_re_1pW and, where
    given, lw_superstructure_dB_re_1pW, lw_bridge_dB_re_1pW, lw_per_metre_dB_re_1pW_m; with the
    correction roughness_linear_dB_re_1um, lw_rolling_linear_dB_re_1pW, delta_LF_dB and its
    5-95 % spread delta_LF_p05_dB, delta_LF_p95_dB, NaN above fmax; lw_rolling_dB_re_1pW),
    the A-weighted totals lw_*_dBA_re_1pW (per metre: _re_1pW_m) and, with the correction,
    ``nonlinear``: wheels_per_rail, load_N, realisations, first_seed, max_abs_delta_LF_dB,
    max_abs_delta_LF_f_Hz, threshold_dB, linear_adequate, rms_roughness_m, u0_m, rms_over_u0,
    rms_u0_threshold, rms_criterion_linear, loss_of_contact_percent, max_force_over_load.
    Sound power in dB re 1 pW (per metre dB re 1 pW/m), roughness in dB re 1 um. A speed whose
    wavelength images do not cover the bands warns (end values held), as the CLI does.
    """
    _refuse(params, {"contact": "emission runs both contact models (the CLI has no "
                                "--contact here)"})
    if speed_m_s is None:
        raise WrsimValueError(_WR_EINVAL, "speed is required (e.g. speed='80km/h')")
    nl_only = dict(params, threshold=threshold, fmax_Hz=fmax_Hz, load_N=load_N,
                   realisations=realisations, seed=seed, fs_Hz=fs_Hz, df_Hz=df_Hz, track=track)
    if not nonlinear:
        for k, x in nl_only.items():
            if x is not None:
                raise WrsimValueError(_WR_EINVAL, "%s applies to the non-linear correction: give "
                                      "nonlinear=True (without it the CNOSSOS tables alone are "
                                      "used)" % k)
    settings = dict(params, realisations=5 if realisations is None else realisations,
                    seed=seed, fs_Hz=fs_Hz, df_Hz=df_Hz)
    h = _model(load_N, "mdof" if track is None else track, None, settings)
    rows = {"wheel-roughness": wheel_roughness, "rail-roughness": rail_roughness,
            "contact-filter": contact_filter, "vehicle-transfer": vehicle_transfer,
            "track-transfer": track_transfer, "impact": impact,
            "superstructure-transfer": superstructure_transfer, "bridge": bridge}
    return _emission(h, speed_m_s, axles, rows, joint_density, flow, interp, nonlinear,
                     threshold, fmax_Hz)


_STUDY_COLS = [_lib.wr_api_study_col(j).decode() for j in range(_lib.wr_api_study_ncols())]
_RAND_COLS = [_lib.wr_api_random_col(j).decode() for j in range(_lib.wr_api_random_ncols())]
_SPREAD = ("mean", "min", "max", "p05", "p95")
# the columns of the CLI's bands_<spectrum>_<load>N.csv with several realisations, by the
# band column and spread they are
_BAND_SPREADS = [("diff_%s_dB" % s, "diff_dB_spread_" + s) for s in _SPREAD] + [
    ("level_nl_mean_dB_re_1N", "level_nl_dB_re_1N_spread_mean"),
    ("level_lin_mean_dB_re_1N", "level_lin_dB_re_1N_spread_mean"),
    ("level_nl_p05_dB_re_1N", "level_nl_dB_re_1N_spread_p05"),
    ("level_nl_p95_dB_re_1N", "level_nl_dB_re_1N_spread_p95")]
_TABLE_KEYS = ("rms_roughness_m", "u0_m", "rms_over_u0", "mean_abs_diff_dB",
               "loss_of_contact_percent", "max_force_over_load", "max_abs_diff_dB",
               "f_max_abs_diff_Hz", "separations", "transient_periods", "transient_converged",
               "seed", "realisations", "status")
_WHEEL_KEYS = ("position_m", "mean_abs_diff_dB", "loss_of_contact_percent",
               "max_force_over_load", "rms_dynamic_force_N", "sleeper_passing_Hz",
               "sleeper_passing_1_N")


def _case(row, spectra, nreal):
    """A row of wr_api_study as a row of the CLI's table.csv (its columns, in its order)."""
    r = dict(zip(_STUDY_COLS, row.tolist()))
    out = {"spectrum": spectra[int(r["spectrum"])]["name"], "speed_m_s": r["speed_m_s"],
           "load_N": r["load_N"]}
    for k in _TABLE_KEYS:
        out[k] = r[k]
        if nreal > 1 and k in ("mean_abs_diff_dB", "loss_of_contact_percent",
                               "max_force_over_load"):
            for s in _SPREAD:
                out["%s_%s" % (k, s)] = r["%s_spread_%s" % (k, s)]
    for k in ("separations", "transient_periods", "seed", "realisations"):
        out[k] = int(out[k])
    out["transient_converged"] = bool(out["transient_converged"])
    st = int(out["status"])
    out["status"] = "ok" if st == 0 else _lib.wr_strerror(st).decode()
    return out


def _study(h, spectra, loads, speed_m_s):
    """wr_api_study on handle h, as a dict."""
    if spectra is not None and not isinstance(spectra, str):
        spectra = ",".join(spectra)  # a list of names: the CLI's "S1,S2,.."
    loads = None if loads is None else np.ascontiguousarray(
        [_q("loads", x, "force") for x in np.atleast_1d(loads)], dtype=float)
    nl = 7 if loads is None else loads.size  # TM 852's seven loads by default
    ns = 4 if spectra is None else min(spectra.count(",") + 1, 16)  # WR_SPECTRUM_LIST_MAX
    nc, nbc = len(_STUDY_COLS), len(_RAND_COLS)
    rows = np.empty(ns * nl * 16 * nc)  # WR_MODEL_MAX_WHEELS wheels at most
    bands = np.empty(ns * nl * 64 * nbc)  # WR_MAX_BANDS bands at most
    text, err = ctypes.create_string_buffer(_TEXT_CAP), _Error()
    n_cases, n_wheels, n_bands = _I(0), _I(0), _I(0)
    _check(_lib.wr_api_study(
        h.p, None if spectra is None else _text("spectra", spectra),
        0 if loads is None else loads.size, None if loads is None else _dptr(loads),
        math.nan if speed_m_s is None else _q("speed", speed_m_s, "speed"), _dptr(rows),
        rows.size, _dptr(bands), bands.size, ctypes.byref(n_cases), ctypes.byref(n_wheels),
        ctypes.byref(n_bands), text, _TEXT_CAP, ctypes.byref(err)), err)
    out = json.loads(text.value.decode())
    C, N, B = n_cases.value, n_wheels.value, n_bands.value
    rows = rows[:C * N * nc].reshape(C, N, nc)
    bands = bands[:C * B * nbc].reshape(C, B, nbc)
    nreal, cases = out["realisations"], []
    wheels = _lib.wr_api_wheels_given(h.p)
    for c in range(C):
        case = _case(rows[c, 0], out["spectra"], nreal)
        b = {k: bands[c, :, j].copy() for j, k in enumerate(_RAND_COLS)}
        case["bands"] = {k: b[k] for k in _RAND_COLS[:7]}
        if nreal > 1:
            case["bands"].update({name: b[col] for name, col in _BAND_SPREADS})
        if wheels:
            case["wheels"] = []
            for j in range(N):
                w = dict(zip(_STUDY_COLS, rows[c, j].tolist()))
                d = {"wheel": j + 1}
                d.update({k: None if math.isnan(w[k]) else w[k] for k in _WHEEL_KEYS})
                case["wheels"].append(d)
        cases.append(case)
    out["cases"] = cases
    bad = sum(not k["transient_converged"] for k in cases)
    if bad:
        warnings.warn("wrsim study: %d case(s) did not meet the transient criterion "
                      "(transient_converged = 0)" % bad)
    return out


def study(loads_N=None, spectra=None, realisations=1, seed=1, fs_Hz=None, df_Hz=None,
          duration_s=None, speed_m_s=None, track=None, **params):
    """The TM 852 section 4 study (Figs 13-15), as ``wrsim study``: every spectrum x every
    load, the non-linear Hertz and the linearised contact on the same random roughness, all
    cases and realisations in parallel (results independent of the thread count).

    loads (loads_N): static wheel loads in N or with units ('25kN'), distinct (None: TM 852's
    10, 15, 25, 35, 50, 70, 100 kN). spectra: "S1,S2,.." (or a list) of built-in names, CSV
    files or A+B expressions (None: tread-braked,intermediate,corrugated,extreme, TM 852's
    Fig. 11 spectra, RECONSTRUCTED, not digitised). speed (speed_m_s): the train speed mapping
    wavelength-domain spectra (None: their own). realisations, seed, fs, df, duration (the analysed time per run,
    rounded up to whole periods), tol_dB, max_transient_periods, the model settings (no load:
    the loads are the grid's; no contact: both run) and the wheel settings (wheels,
    axle_spacing or wheel_positions, moving, wheel_modes, suspension_*, bogie_mass: a model of
    the wheels per case, every wheel at the case's load, as the CLI's multibody study).

    Returns the CLI's output files as Python: seed_first, seed_last, realisations, df_Hz,
    fs_Hz and spectra ([{"name", "speed_m_s", "reconstructed_tm852_spectrum"}], study.json),
    and ``cases``: one dict per case (spectrum-major, case s * len(loads) + l) with the columns
    of table.csv (spectrum, speed_m_s, load_N, rms_roughness_m (bands >= 250 Hz), u0_m,
    rms_over_u0, mean_abs_diff_dB, loss_of_contact_percent, max_force_over_load, each with
    KEY_mean/_min/_max/_p05/_p95 over the realisations when there are several,
    max_abs_diff_dB, f_max_abs_diff_Hz, separations, transient_periods, transient_converged,
    seed, realisations, status), its ``bands`` (bands_<spectrum>_<load>N.csv: numpy arrays
    f_Hz, f_centre_Hz, level_nl_dB_re_1N, level_lin_dB_re_1N, level_eq1_dB_re_1N, diff_dB,
    roughness_level_dB_re_1um and, for several realisations, diff_mean_dB .. diff_p95_dB,
    level_nl_mean_dB_re_1N, level_lin_mean_dB_re_1N, level_nl_p05_dB_re_1N,
    level_nl_p95_dB_re_1N; force levels of f - W in dB re 1 N, roughness in dB re 1 um) and,
    with wheel settings, ``wheels`` (wheels.csv: wheel, position_m, mean_abs_diff_dB,
    loss_of_contact_percent, max_force_over_load, rms_dynamic_force_N, sleeper_passing_Hz,
    sleeper_passing_1_N; None where the CLI leaves the cell empty).
    """
    _refuse(params, {"load": "the study's loads are loads= (the CLI's --loads)",
                     "contact": "the study runs both contact models (the CLI has no "
                                "--contact here)"})
    settings = dict(params, seed=seed, realisations=realisations, fs_Hz=fs_Hz, df_Hz=df_Hz,
                    duration_s=duration_s)
    h = _model(None, "mdof" if track is None else track, None, settings)
    return _study(h, spectra, loads_N, speed_m_s)
