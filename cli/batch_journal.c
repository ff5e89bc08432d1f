/*
 * The journal of `wrsim batch`: DIR/journal, an append-only file in which every finished case
 * is committed as one record, written with a single write(2) and made durable by fdatasync(2)
 * before the next case is committed. A killed batch (SIGKILL, power loss) therefore loses at
 * most the cases that had not been committed; --resume replays the journal and runs only the
 * others.
 *
 * Format (text header, records of byte counts so any output can be stored):
 *   line 1:  wrsim-batch-journal 1 <identity>\n     (the table's CRC-32, size and rows and the
 *                                                  batch options that change results)
 *   record:  @ <row> <exit> <nout> <nerr> <crc>\n<nout bytes of stdout><nerr bytes of stderr>\n
 * crc is the zlib CRC-32 of "<row> <exit> <nout> <nerr>" followed by both payloads. On replay a
 * record that is short (a write cut by the kill) or whose CRC does not match counts as not
 * committed (its case runs again) and the replay resyncs on the next line that starts an intact
 * record, so one bad byte loses only its record. A cut last record is truncated away; damage
 * before intact records is removed by rewriting the journal (header and intact records into a
 * temporary file, fdatasync, rename, fsync of the directory).
 */
#ifndef _GNU_SOURCE
#define _GNU_SOURCE
#endif
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include "batch.h"

#define MAGIC "wrsim-batch-journal 1 "

static uint32_t record_crc(const char *head, const char *out, size_t nout, const char *err,
                           size_t nerr)
{
    uLong c = crc32(0L, Z_NULL, 0);
    c = crc32(c, (const Bytef *)head, (uInt)strlen(head));
    for (size_t off = 0; off < nout; off += 1u << 30)
        c = crc32(c, (const Bytef *)out + off, (uInt)(nout - off < (1u << 30) ? nout - off : 1u << 30));
    for (size_t off = 0; off < nerr; off += 1u << 30)
        c = crc32(c, (const Bytef *)err + off, (uInt)(nerr - off < (1u << 30) ? nerr - off : 1u << 30));
    return (uint32_t)c;
}

static int fsync_dir(const char *dir)
{
    int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return -1;
    int rc = fsync(fd);
    close(fd);
    return rc;
}

static char *slurp(int fd, size_t *n)
{
    struct stat st;
    if (fstat(fd, &st)) return NULL;
    size_t len = (size_t)st.st_size;
    char *b = malloc(len + 1);
    if (!b) return NULL;
    size_t got = 0;
    while (got < len) {
        ssize_t k = pread(fd, b + got, len - got, (off_t)got);
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) break;
        got += (size_t)k;
    }
    b[got] = 0;
    *n = got;
    return b;
}

static char *dup_bytes(const char *p, size_t n)
{
    char *d = malloc(n + 1);
    if (!d) return NULL;
    memcpy(d, p, n);
    d[n] = 0;
    return d;
}

/* The record at b[off..n) if it is intact (header, sizes, CRC, final newline): its length, else
 * 0. row, ex, nout, nerr and the payloads' offsets out. */
static size_t record_at(const char *b, size_t off, size_t n, int nrows, int *row, int *ex,
                        size_t *nout, size_t *nerr, size_t *body)
{
    const char *nl = memchr(b + off, '\n', n - off);
    unsigned crc;
    char head[128], line[128];
    if (!nl || b[off] != '@' || nl - (b + off) > 120) return 0;
    memcpy(line, b + off, (size_t)(nl - (b + off))); /* the header line alone, NUL-terminated */
    line[nl - (b + off)] = '\0';
    if (sscanf(line, "@ %d %d %zu %zu %x", row, ex, nout, nerr, &crc) != 5) return 0;
    *body = (size_t)(nl - b) + 1;
    if (*row < 1 || *row > nrows || *nout > n || *nerr > n || *body + *nout + *nerr + 1 > n)
        return 0;
    snprintf(head, sizeof head, "%d %d %zu %zu", *row, *ex, *nout, *nerr);
    const char *po = b + *body, *pe = po + *nout;
    if (record_crc(head, po, *nout, pe, *nerr) != crc || pe[*nerr] != '\n') return 0;
    return *body + *nout + *nerr + 1 - off;
}

/* Replay the records of b[off..n). A damaged record (a flipped bit, a cut write) is skipped:
 * the replay resyncs on the next line that starts an intact record, so one bad byte loses only
 * its record (its case runs again). *keep receives the intact records' bytes in order (NULL if
 * nothing was skipped before the end), *skipped the damaged bytes; returns the offset where the
 * last intact record ends. */
size_t cli_batch_journal_replay(const char *b, size_t off, size_t n, cli_batch_record *rec,
                               int nrows, int *ncommitted, char **keep, size_t *nkeep,
                               size_t *skipped)
{
    const size_t start = off;
    size_t end = off, cap = 0;
    int damaged = 0, after = 0; /* damage seen; an intact record after it */
    *keep = NULL;
    *nkeep = *skipped = 0;
    while (off < n) {
        int row, ex;
        size_t nout, nerr, body, len = record_at(b, off, n, nrows, &row, &ex, &nout, &nerr, &body);
        if (!len) { /* resync: the next line starting with '@' */
            const char *q = off + 1 < n ? memmem(b + off + 1, n - off - 1, "\n@", 2) : NULL;
            const size_t next = q ? (size_t)(q - b) + 1 : n;
            if (!damaged) { /* the intact records so far, kept in case later ones follow */
                cap = 2 * (end - start) + 4096;
                if (!(*keep = malloc(cap))) break;
                memcpy(*keep, b + start, end - start);
                *nkeep = end - start;
            }
            *skipped += next - off;
            damaged = 1;
            off = next;
            continue;
        }
        if (damaged) {
            if (*nkeep + len > cap) {
                size_t nc = 2 * (*nkeep + len);
                char *k = realloc(*keep, nc);
                if (!k) break;
                *keep = k;
                cap = nc;
            }
            memcpy(*keep + *nkeep, b + off, len);
            *nkeep += len;
            after = 1;
        }
        cli_batch_record *r = &rec[row - 1];
        if (!r->done) {
            r->out = dup_bytes(b + body, nout);
            r->err = dup_bytes(b + body + nout, nerr);
            if (!r->out || !r->err) break;
            r->nout = nout;
            r->nerr = nerr;
            r->exit_code = ex;
            r->done = 1;
            (*ncommitted)++;
        }
        off += len;
        end = off;
    }
    if (!after) { /* no damage, or only a cut last record: the caller truncates at end */
        free(*keep);
        *keep = NULL;
    }
    return end;
}

/* Replace the journal by its header and the intact records (a temporary file renamed over it,
 * both made durable), then reopen it for appending. */
static int rewrite(cli_batch_journal *j, const char *dir, const char *head, size_t nhead,
                   const char *keep, size_t nkeep)
{
    char tmp[sizeof j->path + 8];
    snprintf(tmp, sizeof tmp, "%s.tmp", j->path);
    int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0 || cli_batch_write_all(fd, head, nhead) || cli_batch_write_all(fd, keep, nkeep) ||
        fdatasync(fd)) {
        if (fd >= 0) close(fd);
        unlink(tmp);
        return -1;
    }
    close(fd);
    if (rename(tmp, j->path) || fsync_dir(dir)) return -1;
    close(j->fd);
    j->fd = open(j->path, O_RDWR | O_APPEND | O_CLOEXEC);
    return j->fd < 0 ? -1 : 0;
}

int cli_batch_journal_open(cli_batch_journal *j, const char *dir, const char *id, int resume,
                          cli_batch_record *rec, int nrows, int *ncommitted)
{
    static const char *cmd = "batch";
    *ncommitted = 0;
    snprintf(j->path, sizeof j->path, "%s/journal", dir);
    if (!resume) {
        j->fd = open(j->path, O_WRONLY | O_CREAT | O_EXCL | O_APPEND | O_CLOEXEC, 0644);
        char head[512];
        snprintf(head, sizeof head, MAGIC "%s\n", id);
        if (j->fd < 0 || cli_batch_write_all(j->fd, head, strlen(head)) || fdatasync(j->fd) ||
            fsync_dir(dir)) {
            cli_error(cmd, "cannot write '%s': %s", j->path, strerror(errno));
            if (j->fd >= 0) close(j->fd);
            j->fd = -1;
            return WR_EXIT_FAIL;
        }
        return WR_EXIT_OK;
    }
    j->fd = open(j->path, O_RDWR | O_APPEND | O_CLOEXEC | O_NOFOLLOW); /* not a planted link */
    if (j->fd < 0) {
        cli_error(cmd, "--resume: cannot open '%s': %s (is '%s' a batch directory?)", j->path,
                     errno == ELOOP ? "a symlink, not followed" : strerror(errno), dir);
        return WR_EXIT_USAGE;
    }
    size_t n = 0;
    char *b = slurp(j->fd, &n);
    if (!b) {
        cli_error(cmd, "cannot read '%s': %s", j->path, strerror(errno));
        goto fail;
    }
    const char *nl = memchr(b, '\n', n);
    size_t idlen = strlen(id);
    if (!nl || strncmp(b, MAGIC, strlen(MAGIC)) != 0) {
        cli_error(cmd, "--resume: '%s' is not a wrsim batch journal", j->path);
        free(b);
        close(j->fd);
        j->fd = -1;
        return WR_EXIT_USAGE;
    }
    const char *jid = b + strlen(MAGIC);
    if ((size_t)(nl - jid) != idlen || strncmp(jid, id, idlen) != 0) {
        cli_error(cmd, "--resume: the case table or batch options differ from those of the "
                          "interrupted batch in '%s' (journal: %.*s; now: %s)",
                     dir, (int)(nl - jid), jid, id);
        free(b);
        close(j->fd);
        j->fd = -1;
        return WR_EXIT_USAGE;
    }
    char *keep;
    size_t nkeep, skipped;
    const size_t nhead = (size_t)(nl - b) + 1;
    size_t end = cli_batch_journal_replay(b, nhead, n, rec, nrows, ncommitted, &keep, &nkeep,
                                         &skipped);
    if (keep) { /* a damaged record before intact ones: keep those, drop the damage */
        fprintf(stderr, "wrsim batch: journal: skipped %zu damaged byte(s); %d intact record(s) "
                        "kept, the damaged ones' cases run again\n", skipped, *ncommitted);
        int bad = rewrite(j, dir, b, nhead, keep, nkeep);
        free(keep);
        free(b);
        if (bad) {
            cli_error(cmd, "cannot rewrite '%s': %s", j->path, strerror(errno));
            goto fail;
        }
        return WR_EXIT_OK;
    }
    free(b);
    if (end < n) {
        fprintf(stderr, "wrsim batch: journal: dropped an incomplete last record (%zu bytes "
                        "at offset %zu; its case runs again)\n", n - end, end);
        if (ftruncate(j->fd, (off_t)end) || fdatasync(j->fd)) {
            cli_error(cmd, "cannot truncate '%s': %s", j->path, strerror(errno));
            goto fail;
        }
    }
    return WR_EXIT_OK;
fail:
    close(j->fd);
    j->fd = -1;
    return WR_EXIT_FAIL;
}

int cli_batch_journal_append(cli_batch_journal *j, int row, int exit_code, const char *out,
                            size_t nout, const char *err, size_t nerr)
{
    char head[128], line[160];
    snprintf(head, sizeof head, "%d %d %zu %zu", row, exit_code, nout, nerr);
    uint32_t crc = record_crc(head, out, nout, err, nerr);
    int hl = snprintf(line, sizeof line, "@ %s %08" PRIx32 "\n", head, crc);
    size_t n = (size_t)hl + nout + nerr + 1;
    char *rec = malloc(n);
    if (!rec) {
        cli_error("batch", "out of memory");
        return -1;
    }
    memcpy(rec, line, (size_t)hl);
    if (nout) memcpy(rec + hl, out, nout);
    if (nerr) memcpy(rec + hl + nout, err, nerr);
    rec[n - 1] = '\n';
    int rc = cli_batch_write_all(j->fd, rec, n) || fdatasync(j->fd) ? -1 : 0;
    free(rec);
    if (rc) cli_error("batch", "cannot write '%s': %s", j->path, strerror(errno));
    return rc;
}

void cli_batch_journal_close(cli_batch_journal *j)
{
    if (j->fd >= 0) close(j->fd);
    j->fd = -1;
}
