/* --plot of the computing commands: data, editable gnuplot script, rendered image (plot.h). */
#define _XOPEN_SOURCE 700
#include "plot.h"

#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "repro.h"

static int is_exec(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode) && access(path, X_OK) == 0;
}

void cli_gnuplot_find(char *out, size_t n, char *why, size_t why_n)
{
    out[0] = '\0';
    const char *env = getenv("WRSIM_GNUPLOT");
    const char *name = env && *env ? env : "gnuplot";
    if (!strcmp(name, "none") || !strcmp(name, "off")) {
        snprintf(why, why_n, "disabled by WRSIM_GNUPLOT=%s", name);
        return;
    }
    if (strchr(name, '/')) {
        if (is_exec(name)) snprintf(out, n, "%s", name);
        else snprintf(why, why_n, "WRSIM_GNUPLOT=%s is not an executable file", name);
        return;
    }
    const char *path = getenv("PATH");
    char buf[8192];
    snprintf(buf, sizeof buf, "%s", path ? path : "/usr/bin:/bin");
    for (char *save = NULL, *d = strtok_r(buf, ":", &save); d; d = strtok_r(NULL, ":", &save)) {
        char cand[4096];
        snprintf(cand, sizeof cand, "%s/%s", *d ? d : ".", name);
        if (is_exec(cand)) {
            snprintf(out, n, "%s", cand);
            return;
        }
    }
    snprintf(why, why_n, "'%s' was not found on PATH%s", name,
             env && *env ? " (from WRSIM_GNUPLOT)" : "");
}

void cli_gp_style(FILE *gp)
{
    fprintf(gp, "set datafile separator ','\n"
                "set grid lc rgb '#d0d0d0'\n"
                "set key box opaque samplen 3\n"
                "set linetype 1 lc rgb '#0b3d91' lw 2 dt 1\n"
                "set linetype 2 lc rgb '#c0392b' lw 2 dt 3\n"
                "set linetype 3 lc rgb '#1e8449' lw 2 dt 2\n"
                "set linetype 4 lc rgb '#7d3c98' lw 2 dt 4\n"
                "set linetype 5 lc rgb '#d68910' lw 2 dt 1\n"
                "set linetype 6 lc rgb '#117a8b' lw 2 dt 1\n"
                "set linetype 7 lc rgb '#444444' lw 2 dt 1\n");
}

void cli_gp_str(FILE *gp, const char *s)
{
    fputc('\'', gp);
    for (; *s; s++) {
        if (*s == '\'') fputc('\'', gp);
        fputc(*s, gp);
    }
    fputc('\'', gp);
}

void cli_plot_option(wr_optset *s, const char **dest, const char *what)
{
    static char help[8][400];
    static int k;
    char *h = help[k++ % 8];
    snprintf(h, sizeof help[0], "plot %s into FILE (.png, .svg or .pdf by its extension), with its "
             "data FILE.csv and an editable gnuplot script FILE.gp beside it (gnuplot needed; "
             "WRSIM_GNUPLOT=none: data and script only)", what);
    wr_opt_add(s, (wr_opt){"plot", OPT_STRING, Q_NUMBER, dest, "FILE", h, NULL});
}

/* The extension of path (png, svg, pdf) into fmt; -1 if none of them. */
static int plot_format(const char *path, char fmt[4])
{
    const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
    if (!dot || (slash && dot < slash) || dot == path || (slash && dot == slash + 1)) return -1;
    if (strcmp(dot, ".png") && strcmp(dot, ".svg") && strcmp(dot, ".pdf")) return -1;
    snprintf(fmt, 4, "%s", dot + 1);
    return 0;
}

int cli_plot_check(const char *path, const char *cmd)
{
    char fmt[4], gp[4096], why[512];
    if (!path || !*path || plot_format(path, fmt)) {
        wr_cli_error(cmd, "--plot %s: give FILE.png, FILE.svg or FILE.pdf (the data and the "
                     "gnuplot script go beside it as FILE.csv and FILE.gp)", path ? path : "");
        return WR_EXIT_USAGE;
    }
    cli_gnuplot_find(gp, sizeof gp, why, sizeof why);
    const char *env = getenv("WRSIM_GNUPLOT");
    if (!*gp && !(env && (!strcmp(env, "none") || !strcmp(env, "off")))) {
        wr_cli_error(cmd, "--plot %s: no gnuplot to render it (%s): install gnuplot (Debian "
                     "gnuplot-nox) or set WRSIM_GNUPLOT=none to write the data and the script "
                     "only", path, why);
        return WR_EXIT_FAIL;
    }
    return WR_EXIT_OK;
}

/* path with its extension replaced by ext. */
static void sibling(const char *path, const char *ext, char *out, size_t n)
{
    snprintf(out, n, "%s", path);
    char *dot = strrchr(out, '.');
    if (dot) *dot = '\0';
    strncat(out, ext, n - strlen(out) - 1);
}

static const char *base(const char *p)
{
    const char *s = strrchr(p, '/');
    return s ? s + 1 : p;
}

int cli_plot_open(cli_plot *p, const char *path, int width, int height, const char *title,
                  const char *cmd)
{
    memset(p, 0, sizeof *p);
    if (cli_plot_check(path, cmd)) return WR_EXIT_USAGE;
    plot_format(path, p->fmt);
    snprintf(p->img, sizeof p->img, "%s", path);
    p->width = width;
    p->height = height;
    char csv[4096], gp[4096];
    sibling(path, ".csv", csv, sizeof csv);
    sibling(path, ".gp", gp, sizeof gp);
    snprintf(p->csv_name, sizeof p->csv_name, "%s", base(csv));
    snprintf(p->img_name, sizeof p->img_name, "%s", base(path));
    if (wr_out_open(&p->csv, csv, cmd)) return WR_EXIT_FAIL;
    if (wr_out_open(&p->gp, gp, cmd)) {
        wr_out_abort(&p->csv);
        return WR_EXIT_FAIL;
    }
    FILE *g = p->gp.fp;
    fprintf(g, "# %s: %s\n# Written by wrsim %s (`wrsim %s --plot`). Edit freely, then render it "
               "in this\n# directory with:   gnuplot %s      (reads %s, writes %s)\n",
            base(gp), title, WRSIM_VERSION, cmd, base(gp), p->csv_name, p->img_name);
    fprintf(g, "W = %d; H = %d\nif (!exists(\"outfile\")) outfile = ", width, height);
    cli_gp_str(g, p->img_name);
    fprintf(g, "\n");
    if (!strcmp(p->fmt, "png"))
        fprintf(g, "eval sprintf(\"set terminal %%s size %%d,%%d enhanced font 'DejaVu Sans,10'\", "
                   "strstrt(GPVAL_TERMINALS, \"pngcairo\") > 0 ? \"pngcairo\" : \"png\", W, H)\n");
    else if (!strcmp(p->fmt, "svg"))
        fprintf(g, "eval sprintf(\"set terminal svg size %%d,%%d enhanced font 'DejaVu Sans,10' "
                   "background rgb 'white'\", W, H)\n");
    else
        fprintf(g, "eval sprintf(\"set terminal pdfcairo size %%.4fin,%%.4fin enhanced font "
                   "'DejaVu Sans,10'\", W / 72.0, H / 72.0)\n");
    fprintf(g, "set output outfile\n");
    cli_gp_style(g);
    fprintf(g, "set title ");
    cli_gp_str(g, title);
    fprintf(g, " noenhanced\n# ---- the figure ----\n");
    return WR_EXIT_OK;
}

void cli_plot_abort(cli_plot *p)
{
    if (p->csv.fp) wr_out_abort(&p->csv);
    if (p->gp.fp) wr_out_abort(&p->gp);
}

int cli_plot_table(const char *path, int width, int height, const char *title, const char *data,
                   size_t n, const char *script, const char *cmd)
{
    cli_plot p;
    if (cli_plot_open(&p, path, width, height, title, cmd)) return WR_EXIT_FAIL;
    fwrite(data, 1, n, p.csv.fp);
    for (const char *s = script; *s;) {
        const char *at = strstr(s, "@CSV@");
        if (!at) {
            fputs(s, p.gp.fp);
            break;
        }
        fwrite(s, 1, (size_t)(at - s), p.gp.fp);
        cli_gp_str(p.gp.fp, p.csv_name);
        s = at + 5;
    }
    return cli_plot_finish(&p, cmd);
}

/* (plot.h) */
void cli_plot_history_script(FILE *gp, const char *csv, int mb, double load_N)
{
    const char *F = mb ? "force_1_N" : "force_N";
    fprintf(gp,
            "set xlabel 'time (ms)'\nset ylabel 'contact force (kN)'\nset key top right\nset autoscale xfix\n"
            "stats '%s' using (column('%s')) nooutput\nFmax = STATS_max / 1e3\n"
            "set yrange [0:Fmax * 1.15]\n"
            "plot '%s' using (1e3 * column('t_s')):(column('%s') <= 0 ? Fmax * 1.15 : 1/0) "
            "with impulses lc rgb '#f4c7c3' lw 2 title 'loss of contact', \\\n"
            "     '' using (1e3 * column('t_s')):(1e-3 * column('%s')) with lines lt 1 "
            "title 'force (wheel 1)', \\\n"
            "     %.17g with lines lt 7 lw 1 dt 2 title 'static load'\n",
            csv, F, csv, F, F, 1e-3 * load_N);
}

pid_t cli_gnuplot_spawn(const char *gnuplot, const char *dir, const char *log, const char *expr,
                        const char *script)
{
    pid_t pid = fork();
    if (pid != 0) return pid;
    /* child: only async-signal-safe calls until exec */
    if (chdir(dir) != 0) _exit(126);
    int in = open("/dev/null", O_RDONLY);
    int out = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || out < 0) _exit(126);
    dup2(in, 0);
    dup2(out, 1);
    dup2(out, 2);
    char *with[] = {(char *)gnuplot, "-e", (char *)expr, (char *)script, NULL};
    char *without[] = {(char *)gnuplot, (char *)script, NULL};
    execv(gnuplot, expr ? with : without);
    _exit(127);
}

/* Run gnuplot on the committed script in the image's directory, output to tmp (a basename);
 * 0 when it exits 0. */
static int render(const char *gnuplot, const char *dir, const char *script, const char *tmp,
                  char *log, size_t log_n)
{
    char expr[4300], log_name[4300];
    snprintf(expr, sizeof expr, "outfile='%s'", tmp);
    snprintf(log_name, sizeof log_name, "%s.log", tmp); /* opened in dir */
    snprintf(log, log_n, "%s/%s", dir, log_name);
    pid_t pid = cli_gnuplot_spawn(gnuplot, dir, log_name, expr, script);
    if (pid < 0) return -1;
    int st = 0;
    while (waitpid(pid, &st, 0) < 0) {}
    return WIFEXITED(st) && WEXITSTATUS(st) == 0 ? 0 : -1;
}

/* Is the rendered file what it should be (a PNG of the size, an SVG, a PDF)? */
static int rendered_ok(const cli_plot *p, const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return 0;
    unsigned char b[64];
    size_t n = fread(b, 1, sizeof b, f);
    fclose(f);
    if (!strcmp(p->fmt, "png")) {
        int w = 0, h = 0;
        return repro_png_size(b, n, &w, &h) == 0 && w == p->width && h == p->height;
    }
    if (!strcmp(p->fmt, "pdf")) return n >= 5 && !memcmp(b, "%PDF-", 5);
    return n >= 5 && (strstr((const char *)b, "<?xml") || strstr((const char *)b, "<svg"));
}

int cli_plot_finish(cli_plot *p, const char *cmd)
{
    fprintf(p->gp.fp, "# ---- end of the figure ----\nset output\n");
    char gnuplot[4096], why[512];
    cli_gnuplot_find(gnuplot, sizeof gnuplot, why, sizeof why);
    if (wr_out_commit(&p->csv, cmd)) {
        wr_out_abort(&p->gp);
        return WR_EXIT_FAIL;
    }
    if (wr_out_commit(&p->gp, cmd)) {
        unlink(p->csv.path);
        return WR_EXIT_FAIL;
    }
    if (!*gnuplot) {
        fprintf(stderr, "wrsim %s: --plot: %s and %s written, %s not rendered (%s)\n", cmd,
                p->csv.path, p->gp.path, p->img, why);
        return WR_EXIT_OK;
    }
    char dir[4096], tmp[4200], tmp_path[8400], log[8400], script[4096];
    snprintf(dir, sizeof dir, "%s", p->gp.path);
    char *slash = strrchr(dir, '/');
    if (slash) *slash = '\0';
    else snprintf(dir, sizeof dir, ".");
    snprintf(script, sizeof script, "%s", base(p->gp.path));
    snprintf(tmp, sizeof tmp, ".%s.tmp.%ld", p->img_name, (long)getpid());
    snprintf(tmp_path, sizeof tmp_path, "%s/%s", dir, tmp);
    wr_cli_temp_register(tmp_path, 0);
    int ok = render(gnuplot, dir, script, tmp, log, sizeof log) == 0 && rendered_ok(p, tmp_path);
    char target[8400];
    snprintf(target, sizeof target, "%s/%s", dir, p->img_name);
    if (ok && rename(tmp_path, target) != 0) ok = 0;
    wr_cli_temp_forget(tmp_path);
    if (!ok) {
        unlink(tmp_path);
        unlink(p->csv.path);
        unlink(p->gp.path);
        FILE *lf = fopen(log, "r");
        char line[300] = "";
        if (lf) {
            while (fgets(line, sizeof line, lf) && !strstr(line, "rror")) {}
            fclose(lf);
        }
        unlink(log);
        line[strcspn(line, "\n")] = '\0';
        wr_cli_error(cmd, "--plot %s: gnuplot could not render it%s%s: nothing written", p->img,
                     *line ? ": " : "", line);
        return WR_EXIT_FAIL;
    }
    unlink(log);
    return WR_EXIT_OK;
}
