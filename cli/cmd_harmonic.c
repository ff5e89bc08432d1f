/* wrsim harmonic: one harmonic-roughness case run to periodic steady state (TM 852 3). */
#include <math.h>
#include <string.h>

#include "cli.h"

const char wr_cli_harmonic_summary[] = "one harmonic-roughness run to steady state (TM 852 §3)";

int wr_cli_harmonic(int argc, char **argv)
{
    static const wr_cmd cmd = {
        "harmonic", "--freq HZ [options]",
        "Roughness r = R sin(2 pi f t) with R = 10 um x (1000 Hz/f) x scale (TM 852 Fig. 4), or\n"
        "--amplitude R. Runs eq. (7) by RK4 from static equilibrium until the response is\n"
        "periodic (period-to-period change, extrapolated geometrically, below --tol), then\n"
        "reports the steady-state force statistics; the non-linear Hertz contact by default.\n"
        "A case that does not settle within --t-max is an error (exit 2, nothing written).",
        "  wrsim harmonic --load 25000 --freq 180 --json\n"
        "  wrsim harmonic --load 25kN --freq 80 --amp-scale 3 --out bounce.csv"};
    wr_cli_model m;
    wr_cli_model_defaults(&m);
    wr_harmonic_params hp;
    wr_harmonic_params_default(&hp);
    double freq = NAN, amp = NAN, scale = 1.0;
    const char *out = NULL;
    int json = 0;
    wr_optset s = {0};
    wr_opt_add(&s, (wr_opt){"freq", OPT_DOUBLE, Q_FREQ, &freq, "HZ", "roughness frequency (required)", NULL});
    wr_opt_add(&s, (wr_opt){"amp-scale", OPT_DOUBLE, Q_NUMBER, &scale, "X", "factor on the Fig. 4 amplitude (default 1; the paper also uses 3)", NULL});
    wr_opt_add(&s, (wr_opt){"amplitude", OPT_DOUBLE, Q_LENGTH, &amp, "M", "roughness amplitude R, overriding Fig. 4", NULL});
    wr_cli_model_options(&m, &s);
    wr_opt_add(&s, (wr_opt){"steps-per-period", OPT_INT, Q_NUMBER, &hp.min_steps_per_period, "N", "at least N RK4 steps per period (default 128)", NULL});
    wr_opt_add(&s, (wr_opt){"tol", OPT_DOUBLE, Q_NUMBER, &hp.tol, "X", "steady-state tolerance, relative to the force range (default 1e-7)", NULL});
    wr_opt_add(&s, (wr_opt){"t-max", OPT_DOUBLE, Q_TIME, &hp.t_max_s, "S", "give up after this simulated time (default 10 s)", NULL});
    wr_opt_add(&s, (wr_opt){"periods", OPT_INT, Q_NUMBER, &hp.history_periods, "N", "periods of steady-state history written by --out (default 2)", NULL});
    wr_opt_add(&s, (wr_opt){"out", OPT_STRING, Q_NUMBER, &out, "FILE.csv", "write the time history (t_s,roughness_m,wheel_m,rail_m,deflection_m,force_N)", NULL});
    wr_opt_add(&s, (wr_opt){"json", OPT_FLAG, Q_NUMBER, &json, NULL, "print a JSON summary on stdout", NULL});
    int ex, rc = wr_cli_parse(&cmd, &s, argc, argv, &ex);
    if (rc || ex) return rc;
    if (isnan(freq)) {
        wr_cli_error(cmd.name, "--freq is required (roughness frequency in Hz)");
        return WR_EXIT_USAGE;
    }
    if (!(freq > 0) || !isfinite(freq)) {
        wr_cli_error(cmd.name, "--freq %g Hz: must be a positive frequency", freq);
        return WR_EXIT_USAGE;
    }
    if ((rc = wr_cli_model_build(&m, cmd.name))) return rc;
    hp.sim = m.sim;
    hp.freq_Hz = freq;
    hp.amplitude_m = isnan(amp) ? wr_fig4_amplitude_m(freq, scale) : amp;
    if (!(scale > 0) || !isfinite(scale) || !(hp.amplitude_m > 0) || !isfinite(hp.amplitude_m)) {
        wr_cli_error(cmd.name, "roughness amplitude %g m (--amp-scale %g): must be positive",
                     hp.amplitude_m, scale);
        wr_cli_model_free(&m);
        return WR_EXIT_USAGE;
    }
    if (out && hp.history_periods < 1) {
        wr_cli_error(cmd.name, "--periods %d: --out needs at least 1 period of history",
                     hp.history_periods);
        wr_cli_model_free(&m);
        return WR_EXIT_USAGE;
    }
    if (wr_cli_validate_only()) { /* wrsim batch: inputs checked, nothing computed */
        wr_cli_model_free(&m);
        return WR_EXIT_OK;
    }
    wr_out o;
    FILE *hf = NULL;
    if (out) {
        if (wr_out_open(&o, out, cmd.name)) {
            wr_cli_model_free(&m);
            return WR_EXIT_FAIL;
        }
        hf = o.fp;
        fprintf(hf, WR_CLI_HISTORY_HEADER "\n");
    }
    wr_harmonic_result r;
    wr_error err = {0};
    rc = wr_harmonic_run(&hp, wr_cli_model_law(&m), &m.ops, &r, hf ? wr_cli_history_row : NULL, hf, &err);
    if (!rc && !r.converged) {
        wr_cli_error(cmd.name,
                     "no periodic steady state within --t-max %g s (period-to-period residual "
                     "%.3g, mean force %.6g N for W = %.6g N): nothing written; raise --t-max or "
                     "check the case",
                     hp.t_max_s, r.residual, r.mean_force_N, m.sim.load_N);
        if (out) wr_out_abort(&o);
        wr_cli_model_free(&m);
        return WR_EXIT_FAIL;
    }
    if (rc) {
        wr_cli_error(cmd.name, "%s", err.msg);
        if (out) wr_out_abort(&o);
        wr_cli_model_free(&m);
        return rc == WR_EINVAL ? WR_EXIT_USAGE : WR_EXIT_FAIL;
    }
    if (out && wr_out_commit(&o, cmd.name)) {
        wr_cli_model_free(&m);
        return WR_EXIT_FAIL;
    }
    wr_eq1 q;
    wr_eq1_eval(freq, m.sim.wheel_mass_kg, m.K_t, wr_cli_model_alpha_R(&m, freq), &q, &err);
    double f_eq1 = cabs(q.F_over_R) * hp.amplitude_m;
    if (json) {
        printf("{\n  ");
        wr_cli_track_json(stdout, &m);
        printf(",\n  \"freq_Hz\": ");
        wr_json_num(stdout, freq);
        printf(",\n  \"load_N\": ");
        wr_json_num(stdout, m.sim.load_N);
        printf(",\n  \"contact\": \"%s\",\n  \"roughness_amplitude_m\": ", m.contact);
        wr_json_num(stdout, hp.amplitude_m);
        const struct { const char *k; double v; } f[] = {
            {"max_dynamic_force_N", r.max_dynamic_force_N}, {"max_force_N", r.max_force_N},
            {"min_force_N", r.min_force_N}, {"mean_force_N", r.mean_force_N},
            {"loss_of_contact_fraction", r.loss_of_contact_fraction},
            {"separations_per_period", r.separations_per_period},
            {"deflection_over_roughness", r.deflection_over_roughness},
            {"wheel_amplitude_m", r.wheel_amplitude_m}, {"rail_amplitude_m", r.rail_amplitude_m},
            {"max_force_eq1_N", f_eq1}, {"deflection_over_roughness_eq1", cabs(q.U_over_R)},
            {"u0_m", m.u0}, {"K_t_N_m", m.K_t}, {"dt_s", r.dt_s},
            {"t_steady_s", r.t_steady_s}, {"steady_state_residual", r.residual}};
        for (size_t i = 0; i < sizeof f / sizeof *f; i++) {
            printf(",\n  \"%s\": ", f[i].k);
            wr_json_num(stdout, f[i].v);
        }
        printf(",\n  \"steps_per_period\": %d,\n  \"converged\": %s,\n  \"period_multiple\": %d,\n"
               "  \"harmonics\": [", r.steps_per_period, r.converged ? "true" : "false",
               r.period_multiple);
        for (int k = 0; k < WR_HARMONIC_NHARM; k++) {
            printf("%s{\"f_Hz\": ", k ? ", " : "");
            wr_json_num(stdout, (k + 1) * freq);
            printf(", \"amplitude_N\": ");
            wr_json_num(stdout, r.harmonic_N[k]);
            printf("}");
        }
        printf("]\n}\n");
    } else {
        printf("harmonic roughness %.4g Hz, amplitude %.4g um, load %.6g N, %s contact\n", freq,
               hp.amplitude_m * 1e6, m.sim.load_N, m.contact);
        printf("  steady state %s after %.4g s (%d steps/period, dt %.4g s, response period %d T)\n",
               r.converged ? "reached" : "NOT reached", r.t_steady_s, r.steps_per_period, r.dt_s,
               r.period_multiple);
        printf("  max dynamic force      %.6g N   (eq. 1, linear: %.6g N)\n", r.max_dynamic_force_N, f_eq1);
        printf("  min force              %.6g N\n", r.min_force_N);
        printf("  loss of contact        %.4g %% of the time\n", 100 * r.loss_of_contact_fraction);
        printf("  deflection/roughness   %.4g    (eq. 1: %.4g)\n", r.deflection_over_roughness, cabs(q.U_over_R));
        printf("  harmonics (N)         ");
        for (int k = 0; k < WR_HARMONIC_NHARM; k++) printf(" %df: %.4g", k + 1, r.harmonic_N[k]);
        printf("\n");
    }
    wr_cli_model_free(&m);
    return WR_EXIT_OK;
}
