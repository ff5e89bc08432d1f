/* Progress of long runs on stderr (cli/progress.h). */
#include "progress.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

double cli_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void cli_progress_start(cli_progress *p, const char *cmd, const char *unit)
{
    memset(p, 0, sizeof *p);
    p->cmd = cmd;
    p->unit = unit;
    const char *env = getenv("WRSIM_PROGRESS");
    if (env && (!strcmp(env, "0") || !strcmp(env, "off"))) p->mode = CLI_PROGRESS_OFF;
    else if (env && (!strcmp(env, "lines") || !strcmp(env, "every"))) p->mode = CLI_PROGRESS_LINES;
    else p->mode = isatty(2) ? CLI_PROGRESS_TTY : CLI_PROGRESS_LINES;
    p->every = env && !strcmp(env, "every");
    p->t0 = p->last = cli_now_s();
}

/* ", ETA 12 s" from the rate so far (empty when unknown or done). */
static void eta(char *s, size_t n, double el, long done, long total)
{
    s[0] = '\0';
    if (done > 0 && done < total && el > 0) snprintf(s, n, ", ETA %.0f s", el * (double)(total - done) / (double)done);
}

void cli_progress_update(cli_progress *p, long done, long total, const char *extra)
{
    if (p->mode == CLI_PROGRESS_OFF || total <= 0) return;
    const double now = cli_now_s(), el = now - p->t0;
    const int tenth = (int)(10 * done / total);
    if (p->mode == CLI_PROGRESS_TTY) {
        if (now - p->last < 0.25) return;
    } else if (!p->every && (el < 2.0 || (tenth <= p->last_tenth && now - p->last < 10.0))) {
        return;
    }
    char e[48];
    eta(e, sizeof e, el, done, total);
    fprintf(stderr, "%swrsim %s: %ld/%ld %s (%.0f %%), %.1f s%s%s%s", p->mode == CLI_PROGRESS_TTY ? "\r" : "",
            p->cmd, done, total, p->unit, 100.0 * (double)done / (double)total, el, e,
            extra ? extra : "", p->mode == CLI_PROGRESS_TTY ? "   " : "\n");
    fflush(stderr);
    p->last = now;
    p->last_tenth = tenth;
    p->printed = 1;
}

void cli_progress_end(cli_progress *p, long done, long total, const char *extra)
{
    if (p->mode == CLI_PROGRESS_OFF || !(p->printed || p->always_end)) return;
    fprintf(stderr, "%swrsim %s: %ld/%ld %s in %.1f s%s\n", p->mode == CLI_PROGRESS_TTY ? "\r" : "",
            p->cmd, done, total, p->unit, cli_now_s() - p->t0, extra ? extra : "");
    fflush(stderr);
}

void cli_progress_note(cli_progress *p, const char *msg)
{
    if (p->mode == CLI_PROGRESS_OFF) return;
    const double now = cli_now_s(), el = now - p->t0;
    if (p->mode == CLI_PROGRESS_TTY) {
        fprintf(stderr, "\r\033[K[%6.1f s] %s", el, msg);
    } else {
        if (!p->every && (el < 2.0 || (p->printed && now - p->last < 10.0))) return;
        fprintf(stderr, "wrsim %s: [%.1f s] %s\n", p->cmd, el, msg);
        p->last = now;
    }
    p->printed = 1;
    fflush(stderr);
}
