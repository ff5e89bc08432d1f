/* Fuzz target: the replay of a wrsim batch journal (cli/batch_journal.c, what --resume reads:
 * a header line, then records "@ row exit nout nerr crc\n" + payloads, CRC-32 checked, a
 * damaged record skipped by resyncing on the next intact one). The input is a whole journal;
 * the replay runs over the bytes after its first line, for a table of 8 rows. Invariants: the
 * committed count equals the rows marked done, each within 1..8, the kept bytes are no more
 * than the input and the intact end within it. */
#include "batch.h"
#include "fuzz_util.h"

#define NROWS 8

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *b = (const char *)data;
    const char *nl = memchr(b, '\n', size);
    if (!nl) return 0;
    const size_t off = (size_t)(nl - b) + 1;
    cli_batch_record rec[NROWS];
    memset(rec, 0, sizeof rec);
    int ncommitted = 0;
    char *keep = NULL;
    size_t nkeep = 0, skipped = 0;
    size_t end = cli_batch_journal_replay(b, off, size, rec, NROWS, &ncommitted, &keep, &nkeep,
                                         &skipped);
    int done = 0;
    for (int r = 0; r < NROWS; r++) {
        if (!rec[r].done) continue;
        done++;
        FUZZ_CHECK(rec[r].out != NULL && rec[r].err != NULL);
        FUZZ_CHECK(rec[r].nout + rec[r].nerr <= size);
        free(rec[r].out);
        free(rec[r].err);
    }
    FUZZ_CHECK(done == ncommitted);
    FUZZ_CHECK(end >= off && end <= size);
    FUZZ_CHECK(skipped <= size - off && (!keep || nkeep <= size - off));
    free(keep);
    return 0;
}
