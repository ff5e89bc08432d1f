/* Fuzz target: wrsim batch case tables (cli/batch_table.c cli_batch_table_parse: RFC 4180 CSV
 * by libcsv, a header then one row per case, limits on rows, columns and cell size). On
 * success every row has the header's cells, none longer than the cell limit, rows start on
 * increasing lines. */
#include "batch.h"
#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *bytes = malloc(size + 1);
    if (!bytes) return 0;
    memcpy(bytes, data, size);
    bytes[size] = '\0';
    cli_batch_table t;
    char msg[512];
    if (cli_batch_table_parse(bytes, size, &t, msg, sizeof msg) == 0) { /* owns bytes */
        FUZZ_CHECK(t.ncols >= 1 && t.nrows >= 0);
        for (int c = 0; c < t.ncols; c++) FUZZ_CHECK(t.col[c] != NULL && strlen(t.col[c]) <= 4096);
        for (int r = 0; r < t.nrows; r++) {
            FUZZ_CHECK(t.line[r] >= 2 && (r == 0 || t.line[r] > t.line[r - 1]));
            for (int c = 0; c < t.ncols; c++)
                FUZZ_CHECK(t.cell[r][c] != NULL && strlen(t.cell[r][c]) <= 4096);
        }
    } else {
        FUZZ_CHECK(strncmp(msg, "line ", 5) == 0 || msg[0] != '\0');
    }
    cli_batch_table_free(&t);
    return 0;
}
