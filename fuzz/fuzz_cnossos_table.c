/* Fuzz target: a CNOSSOS-EU user table (FILE.csv[:<id>], the layout of data/cnossos-eu/), as
 * emission --impact / --rail-roughness / ... read it: the impact and the rail roughness
 * layouts, the file's only row and row 3; a row that loads has every band value finite. */
#include <math.h>

#include "fuzz_util.h"
#include "wrsim.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_as_file(data, size);
    static const int tables[] = {WR_CNOSSOS_IMPACT_ROUGHNESS, WR_CNOSSOS_RAIL_ROUGHNESS,
                                 WR_CNOSSOS_TRACK_TRANSFER};
    char spec[4200];
    for (size_t t = 0; t < sizeof tables / sizeof *tables; t++)
        for (int k = 0; k < 2; k++) {
            snprintf(spec, sizeof spec, k ? "%s:3" : "%s", path);
            wr_cnossos_row row;
            wr_error err = {0};
            int rc = wr_cnossos_row_load(tables[t], spec, NULL, &row, &err);
            if (rc != WR_OK) {
                FUZZ_CHECK(err.msg[0] != '\0' && err.status == rc);
                continue;
            }
            FUZZ_CHECK(row.nvalues >= 0 && row.nvalues <= WR_CNOSSOS_NLAMBDA);
            for (int j = 0; j < row.nvalues; j++) FUZZ_CHECK(isfinite(row.value_dB[j]));
            FUZZ_CHECK(isnan(row.join_density_per_100m) ||
                       (row.join_density_per_100m >= 0 &&
                        row.join_density_per_100m <= WR_CNOSSOS_MAX_JOINT_DENSITY));
        }
    return 0;
}
