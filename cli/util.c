/*
 * Option tables, unit-suffix parsing, case files, atomic output and JSON numbers for the
 * wrsim CLI. Unit conversion happens here and nowhere else.
 */
#include <errno.h>
#include <getopt.h>
#include <ini.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"

const char *wr_cli_unit(wr_qty q)
{
    static const char *u[] = {"-",   "N",  "kg",   "m",     "s",       "Hz",     "m/s",
                              "N/m", "N/m^2", "N/m^1.5", "N s/m", "N s/m^2", "kg/m"};
    return u[q];
}

typedef struct suffix {
    const char *s;
    wr_qty q;
    double factor;
} suffix;

static const suffix SUFFIXES[] = {
    {"N", Q_FORCE, 1.0},         {"kN", Q_FORCE, 1e3},        {"MN", Q_FORCE, 1e6},
    {"kg", Q_MASS, 1.0},         {"t", Q_MASS, 1e3},          {"g", Q_MASS, 1e-3},
    {"m", Q_LENGTH, 1.0},        {"mm", Q_LENGTH, 1e-3},      {"cm", Q_LENGTH, 1e-2},
    {"um", Q_LENGTH, 1e-6},      {"µm", Q_LENGTH, 1e-6},      {"nm", Q_LENGTH, 1e-9},
    {"s", Q_TIME, 1.0},          {"ms", Q_TIME, 1e-3},        {"us", Q_TIME, 1e-6},
    {"µs", Q_TIME, 1e-6},        {"Hz", Q_FREQ, 1.0},         {"kHz", Q_FREQ, 1e3},
    {"m/s", Q_SPEED, 1.0},       {"km/h", Q_SPEED, 1.0 / 3.6}, {"mph", Q_SPEED, 0.44704},
    {"N/m", Q_STIFFNESS, 1.0},   {"kN/m", Q_STIFFNESS, 1e3},  {"MN/m", Q_STIFFNESS, 1e6},
    {"GN/m", Q_STIFFNESS, 1e9},  {"N/m2", Q_STIFF_PM, 1.0},   {"MN/m2", Q_STIFF_PM, 1e6},
    {"N/m^2", Q_STIFF_PM, 1.0},  {"MN/m^2", Q_STIFF_PM, 1e6}, {"N/m^1.5", Q_HERTZ, 1.0},
    {"Ns/m", Q_DAMPING, 1.0},    {"kNs/m", Q_DAMPING, 1e3},   {"Ns/m2", Q_DAMP_PM, 1.0},
    {"kNs/m2", Q_DAMP_PM, 1e3},  {"kg/m", Q_MASS_PM, 1.0},
};

int wr_cli_quantity(const char *text, wr_qty q, double *out, char *msg, size_t n)
{
    if (!text || !*text) {
        snprintf(msg, n, "empty value (expected a number in %s)", wr_cli_unit(q));
        return -1;
    }
    char *end = NULL;
    errno = 0;
    double v = strtod(text, &end);
    int hex = 0; /* strtod also reads hexadecimal ("0x10"): refuse it */
    for (const char *c = text; c < end; c++) hex |= *c == 'x' || *c == 'X';
    if (end == text || errno == ERANGE || hex) {
        snprintf(msg, n, "'%s' is not a decimal number (expected %s)", text,
                 q == Q_NUMBER ? "a number" : wr_cli_unit(q));
        return -1;
    }
    while (*end == ' ') end++;
    if (*end) {
        const suffix *hit = NULL;
        for (size_t i = 0; i < sizeof SUFFIXES / sizeof *SUFFIXES; i++)
            if (strcmp(end, SUFFIXES[i].s) == 0) hit = &SUFFIXES[i];
        if (!hit) {
            snprintf(msg, n, "'%s': unknown unit '%s' (expected %s)", text, end, wr_cli_unit(q));
            return -1;
        }
        if (hit->q != q) {
            snprintf(msg, n, "'%s': unit '%s' is not a unit of %s", text, end, wr_cli_unit(q));
            return -1;
        }
        v *= hit->factor;
    }
    if (isnan(v)) {
        snprintf(msg, n, "'%s' is NaN (expected %s%s)", text, q == Q_NUMBER ? "a number" : "a number in ",
                 q == Q_NUMBER ? "" : wr_cli_unit(q));
        return -1;
    }
    *out = v;
    return 0;
}

void wr_opt_add(wr_optset *s, wr_opt o)
{
    if (s->n < WR_MAX_OPTS) s->o[s->n++] = o;
}

void wr_opt_remove(wr_optset *s, const char *name)
{
    for (int i = 0; i < s->n; i++)
        if (!strcmp(s->o[i].name, name)) {
            memmove(&s->o[i], &s->o[i + 1], sizeof(wr_opt) * (size_t)(s->n - i - 1));
            s->n--;
            return;
        }
}

void wr_cli_error(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "wrsim %s: error: ", cmd);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

static int apply(const wr_opt *o, const char *val, char *msg, size_t n)
{
    switch (o->type) {
    case OPT_DOUBLE: return wr_cli_quantity(val, o->qty, (double *)o->dest, msg, n);
    case OPT_INT: {
        char *end;
        errno = 0;
        long v = strtol(val, &end, 10);
        if (end == val || *end || errno || v < -1000000000L || v > 1000000000L) {
            snprintf(msg, n, "'%s' is not an integer", val);
            return -1;
        }
        *(int *)o->dest = (int)v;
        return 0;
    }
    case OPT_STRING: *(const char **)o->dest = val; return 0;
    case OPT_FLAG: {
        if (!val || !strcmp(val, "1") || !strcmp(val, "true") || !strcmp(val, "yes")) {
            *(int *)o->dest = 1;
            return 0;
        }
        if (!strcmp(val, "0") || !strcmp(val, "false") || !strcmp(val, "no")) {
            *(int *)o->dest = 0;
            return 0;
        }
        snprintf(msg, n, "'%s' is not a boolean (true/false)", val);
        return -1;
    }
    case OPT_DLIST: {
        wr_dlist *l = o->dest;
        l->n = 0;
        size_t vl = strlen(val);
        if (vl == 0 || val[0] == ',' || val[vl - 1] == ',' || strstr(val, ",,")) {
            snprintf(msg, n, "'%s': empty item in the list", val);
            return -1;
        }
        char buf[4096];
        snprintf(buf, sizeof buf, "%s", val);
        for (char *save = NULL, *tok = strtok_r(buf, ", ", &save); tok;
             tok = strtok_r(NULL, ", ", &save)) {
            if (l->n >= WR_DLIST_MAX) {
                snprintf(msg, n, "more than %d values", WR_DLIST_MAX);
                return -1;
            }
            if (wr_cli_quantity(tok, o->qty, &l->v[l->n], msg, n)) return -1;
            l->n++;
        }
        if (l->n == 0) {
            snprintf(msg, n, "empty list");
            return -1;
        }
        return 0;
    }
    case OPT_FN: return o->fn(o, val, msg, n);
    }
    return -1;
}

static const wr_opt *find(const wr_optset *s, const char *name)
{
    for (int i = 0; i < s->n; i++)
        if (!strcmp(s->o[i].name, name)) return &s->o[i];
    return NULL;
}

typedef struct ini_ctx {
    const wr_optset *s;
    const char *cmd;
    const char *file;
    int failed;
    char msg[768];
} ini_ctx;

static int case_handler(void *user, const char *section, const char *name, const char *value)
{
    ini_ctx *c = user;
    const wr_opt *o = find(c->s, name);
    char msg[512];
    if (!o) {
        /* keys of other commands are allowed in a shared case file only in their section */
        if (section && *section && strcmp(section, c->cmd) != 0 && strcmp(section, "model") != 0)
            return 1;
        snprintf(c->msg, sizeof c->msg, "unknown parameter '%s' (see 'wrsim %s --help')", name,
                 c->cmd);
        c->failed = 1;
        return 0;
    }
    if (apply(o, value, msg, sizeof msg)) {
        snprintf(c->msg, sizeof c->msg, "%s = %s: %s", name, value, msg);
        c->failed = 1;
        return 0;
    }
    return 1;
}

void wr_cli_help(const wr_cmd *cmd, const wr_optset *s, FILE *out)
{
    fprintf(out, "usage: wrsim %s %s\n\n%s\n\noptions:\n", cmd->name, cmd->usage, cmd->about);
    for (int i = 0; i < s->n; i++) {
        const wr_opt *o = &s->o[i];
        char left[96];
        if (o->type == OPT_FLAG)
            snprintf(left, sizeof left, "--%s", o->name);
        else
            snprintf(left, sizeof left, "--%s %s", o->name, o->arg ? o->arg : "X");
        fprintf(out, "  %-28s %s\n", left, o->help);
    }
    fprintf(out, "  %-28s %s\n", "--case FILE",
            "read parameters from an INI case file (keys = option names); options override it");
    fprintf(out, "  %-28s %s\n", "--help", "show this help");
    if (cmd->example) fprintf(out, "\nexample:\n%s\n", cmd->example);
    fprintf(out, "\nQuantities are SI numbers; a unit suffix is accepted (25kN, 10um, 100km/h).\n");
}

int wr_cli_parse(const wr_cmd *cmd, wr_optset *s, int argc, char **argv, int *exit_now)
{
    *exit_now = 0;
    struct option lo[WR_MAX_OPTS + 3];
    int k = 0;
    for (int i = 0; i < s->n; i++) {
        lo[k].name = s->o[i].name;
        lo[k].has_arg = s->o[i].type == OPT_FLAG ? no_argument : required_argument;
        lo[k].flag = NULL;
        lo[k].val = 1000 + i;
        k++;
    }
    lo[k++] = (struct option){"case", required_argument, NULL, 998};
    lo[k++] = (struct option){"help", no_argument, NULL, 999};
    lo[k] = (struct option){NULL, 0, NULL, 0};
    /* first pass: --help and --case */
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            wr_cli_help(cmd, s, stdout);
            *exit_now = 1;
            return 0;
        }
        const char *file = NULL;
        if (!strcmp(argv[i], "--case") && i + 1 < argc) file = argv[i + 1];
        else if (!strncmp(argv[i], "--case=", 7)) file = argv[i] + 7;
        if (file) {
            ini_ctx c = {s, cmd->name, file, 0, ""};
            int r = ini_parse(file, case_handler, &c);
            if (r == -1) {
                wr_cli_error(cmd->name, "cannot open case file '%s': %s", file, strerror(errno));
                return WR_EXIT_FAIL;
            }
            if (c.failed) {
                wr_cli_error(cmd->name, "%s:%d: %s", file, r, c.msg);
                return WR_EXIT_USAGE;
            }
            if (r > 0) {
                wr_cli_error(cmd->name, "%s:%d: malformed line", file, r);
                return WR_EXIT_USAGE;
            }
        }
    }
    optind = 1;
    opterr = 0;
    int c;
    while ((c = getopt_long(argc, argv, "", lo, NULL)) != -1) {
        if (c == 998) continue;
        if (c == '?' || c == ':') {
            const char *bad = argv[optind - 1];
            if (c == ':' || (optopt && optopt >= 1000))
                wr_cli_error(cmd->name, "option '%s' needs a value", bad);
            else
                wr_cli_error(cmd->name, "unknown option '%s' (see 'wrsim %s --help')", bad,
                             cmd->name);
            return WR_EXIT_USAGE;
        }
        if (c >= 1000) {
            const wr_opt *o = &s->o[c - 1000];
            char msg[512];
            if (apply(o, optarg, msg, sizeof msg)) {
                wr_cli_error(cmd->name, "--%s %s: %s", o->name, optarg ? optarg : "", msg);
                return WR_EXIT_USAGE;
            }
        }
    }
    if (optind < argc) {
        wr_cli_error(cmd->name, "unexpected argument '%s' (see 'wrsim %s --help')", argv[optind],
                     cmd->name);
        return WR_EXIT_USAGE;
    }
    return 0;
}

/* Temporary files and directories in progress, removed if the process is interrupted
 * (SIGINT, SIGTERM, SIGHUP) so that an interrupted run leaves nothing half-written. */
#define WR_MAX_TEMPS 16
static char temp_paths[WR_MAX_TEMPS][4160];
static volatile sig_atomic_t temp_used[WR_MAX_TEMPS];
static volatile sig_atomic_t temp_isdir[WR_MAX_TEMPS];

void wr_cli_temp_register(const char *path, int is_dir)
{
    for (int i = 0; i < WR_MAX_TEMPS; i++)
        if (!temp_used[i]) {
            snprintf(temp_paths[i], sizeof temp_paths[i], "%s", path);
            temp_isdir[i] = is_dir;
            temp_used[i] = 1;
            return;
        }
}

void wr_cli_temp_forget(const char *path)
{
    for (int i = 0; i < WR_MAX_TEMPS; i++)
        if (temp_used[i] && !strcmp(temp_paths[i], path)) temp_used[i] = 0;
}

static void cleanup_on_signal(int sig)
{
    for (int i = 0; i < WR_MAX_TEMPS; i++)
        if (temp_used[i]) {
            if (temp_isdir[i]) wr_cli_rmtree(temp_paths[i]);
            else unlink(temp_paths[i]);
            temp_used[i] = 0;
        }
    signal(sig, SIG_DFL);
    raise(sig);
}

void wr_cli_install_cleanup(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = cleanup_on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);
}

int wr_out_open(wr_out *o, const char *path, const char *cmd)
{
    memset(o, 0, sizeof *o);
    if (!path || !strcmp(path, "-")) {
        o->fp = stdout;
        o->is_stdout = 1;
        return 0;
    }
    snprintf(o->path, sizeof o->path, "%s", path);
    /* An existing non-regular file (/dev/null, a FIFO, a terminal) is written directly: renaming
     * a temporary file over it would replace the device with a regular file (as root, /dev/null
     * itself). o->tmp = "" marks such a direct write for commit and abort. */
    struct stat st;
    if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
        if (!(o->fp = fopen(path, "w"))) {
            wr_cli_error(cmd, "cannot write '%s': %s", path, strerror(errno));
            return -1;
        }
        return 0;
    }
    snprintf(o->tmp, sizeof o->tmp, "%s.tmp.XXXXXX", path);
    int fd = mkstemp(o->tmp);
    if (fd >= 0) fchmod(fd, 0644);
    if (fd < 0 || !(o->fp = fdopen(fd, "w"))) {
        wr_cli_error(cmd, "cannot write '%s': %s", path, strerror(errno));
        if (fd >= 0) {
            close(fd);
            unlink(o->tmp);
        }
        return -1;
    }
    wr_cli_temp_register(o->tmp, 0);
    return 0;
}

int wr_out_commit(wr_out *o, const char *cmd)
{
    if (o->is_stdout) return fflush(stdout) == 0 ? 0 : -1;
    if (o->tmp[0]) wr_cli_temp_forget(o->tmp);
    int bad = ferror(o->fp);
    if (fclose(o->fp) != 0) bad = 1;
    o->fp = NULL;
    if (!o->tmp[0]) { /* direct write to a device or FIFO */
        if (bad) wr_cli_error(cmd, "cannot write '%s': %s", o->path, strerror(errno));
        return bad ? -1 : 0;
    }
    if (bad || rename(o->tmp, o->path) != 0) {
        wr_cli_error(cmd, "cannot write '%s': %s", o->path, strerror(errno));
        unlink(o->tmp);
        return -1;
    }
    return 0;
}

void wr_out_abort(wr_out *o)
{
    if (o->is_stdout || !o->fp) return;
    fclose(o->fp);
    o->fp = NULL;
    if (!o->tmp[0]) return;
    wr_cli_temp_forget(o->tmp);
    unlink(o->tmp);
}

int wr_cli_history_row(void *fp, const wr_sim_sample *s)
{
    fprintf(fp, "%.10e,%.10e,%.10e,%.10e,%.10e,%.10e\n", s->t_s, s->roughness_m, s->wheel_m,
            s->rail_m, s->deflection_m, s->force_N);
    return 0;
}

void wr_json_num(FILE *f, double v)
{
    if (isfinite(v))
        fprintf(f, "%.17g", v);
    else
        fputs("null", f);
}
