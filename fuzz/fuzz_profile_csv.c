/* Fuzz target: measured roughness profile CSV (x_m / x_mm, then NAME_m / NAME_mm / NAME_um
 * columns), as `roughness --analyse` reads it, strict and with --resample; a profile that
 * loads is analysed (default bands). */
#include <math.h>

#include "fuzz_util.h"
#include "wrsim.h"

static void check(const wr_rough_profile *p)
{
    FUZZ_CHECK(p->n >= 2 && p->n_lines >= 1 && p->n_lines <= WR_PROFILE_MAX_LINES);
    FUZZ_CHECK(p->dx_m > 0.0 && isfinite(p->dx_m) && isfinite(p->x0_m));
    for (int l = 0; l < p->n_lines; l++)
        for (size_t i = 0; i < p->n; i++) FUZZ_CHECK(isfinite(p->r_m[l][i]));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_as_file(data, size);
    for (int k = 0; k < 2; k++) {
        wr_rough_load_params lp;
        wr_rough_load_params_default(&lp);
        lp.resample = k;
        wr_rough_profile *p = NULL;
        wr_error err = {0};
        int rc = wr_rough_profile_load(path, &lp, &p, &err);
        if (rc != WR_OK) {
            FUZZ_CHECK(p == NULL && err.msg[0] != '\0' && err.status == rc);
            continue;
        }
        check(p);
        wr_profile_analysis_params ap;
        wr_profile_analysis_params_default(&ap);
        wr_profile_spectrum ps;
        rc = wr_rough_profile_analyse(p, &ap, &ps, &err);
        if (rc == WR_OK) FUZZ_CHECK(ps.n_bands >= 1 && ps.n_lines == p->n_lines);
        else FUZZ_CHECK(err.msg[0] != '\0');
        wr_rough_profile_destroy(p);
    }
    return 0;
}
