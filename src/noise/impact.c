/*
 * Impacts simulated instead of tabulated: wheel flats, step joints and dipped joints as
 * wheel-centre trajectories, their contact force, its spectrum per passage and the equivalent
 * roughness (docs/noise.md).
 *
 * Symbols: V speed (m/s), R wheel radius (m), W static load (N), M_w wheel mass (kg),
 * K_t = 1.5 W/u0 tangent contact stiffness (N/m), alpha_W = -1/(M_w omega^2),
 * alpha_C = 1/K_t, alpha_R the rail receptance (m/N), f_dyn = f - W (N), n_J impacts per 100 m.
 *
 * Method.
 *  1. The input r(t) = z(x_lo + V (t - t_lead)) (positive = dip) of one passage, z from
 *     wr_impact_profile_m; from static equilibrium (r = 0) through the coupled model (eq. 7)
 *     with the given law, until tail_s after the profile ends (the response has then decayed).
 *  2. Energy per passage in a band, one-sided: E_b = int_b |F(f)|^2 df with F the Fourier
 *     transform of f_dyn. From a DFT of the record zero-padded to N >= fs/df samples:
 *     F(f_k) = dt X_k, so E_b = sum_{k in b} 2 |dt X_k|^2 / (N dt) = (sum_k ms_k) N dt with
 *     ms_k = 2|X_k|^2/N^2 the rectangular-window bin mean-square (wr_analysis).
 *  3. Passages at rate nu (1/s) that do not overlap give the band mean-square F_b^2 = nu E_b:
 *     nu = V/(2 pi R) for a flat (once per revolution), V n_J/100 m for joints. Exact for a
 *     periodic repetition when the response of one passage has died out before the next; for a
 *     flat at high speed the tail of one revolution overlaps the next (V > 2 pi R / tail), and
 *     the incoherent sum is then an approximation in the lowest bands.
 *  4. Equivalent roughness: L_R,eq,b = 10 lg( nu E_b / <|1/(alpha_W + alpha_C + alpha_R)|^2>_b
 *     / (1 um)^2 ), the band average taken over 64 equally spaced frequencies (a roughness with
 *     equal energy per Hz in the band, as the synthesis of model.md 8.2 has). Through the linear
 *     model (eq. 1, model.md 8.4) this roughness gives the simulated force spectrum.
 *  5. Per CNOSSOS wavelength band: the same, in the image band [V/lambda_hi, V/lambda_lo] of the
 *     band, for one impact per 100 m (nu = V/100 m), minus the given contact filter.
 */
#include "wrsim/noise.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wrsim/spectrum.h"
#include "wrsim/units.h"

#define TRANSFER_POINTS 64
#define STEPS_PER_FEATURE 200.0

void wr_impact_default(wr_impact *imp)
{
    memset(imp, 0, sizeof *imp);
    imp->kind = WR_IMPACT_FLAT;
    wr_flat_default(&imp->flat);
    imp->joint = (wr_joint){.height_m = 2e-3, .gap_m = 5e-3, .wheel_radius_m = 0.46};
    imp->dip = (wr_dip){.depth_m = 1e-3, .length_m = 0.6};
    imp->speed_m_s = 20.0;
    imp->joint_density_per_100m = 1.0;
}

void wr_impact_params_default(wr_impact_params *p)
{
    wr_sim_params_default(&p->sim);
    p->lead_s = 0.02;
    p->tail_s = 0.1;
    p->df_Hz = 0.5;
    p->fmax_Hz = 10000.0;
}

static double joint_radius(const wr_impact *imp)
{
    return imp->kind == WR_IMPACT_FLAT ? imp->flat.wheel_radius_m : imp->joint.wheel_radius_m;
}

int wr_impact_check(const wr_impact *imp, wr_error *err)
{
    int rc;
    if (!imp) return wr_error_set(err, WR_EINVAL, "impact: none given");
    if ((rc = wr_check_positive(err, "speed V", imp->speed_m_s, "m/s"))) return rc;
    if (imp->kind == WR_IMPACT_FLAT) {
        wr_flat f = imp->flat;
        f.speed_m_s = imp->speed_m_s;
        f.t_centre_s = 0.0;
        return wr_flat_check(&f, err);
    }
    if (imp->kind != WR_IMPACT_JOINT && imp->kind != WR_IMPACT_DIP)
        return wr_error_set(err, WR_EINVAL, "impact kind = %d: must be flat (0), joint (1) or "
                            "dip (2)", imp->kind);
    if ((rc = wr_check_positive(err, "joint density", imp->joint_density_per_100m,
                                "joints per 100 m")))
        return rc;
    if (imp->joint_density_per_100m > 1000.0)
        return wr_error_set(err, WR_EINVAL, "joint density = %g per 100 m: more than one per "
                            "0.1 m", imp->joint_density_per_100m);
    const wr_joint *j = &imp->joint;
    if (imp->kind == WR_IMPACT_JOINT || imp->dip_with_joint) {
        if ((rc = wr_check_positive(err, "wheel radius R", j->wheel_radius_m, "m"))) return rc;
        if (j->wheel_radius_m < WR_WHEEL_RADIUS_MIN_M || j->wheel_radius_m > WR_WHEEL_RADIUS_MAX_M)
            return wr_error_set(err, WR_EINVAL, "wheel radius R = %g m: a railway wheel's "
                                "rolling radius is %g..%g m", j->wheel_radius_m,
                                WR_WHEEL_RADIUS_MIN_M, WR_WHEEL_RADIUS_MAX_M);
        if ((rc = wr_check_finite(err, "joint step height", j->height_m, "m"))) return rc;
        if ((rc = wr_check_nonnegative(err, "joint gap", j->gap_m, "m"))) return rc;
        if (fabs(j->height_m) > 0.02 || j->gap_m > 0.1)
            return wr_error_set(err, WR_EINVAL, "joint step %g m, gap %g m: at most 20 mm and "
                                "100 mm", j->height_m, j->gap_m);
        if (j->height_m == 0.0 && j->gap_m == 0.0)
            return wr_error_set(err, WR_EINVAL, "joint: step height and gap both 0 m (no joint)");
    }
    if (imp->kind == WR_IMPACT_DIP) {
        const wr_dip *d = &imp->dip;
        if ((rc = wr_check_positive(err, "dip depth", d->depth_m, "m"))) return rc;
        if ((rc = wr_check_positive(err, "dip length", d->length_m, "m"))) return rc;
        double R = j->wheel_radius_m > 0 ? j->wheel_radius_m : 0.46;
        double kmax = 2.0 * M_PI * M_PI * d->depth_m / (d->length_m * d->length_m);
        if (kmax * R >= 1.0)
            return wr_error_set(err, WR_EINVAL, "dip %g m deep over %g m: its curvature %g 1/m "
                                "exceeds 1/R = %g 1/m (the wheel could not follow it)",
                                d->depth_m, d->length_m, kmax, 1.0 / R);
    }
    return WR_OK;
}

/* ---- the impact as `wrsim impact`'s options give it ----------------------------------------- */

void wr_impact_options_default(wr_impact_options *o)
{
    o->flat_m = NAN;
    o->rounded = 0;
    o->depth_m = NAN;
    o->joint = NULL;
    o->dip = NULL;
    o->joint_density_per_100m = NAN;
    o->wheel_radius_m = 0.46;
    o->speed_m_s = NAN;
}

/* "A[:B]", both lengths with units (wr_quantity_parse); B optional (NAN). The message (no
 * option name) into e. */
static int two_lengths(const char *text, double *a, double *b, wr_error *e)
{
    char buf[128];
    if (strlen(text) >= sizeof buf)
        return wr_error_set(e, WR_EINVAL, "'%.40s...' too long", text);
    snprintf(buf, sizeof buf, "%s", text);
    char *c = strchr(buf, ':');
    *b = NAN;
    if (c) {
        *c = '\0';
        double v;
        if (wr_quantity_parse(c + 1, WR_Q_LENGTH, &v, e)) return e->status;
        *b = v;
    }
    return wr_quantity_parse(buf, WR_Q_LENGTH, a, e);
}

int wr_impact_parse(const char *joint, const char *dip, wr_impact *imp, wr_error *err)
{
    wr_error e = {0};
    if (joint) {
        if (strncmp(joint, "step:", 5) != 0)
            return wr_error_set(err, WR_EINVAL, "--joint %.60s: expected step:H[:GAP], e.g. "
                                "step:2mm or step:-1mm:10mm", joint);
        double h, g;
        if (two_lengths(joint + 5, &h, &g, &e))
            return wr_error_set(err, WR_EINVAL, "--joint %.60s: %s", joint, e.msg);
        imp->kind = WR_IMPACT_JOINT;
        imp->joint.height_m = h;
        if (!isnan(g)) imp->joint.gap_m = g;
    }
    if (dip) {
        double d, L = NAN;
        if (two_lengths(dip, &d, &L, &e) || isnan(L)) /* a bad L leaves L NAN: no detail */
            return wr_error_set(err, WR_EINVAL, "--dip %.60s: expected D:L, e.g. 1mm:0.6m%s%s",
                                dip, isnan(L) ? "" : ": ", isnan(L) ? "" : e.msg);
        imp->kind = WR_IMPACT_DIP;
        imp->dip = (wr_dip){d, L};
        imp->dip_with_joint = joint != NULL;
    }
    return WR_OK;
}

/* The options' consistency, in the order the command has always checked it. */
static int options_check(const wr_impact_options *o, wr_error *err)
{
    const int flat = !isnan(o->flat_m);
    if (flat + (o->joint != NULL && o->dip == NULL) + (o->dip != NULL) != 1)
        return wr_error_set(err, WR_EINVAL, "give one of --flat, --joint or --dip (--joint with "
                            "--dip: a dipped joint with a step)");
    if (flat && !isnan(o->joint_density_per_100m))
        return wr_error_set(err, WR_EINVAL, "--joint-density applies to --joint and --dip (a "
                            "flat impacts once per wheel revolution, V/(2 pi R))");
    if (isnan(o->speed_m_s)) return wr_error_set(err, WR_EINVAL, "--speed is required");
    const double depth = isnan(o->depth_m) ? 0.0 : o->depth_m;
    if ((o->rounded || depth != 0.0) && !flat)
        return wr_error_set(err, WR_EINVAL, "--rounded and --depth apply to a --flat");
    if (!isnan(o->depth_m) && !(o->depth_m > 0))
        return wr_error_set(err, WR_EINVAL, "--depth %g m: a rounded flat's depth must be "
                            "positive (omit --depth for that of a new flat of length L/sqrt 2)",
                            o->depth_m);
    if (depth != 0.0 && !o->rounded)
        return wr_error_set(err, WR_EINVAL, "--depth %g m applies to a --rounded flat", depth);
    return WR_OK;
}

int wr_impact_from_options(const wr_impact_options *o, wr_impact *imp, wr_error *err)
{
    wr_impact_default(imp);
    int rc = options_check(o, err);
    if (rc) return rc;
    imp->speed_m_s = o->speed_m_s;
    imp->joint.wheel_radius_m = o->wheel_radius_m;
    if (!isnan(o->joint_density_per_100m)) imp->joint_density_per_100m = o->joint_density_per_100m;
    if (!isnan(o->flat_m)) {
        imp->kind = WR_IMPACT_FLAT;
        imp->flat.kind = o->rounded ? WR_FLAT_ROUNDED : WR_FLAT_NEW;
        imp->flat.length_m = o->flat_m;
        imp->flat.depth_m = isnan(o->depth_m) ? 0.0 : o->depth_m;
        imp->flat.wheel_radius_m = o->wheel_radius_m;
    }
    if ((o->joint || o->dip) && (rc = wr_impact_parse(o->joint, o->dip, imp, err))) return rc;
    return wr_impact_check(imp, err);
}

void wr_impact_describe(const wr_impact *imp, char *buf, size_t n)
{
    if (!n) return;
    if (imp->kind == WR_IMPACT_FLAT) {
        snprintf(buf, n, "%s %.4g mm wheel flat",
                 imp->flat.kind == WR_FLAT_ROUNDED ? "rounded" : "new", 1e3 * imp->flat.length_m);
    } else if (imp->kind == WR_IMPACT_JOINT) {
        snprintf(buf, n, "step joint %+.3g mm, gap %.3g mm", 1e3 * imp->joint.height_m,
                 1e3 * imp->joint.gap_m);
    } else {
        size_t w = (size_t)snprintf(buf, n, "dipped joint %.3g mm over %.3g m",
                                    1e3 * imp->dip.depth_m, imp->dip.length_m);
        if (imp->dip_with_joint && w < n)
            snprintf(buf + w, n - w, " with a %+.3g mm step", 1e3 * imp->joint.height_m);
    }
}

void wr_impact_description(const wr_impact *imp, double load_N, char *buf, size_t n)
{
    char what[160];
    wr_impact_describe(imp, what, sizeof what);
    if (n) snprintf(buf, n, "wrsim impact: %.100s, %.4g km/h, %.4g kN", what,
                    3.6 * imp->speed_m_s, 1e-3 * load_N);
}

/* Wheel-centre drop over a step joint (wrsim/noise.h), as the highest of the two supports. */
double wr_joint_profile_m(const wr_joint *j, double x)
{
    const double R = j->wheel_radius_m, h = j->height_m, g = j->gap_m;
    double A = -INFINITY, B = -INFINITY;
    if (x <= 0.0)
        A = R;
    else if (x < R)
        A = sqrt(R * R - x * x);
    if (x >= g)
        B = R - h;
    else if (x > g - R)
        B = -h + sqrt(R * R - (g - x) * (g - x));
    return R - fmax(A, B);
}

double wr_dip_profile_m(const wr_dip *d, double x)
{
    if (x <= 0.0 || x >= d->length_m) return 0.0;
    return 0.5 * d->depth_m * (1.0 - cos(2.0 * M_PI * x / d->length_m));
}

double wr_impact_profile_m(const wr_impact *imp, double x)
{
    switch (imp->kind) {
    case WR_IMPACT_FLAT: return wr_flat_profile_m(&imp->flat, x);
    case WR_IMPACT_JOINT: return wr_joint_profile_m(&imp->joint, x);
    default: {
        double z = wr_dip_profile_m(&imp->dip, x);
        if (imp->dip_with_joint) z += wr_joint_profile_m(&imp->joint, x - 0.5 * imp->dip.length_m);
        return z;
    }
    }
}

/* The rolling-distance span [x_lo, x_hi] outside which z is constant, and the length scale
 * that sets the time step. */
static void span(const wr_impact *imp, double *x_lo, double *x_hi, double *scale)
{
    if (imp->kind == WR_IMPACT_FLAT) {
        *x_lo = -0.5 * imp->flat.length_m;
        *x_hi = 0.5 * imp->flat.length_m;
        *scale = imp->flat.length_m;
        return;
    }
    const wr_joint *j = &imp->joint;
    double reach = sqrt(2.0 * j->wheel_radius_m * fabs(j->height_m)) + j->gap_m;
    double jlo = -reach - j->gap_m, jhi = reach + 2.0 * j->gap_m;
    if (imp->kind == WR_IMPACT_JOINT) {
        *x_lo = jlo;
        *x_hi = jhi;
        *scale = reach;
        return;
    }
    const double L = imp->dip.length_m;
    *x_lo = 0.0;
    *x_hi = L;
    *scale = L;
    if (imp->dip_with_joint) {
        *x_lo = fmin(0.0, 0.5 * L + jlo);
        *x_hi = fmax(L, 0.5 * L + jhi);
        *scale = fmin(L, reach);
    }
}

typedef struct pass_ctx {
    const wr_impact *imp;
    double V, x_lo, t_lead;
} pass_ctx;

static double pass_roughness(const void *ctx, double t)
{
    const pass_ctx *c = ctx;
    return wr_impact_profile_m(c->imp, c->x_lo + c->V * (t - c->t_lead));
}

typedef struct collect {
    double *f;
    size_t n, cap;
    double W;
} collect;

static int collect_force(void *ctx, const wr_sim_sample *s)
{
    collect *c = ctx;
    if (c->n < c->cap) c->f[c->n++] = s->force_N - c->W;
    return 0;
}

typedef struct lin_ctx {
    double M_w, K_t;
    wr_receptance_fn alpha_R;
    const void *actx;
} lin_ctx;

/* <|1/(alpha_W + alpha_C + alpha_R)|^2> over [lo, hi), midpoint rule in f. */
static double transfer_ms(const lin_ctx *c, double lo, double hi)
{
    double s = 0.0;
    for (int k = 0; k < TRANSFER_POINTS; k++) {
        double f = lo + (hi - lo) * (k + 0.5) / TRANSFER_POINTS, w = 2.0 * M_PI * f;
        double complex a = -1.0 / (c->M_w * w * w) + 1.0 / c->K_t + c->alpha_R(c->actx, f);
        double m = cabs(a);
        s += 1.0 / (m * m);
    }
    return s / TRANSFER_POINTS;
}

int wr_impact_run(const wr_impact_params *p, const wr_impact *imp, const wr_contact *law,
                  const wr_track_ops *track, wr_receptance_fn alpha_R, const void *alpha_ctx,
                  const double *A3, wr_impact_result *res, wr_error *err)
{
    int rc;
    if (!p || !law || !track || !res)
        return wr_error_set(err, WR_EINVAL, "impact run: missing parameters, law or track");
    if (!alpha_R)
        return wr_error_set(err, WR_EINVAL, "impact run: the rail receptance (for the "
                                            "equivalent roughness) is required");
    if ((rc = wr_impact_check(imp, err))) return rc;
    if ((rc = wr_sim_params_check(&p->sim, err))) return rc;
    if ((rc = wr_check_nonnegative(err, "lead time", p->lead_s, "s"))) return rc;
    if ((rc = wr_check_positive(err, "tail time", p->tail_s, "s"))) return rc;
    if (p->tail_s < WR_IMPACT_TAIL_MIN_S)
        return wr_error_set(err, WR_EINVAL, "tail time = %g s: at least %g s, for the response "
                            "after the impact to be seen", p->tail_s, WR_IMPACT_TAIL_MIN_S);
    if (p->sim.load_N < WR_LOAD_MIN_N)
        return wr_error_set(err, WR_EINVAL, "wheel load W = %g N: below %g N (a wheel load is "
                            "some kN: give a unit, e.g. 25kN)", p->sim.load_N, WR_LOAD_MIN_N);
    if ((rc = wr_check_positive(err, "spectral resolution df", p->df_Hz, "Hz"))) return rc;
    if (!(p->fmax_Hz >= 250.0 && p->fmax_Hz <= 10000.0 * (1 + 1e-9)))
        return wr_error_set(err, WR_EINVAL, "top band fmax = %g Hz: must be 250 .. 10000 Hz",
                            p->fmax_Hz);
    const double V = imp->speed_m_s, W = p->sim.load_N, M_w = p->sim.wheel_mass_kg;
    double x_lo, x_hi, scale;
    span(imp, &x_lo, &x_hi, &scale);
    wr_sim_params sp = p->sim;
    double dt_feature = scale / V / STEPS_PER_FEATURE;
    if (dt_feature < sp.dt_s) sp.dt_s = dt_feature;
    const double t_end = p->lead_s + (x_hi - x_lo) / V + p->tail_s;
    if (t_end / sp.dt_s > 5e7)
        return wr_error_set(err, WR_EINVAL, "impact run: %.3g RK4 steps of %g s (more than 5e7; "
                            "a lower speed or shorter tail)", t_end / sp.dt_s, sp.dt_s);
    const size_t nsteps = (size_t)ceil(t_end / sp.dt_s);
    const double fs = 1.0 / sp.dt_s;
    wr_band fb[WR_CNOSSOS_NFREQ];
    wr_cnossos_bands(fb);
    int nf = 0;
    while (nf < WR_CNOSSOS_NFREQ && fb[nf].nominal_Hz <= p->fmax_Hz * (1 + 1e-9)) nf++;
    if (!(0.5 * fs > fb[nf - 1].upper_Hz))
        return wr_error_set(err, WR_EINVAL, "time step %g s: too long for the top band %g Hz",
                            sp.dt_s, fb[nf - 1].nominal_Hz);
    size_t N = 1024;
    while ((double)N < fs / p->df_Hz || N < nsteps) N *= 2;

    /* analysis bands: the frequency bands, then the computable wavelength image bands */
    wr_analysis_params ap;
    wr_analysis_params_default(&ap, N, fs);
    ap.remove_mean = 0;
    ap.bands.n = nf;
    memcpy(ap.bands.band, fb, sizeof(wr_band) * (size_t)nf);
    int img[WR_CNOSSOS_NLAMBDA];
    const double lo_lim = fb[0].lower_Hz * (1 - 1e-9), hi_lim = fb[nf - 1].upper_Hz * (1 + 1e-9);
    for (int i = 0; i < WR_CNOSSOS_NLAMBDA; i++) {
        double lam = wr_cnossos_lambda_m(i);
        double flo = V / (lam * pow(10.0, 0.05)), fhi = V / (lam * pow(10.0, -0.05));
        img[i] = -1;
        if (flo >= lo_lim && fhi <= hi_lim && ap.bands.n < WR_MAX_BANDS) {
            img[i] = ap.bands.n;
            ap.bands.band[ap.bands.n++] = (wr_band){.k = 0, .per_octave = 3,
                                                    .centre_Hz = V / lam, .lower_Hz = flo,
                                                    .upper_Hz = fhi, .nominal_Hz = V / lam};
        }
    }
    double *buf = calloc(N, sizeof *buf);
    wr_analysis *an = NULL;
    wr_sim *sim = NULL;
    if (!buf) return wr_error_set(err, WR_ENOMEM, "impact run: %zu samples", N);
    if ((rc = wr_analysis_create(&ap, &an, err))) goto done;
    pass_ctx pc = {imp, V, x_lo, p->lead_s};
    wr_roughness_input rin = {0};
    rin.fn = pass_roughness;
    rin.ctx = &pc;
    if ((rc = wr_sim_create(&sp, law, track, &rin, &sim, err))) goto done;
    if ((rc = wr_sim_reset(sim, err))) goto done;
    collect col = {buf, 0, N, W};
    if ((rc = wr_sim_run(sim, nsteps, collect_force, &col))) {
        wr_error_set(err, rc, "impact run: the simulation stopped (%s)", wr_strerror(rc));
        goto done;
    }
    wr_sim_stats st;
    wr_sim_get_stats(sim, &st);
    double ms[WR_MAX_BANDS];
    if ((rc = wr_analysis_execute(an, buf, N, ms, err))) goto done;

    memset(res, 0, sizeof *res);
    double u0, K_t;
    if ((rc = wr_contact_static(law, W, &u0, &K_t, err))) goto done;
    lin_ctx lc = {M_w, K_t, alpha_R, alpha_ctx};
    const double R = joint_radius(imp);
    res->speed_m_s = V;
    res->load_N = W;
    if (imp->kind == WR_IMPACT_FLAT) {
        res->rate_per_s = V / (2.0 * M_PI * R);
        res->density_per_100m = 100.0 / (2.0 * M_PI * R);
    } else {
        res->rate_per_s = V * imp->joint_density_per_100m / 100.0;
        res->density_per_100m = imp->joint_density_per_100m;
    }
    res->max_force_N = st.max_force_N;
    res->min_force_N = st.min_force_N;
    res->max_force_over_load = st.max_force_N / W;
    res->loss_of_contact_s = (double)st.steps_out_of_contact * sp.dt_s;
    res->separations = st.separations;
    res->dt_s = sp.dt_s;
    const double Tn = (double)N * sp.dt_s;
    for (int j = 0; j < WR_CNOSSOS_NFREQ; j++) {
        res->f_nominal_Hz[j] = fb[j].nominal_Hz;
        if (j >= nf) {
            res->energy_N2s[j] = res->force_level_dB[j] = res->transfer_dB[j] = NAN;
            res->roughness_eq_dB[j] = NAN;
            continue;
        }
        double E = ms[j] * Tn, H2 = transfer_ms(&lc, fb[j].lower_Hz, fb[j].upper_Hz);
        res->energy_N2s[j] = E;
        res->force_level_dB[j] = 10.0 * log10(res->rate_per_s * E);
        res->transfer_dB[j] = 10.0 * log10(H2);
        res->roughness_eq_dB[j] = 10.0 * log10(res->rate_per_s * E / H2) + 120.0;
    }
    int first = -1, last = -1;
    for (int i = 0; i < WR_CNOSSOS_NLAMBDA; i++) {
        res->lambda_computed[i] = img[i] >= 0;
        if (img[i] < 0) continue;
        const wr_band *b = &ap.bands.band[img[i]];
        double E = ms[img[i]] * Tn, H2 = transfer_ms(&lc, b->lower_Hz, b->upper_Hz);
        res->roughness_eq_lambda_dB[i] = 10.0 * log10(V / 100.0 * E / H2) + 120.0 - (A3 ? A3[i] : 0.0);
        if (first < 0) first = i;
        last = i;
    }
    if (first < 0) {
        rc = wr_error_set(err, WR_EINVAL, "speed %g m/s: no CNOSSOS wavelength band maps into "
                          "%g .. %g Hz", V, fb[0].nominal_Hz, fb[nf - 1].nominal_Hz);
        goto done;
    }
    for (int i = 0; i < WR_CNOSSOS_NLAMBDA; i++) {
        if (i < first) res->roughness_eq_lambda_dB[i] = res->roughness_eq_lambda_dB[first];
        if (i > last) res->roughness_eq_lambda_dB[i] = res->roughness_eq_lambda_dB[last];
    }
done:
    wr_sim_destroy(sim);
    wr_analysis_destroy(an);
    free(buf);
    return rc;
}

void wr_impact_to_cnossos_row(const wr_impact_result *r, int id, const char *description,
                              wr_cnossos_row *row)
{
    memset(row, 0, sizeof *row);
    row->table = WR_CNOSSOS_IMPACT_ROUGHNESS;
    row->id = id;
    snprintf(row->description, sizeof row->description, "%s", description ? description : "");
    row->nvalues = WR_CNOSSOS_NLAMBDA;
    memcpy(row->value_dB, r->roughness_eq_lambda_dB, sizeof row->value_dB);
    row->join_density_per_100m = r->density_per_100m;
    row->constant_dB = NAN;
    snprintf(row->source, sizeof row->source, "wrsim impact");
}
