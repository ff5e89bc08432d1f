/*
 * repro: the paper's study from the library (wrsim/repro.h). Runs wr_repro_run in quick mode
 * on the figures named by argv[1] (default "fig04,fig05": the harmonic study, a second or
 * so), prints each claim's verdict and wrsim's value, and the size of each figure's tables.
 *     ./repro fig04,fig05
 */
#include <stdio.h>

#include "wrsim.h"

static int show(void *ctx, const char *msg)
{
    (void)ctx;
    fprintf(stderr, "  %s\n", msg);
    return 0; /* non-zero would stop the run */
}

int main(int argc, char **argv)
{
    wr_blas_serial(); /* the CLI's bytes whatever OPENBLAS_NUM_THREADS says */
    wr_repro_options o;
    wr_repro_options_default(&o);
    o.quick = 1;
    o.figures = argc > 1 ? argv[1] : "fig04,fig05";
    wr_repro_result *r = NULL;
    wr_error err = {0};
    if (wr_repro_run(&o, show, NULL, &r, &err)) {
        fprintf(stderr, "repro: %s\n", err.msg);
        return 2;
    }
    for (int i = 0; i < WR_REPRO_NCLAIMS; i++) {
        const wr_repro_claim *k = &r->claims[i];
        printf("claim %d %s%s: %s\n", k->id, wr_repro_verdict_str(k->verdict),
               k->reconstructed ? " (reconstructed input)" : "", k->wrsim);
    }
    for (int i = 0; i < r->nfigs; i++)
        for (int j = 0; j < r->figs[i].ntables; j++) {
            const wr_table *t = r->figs[i].tables[j];
            printf("table %s: %d rows x %d columns (%s, ...)\n", t->name, t->nrows, t->ncols,
                   t->cols[0].name);
        }
    wr_repro_result_destroy(r);
    return 0;
}
