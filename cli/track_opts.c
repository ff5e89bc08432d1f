/*
 * Track options of the CLI: one option per parameter of the library's track specification
 * (wrsim/track_spec.h: exact receptance models continuous, discrete, finite; saved fits
 * FILE.json; measured receptances FILE.csv; the on-the-fly rational fit), with its unit and
 * help. The option callback converts the value (units, range of the option) and sets it with
 * wr_track_spec_set*, which records it as given; the library refuses, by name, an option the
 * chosen --track does not use, and builds the track (src/model/track_spec.c, track_build.c).
 *
 * Defaults: TM 852 Table 1 (wr_track_spec_default). The continuous track and measured CSV
 * are fitted like the paper (invfreqs, m = 3, n = 4, 50-5000 Hz); the discrete and finite
 * tracks need a higher order to capture the pinned-pinned resonance (vector fitting, 16 poles
 * by default).
 */
#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cli.h"

typedef struct track_opt {
    int param;        /* wr_track_param */
    cli_opt_type type; /* OPT_DOUBLE, OPT_INT or OPT_STRING */
    const char *arg, *help;
    int fit;          /* a fitting option (added only with_fit) */
    char check;       /* doubles: 'P' finite > 0, 'N' finite >= 0; ints: lo..hi; 0: none */
    int lo, hi;
} track_opt;

static const track_opt TRACK_OPTS[] = {
    {WR_TRACK_P_RAIL, OPT_STRING, "NAME", "rail section: TM852 (Table 1, default), UIC60, 60E1, UIC54 or 54E1 (each its own A and I; EN/UIC values as commonly quoted, not checked against the standards: docs/track.md)", 0, 0, 0, 0},
    {WR_TRACK_P_BEAM, OPT_STRING, "timoshenko|euler", "rail beam theory (default timoshenko)", 0, 0, 0, 0},
    {WR_TRACK_P_RAIL_E, OPT_DOUBLE, "PA", "rail Young's modulus, overriding --rail (default 2.1e11 Pa)", 0, 'P', 0, 0},
    {WR_TRACK_P_RAIL_G, OPT_DOUBLE, "PA", "rail shear modulus, Timoshenko only (default 0.77e11 Pa TM852, 0.81e11 Pa others)", 0, 'P', 0, 0},
    {WR_TRACK_P_RAIL_DENSITY, OPT_DOUBLE, "KG/M3", "rail density (default 7850 kg/m^3)", 0, 'P', 0, 0},
    {WR_TRACK_P_RAIL_AREA, OPT_DOUBLE, "M2", "rail cross-section area, overriding --rail (TM852 7.69e-3 m^2)", 0, 'P', 0, 0},
    {WR_TRACK_P_RAIL_I, OPT_DOUBLE, "M4", "rail second moment of area, vertical bending (TM852 30.55e-6 m^4)", 0, 'P', 0, 0},
    {WR_TRACK_P_RAIL_KAPPA, OPT_DOUBLE, "K", "rail shear coefficient kappa, Timoshenko only (default 0.4)", 0, 'P', 0, 0},
    {WR_TRACK_P_RAIL_MASS, OPT_DOUBLE, "KG/M", "rail mass per metre when it is not density x area (default density x area)", 0, 'P', 0, 0},
    {WR_TRACK_P_RAIL_ETA, OPT_DOUBLE, "ETA", "rail loss factor (default 0.01; 0 allowed)", 0, 'N', 0, 0},
    {WR_TRACK_P_RAIL_DAMPING, OPT_DOUBLE, "NS/M2", "rail viscous damping per metre, beside the loss factor (default 0)", 0, 'N', 0, 0},
    {WR_TRACK_P_SUPPORTS, OPT_INT, "1|2", "support layers: 2 = pad-sleeper-ballast (default), 1 = pad on rigid base", 0, 'I', 1, 2},
    {WR_TRACK_P_PAD_K, OPT_DOUBLE, "N/m2", "pad stiffness per metre (default 5.83e8 N/m^2)", 0, 'P', 0, 0},
    {WR_TRACK_P_PAD_ETA, OPT_DOUBLE, "ETA", "pad loss factor (default 0.25)", 0, 'N', 0, 0},
    {WR_TRACK_P_PAD_C, OPT_DOUBLE, "Ns/m2", "pad viscous damping per metre (default 0)", 0, 'N', 0, 0},
    {WR_TRACK_P_SLEEPER_M, OPT_DOUBLE, "KG/M", "sleeper mass per metre of rail (default 270 kg/m)", 0, 'N', 0, 0},
    {WR_TRACK_P_BALLAST_K, OPT_DOUBLE, "N/m2", "ballast stiffness per metre (default 8.33e7 N/m^2)", 0, 'P', 0, 0},
    {WR_TRACK_P_BALLAST_ETA, OPT_DOUBLE, "ETA", "ballast loss factor (default 1.0)", 0, 'N', 0, 0},
    {WR_TRACK_P_BALLAST_C, OPT_DOUBLE, "Ns/m2", "ballast viscous damping per metre (default 0)", 0, 'N', 0, 0},
    {WR_TRACK_P_SUPPORT_DAMPING, OPT_STRING, "hysteretic|causal", "support layers' damping: hysteretic K(1 + i eta) (TM 852, default) or causal, a relaxation model of the same loss factors that the ring time-domain track carries exactly (docs/track.md)", 0, 0, 0, 0},
    {WR_TRACK_P_PAD_K_SUPPORT, OPT_DOUBLE, "N/M", "discrete/finite: pad stiffness per support, instead of --pad-stiffness x spacing", 0, 'P', 0, 0},
    {WR_TRACK_P_PAD_C_SUPPORT, OPT_DOUBLE, "NS/M", "discrete/finite: pad viscous damping per support", 0, 'N', 0, 0},
    {WR_TRACK_P_SLEEPER_M_SUPPORT, OPT_DOUBLE, "KG", "discrete/finite: sleeper mass per support (half sleeper for one rail)", 0, 'N', 0, 0},
    {WR_TRACK_P_BALLAST_K_SUPPORT, OPT_DOUBLE, "N/M", "discrete/finite: ballast stiffness per support", 0, 'P', 0, 0},
    {WR_TRACK_P_BALLAST_C_SUPPORT, OPT_DOUBLE, "NS/M", "discrete/finite: ballast viscous damping per support", 0, 'N', 0, 0},
    {WR_TRACK_P_SPACING, OPT_DOUBLE, "M", "sleeper spacing d of the discrete and finite tracks (default 0.6 m)", 0, 'P', 0, 0},
    {WR_TRACK_P_POSITION, OPT_STRING, "midspan|sleeper|X", "discrete/finite track: force position in the bay (X in m from a sleeper; default midspan)", 0, 0, 0, 0},
    {WR_TRACK_P_N_SUPPORTS, OPT_INT, "N", "finite track: number of supports, centred on the force (default 201, at most 2001)", 0, 'I', 1, WR_TRACK_FINITE_MAX_SUPPORTS},
    {WR_TRACK_P_FIT_METHOD, OPT_STRING, "invfreqs|vf", "how a receptance is fitted for the time domain (default invfreqs; vf for discrete, finite)", 1, 0, 0, 0},
    {WR_TRACK_P_FIT_NUM, OPT_INT, "M", "numerator order of the fit (default n - 1)", 1, 'I', 0, WR_TF_MAX_ORDER - 1},
    {WR_TRACK_P_FIT_DEN, OPT_INT, "N", "denominator order of the fit (default 4; discrete, finite 16)", 1, 'I', 1, WR_TF_MAX_ORDER},
    {WR_TRACK_P_FIT_FMIN, OPT_DOUBLE, "HZ", "lowest fitted frequency (default 50 Hz)", 1, 'P', 0, 0},
    {WR_TRACK_P_FIT_FMAX, OPT_DOUBLE, "HZ", "highest fitted frequency (default 5000 Hz)", 1, 'P', 0, 0},
    {WR_TRACK_P_FIT_POINTS, OPT_INT, "N", "log-spaced points fitted (default 300; a measured CSV is fitted at its own points)", 1, 'I', 8, 100000},
};
#define N_TRACK_OPTS (sizeof TRACK_OPTS / sizeof TRACK_OPTS[0])

static const track_opt *find_opt(const char *name)
{
    for (size_t i = 0; i < N_TRACK_OPTS; i++)
        if (!strcmp(wr_track_param_name(TRACK_OPTS[i].param), name)) return &TRACK_OPTS[i];
    return NULL;
}

void cli_track_defaults(cli_track_opts *t) { wr_track_spec_default(t); }

/* OPT_FN callback: o->dest is the cli_track_opts; convert the value (units, the option's
 * range) and set it in the spec (which marks it given). */
static int apply_track_opt(const cli_opt *o, const char *val, char *msg, size_t n)
{
    cli_track_opts *t = o->dest;
    const track_opt *d = find_opt(o->name);
    if (!d || !val) {
        snprintf(msg, n, "internal: not a track option");
        return -1;
    }
    wr_error err = {0};
    int rc;
    if (d->type == OPT_DOUBLE) {
        double v;
        if (cli_quantity(val, (cli_qty)wr_track_param_qty(d->param), &v, msg, n)) return -1;
        if (!isfinite(v) || (d->check == 'P' && !(v > 0)) || (d->check == 'N' && !(v >= 0))) {
            snprintf(msg, n, "must be a finite number %s 0 (%s)", d->check == 'P' ? ">" : ">=",
                     cli_unit((cli_qty)wr_track_param_qty(d->param)));
            return -1;
        }
        rc = wr_track_spec_set(t, o->name, v, &err);
    } else if (d->type == OPT_INT) {
        double v;
        if (cli_quantity(val, Q_NUMBER, &v, msg, n) || v != floor(v) || fabs(v) > 1e9) {
            snprintf(msg, n, "'%s' is not an integer", val);
            return -1;
        }
        if (v < d->lo || v > d->hi) {
            snprintf(msg, n, "must be %d..%d", d->lo, d->hi);
            return -1;
        }
        rc = wr_track_spec_set(t, o->name, v, &err);
    } else if (d->param == WR_TRACK_P_POSITION && strcmp(val, "midspan") && strcmp(val, "sleeper")) {
        double x; /* X with a unit: m from a sleeper */
        char qmsg[256];
        int bad = cli_quantity(val, Q_LENGTH, &x, qmsg, sizeof qmsg);
        if (bad || !isfinite(x)) {
            snprintf(msg, n, "%s (midspan, sleeper or a distance in m)", bad ? qmsg : "not finite");
            return -1;
        }
        rc = wr_track_spec_set(t, o->name, x, &err);
    } else {
        rc = wr_track_spec_set_text(t, o->name, val, &err);
    }
    if (rc) {
        snprintf(msg, n, "%s", err.msg);
        return -1;
    }
    return 0;
}

void cli_track_options(cli_track_opts *t, cli_optset *s, int with_fit)
{
    for (size_t i = 0; i < N_TRACK_OPTS; i++) {
        const track_opt *d = &TRACK_OPTS[i];
        if (d->fit && !with_fit) continue;
        cli_opt_add(s, (cli_opt){wr_track_param_name(d->param), OPT_FN, (cli_qty)wr_track_param_qty(d->param), t, d->arg, d->help,
                               apply_track_opt});
    }
}

int cli_is_path(const char *name) { return strchr(name, '.') || strchr(name, '/'); }

int cli_track_refuse_unused(const cli_track_opts *t, const char *track, const char *cmd)
{
    wr_track_spec s = *t;
    s.model = track;
    wr_error err = {0};
    if (wr_track_spec_check_unused(&s, &err)) {
        cli_error(cmd, "%s", err.msg);
        return WR_EXIT_USAGE;
    }
    return WR_EXIT_OK;
}

/* ---- what was used: JSON and text ------------------------------------------------------- */

/* The library's description of the model's track (wr_track_json) as the member
 * "track_model". Out of memory: the member is null (and the message on stderr). */
void cli_track_json(FILE *f, const cli_model *m)
{
    const wr_track *t = m->trk;
    wr_error err = {0};
    size_t n = 0;
    char *buf = NULL;
    int rc = wr_track_json(t, NULL, 0, &n, &err);
    if (rc == WR_EINVAL && (buf = malloc(n + 1))) rc = wr_track_json(t, buf, n + 1, NULL, &err);
    else if (rc == WR_EINVAL) rc = wr_error_set(&err, WR_ENOMEM, "out of memory for the track description");
    if (rc) {
        fprintf(stderr, "wrsim: %s\n", err.msg);
        fprintf(f, "\"track_model\": null");
    } else {
        fprintf(f, "\"track_model\": %s", buf);
    }
    free(buf);
}

void cli_track_print(FILE *f, const cli_model *m)
{
    if (strcmp(m->track, wr_track_kind_name(m->track)) != 0)
        fprintf(f, "track model               %s (%s)\n", m->track, wr_track_kind_name(m->track));
    else
        fprintf(f, "track model               %s\n", m->track);
    if (m->has_exact) {
        const wr_track_model *tm = &m->exact;
        int cont = tm->kind == WR_TRACK_CONTINUOUS;
        const wr_rail *r = cont ? &tm->continuous.rail : &tm->discrete.rail;
        int overridden = 0;
        for (int i = 0; i < WR_TRACK_P_COUNT; i++)
            overridden |= !strncmp(wr_track_param_name(i), "rail-", 5) && wr_track_spec_given(&m->tk, i);
        fprintf(f, "  rail section            %s%s, %s beam\n", m->tk.rail,
                overridden ? " with --rail-* values" : "",
                r->beam == WR_BEAM_EULER_BERNOULLI ? "Euler-Bernoulli" : "Timoshenko");
        fprintf(f, "    E %.6g Pa, G %.6g Pa, density %.6g kg/m^3, kappa %.4g\n", r->E_Pa, r->G_Pa,
                r->rho_kg_m3, r->kappa);
        fprintf(f, "    A %.6g m^2, I %.6g m^4, mass %.6g kg/m%s\n", r->A_m2, r->I_m4, wr_rail_mass_kg_m(r),
                r->m_kg_m > 0 ? " (given)" : " (density x area)");
        fprintf(f, "    loss factor %.4g, viscous damping %.6g N s/m^2\n", r->eta, r->c_N_s_m2);
        if (cont) {
            const wr_foundation *d = &tm->continuous.foundation;
            fprintf(f, "  foundation, per metre   %d layer%s: pad %.6g N/m^2 (eta %.4g, c %.6g N s/m^2)\n",
                    d->layers, d->layers == 2 ? "s" : "", d->k_pad_N_m2, d->eta_pad, d->c_pad_N_s_m2);
            if (d->layers == 2)
                fprintf(f, "    sleeper %.6g kg/m, ballast %.6g N/m^2 (eta %.4g, c %.6g N s/m^2)\n",
                        d->m_sleeper_kg_m, d->k_ballast_N_m2, d->eta_ballast, d->c_ballast_N_s_m2);
            if (d->damping == WR_DAMPING_CAUSAL)
                fprintf(f, "    damping causal: relaxation layers of these loss factors (docs/track.md)\n");
        } else {
            const wr_support *d = &tm->discrete.support;
            fprintf(f, "  support, each           %d layer%s: pad %.6g N/m (eta %.4g, C %.6g N s/m)\n",
                    d->layers, d->layers == 2 ? "s" : "", d->K_pad_N_m, d->eta_pad, d->C_pad_N_s_m);
            if (d->layers == 2)
                fprintf(f, "    sleeper %.6g kg, ballast %.6g N/m (eta %.4g, C %.6g N s/m)\n",
                        d->M_sleeper_kg, d->K_ballast_N_m, d->eta_ballast, d->C_ballast_N_s_m);
            if (d->damping == WR_DAMPING_CAUSAL)
                fprintf(f, "    damping causal: relaxation layers of these loss factors (docs/track.md)\n");
            fprintf(f, "  sleeper spacing d       %.6g m, force at %.6g m from a support", tm->discrete.d_m,
                    tm->x_m);
            if (tm->kind == WR_TRACK_FINITE) fprintf(f, ", %d supports", m->tk.n_supports);
            fprintf(f, "\n");
        }
    }
    if (m->fitted)
        fprintf(f, "  fitted                  %s, m = %d, n = %d, %d points over %g-%g Hz: rms %.3g dB, max %.3g dB\n",
                m->fit_method, m->tf.m, m->tf.n, m->fit_npts, m->tk.fit_fmin_Hz, m->tk.fit_fmax_Hz,
                m->fit.rms_dB, m->fit.max_dB);
}
