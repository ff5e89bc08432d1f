/*
 * The track of TM 852 section 2: Fig. 2 (point receptance of the continuously and the
 * discretely supported Timoshenko track, force at mid-span), Fig. 3 (continuous track against
 * the 4th-order MDOF model H(s)) and Table 2 (the paper's coefficients beside wrsim's refit),
 * claims 1 and 2.
 *
 * Receptances: wr_track_continuous_receptance (exact, model.md 2.4) and
 * wr_track_discrete_receptance (method B, exact periodic support with a verified adaptive
 * quadrature, model.md 3.2), Table 1 parameters. Fits: wr_fit over REPRO_FIT_POINTS
 * log-spaced points 50-5000 Hz with relative-error weights (model.md 4.3): invfreqs-style
 * (SK + Gauss-Newton) for the m = 3, n = 4 refit of Table 2, and vector fitting for the
 * "higher orders" comparison (n = 4, 6, 8), which stays well conditioned at high order.
 * Peaks: wr_peak_in (the largest local maximum of |h| in a window) on the plotted grid.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "repro/repro_internal.h"

#define REPRO_TRACK_POINTS 400
#define REPRO_TRACK_POINTS_QUICK 120
#define REPRO_FIT_POINTS 300

typedef struct track_env {
    int n;
    double *f, *mag_cont, *mag_disc;
    wr_complex *cont, *disc, *t2, *refit;
    wr_tf table2;
    wr_fit_result fit4, vf[3];        /* invfreqs n = 4; VF n = 4, 6, 8 */
    wr_fit_result t2err;              /* Table 2 against the continuous track */
    double peaks_disc[3], peaks_cont[3], f_pp;
} track_env;

static const int VF_ORDERS[3] = {4, 6, 8};

static double deg(wr_complex z) { return carg(z) * 180.0 / M_PI; }

static int compute(repro_run *run, track_env *e, wr_error *err)
{
    int rc;
    wr_track_continuous tc;
    wr_track_discrete td;
    wr_track_continuous_default(&tc);
    wr_track_discrete_default(&td);
    wr_tf_table2(&e->table2);
    e->n = run->o.quick ? REPRO_TRACK_POINTS_QUICK : REPRO_TRACK_POINTS;
    int nalloc = e->n > REPRO_FIT_POINTS ? e->n : REPRO_FIT_POINTS;
    e->f = malloc(sizeof(double) * (size_t)nalloc * 4);
    e->cont = malloc(sizeof(wr_complex) * (size_t)nalloc * 5);
    if (!e->f || !e->cont) return wr_error_set(err, WR_ENOMEM, "out of memory (track)");
    e->disc = e->cont + nalloc;
    e->t2 = e->disc + nalloc;
    e->refit = e->t2 + nalloc;
    double *ff = e->f + nalloc;
    e->mag_cont = ff + nalloc;
    e->mag_disc = e->mag_cont + nalloc;
    wr_complex *hf = e->refit + nalloc;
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
    if (wr_rp_progress(run, "track receptances (Figs 2, 3): %d frequencies", e->n))
        return WR_ESTOP;
    int fail = 0;
    wr_error first = {0};
#pragma omp parallel for schedule(dynamic, 4) num_threads(wr_get_num_threads())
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
    for (int i = 0; i < e->n; i++) {
        e->mag_cont[i] = cabs(e->cont[i]);
        e->mag_disc[i] = cabs(e->disc[i]);
    }
    const double win[3][2] = {{50, 200}, {300, 800}, {800, 1500}};
    for (int k = 0; k < 3; k++) {
        e->peaks_disc[k] = wr_peak_in(e->f, e->mag_disc, e->n, win[k][0], win[k][1], NULL);
        e->peaks_cont[k] = wr_peak_in(e->f, e->mag_cont, e->n, win[k][0], win[k][1], NULL);
    }
    if ((rc = wr_rail_pinned_pinned_Hz(&td.rail, td.d_m, &e->f_pp, err))) return rc;
    wr_rp_param(run, "track: Table 1 Timoshenko rail, two-layer support; discrete model method B, "
                     "d = %.2f m, force at mid-span, quadrature tolerance %.0e; %d frequencies "
                     "(log) 50 Hz - 5 kHz; fits over %d log-spaced points, weights 1/|h|^2",
                td.d_m, td.rel_tol, e->n, REPRO_FIT_POINTS);
    return WR_OK;
}

static void fig02(repro_run *run, track_env *e)
{
    wr_repro_figure *fig = wr_rp_fig_new(run, "fig02",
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
    wr_table *t = wr_rp_table(run, fig, "fig02.csv", NULL,
                              "f_Hz,continuous_mag_m_N,continuous_phase_deg,discrete_midspan_mag_m_N,"
                              "discrete_midspan_phase_deg,continuous_re_m_N,continuous_im_m_N,"
                              "discrete_midspan_re_m_N,discrete_midspan_im_m_N",
                              "%.6f,%.6e,%.4f,%.6e,%.4f,%.8e,%.8e,%.8e,%.8e");
    for (int i = 0; t && i < e->n; i++)
        wr_rp_row(run, t,
                  (double[]){e->f[i], cabs(e->cont[i]), deg(e->cont[i]), cabs(e->disc[i]),
                             deg(e->disc[i]), creal(e->cont[i]), cimag(e->cont[i]),
                             creal(e->disc[i]), cimag(e->disc[i])});
}

static void fig03(repro_run *run, track_env *e)
{
    wr_repro_figure *fig = wr_rp_fig_new(run, "fig03",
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
    wr_table *t = wr_rp_table(run, fig, "fig03.csv", NULL,
                              "f_Hz,continuous_mag_m_N,continuous_phase_deg,table2_mag_m_N,"
                              "table2_phase_deg,refit_mag_m_N,refit_phase_deg",
                              "%.6f,%.6e,%.4f,%.6e,%.4f,%.6e,%.4f");
    for (int i = 0; t && i < e->n; i++)
        wr_rp_row(run, t,
                  (double[]){e->f[i], cabs(e->cont[i]), deg(e->cont[i]), cabs(e->t2[i]),
                             deg(e->t2[i]), cabs(e->refit[i]), deg(e->refit[i])});
}

/* Table 2 beside the refit (table2.csv) and the fit errors (table2_fit, no file of its own:
 * rows Table 2, the refit, vector fits n = 4, 6, 8). */
static void table2(repro_run *run, track_env *e)
{
    wr_table *t = wr_rp_table(run, NULL, "table2.csv", NULL,
                              "coefficient,unit,paper_table2,wrsim_refit,refit_over_paper",
                              "%s,%s,%.6g,%.6g,%.4f");
    static const char *ua[4] = {"s^-1", "s^-2", "s^-3", "s^-4"};
    static const char *ub[4] = {"m N^-1 s^-1", "m N^-1 s^-2", "m N^-1 s^-3", "m N^-1 s^-4"};
    const wr_tf *p = &e->table2, *r = &e->fit4.tf;
    for (int k = 0; t && k < 8; k++) {
        int isb = k >= 4, j = k % 4;
        double pv = isb ? p->b[j] : p->a[j], rv = isb ? r->b[j] : r->a[j];
        int row = wr_rp_row(run, t, (double[]){0, 0, pv, rv, rv / pv});
        char name[8];
        snprintf(name, sizeof name, "%c%d", isb ? 'b' : 'a', j + 1);
        wr_rp_text(run, t, row, 0, name);
        wr_rp_text(run, t, row, 1, isb ? ub[j] : ua[j]);
    }
    wr_table *f = wr_rp_table(run, NULL, NULL, "table2_fit",
                              "model,n,fit_points,rms_dB,max_dB,f_max_dB_Hz,rms_deg,max_deg",
                              "%s,%.0f,%.0f,%.6g,%.6g,%.6g,%.6g,%.6g");
    const wr_fit_result *fr[5] = {&e->t2err, &e->fit4, &e->vf[0], &e->vf[1], &e->vf[2]};
    static const char *names[5] = {"table2", "refit", "vector_fit", "vector_fit", "vector_fit"};
    const int order[5] = {4, 4, VF_ORDERS[0], VF_ORDERS[1], VF_ORDERS[2]};
    for (int k = 0; f && k < 5; k++) {
        int row = wr_rp_row(run, f,
                            (double[]){0, order[k], REPRO_FIT_POINTS, fr[k]->rms_dB,
                                       fr[k]->max_dB, fr[k]->f_max_dB_Hz, fr[k]->rms_deg,
                                       fr[k]->max_deg});
        wr_rp_text(run, f, row, 0, names[k]);
    }
}

static void claims(repro_run *run, track_env *e)
{
    const double paper[3] = {80, 520, 1050};
    int ok = 1;
    for (int k = 0; k < 3; k++) ok &= fabs(e->peaks_disc[k] / paper[k] - 1) <= 0.10;
    ok &= isnan(e->peaks_cont[2]);
    wr_rp_claim_set(run, 1, ok ? WR_REPRO_AGREES : WR_REPRO_DIFFERS,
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
    wr_rp_claim_values(run, 1, 6,
                       (const char *const[]){"peak1_discrete_Hz", "peak2_discrete_Hz",
                         "peak3_discrete_Hz", "peak1_continuous_Hz", "peak2_continuous_Hz",
                         "pinned_pinned_Hz"},
                       (const double[]){e->peaks_disc[0], e->peaks_disc[1], e->peaks_disc[2],
                         e->peaks_cont[0], e->peaks_cont[1], e->f_pp});
    double gain = e->vf[0].rms_dB - e->vf[2].rms_dB;
    int ok2 = e->t2err.rms_dB <= 1.0 && e->t2err.max_dB <= 3.0 && gain < 0.3;
    wr_rp_claim_set(run, 2, ok2 ? WR_REPRO_AGREES : WR_REPRO_DIFFERS,
                    "Table 2 rms error <= 1 dB and max <= 3 dB; going from 4 to 8 poles lowers "
                    "the rms error by < 0.3 dB",
                    "the irreducible error at 50 Hz comes from the non-causal hysteretic damping "
                    "(model.md 2.6), which no real rational H(s) can match",
                    "Table 2 vs continuous track: rms %.2f dB, max %.2f dB (at %.0f Hz), max "
                    "phase %.1f deg; refit (n = 4) rms %.2f dB; vector fits n = 4/6/8: rms "
                    "%.3f/%.3f/%.3f dB",
                    e->t2err.rms_dB, e->t2err.max_dB, e->t2err.f_max_dB_Hz, e->t2err.max_deg,
                    e->fit4.rms_dB, e->vf[0].rms_dB, e->vf[1].rms_dB, e->vf[2].rms_dB);
    wr_rp_claim_values(run, 2, 6,
                       (const char *const[]){"table2_rms_dB", "table2_max_dB",
                         "table2_max_phase_deg", "refit_rms_dB", "vf4_rms_dB", "vf8_rms_dB"},
                       (const double[]){e->t2err.rms_dB, e->t2err.max_dB, e->t2err.max_deg,
                         e->fit4.rms_dB, e->vf[0].rms_dB, e->vf[2].rms_dB});
}

int wr_rp_track(repro_run *run, wr_error *err)
{
    if (!wr_rp_wanted(run, "fig02") && !wr_rp_wanted(run, "fig03")) return WR_OK;
    track_env e;
    memset(&e, 0, sizeof e);
    int rc = wr_rp_progress(run, "track receptance fits (Fig. 3, Table 2)") ? WR_ESTOP
                                                                             : compute(run, &e, err);
    if (!rc) {
        if (wr_rp_wanted(run, "fig02")) fig02(run, &e);
        if (wr_rp_wanted(run, "fig03")) {
            fig03(run, &e);
            table2(run, &e);
        }
        claims(run, &e);
    }
    free(e.f);
    free(e.cont);
    return rc;
}
