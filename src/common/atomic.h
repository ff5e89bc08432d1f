/*
 * Private: the one atomic file writer of wrsim (library and CLI). Not part of the public API.
 *
 * The content goes to a temporary FINAL.tmp.PID.XXXXXX in FINAL's directory (mkstemp; the mode
 * of an existing regular FINAL, else 0644), which is flushed, closed and renamed over FINAL
 * only when every write succeeded; on any failure it is removed and FINAL is untouched. The
 * CLI's wr_out (cli/util.c) adds stdout, written-through devices and symlinks, signal cleanup
 * and the removal of stale temporaries (their name pattern is this one).
 */
#ifndef WRSIM_COMMON_ATOMIC_H
#define WRSIM_COMMON_ATOMIC_H

#include <stddef.h>
#include <stdio.h>

#include "wrsim/common.h"

/* Create the temporary for path: its name in tmp (tmp_size bytes), the stream in *fp.
 * Returns 0, or an errno value (ENAMETOOLONG when the name does not fit). */
int wr_atomic_open(const char *path, char *tmp, size_t tmp_size, FILE **fp);
/* Flush and close fp; then, when tmp is not NULL, rename tmp to path (tmp removed on failure).
 * tmp NULL: fp was written through (a device), only flushed and closed. Returns 0 or an errno
 * value (that of the first failing write, flush, close or rename). */
int wr_atomic_commit(FILE *fp, const char *tmp, const char *path);
/* Close fp and remove tmp (if not NULL). */
void wr_atomic_abort(FILE *fp, const char *tmp);

/* The whole write: emit(fp, ctx) writes the content (returns 0 on success). WR_EIO with a
 * message naming path on failure. Used by src/track and src/fit. */
int wr_atomic_write(const char *path, int (*emit)(FILE *fp, const void *ctx), const void *ctx,
                    wr_error *err);

#endif
