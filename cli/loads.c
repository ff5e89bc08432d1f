/*
 * Several static loads (harmonic, sweep, random): the --load list and the command's model at
 * each load.
 */


#include "cli.h"

/* ---- several static loads (harmonic, sweep, random) ----------------------------------- */

void cli_load_option(cli_optset *s, cli_dlist *loads)
{
    cli_opt_remove(s, "load");
    cli_opt_add(s, (cli_opt){"load", OPT_DLIST, Q_FORCE, loads, "N[,N2,..]",
                           "static wheel load W (default 25000 N); several (25kN,50kN) give a row "
                           "per load with a load_N column", NULL});
}

/* The checks of load W (the step of the contact resonance, the law's tangent), into lin. */
static int load_check(const cli_model *m, double W, wr_contact *lin, const char *opt,
                      const char *cmd)
{
    wr_error err = {0};
    wr_sim_params sp = m->sim;
    sp.load_N = W;
    if (wr_sim_params_check(&sp, &err) || wr_contact_linearise(&m->law_nl, W, lin, &err)) {
        cli_error(cmd, "--%s %g N: %s", opt, W, err.msg);
        return WR_EXIT_USAGE;
    }
    double K_t = wr_contact_linear_stiffness(lin);
    if (wr_sim_check_contact_step(K_t, sp.wheel_mass_kg, sp.dt_s, &err)) {
        /* the library checks the step; the error names the load the user gave */
        cli_error(cmd, "--%s %g N: with C_H = %g N/m^1.5 %s", opt, W, m->C_H, err.msg);
        return WR_EXIT_USAGE;
    }
    return WR_EXIT_OK;
}

int cli_model_set_load(cli_model *m, double W, const char *opt, const char *cmd)
{
    wr_contact lin;
    int rc = load_check(m, W, &lin, opt, cmd);
    if (rc) return rc;
    /* the model is the one truth: its load, then the copies read from it */
    if (m->model && (rc = cli_model_load_(m, W, opt, cmd))) return rc;
    double K_t = wr_contact_linear_stiffness(&lin);
    m->sim.load_N = W;
    m->law_lin = lin;
    m->u0 = wr_contact_linear_deflection(&lin);
    m->K_t = K_t;
    return WR_EXIT_OK;
}

int cli_dlist_unique(const cli_dlist *l, const char *opt, const char *cmd)
{
    for (int j = 0; j < l->n; j++)
        for (int k = 0; k < j; k++)
            if (l->v[j] == l->v[k]) {
                cli_error(cmd, "--%s: %g given twice", opt, l->v[j]);
                return WR_EXIT_USAGE;
            }
    return WR_EXIT_OK;
}

int cli_model_build_loads(cli_model *m, const cli_dlist *loads, const char *opt,
                             const char *cmd)
{
    int rc = cli_dlist_unique(loads, opt, cmd);
    if (rc) return rc;
    wr_contact lin;
    m->sim.load_N = loads->v[0];
    if ((rc = cli_model_build(m, cmd))) {
        cli_model_free(m); /* a failed build may hold the state space */
        return rc;
    }
    /* every load checked before anything runs; the model stays at the first */
    for (int l = 1; l < loads->n && !rc; l++) rc = load_check(m, loads->v[l], &lin, opt, cmd);
    if (!rc) rc = cli_model_set_load(m, loads->v[0], opt, cmd);
    if (rc) cli_model_free(m);
    return rc;
}
