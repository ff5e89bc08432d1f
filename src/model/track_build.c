/*
 * The built track (wrsim/track_spec.h): receptance -> rational fit -> state space -> track
 * operations, the chain TM 852 section 2.3 uses to put an exact (or measured) track into the
 * time domain:
 *   alpha(f_k), k = 1..K   exact model at K log-spaced f_k in fit_fmin..fit_fmax (or a
 *                          measured CSV's points in the band), m/N;
 *   H(s) = B(s)/A(s)       fitted (wr_fit: invfreqs, or vector fitting), A monic (eq. 3);
 *   x' = A x + B F, y = C x  its state space (wr_ss_from_tf), y the rail displacement (m)
 *                          under the contact force F (N), driven through wr_track_ops;
 *   alpha_R(f) = H(i 2 pi f)  the rail receptance of eq. (1), of the same H(s).
 * H(s) must be stable with a positive static receptance H(0) (m/N): otherwise the static
 * equilibrium under the wheel load is not a compression.
 */
#include "wrsim/track_spec.h"
#include "model/model_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct wr_track {
    wr_tf tf;
    wr_ss *ss;
    wr_track_ops ops;
    int has_exact;
    wr_track_model exact;      /* fitted (finite: no handle) */
    wr_track_spec spec;        /* the spec it was built from (model: name, owned), for the
                                  finite track a model's N x N fit rebuilds with its own work
                                  space (wr_model_resolve_track) and the N x N fit band */
    char *name;
    wr_track_fit_report rep;
};

/* A failure of a computation on valid input keeps its message, status WR_ENUMERIC. */
static int numeric_status(int rc) { return rc == WR_EINVAL || rc == WR_ENOMEM ? rc : WR_ENUMERIC; }

/* Fit n points with the spec's method and orders (defaults by kind: discrete and finite need
 * the pinned-pinned resonance: vector fitting, 16 poles; otherwise invfreqs 3/4). */
static int fit_points(const wr_track_spec *s, int discrete, int n, const double *f,
                      const wr_complex *h, wr_track_fit_report *rep, wr_error *err)
{
    wr_fit_params fp;
    wr_fit_params_default(&fp);
    int method = s->fit_method >= 0 ? s->fit_method : (discrete ? WR_FIT_VECTOR : WR_FIT_INVFREQS);
    if (method != WR_FIT_VECTOR && method != WR_FIT_INVFREQS)
        return wr_error_set(err, WR_EINVAL, "fit-method %d: unknown (invfreqs or vf)", method);
    fp.method = (wr_fit_method)method;
    if (s->fit_den == 0 || s->fit_den < -1 || s->fit_num < -1) /* -1: not given (default) */
        return wr_error_set(err, WR_EINVAL, "--fit-den %d / --fit-num %d: the orders must be >= 1 "
                            "and >= 0", s->fit_den, s->fit_num);
    fp.n = s->fit_den > 0 ? s->fit_den : (discrete ? 16 : 4);
    fp.m = s->fit_num >= 0 ? s->fit_num : fp.n - 1;
    /* no pole far above the band: a fast real pole standing for the residual flexibility
     * would set the time step (a UIC60 rail on stiff pads put one at 61-111 kHz) */
    if (fp.method == WR_FIT_VECTOR) /* invfreqs has no pole limit */
        fp.pole_max_rad_s = 2.0 * M_PI * WR_FIT_POLE_MAX_FACTOR * s->fit_fmax_Hz;
    rep->method = fp.method;
    wr_error e = {0};
    int rc = wr_fit(&fp, n, f, h, &rep->fit, &e);
    if (rc)
        return wr_error_set(err, numeric_status(rc), "fit (%s, m = %d, n = %d): %s",
                            fp.method == WR_FIT_VECTOR ? "vf" : "invfreqs", fp.m, fp.n, e.msg);
    return WR_OK;
}

/* The rational model of an exact or measured track: sampled and fitted. */
static int fitted_tf(const wr_track_spec *s, wr_track *t, wr_error *err)
{
    wr_error e = {0};
    int n = 0, discrete = 0, rc;
    double *f = NULL;
    wr_complex *h = NULL;
    wr_receptance *meas = NULL;
    const char *model = s->model;
    if (!(s->fit_fmin_Hz > 0 && s->fit_fmax_Hz > s->fit_fmin_Hz && isfinite(s->fit_fmax_Hz)))
        return wr_error_set(err, WR_EINVAL, "fit range fmin = %g Hz, fmax = %g Hz: need 0 < fmin "
                            "< fmax", s->fit_fmin_Hz, s->fit_fmax_Hz);
    if (wr_track_model_uses(model) == WR_TRACK_USE_MEASURED) {
        if ((rc = wr_receptance_load_csv(model, &meas, &e)))
            return wr_error_set(err, rc, "--track %s: %s", model, e.msg);
        f = malloc(sizeof(double) * (size_t)meas->n);
        h = malloc(sizeof(wr_complex) * (size_t)meas->n);
        for (int i = 0; f && h && i < meas->n; i++)
            if (meas->f_Hz[i] >= s->fit_fmin_Hz && meas->f_Hz[i] <= s->fit_fmax_Hz) {
                f[n] = meas->f_Hz[i];
                h[n++] = meas->alpha_m_N[i];
            }
    } else {
        if (s->fit_points < 8 || s->fit_points > 100000)
            return wr_error_set(err, WR_EINVAL, "fit points = %d: must be 8..100000", s->fit_points);
        wr_track_model tm;
        if ((rc = wr_track_spec_exact(s, &tm, err))) return rc;
        discrete = tm.kind == WR_TRACK_DISCRETE || tm.kind == WR_TRACK_FINITE;
        n = s->fit_points;
        f = malloc(sizeof(double) * (size_t)n);
        h = malloc(sizeof(wr_complex) * (size_t)n);
        rc = f && h ? wr_track_sample_log(&tm, s->fit_fmin_Hz, s->fit_fmax_Hz, n, f, h, &e) : 0;
        wr_finite_track_destroy(tm.finite); /* N x N work space: not kept */
        tm.finite = NULL;
        t->exact = tm;
        t->has_exact = 1;
        if (rc) {
            free(f);
            free(h);
            return wr_error_set(err, rc == WR_EINVAL || rc == WR_ENOMEM ? rc : WR_ENUMERIC,
                                "track receptance: %s", e.msg);
        }
    }
    if (!f || !h) {
        rc = wr_error_set(err, WR_ENOMEM, "out of memory");
    } else if (n < 8) {
        rc = wr_error_set(err, WR_EINVAL, "--track %s: %d receptance points within %g..%g Hz: "
                          "need >= 8", model, n, s->fit_fmin_Hz, s->fit_fmax_Hz);
    } else if (!(rc = fit_points(s, discrete, n, f, h, &t->rep, err))) {
        t->tf = t->rep.fit.tf;
        t->rep.fitted = 1;
        t->rep.points = n;
        t->rep.fmin_Hz = s->fit_fmin_Hz;
        t->rep.fmax_Hz = s->fit_fmax_Hz;
    }
    free(f);
    free(h);
    wr_receptance_destroy(meas);
    return rc;
}

int wr_track_create(const wr_track_spec *s, wr_track **out, wr_error *err)
{
    *out = NULL;
    int rc = wr_track_spec_check_unused(s, err);
    if (rc) return rc;
    wr_track *t = calloc(1, sizeof *t);
    const char *name = s->model ? s->model : "";
    if (t) t->name = malloc(strlen(name) + 1);
    if (!t || !t->name) {
        free(t);
        return wr_error_set(err, WR_ENOMEM, "out of memory for the track");
    }
    strcpy(t->name, name);
    t->spec = *s;
    t->spec.model = t->name;
    wr_error e = {0};
    int use = wr_track_model_uses(s->model);
    if (use == WR_TRACK_USE_MDOF) {
        t->tf = s->tf;
    } else if (use == WR_TRACK_USE_SAVED) {
        if ((rc = wr_fit_load_tf_json(s->model, &t->tf, &e)))
            rc = wr_error_set(err, rc, "--track %s: %s", s->model, e.msg);
    } else {
        rc = fitted_tf(s, t, err);
    }
    /* Every check that can fail comes before the state space is allocated. */
    if (!rc && wr_tf_check(&t->tf, &e))
        rc = wr_error_set(err, WR_EINVAL, "track model: %s", e.msg);
    if (!rc && !(wr_tf_static_gain(&t->tf) > 0.0))
        rc = wr_error_set(err, WR_EINVAL, "track model: static receptance H(0) = %g m/N must be "
                          "positive", wr_tf_static_gain(&t->tf));
    if (!rc && (rc = wr_ss_from_tf(&t->tf, WR_SS_AUTO, &t->ss, &e))) {
        t->ss = NULL;
        rc = wr_error_set(err, rc == WR_ENOMEM ? WR_ENOMEM : WR_EINVAL, "track model: %s", e.msg);
    }
    if (rc) {
        wr_track_destroy(t);
        return rc;
    }
    wr_track_ops_from_ss(t->ss, &t->ops);
    *out = t;
    return WR_OK;
}

void wr_track_destroy(wr_track *t)
{
    if (!t) return;
    wr_ss_destroy(t->ss);
    free(t->name);
    free(t);
}

const wr_tf *wr_track_tf(const wr_track *t) { return &t->tf; }
const wr_ss *wr_track_ss(const wr_track *t) { return t->ss; }
const wr_track_ops *wr_track_get_ops(const wr_track *t) { return &t->ops; }
const wr_track_model *wr_track_exact(const wr_track *t) { return t->has_exact ? &t->exact : NULL; }
const wr_track_fit_report *wr_track_fit_get(const wr_track *t) { return &t->rep; }
const wr_track_spec *wr_track_get_spec(const wr_track *t) { return &t->spec; }

wr_complex wr_track_receptance_eq1(const wr_track *t, double f_Hz)
{
    return wr_tf_eval(&t->tf, 2.0 * M_PI * f_Hz);
}

/* ---- the model's track -------------------------------------------------------------------- */

/* The track a spec names: the one to build (track_spec) or the borrowed one; NULL if none. */
static const wr_track_spec *spec_track(const wr_model_spec *s)
{
    return s->track_spec ? s->track_spec : s->track ? &s->track->spec : NULL;
}

/* The N x N fit settings: the spec's where set (> 0); otherwise from its track (the band from
 * below 20 Hz or the track's fit fmin, whichever is lower, to the track's fit fmax; the track's
 * fit-den as the number of common poles if given), or 20 Hz .. 5 kHz and 20 poles. */
void wr_model_fit_band(const wr_model_spec *s, int *n_poles, double *fmin_Hz, double *fmax_Hz)
{
    const wr_track_spec *ts = spec_track(s);
    *n_poles = s->fit_poles > 0 ? s->fit_poles : ts && ts->fit_den > 0 ? ts->fit_den : 20;
    *fmin_Hz = s->fit_fmin_Hz > 0 ? s->fit_fmin_Hz : ts ? fmin(20.0, ts->fit_fmin_Hz) : 20.0;
    *fmax_Hz = s->fit_fmax_Hz > 0 ? s->fit_fmax_Hz : ts ? ts->fit_fmax_Hz : 5000.0;
}

int wr_model_resolve_track(wr_model *m, const wr_model_spec *in, wr_error *err)
{
    wr_model_spec *out = &m->spec;
    *out = *in;
    out->track_spec = NULL;
    wr_model_fit_band(in, &out->fit_poles, &out->fit_fmin_Hz, &out->fit_fmax_Hz);
    if (in->track_spec && in->track)
        return wr_error_set(err, WR_EINVAL, "the model's track: give track_spec (built and owned "
                                            "by the model) or track (borrowed), not both");
    int rc;
    if (in->track_spec && (rc = wr_track_create(in->track_spec, &m->own_track, err))) return rc;
    const wr_track *t = in->track_spec ? m->own_track : in->track;
    out->track = t;
    if (!t) return WR_OK;
    if (!out->ss) out->ss = t->ss;
    const int ring1 = in->time_track == WR_TIME_TRACK_RING && in->n_wheels == 1 && !in->moving;
    if (out->exact || !(in->n_wheels > 1 || in->moving || ring1)) return WR_OK;
    /* a track's finite model (wr_track_spec) has identical, equally spaced supports: the
     * ring carries it (make_ring checks its truncation) */
    if (in->time_track == WR_TIME_TRACK_RING && !t->has_exact)
        return wr_error_set(err, WR_EINVAL, "--time-track ring needs the exact continuous, "
                            "discrete or finite track: --track %s has no exact model", t->name);
    if (!t->has_exact)
        return wr_error_set(err, WR_EINVAL, "%s needs the exact track (--track continuous, "
                            "discrete%s): --track %s has no %s",
                            in->moving ? "--moving" : "--wheels N > 1",
                            in->moving ? "" : " or finite", t->name,
                            in->moving ? "position along the rail" : "transfer receptances");
    if (in->moving && t->exact.kind == WR_TRACK_FINITE && in->time_track == WR_TIME_TRACK_FIT)
        return wr_error_set(err, WR_EINVAL, "--moving on --track finite runs on the ring track "
                            "(--time-track auto or ring): the fitted moving track needs the "
                            "discrete track");
    /* the finite track solves in a work space of its own: each model builds one */
    if (t->exact.kind == WR_TRACK_FINITE) {
        if ((rc = wr_track_spec_exact(&t->spec, &m->live, err))) return rc;
    } else {
        m->live = t->exact;
    }
    out->exact = &m->live;
    return WR_OK;
}

const wr_track *wr_model_track(const wr_model *m) { return m->spec.track; }

void wr_model_spec_one_wheel(wr_model_spec *s, double mass_kg, double load_N,
                             const wr_contact *law, const wr_track_spec *ts)
{
    wr_model_spec_default(s);
    s->wheel.mass_kg = mass_kg;
    s->load_N[0] = load_N;
    s->law = *law;
    s->track_spec = ts;
}
