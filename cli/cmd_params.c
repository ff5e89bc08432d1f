/* wrsim params: the effective model parameters, with units and derived quantities. */
#include <math.h>
#include <string.h>

#include "cli.h"

const char cli_params_summary[] = "print the effective model parameters with units";

static double wheel_load(const cli_mb *mb, const wr_wheel_params *wp, int j)
{
    return mb->loads.n ? mb->loads.v[j] : wp->load_N;
}

static void params_mb_text(const cli_mb *mb, const wr_wheel_params *wp)
{
    printf("wheel assembly:\n");
    printf("  unsprung mass M_w              %.6g kg\n", wp->mass_kg);
    for (int k = 0; k < wp->n_modes; k++)
        printf("  radial mode %-2d                 %.6g Hz, modal mass %.6g kg, damping ratio %.4g\n",
               k + 1, wp->modes[k].f_Hz, wp->modes[k].modal_mass_kg, wp->modes[k].damping_ratio);
    if (wp->bogie_mass_kg > 0) {
        printf("  primary suspension k_s, c_s    %.6g N/m, %.6g N s/m\n", wp->k_susp_N_m,
               wp->c_susp_N_s_m);
        printf("  bogie mass M_b                 %.6g kg (carries the static load)\n",
               wp->bogie_mass_kg);
        printf("  bogie on suspension            %.6g Hz  (sqrt(k_s (1/M_b + 1/M_w))/2pi)\n",
               wr_wheel_bogie_Hz(wp));
    } else {
        printf("  primary suspension, bogie      none\n");
    }
    printf("  |alpha_W| at 100 Hz, 1 kHz     %.6g, %.6g m/N\n",
           cabs(wr_wheel_receptance(wp, 2 * M_PI * 100.0)),
           cabs(wr_wheel_receptance(wp, 2 * M_PI * 1000.0)));
    printf("wheels                    %d\n", mb->wheels);
    for (int j = 0; j < mb->wheels; j++)
        printf("  wheel %-2d at %10.6g m   load %.6g N\n", j + 1, mb->pos[j] - mb->pos[0],
               wheel_load(mb, wp, j));
}

static void params_mb_json(const cli_mb *mb, const wr_wheel_params *wp)
{
    printf(",\n  \"wheel\": {\"mass_kg\": ");
    cli_json_num(stdout, wp->mass_kg);
    printf(", \"modes\": [");
    for (int k = 0; k < wp->n_modes; k++) {
        printf("%s{\"f_Hz\": ", k ? ", " : "");
        cli_json_num(stdout, wp->modes[k].f_Hz);
        printf(", \"modal_mass_kg\": ");
        cli_json_num(stdout, wp->modes[k].modal_mass_kg);
        printf(", \"damping_ratio\": ");
        cli_json_num(stdout, wp->modes[k].damping_ratio);
        printf("}");
    }
    printf("], \"suspension_stiffness_N_m\": ");
    cli_json_num(stdout, wp->k_susp_N_m);
    printf(", \"suspension_damping_N_s_m\": ");
    cli_json_num(stdout, wp->c_susp_N_s_m);
    printf(", \"bogie_mass_kg\": ");
    cli_json_num(stdout, wp->bogie_mass_kg);
    printf("},\n  \"n_wheels\": %d,\n  \"wheels\": [", mb->wheels);
    for (int j = 0; j < mb->wheels; j++) {
        printf("%s{\"index\": %d, \"position_m\": ", j ? ", " : "", j + 1);
        cli_json_num(stdout, mb->pos[j] - mb->pos[0]);
        printf(", \"load_N\": ");
        cli_json_num(stdout, wheel_load(mb, wp, j));
        printf("}");
    }
    printf("]");
}

/* The command's usage, description and examples (--help). */
static const cli_cmd cmd = {
    "params", "[model options]",
    "Prints the parameters every simulating command would use (defaults: TM 852 Tables 1\n"
    "and 2), after applying a case file and options, with derived quantities: static\n"
    "deflection u0, tangent stiffness K_t, track static receptance H(0) and the poles of H.\n"
    "For an exact --track it prints the rail section (with any --rail-* values), the\n"
    "supports (per metre, or per support for the discrete and finite tracks) and the fit.\n"
    "With the wheel options (--wheel-modes, --suspension-*, --bogie-mass) it prints the\n"
    "wheel so described (modes, suspension and bogie, |alpha_W| at 100 Hz and 1 kHz), and\n"
    "with --wheels N the position and load of every wheel.",
    "  wrsim params --load 50kN\n  wrsim params --case mycase.ini --json"};

int cli_params(int argc, char **argv)
{
    cli_model m;
    cli_model_defaults(&m);
    int json = 0;
    cli_optset s = {0};
    cli_model_options(&m, &s);
    cli_opt_add(&s, (cli_opt){"json", OPT_FLAG, Q_NUMBER, &json, NULL, "print JSON", NULL});
    cli_mb mb;
    cli_mb_options(&mb, &s, 0);
    int ex, rc = cli_parse(&cmd, &s, argc, argv, &ex);
    if (rc || ex) return rc;
    const int wheels_given = cli_mb_active(&mb, &s);
    if (wheels_given && (rc = cli_mb_check(&mb, &s, NAN, cmd.name))) return rc;
    if (wheels_given && mb.loads.n) m.sim.load_N = mb.loads.v[0];
    wr_wheel_params wp;
    if (wheels_given && (rc = cli_mb_wheel(&mb, &m, &wp, cmd.name))) return rc;
    wr_error werr = {0};
    if (wheels_given && wr_wheel_params_check(&wp, &werr)) {
        cli_error(cmd.name, "%s", werr.msg);
        return WR_EXIT_USAGE;
    }
    m.mb = wheels_given ? &mb : NULL; /* the model the studies run: its step limit */
    m.speed_m_s = NAN;                /* params has no --speed: fixed wheels */
    mb.time_track_id = WR_TIME_TRACK_AUTO; /* the studies' default (no --time-track here) */
    m.report_only = 1; /* the fit is what it reports, however good */
    if ((rc = cli_model_build(&m, cmd.name))) {
        cli_model_free(&m); /* a failed build may hold the state space */
        return rc;
    }
    wr_model_summary sm; /* u0, K_t, H(s), its poles, RK4's limit (issue 18) */
    wr_error err = {0};
    if ((rc = wr_model_summary_get(m.model, m.sim.dt_s, &sm, &err))) {
        cli_error(cmd.name, "%s", err.msg);
        cli_model_free(&m);
        return WR_EXIT_FAIL;
    }
    const double complex *p = sm.poles;
    const double H0 = sm.H0_m_N, u0 = sm.u0_m, K_t = sm.K_t_N_m, f_wc = sm.f_contact_Hz;
    const double lmax = sm.rk4_lambda_max_1_s, dt_max = sm.rk4_dt_max_s;
    const char *dt_from = cli_opt_given(&s, "dt") ? "--dt" : "the paper's step 0.2 s / 20480";
    if (json) {
        printf("{\n  \"load_N\": %.17g,\n  \"wheel_mass_kg\": %.17g,\n  \"hertz_constant_N_m1.5\": %.17g,\n"
               "  \"contact\": ", m.sim.load_N, m.sim.wheel_mass_kg, m.C_H);
        cli_json_str(stdout, m.contact);
        printf(",\n  \"dt_s\": %.17g,\n  \"dt_from\": \"%s\",\n  \"rk4_lambda_max_1_s\": ",
               m.sim.dt_s, dt_from);
        cli_json_num(stdout, lmax);
        printf(",\n  \"rk4_dt_max_s\": ");
        cli_json_num(stdout, dt_max);
        printf(",\n  \"rk4_stable\": %s,\n  \"track\": ",
               isnan(dt_max) ? "null" : m.sim.dt_s <= dt_max ? "true" : "false");
        cli_json_str(stdout, m.track); /* a file name may hold quotes or backslashes */
        printf(",\n  \"track_a\": [");
        for (int i = 0; i < m.tf.n; i++) printf("%s%.17g", i ? ", " : "", m.tf.a[i]);
        printf("],\n  \"track_b\": [");
        for (int i = 0; i <= m.tf.m; i++) printf("%s%.17g", i ? ", " : "", m.tf.b[i]);
        printf("],\n  \"u0_m\": %.17g,\n  \"K_t_N_m\": %.17g,\n  \"track_static_receptance_m_N\": %.17g,\n"
               "  \"wheel_contact_resonance_Hz\": %.17g,\n  \"poles\": [",
               u0, K_t, H0, f_wc);
        for (int i = 0; i < m.tf.n; i++) printf("%s[%.17g, %.17g]", i ? ", " : "", creal(p[i]), cimag(p[i]));
        printf("],\n  ");
        cli_track_json(stdout, &m);
        if (wheels_given) params_mb_json(&mb, &wp);
        printf("\n}\n");
    } else {
        printf("wheel mass M_w            %.6g kg\n", m.sim.wheel_mass_kg);
        printf("static load W             %.6g N\n", m.sim.load_N);
        printf("Hertz constant C_H        %.6g N/m^1.5\n", m.C_H);
        printf("contact law               %s\n", m.contact);
        if (isnan(dt_max))
            printf("RK4 time step (max) dt    %.6g s (%s; RK4's limit on this model not "
                   "computed)\n", m.sim.dt_s, dt_from);
        else
            printf("RK4 time step (max) dt    %.6g s (%s; RK4 stable up to %.4g s: |lambda| up to "
                   "%.4g 1/s%s)\n", m.sim.dt_s, dt_from, dt_max, lmax,
                   m.sim.dt_s <= dt_max ? "" : "; UNSTABLE at this step: --dt or --integrator exp");
        cli_track_print(stdout, &m);
        printf("track H(s) = B(s)/A(s)    m = %d, n = %d\n", m.tf.m, m.tf.n);
        for (int i = 0; i < m.tf.n; i++) printf("  a%-2d = %-14.6g s^-%d\n", i + 1, m.tf.a[i], i + 1);
        for (int i = 0; i <= m.tf.m; i++) printf("  b%-2d = %-14.6g m/N s^-%d\n", i + 1, m.tf.b[i], i + 1 + m.tf.n - m.tf.m - 1);
        printf("derived:\n");
        printf("  static contact deflection u0   %.6g m\n", u0);
        printf("  tangent contact stiffness K_t  %.6g N/m\n", K_t);
        printf("  track static receptance H(0)   %.6g m/N (stiffness %.6g N/m)\n", H0, 1 / H0);
        printf("  wheel on contact spring        %.6g Hz  (sqrt(K_t/M_w)/2pi)\n", f_wc);
        for (int i = 0; i < m.tf.n; i++) {
            double fp, zp;
            wr_pole_mode(p[i], &fp, &zp);
            printf("  pole %d  %+.6g %+.6gi rad/s  (|p|/2pi = %.5g Hz, zeta = %.3f)\n", i + 1,
                   creal(p[i]), cimag(p[i]), fp, zp);
        }
        if (wheels_given) params_mb_text(&mb, &wp);
    }
    cli_model_free(&m);
    return WR_EXIT_OK;
}
