/*
 * The report of `wrsim reproduce`: report.md, report.html (self-contained: PNGs as base64
 * data URIs), claims.csv and figures.csv, from the claims the library judged (wr_repro_run).
 *
 * The claims table has a fixed column order, in both report.md and claims.csv:
 *     id | claim | paper | wrsim | tolerance | verdict | notes
 * verdict is exactly one of "agrees", "differs" or "not computed"; notes say why a claim
 * differs, and what a value depends on (random phases: spread over realisations; the
 * reconstructed Fig. 11 spectra).
 */
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "repro.h"

/* The verdict as the reports show it: a verdict resting on the reconstructed Fig. 11 spectra
 * says so ("differs — reconstructed input"); claims.csv keeps the bare verdict. */
static void verdict_label(const wr_repro_claim *k, char *buf, size_t n)
{
    int judged = k->verdict == WR_REPRO_AGREES || k->verdict == WR_REPRO_DIFFERS;
    snprintf(buf, n, "%s%s", wr_repro_verdict_str(k->verdict),
             judged && k->reconstructed ? " — reconstructed input" : "");
}

/* Links from a claim's place in the paper (e.g. "§3.2, Figs 6-8", "§4.2, Fig. 15a") to the
 * figures of this run: each number after "Fig" (a range a-b counts every figure in it) whose
 * figure figNN was made. */
static void html_fig_links(const repro_ctx *c, FILE *fp, const char *where)
{
    const char *p = strstr(where, "Fig");
    if (!p) return;
    p += 3;
    while (*p == 's' || *p == '.' || *p == ' ') p++;
    char *end = NULL;
    long a = strtol(p, &end, 10), b = a;
    if (end == p) return;
    if (*end == '-') b = strtol(end + 1, NULL, 10);
    for (long n = a; n <= b && n < a + 20; n++) {
        char id[16];
        snprintf(id, sizeof id, "fig%02ld", n);
        for (int i = 0; i < c->nfigs; i++)
            if (!strcmp(c->figs[i].id, id) && c->figs[i].computed)
                fprintf(fp, " <a href=\"#%s\">Fig. %ld</a>", id, n);
    }
}

/* The notes cell: the reason plus what the value depends on. */
static void notes(const wr_repro_claim *k, char *buf, size_t n)
{
    const char *why = k->why[0] ? k->why
                      : k->verdict == WR_REPRO_PENDING ? "not computed: its figure was not selected"
                                                     : "";
    snprintf(buf, n, "%s%s%s%s%s", why,
             k->random ? (why[0] ? "; " : "") : "",
             k->random ? "depends on random phases: spread over realisations" : "",
             k->reconstructed ? ((why[0] || k->random) ? "; " : "") : "",
             k->reconstructed ? "depends on the RECONSTRUCTED Fig. 11 spectra (model.md 5.4)"
                              : "");
}

/* Markdown table cell: no '|' or newline. */
static void md_cell(FILE *fp, const char *s)
{
    for (; *s; s++) {
        if (*s == '|')
            fputs("\\|", fp);
        else if (*s == '\n')
            fputc(' ', fp);
        else
            fputc(*s, fp);
    }
}

static void html_text(FILE *fp, const char *s)
{
    for (; *s; s++) {
        switch (*s) {
        case '<': fputs("&lt;", fp); break;
        case '>': fputs("&gt;", fp); break;
        case '&': fputs("&amp;", fp); break;
        case '"': fputs("&quot;", fp); break;
        default: fputc(*s, fp);
        }
    }
}

static void count_verdicts(const repro_ctx *c, int *agree, int *differ, int *none)
{
    *agree = *differ = *none = 0;
    for (int i = 0; i < REPRO_NCLAIMS; i++) {
        int v = c->claims[i].verdict;
        if (v == WR_REPRO_AGREES)
            (*agree)++;
        else if (v == WR_REPRO_DIFFERS)
            (*differ)++;
        else
            (*none)++;
    }
}

static void utc_now(char *buf, size_t n)
{
    time_t t = time(NULL);
    struct tm tm;
    gmtime_r(&t, &tm);
    strftime(buf, n, "%Y-%m-%d %H:%M:%S UTC", &tm);
}

#define RENDER_HINT                                                                        \
    "render it with `gnuplot %s.gp` in the result directory (or all: `for f in *.gp; do "     \
    "gnuplot \"$f\"; done`)"

static void write_md(repro_ctx *c, FILE *fp, const char *when)
{
    int na, nd, nn;
    count_verdicts(c, &na, &nd, &nn);
    fprintf(fp,
            "# wrsim reproduction of Wu & Thompson, ISVR TM 852 (2000)\n\n"
            "*Theoretical investigations of wheel/rail non-linear interaction due to roughness "
            "excitation*, recomputed from first principles by wrsim %s (`wrsim reproduce%s`) on "
            "%s; wall time %.1f s.\n\n"
            "**%d of %d claims agree, %d differ, %d not computed.**\n\n",
            WRSIM_VERSION, c->quick ? " --quick" : "", when, c->wall_s, na, REPRO_NCLAIMS, nd,
            nn);
    if (!c->gnuplot[0])
        fprintf(fp,
                "> **Figures not rendered**: gnuplot is not available (%s). The data (`*.csv`) "
                "and the scripts (`*.gp`) are complete: install gnuplot (Debian: `apt-get "
                "install gnuplot-nox`) and run `for f in *.gp; do gnuplot \"$f\"; done` in this "
                "directory to make the PNG and SVG files.\n\n",
                c->gnuplot_why);
    fprintf(fp, "## Claims (model.md §11)\n\n"
                "Fixed columns; the same table is in `claims.csv`. Tolerances say what "
                "\"agrees\" means for each statement.\n\n"
                "| id | claim | paper | wrsim | tolerance | verdict | notes |\n"
                "|---|---|---|---|---|---|---|\n");
    for (int i = 0; i < REPRO_NCLAIMS; i++) {
        const wr_repro_claim *k = &c->claims[i];
        char nb[1200];
        notes(k, nb, sizeof nb);
        fprintf(fp, "| %d | ", k->id);
        md_cell(fp, k->claim);
        fprintf(fp, " (%s) | ", k->where);
        md_cell(fp, k->paper);
        fputs(" | ", fp);
        md_cell(fp, k->wrsim[0] ? k->wrsim : "-");
        fputs(" | ", fp);
        md_cell(fp, k->tolerance[0] ? k->tolerance : "-");
        char vl[96];
        verdict_label(k, vl, sizeof vl);
        fprintf(fp, " | %s | ", vl);
        md_cell(fp, nb[0] ? nb : "-");
        fputs(" |\n", fp);
    }
    fprintf(fp, "\n## Figures\n\n");
    for (int i = 0; i < c->nfigs; i++) {
        const repro_fig *f = &c->figs[i];
        fprintf(fp, "### %s\n\n", f->title);
        if (!f->computed) {
            fprintf(fp, "**not computed: %s**\n\n", f->reason[0] ? f->reason : "unknown");
            continue;
        }
        fprintf(fp, "%s\n\n", f->caption);
        if (f->rendered)
            fprintf(fp, "![%s](%s.png)\n\n[SVG](%s.svg) · ", f->id, f->id, f->id);
        else {
            fprintf(fp, "*Not rendered (%s):* ",
                    c->gnuplot[0] ? f->render_msg : "no gnuplot");
            fprintf(fp, RENDER_HINT, f->id);
            fprintf(fp, ".\n\n");
        }
        fprintf(fp, "script `%s.gp` · data", f->id);
        for (int j = 0; j < f->ncsv; j++) fprintf(fp, " `%s`", f->csv[j]);
        fprintf(fp, "\n\n");
    }
    fprintf(fp, "## Run\n\n"
                "- wrsim version: %s\n"
                "- command: `wrsim reproduce --out %s%s --realisations %d --seed %u`\n"
                "- random study: %d realisation(s), seeds %u to %u (MT19937, one seed per "
                "realisation; the same seeds for every spectrum and load)\n"
                "- threads (OpenMP): %d\n"
                "- gnuplot: %s\n"
                "- wall time: %.2f s\n",
            WRSIM_VERSION, c->out_dir, c->quick ? " --quick" : "", c->nreal, c->seed, c->nreal,
            c->seed, c->seed + (uint32_t)(c->nreal > 0 ? c->nreal - 1 : 0), c->nthreads,
            c->gnuplot[0] ? c->gnuplot : c->gnuplot_why, c->wall_s);
    for (int i = 0; i < c->nparams; i++) fprintf(fp, "- %s\n", c->params[i]);
    fprintf(fp, "\nModel: TM 852 Table 1 (wheel, contact, track) and Table 2 (the MDOF track "
                "integrated in the time domain). The four Fig. 11 roughness spectra are "
                "RECONSTRUCTED (model.md §5.4), not digitised from the paper: every result of "
                "§4 depends on that reconstruction.\n");
}

static void write_html(repro_ctx *c, FILE *fp, const char *when)
{
    int na, nd, nn;
    count_verdicts(c, &na, &nd, &nn);
    fprintf(fp,
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
            "<title>wrsim reproduction of ISVR TM 852</title>\n<style>\n"
            "body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;"
            "line-height:1.4}\n"
            "table{border-collapse:collapse;font-size:0.9em}td,th{border:1px solid #bbb;"
            "padding:4px 6px;vertical-align:top}th{background:#eee}\n"
            ".agrees{background:#e3f4e3}.differs{background:#fbe3d6}.none{background:#eee}\n"
            "img{max-width:100%%;border:1px solid #ccc}figure{margin:1.5em 0}"
            "figcaption{font-size:0.9em}\n"
            ".warn{background:#fff3cd;padding:0.6em;border:1px solid #e0c060}\n"
            "</style></head><body>\n"
            "<h1>wrsim reproduction of Wu &amp; Thompson, ISVR TM 852 (2000)</h1>\n"
            "<p><i>Theoretical investigations of wheel/rail non-linear interaction due to "
            "roughness excitation</i>, recomputed from first principles by wrsim %s on %s; "
            "wall time %.1f s.</p>\n<p><b>%d of %d claims agree, %d differ, %d not "
            "computed.</b></p>\n",
            WRSIM_VERSION, when, c->wall_s, na, REPRO_NCLAIMS, nd, nn);
    if (!c->gnuplot[0]) {
        fputs("<p class=\"warn\"><b>Figures not rendered</b>: gnuplot is not available (", fp);
        html_text(fp, c->gnuplot_why);
        fputs("). The data (*.csv) and scripts (*.gp) are complete: install gnuplot and run "
              "<code>for f in *.gp; do gnuplot \"$f\"; done</code> in the result "
              "directory.</p>\n",
              fp);
    }
    fputs("<nav><h2>Contents</h2>\n<ul>\n<li><a href=\"#claims\">Claims</a></li>\n"
          "<li><a href=\"#figures\">Figures</a><ul>\n", fp);
    for (int i = 0; i < c->nfigs; i++) {
        fprintf(fp, "<li><a href=\"#%s\">", c->figs[i].id);
        html_text(fp, c->figs[i].title);
        fputs("</a></li>\n", fp);
    }
    fputs("</ul></li>\n<li><a href=\"#run\">Run</a></li>\n</ul></nav>\n", fp);
    fputs("<h2 id=\"claims\">Claims (model.md §11)</h2>\n<table>\n<tr><th>id</th><th>claim</th><th>paper</th>"
          "<th>wrsim</th><th>tolerance</th><th>verdict</th><th>notes</th></tr>\n",
          fp);
    for (int i = 0; i < REPRO_NCLAIMS; i++) {
        const wr_repro_claim *k = &c->claims[i];
        char nb[1200];
        notes(k, nb, sizeof nb);
        const char *cls = k->verdict == WR_REPRO_AGREES    ? "agrees"
                          : k->verdict == WR_REPRO_DIFFERS ? "differs"
                                                        : "none";
        fprintf(fp, "<tr class=\"%s\" id=\"claim%d\"><td>%d</td><td>", cls, k->id, k->id);
        html_text(fp, k->claim);
        fputs(" (", fp);
        html_text(fp, k->where);
        fputs(")", fp);
        html_fig_links(c, fp, k->where);
        fputs("</td><td>", fp);
        html_text(fp, k->paper);
        fputs("</td><td>", fp);
        html_text(fp, k->wrsim[0] ? k->wrsim : "-");
        fputs("</td><td>", fp);
        html_text(fp, k->tolerance);
        char vl[96];
        verdict_label(k, vl, sizeof vl);
        fputs("</td><td><b>", fp);
        html_text(fp, vl);
        fputs("</b></td><td>", fp);
        html_text(fp, nb);
        fputs("</td></tr>\n", fp);
    }
    fputs("</table>\n<h2 id=\"figures\">Figures</h2>\n", fp);
    for (int i = 0; i < c->nfigs; i++) {
        const repro_fig *f = &c->figs[i];
        fprintf(fp, "<figure id=\"%s\"><h3>", f->id);
        html_text(fp, f->title);
        fputs("</h3>\n", fp);
        if (!f->computed) {
            fputs("<p><b>not computed: ", fp);
            html_text(fp, f->reason[0] ? f->reason : "unknown");
            fputs("</b></p></figure>\n", fp);
            continue;
        }
        size_t len = 0;
        char name[64];
        snprintf(name, sizeof name, "%s.png", f->id);
        unsigned char *png = f->rendered ? repro_slurp(c, name, &len) : NULL;
        if (png) {
            fprintf(fp, "<img alt=\"%s\" width=\"%d\" src=\"data:image/png;base64,", f->id,
                    f->width);
            repro_base64(fp, png, len);
            fputs("\">\n", fp);
            free(png);
        } else {
            fprintf(fp, "<p><i>Not rendered (%s):</i> render it with <code>gnuplot %s.gp</code> "
                        "in the result directory.</p>\n",
                    c->gnuplot[0] ? f->render_msg : "no gnuplot", f->id);
        }
        fputs("<figcaption>", fp);
        html_text(fp, f->caption);
        fprintf(fp, " <br>Script <code>%s.gp</code>; data", f->id);
        for (int j = 0; j < f->ncsv; j++) fprintf(fp, " <code>%s</code>", f->csv[j]);
        fputs(".</figcaption></figure>\n", fp);
    }
    fprintf(fp, "<h2 id=\"run\">Run</h2>\n<ul>\n<li>wrsim %s; <code>wrsim reproduce --out ", WRSIM_VERSION);
    html_text(fp, c->out_dir);
    fprintf(fp, "%s --realisations %d --seed %u</code></li>\n<li>random study seeds %u to %u; "
                "threads %d; wall time %.2f s</li>\n",
            c->quick ? " --quick" : "", c->nreal, c->seed, c->seed,
            c->seed + (uint32_t)(c->nreal > 0 ? c->nreal - 1 : 0), c->nthreads, c->wall_s);
    for (int i = 0; i < c->nparams; i++) {
        fputs("<li>", fp);
        html_text(fp, c->params[i]);
        fputs("</li>\n", fp);
    }
    fputs("</ul>\n<p>The four Fig. 11 roughness spectra are RECONSTRUCTED (model.md §5.4), not "
          "digitised from the paper: every result of §4 depends on that reconstruction.</p>\n"
          "</body></html>\n",
          fp);
}

static void write_claims_csv(repro_ctx *c, FILE *fp)
{
    fputs("id,claim,paper,wrsim,tolerance,verdict,notes\n", fp);
    for (int i = 0; i < REPRO_NCLAIMS; i++) {
        const wr_repro_claim *k = &c->claims[i];
        char nb[1200];
        notes(k, nb, sizeof nb);
        fprintf(fp, "%d,", k->id);
        repro_csv_field(fp, k->claim);
        fputc(',', fp);
        repro_csv_field(fp, k->paper);
        fputc(',', fp);
        repro_csv_field(fp, k->wrsim[0] ? k->wrsim : "-");
        fputc(',', fp);
        repro_csv_field(fp, k->tolerance);
        fputc(',', fp);
        repro_csv_field(fp, wr_repro_verdict_str(k->verdict));
        fputc(',', fp);
        repro_csv_field(fp, nb);
        fputc('\n', fp);
    }
}

static void write_figures_csv(repro_ctx *c, FILE *fp)
{
    fputs("id,title,computed,rendered,png_width_px,png_height_px,files,note\n", fp);
    for (int i = 0; i < c->nfigs; i++) {
        const repro_fig *f = &c->figs[i];
        char files[512] = "";
        size_t u = 0;
        if (f->computed) {
            u += (size_t)snprintf(files + u, sizeof files - u, "%s.gp", f->id);
            for (int j = 0; j < f->ncsv && u < sizeof files; j++)
                u += (size_t)snprintf(files + u, sizeof files - u, " %s", f->csv[j]);
            if (f->rendered && u < sizeof files)
                snprintf(files + u, sizeof files - u, " %s.png %s.svg", f->id, f->id);
        }
        fprintf(fp, "%s,", f->id);
        repro_csv_field(fp, f->title);
        fprintf(fp, ",%d,%d,%d,%d,", f->computed, f->rendered, f->width, f->height);
        repro_csv_field(fp, files);
        fputc(',', fp);
        repro_csv_field(fp, !f->computed ? f->reason
                            : f->rendered ? ""
                            : c->gnuplot[0] ? f->render_msg
                                            : "not rendered: no gnuplot");
        fputc('\n', fp);
    }
}

int repro_report(repro_ctx *c)
{
    char when[64];
    utc_now(when, sizeof when);
    FILE *fp;
    if ((fp = repro_open(c, "report.md"))) {
        write_md(c, fp, when);
        repro_close(c, fp);
    }
    if ((fp = repro_open(c, "report.html"))) {
        write_html(c, fp, when);
        repro_close(c, fp);
    }
    if ((fp = repro_open(c, "claims.csv"))) {
        write_claims_csv(c, fp);
        repro_close(c, fp);
    }
    if ((fp = repro_open(c, "figures.csv"))) {
        write_figures_csv(c, fp);
        repro_close(c, fp);
    }
    return c->io_failed ? -1 : 0;
}
