/* Fuzz target: spectrum expressions "A+B+..." of built-in names (the `--spectrum` argument).
 * Terms that name files ('/' or '.csv') are skipped: the fuzzer must not open arbitrary
 * paths; the file format has its own target (fuzz_spectrum_csv). The first byte picks the
 * speed (none or one of three). */
#include <math.h>

#include "fuzz_util.h"
#include "wrsim.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1) return 0;
    char *spec = fuzz_as_string(data + 1, size - 1, 4096);
    if (!spec) return 0;
    if (strchr(spec, '/') || strstr(spec, ".csv")) {
        free(spec);
        return 0;
    }
    const double speeds[4] = {(double)NAN, 10.0, 38.9, 1e300};
    wr_band_spectrum b;
    wr_random_spectrum_info info;
    wr_error err = {0};
    int rc = wr_random_spectrum_bands(spec, WRSIM_DATA_DIR, speeds[data[0] & 3], 50.0, 5000.0,
                                      &b, &info, &err);
    if (rc == WR_OK) FUZZ_CHECK(b.bands.n >= 1 && b.bands.n <= WR_MAX_BANDS);
    else FUZZ_CHECK(err.msg[0] != '\0');
    free(spec);
    return 0;
}
