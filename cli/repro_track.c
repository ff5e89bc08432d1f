/*
 * `wrsim reproduce`, the track of TM 852 section 2: Fig. 2 (point receptance of the
 * continuously and the discretely supported Timoshenko track, force at mid-span), Fig. 3
 * (continuous track against the 4th-order MDOF model H(s)) and Table 2 (the paper's
 * coefficients beside wrsim's refit), claims 1 and 2.
 *
 * Receptances: wr_track_continuous_receptance (exact, model.md 2.4) and
 * wr_track_discrete_receptance (method B, exact periodic support with a verified adaptive
 * quadrature, model.md 3.2), Table 1 parameters. Fits: wr_fit over REPRO_FIT_POINTS
 * log-spaced points 50-5000 Hz with relative-error weights (model.md 4.3): invfreqs-style
 * (SK + Gauss-Newton) for the m = 3, n = 4 refit of Table 2, and vector fitting for the
 * "higher orders" comparison (n = 4, 6, 8), which stays well conditioned at high order.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "repro.h"

#define REPRO_TRACK_POINTS 400
#define REPRO_TRACK_POINTS_QUICK 120
#define REPRO_FIT_POINTS 300

typedef struct track_env {
    int n;
    double *f;
    double complex *cont, *disc, *t2, *refit;
    wr_tf table2;
    wr_fit_result fit4, vf[3];        /* invfreqs n = 4; VF n = 4, 6, 8 */
    wr_fit_result t2err;              /* Table 2 against the continuous track */
    double peaks_disc[3], peaks_cont[3], f_pp;
} track_env;

static const int VF_ORDERS[3] = {4, 6, 8};

static double deg(double complex z) { return carg(z) * 180.0 / M_PI; }

/* Frequency of the largest local maximum of |h| in [f1, f2] (NAN if none). */
static double peak_in(const track_env *e, const double complex *h, double f1, double f2)
{
    double best = 0, fb = NAN;
    for (int i = 1; i + 1 < e->n; i++) {
        double a = cabs(h[i]);
        if (e->f[i] < f1 || e->f[i] > f2 || a < cabs(h[i - 1]) || a < cabs(h[i + 1])) continue;
        if (a > best) best = a, fb = e->f[i];
    }
    return fb;
}

static int compute(repro_ctx *c, track_env *e, wr_error *err)
{
    int rc;
    wr_track_continuous tc;
    wr_track_discrete td;
    wr_track_continuous_default(&tc);
    wr_track_discrete_default(&td);
    wr_tf_table2(&e->table2);
    e->n = c->quick ? REPRO_TRACK_POINTS_QUICK : REPRO_TRACK_POINTS;
    int nalloc = e->n > REPRO_FIT_POINTS ? e->n : REPRO_FIT_POINTS;
    e->f = malloc(sizeof(double) * (size_t)nalloc * 2);
    e->cont = malloc(sizeof(double complex) * (size_t)nalloc * 5);
    if (!e->f || !e->cont) return wr_error_set(err, WR_ENOMEM, "out of memory (track)");
    e->disc = e->cont + nalloc;
    e->t2 = e->disc + nalloc;
    e->refit = e->t2 + nalloc;
    double *ff = e->f + nalloc;
    double complex *hf = e->refit + nalloc;
    /* the fits, on their own grid */
    wr_track_model tm;
    wr_track_model_default(&tm, WR_TRACK_CONTINUOUS);
    if ((rc = wr_track_sample_log(&tm, 50.0, 5000.0, REPRO_FIT_POINTS, ff, hf, err))) return rc;
    wr_fit_params p;
    wr_fit_params_default(&p);
    if ((rc = wr_fit(&p, REPRO_FIT_POINTS, ff, hf, &e->fit4, err))) return rc;
    if ((rc = wr_fit_assess(&e->table2, REPRO_FIT_POINTS, ff, hf, &e->t2err, err))) return rc;
    p.method = WR_FIT_VECTOR;
    for (int k = 0; k < 3; k++) {
        p.n = VF_ORDERS[k];
        p.m = p.n - 1;
        if ((rc = wr_fit(&p, REPRO_FIT_POINTS, ff, hf, &e->vf[k], err))) return rc;
    }
    /* the plotted curves */
    repro_progress(c, "track receptances (Figs 2, 3): %d frequencies", e->n);
    int fail = 0;
    wr_error first = {0};
#pragma omp parallel for schedule(dynamic, 4)
    for (int i = 0; i < e->n; i++) {
        wr_error ei = {0};
        double f = 50.0 * pow(100.0, (double)i / (e->n - 1));
        e->f[i] = f;
        int s = wr_track_continuous_receptance(&tc, 0.0, f, &e->cont[i], &ei);
        if (!s) s = wr_track_discrete_receptance(&td, 0.5 * td.d_m, f, &e->disc[i], NULL, &ei);
        e->t2[i] = wr_tf_eval(&e->table2, 2 * M_PI * f);
        e->refit[i] = wr_tf_eval(&e->fit4.tf, 2 * M_PI * f);
        if (s) {
#pragma omp critical
            if (!fail) {
                fail = s;
                first = ei;
            }
        }
    }
    if (fail) {
        if (err) *err = first;
        return fail;
    }
    const double win[3][2] = {{50, 200}, {300, 800}, {800, 1500}};
    for (int k = 0; k < 3; k++) {
        e->peaks_disc[k] = peak_in(e, e->disc, win[k][0], win[k][1]);
        e->peaks_cont[k] = peak_in(e, e->cont, win[k][0], win[k][1]);
    }
    if ((rc = wr_rail_pinned_pinned_Hz(&td.rail, td.d_m, &e->f_pp, err))) return rc;
    repro_param(c, "track: Table 1 Timoshenko rail, two-layer support; discrete model method B, "
                   "d = %.2f m, force at mid-span, quadrature tolerance %.0e; %d frequencies "
                   "(log) 50 Hz - 5 kHz; fits over %d log-spaced points, weights 1/|h|^2",
                td.d_m, td.rel_tol, e->n, REPRO_FIT_POINTS);
    return WR_OK;
}

static void fig02(repro_ctx *c, track_env *e)
{
    repro_fig *fig = repro_fig_new(c, "fig02", 900, 900,
                                   "TM 852 Fig. 2: point receptance of the continuously and the discretely supported track");
    if (!fig) return;
    snprintf(fig->caption, sizeof fig->caption,
             "Magnitude and phase of the point receptance of an infinite track (Table 1): "
             "Timoshenko rail on continuous pad-sleeper-ballast support (exact, model.md 2.4) "
             "and on discrete supports every %.1f m with the force at mid-span (exact periodic "
             "solution, model.md 3.2). Peaks, discrete: %.0f, %.0f, %.0f Hz; continuous: %.0f, "
             "%.0f Hz; pinned-pinned frequency of the free rail %.0f Hz.",
             0.6, e->peaks_disc[0], e->peaks_disc[1], e->peaks_disc[2], e->peaks_cont[0],
             e->peaks_cont[1], e->f_pp);
    FILE *fp = repro_fig_csv(c, fig, "fig02.csv");
    if (!fp) return;
    fprintf(fp, "f_Hz,continuous_mag_m_N,continuous_phase_deg,discrete_midspan_mag_m_N,"
                "discrete_midspan_phase_deg,continuous_re_m_N,continuous_im_m_N,"
                "discrete_midspan_re_m_N,discrete_midspan_im_m_N\n");
    for (int i = 0; i < e->n; i++)
        fprintf(fp, "%.6f,%.6e,%.4f,%.6e,%.4f,%.8e,%.8e,%.8e,%.8e\n", e->f[i], cabs(e->cont[i]),
                deg(e->cont[i]), cabs(e->disc[i]), deg(e->disc[i]), creal(e->cont[i]),
                cimag(e->cont[i]), creal(e->disc[i]), cimag(e->disc[i]));
    if (repro_close(c, fp)) return;
    FILE *gp = repro_gp_begin(c, fig);
    if (!gp) return;
    fprintf(gp,
            "set multiplot layout 2,1 title 'TM 852 Fig. 2 (wrsim): point receptance of an "
            "infinite track'\n"
            "set logscale x\nset xrange [50:5000]\nset format x '%%g'\n"
            "set xlabel 'frequency (Hz)'\n"
            "set title '(a) magnitude'\nset logscale y\nset format y '10^{%%L}'\n"
            "set ylabel 'receptance (m/N)'\nset key bottom left\n"
            "plot 'fig02.csv' using 'f_Hz':'continuous_mag_m_N' with lines lt 1 "
            "title 'continuously supported track', \\\n"
            "     '' using 'f_Hz':'discrete_midspan_mag_m_N' with lines lt 2 dt 1 lw 1 "
            "title 'discretely supported, force at mid-span'\n"
            "set title '(b) phase'\nunset logscale y\nset format y '%%g'\n"
            "set ylabel 'phase (degrees)'\nset yrange [-180:0]\nset ytics 45\n"
            "set key bottom left\n"
            "plot 'fig02.csv' using 'f_Hz':'continuous_phase_deg' with lines lt 1 "
            "title 'continuously supported track', \\\n"
            "     '' using 'f_Hz':'discrete_midspan_phase_deg' with lines lt 2 dt 1 lw 1 "
            "title 'discretely supported, force at mid-span'\n"
            "unset multiplot\n");
    repro_gp_end(c, fig, gp);
}

static void fig03(repro_ctx *c, track_env *e)
{
    repro_fig *fig = repro_fig_new(c, "fig03", 900, 900,
                                   "TM 852 Fig. 3: continuous track receptance and the equivalent MDOF model H(s)");
    if (!fig) return;
    snprintf(fig->caption, sizeof fig->caption,
             "Magnitude and phase of the frequency response: continuously supported track "
             "(Table 1), the paper's MDOF model H(s) (Table 2, m = 3, n = 4) and wrsim's refit "
             "of the same form (invfreqs-style, relative-error weights). Errors against the "
             "continuous track over 50-5000 Hz: Table 2 rms %.2f dB, max %.2f dB at %.0f Hz, "
             "max phase error %.1f deg; refit rms %.2f dB, max %.2f dB at %.0f Hz.",
             e->t2err.rms_dB, e->t2err.max_dB, e->t2err.f_max_dB_Hz, e->t2err.max_deg,
             e->fit4.rms_dB, e->fit4.max_dB, e->fit4.f_max_dB_Hz);
    FILE *fp = repro_fig_csv(c, fig, "fig03.csv");
    if (!fp) return;
    fprintf(fp, "f_Hz,continuous_mag_m_N,continuous_phase_deg,table2_mag_m_N,table2_phase_deg,"
                "refit_mag_m_N,refit_phase_deg\n");
    for (int i = 0; i < e->n; i++)
        fprintf(fp, "%.6f,%.6e,%.4f,%.6e,%.4f,%.6e,%.4f\n", e->f[i], cabs(e->cont[i]),
                deg(e->cont[i]), cabs(e->t2[i]), deg(e->t2[i]), cabs(e->refit[i]),
                deg(e->refit[i]));
    if (repro_close(c, fp)) return;
    FILE *gp = repro_gp_begin(c, fig);
    if (!gp) return;
    fprintf(gp,
            "set multiplot layout 2,1 title 'TM 852 Fig. 3 (wrsim): infinite track and the "
            "equivalent MDOF model'\n"
            "set logscale x\nset xrange [50:5000]\nset format x '%%g'\n"
            "set xlabel 'frequency (Hz)'\n"
            "set title '(a) magnitude'\nset logscale y\nset format y '10^{%%L}'\n"
            "set ylabel 'receptance (m/N)'\nset key bottom left\n"
            "plot 'fig03.csv' using 'f_Hz':'continuous_mag_m_N' with lines lt 1 "
            "title 'infinite continuously supported track', \\\n"
            "     '' using 'f_Hz':'table2_mag_m_N' with lines lt 2 "
            "title 'MDOF model H(s), Table 2', \\\n"
            "     '' using 'f_Hz':'refit_mag_m_N' with lines lt 3 lw 1 "
            "title 'wrsim refit (m = 3, n = 4)'\n"
            "set title '(b) phase'\nunset logscale y\nset format y '%%g'\n"
            "set ylabel 'phase (degrees)'\nset yrange [-180:0]\nset ytics 45\n"
            "set key bottom left\n"
            "plot 'fig03.csv' using 'f_Hz':'continuous_phase_deg' with lines lt 1 "
            "title 'infinite continuously supported track', \\\n"
            "     '' using 'f_Hz':'table2_phase_deg' with lines lt 2 "
            "title 'MDOF model H(s), Table 2', \\\n"
            "     '' using 'f_Hz':'refit_phase_deg' with lines lt 3 lw 1 "
            "title 'wrsim refit (m = 3, n = 4)'\n"
            "unset multiplot\n");
    repro_gp_end(c, fig, gp);
}

static void table2(repro_ctx *c, track_env *e)
{
    FILE *csv = repro_open(c, "table2.csv"), *md = repro_open(c, "table2.md");
    if (!csv || !md) {
        if (csv) repro_close(c, csv);
        if (md) repro_close(c, md);
        return;
    }
    const wr_tf *t = &e->table2, *r = &e->fit4.tf;
    fprintf(csv, "coefficient,unit,paper_table2,wrsim_refit,refit_over_paper\n");
    fprintf(md, "# TM 852 Table 2: parameters of the MDOF track model, beside wrsim's refit\n\n"
                "H(s) = (b1 s^3 + b2 s^2 + b3 s + b4) / (s^4 + a1 s^3 + a2 s^2 + a3 s + a4), H "
                "in m/N. The refit is wrsim's invfreqs-style fit (Levy, Sanathanan-Koerner, "
                "damped Gauss-Newton; weights 1/|h|^2) of the continuous Table 1 track over %d "
                "log-spaced points 50-5000 Hz.\n\n"
                "| coefficient | unit | paper (Table 2) | wrsim refit | refit / paper |\n"
                "|---|---|---|---|---|\n",
            REPRO_FIT_POINTS);
    static const char *ua[4] = {"s^-1", "s^-2", "s^-3", "s^-4"};
    static const char *ub[4] = {"m N^-1 s^-1", "m N^-1 s^-2", "m N^-1 s^-3", "m N^-1 s^-4"};
    for (int k = 0; k < 8; k++) {
        int isb = k >= 4, j = k % 4;
        double pv = isb ? t->b[j] : t->a[j], rv = isb ? r->b[j] : r->a[j];
        const char *u = isb ? ub[j] : ua[j];
        fprintf(csv, "%c%d,%s,%.6g,%.6g,%.4f\n", isb ? 'b' : 'a', j + 1, u, pv, rv, rv / pv);
        fprintf(md, "| %c%d | %s | %.3g | %.3g | %.3f |\n", isb ? 'b' : 'a', j + 1, u, pv, rv,
                rv / pv);
    }
    fprintf(md, "\n| error against the continuous track (50-5000 Hz) | Table 2 | refit |\n"
                "|---|---|---|\n"
                "| rms magnitude error (dB) | %.3f | %.3f |\n"
                "| max magnitude error (dB) | %.3f (at %.0f Hz) | %.3f (at %.0f Hz) |\n"
                "| rms phase error (deg) | %.2f | %.2f |\n"
                "| max phase error (deg) | %.2f | %.2f |\n",
            e->t2err.rms_dB, e->fit4.rms_dB, e->t2err.max_dB, e->t2err.f_max_dB_Hz,
            e->fit4.max_dB, e->fit4.f_max_dB_Hz, e->t2err.rms_deg, e->fit4.rms_deg,
            e->t2err.max_deg, e->fit4.max_deg);
    fprintf(md, "\nHigher orders (vector fitting, m = n - 1):");
    for (int k = 0; k < 3; k++)
        fprintf(md, " n = %d: rms %.3f dB, max %.3f dB%s", VF_ORDERS[k], e->vf[k].rms_dB,
                e->vf[k].max_dB, k < 2 ? ";" : ".\n");
    repro_close(c, csv);
    repro_close(c, md);
}

static void claims(repro_ctx *c, track_env *e)
{
    const double paper[3] = {80, 520, 1050};
    int ok = 1;
    for (int k = 0; k < 3; k++) ok &= fabs(e->peaks_disc[k] / paper[k] - 1) <= 0.10;
    ok &= isnan(e->peaks_cont[2]);
    repro_claim_set(c, 1, ok ? REPRO_AGREES : REPRO_DIFFERS,
                    "each peak of the discrete (mid-span) receptance within 10 % of the paper's; "
                    "no pinned-pinned peak in the continuous model",
                    "the continuous model peaks at the 2nd resonance later than the discrete one; "
                    "the free-rail pinned-pinned frequency is given for reference",
                    "discrete, mid-span: %.0f, %.0f, %.0f Hz; continuous: %.0f, %.0f Hz, %s; "
                    "pinned-pinned (free rail, k = pi/d) %.0f Hz",
                    e->peaks_disc[0], e->peaks_disc[1], e->peaks_disc[2], e->peaks_cont[0],
                    e->peaks_cont[1],
                    isnan(e->peaks_cont[2]) ? "no peak at 800-1500 Hz" : "a peak at 800-1500 Hz",
                    e->f_pp);
    double gain = e->vf[0].rms_dB - e->vf[2].rms_dB;
    int ok2 = e->t2err.rms_dB <= 1.0 && e->t2err.max_dB <= 3.0 && gain < 0.3;
    char why[256];
    snprintf(why, sizeof why,
             "the irreducible error at 50 Hz comes from the non-causal hysteretic damping "
             "(model.md 2.6), which no real rational H(s) can match");
    repro_claim_set(c, 2, ok2 ? REPRO_AGREES : REPRO_DIFFERS,
                    "Table 2 rms error <= 1 dB and max <= 3 dB; going from 4 to 8 poles lowers "
                    "the rms error by < 0.3 dB",
                    why,
                    "Table 2 vs continuous track: rms %.2f dB, max %.2f dB (at %.0f Hz), max "
                    "phase %.1f deg; refit (n = 4) rms %.2f dB; vector fits n = 4/6/8: rms "
                    "%.3f/%.3f/%.3f dB",
                    e->t2err.rms_dB, e->t2err.max_dB, e->t2err.f_max_dB_Hz, e->t2err.max_deg,
                    e->fit4.rms_dB, e->vf[0].rms_dB, e->vf[1].rms_dB, e->vf[2].rms_dB);
}

int repro_track(repro_ctx *c)
{
    if (!repro_wanted(c, "fig02") && !repro_wanted(c, "fig03")) return 0;
    track_env e;
    memset(&e, 0, sizeof e);
    wr_error err = {0};
    repro_progress(c, "track receptance fits (Fig. 3, Table 2)");
    int rc = compute(c, &e, &err);
    if (rc) {
        wr_cli_error(REPRO_CMD, "track study: %s", err.msg);
    } else {
        if (repro_wanted(c, "fig02")) fig02(c, &e);
        if (repro_wanted(c, "fig03")) {
            fig03(c, &e);
            table2(c, &e);
        }
        claims(c, &e);
    }
    free(e.f);
    free(e.cont);
    return rc;
}
