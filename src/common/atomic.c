/*
 * The atomic file writer (wrsim/atomic.h): temporary file + rename.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "wrsim/atomic.h"

int wr_atomic_open(const char *path, char *tmp, size_t tmp_size, FILE **fp)
{
    *fp = NULL;
    int n = snprintf(tmp, tmp_size, "%s.tmp.%ld.XXXXXX", path, (long)getpid());
    if (n < 0 || (size_t)n >= tmp_size)
        return ENAMETOOLONG;
    struct stat st;
    int exists = stat(path, &st) == 0 && S_ISREG(st.st_mode);
    int fd = mkstemp(tmp);
    if (fd < 0)
        return errno;
    fchmod(fd, exists ? (st.st_mode & 07777) : 0644);
    if (!(*fp = fdopen(fd, "w"))) {
        int e = errno;
        close(fd);
        unlink(tmp);
        return e;
    }
    return 0;
}

int wr_atomic_commit(FILE *fp, const char *tmp, const char *path)
{
    errno = 0;
    int bad = fflush(fp) != 0 || ferror(fp); /* the flush gives the write's errno */
    int e = bad ? (errno ? errno : EIO) : 0;
    if (fclose(fp) != 0 && !bad) {
        bad = 1;
        e = errno;
    }
    if (!bad && tmp && rename(tmp, path) != 0) {
        bad = 1;
        e = errno;
    }
    if (bad && tmp)
        unlink(tmp);
    return bad ? e : 0;
}

void wr_atomic_abort(FILE *fp, const char *tmp)
{
    fclose(fp);
    if (tmp)
        unlink(tmp);
}

int wr_atomic_write(const char *path, wr_atomic_emit_fn emit, const void *ctx, wr_error *err)
{
    char tmp[4200];
    FILE *fp;
    if (!path || !*path)
        return wr_error_set(err, WR_EINVAL, "output path must not be empty");
    int e = wr_atomic_open(path, tmp, sizeof tmp, &fp);
    if (e)
        return wr_error_set(err, WR_EIO, "cannot create a temporary file for '%s': %s", path,
                            strerror(e));
    if (emit(fp, ctx) != 0) {
        wr_atomic_abort(fp, tmp);
        return wr_error_set(err, WR_EIO, "cannot write '%s'", path);
    }
    if ((e = wr_atomic_commit(fp, tmp, path)))
        return wr_error_set(err, WR_EIO, "cannot write '%s': %s", path, strerror(e));
    return WR_OK;
}
