/* --plot of the computing commands: data, editable gnuplot script, rendered image (plot.h). */
#ifndef _GNU_SOURCE
#define _GNU_SOURCE
#endif
#include "plot.h"

#include <errno.h>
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

void cli_plot_option(cli_optset *s, const char **dest, const char *what)
{
    static char help[8][400];
    static int k;
    char *h = help[k++ % 8];
    snprintf(h, sizeof help[0], "plot %s into FILE (.png, .svg or .pdf by its extension), with its "
             "data FILE.csv and an editable gnuplot script FILE.gp beside it (gnuplot needed; "
             "WRSIM_GNUPLOT=none: data and script only)", what);
    cli_opt_add(s, (cli_opt){"plot", OPT_STRING, Q_NUMBER, dest, "FILE", h, NULL});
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

/* Do a and b name the same file (by device and inode when both exist, else by name)? */
static int same_file(const char *a, const char *b)
{
    struct stat sa, sb;
    if (stat(a, &sa) == 0 && stat(b, &sb) == 0) return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
    return strcmp(a, b) == 0;
}

/* Is gp a script written by an earlier `wrsim ... --plot` (so its data and it may be replaced)? */
static int earlier_plot(const char *gp)
{
    FILE *f = fopen(gp, "r");
    if (!f) return 0;
    char l1[512] = "", l2[512] = "";
    int ok = fgets(l1, sizeof l1, f) && fgets(l2, sizeof l2, f) && l1[0] == '#' &&
             strstr(l2, "# Written by wrsim ") == l2 && strstr(l2, "--plot");
    fclose(f);
    return ok;
}

int cli_plot_check(const char *path, const char *out, const char *cmd)
{
    char fmt[4], gp[4096], why[512], csv[4096], script[4096];
    if (!path || !*path || plot_format(path, fmt)) {
        cli_error(cmd, "--plot %s: give FILE.png, FILE.svg or FILE.pdf (the data and the "
                     "gnuplot script go beside it as FILE.csv and FILE.gp)", path ? path : "");
        return WR_EXIT_USAGE;
    }
    if (strchr(path, '\'')) {
        cli_error(cmd, "--plot %s: a name with a single quote is refused (the gnuplot script "
                     "quotes its file names with it)", path);
        return WR_EXIT_USAGE;
    }
    struct stat st;
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode)) {
        cli_error(cmd, "--plot %s: is a directory", path);
        return WR_EXIT_USAGE;
    }
    sibling(path, ".csv", csv, sizeof csv);
    sibling(path, ".gp", script, sizeof script);
    const char *mine[3] = {path, csv, script};
    for (int k = 0; out && k < 3; k++)
        if (same_file(mine[k], out)) {
            cli_error(cmd, "--plot %s would write %s, the command's own output: choose another "
                         "name", path, mine[k]);
            return WR_EXIT_USAGE;
        }
    const int earlier = earlier_plot(script);
    for (int k = 1; k < 3 && !earlier; k++)
        if (access(mine[k], F_OK) == 0) {
            cli_error(cmd, "--plot %s would replace %s, which is not an earlier plot's (it may be "
                         "an input): choose another name", path, mine[k]);
            return WR_EXIT_USAGE;
        }
    cli_gnuplot_find(gp, sizeof gp, why, sizeof why);
    const char *env = getenv("WRSIM_GNUPLOT");
    if (!*gp && !(env && (!strcmp(env, "none") || !strcmp(env, "off")))) {
        cli_error(cmd, "--plot %s: no gnuplot to render it (%s): install gnuplot (Debian "
                     "gnuplot-nox) or set WRSIM_GNUPLOT=none to write the data and the script "
                     "only", path, why);
        return WR_EXIT_FAIL;
    }
    return WR_EXIT_OK;
}

int cli_plot_open(cli_plot *p, const char *path, int width, int height, const char *title,
                  const char *cmd)
{
    memset(p, 0, sizeof *p);
    if (cli_plot_check(path, NULL, cmd)) return WR_EXIT_USAGE;
    plot_format(path, p->fmt);
    snprintf(p->img, sizeof p->img, "%s", path);
    p->width = width;
    p->height = height;
    char csv[4096];
    sibling(path, ".csv", csv, sizeof csv);
    sibling(path, ".gp", p->gp_path, sizeof p->gp_path);
    snprintf(p->csv_name, sizeof p->csv_name, "%s", base(csv));
    snprintf(p->img_name, sizeof p->img_name, "%s", base(path));
    if (cli_out_open(&p->csv, csv, cmd)) return WR_EXIT_FAIL;
    if (!(p->script = open_memstream(&p->script_buf, &p->script_len))) {
        cli_out_abort(&p->csv);
        cli_error(cmd, "out of memory");
        return WR_EXIT_FAIL;
    }
    FILE *g = p->script;
    fprintf(g, "# %s: %s\n# Written by wrsim %s (`wrsim %s --plot`). Edit freely, then render it "
               "in this\n# directory with:   gnuplot %s      (reads %s, writes %s)\n",
            base(p->gp_path), title, WRSIM_VERSION, cmd, base(p->gp_path), p->csv_name,
            p->img_name);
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
    if (p->csv.fp) cli_out_abort(&p->csv);
    if (p->script) fclose(p->script);
    p->script = NULL;
    free(p->script_buf);
    p->script_buf = NULL;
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
            fputs(s, p.script);
            break;
        }
        fwrite(s, 1, (size_t)(at - s), p.script);
        cli_gp_str(p.script, p.csv_name);
        s = at + 5;
    }
    return cli_plot_finish(&p, cmd);
}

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

/* Run gnuplot on script (a path) in dir with outfile set to out (a path), its output to log
 * (a path); 0 when it exits 0. */
static int render(const char *gnuplot, const char *dir, const char *script, const char *out,
                  const char *log)
{
    char expr[8500];
    FILE *e = fmemopen(expr, sizeof expr, "w");
    if (!e) return -1;
    fputs("outfile=", e);
    cli_gp_str(e, out);
    fclose(e);
    pid_t pid = cli_gnuplot_spawn(gnuplot, dir, log, expr, script);
    if (pid < 0) return -1;
    int st = 0;
    while (waitpid(pid, &st, 0) < 0)
        if (errno != EINTR) return -1;
    return WIFEXITED(st) && WEXITSTATUS(st) == 0 ? 0 : -1;
}

/* Is the rendered file what it should be (a PNG of the size, an SVG, a PDF)? */
static int rendered_ok(const cli_plot *p, const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return 0;
    unsigned char b[256];
    size_t n = fread(b, 1, sizeof b, f);
    fclose(f);
    if (!strcmp(p->fmt, "png")) {
        int w = 0, h = 0;
        return repro_png_size(b, n, &w, &h) == 0 && w == p->width && h == p->height;
    }
    if (!strcmp(p->fmt, "pdf")) return n >= 5 && !memcmp(b, "%PDF-", 5);
    return memmem(b, n, "<?xml", 5) || memmem(b, n, "<svg", 4);
}

/* Write text to path atomically (wr_out). */
static int write_file(const char *path, const char *text, size_t n, const char *cmd)
{
    wr_out o;
    if (cli_out_open(&o, path, cmd)) return -1;
    fwrite(text, 1, n, o.fp);
    return cli_out_commit(&o, cmd) ? -1 : 0;
}

/* The script with the data named by path (quoted) instead of '<csv_name>', for rendering from
 * the data's temporary file. */
static char *render_script(const cli_plot *p, const char *path, size_t *n)
{
    char *buf = NULL, from[4200];
    FILE *f = open_memstream(&buf, n);
    if (!f) return NULL;
    snprintf(from, sizeof from, "'%s'", p->csv_name);
    const size_t fl = strlen(from);
    for (const char *s = p->script_buf; *s;) {
        const char *at = strstr(s, from);
        if (!at) {
            fputs(s, f);
            break;
        }
        fwrite(s, 1, (size_t)(at - s), f);
        cli_gp_str(f, path);
        s = at + fl;
    }
    fclose(f);
    return buf;
}

/* The image's final path: path itself, or the target of a symlink (written through, as every
 * wrsim output); "" if it is a dangling symlink. */
static void image_target(const char *path, char *out, size_t n)
{
    struct stat st;
    char *r;
    if (lstat(path, &st) == 0 && S_ISLNK(st.st_mode)) {
        r = realpath(path, NULL);
        snprintf(out, n, "%s", r ? r : "");
        free(r);
    } else {
        snprintf(out, n, "%s", path);
    }
}

int cli_plot_finish(cli_plot *p, const char *cmd)
{
    fprintf(p->script, "# ---- end of the figure ----\nset output\n");
    fclose(p->script);
    p->script = NULL;
    char gnuplot[4096], why[512];
    cli_gnuplot_find(gnuplot, sizeof gnuplot, why, sizeof why);
    int rc = WR_EXIT_FAIL;
    if (!*gnuplot) { /* WRSIM_GNUPLOT=none: the data and the script only */
        if (cli_out_commit(&p->csv, cmd) == 0 && write_file(p->gp_path, p->script_buf,
                                                           p->script_len, cmd) == 0) {
            fprintf(stderr, "wrsim %s: --plot: %s and %s written, %s not rendered (%s)\n", cmd,
                    p->csv.path, p->gp_path, p->img, why);
            rc = WR_EXIT_OK;
        }
        free(p->script_buf);
        p->script_buf = NULL;
        return rc;
    }
    char target[4200], dir[4200], tmp_img[8704], tmp_gp[8704], log[8704], msg[300] = "";
    image_target(p->img, target, sizeof target);
    /* every path absolute: gnuplot runs in the image's directory */
    snprintf(dir, sizeof dir, "%s", *target ? target : ".");
    char *slash = strrchr(dir, '/');
    if (slash) *slash = '\0';
    else snprintf(dir, sizeof dir, ".");
    char *adir = realpath(*dir ? dir : "/", NULL);
    snprintf(dir, sizeof dir, "%s", adir ? adir : ".");
    free(adir);
    const long pid = (long)getpid();
    snprintf(tmp_img, sizeof tmp_img, "%s/.%s.tmp.%ld", dir, base(target), pid);
    snprintf(tmp_gp, sizeof tmp_gp, "%s/.%s.render.tmp.%ld", dir, base(target), pid);
    snprintf(log, sizeof log, "%s/.%s.log.tmp.%ld", dir, base(target), pid);
    cli_temp_register(tmp_img, 0);
    cli_temp_register(tmp_gp, 0);
    cli_temp_register(log, 0);
    size_t rn = 0;
    char *rs = NULL, csv_abs[4200] = "";
    if (fflush(p->csv.fp) == 0) {
        char *a = realpath(p->csv.direct ? p->csv.path : p->csv.tmp, NULL);
        snprintf(csv_abs, sizeof csv_abs, "%s", a ? a : "");
        free(a);
    }
    int ok = *target && *csv_abs && !ferror(p->csv.fp) &&
             (rs = render_script(p, csv_abs, &rn)) &&
             write_file(tmp_gp, rs, rn, cmd) == 0 &&
             render(gnuplot, dir, tmp_gp, tmp_img, log) == 0 && rendered_ok(p, tmp_img);
    free(rs);
    if (!ok && *target) { /* the first line of gnuplot's complaint */
        FILE *lf = fopen(log, "r");
        if (lf) {
            while (fgets(msg, sizeof msg, lf) && !strstr(msg, "rror")) {}
            fclose(lf);
        }
        msg[strcspn(msg, "\n")] = '\0';
    }
    /* commit: the data, the script, then the image */
    if (ok) ok = cli_out_commit(&p->csv, cmd) == 0;
    else cli_out_abort(&p->csv);
    if (ok) ok = write_file(p->gp_path, p->script_buf, p->script_len, cmd) == 0;
    if (ok) ok = rename(tmp_img, target) == 0;
    unlink(tmp_gp);
    unlink(log);
    unlink(tmp_img);
    cli_temp_forget(tmp_img);
    cli_temp_forget(tmp_gp);
    cli_temp_forget(log);
    free(p->script_buf);
    p->script_buf = NULL;
    if (!ok) {
        cli_error(cmd, "--plot %s: %s%s%s: nothing written", p->img,
                     *target ? "gnuplot could not render it" : "a dangling symlink",
                     *msg ? ": " : "", msg);
        return WR_EXIT_FAIL;
    }
    return WR_EXIT_OK;
}
