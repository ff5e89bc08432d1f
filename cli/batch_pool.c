/*
 * The process pool of `wrsim batch`: up to `slots` children of this executable run at once,
 * each with its stdout and stderr on pipes that one poll(2) loop drains (so a child never
 * blocks on a full pipe), in the manner of make -j. Children are started with posix_spawn,
 * never fork: the batch process may already hold threads (OpenBLAS, Open MPI), and only
 * async-signal-safe work may follow a fork in a threaded process. Each child gets
 * OMP_NUM_THREADS = threads and OPENBLAS_NUM_THREADS = 1 (the cases' parallelism is the pool;
 * OpenMP inside a case is optional, its results do not depend on the thread count).
 * Pipes are created close-on-exec, so no child inherits another's pipe ends.
 */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "batch.h"

extern char **environ;

#define WR_BATCH_MAX_CAPTURE ((size_t)256 << 20) /* per stream and case */

typedef struct buf {
    char *p;
    size_t n, cap;
} buf;

typedef struct slot {
    pid_t pid; /* 0: free */
    long tag;
    int fd[2]; /* stdout, stderr read ends; -1 once at EOF */
    buf b[2];
} slot;

struct wr_batch_pool {
    int nslots;
    slot *s;
    char **envp;
    char exe[PATH_MAX];
    char *last_out, *last_err; /* handed out by the last wait */
};

static int buf_add(buf *b, const char *data, size_t n)
{
    if (b->n + n + 1 > b->cap) {
        size_t cap = b->cap ? b->cap : 4096;
        while (cap < b->n + n + 1) cap *= 2;
        if (cap > WR_BATCH_MAX_CAPTURE) return -1;
        char *p = realloc(b->p, cap);
        if (!p) return -1;
        b->p = p;
        b->cap = cap;
    }
    memcpy(b->p + b->n, data, n);
    b->n += n;
    b->p[b->n] = 0;
    return 0;
}

static char **make_env(int threads)
{
    size_t n = 0;
    while (environ[n]) n++;
    char **e = calloc(n + 3, sizeof *e);
    if (!e) return NULL;
    size_t k = 0;
    for (size_t i = 0; i < n; i++)
        if (strncmp(environ[i], "OMP_NUM_THREADS=", 16) &&
            strncmp(environ[i], "OPENBLAS_NUM_THREADS=", 21))
            e[k++] = environ[i];
    char t[48];
    snprintf(t, sizeof t, "OMP_NUM_THREADS=%d", threads);
    e[k++] = strdup(t);
    e[k++] = strdup("OPENBLAS_NUM_THREADS=1");
    if (!e[k - 1] || !e[k - 2]) {
        free(e[k - 1]);
        free(e[k - 2]);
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
    free(e[k - 1]); /* the two strings make_env added */
    free(e[k - 2]);
    free(e);
}

static int self_exe(char *path, size_t n)
{
    ssize_t k = readlink("/proc/self/exe", path, n - 1);
    if (k <= 0) return -1;
    path[k] = 0;
    return 0;
}

int wr_batch_pool_create(int slots, int threads, wr_batch_pool **out)
{
    *out = NULL;
    wr_batch_pool *p = calloc(1, sizeof *p);
    if (!p) return -1;
    p->nslots = slots;
    p->s = calloc((size_t)slots, sizeof *p->s);
    p->envp = make_env(threads);
    if (!p->s || !p->envp || self_exe(p->exe, sizeof p->exe)) {
        wr_batch_pool_destroy(p);
        return -1;
    }
    for (int i = 0; i < slots; i++) p->s[i].fd[0] = p->s[i].fd[1] = -1;
    *out = p;
    return 0;
}

void wr_batch_pool_destroy(wr_batch_pool *p)
{
    if (!p) return;
    for (int i = 0; p->s && i < p->nslots; i++) {
        slot *s = &p->s[i];
        if (s->pid > 0) {
            kill(s->pid, SIGTERM);
            waitpid(s->pid, NULL, 0);
        }
        for (int k = 0; k < 2; k++) {
            if (s->fd[k] >= 0) close(s->fd[k]);
            free(s->b[k].p);
        }
    }
    free(p->s);
    free_env(p->envp);
    free(p->last_out);
    free(p->last_err);
    free(p);
}

int wr_batch_pool_running(const wr_batch_pool *p)
{
    int n = 0;
    for (int i = 0; i < p->nslots; i++) n += p->s[i].pid > 0;
    return n;
}

int wr_batch_pool_free_slots(const wr_batch_pool *p) { return p->nslots - wr_batch_pool_running(p); }

static pid_t spawn(const char *exe, char *const argv[], char **envp, int out_fd, int err_fd)
{
    posix_spawn_file_actions_t fa;
    if (posix_spawn_file_actions_init(&fa)) return -1;
    int bad = posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0) ||
              posix_spawn_file_actions_adddup2(&fa, out_fd, 1) ||
              posix_spawn_file_actions_adddup2(&fa, err_fd, 2);
    pid_t pid = -1;
    if (!bad) {
        int e = posix_spawn(&pid, exe, &fa, NULL, argv, envp);
        if (e) {
            errno = e;
            pid = -1;
        }
    }
    posix_spawn_file_actions_destroy(&fa);
    return pid;
}

int wr_batch_pool_start(wr_batch_pool *p, long tag, char *const argv[])
{
    slot *s = NULL;
    for (int i = 0; i < p->nslots && !s; i++)
        if (p->s[i].pid == 0) s = &p->s[i];
    if (!s) {
        errno = EBUSY;
        return -1;
    }
    int po[2], pe[2];
    if (pipe2(po, O_CLOEXEC)) return -1;
    if (pipe2(pe, O_CLOEXEC)) {
        close(po[0]);
        close(po[1]);
        return -1;
    }
    pid_t pid = spawn(p->exe, argv, p->envp, po[1], pe[1]);
    int e = errno;
    close(po[1]);
    close(pe[1]);
    if (pid < 0) {
        close(po[0]);
        close(pe[0]);
        errno = e;
        return -1;
    }
    s->pid = pid;
    s->tag = tag;
    s->fd[0] = po[0];
    s->fd[1] = pe[0];
    s->b[0].n = s->b[1].n = 0;
    return 0;
}

/* A slot whose pipes are both at EOF: reap it. Returns 1 with done filled. */
static int reap(wr_batch_pool *p, slot *s, wr_batch_done *done)
{
    int st = 0;
    while (waitpid(s->pid, &st, 0) < 0)
        if (errno != EINTR) return -1;
    memset(done, 0, sizeof *done);
    done->tag = s->tag;
    if (WIFEXITED(st)) {
        done->exit_code = WEXITSTATUS(st);
    } else {
        done->signaled = 1;
        done->exit_code = 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
    }
    free(p->last_out);
    free(p->last_err);
    /* hand the buffers over; the slot starts afresh */
    for (int k = 0; k < 2; k++)
        if (!s->b[k].p && buf_add(&s->b[k], "", 0)) return -1;
    p->last_out = done->out = s->b[0].p;
    p->last_err = done->err = s->b[1].p;
    done->nout = s->b[0].n;
    done->nerr = s->b[1].n;
    memset(s->b, 0, sizeof s->b);
    s->pid = 0;
    return 1;
}

int wr_batch_pool_wait(wr_batch_pool *p, int timeout_ms, wr_batch_done *done)
{
    for (;;) {
        struct pollfd pf[2 * p->nslots];
        int map[2 * p->nslots], n = 0;
        for (int i = 0; i < p->nslots; i++) {
            slot *s = &p->s[i];
            if (s->pid <= 0) continue;
            if (s->fd[0] < 0 && s->fd[1] < 0) return reap(p, s, done);
            for (int k = 0; k < 2; k++)
                if (s->fd[k] >= 0) {
                    pf[n] = (struct pollfd){.fd = s->fd[k], .events = POLLIN};
                    map[n++] = 2 * i + k;
                }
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
            slot *s = &p->s[map[j] / 2];
            int k = map[j] % 2;
            char tmp[65536];
            ssize_t got = read(s->fd[k], tmp, sizeof tmp);
            if (got < 0 && errno == EINTR) continue;
            if (got > 0 && buf_add(&s->b[k], tmp, (size_t)got) == 0) continue;
            /* EOF, a read error or an over-long capture: stop reading this stream */
            if (got > 0) kill(s->pid, SIGKILL);
            close(s->fd[k]);
            s->fd[k] = -1;
        }
        timeout_ms = 0; /* data arrived: return promptly once nothing more is ready */
    }
}

int wr_batch_run_one(char *const argv[], wr_batch_done *done, char **out_owned)
{
    wr_batch_pool *p;
    *out_owned = NULL;
    if (wr_batch_pool_create(1, 1, &p)) return -1;
    int rc = wr_batch_pool_start(p, 0, argv);
    if (!rc) {
        int w;
        while ((w = wr_batch_pool_wait(p, -1, done)) == 0) {
        }
        rc = w == 1 ? 0 : -1;
    }
    if (!rc) {
        *out_owned = p->last_out;
        p->last_out = NULL;
        done->err = NULL;
    }
    wr_batch_pool_destroy(p);
    return rc;
}
