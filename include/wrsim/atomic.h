/*
 * wrsim/atomic.h: the one atomic file writer of wrsim, shared by the library's writers
 * (wr_receptance_save_csv, wr_fit_save_tf_json) and the CLI's outputs (cli/util.c wr_out).
 *
 * The content goes to a temporary FINAL.tmp.PID.XXXXXX in FINAL's directory (mkstemp; the mode
 * of an existing regular FINAL, else 0644), which is flushed, closed and renamed over FINAL
 * only when every write succeeded; on any failure it is removed and FINAL is untouched, so a
 * reader never sees a partial file. The CLI's wr_out adds stdout, written-through devices and
 * symlinks, signal cleanup and the removal of stale temporaries (their name pattern is this one).
 *
 * wr_atomic_open and wr_atomic_commit are thin POSIX-level steps and, like the calls they wrap,
 * return 0 or an errno value (for strerror), not a wr_status; wr_atomic_write is the whole
 * write with the library's status and wr_error.
 *
 * Thread safety: safe from several threads for distinct paths (the temporary's name is unique:
 * mkstemp); two concurrent writes of one path each replace it whole, the last rename wins.
 */
#ifndef WRSIM_ATOMIC_H
#define WRSIM_ATOMIC_H

#include <stddef.h>
#include <stdio.h>

#include "wrsim/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Unlike the rest of the library, wr_atomic_open and wr_atomic_commit return errno values
 * (0 on success), not a wr_status, so that a caller can report strerror() of the failing
 * system call; wr_atomic_write below returns a wr_status with a wr_error. */

/* Create the temporary for path: its name in tmp (tmp_size bytes), the stream in *fp.
 * Returns 0, or an errno value (ENAMETOOLONG when the name does not fit). */
WR_API int wr_atomic_open(const char *path, char *tmp, size_t tmp_size, FILE **fp);
/* Flush and close fp; then, when tmp is not NULL, rename tmp to path (tmp removed on failure).
 * tmp NULL: fp was written through (a device), only flushed and closed. Returns 0 or an errno
 * value (that of the first failing write, flush, close or rename). */
WR_API int wr_atomic_commit(FILE *fp, const char *tmp, const char *path);
/* Close fp and remove tmp (if not NULL). */
WR_API void wr_atomic_abort(FILE *fp, const char *tmp);

/* Writes the content of an atomic write to fp; returns 0 on success. */
typedef int (*wr_atomic_emit_fn)(FILE *fp, const void *ctx);

/* The whole write: emit(fp, ctx) writes the content. WR_OK, or WR_EINVAL (empty path) or
 * WR_EIO with a message naming path; on failure path is untouched. */
WR_API int wr_atomic_write(const char *path, wr_atomic_emit_fn emit, const void *ctx,
                           wr_error *err);

#ifdef __cplusplus
}
#endif
#endif
