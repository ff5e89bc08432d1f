"""wrsim: wheel/rail vertical interaction (T.X. Wu and D.J. Thompson, ISVR TM 852, 2000).

Python bindings of libwrsim through ctypes, over its flat binding interface (wrsim/api.h):
settings by name (the ``wrsim`` CLI's option names; a keyword ``pad_stiffness`` or
``pad_stiffness_N_m2`` sets ``--pad-stiffness``), results as dicts with the keys of the CLI's
``--json`` output and numpy arrays. SI units throughout.

The shared library is found through ``WRSIM_LIBRARY`` (the path of ``libwrsim.so``), else the
standard loader path (an installed prefix known to ldconfig, ``LD_LIBRARY_PATH``).
Library errors raise :class:`WrsimError` (:class:`WrsimValueError` for a bad parameter) with
the library's message.
"""
import ctypes
import ctypes.util
import json
import math
import os
import re

import numpy as np

__all__ = ["harmonic", "sweep", "flat", "fit", "contact", "receptance", "random", "roughness",
           "run_many", "set_num_threads",
           "get_num_threads", "library_version", "WrsimError", "WrsimValueError"]
__version__ = "0.3.0"

_SONAME = "libwrsim.so.0.3"  # the ABI this package is written for (major.minor while 0.x)


class WrsimError(RuntimeError):
    """A libwrsim call failed; ``status`` is the wr_status code, the message the library's."""

    def __init__(self, status, message):
        super().__init__(message)
        self.status = status


class WrsimValueError(WrsimError, ValueError):
    """A parameter was NaN, out of range or inconsistent (WR_EINVAL)."""


class _Error(ctypes.Structure):
    _fields_ = [("status", ctypes.c_int), ("msg", ctypes.c_char * 512)]


def _load():
    tried = []
    env = os.environ.get("WRSIM_LIBRARY")
    names = [env] if env else []
    names += [_SONAME, "libwrsim.so"]
    found = ctypes.util.find_library("wrsim")
    if found and found not in names:
        names.append(found)
    for name in names:
        try:
            lib = ctypes.CDLL(name)
        except OSError as e:
            tried.append("%s (%s)" % (name, e))
            if name == env:
                break  # an explicit WRSIM_LIBRARY that fails is an error, not a fallback
            continue
        return lib
    raise ImportError("wrsim: cannot load the shared library libwrsim; tried "
                      + "; ".join(tried)
                      + ". Install wrsim (make install PREFIX=...), then put PREFIX/lib on the "
                        "loader path (ldconfig or LD_LIBRARY_PATH) or set WRSIM_LIBRARY to the "
                        "libwrsim.so file.")


_lib = _load()
_P = ctypes.c_void_p
_D = ctypes.c_double
_DP = ctypes.POINTER(ctypes.c_double)
_EP = ctypes.POINTER(_Error)
_S = ctypes.c_char_p
for _name, _res, _args in [
    ("wr_version", _S, []),
    ("wr_strerror", _S, [ctypes.c_int]),
    ("wr_set_num_threads", ctypes.c_int, [ctypes.c_int, _EP]),
    ("wr_get_num_threads", ctypes.c_int, []),
    ("wr_blas_serial", ctypes.c_int, []),
    ("wr_api_create", ctypes.c_int, [ctypes.POINTER(_P), _EP]),
    ("wr_api_destroy", None, [_P]),
    ("wr_api_set", ctypes.c_int, [_P, _S, _D, _EP]),
    ("wr_api_set_text", ctypes.c_int, [_P, _S, _S, _EP]),
    ("wr_api_set_array", ctypes.c_int, [_P, _S, ctypes.c_int, _DP, _EP]),
    ("wr_api_receptance", ctypes.c_int, [_P, ctypes.c_int, _DP, _DP, _EP]),
    ("wr_api_track_json", ctypes.c_int, [_P, _S, ctypes.c_size_t,
                                         ctypes.POINTER(ctypes.c_size_t), _EP]),
    ("wr_api_harmonic", ctypes.c_int, [_P, _D, _D, _D, _DP, _EP]),
    ("wr_api_harmonic_nkeys", ctypes.c_int, []),
    ("wr_api_harmonic_key", _S, [ctypes.c_int]),
    ("wr_api_random", ctypes.c_int, [_P, _S, _D, _DP, _DP, ctypes.c_int,
                                     ctypes.POINTER(ctypes.c_int), _EP]),
    ("wr_api_random_nkeys", ctypes.c_int, []),
    ("wr_api_random_key", _S, [ctypes.c_int]),
    ("wr_api_random_ncols", ctypes.c_int, []),
    ("wr_api_random_col", _S, [ctypes.c_int]),
    ("wr_api_roughness", ctypes.c_int, [_P, _S, _D, ctypes.c_size_t, _DP, _EP]),
    ("wr_api_harmonic_wheel", ctypes.c_int, [_P, ctypes.c_int, _DP, _EP]),
    ("wr_api_random_wheel", ctypes.c_int, [_P, ctypes.c_int, _DP, _DP, ctypes.c_int,
                                           ctypes.POINTER(ctypes.c_int), _EP]),
    ("wr_api_n_wheels", ctypes.c_int, [_P, ctypes.POINTER(ctypes.c_int), _EP]),
    ("wr_api_wheels_given", ctypes.c_int, [_P]),
    ("wr_api_history", ctypes.c_int, [_P, _DP, ctypes.c_size_t,
                                      ctypes.POINTER(ctypes.c_size_t),
                                      ctypes.POINTER(ctypes.c_int), _EP]),
    ("wr_api_flat", ctypes.c_int, [_P, _D, _DP, _EP]),
    ("wr_api_flat_nkeys", ctypes.c_int, []),
    ("wr_api_flat_key", _S, [ctypes.c_int]),
    ("wr_api_flat_wheel", ctypes.c_int, [_P, ctypes.c_int, _DP, _EP]),
    ("wr_api_sweep", ctypes.c_int, [_P, _D, _D, ctypes.c_int, _D, _DP, ctypes.c_size_t,
                                    ctypes.POINTER(ctypes.c_int), _EP]),
    ("wr_api_sweep_ncols", ctypes.c_int, []),
    ("wr_api_save_track_tf", ctypes.c_int, [_P, _S, _EP]),
    ("wr_api_receptance_transfer", ctypes.c_int, [_P, _D, ctypes.c_int, _DP, _DP, _EP]),
    ("wr_api_receptance_effective", ctypes.c_int, [_P, ctypes.c_int, _DP, _DP, _EP]),
    ("wr_api_receptance_wheel", ctypes.c_int, [_P, ctypes.c_int, _DP, _DP, _EP]),
    ("wr_api_contact", ctypes.c_int, [_P, _D, ctypes.c_int, _DP, _DP, _DP, _EP]),
    ("wr_api_sweep_col", _S, [ctypes.c_int]),
]:
    _f = getattr(_lib, _name)
    _f.restype = _res
    _f.argtypes = _args

_WR_EINVAL = -1
# the same bytes whatever OPENBLAS_NUM_THREADS says (wr_blas_serial, wrsim/common.h)
_lib.wr_blas_serial()


def library_version():
    """The loaded libwrsim's version (wr_version())."""
    return _lib.wr_version().decode()


def _check(rc, err):
    if rc != 0:
        msg = err.msg.decode(errors="replace") or _lib.wr_strerror(rc).decode()
        raise (WrsimValueError if rc == _WR_EINVAL else WrsimError)(rc, msg)


_MAX_THREADS = 4096  # WR_MAX_THREADS (wrsim/common.h)


def set_num_threads(n):
    """Threads of the library's parallel loops (0: OpenMP's default; at most 4096).
    Process-wide."""
    if isinstance(n, bool) or int(n) != n or not 0 <= n <= _MAX_THREADS:
        # checked here: a C int would wrap 2**32 + 3 to 3
        raise WrsimValueError(_WR_EINVAL, "thread count %r: must be 1..%d, or 0 for the OpenMP "
                                          "default" % (n, _MAX_THREADS))
    err = _Error()
    _check(_lib.wr_set_num_threads(int(n), ctypes.byref(err)), err)


def get_num_threads():
    return _lib.wr_get_num_threads()


def _dptr(a):
    return a.ctypes.data_as(_DP)


def _text(name, value):
    """value as the C string it is passed as: a NUL would cut it short there."""
    if "\0" in value:
        raise WrsimValueError(_WR_EINVAL, "%s = %r: text with a NUL character" % (name, value))
    return value.encode()


def _positive(name, value, unit):
    """value as a positive finite float, else WrsimValueError naming it."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise WrsimValueError(_WR_EINVAL, "%s = %r: not a number (%s)" % (name, value, unit))
    if not (v > 0 and math.isfinite(v)):
        raise WrsimValueError(_WR_EINVAL, "%s = %r %s: must be positive and finite"
                              % (name, value, unit))
    return v


_UNIT = re.compile(r"_(N|kg|s|m|Hz|N_m|N_m2|N_s_m2|kg_m|m_s|N_m1p5)$")


class _Handle:
    """A wr_api handle with the given settings (keyword names as the CLI's options)."""

    def __init__(self, settings):
        self.p = _P()
        seen = {}
        for k, v in settings.items():  # two names of one setting (load and load_N): refused
            if v is None:
                continue
            c = _UNIT.sub("", k).replace("_", "-")
            if c in seen:
                raise WrsimValueError(_WR_EINVAL, "%s = %r and %s = %r both set --%s: give one"
                                      % (seen[c][0], seen[c][1], k, v, c))
            seen[c] = (k, v)
        err = _Error()
        _check(_lib.wr_api_create(ctypes.byref(self.p), ctypes.byref(err)), err)
        for k, v in settings.items():
            if v is not None:
                self.set(k, v)

    def __del__(self):
        if getattr(self, "p", None):
            _lib.wr_api_destroy(self.p)
            self.p = None

    def set(self, key, value):
        if isinstance(value, str):
            _text(key, value)
        err = _Error()
        names = [key.replace("_", "-")]
        bare = _UNIT.sub("", key)
        if bare != key:
            names.append(bare.replace("_", "-"))
        for i, name in enumerate(names):
            err = _Error()
            b = name.encode()
            if isinstance(value, str):
                rc = _lib.wr_api_set_text(self.p, b, value.encode(), ctypes.byref(err))
            elif np.ndim(value) == 1:
                arr = np.ascontiguousarray(value, dtype=float)
                rc = _lib.wr_api_set_array(self.p, b, len(arr), _dptr(arr), ctypes.byref(err))
            else:
                rc = _lib.wr_api_set(self.p, b, float(value), ctypes.byref(err))
            if rc == 0 or "unknown setting" not in err.msg.decode() or i == len(names) - 1:
                break
        _check(rc, err)

    def track_model(self):
        """The model's track as the CLI's "track_model" object (wr_api_track_json)."""
        n = ctypes.c_size_t(0)
        for cap in (4096, None):
            cap = cap or n.value + 1
            buf = ctypes.create_string_buffer(cap)
            err = _Error()
            rc = _lib.wr_api_track_json(self.p, buf, cap, ctypes.byref(n), ctypes.byref(err))
            if rc == 0 or n.value < cap:
                break
        _check(rc, err)
        return json.loads(buf.value.decode())


def _model(load_N, track, contact, kw):
    s = {"load_N": load_N, "track": track, "contact": contact}
    if load_N is None and not any(_UNIT.sub("", k) == "load" for k in kw):
        s["load_N"] = 25e3  # the default wheel load
    for k, v in kw.items():
        if k in s and s[k] is not None and v is not None:
            raise WrsimValueError(_WR_EINVAL, "%s given twice" % k)
        if v is not None or k not in s:
            s[k] = v
    return _Handle(s)


_WHEEL_KEYS = ("n_wheels", "position_m")
_SLEEPER_KEYS = ("sleeper_passing_Hz", "sleeper_passing_1_N", "sleeper_passing_2_N",
                 "sleeper_passing_3_N")


def _sleeper(raw, freq):
    """The sleeper passing of a rolling wheel as the CLI prints it (None when not rolling)."""
    f = raw.pop("sleeper_passing_Hz")
    amps = [raw.pop("sleeper_passing_%d_N" % h) for h in (1, 2, 3)]
    if math.isnan(f):
        return None, []
    return f, [{"f_Hz": (h + 1) * f, "amplitude_N": x} for h, x in enumerate(amps)
               if not math.isnan(x)]


def _harmonic_raw(v, freq):
    n = _lib.wr_api_harmonic_nkeys()
    # NaN (undefined: e.g. a ratio to a zero roughness) as None, the CLI's JSON null
    raw = {_lib.wr_api_harmonic_key(i).decode(): None if math.isnan(v[i]) else float(v[i])
           for i in range(n)}
    for k in ("sleeper_passing_Hz",) + tuple("sleeper_passing_%d_N" % h for h in (1, 2, 3)):
        raw[k] = math.nan if raw[k] is None else raw[k]
    harm = [raw.pop("harmonic_%d_N" % k) for k in range(1, 6)]
    for k in ("steps_per_period", "period_multiple"):
        raw[k] = int(raw[k])
    raw["converged"] = bool(raw["converged"])
    raw["harmonics"] = [{"f_Hz": (k + 1) * freq, "amplitude_N": a} for k, a in enumerate(harm)]
    return raw


_HIST_COLS = ("roughness_m", "wheel_m", "rail_m", "deflection_m", "force_N")


def _history(h, wheels):
    """The handle's last time history: t_s and the CLI's --out columns as numpy arrays, shape
    (n,) for one wheel, (N, n) with wheel settings (index [j] is wheel j + 1)."""
    n, nw, err = ctypes.c_size_t(0), ctypes.c_int(0), _Error()
    _check(_lib.wr_api_history(h.p, None, 0, ctypes.byref(n), ctypes.byref(nw),
                               ctypes.byref(err)), err)
    width = 1 + 5 * nw.value
    buf = np.empty(max(n.value * width, 1))
    _check(_lib.wr_api_history(h.p, _dptr(buf), buf.size, ctypes.byref(n), ctypes.byref(nw),
                               ctypes.byref(err)), err)
    rows = buf[:n.value * width].reshape(n.value, width)
    out = {"t_s": rows[:, 0].copy()}
    for c, name in enumerate(_HIST_COLS):
        cols = rows[:, 1 + c::5][:, :nw.value].T.copy()  # (N, n)
        out[name] = cols if wheels else cols[0]
    return out


def _finish(h, out, raw, history, wheel):
    """out with raw (wheel 1's values: the top level), the history if asked and, with wheel
    settings, n_wheels, wheel 1's sleeper passing and wheels = [wheel(j) for every wheel]."""
    nw = int(raw.pop("n_wheels"))
    sp_f, sp_h = _sleeper(raw, None)
    out.update(raw)
    given = _lib.wr_api_wheels_given(h.p)
    if history:
        out["history"] = _history(h, given)
    if not given:
        return out
    out["n_wheels"] = nw
    if sp_f is not None:
        out["sleeper_passing_Hz"], out["sleeper_passing_harmonics"] = sp_f, sp_h
    out["wheels"] = [wheel(j) for j in range(nw)]
    return out


def harmonic(freq_Hz, load_N=None, amp_scale=1.0, contact="hertz", track="mdof",
             amplitude_m=None, history=False, **params):
    """One harmonic roughness case run to periodic steady state (TM 852 section 3).

    Roughness r = R sin(2 pi f t), R = amplitude_m or the Fig. 4 amplitude
    10 um (1000 Hz / f) x amp_scale. params: any model or harmonic setting (wheel_mass_kg,
    hertz_constant, dt_s, pad_stiffness, steps_per_period, tol, t_max_s, ...) and the wheel
    settings of the CLI (wheels, axle_spacing or wheel_positions, loads, excite, moving with
    speed, wheel_modes (CSV path), suspension_stiffness, suspension_damping, bogie_mass,
    time_track, integrator).
    Returns a dict with the keys of ``wrsim harmonic --json`` (``track_model``: the track's
    description, a dict as the CLI prints it); with wheel settings also ``n_wheels`` and
    ``wheels``: one dict per wheel (index, position_m, load_N, forces, eq. (1), harmonics and,
    rolling, sleeper_passing_Hz and sleeper_passing_harmonics), wheel 1's also at the top level.
    history=True adds ``history``: t_s and roughness_m, wheel_m, rail_m, deflection_m, force_N
    over the last ``periods`` periods (default 2), numpy arrays ((N, n) with wheel settings),
    the CLI's ``--out`` history.
    """
    h = _model(load_N, track, contact, params)
    n = _lib.wr_api_harmonic_nkeys()
    v = np.empty(n)
    err = _Error()
    amp = math.nan
    if amplitude_m is not None:
        amp = float(amplitude_m)
        if not (amp >= 0 and math.isfinite(amp)):
            amp = _positive("amplitude_m", amplitude_m, "m")
    _check(_lib.wr_api_harmonic(h.p, float(freq_Hz), amp, float(amp_scale), _dptr(v),
                                ctypes.byref(err)), err)
    raw = _harmonic_raw(v, float(freq_Hz))
    out = {"track_model": h.track_model(), "freq_Hz": raw.pop("freq_Hz"),
           "load_N": raw.pop("load_N"), "contact": contact}
    raw.pop("position_m")

    def wheel(j):
        _check(_lib.wr_api_harmonic_wheel(h.p, j, _dptr(v), ctypes.byref(err)), err)
        w = _harmonic_raw(v, out["freq_Hz"])
        for k in ("freq_Hz", "n_wheels", "steps_per_period", "converged"):
            w.pop(k)
        f, hh = _sleeper(w, None)
        d = {"index": j + 1, "position_m": w.pop("position_m"), "load_N": w.pop("load_N")}
        d.update(w)
        if f is not None:
            d["sleeper_passing_Hz"], d["sleeper_passing_harmonics"] = f, hh
        return d

    return _finish(h, out, raw, history, wheel)


def sweep(fmin_Hz=50.0, fmax_Hz=5000.0, per_octave=3, amp_scale=1.0, load_N=None,
          track="mdof", **params):
    """The Fig. 5 sweep (TM 852 3.2), as ``wrsim sweep``: the harmonic case at each exact
    base-10 band centre, non-linear and linearised, and eq. (1). params: as harmonic (model,
    harmonic and wheel settings). Returns a dict of numpy arrays, the CLI's table columns
    (f_Hz, roughness_amplitude_m, max_force_nl_N, max_force_lin_N, max_force_eq1_N,
    ratio_nl_lin, loss_of_contact_fraction, deflection_ratio_lin, deflection_ratio_nl,
    h2_over_h1_nl, period_multiple_nl, converged; NaN where the CLI leaves a cell empty); with
    wheel settings also ``wheels``: the same per wheel (and a rolling wheel's
    sleeper_passing_Hz, sleeper_passing_1_N). Rows that reach no steady state within t_max
    have converged = False (the CLI then exits 2; here it is the caller's to check).
    """
    h = _model(load_N, track, "hertz", params)
    nc = _lib.wr_api_sweep_ncols()
    nw, nr, err = ctypes.c_int(0), ctypes.c_int(0), _Error()
    _check(_lib.wr_api_n_wheels(h.p, ctypes.byref(nw), ctypes.byref(err)), err)
    buf = np.empty(512 * nw.value * nc)
    _check(_lib.wr_api_sweep(h.p, float(fmin_Hz), float(fmax_Hz), int(per_octave),
                             float(amp_scale), _dptr(buf), buf.size, ctypes.byref(nr),
                             ctypes.byref(err)), err)
    rows = buf[:nr.value * nw.value * nc].reshape(nr.value, nw.value, nc)
    cols = [_lib.wr_api_sweep_col(c).decode() for c in range(nc)]

    def table(j):
        t = {}
        for c, name in enumerate(cols):
            x = rows[:, j, c].copy()
            if name.startswith("sleeper_passing") and np.all(np.isnan(x)):
                continue
            t[name] = x.astype(int) if name == "period_multiple_nl" else \
                x.astype(bool) if name == "converged" else x
        return t

    out = table(0)
    if _lib.wr_api_wheels_given(h.p):
        out["wheels"] = [dict(table(j), index=j + 1) for j in range(nw.value)]
    return out


def flat(speed_m_s, load_N=None, contact="hertz", track="mdof", history=False, **params):
    """One passage of a wheel flat at speed_m_s, as ``wrsim flat --speed V --json``. The flat:
    length (m, default 0.05), rounded (bool), depth (m, rounded only), wheel_radius (m,
    default 0.46), tail (s after the flat centre, default 0.05); params: model and wheel
    settings. Returns the keys of the CLI's JSON (speed_m_s, depth_m, critical_speed_m_s,
    max_force_N, max_force_over_load, t_max_force_s, min_force_N, loss_of_contact_s,
    separations, dt_s); with wheel settings ``n_wheels`` and ``wheels``; history=True adds
    the passage's ``history`` (as harmonic's).
    """
    if "rounded" in params:
        params["rounded"] = int(bool(params["rounded"]))
    h = _model(load_N, track, contact, params)
    nk = _lib.wr_api_flat_nkeys()
    v = np.empty(nk)
    err = _Error()
    _check(_lib.wr_api_flat(h.p, _positive("speed_m_s", speed_m_s, "m/s"), _dptr(v),
                            ctypes.byref(err)), err)

    def raw_of(v):
        r = {_lib.wr_api_flat_key(i).decode(): float(v[i]) for i in range(nk)}
        r["separations"] = int(r["separations"])
        return r

    raw = raw_of(v)
    out = {"track_model": h.track_model()}
    for k in ("position_m", "load_N"):
        raw.pop(k)

    def wheel(j):
        _check(_lib.wr_api_flat_wheel(h.p, j, _dptr(v), ctypes.byref(err)), err)
        w = raw_of(v)
        w.pop("n_wheels")
        _sleeper(w, None)
        d = {"index": j + 1, "position_m": w.pop("position_m"), "load_N": w.pop("load_N")}
        d.update(w)
        return d

    return _finish(h, out, raw, history, wheel)


def fit(track="continuous", save=None, **track_params):
    """The rational model H(s) of a track, as the simulating commands fit it on load (the
    exact continuous, discrete or finite track, or a measured receptance FILE.csv; fit_method,
    fit_num, fit_den, fit_fmin, fit_fmax, fit_points and the track parameters as settings).
    Returns the track's description (the CLI's ``track_model``; its ``fit``: method, orders,
    band, points, rms_error_dB and max_error_dB, poles held) and H(s) as a and b. save: a path to write the model to (wrsim-tf
    JSON, written atomically), usable as ``track=save`` by every function and ``--track`` by
    the CLI.
    """
    h = _Handle(dict(track_params, track=track))
    out = h.track_model()
    if save is not None:
        err = _Error()
        _check(_lib.wr_api_save_track_tf(h.p, _text("save", os.fspath(save)), ctypes.byref(err)),
               err)
    return out


def _run_case(case):
    kind = case.get("study", "harmonic")
    kw = {k: v for k, v in case.items() if k != "study"}
    funcs = {"harmonic": harmonic, "random": random, "sweep": sweep, "flat": flat}
    if kind not in funcs:
        raise WrsimValueError(_WR_EINVAL, "study %r: harmonic, random, sweep or flat" % kind)
    return funcs[kind](**kw)


def run_many(cases, processes=None):
    """Run many independent cases, each a dict of one function's keywords with ``study``
    naming it (harmonic by default; random, sweep, flat), and return their results in order.
    processes: a pool of that many worker processes (None or 1: in this process, one after
    the other). Each case builds its own model; results equal the serial runs', whatever
    the pool (the library's numbers do not depend on the thread or process count). Threads
    work too: every call releases the GIL while the library computes (ctypes), so
    ``concurrent.futures.ThreadPoolExecutor`` runs cases in parallel as well.
    """
    cases = list(cases)
    if not processes or processes == 1:
        return [_run_case(c) for c in cases]
    import concurrent.futures
    import multiprocessing
    # spawned workers: a forked child of a process that has run OpenMP loops can hang in
    # libgomp (GNU OpenMP is not fork-safe)
    ctx = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(max_workers=int(processes),
                                                mp_context=ctx) as pool:
        return list(pool.map(_run_case, cases))


def contact(loads_N=(25e3, 50e3), umax_m=150e-6, points=301, hertz_constant=None):
    """The Hertz law and its tangents (TM 852 Fig. 9), as ``wrsim contact``: a dict of numpy
    arrays deflection_m (0 .. umax_m), force_hertz_N, and per load W force_lin_<W>N_N (the
    tangent W + K_t (u - u0)) and ratio_nl_lin_<W>N (Hertz / tangent; NaN where the tangent
    force is <= 0, where the CLI leaves the cell empty). hertz_constant: C_H in N/m^1.5
    (None: Table 1's)."""
    n = int(points)
    if n < 2:
        raise WrsimValueError(_WR_EINVAL, "points = %r: at least 2" % points)
    u = _positive("umax_m", umax_m, "m") * np.arange(n) / (n - 1)
    h = _Handle({} if hertz_constant is None else {"hertz_constant": hertz_constant})
    err = _Error()
    fh = np.empty(n)
    _check(_lib.wr_api_contact(h.p, 0.0, n, _dptr(u), _dptr(fh), None, ctypes.byref(err)), err)
    out = {"deflection_m": u, "force_hertz_N": fh}
    for W in np.atleast_1d(loads_N):
        fl = np.empty(n)
        _check(_lib.wr_api_contact(h.p, _positive("load_N", W, "N"), n, _dptr(u), None, _dptr(fl),
                                   ctypes.byref(err)), err)
        key = "%gN" % W
        out["force_lin_%s_N" % key] = fl
        with np.errstate(divide="ignore", invalid="ignore"):
            out["ratio_nl_lin_%s" % key] = np.where(fl > 0, fh / fl, np.nan)
    return out


def receptance(f_Hz, track="continuous", position=None, transfer=None, effective=False,
               wheel=False, **params):
    """Point receptance alpha = w/F (m/N, e^{+i omega t}) of the track at f_Hz, as
    ``wrsim receptance``.

    track: continuous | discrete | finite | mdof | FILE.json. position (discrete, finite):
    midspan (None: the default), sleeper or metres from a sleeper; a parameter the track does
    not use is an error, as in the CLI. params: rail, beam, supports, pad_stiffness,
    pad_loss_factor, sleeper_mass, ballast_stiffness, sleeper_spacing, track_a/track_b (mdof),
    ... and, for the kinds below, the wheel settings.
    transfer=X (m): the transfer receptance alpha(x0 + X <- x0) (``--transfer``);
    effective=True: the rail receptance at wheel 1 with the other wheels (wheels,
    axle_spacing or wheel_positions, loads, wheel_mass, wheel_modes, ...) standing on Hertz
    contacts (``--effective``); wheel=True: the wheel's receptance x_W/F at the contact
    (wheel_mass, wheel_modes, suspension_stiffness, ...: ``--wheel``).
    Returns a complex numpy array shaped like f_Hz.
    """
    kinds = (transfer is not None) + bool(effective) + bool(wheel)
    if kinds > 1:
        raise WrsimValueError(_WR_EINVAL, "give one of transfer, effective and wheel")
    f = np.ascontiguousarray(np.atleast_1d(f_Hz), dtype=float)
    if position is not None and not isinstance(position, str):
        position = repr(float(position))
    settings = dict(params, track=track, position=position)
    if wheel and "track" not in params and track == "continuous":
        settings["track"] = "mdof"  # the wheel's receptance does not need the exact track
    h = _Handle(settings)
    out = np.empty(2 * f.size)
    err = _Error()
    if transfer is not None:
        rc = _lib.wr_api_receptance_transfer(h.p, float(transfer), f.size, _dptr(f), _dptr(out),
                                             ctypes.byref(err))
    elif effective:
        rc = _lib.wr_api_receptance_effective(h.p, f.size, _dptr(f), _dptr(out),
                                              ctypes.byref(err))
    elif wheel:
        rc = _lib.wr_api_receptance_wheel(h.p, f.size, _dptr(f), _dptr(out), ctypes.byref(err))
    else:
        rc = _lib.wr_api_receptance(h.p, f.size, _dptr(f), _dptr(out), ctypes.byref(err))
    _check(rc, err)
    alpha = out.view(np.complex128)
    return alpha.reshape(np.shape(f_Hz)) if np.ndim(f_Hz) else alpha[0]


_SPREAD = ("mean", "min", "max", "p05", "p95")
_INT_KEYS = ("seed", "realisations", "transient_periods", "separations")
_BOOL_KEYS = ("periodic", "transient_converged", "reconstructed_tm852_spectrum")


def _random_raw(h, v, b, nb, nk, nc, realisations):
    out = {}
    keys = [_lib.wr_api_random_key(i).decode() for i in range(nk)]
    for k, x in zip(keys, v):
        if "_spread_" in k:
            if realisations > 1:
                base, stat = k.rsplit("_", 1)
                out.setdefault(base, {})[stat] = float(x)
            continue
        out[k] = int(x) if k in _INT_KEYS else bool(x) if k in _BOOL_KEYS else float(x)
    bands = {}
    for j in range(nc):
        col = _lib.wr_api_random_col(j).decode()
        data = b[:nb, j].copy()
        if "_spread_" in col:
            if realisations > 1:
                base, stat = col.rsplit("_", 1)
                bands.setdefault(base, {})[stat] = data
            continue
        bands[col] = data
    out["bands"] = bands
    return out


def random(load_N=None, spectrum=None, seed=1, realisations=1, speed_m_s=None,
           track="mdof", **params):
    """A broadband random roughness case, Hertz vs linearised contact (TM 852 section 4).

    spectrum: a built-in name, a spectrum CSV path or A+B (None: corrugated, unless
    rail_spectrum / wheel_spectrum are given); speed_m_s: the train speed, which maps
    wavelength-domain spectra (None: the file's). params: model settings and fs_Hz, df_Hz,
    duration_s, tol_dB, max_transient_periods, and the wheel settings of the CLI (wheels,
    axle_spacing or wheel_positions, loads, moving, wheel_modes, suspension_stiffness,
    suspension_damping, bogie_mass, time_track, integrator; rail_spectrum: one profile
    delayed to each wheel, wheel_spectrum: independent at each wheel, which spectrum alone
    means). Returns the summary keys of ``wrsim random --json`` (spreads over the
    realisations as dicts mean/min/max/p05/p95 when realisations > 1) and ``bands``: a dict
    of numpy arrays (f_Hz, f_centre_Hz, level_nl_dB_re_1N, level_lin_dB_re_1N,
    level_eq1_dB_re_1N, diff_dB, roughness_level_dB_re_1um and, for several realisations,
    their *_spread dicts); with wheel settings also ``n_wheels`` and ``wheels``: one dict per
    wheel (index, position_m, load_N, roughness_delay_s, the summary keys and its bands),
    wheel 1's also at the top level.
    """
    if spectrum is None and not any(k in params for k in ("rail_spectrum", "wheel_spectrum")):
        spectrum = "corrugated"
    h = _model(load_N, track, "hertz", dict(params, seed=seed, realisations=realisations))
    # maxb: room for WR_MAX_BANDS (wrsim/bands.h), the most bands a random result holds
    nk, nc, maxb = _lib.wr_api_random_nkeys(), _lib.wr_api_random_ncols(), 64
    v = np.empty(nk)
    b = np.empty((maxb, nc))
    nb = ctypes.c_int(0)
    err = _Error()
    speed = math.nan if speed_m_s is None else float(speed_m_s)
    spec = None if spectrum is None else _text("spectrum", spectrum)
    _check(_lib.wr_api_random(h.p, spec, speed, _dptr(v), _dptr(b), maxb, ctypes.byref(nb),
                              ctypes.byref(err)), err)
    raw = _random_raw(h, v, b, nb.value, nk, nc, realisations)
    out = {"track_model": h.track_model(),
           "roughness": spectrum or params.get("wheel_spectrum") or params.get("rail_spectrum")}
    nw = int(raw.pop("n_wheels"))
    for k in ("position_m", "delay_s") + _SLEEPER_KEYS:
        raw.pop(k)
    out.update(raw)
    if not _lib.wr_api_wheels_given(h.p):
        return out
    out["n_wheels"] = nw
    wheels = []
    for j in range(nw):
        _check(_lib.wr_api_random_wheel(h.p, j, _dptr(v), _dptr(b), maxb, ctypes.byref(nb),
                                        ctypes.byref(err)), err)
        w = _random_raw(h, v, b, nb.value, nk, nc, realisations)
        f, hh = _sleeper(w, None)
        d = {"index": j + 1, "position_m": w.pop("position_m"), "load_N": w.pop("load_N"),
             "roughness_delay_s": w.pop("delay_s")}
        w.pop("n_wheels")
        d.update({k: None if isinstance(x, float) and math.isnan(x) else x
                  for k, x in w.items()})
        if f is not None:
            d["sleeper_passing_Hz"], d["sleeper_passing_harmonics"] = f, hh
        if j == 0 and f is not None:
            out["sleeper_passing_Hz"], out["sleeper_passing_harmonics"] = f, hh
        wheels.append(d)
    out["wheels"] = wheels
    return out


def roughness(spectrum, duration_s=None, fs_Hz=204800.0, seed=1, speed_m_s=None, df_Hz=5.0):
    """A synthesised roughness series r(i/fs) in m (TM 852 4.1; model.md 8.2), as
    ``wrsim roughness``: random phases from MT19937(seed), one period 1/df repeated to
    duration_s (None: one period)."""
    h = _Handle({"seed": seed, "fs": fs_Hz, "df": df_Hz})
    fs_Hz = _positive("fs_Hz", fs_Hz, "Hz")
    df_Hz = _positive("df_Hz", df_Hz, "Hz")
    # one period, or llround(duration fs) samples as the CLI
    if duration_s is None:
        n = int(round(fs_Hz / df_Hz))
    else:
        n = math.floor(_positive("duration_s", duration_s, "s") * fs_Hz + 0.5)
        if not 1 <= n <= 1 << 31:
            raise WrsimValueError(_WR_EINVAL, "duration_s = %r s at fs_Hz = %r Hz: %d samples, "
                                              "must be 1..2^31" % (duration_s, fs_Hz, n))
    r = np.empty(n)
    err = _Error()
    speed = math.nan if speed_m_s is None else float(speed_m_s)
    _check(_lib.wr_api_roughness(h.p, _text("spectrum", spectrum), speed, n, _dptr(r),
                                 ctypes.byref(err)),
           err)
    return r
