/*
 * Option tables, unit-suffix parsing (the library's wr_quantity_parse), typo suggestions, case
 * files (INI) and --help for the wrsim CLI.
 */
#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <getopt.h>
#include <ini.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"

const char *cli_unit(cli_qty q) { return wr_qty_unit((wr_qty)q); }

/* The library's unit parser (wrsim/units.h), its message into msg. */
int cli_quantity(const char *text, cli_qty q, double *out, char *msg, size_t n)
{
    wr_error err = {0};
    if (wr_quantity_parse(text, (wr_qty)q, out, &err) == WR_OK) return 0;
    snprintf(msg, n, "%s", err.msg);
    return -1;
}

void cli_opt_add(cli_optset *s, cli_opt o)
{
    if (s->n < WR_MAX_OPTS) s->o[s->n++] = o;
}

void cli_opt_remove(cli_optset *s, const char *name)
{
    for (int i = 0; i < s->n; i++)
        if (!strcmp(s->o[i].name, name)) {
            memmove(&s->o[i], &s->o[i + 1], sizeof(cli_opt) * (size_t)(s->n - i - 1));
            memmove(&s->given[i], &s->given[i + 1], (size_t)(s->n - i - 1));
            s->n--;
            return;
        }
}

void cli_error(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "wrsim %s: error: ", cmd);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

/* Text given in a case file must outlive the parser's line buffer: each value is copied into
 * a block kept for the life of the process (reachable from here, so not a leak). */
typedef struct kept_text {
    struct kept_text *next;
    char text[];
} kept_text;
static kept_text *kept_texts;

static const char *keep_text(const char *v)
{
    size_t n = strlen(v);
    kept_text *k = malloc(sizeof *k + n + 1);
    if (!k) return NULL;
    memcpy(k->text, v, n + 1);
    k->next = kept_texts;
    kept_texts = k;
    return k->text;
}

/* The command being parsed (cli_parse), for the plausibility warnings. */
static const char *parse_cmd = "wrsim";

/* A legal value that is almost surely a unit slip, given without a unit: a wheel load under
 * 1 kN (--load 50 is 50 N: 50kN meant), a train speed over 100 m/s (--speed 160 is 576 km/h:
 * 160km/h meant). Warns on stderr; the value stands. */
static void plausibility(const cli_opt *o, const char *tok, double v)
{
    const size_t len = strlen(tok);
    if (!len || !(isdigit((unsigned char)tok[len - 1]) || tok[len - 1] == '.')) return; /* a unit */
    const int load = o->qty == Q_FORCE && (!strcmp(o->name, "load") || !strcmp(o->name, "loads"));
    const int speed = o->qty == Q_SPEED && (!strcmp(o->name, "speed") || !strcmp(o->name, "speeds"));
    if (load && v > 0 && v < 1000)
        fprintf(stderr, "wrsim %s: warning: --%s %s: %g N is a very light wheel load; did you "
                "mean %skN? (give a unit to say which)\n", parse_cmd, o->name, tok, v, tok);
    else if (speed && v > 100)
        fprintf(stderr, "wrsim %s: warning: --%s %s: %g m/s is %.4g km/h; did you mean %skm/h? "
                "(give a unit to say which)\n", parse_cmd, o->name, tok, v, 3.6 * v, tok);
}

/* from_case: val lives in a transient buffer (the case-file parser's line). */
static int apply(const cli_opt *o, const char *val, int from_case, char *msg, size_t n)
{
    switch (o->type) {
    case OPT_DOUBLE: {
        int rc = cli_quantity(val, o->qty, (double *)o->dest, msg, n);
        if (!rc) plausibility(o, val, *(double *)o->dest);
        return rc;
    }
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
    case OPT_STRING: {
        const char *v = from_case ? keep_text(val) : val;
        if (!v) {
            snprintf(msg, n, "out of memory");
            return -1;
        }
        *(const char **)o->dest = v;
        return 0;
    }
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
        cli_dlist *l = o->dest;
        size_t vl = strlen(val);
        if (vl == 0 || val[0] == ',' || val[vl - 1] == ',' || strstr(val, ",,")) {
            snprintf(msg, n, "'%.64s': empty item in the list", val);
            return -1;
        }
        char *buf = strdup(val); /* the whole list, however long: no tail is dropped */
        if (!buf) {
            snprintf(msg, n, "out of memory");
            return -1;
        }
        cli_dlist got = {0};
        int rc = 0;
        for (char *save = NULL, *tok = strtok_r(buf, ", ", &save); tok && !rc;
             tok = strtok_r(NULL, ", ", &save)) {
            if (got.n >= WR_DLIST_MAX) {
                snprintf(msg, n, "more than %d values", WR_DLIST_MAX);
                rc = -1;
            } else if (cli_quantity(tok, o->qty, &got.v[got.n], msg, n)) {
                rc = -1;
            } else {
                plausibility(o, tok, got.v[got.n]);
                got.n++;
            }
        }
        free(buf);
        if (!rc && got.n == 0) {
            snprintf(msg, n, "empty list");
            rc = -1;
        }
        if (!rc) *l = got;
        return rc;
    }
    case OPT_FN: {
        const char *v = from_case ? keep_text(val) : val;
        if (!v) {
            snprintf(msg, n, "out of memory");
            return -1;
        }
        return o->fn(o, v, msg, n);
    }
    }
    return -1;
}

static int find_index(const cli_optset *s, const char *name)
{
    for (int i = 0; i < s->n; i++)
        if (!strcmp(s->o[i].name, name)) return i;
    return -1;
}

int cli_opt_given(const cli_optset *s, const char *name)
{
    int i = find_index(s, name);
    return i >= 0 && s->given[i];
}

/* Levenshtein distance of a and b (both short option names), capped at 99. */
static int edit_distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    if (la > 63 || lb > 63) return 99;
    int d[64][64];
    for (size_t i = 0; i <= la; i++) d[i][0] = (int)i;
    for (size_t j = 0; j <= lb; j++) d[0][j] = (int)j;
    for (size_t i = 1; i <= la; i++)
        for (size_t j = 1; j <= lb; j++) {
            int sub = d[i - 1][j - 1] + (a[i - 1] != b[j - 1]);
            int del = d[i - 1][j] + 1, ins = d[i][j - 1] + 1;
            d[i][j] = sub < del ? (sub < ins ? sub : ins) : (del < ins ? del : ins);
        }
    return d[la][lb];
}

/* " (did you mean '--NAME'?)" for the option nearest to name, or "" if none is near. */
static void suggest(const cli_optset *s, const char *name, char *out, size_t n)
{
    out[0] = '\0';
    int best = 99;
    const char *hit = NULL;
    size_t ln = strlen(name);
    for (int i = 0; i < s->n; i++) {
        const char *o = s->o[i].name;
        int d = edit_distance(name, o);
        /* a word of the name given (--wheel for --wheel-mass) counts as near */
        if (ln >= 3 && strstr(o, name)) d = d < 2 ? d : 2;
        if (d < best) {
            best = d;
            hit = o;
        }
    }
    int limit = ln <= 4 ? 1 : (ln <= 8 ? 2 : 3);
    if (hit && best <= limit) snprintf(out, n, " (did you mean '--%s'?)", hit);
}

/* Case files: at most this many bytes and this many characters per line (inih's buffer is
 * sized from it), so that an endless input (/dev/zero, a FIFO) or a binary file is refused. */
#define CASE_MAX_BYTES (1 << 20)
#define CASE_MAX_LINE 4096

/* "--batch-probe=case" (wrsim batch puts it in every case's argv): the case runs inside a batch
 * directory, so a case file may not name where it writes (issue 20: an INI file with
 * `out = /path` wrote outside DIR); the batch gives --out itself, under DIR/cases/<row>/. */
static int batch_case;

typedef struct ini_ctx {
    cli_optset *s;
    const char *cmd;
    int failed;
    char msg[768];
} ini_ctx;

static int case_handler(void *user, const char *section, const char *name, const char *value)
{
    ini_ctx *c = user;
    char msg[512], hint[96];
    if (c->failed) return 0;
    /* A section names the command it is for; [model] (or none) holds keys for every command. */
    if (section && *section && strcmp(section, "model") != 0 && strcmp(section, c->cmd) != 0) {
        if (cli_is_command(section)) return 1; /* another command's keys */
        snprintf(c->msg, sizeof c->msg,
                 "unknown section [%s] (sections: [model] or a command name, e.g. [%s])",
                 section, c->cmd);
        c->failed = 1;
        return 0;
    }
    int i = find_index(c->s, name);
    if (i >= 0 && batch_case && (!strcmp(name, "out") || !strcmp(name, "plot"))) {
        snprintf(c->msg, sizeof c->msg, "%s in a case file of a batch case: a case writes only "
                 "into DIR/cases/<row>/ (%s)", name, !strcmp(name, "out")
                     ? "give the table's out column" : "a batch does not plot its cases");
        c->failed = 1;
        return 0;
    }
    if (i < 0) {
        suggest(c->s, name, hint, sizeof hint);
        snprintf(c->msg, sizeof c->msg, "unknown parameter '%s'%s (see 'wrsim %s --help')", name,
                 hint, c->cmd);
        c->failed = 1;
        return 0;
    }
    if (apply(&c->s->o[i], value, 1, msg, sizeof msg)) {
        snprintf(c->msg, sizeof c->msg, "%s = %.200s: %s", name, value, msg);
        c->failed = 1;
        return 0;
    }
    c->s->given[i] = 1;
    return 1;
}

/* Read a case file whole, bounded: returns the text (caller frees) or NULL with *code set to
 * WR_EXIT_FAIL (cannot read) or WR_EXIT_USAGE (not a case file), the error printed. */
static char *read_case(const char *cmd, const char *file, int *code)
{
    *code = WR_EXIT_FAIL;
    int fd = open(file, O_RDONLY | O_NOCTTY);
    struct stat st;
    if (fd < 0 || fstat(fd, &st) != 0) {
        cli_error(cmd, "cannot open case file '%s': %s", file, strerror(errno));
        if (fd >= 0) close(fd);
        return NULL;
    }
    if (S_ISDIR(st.st_mode)) {
        cli_error(cmd, "case file '%s' is a directory", file);
        close(fd);
        return NULL;
    }
    char *buf = malloc(CASE_MAX_BYTES + 1);
    size_t len = 0;
    ssize_t got = 1;
    while (buf && len <= CASE_MAX_BYTES && got > 0) {
        got = read(fd, buf + len, CASE_MAX_BYTES + 1 - len);
        if (got < 0 && errno == EINTR) got = 1;
        else if (got > 0) len += (size_t)got;
    }
    int e = errno;
    close(fd);
    if (!buf || got < 0) {
        cli_error(cmd, "cannot read case file '%s': %s", file, buf ? strerror(e) : "out of memory");
        free(buf);
        return NULL;
    }
    *code = WR_EXIT_USAGE;
    if (len > CASE_MAX_BYTES) {
        cli_error(cmd, "case file '%s': longer than %d bytes (the limit for a case file)", file,
                     CASE_MAX_BYTES);
        free(buf);
        return NULL;
    }
    buf[len] = '\0';
    size_t line = 1, col = 0;
    for (size_t i = 0; i < len; i++) {
        if (buf[i] == '\0') {
            cli_error(cmd, "%s:%zu: a NUL byte: not a text file", file, line);
            free(buf);
            return NULL;
        }
        if (buf[i] == '\n') {
            line++;
            col = 0;
        } else if (++col > CASE_MAX_LINE) {
            cli_error(cmd, "%s:%zu: line longer than %d characters", file, line, CASE_MAX_LINE);
            free(buf);
            return NULL;
        }
    }
    return buf;
}

static int parse_case(const cli_cmd *cmd, cli_optset *s, const char *file)
{
    int code;
    char *text = read_case(cmd->name, file, &code);
    if (!text) return code;
    ini_ctx c = {s, cmd->name, 0, ""};
    /* Debian's inih takes its limits at run time: a heap line buffer that may grow to the
     * longest line allowed, stop at the first error (so the line number is that error's), and
     * no continuation lines (an indented line is a line of its own, as on the command line). */
    ini_use_stack = false;
    ini_allow_realloc = true;
    ini_max_line = CASE_MAX_LINE + 3;
    ini_stop_on_first_error = true;
    ini_allow_multiline = false;
    int r = ini_parse_string(text, case_handler, &c);
    free(text);
    if (r == -2) {
        cli_error(cmd->name, "%s: out of memory", file);
        return WR_EXIT_FAIL;
    }
    if (c.failed) {
        cli_error(cmd->name, "%s:%d: %s", file, r, c.msg);
        return WR_EXIT_USAGE;
    }
    if (r > 0) {
        cli_error(cmd->name, "%s:%d: malformed line (expected 'name = value' or '[section]')",
                     file, r);
        return WR_EXIT_USAGE;
    }
    return 0;
}

void cli_help(const cli_cmd *cmd, const cli_optset *s, FILE *out)
{
    fprintf(out, "usage: wrsim %s %s\n\n%s\n\noptions:\n", cmd->name, cmd->usage, cmd->about);
    for (int i = 0; i < s->n; i++) {
        const cli_opt *o = &s->o[i];
        char left[96];
        if (o->type == OPT_FLAG)
            snprintf(left, sizeof left, "--%s", o->name);
        else
            snprintf(left, sizeof left, "--%s %s", o->name, o->arg ? o->arg : "X");
        fprintf(out, "  %-28s %s\n", left, o->help);
    }
    fprintf(out, "  %-28s %s\n", "--case FILE",
            "read parameters from an INI case file (keys = option names, sections [model] or "
            "[COMMAND]); options override it");
    fprintf(out, "  %-28s %s\n", "--help", "show this help");
    if (cmd->example) fprintf(out, "\nexample:\n%s\n", cmd->example);
    fprintf(out, "\nQuantities are SI numbers; a unit suffix is accepted (25kN, 10um, 100km/h).\n"
                 "Exit codes: 0 ok, 1 usage error, 2 computation or I/O failure.\n");
}

/* wrsim batch (cli/batch_*.c) probes a command with the hidden --batch-probe=MODE: "options"
 * prints its option names, one a line, with '=' after those taking a value, and exits;
 * "validate" makes cli_validate_only() true, so the command stops after checking its inputs. */
static int validate_only;
int cli_validate_only(void) { return validate_only; }

int cli_parse(const cli_cmd *cmd, cli_optset *s, int argc, char **argv, int *exit_now)
{
    *exit_now = 0;
    parse_cmd = cmd->name;
    struct option lo[WR_MAX_OPTS + 4];
    int k = 0;
    memset(s->given, 0, sizeof s->given);
    for (int i = 0; i < s->n; i++) {
        lo[k].name = s->o[i].name;
        lo[k].has_arg = s->o[i].type == OPT_FLAG ? no_argument : required_argument;
        lo[k].flag = NULL;
        lo[k].val = 1000 + i;
        k++;
    }
    lo[k++] = (struct option){"case", required_argument, NULL, 998};
    lo[k++] = (struct option){"help", no_argument, NULL, 999};
    lo[k++] = (struct option){"batch-probe", required_argument, NULL, 997};
    lo[k] = (struct option){NULL, 0, NULL, 0};
    /* first pass: --help and --case */
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--")) break;
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            cli_help(cmd, s, stdout);
            *exit_now = 1;
            return fflush(stdout) == 0 ? 0 : cli_stdout_failed(cmd->name);
        }
        if (!strcmp(argv[i], "--batch-probe=options")) {
            for (int j = 0; j < s->n; j++)
                printf("%s%s\n", s->o[j].name, s->o[j].type == OPT_FLAG ? "" : "=");
            printf("case=\n");
            *exit_now = 1;
            return 0;
        }
        if (!strcmp(argv[i], "--batch-probe=validate")) validate_only = 1;
        if (!strcmp(argv[i], "--batch-probe=case")) batch_case = 1;
        if (!strncmp(argv[i], "--", 2) && argv[i][2]) {
            /* options by their full names only: getopt_long would take a unique prefix
             * (issue 20: a table column 'o' became --out) */
            char name[128];
            snprintf(name, sizeof name, "%s", argv[i] + 2);
            name[strcspn(name, "=")] = '\0';
            int exact = !strcmp(name, "case") || !strcmp(name, "help") ||
                        !strcmp(name, "batch-probe");
            const char *full = NULL;
            for (int j = 0; j < s->n && !exact; j++) {
                if (!strcmp(s->o[j].name, name)) exact = 1;
                else if (!strncmp(s->o[j].name, name, strlen(name))) full = s->o[j].name;
            }
            if (!exact && !full && !strncmp("case", name, strlen(name))) full = "case";
            if (!exact && full) {
                cli_error(cmd->name, "option '--%s': give options by their full names "
                             "(--%s?)", name, full);
                return WR_EXIT_USAGE;
            }
        }
        const char *file = NULL;
        if (!strcmp(argv[i], "--case") && i + 1 < argc) file = argv[i + 1];
        else if (!strncmp(argv[i], "--case=", 7)) file = argv[i] + 7;
        int rc;
        if (file && (rc = parse_case(cmd, s, file))) return rc;
    }
    optind = 1;
    opterr = 0;
    int c;
    while ((c = getopt_long(argc, argv, "", lo, NULL)) != -1) {
        if (c == 998 || c == 997) continue;
        if (c == '?' || c == ':') {
            const char *bad = argv[optind - 1];
            if (c == ':' || (optopt && optopt >= 1000)) {
                cli_error(cmd->name, "option '%s' needs a value", bad);
            } else {
                char name[128], hint[96] = "";
                snprintf(name, sizeof name, "%s", bad + strspn(bad, "-"));
                name[strcspn(name, "=")] = '\0';
                suggest(s, name, hint, sizeof hint);
                cli_error(cmd->name, "unknown option '%s'%s (see 'wrsim %s --help')", bad,
                             hint, cmd->name);
            }
            return WR_EXIT_USAGE;
        }
        if (c >= 1000) {
            const cli_opt *o = &s->o[c - 1000];
            char msg[512];
            if (apply(o, optarg, 0, msg, sizeof msg)) {
                cli_error(cmd->name, "--%s %.200s: %s", o->name, optarg ? optarg : "", msg);
                return WR_EXIT_USAGE;
            }
            s->given[c - 1000] = 1;
        }
    }
    if (optind < argc) {
        cli_error(cmd->name, "unexpected argument '%s' (see 'wrsim %s --help')", argv[optind],
                     cmd->name);
        return WR_EXIT_USAGE;
    }
    return 0;
}
