/* Fuzz target: measured receptance CSV (header, then f_Hz,re_m_N,im_m_N), as `--track
 * FILE.csv` reads it. */
#include <math.h>

#include "fuzz_util.h"
#include "wrsim.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_as_file(data, size);
    wr_receptance *r = NULL;
    wr_error err = {0};
    int rc = wr_receptance_load_csv(path, &r, &err);
    if (rc == WR_OK) {
        FUZZ_CHECK(r && r->n >= 1);
        for (int i = 0; i < r->n; i++) {
            FUZZ_CHECK(r->f_Hz[i] > 0.0 && isfinite(r->f_Hz[i]));
            FUZZ_CHECK(isfinite(creal(r->alpha_m_N[i])) && isfinite(cimag(r->alpha_m_N[i])));
            if (i) FUZZ_CHECK(r->f_Hz[i] > r->f_Hz[i - 1]);
        }
    } else {
        FUZZ_CHECK(r == NULL && err.msg[0] != '\0');
    }
    wr_receptance_destroy(r);
    return 0;
}
