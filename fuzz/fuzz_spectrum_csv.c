/* Fuzz target: roughness spectrum CSV (wavelength_m or f_Hz, level_dB_re_1um or filter_dB;
 * '# speed_m_s:' comment), loaded and mapped to 1/3-octave bands as `--spectrum FILE.csv`. */
#include <math.h>

#include "fuzz_util.h"
#include "wrsim.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_as_file(data, size);
    wr_rough_spectrum *s = NULL;
    wr_error err = {0};
    int rc = wr_rough_spectrum_load(path, &s, &err);
    if (rc != WR_OK) {
        FUZZ_CHECK(s == NULL && err.msg[0] != '\0');
        return 0;
    }
    FUZZ_CHECK(s->n >= 1);
    for (size_t i = 0; i < s->n; i++) {
        FUZZ_CHECK(s->x[i] > 0.0 && isfinite(s->x[i]) && isfinite(s->level_dB_re_1um[i]));
        if (i) FUZZ_CHECK(s->x[i] > s->x[i - 1]);
    }
    wr_band_spectrum b;
    int next = 0;
    if (wr_rough_to_bands(s, 30.0, 50.0, 5000.0, &b, &next, &err) == WR_OK) {
        double rms;
        FUZZ_CHECK(b.bands.n >= 1 && next >= 0 && next <= b.bands.n);
        (void)wr_band_spectrum_rms(&b, 250.0, 1e9, &rms, &err);
    }
    wr_rough_spectrum_destroy(s);
    return 0;
}
