/*
 * The process pool of `wrsim batch`: `slots` long-lived worker processes, each this executable
 * started once with posix_spawn as `wrsim batch --batch-worker` (never fork in the batch
 * process itself: it may hold threads, OpenBLAS's or Open MPI's). A worker is single-threaded
 * and has run no OpenMP region and no MPI; for each case it receives the case's argv on its
 * stdin, forks, and the child runs the command's function exactly as main() would after exec
 * (same binary, same state: nothing but the loader has run), with stdout and stderr on pipes
 * the worker drains; the worker then sends back one frame: exit status and both streams.
 * Forking a loaded, idle process costs about 1 ms where exec'ing this binary costs about
 * 25 ms of CPU on the test machine (dynamic linking of LAPACK, OpenBLAS, gfortran, Open MPI),
 * more than a cheap harmonic case computes.
 * Frames: to the worker "<bytes>\n" + argv strings each NUL-terminated; from the worker
 * "@ <exit> <signaled> <nout> <nerr>\n" + stdout bytes + stderr bytes. Each worker gets
 * OMP_NUM_THREADS = threads and OPENBLAS_NUM_THREADS = 1 (the cases' parallelism is the pool;
 * OpenMP inside a case is optional, its results do not depend on the thread count). A worker
 * that dies is replaced; its case is reported as killed (not committed; --resume reruns it).
 */
#ifndef _GNU_SOURCE
#define _GNU_SOURCE
#endif
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "batch.h"
#include "cli_commands.h"

extern char **environ;

#define WR_BATCH_MAX_CAPTURE ((size_t)256 << 20) /* per stream and case */

typedef struct buf {
    char *p;
    size_t n, cap;
} buf;

typedef struct slot {
    pid_t pid;  /* worker, 0: none (spawned on demand) */
    int to, from; /* its stdin (write end), its stdout (read end) */
    int busy;
    long tag[WR_BATCH_GROUP_MAX]; /* the job's cases, in the order their frames come */
    int ntag, nrecv; /* cases in the job, frames received */
    int dead;   /* the worker died: the job's remaining cases are reported as killed */
    int dead_code;
    buf in;     /* bytes of the frame being received */
} slot;

struct cli_batch_pool {
    int nslots;
    slot *s;
    char **envp;
    char exe[PATH_MAX];
    char *last;  /* the frame handed out by the last wait */
};

static int buf_add(buf *b, const char *data, size_t n)
{
    if (b->n + n + 1 > b->cap) {
        size_t cap = b->cap ? b->cap : 4096;
        while (cap < b->n + n + 1) cap *= 2;
        if (cap > 2 * WR_BATCH_MAX_CAPTURE + 4096) return -1;
        char *p = realloc(b->p, cap);
        if (!p) return -1;
        b->p = p;
        b->cap = cap;
    }
    if (n) memcpy(b->p + b->n, data, n);
    b->n += n;
    b->p[b->n] = 0;
    return 0;
}

static char **make_env(int threads)
{
    size_t n = 0;
    while (environ[n]) n++;
    char **e = calloc(n + 4, sizeof *e);
    if (!e) return NULL;
    size_t k = 0;
    for (size_t i = 0; i < n; i++)
        if (strncmp(environ[i], "OMP_NUM_THREADS=", 16) &&
            strncmp(environ[i], "OPENBLAS_NUM_THREADS=", 21) &&
            strncmp(environ[i], "WRSIM_PROGRESS=", 15))
            e[k++] = environ[i];
    char t[48];
    snprintf(t, sizeof t, "OMP_NUM_THREADS=%d", threads);
    e[k] = strdup(t);
    e[k + 1] = strdup("OPENBLAS_NUM_THREADS=1");
    e[k + 2] = strdup("WRSIM_PROGRESS=0"); /* a case's stderr is its message (results.csv) */
    if (!e[k] || !e[k + 1] || !e[k + 2]) {
        free(e[k]);
        free(e[k + 1]);
        free(e[k + 2]);
        free(e);
        return NULL;
    }
    return e;
}

static void free_env(char **e)
{
    if (!e) return;
    size_t k = 0;
    while (e[k]) k++;
    free(e[k - 1]); /* the three strings make_env added */
    free(e[k - 2]);
    free(e[k - 3]);
    free(e);
}

static void stop_worker(slot *s)
{
    if (s->busy && s->pid > 0) kill(s->pid, SIGTERM); /* abandoning its case */
    if (s->to >= 0) close(s->to); /* EOF: the worker exits */
    if (s->from >= 0) close(s->from);
    if (s->pid > 0)
        while (waitpid(s->pid, NULL, 0) < 0 && errno == EINTR) {
        }
    s->pid = 0;
    s->to = s->from = -1;
    s->busy = s->dead = 0;
    s->in.n = 0;
}

static int start_worker(cli_batch_pool *p, slot *s)
{
    int pi[2], po[2];
    if (pipe2(pi, O_CLOEXEC)) return -1;
    if (pipe2(po, O_CLOEXEC)) {
        close(pi[0]);
        close(pi[1]);
        return -1;
    }
    posix_spawn_file_actions_t fa;
    pid_t pid = -1;
    int e = posix_spawn_file_actions_init(&fa);
    if (!e) {
        e = posix_spawn_file_actions_adddup2(&fa, pi[0], 0) ||
            posix_spawn_file_actions_adddup2(&fa, po[1], 1);
        char *argv[] = {"wrsim", "batch", "--batch-worker", NULL};
        if (!e) e = posix_spawn(&pid, p->exe, &fa, NULL, argv, p->envp);
        posix_spawn_file_actions_destroy(&fa);
    }
    close(pi[0]);
    close(po[1]);
    if (e) {
        close(pi[1]);
        close(po[0]);
        errno = e;
        return -1;
    }
    s->pid = pid;
    s->to = pi[1];
    s->from = po[0];
    s->busy = 0;
    s->in.n = 0;
    return 0;
}

int cli_batch_pool_create(int slots, int threads, cli_batch_pool **out)
{
    *out = NULL;
    signal(SIGPIPE, SIG_IGN); /* a dead worker is seen as EPIPE/EOF, not a fatal signal */
    cli_batch_pool *p = calloc(1, sizeof *p);
    if (!p) return -1;
    p->nslots = slots;
    p->s = calloc((size_t)slots, sizeof *p->s);
    p->envp = make_env(threads);
    ssize_t k = readlink("/proc/self/exe", p->exe, sizeof p->exe - 1);
    if (!p->s || !p->envp || k <= 0) {
        cli_batch_pool_destroy(p);
        return -1;
    }
    p->exe[k] = 0;
    for (int i = 0; i < slots; i++) p->s[i].to = p->s[i].from = -1;
    *out = p;
    return 0;
}

void cli_batch_pool_destroy(cli_batch_pool *p)
{
    if (!p) return;
    for (int i = 0; p->s && i < p->nslots; i++) {
        stop_worker(&p->s[i]);
        free(p->s[i].in.p);
    }
    free(p->s);
    free_env(p->envp);
    free(p->last);
    free(p);
}

int cli_batch_pool_running(const cli_batch_pool *p)
{
    int n = 0;
    for (int i = 0; i < p->nslots; i++) n += p->s[i].busy;
    return n;
}

int cli_batch_pool_free_slots(const cli_batch_pool *p) { return p->nslots - cli_batch_pool_running(p); }

/* Send one job to a free slot's worker: a case as "<bytes>\n" + its argv strings, or a group
 * as "g<n> <bytes>\n" + each case's argv strings followed by an empty string. */
static int start_job(cli_batch_pool *p, const long *tags, char *const *const *argvs, int n)
{
    slot *s = NULL;
    for (int i = 0; i < p->nslots && !s; i++)
        if (!p->s[i].busy) s = &p->s[i];
    if (!s || n < 1 || n > WR_BATCH_GROUP_MAX) {
        errno = s ? EINVAL : EBUSY;
        return -1;
    }
    if (s->pid == 0 && start_worker(p, s)) return -1;
    buf f = {0};
    size_t len = 0;
    for (int k = 0; k < n; k++) {
        for (char *const *a = argvs[k]; *a; a++) len += strlen(*a) + 1;
        len += n > 1; /* the empty string ending a case of a group */
    }
    char head[48];
    int hl = n > 1 ? snprintf(head, sizeof head, "g%d %zu\n", n, len)
                   : snprintf(head, sizeof head, "%zu\n", len);
    int rc = buf_add(&f, head, (size_t)hl);
    for (int k = 0; k < n && !rc; k++) {
        for (char *const *a = argvs[k]; *a && !rc; a++) rc = buf_add(&f, *a, strlen(*a) + 1);
        if (n > 1 && !rc) rc = buf_add(&f, "", 1);
    }
    if (!rc && cli_batch_write_all(s->to, f.p, f.n)) {
        /* the worker is gone: start another and try once more */
        stop_worker(s);
        rc = start_worker(p, s) || cli_batch_write_all(s->to, f.p, f.n) ? -1 : 0;
    }
    free(f.p);
    if (rc) return -1;
    s->busy = 1;
    s->dead = 0;
    memcpy(s->tag, tags, sizeof *tags * (size_t)n);
    s->ntag = n;
    s->nrecv = 0;
    s->in.n = 0;
    return 0;
}

int cli_batch_pool_start(cli_batch_pool *p, long tag, char *const argv[])
{
    char *const *a[1] = {argv};
    return start_job(p, &tag, a, 1);
}

int cli_batch_pool_start_group(cli_batch_pool *p, const long *tags, char *const *const *argvs, int n)
{
    return start_job(p, tags, argvs, n);
}

/* A complete frame in s->in? Fill done with a copy of it (owned by the pool until the next
 * wait) and keep the bytes after it (the next case of a group). */
static int frame(cli_batch_pool *p, slot *s, cli_batch_done *done)
{
    char *nl = s->in.n ? memchr(s->in.p, '\n', s->in.n) : NULL;
    if (!nl) return 0;
    int ex, sig;
    size_t nout, nerr;
    if (sscanf(s->in.p, "@ %d %d %zu %zu", &ex, &sig, &nout, &nerr) != 4) return -1;
    size_t body = (size_t)(nl - s->in.p) + 1;
    if (s->in.n < body + nout + nerr) return 0;
    char *b = malloc(nout + nerr + 2);
    if (!b) return -1;
    /* stdout and stderr, each NUL-terminated */
    memcpy(b, s->in.p + body, nout);
    b[nout] = 0;
    memcpy(b + nout + 1, s->in.p + body + nout, nerr);
    b[nout + 1 + nerr] = 0;
    size_t used = body + nout + nerr;
    memmove(s->in.p, s->in.p + used, s->in.n - used);
    s->in.n -= used;
    memset(done, 0, sizeof *done);
    done->tag = s->tag[s->nrecv++];
    done->exit_code = ex;
    done->signaled = sig;
    done->out = b;
    done->nout = nout;
    done->err = b + nout + 1;
    done->nerr = nerr;
    free(p->last);
    p->last = b;
    if (s->nrecv == s->ntag) {
        s->busy = 0;
        s->in.n = 0;
    }
    return 1;
}

/* The next case of a dead worker's job, reported as killed. */
static int dead_case(cli_batch_pool *p, slot *s, cli_batch_done *done)
{
    free(p->last);
    p->last = NULL;
    memset(done, 0, sizeof *done);
    done->tag = s->tag[s->nrecv++];
    done->signaled = 1;
    done->exit_code = s->dead_code;
    static const char msg[] = "wrsim batch: error: the worker running this case died\n";
    done->out = "";
    done->err = (char *)msg;
    done->nerr = sizeof msg - 1;
    if (s->nrecv == s->ntag) s->busy = s->dead = 0;
    return 1;
}

/* The worker of a busy slot died: drop the worker; its job's remaining cases are reported as
 * killed (not committed). */
static int died(cli_batch_pool *p, slot *s, cli_batch_done *done)
{
    int st = 0;
    if (s->pid > 0) waitpid(s->pid, &st, 0);
    s->pid = 0;
    close(s->to);
    close(s->from);
    s->to = s->from = -1;
    s->in.n = 0;
    s->dead = 1;
    s->dead_code = 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
    return dead_case(p, s, done);
}

int cli_batch_pool_wait(cli_batch_pool *p, int timeout_ms, cli_batch_done *done)
{
    for (;;) {
        struct pollfd pf[p->nslots];
        int map[p->nslots], n = 0;
        for (int i = 0; i < p->nslots; i++) {
            if (!p->s[i].busy) continue;
            if (p->s[i].dead) return dead_case(p, &p->s[i], done);
            int f = frame(p, &p->s[i], done);
            if (f) return f;
            pf[n] = (struct pollfd){.fd = p->s[i].from, .events = POLLIN};
            map[n++] = i;
        }
        if (n == 0) return 0;
        int r = poll(pf, (nfds_t)n, timeout_ms);
        if (r < 0) {
            if (errno == EINTR) continue;
            return -1;
        }
        if (r == 0) return 0;
        for (int j = 0; j < n; j++) {
            if (!(pf[j].revents & (POLLIN | POLLHUP | POLLERR))) continue;
            slot *s = &p->s[map[j]];
            char tmp[65536];
            ssize_t got = read(s->from, tmp, sizeof tmp);
            if (got < 0 && errno == EINTR) continue;
            if (got > 0 && buf_add(&s->in, tmp, (size_t)got) == 0) continue;
            return died(p, s, done); /* EOF mid-case, a read error or an over-long frame */
        }
        timeout_ms = 0; /* data arrived: return promptly once nothing more is ready */
    }
}

int cli_batch_run_one(char *const argv[], cli_batch_done *done, char **out_owned)
{
    cli_batch_pool *p;
    *out_owned = NULL;
    if (cli_batch_pool_create(1, 1, &p)) return -1;
    int rc = cli_batch_pool_start(p, 0, argv);
    if (!rc) {
        int w;
        while ((w = cli_batch_pool_wait(p, -1, done)) == 0) {
        }
        rc = w == 1 && !done->signaled ? 0 : -1;
    }
    if (!rc) {
        *out_owned = p->last; /* done->out points at its start */
        p->last = NULL;
        done->err = NULL;
    }
    cli_batch_pool_destroy(p);
    return rc;
}

/* ---- the worker ------------------------------------------------------------------------------ */

static const cli_command COMMANDS[] = {WR_CLI_COMMAND_TABLE};

static int read_all(int fd, char *p, size_t n)
{
    while (n) {
        ssize_t k = read(fd, p, n);
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) return -1;
        p += k;
        n -= (size_t)k;
    }
    return 0;
}

/* One case in a forked child: streams on pipes, the command's function, exit with its code. */
static void run_case(int argc, char **argv, int out_fd, int err_fd)
{
    int null = open("/dev/null", O_RDONLY);
    if (null >= 0) dup2(null, 0);
    dup2(out_fd, 1);
    dup2(err_fd, 2);
    signal(SIGPIPE, SIG_DFL);
    for (size_t i = 0; i < sizeof COMMANDS / sizeof *COMMANDS; i++)
        if (argc > 1 && !strcmp(argv[1], COMMANDS[i].name)) {
            int rc = COMMANDS[i].run(argc - 1, argv + 1);
            /* its output failed for a reason of the machine: not a result (not committed) */
            exit(rc && cli_output_failed ? WR_EXIT_NOT_COMMITTED : rc); /* flushes stdio */
        }
    fprintf(stderr, "wrsim: error: unknown command '%s'\n", argc > 1 ? argv[1] : "");
    exit(WR_EXIT_USAGE);
}

/* A group's child wrote its cases' frames on its stdout (b): forward the complete ones, then
 * report each case it did not answer as killed (termsig: the signal that ended the child, or
 * 0; not committed, so --resume runs it again). */
static int forward_group(int n, const buf *b, const buf *err, int termsig)
{
    size_t at = 0;
    int k = 0;
    while (k < n && at < b->n) {
        const char *nl = memchr(b->p + at, '\n', b->n - at);
        int e, g;
        size_t no, ne;
        if (!nl || sscanf(b->p + at, "@ %d %d %zu %zu", &e, &g, &no, &ne) != 4) break;
        size_t len = (size_t)(nl - (b->p + at)) + 1 + no + ne;
        if (at + len > b->n) break;
        at += len;
        k++;
    }
    if (at && cli_batch_write_all(1, b->p, at)) return -1;
    static const char msg[] = "wrsim batch: error: the process running this case's group ended "
                              "without its result\n";
    for (; k < n; k++) {
        const char *m = err->n ? err->p : msg;
        size_t nm = err->n ? err->n : sizeof msg - 1;
        char fh[96];
        int hl = snprintf(fh, sizeof fh, "@ %d 1 0 %zu\n", termsig ? 128 + termsig : WR_EXIT_FAIL, nm);
        if (cli_batch_write_all(1, fh, (size_t)hl) || cli_batch_write_all(1, m, nm)) return -1;
    }
    return 0;
}

int cli_batch_worker_main(void)
{
    signal(SIGPIPE, SIG_IGN);
    for (;;) {
        char head[48];
        size_t k = 0;
        while (k < sizeof head - 1) { /* "<bytes>\n" or "g<cases> <bytes>\n" */
            ssize_t g = read(0, head + k, 1);
            if (g < 0 && errno == EINTR) continue;
            if (g <= 0) return 0; /* the batch closed our stdin: done */
            if (head[k++] == '\n') break;
        }
        head[k] = 0;
        int ncase = 1;
        char *lp = head;
        if (head[0] == 'g') {
            ncase = (int)strtol(head + 1, &lp, 10);
            if (ncase < 2 || ncase > WR_BATCH_GROUP_MAX) return WR_EXIT_FAIL;
        }
        size_t len = strtoul(lp, NULL, 10);
        if (len == 0 || len > (1u << 24)) return WR_EXIT_FAIL;
        char *a = malloc(len + 1);
        if (!a || read_all(0, a, len)) return WR_EXIT_FAIL;
        a[len] = 0;
        int argc = 0;
        for (size_t i = 0; i < len; i++) argc += a[i] == 0;
        char **argv = calloc((size_t)argc + 1, sizeof *argv);
        if (!argv) return WR_EXIT_FAIL;
        for (size_t i = 0, j = 0; i < len; i += strlen(a + i) + 1) argv[j++] = a + i;
        /* a group: case c's argv starts at cargv[c], ends at an empty string (made NULL) */
        char **cargv[WR_BATCH_GROUP_MAX];
        int cargc[WR_BATCH_GROUP_MAX];
        if (ncase > 1) {
            int c = 0, start = 0;
            for (int i = 0; i < argc; i++)
                if (!*argv[i]) {
                    if (c == ncase) return WR_EXIT_FAIL;
                    argv[i] = NULL;
                    cargv[c] = argv + start;
                    cargc[c++] = i - start;
                    start = i + 1;
                }
            if (c != ncase) return WR_EXIT_FAIL;
        }
        int po[2], pe[2];
        if (pipe2(po, O_CLOEXEC) || pipe2(pe, O_CLOEXEC)) return WR_EXIT_FAIL;
        fflush(NULL);
        pid_t pid = fork();
        if (pid == 0) {
            if (ncase > 1) cli_batch_group_child(ncase, cargc, cargv, po[1], pe[1]);
            run_case(argc, argv, po[1], pe[1]);
        }
        close(po[1]);
        close(pe[1]);
        buf b[2] = {{0}};
        int fds[2] = {po[0], pe[0]}, big = 0;
        while (pid > 0 && (fds[0] >= 0 || fds[1] >= 0)) {
            struct pollfd pf[2];
            int map[2], n = 0;
            for (int s = 0; s < 2; s++)
                if (fds[s] >= 0) {
                    pf[n] = (struct pollfd){.fd = fds[s], .events = POLLIN};
                    map[n++] = s;
                }
            if (poll(pf, (nfds_t)n, -1) < 0) {
                if (errno == EINTR) continue;
                break;
            }
            for (int j = 0; j < n; j++) {
                if (!(pf[j].revents & (POLLIN | POLLHUP | POLLERR))) continue;
                char tmp[65536];
                ssize_t g = read(fds[map[j]], tmp, sizeof tmp);
                if (g < 0 && errno == EINTR) continue;
                if (g > 0 && b[map[j]].n + (size_t)g <= WR_BATCH_MAX_CAPTURE &&
                    buf_add(&b[map[j]], tmp, (size_t)g) == 0)
                    continue;
                if (g > 0) { /* over-long output: stop the case */
                    big = 1;
                    kill(pid, SIGKILL);
                }
                close(fds[map[j]]);
                fds[map[j]] = -1;
            }
        }
        for (int s = 0; s < 2; s++)
            if (fds[s] >= 0) close(fds[s]);
        int st = 0, ex = WR_EXIT_FAIL, sig = 0, termsig = 0;
        if (pid > 0) {
            while (waitpid(pid, &st, 0) < 0 && errno == EINTR) {
            }
            if (WIFEXITED(st)) {
                ex = WEXITSTATUS(st);
                if (ex == WR_EXIT_NOT_COMMITTED && ncase == 1) /* run again on --resume */
                    sig = 1, ex = WR_EXIT_FAIL;
            } else {
                sig = !big; /* killed from outside: not committed, run again on --resume */
                termsig = WIFSIGNALED(st) ? WTERMSIG(st) : 0;
                ex = 128 + termsig;
            }
        }
        if (big) {
            b[1].n = 0;
            buf_add(&b[1], "wrsim batch: error: the case wrote more than 256 MiB\n", 53);
        }
        int bad;
        if (ncase > 1) {
            bad = forward_group(ncase, &b[0], &b[1], termsig);
        } else {
            char fh[96];
            int hl = snprintf(fh, sizeof fh, "@ %d %d %zu %zu\n", ex, sig, b[0].n, b[1].n);
            bad = cli_batch_write_all(1, fh, (size_t)hl) ||
                  cli_batch_write_all(1, b[0].p ? b[0].p : "", b[0].n) ||
                  cli_batch_write_all(1, b[1].p ? b[1].p : "", b[1].n);
        }
        free(b[0].p);
        free(b[1].p);
        free(argv);
        free(a);
        if (bad) return WR_EXIT_FAIL;
    }
}
