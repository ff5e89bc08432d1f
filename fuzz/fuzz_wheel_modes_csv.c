/* Fuzz target: the wheel-modes CSV (f_Hz,modal_mass_kg,damping_ratio), as --wheel-modes reads
 * it; a file that loads gives modes within the documented ranges and a wheel subsystem. */
#include <math.h>

#include "fuzz_util.h"
#include "wrsim.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_as_file(data, size);
    wr_wheel_params wp;
    wr_wheel_params_default(&wp);
    wr_error err = {0};
    int rc = wr_wheel_modes_load_csv(path, &wp, &err);
    if (rc != WR_OK) {
        FUZZ_CHECK(err.msg[0] != '\0' && err.status == rc);
        return 0;
    }
    FUZZ_CHECK(wp.n_modes >= 1 && wp.n_modes <= WR_WHEEL_MAX_MODES);
    for (int n = 0; n < wp.n_modes; n++) {
        const wr_wheel_mode *m = &wp.modes[n];
        FUZZ_CHECK(m->f_Hz >= WR_WHEEL_MODE_FMIN_HZ && m->f_Hz <= WR_WHEEL_MODE_FMAX_HZ);
        FUZZ_CHECK(m->modal_mass_kg >= WR_WHEEL_MODE_MMIN_KG &&
                   m->modal_mass_kg <= WR_WHEEL_MODE_MMAX_KG);
        FUZZ_CHECK(m->damping_ratio >= 0 && m->damping_ratio < 1);
    }
    /* (infinite at an undamped mode's own frequency: not NaN) */
    FUZZ_CHECK(!isnan(cabs(wr_wheel_receptance(&wp, 2 * M_PI * 500.0))));
    return 0;
}
