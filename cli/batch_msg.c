/*
 * The messages of wrsim batch over MPI (cli/batch_mpi.c), as plain byte functions so that a
 * malformed message is refused rather than trusted, and so that they can be fuzzed without MPI
 * (fuzz/fuzz_batch_msg.c).
 *
 * A result: 5 header integers (long long: row, exit code, signaled, nout, nerr), then the
 * case's stdout (nout bytes) and stderr (nerr bytes). Decoding checks that the sizes add up
 * to the message's length, that row is one of the table's, the exit code is 0..255 and
 * signaled 0 or 1, and NUL-terminates both streams in a buffer of the message's length + 2.
 * A work message: the rows (0-based) a worker is to run, at most its capacity, each a row of
 * the table.
 */
#include <errno.h>
#include <string.h>
#include <unistd.h>

#include "batch.h"

size_t cli_batch_result_size(const cli_batch_done *d)
{
    return WR_BATCH_RESULT_HEADER + d->nout + d->nerr;
}

void cli_batch_result_encode(int row, const cli_batch_done *d, char *m)
{
    long long h[5] = {row, d->exit_code, d->signaled, (long long)d->nout, (long long)d->nerr};
    memcpy(m, h, sizeof h);
    if (d->nout) memcpy(m + sizeof h, d->out, d->nout);
    if (d->nerr) memcpy(m + sizeof h + d->nout, d->err, d->nerr);
}

int cli_batch_result_decode(char *m, size_t n, int nrows, int *row, cli_batch_done *d)
{
    long long h[5];
    if (n < sizeof h) return -1;
    memcpy(h, m, sizeof h);
    if (h[0] < 0 || h[0] >= nrows || h[1] < 0 || h[1] > 255 || (h[2] != 0 && h[2] != 1) ||
        h[3] < 0 || h[4] < 0 || (unsigned long long)h[3] > n - sizeof h ||
        (unsigned long long)h[4] != n - sizeof h - (unsigned long long)h[3])
        return -1;
    /* NUL-terminate both streams in place: move stderr up by one byte (m holds n + 2) */
    char *out = m + sizeof h, *err = out + h[3] + 1;
    memmove(err, out + h[3], (size_t)h[4]);
    out[h[3]] = 0;
    err[h[4]] = 0;
    *row = (int)h[0];
    *d = (cli_batch_done){.tag = h[0], .exit_code = (int)h[1], .signaled = (int)h[2], .out = out,
                         .err = err, .nout = (size_t)h[3], .nerr = (size_t)h[4]};
    return 0;
}

int cli_batch_work_check(const int *rows, int k, int cap, int nrows)
{
    if (k < 0 || k > cap) return -1;
    for (int i = 0; i < k; i++)
        if (rows[i] < 0 || rows[i] >= nrows) return -1;
    return 0;
}

/* Write all n bytes of p to fd (retrying short writes and EINTR); -1 on error (errno set). */
int cli_batch_write_all(int fd, const char *p, size_t n)
{
    while (n) {
        ssize_t k = write(fd, p, n);
        if (k < 0) {
            if (errno == EINTR) continue;
            return -1;
        }
        p += k;
        n -= (size_t)k;
    }
    return 0;
}
