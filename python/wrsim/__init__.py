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

__all__ = ["Model", "Track", "Result", "harmonic", "sweep", "flat", "fit", "contact", "receptance", "random", "roughness",
           "run_many", "params", "set_num_threads",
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
    ("wr_quantity_parse", ctypes.c_int, [_S, ctypes.c_int, _DP, _EP]),
    ("wr_api_params", ctypes.c_int, [_P, _DP, _EP]),
    ("wr_api_setting_known", ctypes.c_int, [_S]),
    ("wr_api_model_json", ctypes.c_int, [_P, _S, ctypes.c_size_t,
                                         ctypes.POINTER(ctypes.c_size_t), _EP]),
    ("wr_api_periodic", ctypes.c_int, [_P, _DP, ctypes.c_int, ctypes.POINTER(ctypes.c_int), _DP,
                                       _EP]),
    ("wr_api_params_nkeys", ctypes.c_int, []),
    ("wr_api_params_key", _S, [ctypes.c_int]),
    ("wr_api_params_array", ctypes.c_int, [_P, _S, _DP, ctypes.c_int,
                                           ctypes.POINTER(ctypes.c_int), _EP]),
    ("wr_qty_from_name", ctypes.c_int, [_S, ctypes.POINTER(ctypes.c_int), _EP]),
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


def _parse_quantity(name, value, kind):
    """The text value (a number with a unit: '25kN', '100km/h', '10um') of quantity kind as a
    float in SI units, by the library's parser (wr_quantity_parse, the CLI's)."""
    q, err = ctypes.c_int(0), _Error()
    _check(_lib.wr_qty_from_name(_text("kind", kind), ctypes.byref(q), ctypes.byref(err)), err)
    v = ctypes.c_double(0.0)
    rc = _lib.wr_quantity_parse(_text(name, value), q.value, ctypes.byref(v), ctypes.byref(err))
    if rc:
        raise WrsimValueError(rc, "%s: %s" % (name, err.msg.decode(errors="replace")))
    return v.value


_KIND = {"N": "force", "kg": "mass", "m": "length", "s": "time", "Hz": "freq", "m/s": "speed"}


def _positive(name, value, unit):
    """value (a number in unit, or text with a unit: '80km/h') as a positive finite float,
    else WrsimValueError naming it."""
    if isinstance(value, str) and unit in _KIND:
        value = _parse_quantity(name, value, _KIND[unit])
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise WrsimValueError(_WR_EINVAL, "%s = %r: not a number (%s)" % (name, value, unit))
    if not (v > 0 and math.isfinite(v)):
        raise WrsimValueError(_WR_EINVAL, "%s = %r %s: must be positive and finite"
                              % (name, value, unit))
    return v


def _q(name, value, kind):
    """A number, or text with a unit ('80km/h'), as a float in SI (wrsim._units.quantity)."""
    return _parse_quantity(name, value, kind) if isinstance(value, str) else float(value)


_UNIT = re.compile(r"_(N|kg|s|m|Hz|N_m|N_m2|N_s_m2|kg_m|m_s|N_m1p5)$")


def _track_settings(settings):
    """settings with track= a Track (its model name and parameters) or a fit() result (its
    rational H(s): track mdof, track_a, track_b) expanded into settings."""
    t = settings.get("track")
    if isinstance(t, Track):
        both = set(t.params) & {k for k, v in settings.items() if v is not None}
        if both:
            raise WrsimValueError(_WR_EINVAL, "%s given both in the Track and here: give one"
                                  % ", ".join(sorted(both)))
        given = {k: v for k, v in settings.items() if v is not None}
        settings = dict(t.params, **dict(given, track=t.track))
        t = settings["track"]
    if isinstance(t, dict) and "a" in t and "b" in t:
        if settings.get("track_a") is not None or settings.get("track_b") is not None:
            raise WrsimValueError(_WR_EINVAL, "track = a fitted model and track_a / track_b: "
                                  "give one")
        settings = dict(settings, track="mdof", track_a=t["a"], track_b=t["b"])
    return settings


class _Handle:
    """A wr_api handle with the given settings (keyword names as the CLI's options)."""

    def __init__(self, settings):
        import threading
        self.p, self.values = _P(), {}
        self.lock = threading.RLock()  # a wr_api handle is one thread's at a time
        settings = _track_settings(settings)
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

    def get(self, name):
        """The value last set for setting name (CLI spelling, e.g. "speed"), else None."""
        return self.values.get(name)

    def set(self, key, value):
        if key == "track" and not isinstance(value, str):  # a Track or a fit: its settings
            for k, v in _track_settings({"track": value}).items():
                self.set(k, v)
            return
        if _UNIT.sub("", key) == "position" and not isinstance(value, str):
            value = repr(float(value))  # metres from a sleeper, as the CLI's --position X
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
            elif np.ndim(value) >= 1:  # an array; wheel_modes: rows (f_Hz, modal_mass_kg, zeta)
                arr = np.ascontiguousarray(value, dtype=float).ravel()
                rc = _lib.wr_api_set_array(self.p, b, len(arr), _dptr(arr), ctypes.byref(err))
            else:
                rc = _lib.wr_api_set(self.p, b, float(value), ctypes.byref(err))
            if rc == 0 or "unknown setting" not in err.msg.decode() or i == len(names) - 1:
                break
        _check(rc, err)
        self.values[name] = value

    def _json(self, fn):
        n = ctypes.c_size_t(0)
        for cap in (4096, None):
            cap = cap or n.value + 1
            buf = ctypes.create_string_buffer(cap)
            err = _Error()
            rc = fn(self.p, buf, cap, ctypes.byref(n), ctypes.byref(err))
            if rc == 0 or n.value < cap:
                break
        _check(rc, err)
        return buf.value.decode()

    def track_model(self):
        """The model's track as the CLI's "track_model" object (wr_api_track_json)."""
        return json.loads(self._json(_lib.wr_api_track_json))

    def model_members(self):
        """The wheels' model as the CLI's JSON prints it beside track_model (n_wheels, moving,
        wheel, integrator, the time-domain track and its fit: wr_api_model_json)."""
        return json.loads("{" + self._json(_lib.wr_api_model_json) + "}")


def _model(load_N, track, contact, kw):
    explicit = load_N is not None or any(_UNIT.sub("", k) == "load" and v is not None
                                         for k, v in kw.items())
    if explicit and kw.get("loads") is not None:
        raise WrsimValueError(_WR_EINVAL, "give --load (every wheel) or --loads W1,W2,.. (one "
                              "per wheel), not both")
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
    out.update(h.model_members())
    out["n_wheels"] = nw
    if sp_f is not None or out.get("moving"):  # rolling: null and [] off the sleepers
        out["sleeper_passing_Hz"], out["sleeper_passing_harmonics"] = sp_f, sp_h
    out["wheels"] = [wheel(j) for j in range(nw)]
    return out


def _wheel_of(w, j, out, run_keys):
    """Wheel j's dict from its raw values w, as the CLI's wheels: [...] rows: index, position_m,
    load_N, its values without run_keys (the run's, at the top level of out) and, rolling
    (out["moving"]), its sleeper passing (None and [] off the sleepers)."""
    for k in run_keys:
        w.pop(k)
    f, hh = _sleeper(w, None)
    d = {"index": j + 1, "position_m": w.pop("position_m"), "load_N": w.pop("load_N")}
    d.update(w)
    if f is not None or out.get("moving"):
        d["sleeper_passing_Hz"], d["sleeper_passing_harmonics"] = f, hh
    return d


def _as_result(x):
    """x (a study's dict) as a Result, and each of its wheels too."""
    if not isinstance(x, dict):
        return x
    r = Result(x)
    if isinstance(r.get("wheels"), list):
        r["wheels"] = [Result(w) if isinstance(w, dict) else w for w in r["wheels"]]
    return r


def _unit_names(f):
    """f taking its unit-named parameters without the unit too (load= for load_N=, speed= for
    speed_m_s=, freq= for freq_Hz=), as the CLI's option names; both given: refused."""
    import functools
    import inspect
    params = list(inspect.signature(f).parameters)
    alias = {}
    for p in params:
        bare = _UNIT.sub("", p)
        if bare != p and bare not in params:
            alias[bare] = p

    @functools.wraps(f)
    def g(*args, **kw):
        for bare, p in alias.items():
            if bare in kw:
                if kw.get(p) is not None:
                    raise WrsimValueError(_WR_EINVAL, "%s = %r and %s = %r both set --%s: "
                                          "give one" % (bare, kw[bare], p, kw[p],
                                                        bare.replace("_", "-")))
                kw[p] = kw.pop(bare)
        return f(*args, **kw)
    return g


def _locked(f):
    """A Model method holding its handle's lock (a wr_api handle is not thread-safe: threads
    sharing one Model run its studies one after the other)."""
    import functools

    @functools.wraps(f)
    def g(self, *args, **kw):
        with self._h.lock:
            return f(self, *args, **kw)
    return g


def _results(f):
    """f returning its dict as a Result (and taking unit-less names, _unit_names)."""
    import functools
    f = _unit_names(f)

    @functools.wraps(f)
    def g(*args, **kw):
        return _as_result(f(*args, **kw))
    return g


class Result(dict):
    """A study's result: a dict with the keys of the CLI's ``--json`` (nested results, such as
    ``wheels`` and ``bands``, as they are documented for each function), also readable as
    attributes (``r.max_force_N``, ``r.bands["f_Hz"]``). Levels carry their reference in the
    key: ``level_nl_dB_re_1N`` is dB re 1 N, ``roughness_level_dB_re_1um`` dB re 1 um,
    ``lw_rolling_dB_re_1pW`` dB re 1 pW.

    to_dict(): plain JSON-able Python (numpy arrays as lists; a table of band arrays as the
    CLI's list of rows). to_frame(): a pandas DataFrame in long format (pandas optional).
    wheel_values(key): one key of every wheel as a numpy array over the wheel axis.
    """

    def __getattr__(self, key):
        try:
            return self[key]
        except KeyError:
            raise AttributeError("result has no key %r (keys: %s)"
                                 % (key, ", ".join(self))) from None

    def __dir__(self):
        return sorted(set(super().__dir__()) | {k for k in self if k.isidentifier()})

    def to_dict(self):
        """The result as the CLI's ``--json`` would hold it: numpy arrays as lists, NaN as
        None, and a table (``bands``, ``wavelength_bands``) of equal-length arrays as a list
        of one dict per row."""
        return _plain(self, None)

    def wheel_values(self, key):
        """Every wheel's value of key (``max_force_N``, ...), a numpy array indexed by wheel
        (0 = wheel 1); a result without wheel settings has one wheel, itself."""
        wheels = self.get("wheels") or [self]
        return np.array([w[key] for w in wheels])

    def to_frame(self, table=None):
        """A pandas DataFrame in long format: one row per band, time step or sweep frequency
        (and per wheel, in a column ``wheel`` numbered from 1, when the result has wheels),
        one column per quantity with its unit in the name. table: ``bands`` (random; the
        default when present), ``history`` (harmonic/flat with history=True), or None for
        a result that is itself a table (sweep, contact) or a one-row summary otherwise.
        Needs pandas (Debian: python3-pandas)."""
        try:
            import pandas as pd
        except ImportError as e:
            raise ImportError("wrsim: to_frame() needs pandas (Debian: apt install "
                              "python3-pandas; or pip install pandas)") from e
        return pd.DataFrame(_long_rows(self, table))


def _is_table(d):
    """d: a dict of arrays of one length along their first axis (a band, time or frequency
    table; a column may be 2-D, e.g. one value per band and measured line)."""
    if not isinstance(d, dict) or not d:
        return False
    lens = {np.shape(v)[0] if np.ndim(v) >= 1 else -1 for v in d.values()
            if isinstance(v, np.ndarray)}
    return len(lens) == 1 and -1 not in lens


def _plain(x, key):
    if isinstance(x, dict) and key in ("bands", "wavelength_bands") and _is_table(x):
        n = len(next(v for v in x.values() if isinstance(v, np.ndarray)))

        def cell(v, i, k):  # a column, or a spread dict of columns (mean, min, ...)
            return {s: _plain(c[i], k) for s, c in v.items()} if isinstance(v, dict) \
                else _plain(v[i], k)
        return [{k: cell(v, i, k) for k, v in x.items()} for i in range(n)]
    if isinstance(x, dict):
        return {k: _plain(v, k) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v, key) for v in x]
    if isinstance(x, np.ndarray):
        return [_plain(v, key) for v in x.tolist()] if x.ndim else _plain(x.item(), key)
    if isinstance(x, (np.floating, float)):
        return None if math.isnan(x) else float(x)
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, np.bool_):
        return bool(x)
    return x


def _columns(t):
    """The 1-D array columns of a table (spread dicts flattened as KEY_p05, ...)."""
    cols = {}
    for k, v in t.items():
        if isinstance(v, np.ndarray) and v.ndim == 1:
            cols[k] = v
        elif isinstance(v, dict):
            for stat, x in v.items():
                if isinstance(x, np.ndarray) and x.ndim == 1:
                    cols["%s_%s" % (k, stat)] = x
    return cols


def _long_rows(r, table):
    wheels = r.get("wheels")
    if table is None and "bands" in r:
        table = "bands"
    if table == "history":
        h = r["history"]
        nw = np.shape(h["force_N"])[0] if np.ndim(h["force_N"]) == 2 else 0
        if not nw:
            return _columns(h)
        rows = {"wheel": np.repeat(np.arange(1, nw + 1), h["t_s"].size),
                "t_s": np.tile(h["t_s"], nw)}
        for k, v in h.items():
            if k != "t_s":
                rows[k] = np.asarray(v).reshape(-1)
        return rows
    if table is not None:
        parts = [(w.get("index", j + 1), w[table]) for j, w in enumerate(wheels)] \
            if wheels and table in wheels[0] else [(None, r[table])]
    elif _is_table({k: v for k, v in r.items() if isinstance(v, np.ndarray)}) and \
            sum(isinstance(v, np.ndarray) for v in r.values()) * 2 >= len(r):
        # a result that is a table (sweep, contact): its columns
        parts = [(w.get("index", j + 1), w) for j, w in enumerate(wheels)] if wheels \
            else [(None, r)]
    else:  # a summary: one row of the scalar keys (one per wheel with wheels)
        src = wheels or [r]
        return [{k: v for k, v in w.items() if np.ndim(v) == 0 and not isinstance(v, dict)}
                for w in src]
    out = {}
    for idx, t in parts:
        cols = _columns(t)
        n = len(next(iter(cols.values())))
        if idx is not None:
            out.setdefault("wheel", []).append(np.full(n, idx))
        for k, v in cols.items():
            out.setdefault(k, []).append(v)
    return {k: np.concatenate(v) for k, v in out.items()}


class Track:
    """A track described once and used by many runs: the track model (mdof, continuous,
    discrete, finite, a saved fit FILE.json or a measured receptance FILE.csv) and its
    parameters as settings (the CLI's track options: rail, pad_stiffness='583MN/m^2',
    sleeper_spacing='0.6m', fit_den, ...). Pass it as ``track=`` to every function, or make
    a :class:`Model` on it. The settings are checked when the track is created: an unknown
    name or a parameter the track model does not use raises WrsimValueError, as the CLI
    refuses the option."""

    def __init__(self, track="continuous", **params):
        if isinstance(track, Track):
            params, track = dict(track.params, **params), track.track
        if isinstance(track, dict):  # a fit(): its rational H(s)
            s = _track_settings(dict(params, track=track))
            track = s.pop("track")
            params = s
        self.track, self.params = track, dict(params)
        self.description = _Handle(dict(params, track=track)).track_model()

    def __repr__(self):
        return "wrsim.Track(%r%s)" % (self.track, "".join(", %s=%r" % kv
                                                          for kv in self.params.items()))

    def receptance(self, f_Hz, position=None, transfer=None):
        """As :func:`wrsim.receptance` on this track (the point, or transfer=X m)."""
        return receptance(f_Hz, track=self, position=position, transfer=transfer)

    def fit(self, save=None):
        """As :func:`wrsim.fit` on this track: its rational model (and save=FILE.json)."""
        return fit(track=self, save=save)

    def model(self, load_N=None, contact="hertz", **settings):
        """A :class:`Model` of wheels on this track."""
        return Model(self, load_N, contact, **settings)


class Model:
    """A model built once and reused by many runs (the library's wr_model, with its track
    fitted once): a wheel or wheels (wheels, axle_spacing / wheel_positions, loads, moving and
    speed, wheel_modes, suspension_*, bogie_mass), their contacts and a track (a name, a
    FILE, or a :class:`Track`), with the CLI's option names as settings. Its methods run the
    studies; a study's settings (steps_per_period, tol, seed, fs, df, length, ...) given to a
    method keep the model, a model setting given there rebuilds it and stays set.

        m = wrsim.Model(track=wrsim.Track("continuous", pad_stiffness="583MN/m^2"),
                        load="50kN")
        forces = [m.harmonic(f)["max_force_N"] for f in (100, 200, 400)]
    """

    def __init__(self, track="mdof", load_N=None, contact="hertz", **settings):
        self._h = _model(load_N, track, contact, settings)

    # the labels of the results: the settings as the handle holds them now
    contact = property(lambda self: self._h.get("contact"))
    track_name = property(lambda self: self._h.get("track"))
    _dt_given = property(lambda self: self._h.get("dt") is not None)

    def set(self, **settings):
        """Change settings of this model (CLI option names, values with units allowed)."""
        with self._h.lock:
            for k, v in settings.items():
                if v is None:
                    continue
                self._h.set(k, v)

    @property
    def track_model(self):
        """The model's track as the CLI's ``track_model`` (its fit report under ``fit``)."""
        with self._h.lock:
            return self._h.track_model()

    def _periodic(self, amplitude_m, history):
        """harmonic(method='periodic'): the sleeper passing by the periodic solver."""
        if amplitude_m is None or _q("amplitude_m", amplitude_m, "length") != 0.0:
            raise WrsimValueError(_WR_EINVAL, "method periodic has no roughness (the sleepers "
                                  "excite): give amplitude_m=0")
        if history:
            raise WrsimValueError(_WR_EINVAL, "history: method periodic has no time-domain run")
        for name in ("periods", "time-track", "moving-split", "excite", "steps-per-period", "tol",
                     "t-max", "dt"):  # the CLI's list
            if self._h.get(name) is not None:
                raise WrsimValueError(_WR_EINVAL, "--%s sets the time-domain run; --method "
                                      "periodic has none" % name)
        nh = 8  # WR_MODEL_SP_MAX_HARM (wrsim/model.h)
        rows, nw, st, err = np.empty(64 * (4 + nh)), ctypes.c_int(0), np.empty(2), _Error()
        _check(_lib.wr_api_periodic(self._h.p, _dptr(rows), rows.size, ctypes.byref(nw),
                                    _dptr(st), ctypes.byref(err)), err)
        rows = rows[:nw.value * (4 + nh)].reshape(nw.value, 4 + nh)

        def passing(r):
            f = None if math.isnan(r[2]) else float(r[2])
            hh = [] if f is None else [{"f_Hz": (k + 1) * f, "amplitude_N": float(r[4 + k])}
                                      for k in range(int(r[3]))]
            return {"sleeper_passing_Hz": f, "sleeper_passing_harmonics": hh}

        out = {"method": "periodic", "track_model": self.track_name,
               "speed_m_s": _q("speed", self._h.get("speed"), "speed"), "load_N": float(rows[0, 1]),
               "contact": "linearised", "n_wheels": nw.value}
        out.update(passing(rows[0]))
        out["quadrature_points"], out["symmetry_defect"] = int(st[0]), float(st[1])
        out["wheels"] = [dict({"index": j + 1, "position_m": float(r[0]), "load_N": float(r[1])},
                              **passing(r)) for j, r in enumerate(rows)]
        return out

    @_results
    @_locked
    def params(self):
        """As :func:`wrsim.params`, of this model."""
        h, err = self._h, _Error()
        v = np.empty(_lib.wr_api_params_nkeys())
        _check(_lib.wr_api_params(h.p, _dptr(v), ctypes.byref(err)), err)
        raw = {_lib.wr_api_params_key(i).decode(): float(x) for i, x in enumerate(v)}

        def array(name):
            buf, n = np.empty(512), ctypes.c_int(0)
            _check(_lib.wr_api_params_array(h.p, name.encode(), _dptr(buf), buf.size,
                                            ctypes.byref(n), ctypes.byref(err)), err)
            return buf[:n.value].copy()

        out = {k: raw[k] for k in ("load_N", "wheel_mass_kg", "hertz_constant_N_m1.5")}
        out["contact"] = self.contact
        out["dt_s"] = raw["dt_s"]
        out["dt_from"] = "--dt" if self._dt_given else "the paper's step 0.2 s / 20480"
        for k in ("rk4_lambda_max_1_s", "rk4_dt_max_s"):
            out[k] = None if math.isnan(raw[k]) else raw[k]
        out["rk4_stable"] = None if math.isnan(raw["rk4_stable"]) else bool(raw["rk4_stable"])
        out["track"] = self.track_name
        out["track_a"], out["track_b"] = array("track_a"), array("track_b")
        for k in ("u0_m", "K_t_N_m", "track_static_receptance_m_N",
                  "wheel_contact_resonance_Hz"):
            out[k] = raw[k]
        out["poles"] = array("poles").reshape(-1, 2)
        out["track_model"] = h.track_model()
        if not _lib.wr_api_wheels_given(h.p):
            return out
        out["wheel"] = h.model_members()["wheel"]
        out["n_wheels"] = int(raw["n_wheels"])
        out["wheels"] = [{"index": j + 1, "position_m": x, "load_N": w} for j, (x, w)
                         in enumerate(zip(array("positions_m"), array("loads_N")))]
        return out

    @property
    def n_wheels(self):
        n, err = ctypes.c_int(0), _Error()
        with self._h.lock:
            _check(_lib.wr_api_n_wheels(self._h.p, ctypes.byref(n), ctypes.byref(err)), err)
        return n.value

    @_results
    @_locked
    def harmonic(self, freq_Hz=None, amp_scale=1.0, amplitude_m=None, history=False,
                 method="time", **settings):
        """As :func:`wrsim.harmonic` (its keys and history), on this model."""
        h = self._h
        self.set(**settings)
        if method == "periodic":
            return self._periodic(amplitude_m, history)
        if method != "time":
            raise WrsimValueError(_WR_EINVAL, "method = %r: time or periodic" % (method,))
        if freq_Hz is None:
            raise WrsimValueError(_WR_EINVAL, "freq_Hz is required (method time)")
        contact = self.contact
        n = _lib.wr_api_harmonic_nkeys()
        v = np.empty(n)
        err = _Error()
        amp = math.nan
        if amplitude_m is not None:
            amp = _q("amplitude_m", amplitude_m, "length")
            if not (amp >= 0 and math.isfinite(amp)):
                amp = _positive("amplitude_m", amplitude_m, "m")
        _check(_lib.wr_api_harmonic(h.p, _q("freq_Hz", freq_Hz, "freq"), amp, float(amp_scale), _dptr(v),
                                    ctypes.byref(err)), err)
        raw = _harmonic_raw(v, _q("freq_Hz", freq_Hz, "freq"))
        out = {"track_model": h.track_model(), "freq_Hz": raw.pop("freq_Hz"),
               "load_N": raw.pop("load_N"), "contact": contact}
        raw.pop("position_m")

        def wheel(j):
            _check(_lib.wr_api_harmonic_wheel(h.p, j, _dptr(v), ctypes.byref(err)), err)
            return _wheel_of(_harmonic_raw(v, out["freq_Hz"]), j, out,
                             ("freq_Hz", "n_wheels", "steps_per_period", "converged"))

        return _finish(h, out, raw, history, wheel)

    @_results
    @_locked
    def sweep(self, fmin_Hz=50.0, fmax_Hz=5000.0, per_octave=3, amp_scale=1.0, **settings):
        """As :func:`wrsim.sweep`, on this model."""
        h = self._h
        self.set(**settings)
        nc = _lib.wr_api_sweep_ncols()
        nw, nr, err = ctypes.c_int(0), ctypes.c_int(0), _Error()
        _check(_lib.wr_api_n_wheels(h.p, ctypes.byref(nw), ctypes.byref(err)), err)
        buf = np.empty(512 * nw.value * nc)
        _check(_lib.wr_api_sweep(h.p, _q("fmin_Hz", fmin_Hz, "freq"), _q("fmax_Hz", fmax_Hz, "freq"),
                                 int(per_octave),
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

    @_results
    @_locked
    def flat(self, speed_m_s, history=False, **settings):
        """As :func:`wrsim.flat` (the flat: length, rounded, depth, wheel_radius, tail), on this model."""
        if "rounded" in settings:
            settings["rounded"] = int(bool(settings["rounded"]))
        h = self._h
        self.set(**settings)
        contact = self.contact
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
            return _wheel_of(raw_of(v), j, out, ("n_wheels", "speed_m_s", "dt_s"))

        return _finish(h, out, raw, history, wheel)

    @_results
    @_locked
    def random(self, spectrum=None, seed=None, realisations=None, speed_m_s=None, **settings):
        """As :func:`wrsim.random`, on this model. seed and realisations given here stay set
        on the model (a later roughness_file run on it refuses them, as the CLI refuses --seed
        with --roughness-file: use a new model)."""
        from ._rough import file_result, from_file
        h = self._h
        self.set(**settings)
        measured = from_file(h)  # roughness_file: a measured record, no seed
        per_wheel = h.get("rail-spectrum") or h.get("wheel-spectrum")
        if spectrum is None and not measured and not per_wheel:
            spectrum = "corrugated"
        self.set(seed=seed, realisations=realisations)  # only what is given (a file refuses)
        realisations = int(h.get("realisations") or 1)
        # maxb: room for WR_MAX_BANDS (wrsim/bands.h), the most bands a random result holds
        nk, nc, maxb = _lib.wr_api_random_nkeys(), _lib.wr_api_random_ncols(), 64
        v = np.empty(nk)
        b = np.empty((maxb, nc))
        nb = ctypes.c_int(0)
        err = _Error()
        speed = math.nan if speed_m_s is None else _q("speed_m_s", speed_m_s, "speed")
        spec = None if spectrum is None else _text("spectrum", spectrum)
        _check(_lib.wr_api_random(h.p, spec, speed, _dptr(v), _dptr(b), maxb, ctypes.byref(nb),
                                  ctypes.byref(err)), err)
        if measured:  # a record's seed is NaN (None below)
            v[[_lib.wr_api_random_key(i) for i in range(nk)].index(b"seed")] = 0.0
        raw = _random_raw(h, v, b, nb.value, nk, nc, realisations)
        out = {"track_model": h.track_model(),
               "roughness": spectrum or h.get("wheel-spectrum") or h.get("rail-spectrum")}
        nw = int(raw.pop("n_wheels"))
        for k in ("position_m", "delay_s", "loss_of_contact_fraction",
                  "max_dynamic_force_N") + _SLEEPER_KEYS:
            raw.pop(k)
        out.update(raw)
        if measured:
            return file_result(h, out)
        if not _lib.wr_api_wheels_given(h.p):
            return out
        out.update(h.model_members())
        out["n_wheels"] = nw
        wheels = []
        for j in range(nw):
            _check(_lib.wr_api_random_wheel(h.p, j, _dptr(v), _dptr(b), maxb, ctypes.byref(nb),
                                            ctypes.byref(err)), err)
            w = _random_raw(h, v, b, nb.value, nk, nc, realisations)
            f, hh = _sleeper(w, None)
            d = {"index": j + 1, "position_m": w.pop("position_m"), "load_N": w.pop("load_N"),
                 "roughness_delay_s": w.pop("delay_s")}
            for k in _RUN_KEYS:  # the run's, at the top level only (as the CLI)
                w.pop(k)
            w["bands"] = {k: x for k, x in w["bands"].items()  # the CLI's per-wheel rows
                          if k != "f_centre_Hz" and not k.endswith("_spread")}
            d.update({k: None if isinstance(x, float) and math.isnan(x) else x
                      for k, x in w.items()})
            if f is not None:
                d["sleeper_passing_Hz"], d["sleeper_passing_harmonics"] = f, hh
            if j == 0 and f is not None:
                out["sleeper_passing_Hz"], out["sleeper_passing_harmonics"] = f, hh
            wheels.append(d)
        out["wheels"] = wheels
        return out


@_results
def harmonic(freq_Hz=None, load_N=None, amp_scale=1.0, contact="hertz", track="mdof",
             amplitude_m=None, history=False, method="time", **params):
    """One harmonic roughness case run to periodic steady state (TM 852 section 3).

    Roughness r = R sin(2 pi f t), R = amplitude_m or the Fig. 4 amplitude
    10 um (1000 Hz / f) x amp_scale. params: any model or harmonic setting (wheel_mass_kg,
    hertz_constant, dt_s, pad_stiffness, steps_per_period, tol, t_max_s, ...) and the wheel
    settings of the CLI (wheels, axle_spacing or wheel_positions, loads, excite, moving with
    speed, wheel_modes (a CSV path, or an array of rows f_Hz, modal_mass_kg, damping_ratio),
    suspension_stiffness, suspension_damping, bogie_mass,
    time_track, integrator).
    Returns a dict with the keys of ``wrsim harmonic --json`` (``track_model``: the track's
    description, a dict as the CLI prints it); with wheel settings also ``n_wheels`` and
    ``wheels``: one dict per wheel (index, position_m, load_N, forces, eq. (1), harmonics and,
    rolling, sleeper_passing_Hz and sleeper_passing_harmonics), wheel 1's also at the top level.
    history=True adds ``history``: t_s and roughness_m, wheel_m, rail_m, deflection_m, force_N
    over the last ``periods`` periods (default 2), numpy arrays ((N, n) with wheel settings),
    the CLI's ``--out`` history. method="periodic" (moving=True, speed, amplitude_m=0, the
    discrete track, rigid wheels): the steady sleeper passing by the periodic solver instead,
    as ``--method periodic --json`` (its keys; freq_Hz not needed); moving_split='B'|'C'|
    'SQRT' chooses the split of the fitted moving track of one wheel (``--moving-split``).
    """
    return Model(track, load_N, contact, **params).harmonic(freq_Hz, amp_scale, amplitude_m,
                                                            history, method)

@_results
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
    return Model(track, load_N, **params).sweep(fmin_Hz, fmax_Hz, per_octave, amp_scale)

@_results
def flat(speed_m_s, load_N=None, contact="hertz", track="mdof", history=False, **params):
    """One passage of a wheel flat at speed_m_s, as ``wrsim flat --speed V --json``. The flat:
    length (m, default 0.05), rounded (bool), depth (m, rounded only), wheel_radius (m,
    default 0.46), tail (s after the flat centre, default 0.05); params: model and wheel
    settings. Returns the keys of the CLI's JSON (speed_m_s, depth_m, critical_speed_m_s,
    max_force_N, max_force_over_load, t_max_force_s, min_force_N, loss_of_contact_s,
    separations, dt_s); with wheel settings ``n_wheels`` and ``wheels``; history=True adds
    the passage's ``history`` (as harmonic's).
    """
    return Model(track, load_N, contact, **params).flat(speed_m_s, history)

@_results
def fit(track="continuous", save=None, method=None, num=None, den=None, fmin_Hz=None,
        fmax_Hz=None, points=None, **track_params):
    """The rational model H(s) of a track, as the simulating commands fit it on load (the
    exact continuous, discrete or finite track, or a measured receptance FILE.csv; the track
    parameters as settings). method, num, den, fmin_Hz, fmax_Hz, points: the fit's method and
    orders, band and points (``wrsim fit --method .. --points``; the other functions call them
    fit_method .. fit_points, as their commands do). Returns the track's description (the
    CLI's ``track_model``; its ``fit``: method, orders, band, points, rms_error_dB and
    max_error_dB, poles held) and H(s) as a and b. The result is itself usable as ``track=``
    (its H(s), a and b, as track="mdof" with track_a / track_b: the same numbers as the
    fitted track). save: a path to write the model to (wrsim-tf
    JSON, written atomically), usable as ``track=save`` by every function and ``--track`` by
    the CLI.
    """
    # wrsim fit --method .. --points: the fit settings of the other commands (--fit-method ..)
    fit_options = {"fit_method": method, "fit_num": num, "fit_den": den, "fit_fmin": fmin_Hz,
                   "fit_fmax": fmax_Hz, "fit_points": points}
    track_params.update({k: v for k, v in fit_options.items() if v is not None})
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


@_results
def contact(loads_N=(25e3, 50e3), umax_m=150e-6, points=301, hertz_constant=None, load_N=None):
    """The Hertz law and its tangents (TM 852 Fig. 9), as ``wrsim contact``: a dict of numpy
    arrays deflection_m (0 .. umax_m), force_hertz_N, and per load W force_lin_<W>N_N (the
    tangent W + K_t (u - u0)) and ratio_nl_lin_<W>N (Hertz / tangent; NaN where the tangent
    force is <= 0, where the CLI leaves the cell empty). hertz_constant: C_H in N/m^1.5
    (None: Table 1's); load_N: a single load (replaces loads_N, as ``--load``)."""
    if load_N is not None:
        loads_N = (load_N,)
    n = int(points)
    if n < 2:
        raise WrsimValueError(_WR_EINVAL, "points = %r: at least 2" % points)
    u = _positive("umax_m", umax_m, "m") * np.arange(n) / (n - 1)
    h = _Handle({} if hertz_constant is None else {"hertz_constant": hertz_constant})
    err = _Error()
    fh = np.empty(n)
    _check(_lib.wr_api_contact(h.p, 0.0, n, _dptr(u), _dptr(fh), None, ctypes.byref(err)), err)
    out = {"deflection_m": u, "force_hertz_N": fh}
    for W in (loads_N if isinstance(loads_N, (list, tuple, np.ndarray)) else [loads_N]):
        fl = np.empty(n)
        W = _positive("load_N", W, "N")
        _check(_lib.wr_api_contact(h.p, W, n, _dptr(u), None, _dptr(fl), ctypes.byref(err)), err)
        key = "%gN" % W
        out["force_lin_%s_N" % key] = fl
        with np.errstate(divide="ignore", invalid="ignore"):
            out["ratio_nl_lin_%s" % key] = np.where(fl > 0, fh / fl, np.nan)
    return out


@_unit_names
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
        rc = _lib.wr_api_receptance_transfer(h.p, _q("transfer", transfer, "length"), f.size, _dptr(f), _dptr(out),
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
# the keys of a random run that the CLI gives once, not per wheel
_RUN_KEYS = ("n_wheels", "seed", "realisations", "periodic", "transient_converged",
             "transient_periods", "mean_force_lin_N", "dt_s", "analysed_s", "transient_s",
             "reconstructed_tm852_spectrum", "speed_m_s")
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


@_results
def random(load_N=None, spectrum=None, seed=None, realisations=None, speed_m_s=None,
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
    wheel 1's also at the top level. seed and realisations: default 1 (a spectrum).

    A measured roughness series instead of a spectrum (``wrsim random --roughness-file``):
    roughness_file (t_s or t_ms, or x_m or x_mm at speed_m_s, then roughness_m, _mm or _um),
    resample (True: a non-uniform record interpolated onto its mean interval, else refused
    naming its line), period (s: the record is periodic, analysed in whole periods),
    transient and welch_segment (s: a non-periodic record's discarded time and Hann segment,
    default 0.2 s), duration_s (whole periods, or the record length simulated); one wheel.
    The result adds roughness_sampled ("time" or "distance"; speed_m_s None for a time
    record), roughness_resampled and roughness_max_interval_deviation (resampled),
    welch_segments (non-periodic), seed None. contact_filter: "none" or "hertz" (a
    synthesised spectrum averaged over the Hertz contact patch at the load and speed, as
    ``--contact-filter``). Refused as the CLI refuses (WrsimValueError naming the setting): a
    file with spectrum, seed, fs_Hz, df_Hz, realisations, contact_filter or wheel settings,
    tol_dB or max_transient_periods without period, transient or welch_segment with period
    or with a spectrum, period without a file.
    """
    return Model(track, load_N, **params).random(spectrum, seed, realisations, speed_m_s)

@_results
def params(load_N=None, contact="hertz", track="mdof", **settings):
    """The parameters every study would use and their derived quantities, as ``wrsim params
    --json``: load_N, wheel_mass_kg, hertz_constant_N_m1.5, contact, dt_s and dt_from, RK4's
    limit on the model (rk4_lambda_max_1_s, rk4_dt_max_s, rk4_stable), track, H(s) of the
    one-wheel track (track_a, track_b, its poles as an (n, 2) array of re, im in 1/s),
    u0_m, K_t_N_m, track_static_receptance_m_N, wheel_contact_resonance_Hz and
    track_model; with wheel settings also wheel (mass, modes, suspension, bogie), n_wheels
    and wheels (index, position_m, load_N)."""
    return Model(track, load_N, contact, **settings).params()

@_unit_names
def roughness(spectrum=None, duration_s=None, fs_Hz=None, seed=None, speed_m_s=None,
              df_Hz=None, low_mode=None, fmin_Hz=None, fmax_Hz=None, bands=False,
              analyse=None, lambda_min=None, lambda_max=None, average=None, format=None,
              resample=None, save=None):
    """``wrsim roughness``, in three modes by the result's shape.

    The series (default): r(i/fs) in m, a numpy array (TM 852 4.1; model.md 8.2): the
    spectrum (a built-in name, a spectrum CSV or A+B; speed_m_s maps wavelength-domain
    spectra, None: the file's) in the nominal 1/3-octave bands fmin_Hz..fmax_Hz (default
    50..5000), random phases from MT19937(seed) (default 1), one period 1/df_Hz (default 5 Hz)
    at fs_Hz (default 204800) repeated to duration_s (None: one period; at most 5e7 samples),
    lines below 50 Hz kept, zeroed or redistributed (low_mode 'keep', 'zero',
    'redistribute').

    bands=True (``--bands``): the band spectrum used, a result with spectrum (its name),
    speed_m_s, reconstructed_tm852_spectrum, rms_250Hz_up_m and rms_all_bands_m (r.m.s. over
    the bands >= 250 Hz and over all, m), bands_extrapolated (the FILE.meta.json keys) and
    bands: numpy arrays f_Hz and level_dB_re_1um (dB re 1 um).

    analyse=PROFILE.csv (``--analyse``): the 1/3-octave wavelength spectrum of a measured
    profile (x_m or x_mm, then one column per line NAME_m, _mm or _um), a result with the
    keys of ``--json`` (file, lines, samples, dx_m, length_m, resampled,
    max_interval_deviation, average, line_names, line_rms_um, spike_removal) and bands: numpy
    arrays lambda_mm (nominal), lambda_centre_mm, level_dB_re_1um and lines_dB_re_1um, shape
    (bands, lines). lambda_min, lambda_max (m; default 0.8 mm, 2 m), average ('energy' or
    'level'), resample (True: a non-uniform record interpolated), save=FILE.csv: the
    averaged spectrum written (atomically) as format 'spectrum' (what spectrum=FILE.csv
    reads, the default) or 'cnossos' (a CNOSSOS-EU row: what emission's rail roughness
    reads). The options of one mode given in the other are refused, as the CLI refuses them.
    """
    from ._rough import roughness as run
    return run(dict(spectrum=spectrum, duration_s=duration_s, fs_Hz=fs_Hz, seed=seed,
                    speed_m_s=speed_m_s, df_Hz=df_Hz, low_mode=low_mode, fmin_Hz=fmin_Hz,
                    fmax_Hz=fmax_Hz, bands=bands, analyse=analyse, lambda_min=lambda_min,
                    lambda_max=lambda_max, average=average, format=format, resample=resample,
                    save=save))


# The studies of the noise module and the threshold (python/wrsim/_impact.py, _noise.py) and
# the plot helpers (python/wrsim/plot.py; matplotlib is optional, imported on first use).
from ._impact import impact, threshold  # noqa: E402
from ._noise import emission, study  # noqa: E402
from . import plot  # noqa: E402

impact, threshold, emission, study = (_results(f) for f in (impact, threshold, emission, study))

__all__ += ["impact", "threshold", "emission", "study", "plot"]

from ._rough import decay  # noqa: E402
decay = _results(decay)
__all__ += ["decay"]


def _cli_options_only(cmd, f):
    """f refusing a keyword that is neither its own parameter nor an option of `wrsim cmd`
    (python/wrsim/_options.py), as the CLI refuses an unknown option: a setting another
    command takes (flat's length given to sweep, a roughness file to harmonic) would else be
    set on the handle and silently unused."""
    import functools
    import inspect
    from ._options import OPTIONS
    own = set(inspect.signature(f).parameters)
    own_bare = {_UNIT.sub("", p): p for p in own}
    allowed = (OPTIONS[cmd] | _PYTHON_EXTRAS.get(cmd, frozenset())) - set(_CLI_ONLY)

    @functools.wraps(f)
    def g(*args, **kw):
        for k in list(kw):
            name = _UNIT.sub("", k).replace("_", "-")
            target = own_bare.get(_UNIT.sub("", k))
            if k in own:
                continue
            if target is not None:  # its own parameter, with or without its unit
                if kw.get(target) is not None:
                    raise WrsimValueError(_WR_EINVAL, "%s = %r and %s = %r both set --%s: give "
                                          "one" % (k, kw[k], target, kw[target], name))
                kw[target] = kw.pop(k)
                continue
            if name in _CLI_ONLY:
                raise WrsimValueError(_WR_EINVAL, "%s: --%s is the CLI's: %s" % (k, name,
                                                                             _CLI_ONLY[name]))
            if name in allowed or k.replace("_", "-") in allowed:
                continue
            raise WrsimValueError(_WR_EINVAL, "%s: wrsim %s has no option --%s (see wrsim %s "
                                  "--help)" % (k, cmd, name, cmd))
        return f(*args, **kw)
    return g


_OUTPUT = "here the result is returned (Result.to_dict(), to_frame(), wrsim.plot)"
_CLI_ONLY = {"json": _OUTPUT, "out": _OUTPUT, "plot": _OUTPUT, "help": "help(wrsim.<function>)",
             "case": "give the case's settings as keywords (**case)",
             "speeds": "one speed per call (a loop, or run_many)"}
# settings a function takes beyond its command's options (documented in its docstring)
_PYTHON_EXTRAS = {"study": frozenset(("tol-dB", "max-transient-periods"))}


for _cmd, _name in (("harmonic", "harmonic"), ("sweep", "sweep"), ("flat", "flat"),
                    ("random", "random"), ("params", "params"), ("fit", "fit"),
                    ("receptance", "receptance"), ("roughness", "roughness"),
                    ("contact", "contact"), ("impact", "impact"), ("threshold", "threshold"),
                    ("emission", "emission"), ("study", "study"), ("decay", "decay")):
    globals()[_name] = _cli_options_only(_cmd, globals()[_name])
del _cmd, _name
