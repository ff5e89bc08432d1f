"""Plots of wrsim results with matplotlib (optional: imported on first use, never by
``import wrsim``; Debian python3-matplotlib, or pip's matplotlib).

Each helper takes the result the package's functions return (the dicts documented in
``wrsim``; the CLI's ``--json`` output, read with ``json.load``, works too), draws on ``ax``
(a new figure when None) and returns the matplotlib Axes, so the figure can be restyled,
annotated and saved (``ax.figure.savefig("f.png")``). No backend is chosen here.

- :func:`bands` -- a :func:`wrsim.random` result's 1/3-octave band contact force spectra,
  non-linear (Hertz) vs linearised vs eq. (1), force level in dB re 1 N, with the spread of
  the realisations (p05..p95) shaded; several wheels: one line set per wheel or ``wheel=``.
- :func:`history` -- a time history (``harmonic(..., history=True)``,
  ``flat(..., history=True)``): contact force in kN, loss of contact (force = 0) shaded, the
  static load line.
- :func:`receptance` -- receptance magnitude (dB re 1 m/N, or m/N on a log axis) and phase
  (degrees) on two axes, of one or several curves; returns the pair of axes.
- :func:`emission` -- sound power level per source per 1/3-octave band (dB re 1 pW) of an
  emission result, the A-weighted totals in the legend; the non-linear corrected vs linear
  rolling noise when the result has both.
- :func:`sweep` -- a :func:`wrsim.sweep` result: maximum dynamic force (kN) of the
  non-linear, linearised and eq. (1) models over roughness frequency (TM 852 Fig. 5), or
  their ratios (``kind="ratio"``).
- :func:`loss_of_contact_intervals` -- the (start, end) times (s) of the force = 0 runs of a
  history, the spans :func:`history` shades.

Frequencies are the bands' nominal centres (``f_Hz``) on a log axis.
"""
import math

import numpy as np

__all__ = ["bands", "history", "receptance", "emission", "sweep",
           "loss_of_contact_intervals"]

BAND_AXIS = "1/3-octave band centre frequency (Hz)"
FORCE_LEVEL = "force level (dB re 1 N)"
SOUND_POWER = "sound power level (dB re 1 pW)"
RECEPTANCE_DB = "receptance magnitude (dB re 1 m/N)"
RECEPTANCE_M_N = "receptance magnitude (m/N)"


def _pyplot():
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:  # matplotlib is optional: only the plots need it
        raise ImportError("wrsim.plot needs matplotlib, which is not installed (Debian: "
                          "apt install python3-matplotlib; elsewhere: pip install matplotlib)"
                          ) from e
    return plt


def _axes(ax, **subplots):
    """ax, or a new figure's axes; and whether this call created them."""
    if ax is not None:
        return ax, False
    plt = _pyplot()
    _, ax = plt.subplots(**subplots)
    return ax, True


def _plain(result):
    """A result object (with to_dict()) as its dict; a dict as is."""
    if not isinstance(result, (dict, list, tuple)) and hasattr(result, "to_dict"):
        return result.to_dict()
    return result


def _columns(rows):
    """Band values as a dict of float arrays: from a dict of arrays (the package's form) or a
    list of one dict per band (the CLI's --json form). Nested dicts (the spreads: mean, min,
    max, p05, p95) become dicts of arrays; None (JSON null) becomes NaN."""
    if isinstance(rows, dict):
        out = {}
        for k, v in rows.items():
            if isinstance(v, dict):
                out[k] = {s: np.asarray(x, dtype=float) for s, x in v.items()}
            else:
                out[k] = np.asarray(v, dtype=float) if not isinstance(v, str) else v
        return out
    rows = list(rows)
    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    out = {}
    for k in keys:
        vals = [r.get(k) for r in rows]
        if any(isinstance(v, dict) for v in vals):
            stats = []
            for v in vals:
                stats += [s for s in (v or {}) if s not in stats]
            out[k] = {s: np.array([(v or {}).get(s) for v in vals], dtype=float)
                      for s in stats}
        else:
            out[k] = np.array(vals, dtype=float)
    return out


def _wheel_results(result, wheel):
    """[(label suffix, result of one wheel)] for wheel = None (every wheel), an index (0:
    wheel 1) or a sequence of indices."""
    wheels = result.get("wheels") if isinstance(result, dict) else None
    if not wheels:
        if wheel not in (None, 0) and list(np.atleast_1d(wheel)) != [0]:
            raise ValueError("wheel=%r: the result is of one wheel (index 0)" % (wheel,))
        return [("", result)]
    idx = range(len(wheels)) if wheel is None else np.atleast_1d(wheel).tolist()
    out = []
    for j in idx:
        if not 0 <= int(j) < len(wheels):
            raise ValueError("wheel=%r: the result has wheels 0..%d (0: wheel 1)"
                             % (j, len(wheels) - 1))
        w = wheels[int(j)]
        out.append((", wheel %d" % w.get("index", int(j) + 1), w))
    return out


def _log_band_axis(ax, xlabel=BAND_AXIS):
    ax.set_xscale("log")
    ax.set_xlabel(xlabel)
    ax.grid(True, which="both", alpha=0.3)


_BAND_CURVES = {"nl": ("level_nl_dB_re_1N", "non-linear (Hertz)", "-"),
                "lin": ("level_lin_dB_re_1N", "linearised", "--"),
                "eq1": ("level_eq1_dB_re_1N", "eq. (1)", ":")}


def bands(result, ax=None, wheel=None, curves=("nl", "lin", "eq1"), spread=True):
    """The 1/3-octave band contact force spectra of a :func:`wrsim.random` result (or its
    ``bands``, or the CLI's ``wrsim random --json``): force level (dB re 1 N) of the
    non-linear (Hertz, solid), linearised (dashed) and eq. (1) (dotted) models over the
    band's nominal centre frequency (log axis).

    curves: which of "nl", "lin", "eq1" to draw. spread: with several realisations, shade the
    p05..p95 band of the non-linear and linearised levels (the lines are the result's
    levels). A result with several wheels (``wheels``): wheel=None draws every wheel (one
    colour per wheel), wheel=j (0: wheel 1) or a list of indices the chosen ones.
    Returns the Axes.
    """
    result = _plain(result)
    if isinstance(result, dict) and "bands" not in result and "level_nl_dB_re_1N" in result:
        result = {"bands": result}  # the bands dict itself
    if not isinstance(result, dict) or "bands" not in result:
        raise ValueError("bands(): expected a wrsim.random() result (a dict with 'bands')")
    for c in curves:
        if c not in _BAND_CURVES:
            raise ValueError("curves: %r is not one of nl, lin, eq1" % (c,))
    ax, new = _axes(ax)
    sel = _wheel_results(result, wheel)
    for i, (suffix, r) in enumerate(sel):
        b = _columns(r["bands"])
        f = b["f_Hz"]
        colours = {} if len(sel) > 1 else {"nl": "C0", "lin": "C1", "eq1": "C2"}
        colour = "C%d" % i if len(sel) > 1 else None
        for c in curves:
            key, name, style = _BAND_CURVES[c]
            line, = ax.plot(f, b[key], linestyle=style, marker="o" if c == "nl" else None,
                            markersize=3, color=colour or colours[c], label=name + suffix,
                            gid="level_%s%s" % (c, suffix.replace(", wheel ", "_")))
            sp = b.get(key + "_spread")
            if spread and c != "eq1" and isinstance(sp, dict) and "p05" in sp and \
                    r.get("realisations", 2) > 1:
                ax.fill_between(f, sp["p05"], sp["p95"], color=line.get_color(),
                                alpha=0.15 if c == "nl" else 0.1, linewidth=0,
                                label="%s p05..p95%s" % (
                                    name + suffix, " of %d realisations" % r["realisations"]
                                    if isinstance(r.get("realisations"), int) else ""),
                                gid="spread_%s%s" % (c, suffix.replace(", wheel ", "_")))
    _log_band_axis(ax)
    ax.set_ylabel(FORCE_LEVEL)
    ax.legend(fontsize="small")
    if new:
        load = result.get("load_N")
        ax.set_title("contact force spectra%s%s" % (
            ", %s" % result["roughness"] if result.get("roughness") else "",
            ", %.4g kN" % (load / 1e3) if isinstance(load, (int, float)) else ""))
    return ax


def loss_of_contact_intervals(t_s, force_N):
    """The (start, end) times (s) of each run of samples with no contact force
    (force_N <= 0), as an array of shape (k, 2). Each sample stands for the interval half-way
    to its neighbours, so the durations add up to (number of force = 0 samples) x dt, the
    loss-of-contact time the studies report."""
    t = np.asarray(t_s, dtype=float)
    off = np.asarray(force_N, dtype=float) <= 0
    if t.ndim != 1 or off.shape != t.shape:
        raise ValueError("t_s and force_N: one 1-D array each, of one length")
    if not off.any():
        return np.empty((0, 2))
    if t.size == 1:
        return np.array([[t[0], t[0]]])
    edges = np.concatenate(([t[0] - (t[1] - t[0]) / 2], (t[1:] + t[:-1]) / 2,
                            [t[-1] + (t[-1] - t[-2]) / 2]))
    d = np.diff(np.concatenate(([0], off.astype(np.int8), [0])))
    starts, ends = np.flatnonzero(d == 1), np.flatnonzero(d == -1)  # run [s, e)
    return np.column_stack((edges[starts], edges[ends]))


def _static_load(result, hist, j, n_wheels):
    if isinstance(result, dict):
        wheels = result.get("wheels")
        if wheels and j < len(wheels) and wheels[j].get("load_N") is not None:
            return float(wheels[j]["load_N"])
        if result.get("load_N") is not None and (n_wheels == 1 or j == 0):
            return float(result["load_N"])
        if "critical_speed_m_s" in result:  # a flat passage starts at static equilibrium
            f = np.asarray(hist["force_N"], dtype=float)
            return float((f if f.ndim == 1 else f[j])[0])
    return None


def history(result, ax=None, wheel=0, load_N=None, shade=True):
    """The contact force time history of ``harmonic(..., history=True)`` or
    ``flat(..., history=True)`` (the result, or its ``history`` dict: t_s, force_N, ... of
    shape (n,), or (N, n) with wheel settings): force (kN) over time (s), the intervals of
    loss of contact (force = 0, :func:`loss_of_contact_intervals`) shaded and the static load
    W as a dashed line.

    wheel: the wheel's index (0: wheel 1) in a several-wheel history, a list of indices, or
    None for every wheel. load_N: the static load line (default: the result's load_N or the
    wheel's; a flat() result, which does not report it, starts at static equilibrium: its
    first force sample; no line when unknown). Returns the Axes.
    """
    result = _plain(result)
    hist = result.get("history", result) if isinstance(result, dict) else None
    if not isinstance(hist, dict) or "t_s" not in hist or "force_N" not in hist:
        raise ValueError("history(): expected a result of harmonic(..., history=True) or "
                         "flat(..., history=True), or its 'history' dict (t_s, force_N)")
    t = np.asarray(hist["t_s"], dtype=float)
    force = np.asarray(hist["force_N"], dtype=float)
    rows = force[None, :] if force.ndim == 1 else force
    n_wheels = rows.shape[0]
    idx = list(range(n_wheels)) if wheel is None else np.atleast_1d(wheel).tolist()
    for j in idx:
        if not 0 <= int(j) < n_wheels:
            raise ValueError("wheel=%r: the history has wheels 0..%d (0: wheel 1)"
                             % (j, n_wheels - 1))
    loads = np.atleast_1d(load_N).tolist() if load_N is not None else None
    if loads is not None and len(loads) not in (1, len(idx)):
        raise ValueError("load_N: one load, or one per wheel drawn")
    ax, new = _axes(ax, figsize=(9, 4.5))
    many = n_wheels > 1
    for i, j in enumerate(idx):
        j = int(j)
        suffix = ", wheel %d" % (j + 1) if many else ""
        tag = "_%d" % (j + 1) if many else ""
        line, = ax.plot(t, rows[j] / 1e3, color="C%d" % i, label="contact force" + suffix,
                        gid="force" + tag)
        if shade:
            for k, (a, b) in enumerate(loss_of_contact_intervals(t, rows[j])):
                ax.axvspan(a, b, color=line.get_color(), alpha=0.2, linewidth=0,
                           label="loss of contact" + suffix if k == 0 else None,
                           gid="loss_of_contact" + tag)
        W = (loads[i] if len(loads) > 1 else loads[0]) if loads is not None else \
            _static_load(result, hist, j, n_wheels)
        if W is not None and math.isfinite(W):
            ax.axhline(W / 1e3, color=line.get_color(), linestyle="--", linewidth=1,
                       label="static load%s: W = %.4g kN" % (suffix, W / 1e3),
                       gid="static_load" + tag)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("contact force (kN)")
    ax.set_ylim(bottom=min(0.0, ax.get_ylim()[0]))
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    if new and isinstance(result, dict):
        if "freq_Hz" in result:
            ax.set_title("contact force, %.4g Hz roughness" % result["freq_Hz"])
        elif "speed_m_s" in result:
            ax.set_title("contact force over a wheel flat, %.4g km/h"
                         % (3.6 * result["speed_m_s"]))
    return ax


def receptance(f_Hz, alpha, ax=None, label=None, db=True):
    """Receptance magnitude and phase on two axes (magnitude above, phase below, a shared
    log frequency axis) of :func:`wrsim.receptance` values (m/N, complex).

    alpha: one curve (shape (n,)), several (shape (k, n), or a list of arrays); f_Hz: their
    frequencies (one array for all, or a list of one per curve). label: a name or one per
    curve. db=True: magnitude 20 log10 |alpha| in dB re 1 m/N; False: |alpha| in m/N on a
    log axis. Phase: angle(alpha) in degrees (-180..180; e^{+i omega t}). ax: None (a new
    figure) or an (ax_magnitude, ax_phase) pair to add curves to. Returns
    (ax_magnitude, ax_phase).
    """
    if (isinstance(alpha, (list, tuple)) and len(alpha) and
            all(np.ndim(a) == 1 for a in alpha)) or np.ndim(alpha) == 2:
        curves = [np.atleast_1d(np.asarray(a, dtype=complex)) for a in alpha]
    else:
        curves = [np.atleast_1d(np.asarray(alpha, dtype=complex))]
    if isinstance(f_Hz, (list, tuple)) and len(f_Hz) == len(curves) and \
            all(np.ndim(f) == 1 for f in f_Hz):
        freqs = [np.asarray(f, dtype=float) for f in f_Hz]
    else:
        freqs = [np.atleast_1d(np.asarray(f_Hz, dtype=float))] * len(curves)
    labels = [label] * len(curves) if label is None or isinstance(label, str) else list(label)
    if len(labels) != len(curves):
        raise ValueError("label: one name, or one per curve (%d)" % len(curves))
    if len(curves) > 1 and isinstance(label, str):
        labels = ["%s %d" % (label, k + 1) for k in range(len(curves))]
    for f, a in zip(freqs, curves):
        if f.shape != a.shape:
            raise ValueError("f_Hz and alpha: %d frequencies for %d values"
                             % (f.size, a.size))
    if ax is None:
        plt = _pyplot()
        fig, (am, ap) = plt.subplots(2, 1, sharex=True, figsize=(8, 6.5),
                                     gridspec_kw={"height_ratios": (2, 1)})
    else:
        am, ap = ax
    for k, (f, a, lab) in enumerate(zip(freqs, curves, labels)):
        mag = np.abs(a)
        with np.errstate(divide="ignore"):
            y = 20 * np.log10(mag) if db else mag
        line, = am.plot(f, y, label=lab, gid="magnitude")
        ap.plot(f, np.degrees(np.angle(a)), color=line.get_color(), label=lab, gid="phase")
    for a in (am, ap):
        a.set_xscale("log")
        a.grid(True, which="both", alpha=0.3)
    if not db:
        am.set_yscale("log")
    am.set_ylabel(RECEPTANCE_DB if db else RECEPTANCE_M_N)
    ap.set_ylabel("phase (degrees)")
    ap.set_xlabel("frequency (Hz)")
    ap.set_ylim(-180, 180)
    ap.set_yticks([-180, -90, 0, 90, 180])
    if any(lab is not None for lab in labels):
        am.legend(fontsize="small")
    return am, ap


# (key stem, legend name, style): the sources of `wrsim emission`, in its plot's order
_SOURCES = [("lw_track", "track (rail, sleepers)", dict(marker="o", markersize=3)),
            ("lw_vehicle", "vehicle (wheels)", dict(marker="s", markersize=3)),
            ("lw_superstructure", "superstructure", dict(marker="^", markersize=3)),
            ("lw_bridge", "bridge", dict(marker="D", markersize=3)),
            ("lw_rolling", "rolling", dict(linewidth=2.5, color="k")),
            ("lw_rolling_linear", "rolling, linear", dict(linestyle="--", color="C3"))]


def emission(result, ax=None, sources=None, spread=True):
    """Sound power level (dB re 1 pW) per source per 1/3-octave band of an emission result
    (``wrsim.emission()``, or ``wrsim emission --json`` read with json.load): track,
    vehicle, superstructure and bridge when present, and the rolling noise total; with the
    non-linear correction (``--nonlinear``) the corrected rolling noise (solid) against the
    linear one (dashed), the correction's p05..p95 over the realisations shaded. The
    legend gives each source's A-weighted total (the result's lw_*_dBA_re_1pW).

    result["bands"]: a dict of arrays keyed by the JSON band keys (f_Hz,
    lw_track_dB_re_1pW, ...) or a list of one dict per band; a bare bands dict or list is
    taken too. sources: the key stems to draw (e.g. ["lw_rolling", "lw_rolling_linear"];
    default every source present; "lw_per_metre" (dB re 1 pW/m) only when asked).
    Returns the Axes.
    """
    result = _plain(result)
    if isinstance(result, (list, tuple)) or (isinstance(result, dict) and "bands" not in result
                                             and "f_Hz" in result):
        result = {"bands": result}
    if not isinstance(result, dict) or "bands" not in result:
        raise ValueError("emission(): expected an emission result (a dict with 'bands')")
    b = _columns(result["bands"])
    if "f_Hz" not in b:
        raise ValueError("emission(): the bands have no f_Hz")
    f = b["f_Hz"]
    nl = "lw_rolling_linear_dB_re_1pW" in b
    styles = {k: (name, st) for k, name, st in _SOURCES}
    styles["lw_per_metre"] = ("per metre", dict(linestyle="-.", color="C5"))
    if sources is None:
        sources = [k for k, _, _ in _SOURCES if k + "_dB_re_1pW" in b]
    ax, new = _axes(ax, figsize=(8, 5))
    for k in sources:
        ref = "1pW_m" if k == "lw_per_metre" else "1pW"
        key = "%s_dB_re_%s" % (k, ref)
        if key not in b:
            raise ValueError("emission(): no %s in the result's bands" % key)
        name, st = styles.get(k, (k, {}))
        if k == "lw_rolling" and nl:
            name = "rolling, non-linear correction"
        if k == "lw_per_metre":
            name += " (dB re 1 pW/m)"
        total = result.get("%s_dBA_re_%s" % (k, ref))
        label = name + (": %.1f dB(A)" % total if isinstance(total, (int, float)) else "")
        line, = ax.plot(f, b[key], label=label, gid=k, **st)
        if k == "lw_rolling" and nl and spread and "delta_LF_p05_dB" in b:
            # the corrected level is the linear one + delta_LF (energy-linear in roughness)
            lin = b["lw_rolling_linear_dB_re_1pW"]
            lo, hi = lin + b["delta_LF_p05_dB"], lin + b["delta_LF_p95_dB"]
            ok = np.isfinite(lo) & np.isfinite(hi)
            if ok.any():
                ax.fill_between(f, np.where(ok, lo, np.nan), np.where(ok, hi, np.nan),
                                color=line.get_color(), alpha=0.2, linewidth=0,
                                label="non-linear correction p05..p95", gid="delta_LF_spread")
    _log_band_axis(ax)
    ax.set_ylabel(SOUND_POWER)
    ax.legend(fontsize="small", loc="lower center")
    if new and isinstance(result.get("speed_km_h"), (int, float)):
        ax.set_title("sound power per source, %.4g km/h%s" % (
            result["speed_km_h"], ", %g axles" % result["axles"]
            if isinstance(result.get("axles"), (int, float)) else ""))
    return ax


def sweep(result, ax=None, kind="force", wheel=0):
    """A :func:`wrsim.sweep` result (dict of arrays): kind="force", the maximum dynamic
    force (peak - W, kN) of the non-linear (Hertz, solid), linearised (dashed) and eq. (1)
    (dotted) models over the roughness frequency (TM 852 Fig. 5); kind="ratio", the ratios
    non-linear / linearised and non-linear / eq. (1). Rows that reached no steady state
    (converged False) are marked x. wheel: a several-wheel sweep's wheel index (0: wheel 1),
    a list of indices or None for every wheel (one colour per wheel). Returns the Axes.
    """
    result = _plain(result)
    if kind not in ("force", "ratio"):
        raise ValueError("kind=%r: force or ratio" % (kind,))
    if not isinstance(result, dict) or "max_force_nl_N" not in result:
        raise ValueError("sweep(): expected a wrsim.sweep() result (a dict of arrays)")
    sel = _wheel_results(result, wheel)
    ax, new = _axes(ax, figsize=(8, 5))
    if kind == "ratio":
        ax.axhline(1.0, color="0.5", linewidth=0.8)
    flagged = False
    for i, (suffix, c) in enumerate(sel):
        f = np.asarray(c["f_Hz"], dtype=float)
        nl, lin, eq1 = (np.asarray(c[k], dtype=float) for k in
                        ("max_force_nl_N", "max_force_lin_N", "max_force_eq1_N"))
        if kind == "force":
            curves = [(nl / 1e3, "non-linear (Hertz)", "nl", dict(marker="o")),
                      (lin / 1e3, "linearised", "lin", dict(marker="s", linestyle="--")),
                      (eq1 / 1e3, "eq. (1)", "eq1", dict(linestyle=":"))]
        else:
            with np.errstate(divide="ignore", invalid="ignore"):
                curves = [(nl / lin, "non-linear / linearised", "nl_lin", dict(marker="o")),
                          (nl / eq1, "non-linear / eq. (1)", "nl_eq1",
                           dict(marker="s", linestyle="--"))]
        tag = suffix.replace(", wheel ", "_")
        for k, (y, name, gid, st) in enumerate(curves):
            colour = "C%d" % (i if len(sel) > 1 else k)
            ax.plot(f, y, label=name + suffix, gid=gid + tag, color=colour, markersize=3,
                    **st)
        conv = c.get("converged")
        bad = ~np.asarray(conv, dtype=bool) if conv is not None else np.zeros(f.shape, bool)
        if bad.any():
            ax.plot(f[bad], curves[0][0][bad], "rx", markersize=8, gid="unconverged" + tag,
                    label=None if flagged else "no steady state within t_max")
            flagged = True
    _log_band_axis(ax, "roughness frequency (Hz)")
    ax.set_ylabel("maximum dynamic force (kN)" if kind == "force"
                  else "maximum dynamic force ratio (-)")
    ax.legend(fontsize="small")
    if new:
        ax.set_title("maximum dynamic force against roughness frequency (TM 852 Fig. 5)"
                     if kind == "force" else "non-linear against linear models")
    return ax
