/* Fuzz target: roughness series CSV (t_s / x_m, roughness_m / roughness_um), as
 * `--roughness-file` reads it; without and with a train speed. */
#include <math.h>

#include "fuzz_util.h"
#include "wrsim.h"

static void check(const wr_rough_series *s)
{
    FUZZ_CHECK(s->n >= 2 && s->r_m);
    FUZZ_CHECK(s->dt_s > 0.0 && isfinite(s->dt_s) && isfinite(s->t0_s));
    FUZZ_CHECK(isfinite(s->fs_Hz) && s->fs_Hz > 0.0 && isfinite(s->period_s));
    for (size_t i = 0; i < s->n; i++) FUZZ_CHECK(isfinite(s->r_m[i]));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_as_file(data, size);
    const double speeds[2] = {(double)NAN, 27.5};
    for (int k = 0; k < 2; k++) {
        wr_rough_series *s = NULL;
        wr_error err = {0};
        int rc = wr_rough_series_load_speed(path, speeds[k], 1e-6, &s, &err);
        if (rc == WR_OK) check(s);
        else FUZZ_CHECK(s == NULL && err.msg[0] != '\0' && err.status == rc);
        wr_rough_series_destroy(s);
    }
    return 0;
}
