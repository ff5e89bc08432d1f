/*
 * Track options of the CLI: exact receptance models (continuous, discrete), saved fits
 * (JSON) and measured receptances (CSV), and the on-the-fly rational fit that turns any of
 * them into the state-space track the time-domain simulation needs.
 *
 * Defaults: TM 852 Table 1. The continuous track and measured CSV are fitted like the paper
 * (invfreqs, m = 3, n = 4, 50-5000 Hz); the discrete track needs a higher order to capture
 * the pinned-pinned resonance (vector fitting, 16 poles by default).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cli.h"

void wr_cli_track_defaults(wr_cli_track_opts *t)
{
    memset(t, 0, sizeof *t);
    t->position = "midspan";
    t->beam = "timoshenko";
    t->rail = "TM852";
    t->rail_eta = NAN;
    wr_foundation_default(&t->fdn);
    t->layers = t->fdn.layers;
    t->d_m = 0.6;
    t->fit_method = NULL;
    t->fit_num = -1;
    t->fit_den = -1;
    t->fit_fmin_Hz = 50.0;
    t->fit_fmax_Hz = 5000.0;
    t->fit_points = 300;
}

void wr_cli_track_options(wr_cli_track_opts *t, wr_optset *s, int with_fit)
{
    wr_opt_add(s, (wr_opt){"rail", OPT_STRING, Q_NUMBER, &t->rail, "NAME", "rail section: TM852 (Table 1, default), UIC60/60E1, UIC54/54E1", NULL});
    wr_opt_add(s, (wr_opt){"beam", OPT_STRING, Q_NUMBER, &t->beam, "timoshenko|euler", "rail beam theory (default timoshenko)", NULL});
    wr_opt_add(s, (wr_opt){"rail-loss-factor", OPT_DOUBLE, Q_NUMBER, &t->rail_eta, "ETA", "rail loss factor (default 0.01)", NULL});
    wr_opt_add(s, (wr_opt){"supports", OPT_INT, Q_NUMBER, &t->layers, "1|2", "support layers: 2 = pad-sleeper-ballast (default), 1 = pad on rigid base", NULL});
    wr_opt_add(s, (wr_opt){"pad-stiffness", OPT_DOUBLE, Q_STIFF_PM, &t->fdn.k_pad_N_m2, "N/m2", "pad stiffness per metre (default 5.83e8 N/m^2)", NULL});
    wr_opt_add(s, (wr_opt){"pad-loss-factor", OPT_DOUBLE, Q_NUMBER, &t->fdn.eta_pad, "ETA", "pad loss factor (default 0.25)", NULL});
    wr_opt_add(s, (wr_opt){"pad-damping", OPT_DOUBLE, Q_DAMP_PM, &t->fdn.c_pad_N_s_m2, "Ns/m2", "pad viscous damping per metre (default 0)", NULL});
    wr_opt_add(s, (wr_opt){"sleeper-mass", OPT_DOUBLE, Q_MASS_PM, &t->fdn.m_sleeper_kg_m, "KG/M", "sleeper mass per metre of rail (default 270 kg/m)", NULL});
    wr_opt_add(s, (wr_opt){"ballast-stiffness", OPT_DOUBLE, Q_STIFF_PM, &t->fdn.k_ballast_N_m2, "N/m2", "ballast stiffness per metre (default 8.33e7 N/m^2)", NULL});
    wr_opt_add(s, (wr_opt){"ballast-loss-factor", OPT_DOUBLE, Q_NUMBER, &t->fdn.eta_ballast, "ETA", "ballast loss factor (default 1.0)", NULL});
    wr_opt_add(s, (wr_opt){"ballast-damping", OPT_DOUBLE, Q_DAMP_PM, &t->fdn.c_ballast_N_s_m2, "Ns/m2", "ballast viscous damping per metre (default 0)", NULL});
    wr_opt_add(s, (wr_opt){"sleeper-spacing", OPT_DOUBLE, Q_LENGTH, &t->d_m, "M", "sleeper spacing d of the discrete track (default 0.6 m)", NULL});
    wr_opt_add(s, (wr_opt){"position", OPT_STRING, Q_NUMBER, &t->position, "midspan|sleeper|X", "discrete track: force position in the bay (X in m from a sleeper)", NULL});
    if (!with_fit) return;
    wr_opt_add(s, (wr_opt){"fit-method", OPT_STRING, Q_NUMBER, &t->fit_method, "invfreqs|vf", "how a receptance is fitted for the time domain (default invfreqs; vf for discrete)", NULL});
    wr_opt_add(s, (wr_opt){"fit-num", OPT_INT, Q_NUMBER, &t->fit_num, "M", "numerator order of the fit (default 3; discrete 15)", NULL});
    wr_opt_add(s, (wr_opt){"fit-den", OPT_INT, Q_NUMBER, &t->fit_den, "N", "denominator order of the fit (default 4; discrete 16)", NULL});
    wr_opt_add(s, (wr_opt){"fit-fmin", OPT_DOUBLE, Q_FREQ, &t->fit_fmin_Hz, "HZ", "lowest fitted frequency (default 50 Hz)", NULL});
    wr_opt_add(s, (wr_opt){"fit-fmax", OPT_DOUBLE, Q_FREQ, &t->fit_fmax_Hz, "HZ", "highest fitted frequency (default 5000 Hz)", NULL});
    wr_opt_add(s, (wr_opt){"fit-points", OPT_INT, Q_NUMBER, &t->fit_points, "N", "log-spaced points fitted (default 300)", NULL});
}

int wr_cli_is_path(const char *name) { return strchr(name, '.') || strchr(name, '/'); }

int wr_cli_track_exact(const wr_cli_track_opts *t, const char *name, const wr_tf *tf,
                       wr_track_model *tm, const char *cmd)
{
    wr_error err = {0};
    wr_track_kind kind;
    if (!strcmp(name, "continuous")) kind = WR_TRACK_CONTINUOUS;
    else if (!strcmp(name, "discrete")) kind = WR_TRACK_DISCRETE;
    else if (!strcmp(name, "mdof")) kind = WR_TRACK_RATIONAL;
    else {
        wr_cli_error(cmd, "--track %s: unknown track (mdof, continuous, discrete, FILE.json or FILE.csv)", name);
        return WR_EXIT_USAGE;
    }
    wr_track_model_default(tm, kind);
    if (tf) tm->tf = *tf;
    wr_rail rail;
    if (wr_rail_section(t->rail, &rail, &err)) {
        wr_cli_error(cmd, "--rail: %s", err.msg);
        return WR_EXIT_USAGE;
    }
    if (!strcasecmp(t->beam, "euler") || !strcasecmp(t->beam, "euler-bernoulli"))
        rail.beam = WR_BEAM_EULER_BERNOULLI;
    else if (!strcasecmp(t->beam, "timoshenko"))
        rail.beam = WR_BEAM_TIMOSHENKO;
    else {
        wr_cli_error(cmd, "--beam %s: unknown beam theory (timoshenko or euler)", t->beam);
        return WR_EXIT_USAGE;
    }
    if (!isnan(t->rail_eta)) rail.eta = t->rail_eta;
    wr_foundation fdn = t->fdn;
    fdn.layers = t->layers;
    if (kind == WR_TRACK_CONTINUOUS) {
        tm->continuous.rail = rail;
        tm->continuous.foundation = fdn;
    } else if (kind == WR_TRACK_DISCRETE) {
        tm->discrete.rail = rail;
        tm->discrete.d_m = t->d_m;
        if (wr_check_positive(&err, "sleeper spacing d", t->d_m, "m") ||
            wr_support_from_foundation(&fdn, t->d_m, &tm->discrete.support, &err)) {
            wr_cli_error(cmd, "%s", err.msg);
            return WR_EXIT_USAGE;
        }
        if (!strcmp(t->position, "midspan")) tm->x_m = 0.5 * t->d_m;
        else if (!strcmp(t->position, "sleeper")) tm->x_m = 0.0;
        else {
            char msg[256];
            if (wr_cli_quantity(t->position, Q_LENGTH, &tm->x_m, msg, sizeof msg)) {
                wr_cli_error(cmd, "--position %s: %s (midspan, sleeper or a distance in m)", t->position, msg);
                return WR_EXIT_USAGE;
            }
        }
    }
    if (wr_track_model_check(tm, &err)) {
        wr_cli_error(cmd, "track: %s", err.msg);
        return WR_EXIT_USAGE;
    }
    return WR_EXIT_OK;
}

int wr_cli_track_fit(const wr_cli_track_opts *t, int discrete, int npts, const double *f_Hz,
                     const double complex *h, wr_fit_result *fit, const char *cmd)
{
    wr_fit_params fp;
    wr_fit_params_default(&fp);
    const char *method = t->fit_method ? t->fit_method : (discrete ? "vf" : "invfreqs");
    if (!strcmp(method, "vf") || !strcmp(method, "vector")) fp.method = WR_FIT_VECTOR;
    else if (!strcmp(method, "invfreqs")) fp.method = WR_FIT_INVFREQS;
    else {
        wr_cli_error(cmd, "--fit-method %s: unknown (invfreqs or vf)", method);
        return WR_EXIT_USAGE;
    }
    if (t->fit_den == 0 || t->fit_den < -1 || t->fit_num < -1) { /* -1: not given (default) */
        wr_cli_error(cmd, "--fit-den %d / --fit-num %d: the orders must be >= 1 and >= 0",
                     t->fit_den, t->fit_num);
        return WR_EXIT_USAGE;
    }
    fp.n = t->fit_den > 0 ? t->fit_den : (discrete ? 16 : 4);
    fp.m = t->fit_num >= 0 ? t->fit_num : fp.n - 1;
    wr_error err = {0};
    int rc = wr_fit(&fp, npts, f_Hz, h, fit, &err);
    if (rc) {
        wr_cli_error(cmd, "fit (%s, m = %d, n = %d): %s", method, fp.m, fp.n, err.msg);
        return rc == WR_EINVAL ? WR_EXIT_USAGE : WR_EXIT_FAIL;
    }
    return WR_EXIT_OK;
}
