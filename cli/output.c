/*
 * Output for the wrsim CLI: write errors and exit codes, temporaries removed on a signal,
 * stale temporaries, atomic output (temporary file, then rename), JSON numbers and strings,
 * provenance sidecars.
 */
#include <cjson/cJSON.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"

int cli_output_failed;

void cli_output_error(int e)
{
    if (e == ENOSPC || e == EDQUOT || e == EFBIG || e == EIO || e == EROFS)
        cli_output_failed = 1;
}

int cli_stdout_failed(const char *cmd)
{
    cli_output_error(errno ? errno : EIO);
    cli_error(cmd, "cannot write to standard output: %s", strerror(errno ? errno : EIO));
    return WR_EXIT_FAIL;
}

int cli_exit_code(int status)
{
    switch (status) {
    case WR_OK: return WR_EXIT_OK;
    case WR_EINVAL:
    case WR_EFORMAT:
    case WR_EUNSTABLE: return WR_EXIT_USAGE;
    default: return WR_EXIT_FAIL;
    }
}

/* Temporary files and directories in progress, removed if the process is interrupted
 * (SIGINT, SIGTERM, SIGHUP) so that an interrupted run leaves nothing half-written. */
#define WR_MAX_TEMPS 16
static char temp_paths[WR_MAX_TEMPS][4160];
static volatile sig_atomic_t temp_used[WR_MAX_TEMPS];
static volatile sig_atomic_t temp_isdir[WR_MAX_TEMPS];

void cli_temp_register(const char *path, int is_dir)
{
    for (int i = 0; i < WR_MAX_TEMPS; i++)
        if (!temp_used[i]) {
            snprintf(temp_paths[i], sizeof temp_paths[i], "%s", path);
            temp_isdir[i] = is_dir;
            temp_used[i] = 1;
            return;
        }
}

void cli_temp_forget(const char *path)
{
    for (int i = 0; i < WR_MAX_TEMPS; i++)
        if (temp_used[i] && !strcmp(temp_paths[i], path)) temp_used[i] = 0;
}

static void cleanup_on_signal(int sig)
{
    for (int i = 0; i < WR_MAX_TEMPS; i++)
        if (temp_used[i]) {
            if (temp_isdir[i]) cli_rmtree(temp_paths[i]);
            else unlink(temp_paths[i]);
            temp_used[i] = 0;
        }
    signal(sig, SIG_DFL);
    raise(sig);
}

void cli_install_cleanup(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = cleanup_on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);
}

/* ---- stale temporaries ----------------------------------------------------------------- */

/* A temporary is named FINAL.tmp.PID.XXXXXX (FINAL.old.PID.XXXXXX for a result set moved
 * aside), PID that of the process writing it. One left by a killed run (SIGKILL cannot be
 * caught) is removed by a later run that writes the same FINAL, only if all of these hold:
 * the name matches that pattern exactly, it is ours (same user) and of the kind we make (a
 * regular file, or a directory for result sets; never a symlink), it was last modified more
 * than WR_STALE_AGE_S ago, and no process PID exists. A .old set is removed only when FINAL
 * exists (else it may be the only complete copy). */
#define WR_STALE_AGE_S 60

static int stale_name(const char *entry, const char *base, const char *kind, long *pid)
{
    size_t lb = strlen(base), lk = strlen(kind);
    if (strncmp(entry, base, lb) || strncmp(entry + lb, kind, lk)) return 0;
    const char *p = entry + lb + lk;
    char *e;
    errno = 0;
    long v = strtol(p, &e, 10);
    if (e == p || errno || v <= 0 || *e != '.') return 0;
    e++;
    if (strlen(e) != 6) return 0;
    for (int i = 0; i < 6; i++)
        if (!((e[i] >= 'a' && e[i] <= 'z') || (e[i] >= 'A' && e[i] <= 'Z') ||
              (e[i] >= '0' && e[i] <= '9')))
            return 0;
    *pid = v;
    return 1;
}

void cli_clean_stale(const char *final, int is_dir, const char *cmd)
{
    char dir[4096], base[4096];
    const char *slash = strrchr(final, '/');
    if (slash) {
        snprintf(dir, sizeof dir, "%.*s", (int)(slash - final), final);
        if (!dir[0]) snprintf(dir, sizeof dir, "/");
        snprintf(base, sizeof base, "%s", slash + 1);
    } else {
        snprintf(dir, sizeof dir, ".");
        snprintf(base, sizeof base, "%s", final);
    }
    if (!base[0]) return;
    DIR *d = opendir(dir);
    if (!d) return;
    struct stat fst;
    int final_exists = stat(final, &fst) == 0;
    time_t now = time(NULL);
    for (struct dirent *e; (e = readdir(d));) {
        long pid = 0;
        int old = 0;
        if (!stale_name(e->d_name, base, ".tmp.", &pid)) {
            if (!is_dir || !final_exists || !stale_name(e->d_name, base, ".old.", &pid)) continue;
            old = 1;
        }
        char path[8300];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        struct stat st;
        if (lstat(path, &st) != 0 || st.st_uid != geteuid()) continue;
        if (is_dir ? !S_ISDIR(st.st_mode) : !S_ISREG(st.st_mode)) continue;
        if (difftime(now, st.st_mtime) < WR_STALE_AGE_S) continue;
        if (pid > INT_MAX || kill((pid_t)pid, 0) == 0 || errno != ESRCH) continue;
        int rc = is_dir ? cli_rmtree(path) : unlink(path);
        fprintf(stderr, "wrsim %s: %s the stale %s '%s' of a run that was killed (process %ld)\n",
                cmd, rc == 0 ? "removed" : "could not remove",
                old ? "previous result set" : "temporary", path, pid);
    }
    closedir(d);
}

/* ---- atomic output ----------------------------------------------------------------------- */

/* The descriptor a path names directly (/dev/stdout, /dev/stderr, /dev/fd/N, /proc/self/fd/N),
 * or -1. Writing to it shares the descriptor's file offset, as the shell's redirection does. */
static int fd_alias(const char *path)
{
    if (!strcmp(path, "/dev/stdout")) return 1;
    if (!strcmp(path, "/dev/stderr")) return 2;
    const char *p = NULL;
    if (!strncmp(path, "/dev/fd/", 8)) p = path + 8;
    else if (!strncmp(path, "/proc/self/fd/", 14)) p = path + 14;
    if (!p || !*p) return -1;
    char *e;
    long v = strtol(p, &e, 10);
    return *e || v < 0 || v > INT_MAX ? -1 : (int)v;
}

int cli_out_open(wr_out *o, const char *path, const char *cmd)
{
    memset(o, 0, sizeof *o);
    int alias = path ? fd_alias(path) : -1;
    if (!path || !strcmp(path, "-") || alias == 1) {
        o->fp = stdout;
        o->is_stdout = 1;
        return 0;
    }
    if (!*path || strlen(path) >= sizeof o->path - 32) {
        cli_error(cmd, "--out '%.64s': %s", path, *path ? "path too long" : "empty file name");
        return -1;
    }
    snprintf(o->path, sizeof o->path, "%s", path);
    snprintf(o->name, sizeof o->name, "%s", path);
    struct stat st;
    int exists = stat(path, &st) == 0;
    int fd = -1;
    if (exists && S_ISDIR(st.st_mode)) {
        cli_error(cmd, "cannot write '%s': it is a directory", path);
        return -1;
    }
    if (alias >= 0 || (exists && !S_ISREG(st.st_mode))) {
        /* a FIFO, a device, a terminal or an open descriptor: written through, never replaced */
        fd = alias >= 0 ? dup(alias) : open(path, O_WRONLY | O_NOCTTY);
        o->direct = 1;
    } else {
        struct stat lst;
        if (lstat(path, &lst) == 0 && S_ISLNK(lst.st_mode)) {
            /* a symlink stays a symlink: its target is replaced atomically, or created */
            char *real = exists ? realpath(path, NULL) : NULL;
            if (real && strlen(real) < sizeof o->path - 32) {
                snprintf(o->path, sizeof o->path, "%s", real);
            } else {
                o->direct = 1;
                fd = open(path, O_WRONLY | O_CREAT | O_TRUNC | O_NOCTTY, 0644);
            }
            free(real);
        }
        if (!o->direct) {
            cli_clean_stale(o->path, 0, cmd);
            int e = wr_atomic_open(o->path, o->tmp, sizeof o->tmp, &o->fp);
            if (e) {
                cli_output_error(e);
                cli_error(cmd, "cannot write '%s': %s", path, strerror(e));
                return -1;
            }
            cli_temp_register(o->tmp, 0);
            return 0;
        }
    }
    if (fd < 0 || !(o->fp = fdopen(fd, "w"))) {
        cli_output_error(errno);
        cli_error(cmd, "cannot write '%s': %s", path, strerror(errno));
        if (fd >= 0) close(fd);
        return -1;
    }
    return 0;
}

int cli_out_commit(wr_out *o, const char *cmd)
{
    errno = 0;
    if (o->is_stdout)
        return fflush(stdout) == 0 && !ferror(stdout) ? 0 : (cli_stdout_failed(cmd), -1);
    if (!o->direct) cli_temp_forget(o->tmp);
    int e = wr_atomic_commit(o->fp, o->direct ? NULL : o->tmp, o->path);
    o->fp = NULL;
    if (e) {
        cli_output_error(e);
        cli_error(cmd, "cannot write '%s': %s%s", o->name, strerror(e),
                     o->direct ? "" : " (nothing written)");
        return -1;
    }
    return 0;
}

void cli_out_abort(wr_out *o)
{
    if (o->is_stdout || !o->fp) return;
    if (!o->direct) cli_temp_forget(o->tmp);
    wr_atomic_abort(o->fp, o->direct ? NULL : o->tmp);
    o->fp = NULL;
}

void cli_json_str(FILE *f, const char *text)
{
    cJSON *j = cJSON_CreateString(text ? text : "");
    char *t = j ? cJSON_PrintUnformatted(j) : NULL;
    fputs(t ? t : "null", f);
    cJSON_free(t);
    cJSON_Delete(j);
}

int cli_history_row(void *fp, const wr_sim_sample *s)
{
    fprintf(fp, "%.10e,%.10e,%.10e,%.10e,%.10e,%.10e\n", s->t_s, s->roughness_m, s->wheel_m,
            s->rail_m, s->deflection_m, s->force_N);
    return 0;
}

void cli_json_num(FILE *f, double v)
{
    if (isfinite(v))
        fprintf(f, "%.17g", v);
    else
        fputs("null", f);
}


/* ---- provenance sidecars ---------------------------------------------------------------- */

int cli_meta_open(const wr_out *data, wr_out *meta, const char *cmd)
{
    if (data->is_stdout || data->direct) return 0;
    char path[4200];
    size_t n = strlen(data->name);
    int csv = n > 4 && !strcmp(data->name + n - 4, ".csv");
    snprintf(path, sizeof path, "%.*s.meta.json", (int)(csv ? n - 4 : n), data->name);
    return cli_out_open(meta, path, cmd) ? -1 : 1;
}
