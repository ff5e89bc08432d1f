/* Fuzz target: the MPI messages of wrsim batch (cli/batch_msg.c), decoded as rank 0 and the
 * workers decode them, without MPI: a result message (row, exit code, signaled, the case's
 * stdout and stderr) and a work message (rows). A decoded result names a row of the table,
 * its streams are NUL-terminated and add up to the message; an accepted work message fits. */
#include "batch.h"
#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const int nrows = 100;
    char *m = malloc(size + 2);
    if (!m) return 0;
    memcpy(m, data, size);
    int row;
    cli_batch_done d;
    if (cli_batch_result_decode(m, size, nrows, &row, &d) == 0) {
        FUZZ_CHECK(row >= 0 && row < nrows && d.exit_code >= 0 && d.exit_code <= 255);
        FUZZ_CHECK(WR_BATCH_RESULT_HEADER + d.nout + d.nerr == size);
        FUZZ_CHECK(d.out[d.nout] == '\0' && d.err[d.nerr] == '\0');
        /* it encodes back to the same bytes */
        char *e = malloc(size ? size : 1);
        FUZZ_CHECK(e != NULL && cli_batch_result_size(&d) == size);
        cli_batch_result_encode(row, &d, e);
        FUZZ_CHECK(memcmp(e, data, size) == 0);
        free(e);
    }
    free(m);
    const int k = (int)(size / sizeof(int));
    int *rows = malloc(sizeof(int) * (size_t)(k ? k : 1));
    if (!rows) return 0;
    memcpy(rows, data, sizeof(int) * (size_t)k);
    if (cli_batch_work_check(rows, k, 64, nrows) == 0) {
        FUZZ_CHECK(k <= 64);
        for (int i = 0; i < k; i++) FUZZ_CHECK(rows[i] >= 0 && rows[i] < nrows);
    }
    free(rows);
    return 0;
}
