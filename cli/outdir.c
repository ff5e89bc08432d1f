/*
 * Atomic output directories for the commands that write a result set (random, study,
 * reproduce).
 *
 * Everything is written into a fresh temporary directory DIR.tmp.PID.XXXXXX (mkdtemp, next to DIR,
 * hence on the same file system). Only when every file is complete is a marker file written
 * and the directory renamed to DIR. An existing DIR is replaced only if it is an earlier
 * result set of the same kind (it holds the marker) or is empty: it is first renamed onto a
 * fresh empty DIR.old.PID.XXXXXX (rename(2) may replace an empty directory), the new set is
 * renamed into place, and only then is the old one removed. So at every instant DIR is absent,
 * the old complete set or the new complete set; an interrupted run leaves at most a DIR.tmp.*
 * or DIR.old.* directory whose name says what it is. Any other existing DIR is left alone.
 */
#define _XOPEN_SOURCE 700
#include <dirent.h>
#include <errno.h>
#include <ftw.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"

static int rm_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
    (void)st;
    (void)flag;
    (void)ftw;
    return remove(path) == 0 ? 0 : -1;
}

int cli_rmtree(const char *path) { return nftw(path, rm_entry, 16, FTW_DEPTH | FTW_PHYS); }

/* 1 if the directory has no entries other than . and .., 0 if it has, -1 if unreadable. */
static int dir_is_empty(const char *path)
{
    DIR *d = opendir(path);
    if (!d) return -1;
    int empty = 1;
    for (struct dirent *e; (e = readdir(d));)
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
            empty = 0;
            break;
        }
    closedir(d);
    return empty;
}

int cli_outdir_check(const char *dir, const char *marker, const char *cmd)
{
    if (!dir || !*dir) {
        cli_error(cmd, "--out: empty directory name");
        return -1;
    }
    if (strlen(dir) > 4000) {
        cli_error(cmd, "--out %s: path too long", dir);
        return -1;
    }
    struct stat st;
    if (stat(dir, &st) != 0) return 0;
    if (!S_ISDIR(st.st_mode)) {
        cli_error(cmd, "--out %s: exists and is not a directory", dir);
        return -1;
    }
    char m[4200];
    snprintf(m, sizeof m, "%s/%s", dir, marker);
    if (access(m, F_OK) != 0 && dir_is_empty(dir) != 1) {
        cli_error(cmd,
                     "--out %s: exists and is not an earlier wrsim %s result (no %s file); it is "
                     "left alone: remove it or choose another directory",
                     dir, cmd, marker);
        return -1;
    }
    return 0;
}

int cli_outdir_open(cli_outdir *d, const char *dir, const char *marker, const char *cmd)
{
    memset(d, 0, sizeof *d);
    if (cli_outdir_check(dir, marker, cmd)) return -1;
    snprintf(d->dir, sizeof d->dir, "%s", dir);
    snprintf(d->marker, sizeof d->marker, "%s", marker);
    cli_clean_stale(dir, 1, cmd);
    snprintf(d->tmp, sizeof d->tmp, "%s.tmp.%ld.XXXXXX", dir, (long)getpid());
    if (!mkdtemp(d->tmp)) {
        cli_output_error(errno);
        cli_error(cmd, "--out %s: cannot create the temporary directory '%s': %s", dir, d->tmp,
                     strerror(errno));
        d->tmp[0] = '\0';
        return -1;
    }
    chmod(d->tmp, 0755);
    cli_temp_register(d->tmp, 1);
    return 0;
}

int cli_outdir_file(cli_outdir *d, const char *name, wr_out *o, const char *cmd)
{
    char path[8300];
    snprintf(path, sizeof path, "%s/%s", d->tmp, name);
    return cli_out_open(o, path, cmd);
}

int cli_outdir_commit(cli_outdir *d, const char *cmd)
{
    char path[8300];
    snprintf(path, sizeof path, "%s/%s", d->tmp, d->marker);
    FILE *m = fopen(path, "w");
    if (!m || fprintf(m, "a complete wrsim %s result set (wrsim %s)\n", cmd, WRSIM_VERSION) < 0 ||
        fclose(m) != 0) {
        cli_output_error(errno);
        cli_error(cmd, "cannot write '%s': %s", path, strerror(errno));
        cli_outdir_abort(d);
        return -1;
    }
    struct stat st;
    char old[4200] = "";
    if (stat(d->dir, &st) == 0) {
        snprintf(old, sizeof old, "%s.old.%ld.XXXXXX", d->dir, (long)getpid());
        int made = mkdtemp(old) != NULL;
        if (!made || rename(d->dir, old) != 0) {
            cli_error(cmd, "--out %s: cannot move the previous result set aside: %s", d->dir,
                         strerror(errno));
            if (made) rmdir(old);
            cli_outdir_abort(d);
            return -1;
        }
    }
    if (rename(d->tmp, d->dir) != 0) {
        int e = errno;
        if (old[0]) rename(old, d->dir); /* put the old set back */
        cli_error(cmd, "--out %s: cannot rename '%s' into place: %s", d->dir, d->tmp,
                     strerror(e));
        cli_outdir_abort(d);
        return -1;
    }
    cli_temp_forget(d->tmp);
    d->tmp[0] = '\0';
    if (old[0] && cli_rmtree(old) != 0)
        fprintf(stderr, "wrsim %s: warning: could not remove the previous result set '%s'\n", cmd,
                old);
    return 0;
}

void cli_outdir_abort(cli_outdir *d)
{
    if (d->tmp[0]) cli_temp_forget(d->tmp);
    if (d->tmp[0]) cli_rmtree(d->tmp);
    d->tmp[0] = '\0';
}
