/*
 * Figures of `wrsim reproduce`: the registry, the gnuplot scripts and their rendering.
 *
 * Every figure is data (CSV, unit-bearing headers) plus an editable gnuplot script <id>.gp
 * that reads the CSV by a relative name and writes <id>.png, <id>.svg and, when gnuplot has
 * the pdfcairo terminal (Debian's gnuplot-nox does), <id>.pdf when run in the result directory
 * (`gnuplot <id>.gp`). The script loops over the formats, so the plot commands are written
 * once; it uses the pngcairo terminal when gnuplot has it and the libgd png terminal otherwise.
 * The PDF page is the PNG's size at 72 px per inch, so fonts and proportions match.
 *
 * Rendering runs the scripts with the gnuplot found by repro_gp_find() (WRSIM_GNUPLOT, else
 * "gnuplot" on PATH; WRSIM_GNUPLOT=none disables it), a few at a time, each in a child
 * process whose working directory is the result directory, stdin /dev/null, and output to
 * <id>.log (kept only if rendering fails). A PNG counts as rendered only if it decodes to the
 * expected width and height in its IHDR chunk.
 */
#define _XOPEN_SOURCE 700
#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "plot.h"
#include "repro.h"

/* Concurrent gnuplot processes while rendering. */
#define REPRO_RENDER_JOBS 4

repro_fig *repro_fig_new(repro_ctx *c, const char *id, int width, int height, const char *title)
{
    if (c->nfigs >= REPRO_MAXFIGS) return NULL;
    repro_fig *f = &c->figs[c->nfigs++];
    memset(f, 0, sizeof *f);
    snprintf(f->id, sizeof f->id, "%s", id);
    snprintf(f->title, sizeof f->title, "%s", title);
    f->width = width;
    f->height = height;
    return f;
}

FILE *repro_fig_csv(repro_ctx *c, repro_fig *fig, const char *name)
{
    if (fig->ncsv < (int)(sizeof fig->csv / sizeof *fig->csv))
        snprintf(fig->csv[fig->ncsv++], sizeof fig->csv[0], "%s", name);
    return repro_open(c, name);
}

void repro_gp_str(FILE *gp, const char *s) { cli_gp_str(gp, s); }

FILE *repro_gp_begin(repro_ctx *c, repro_fig *fig)
{
    char name[64];
    snprintf(name, sizeof name, "%s.gp", fig->id);
    FILE *gp = repro_open(c, name);
    if (!gp) return NULL;
    fprintf(gp,
            "# %s.gp: %s\n"
            "# Written by wrsim %s (`wrsim reproduce`). Edit freely, then render it in this\n"
            "# directory with:   gnuplot %s.gp      (reads the CSV data beside it, writes\n"
            "# %s.png, %s.svg and, with the pdfcairo terminal, %s.pdf).\n",
            fig->id, fig->title, WRSIM_VERSION, fig->id, fig->id, fig->id, fig->id);
    for (int i = 0; i < fig->ncsv; i++) fprintf(gp, "# data: %s\n", fig->csv[i]);
    fprintf(gp,
            "W = %d; H = %d\n"
            "png_term = strstrt(GPVAL_TERMINALS, \"pngcairo\") > 0 ? \"pngcairo\" : \"png\"\n"
            "formats = strstrt(GPVAL_TERMINALS, \"pdfcairo\") > 0 ? \"png svg pdf\" : \"png svg\"\n"
            "do for [fmt in formats] {\n"
            "if (fmt eq \"png\") {\n"
            "  eval sprintf(\"set terminal %%s size %%d,%%d enhanced font 'DejaVu Sans,10'\", "
            "png_term, W, H)\n"
            "} else { if (fmt eq \"pdf\") {\n"
            "  eval sprintf(\"set terminal pdfcairo size %%.4fin,%%.4fin enhanced font "
            "'DejaVu Sans,10'\", W / 72.0, H / 72.0)\n"
            "} else {\n"
            "  eval sprintf(\"set terminal svg size %%d,%%d enhanced font 'DejaVu Sans,10' "
            "background rgb 'white'\", W, H)\n"
            "} }\n"
            "set output '%s.'.fmt\n"
            "reset\n",
            fig->width, fig->height, fig->id);
    cli_gp_style(gp);
    fprintf(gp, "# ---- the figure ----\n");
    return gp;
}

int repro_gp_end(repro_ctx *c, repro_fig *fig, FILE *gp)
{
    fprintf(gp, "# ---- end of the figure ----\nset output\n}\n");
    int rc = repro_close(c, gp);
    if (rc == 0) fig->computed = 1;
    return rc;
}

void repro_gp_find(repro_ctx *c)
{
    cli_gnuplot_find(c->gnuplot, sizeof c->gnuplot, c->gnuplot_why, sizeof c->gnuplot_why);
}

/* Start gnuplot on fig's script in c->dir; returns the child's pid or -1. */
static pid_t spawn_gnuplot(const repro_ctx *c, const repro_fig *fig)
{
    char script[64], log[64];
    snprintf(script, sizeof script, "%s.gp", fig->id);
    snprintf(log, sizeof log, "%s.log", fig->id);
    return cli_gnuplot_spawn(c->gnuplot, c->dir, log, NULL, script);
}

int repro_png_size(const unsigned char *b, size_t len, int *w, int *h)
{
    static const unsigned char sig[8] = {137, 80, 78, 71, 13, 10, 26, 10};
    if (len < 33 || memcmp(b, sig, 8) != 0 || memcmp(b + 12, "IHDR", 4) != 0) return -1;
    unsigned long W = (unsigned long)b[16] << 24 | (unsigned long)b[17] << 16 |
                      (unsigned long)b[18] << 8 | b[19];
    unsigned long H = (unsigned long)b[20] << 24 | (unsigned long)b[21] << 16 |
                      (unsigned long)b[22] << 8 | b[23];
    if (W == 0 || H == 0 || W > 100000 || H > 100000) return -1;
    *w = (int)W;
    *h = (int)H;
    return 0;
}

static void check_rendered(repro_ctx *c, repro_fig *f, int status)
{
    char name[64];
    size_t len = 0;
    snprintf(name, sizeof name, "%s.png", f->id);
    unsigned char *png = repro_slurp(c, name, &len);
    int w = 0, h = 0;
    snprintf(name, sizeof name, "%s.svg", f->id);
    size_t slen = 0;
    unsigned char *svg = repro_slurp(c, name, &slen);
    snprintf(name, sizeof name, "%s.pdf", f->id); /* optional: only with pdfcairo */
    size_t plen = 0;
    unsigned char *pdf = repro_slurp(c, name, &plen);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        snprintf(f->render_msg, sizeof f->render_msg, "gnuplot failed (exit %d): see %s.log",
                 WIFEXITED(status) ? WEXITSTATUS(status) : -1, f->id);
    else if (!png || repro_png_size(png, len, &w, &h) != 0)
        snprintf(f->render_msg, sizeof f->render_msg, "%s.png missing or not a PNG", f->id);
    else if (w != f->width || h != f->height)
        snprintf(f->render_msg, sizeof f->render_msg, "%s.png is %dx%d, expected %dx%d", f->id,
                 w, h, f->width, f->height);
    else if (!svg || slen < 100)
        snprintf(f->render_msg, sizeof f->render_msg, "%s.svg missing or empty", f->id);
    else if (pdf && (plen < 5 || memcmp(pdf, "%PDF-", 5) != 0))
        snprintf(f->render_msg, sizeof f->render_msg, "%s.pdf is not a PDF", f->id);
    else
        f->rendered = 1;
    free(png);
    free(svg);
    free(pdf);
    char log[4200];
    snprintf(log, sizeof log, "%s/%s.log", c->dir, f->id);
    if (f->rendered) {
        unlink(log);
    } else {
        /* a half-rendered figure must not look rendered */
        static const char *const ext[] = {"png", "svg", "pdf"};
        for (int k = 0; k < 3; k++) {
            char p[4200];
            snprintf(p, sizeof p, "%s/%s.%s", c->dir, f->id, ext[k]);
            unlink(p);
        }
    }
}

void repro_gp_render_all(repro_ctx *c)
{
    if (!c->gnuplot[0]) return;
    pid_t pids[REPRO_RENDER_JOBS];
    int which[REPRO_RENDER_JOBS], running = 0, next = 0, done = 0, todo = 0;
    for (int i = 0; i < c->nfigs; i++) todo += c->figs[i].computed;
    while (next < c->nfigs || running > 0) {
        while (running < REPRO_RENDER_JOBS && next < c->nfigs) {
            repro_fig *f = &c->figs[next];
            if (f->computed) {
                pid_t p = spawn_gnuplot(c, f);
                if (p < 0) {
                    snprintf(f->render_msg, sizeof f->render_msg, "cannot start gnuplot: %s",
                             strerror(errno));
                } else {
                    pids[running] = p;
                    which[running] = next;
                    running++;
                }
            }
            next++;
        }
        if (running == 0) break;
        int status = 0;
        pid_t p = waitpid(-1, &status, 0);
        if (p < 0) {
            if (errno == EINTR) continue;
            break;
        }
        for (int k = 0; k < running; k++)
            if (pids[k] == p) {
                check_rendered(c, &c->figs[which[k]], status);
                pids[k] = pids[running - 1];
                which[k] = which[running - 1];
                running--;
                done++;
                repro_progress(c, "rendered %d/%d figures", done, todo);
                break;
            }
    }
}
