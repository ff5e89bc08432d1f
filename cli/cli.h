/*
 * cli.h: shared machinery of the wrsim command-line tool (not part of the library API).
 *
 * Options are declared in tables (cli_opt). One table drives getopt_long, the --help text
 * and the case file: a case file (INI, parsed with inih) holds `name = value` lines whose
 * names are the long option names, in any section; command-line options override it.
 * Quantities are plain SI numbers, or a number with an explicit unit suffix (25kN,
 * 100km/h, 10um) converted here and only here.
 * Exit codes: 0 ok, 1 usage error, 2 computation or I/O failure.
 */
#ifndef WRSIM_CLI_H
#define WRSIM_CLI_H

#include <stdio.h>

#include "wrsim.h"

enum { WR_EXIT_OK = 0, WR_EXIT_USAGE = 1, WR_EXIT_FAIL = 2 };
/* A batch case's process exits with this (sysexits' EX_TEMPFAIL) when an output file could not
 * be written for a reason of the machine, not of the case (a full disk or quota, a file size
 * limit, an I/O error, a read-only file system): the batch does not commit it, so --resume
 * runs it again (issue 20). Outside a batch such a failure is WR_EXIT_FAIL as any other. */
#define WR_EXIT_NOT_COMMITTED 75
/* Set (to 1) by the output layer when such a write failed (cli_output_error). */
extern int cli_output_failed;
/* Note errno e of a failed write: a full disk, quota, size limit, I/O error or read-only file
 * system sets cli_output_failed. */
void cli_output_error(int e);

/* The quantity of an option's value: the library's (wrsim/units.h). */
typedef wr_qty cli_qty;
#define Q_NUMBER     WR_Q_NUMBER     /* dimensionless */
#define Q_FORCE      WR_Q_FORCE      /* N */
#define Q_MASS       WR_Q_MASS       /* kg */
#define Q_LENGTH     WR_Q_LENGTH     /* m */
#define Q_TIME       WR_Q_TIME       /* s */
#define Q_FREQ       WR_Q_FREQ       /* Hz */
#define Q_SPEED      WR_Q_SPEED      /* m/s */
#define Q_STIFFNESS  WR_Q_STIFFNESS  /* N/m */
#define Q_STIFF_PM   WR_Q_STIFF_PM   /* N/m^2 (per metre of track) */
#define Q_HERTZ      WR_Q_HERTZ      /* N/m^1.5 */
#define Q_DAMPING    WR_Q_DAMPING    /* N s/m */
#define Q_DAMP_PM    WR_Q_DAMP_PM    /* N s/m^2 */
#define Q_MASS_PM    WR_Q_MASS_PM    /* kg/m */

const char *cli_unit(cli_qty q);

/* Parse "25000", "25kN", "1e-5", "10um", "100km/h". Returns 0 or -1 with msg filled. */
int cli_quantity(const char *text, cli_qty q, double *out, char *msg, size_t msglen);

typedef enum cli_opt_type { OPT_DOUBLE, OPT_INT, OPT_STRING, OPT_FLAG, OPT_DLIST, OPT_FN } cli_opt_type;

typedef struct cli_opt cli_opt;
/* For OPT_FN: apply the value; return 0 or -1 with msg filled. */
typedef int (*cli_opt_fn)(const cli_opt *o, const char *value, char *msg, size_t msglen);

#define WR_DLIST_MAX 64
typedef struct cli_dlist {
    int n;
    double v[WR_DLIST_MAX];
} cli_dlist;

struct cli_opt {
    const char *name;  /* long option and case-file key */
    cli_opt_type type;
    cli_qty qty;        /* for OPT_DOUBLE / OPT_DLIST */
    void *dest;        /* double*, int*, const char**, int* (flag), cli_dlist*, or ctx for FN */
    const char *arg;   /* metavariable shown in --help, e.g. "N" */
    const char *help;
    cli_opt_fn fn;
};

#define WR_MAX_OPTS 96
typedef struct cli_optset {
    cli_opt o[WR_MAX_OPTS];
    int n;
    unsigned char given[WR_MAX_OPTS]; /* set by cli_parse: the option was given (argv or case) */
} cli_optset;

void cli_opt_add(cli_optset *s, cli_opt o);
/* Drop an option a command does not take (e.g. --contact where both models always run). */
void cli_opt_remove(cli_optset *s, const char *name);

typedef struct cli_cmd {
    const char *name;
    const char *usage;   /* one line after "wrsim NAME " */
    const char *about;   /* paragraph for --help */
    const char *example; /* example line(s) */
} cli_cmd;

/* Parse argv (argv[0] is the command name). Handles --help (prints and returns 1 with
 * *exit_now = 1) and --case FILE. Returns 0 on success, WR_EXIT_USAGE after printing the
 * error on stderr. Positional arguments are not accepted unless npos != NULL. */
int cli_parse(const cli_cmd *cmd, cli_optset *s, int argc, char **argv, int *exit_now);

/* True when wrsim batch runs this command only to check a case (hidden --batch-probe=validate):
 * the command returns WR_EXIT_OK after its last input check, before computing or writing. */
int cli_validate_only(void);

void cli_help(const cli_cmd *cmd, const cli_optset *s, FILE *out);
/* Was the option given on the command line or in the case file (after cli_parse)? */
int cli_opt_given(const cli_optset *s, const char *name);
/* Is name a wrsim command (cli/main.c)? Case-file sections name commands. */
int cli_is_command(const char *name);
/* The exit code for a library status: WR_EINVAL, WR_EFORMAT, WR_EUNSTABLE (the input is wrong)
 * give WR_EXIT_USAGE; I/O, memory, convergence and numerical failures WR_EXIT_FAIL. */
int cli_exit_code(int status);
/* Report a failed write to standard output (errno) and return WR_EXIT_FAIL. */
int cli_stdout_failed(const char *cmd);

/* Error reporting: "wrsim NAME: error: msg". */
void cli_error(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Atomic output: a temporary file next to path, renamed into place by cli_out_commit().
 * path NULL, "-" or /dev/stdout means stdout; a FIFO, a device or /dev/fd/N is written
 * through (never replaced); a symlink is kept and its target replaced. cli_out_commit() checks
 * every write and the final flush/close (message, -1). cli_out_abort() removes the temporary. */
typedef struct wr_out {
    FILE *fp;
    char path[4096]; /* the file replaced (a symlink's target) */
    char tmp[4160];
    char name[4096]; /* as given, for messages */
    int is_stdout;
    int direct;      /* a FIFO, device or descriptor: written through, no rename */
} wr_out;
int cli_out_open(wr_out *o, const char *path, const char *cmd);
/* Temporary paths removed if the process is interrupted (wr_out and cli_outdir register
 * theirs); cli_install_cleanup() sets the SIGINT/SIGTERM/SIGHUP handler (cli/main.c). */
void cli_temp_register(const char *path, int is_dir);
void cli_temp_forget(const char *path);
void cli_install_cleanup(void);
int cli_out_commit(wr_out *o, const char *cmd);
void cli_out_abort(wr_out *o);

/* Atomic output directory (cli/outdir.c): files go into DIR.tmp.XXXXXX, which is renamed to
 * DIR only when complete, with a marker file naming it a wrsim result set. An existing DIR is
 * replaced only if it holds the same marker or is empty; any other is refused. */
#define WR_OUTDIR_MARKER ".wrsim-output"
typedef struct cli_outdir {
    char dir[4096];   /* final name */
    char tmp[4160];   /* the temporary directory being filled ("" when none) */
    char marker[64];
} cli_outdir;
/* Can DIR be written (absent, empty, or an earlier result with the marker)? Prints why not. */
int cli_outdir_check(const char *dir, const char *marker, const char *cmd);
int cli_outdir_open(cli_outdir *d, const char *dir, const char *marker, const char *cmd);
/* Open DIR.tmp/name with wr_out (itself written atomically). */
int cli_outdir_file(cli_outdir *d, const char *name, wr_out *o, const char *cmd);
/* Write the marker and rename into place (replacing an earlier result); aborts on failure. */
int cli_outdir_commit(cli_outdir *d, const char *cmd);
/* Remove the temporary directory and everything in it. */
void cli_outdir_abort(cli_outdir *d);
int cli_rmtree(const char *path);
/* Remove temporaries FINAL.tmp.PID.* (and, for directories, FINAL.old.PID.*) left by killed
 * runs: only ours, older than a minute, whose process is gone (cli/output.c). */
void cli_clean_stale(const char *final, int is_dir, const char *cmd);

/* ---- the model shared by every simulating command ---------------------------------------- */

/* Track options: the library's track specification (wrsim/track_spec.h: rail, supports,
 * position, and how an exact or measured receptance is fitted to the rational model that
 * drives the time-domain simulation). cli/track_opts.c adds one option per parameter (with
 * its unit) and sets it through wr_track_spec_set*, which records it as given, so that one a
 * --track model does not use is refused by the library, never ignored. */
typedef wr_track_spec cli_track_opts;

typedef struct cli_mb cli_mb; /* below (cli/multibody.c) */

typedef struct cli_model {
    wr_sim_params sim;   /* wheel mass, load, dt */
    double C_H;          /* N/m^1.5 */
    const char *contact; /* "hertz" | "linear" */
    cli_dlist track_a;    /* rational track model coefficients a1..an (Table 2 default) */
    cli_dlist track_b;    /* b1..b(m+1) */
    const char *track;   /* mdof | continuous | discrete | finite | FILE.json | FILE.csv */
    cli_track_opts tk; /* exact-track and fitting options (cli/track_opts.c) */
    int report_only;     /* fit, params: report a fit beyond the accuracy limits, not refuse */
    struct cli_mb *mb;   /* the command's wheel options when any is given (cli_mb_active,
                            checked by cli_mb_check), else NULL: one rigid fixed wheel */
    double speed_m_s;    /* the command's --speed (NAN: none) */
    int track_only;      /* build the track, no model (study's wheels: the library builds a
                            model per case from the spec) */
    wr_track *trk;       /* built once by cli_model_build (wr_track_create) */
    wr_model *model;     /* THE model of the command, on trk (borrowed): one wheel, or the
                            wheels of mb; every study runs on it. The fields below are copies
                            of (or point into) what the track built */
    int reusable;        /* a load loop changes the model's loads (wr_model_set_load); else
                            (the N x N fit: its decoupling follows the load) it is rebuilt */
    double built_speed;  /* the speed the model was built for */
    wr_tf tf;            /* the rational H(s) integrated and used by eq. (1) */
    int fitted;          /* tf was fitted on the fly to the exact or measured receptance */
    int quiet;           /* do not report an on-the-fly fit on stderr */
    wr_fit_result fit;   /* that fit's result */
    const char *fit_method; /* the method that fit used */
    int fit_npts;        /* points it was fitted to */
    int has_exact;       /* exact holds the continuous/discrete/finite model fitted */
    wr_track_model exact; /* (finite: exact.discrete holds rail, support, spacing; no handle) */
    const wr_ss *ss;     /* the model's */
    wr_track_ops ops;    /* the model's; no command reads it (the studies take m->model) */
    wr_contact law_nl, law_lin; /* Hertz and its linearisation about W (law_nl: the model's) */
    double u0, K_t;      /* copies; the commands read wr_model_contact_static */
} cli_model;

void cli_model_defaults(cli_model *m);
void cli_model_options(cli_model *m, cli_optset *s);
/* Validate and build the track (m->trk, from the --track options: receptance, fit, state
 * space) and the one model of the command on it (m->model: one wheel at sim.load_N, or the
 * wheels of m->mb at speed_m_s), fill the fields above; prints the fit's report and errors
 * itself and returns a WR_EXIT_* code. cli_model_set_load changes the model's load (every
 * wheel's, or mb's --loads) and the copies (sim.load_N, law_lin, u0, K_t); cli_model_set_speed
 * rebuilds a moving model for another speed. The studies take m->model. */
int cli_model_build(cli_model *m, const char *cmd);
int cli_model_set_speed(cli_model *m, double V, const char *cmd);
void cli_model_free(cli_model *m);

/* Several static loads: replace the model's --load by a list option (cli/loads.c), and set one
 * load on a built model (checks it, re-linearises the contact; errors name --opt; WR_EXIT_*). */
void cli_load_option(cli_optset *s, cli_dlist *loads);
int cli_model_set_load(cli_model *m, double W, const char *opt, const char *cmd);
/* The model's part of cli_model_set_load (cli/model.c): its wheels' loads, or a rebuild. */
int cli_model_load_(cli_model *m, double W, const char *opt, const char *cmd);
/* Refuse a value given twice in a list option (prints; WR_EXIT_*). */
int cli_dlist_unique(const cli_dlist *l, const char *opt, const char *cmd);
/* Build the model at the first of the loads and check every one (the model is freed on
 * failure). */
int cli_model_build_loads(cli_model *m, const cli_dlist *loads, const char *opt,
                             const char *cmd);

/* Track options alone (for receptance/fit, which do not simulate). */
void cli_track_defaults(cli_track_opts *t);
void cli_track_options(cli_track_opts *t, cli_optset *s, int with_fit);
/* Refuse every track option given that the model `track` names (mdof, continuous, discrete,
 * finite, FILE.json, FILE.csv) does not use (wr_track_spec_check_unused). Prints the error
 * and returns a WR_EXIT_* code. */
int cli_track_refuse_unused(const cli_track_opts *t, const char *track, const char *cmd);
/* The track model a command used, as the JSON member "track_model": {...} (no leading
 * comma): the library's wr_track_json of the model's track (the --track name, its kind, the
 * rail and supports of an exact model, the fit that turned it into the rational H(s), and
 * H(s)'s coefficients). Every JSON summary of a simulating command writes it. */
void cli_track_json(FILE *f, const cli_model *m);
/* The same as text lines for `params` (rail section, supports, fit). */
void cli_track_print(FILE *f, const cli_model *m);
/* Does name denote a file (contains '.' or '/')? */
int cli_is_path(const char *name);

/* ---- several wheels, moving contact, wheel modes, suspension (cli/multibody.c) -------------- */

/* NO_LOADS: the command has its own --loads (study): every wheel carries the case's load. */
enum { WR_CLI_MB_SPECTRA = 1, WR_CLI_MB_EXCITE = 2, WR_CLI_MB_MOVING = 4, WR_CLI_MB_NO_LOADS = 8 };

struct cli_mb {
    unsigned what;            /* which optional groups the command took */
    int wheels;
    double axle_spacing;
    cli_dlist positions, loads;
    const char *rail_spectrum, *wheel_spectrum;
    int excite, moving;
    const char *split;        /* --moving-split */
    int split_id;             /* wr_moving_split */
    const char *time_track;   /* --time-track fit|ring */
    int time_track_id;        /* WR_TIME_TRACK_* */
    const char *integrator;   /* --integrator auto|rk4|exp */
    int integrator_id;        /* WR_INTEGRATOR_* */
    int periodic;             /* the command runs the periodic solver, no time domain */
    const char *wheel_modes;
    double k_s, c_s, M_b;
    double pos[WR_MODEL_MAX_WHEELS]; /* resolved positions (m) */
    wr_model_sleeper_passing sp[WR_MODEL_MAX_WHEELS]; /* of the last run on model */
};

/* Add --wheels .. --bogie-mass to s (what: the optional groups). */
void cli_mb_options(cli_mb *o, cli_optset *s, unsigned what);
/* Was any of them given? (Otherwise the command's model is one rigid fixed wheel and its
 * output shows no wheels.) */
int cli_mb_active(const cli_mb *o, const cli_optset *s);
/* Check the combinations (speed: the command's --speed or NAN); prints; WR_EXIT_*. */
int cli_mb_check(cli_mb *o, const cli_optset *s, double speed, const char *cmd);
/* The wheel assembly of the options (mass and load from m, modes read from the CSV). */
int cli_mb_wheel(const cli_mb *o, const cli_model *m, wr_wheel_params *wp,
                    const char *cmd);
/* The spec of the wheels for load W on every wheel (unless --loads) on m's track (borrowed:
 * m->trk must outlive it; the library refuses a track that cannot carry the options): what
 * cli_model_build builds, and what the library's studies that build their own models take;
 * and the fit report of a built model on stderr (notice: with the "fitting" line first). */
int cli_mb_spec(const cli_mb *o, const cli_model *m, double W, double speed,
                   wr_model_spec *sp, const char *cmd);
void cli_mb_report(const wr_model *model, const char *cmd);
/* wr_model_spec.notice for the CLI (ctx: the command's name): the library's "fitting the N x N
 * track receptance ..." or "building the ring track ..." on stderr before it does so. */
void cli_mb_notice(void *cmd, const char *what);
/* JSON members ",n_wheels, moving, wheel {...}, track_fit {...}" (leading comma). */
void cli_mb_json_model(FILE *f, const wr_model *model, const char *ind);
/* {"index", "position_m", "load_N" of wheel j (the caller adds members and the brace). */
/* {"index": j+1, "position_m", "load_N": load_N (the run's: a load loop changes the model's) */
void cli_mb_json_wheel_head(FILE *f, const wr_model *model, int j, double load_N);
/* Moving runs: ",<sep>sleeper_passing_Hz: .., sleeper_passing_harmonics: [..]" of wheel j
 * (nothing if not moving; null and [] on a track without sleepers), and the same as a line. */
void cli_mb_json_sleeper(FILE *f, const cli_mb *o, const wr_model *model, int j,
                         const char *sep);
void cli_mb_print_sleeper(FILE *f, const cli_mb *o, const wr_model *model, int j);
/* The same from a saved result (discrete: the track has sleepers), and the saving of every
 * wheel's (sp: o->wheels entries). */
void cli_sleeper_json(FILE *f, const wr_model_sleeper_passing *sp, const char *sep);
void cli_sleeper_print(FILE *f, const wr_model_sleeper_passing *sp, int discrete);
void cli_mb_sleeper_save(const cli_mb *o, wr_model_sleeper_passing *sp);
/* History CSV of N wheels: t_s, then roughness/wheel/rail/deflection/force of each wheel. */
void cli_mb_history_header(FILE *f, int N);
void cli_mb_history_row(FILE *f, int N, const wr_sim_sample *s);

/* Time-history CSV of simulation samples: the header line, and an observer (ctx: FILE *). */
#define WR_CLI_HISTORY_HEADER "t_s,roughness_m,wheel_m,rail_m,deflection_m,force_N"
int cli_history_row(void *fp, const wr_sim_sample *s);

/* JSON helpers: numbers with 17 significant digits, non-finite as null. */
void cli_json_num(FILE *f, double v);
/* The provenance sidecar of a CSV written to a file: FILE.meta.json beside FILE.csv (CSVs hold
 * no comment lines). Returns 1 (meta opened with wr_out), 0 (data goes to stdout or a device:
 * no sidecar) or -1 (error printed). */
int cli_meta_open(const wr_out *data, wr_out *meta, const char *cmd);
/* A JSON string, quoted and escaped (cJSON). */
void cli_json_str(FILE *f, const char *text);

/* The impact specs of wrsim impact (cli/cmd_impact.c): --joint step:H[:GAP] and --dip D:L
 * (either may be NULL) into imp (kind, joint height and gap, dip depth and length), a
 * description into what; -1 with the reason in msg. Values are not range-checked here
 * (wr_impact_check does). */
int cli_impact_spec(const char *joint, const char *dip, wr_impact *imp, char *what, size_t nw,
                    char *msg, size_t n);

#endif
