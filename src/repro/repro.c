/*
 * The TM 852 study as a library call (wrsim/repro.h): options, the run (track, harmonic and
 * random stages in turn), the claims of docs/model.md section 11, the result and its getters.
 *
 * Stages: track receptances and fits (Figs 2, 3, Table 2; track.c), the harmonic study
 * (Figs 4-10; harm.c), the roughness spectra and the random-roughness study (Figs 11-15;
 * random.c). A stage whose figures are all unselected is skipped and its claims stay
 * WR_REPRO_PENDING. A library failure fails the run.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "repro/repro_internal.h"

/* Default and quick number of random-roughness realisations; the largest accepted. */
#define REPRO_NREAL_DEFAULT 5
#define REPRO_NREAL_QUICK 2
#define REPRO_NREAL_MAX 1000

static const double TM852_LOADS_N[WR_TM852_NLOADS] = {10e3, 15e3, 25e3, 35e3, 50e3, 70e3, 100e3};
static const char *const TM852_SPECTRA[WR_TM852_NSPECTRA] = {"tread-braked", "intermediate",
                                                            "corrugated", "extreme"};

const double *wr_tm852_loads_N(void) { return TM852_LOADS_N; }

const char *wr_tm852_spectrum_name(int i)
{
    return i >= 0 && i < WR_TM852_NSPECTRA ? TM852_SPECTRA[i] : NULL;
}

static const char *const FIG_IDS[] = {"fig02", "fig03", "fig04", "fig05", "fig06",
                                      "fig07", "fig08", "fig09", "fig10", "fig11",
                                      "fig12", "fig13", "fig14", "fig15"};

static const struct {
    const char *claim, *where, *paper;
    int random, reconstructed;
} CLAIMS[WR_REPRO_NCLAIMS] = {
    {"Track point receptance peaks at about 80 Hz (track on ballast), 520 Hz (rail on pads) and "
     "1050 Hz (pinned-pinned: discrete model, force at mid-span)",
     "§2.2, Fig. 2", "peaks at about 80, 520 and 1050 Hz", 0, 0},
    {"The 4th-order MDOF model (m = 3, n = 4, Table 2) is in good agreement with the continuous "
     "track receptance over 50-5000 Hz; higher orders do not do better",
     "§2.3, Fig. 3, Table 2", "good agreement 50-5000 Hz; higher orders no better", 0, 0},
    {"With the Fig. 4 harmonic roughness the interaction force follows the inverse of the track "
     "receptance up to about 900 Hz",
     "§3.2, Fig. 5a", "follows 1/receptance up to about 900 Hz", 0, 0},
    {"Non-linear effects are noticeable only around 200 Hz and 900 Hz and only for the lighter "
     "load; the greatest NL/L difference is about 5 %",
     "§3.2, Fig. 5b", "about 5 % (25 kN), around 200 Hz and 900 Hz", 0, 0},
    {"Slight loss of contact occurs at about 200-250 Hz (25 kN) without greatly affecting the "
     "force",
     "§3.2, Fig. 5", "loss of contact at about 200-250 Hz, slight", 0, 0},
    {"With 3x roughness the differences are significant; loss of contact occurs up to 70 Hz and "
     "from 150 to 300 Hz",
     "§3.2, Fig. 5b", "loss of contact at <= 70 Hz and 150-300 Hz", 0, 0},
    {"At 180 Hz (25 kN) the half-period above the static load is shorter than the other; the "
     "360 Hz component is about 5 % of the 180 Hz one",
     "§3.2, Fig. 6", "2f/1f about 5 %; half-period above W shorter", 0, 0},
    {"Wheel and rail responses are both large at 180 Hz; the wheel response is very small at "
     "1 kHz; the rail response is small at 3 kHz and the wheel almost stationary",
     "§3.2, Figs 6-8", "qualitative (large / very small / almost stationary)", 0, 0},
    {"The non-linear contact is closer to linear for a greater static load", "§3.3, Fig. 9",
     "closer to linear at 50 kN than at 25 kN", 0, 0},
    {"Contact deflection / roughness rises to about 0.6 around 200 Hz, is close to 1 around "
     "900 Hz and slightly above 1 (and stable) above 1 kHz",
     "§3.3, Fig. 10b", "about 0.6 (200 Hz), about 1 (900 Hz), slightly above 1 above 1 kHz", 0,
     0},
    {"The four roughness spectra have r.m.s. amplitudes (bands >= 250 Hz) of 7.6, 13.2, 25 and "
     "50 um",
     "§4.1, Fig. 11", "7.6, 13.2, 25, 50 um", 0, 1},
    {"Corrugated roughness, 25 kN: some force peaks reach three times the static load; complete "
     "unloading is rare; the dynamic contact deflection is much smaller than the roughness",
     "§4.2, Fig. 12", "peaks about 3 W; unloading rare; deflection << roughness", 1, 1},
    {"Corrugated roughness: NL modifies the force spectrum by at most about 2 dB at 50 kN (2 kHz "
     "band) and about 4 dB at 25 kN; NL decreases more than L around 250 and 800 Hz",
     "§4.2, Fig. 13", "max |dL| about 2 dB (50 kN, 2 kHz band), about 4 dB (25 kN)", 1, 1},
    {"Smoothest roughness: all differences below 0.5 dB; intermediate: significant only at "
     "10 kN; the non-linear model is needed up to 35 kN (corrugated) and 70 kN (extreme)",
     "§4.2, Fig. 14", "< 0.5 dB; only 10 kN; up to 35 kN; up to 70 kN", 1, 1},
    {"Mean |dL| over the bands is negligible where the r.m.s. roughness is below about 0.35 u0 "
     "and rises rapidly above",
     "§4.2, Fig. 15a", "threshold about 0.35 u0", 1, 1},
    {"Loss of contact reaches about 60 % of the time (extreme roughness, 10 kN); it is "
     "significant only above about 0.5 u0; non-linear effects appear slightly before loss of "
     "contact",
     "§4.2, Fig. 15b", "max about 60 %; threshold about 0.5 u0; NL threshold below it", 1, 1},
    {"Abstract: for r.m.s. roughness below 15 um the linear model is adequate down to 25 kN; for "
     "25 um good agreement holds at 50 kN and above, with up to 4 dB difference at 25 kN",
     "Abstract, §5", "< 15 um: adequate >= 25 kN; 25 um: good >= 50 kN, 4 dB at 25 kN", 1, 1},
};

/* ---- options ----------------------------------------------------------------------------- */

void wr_repro_options_default(wr_repro_options *o)
{
    memset(o, 0, sizeof *o);
    o->seed = 1;
}

static int known_figure(const char *p, size_t len)
{
    for (size_t i = 0; i < sizeof FIG_IDS / sizeof *FIG_IDS; i++)
        if (len == strlen(FIG_IDS[i]) && !strncmp(p, FIG_IDS[i], len)) return 1;
    return 0;
}

int wr_repro_options_check(const wr_repro_options *o, wr_error *err)
{
    int nreal = o->realisations ? o->realisations
                                : o->quick ? REPRO_NREAL_QUICK : REPRO_NREAL_DEFAULT;
    if (nreal < 1 || nreal > REPRO_NREAL_MAX)
        return wr_error_set(err, WR_EINVAL, "realisations %d: must be 1..%d", nreal,
                            REPRO_NREAL_MAX);
    if (o->seed > UINT32_MAX - (uint32_t)nreal)
        return wr_error_set(err, WR_EINVAL, "seed %u: seed + realisations exceeds 4294967295",
                            o->seed);
    if (!o->figures) return WR_OK;
    if (!*o->figures)
        return wr_error_set(err, WR_EINVAL, "figures: empty list (fig02 .. fig15)");
    for (const char *p = o->figures; *p;) {
        const char *e = strchr(p, ',');
        size_t len = e ? (size_t)(e - p) : strlen(p);
        if (!known_figure(p, len))
            return wr_error_set(err, WR_EINVAL, "figures %s: unknown figure '%.*s' (fig02 .. fig15)",
                                o->figures, (int)len, p);
        if (!e) break;
        p = e + 1;
    }
    return WR_OK;
}

int wr_repro_wanted(const wr_repro_options *o, const char *fig_id)
{
    if (!o->figures) return 1;
    size_t n = strlen(fig_id);
    for (const char *p = o->figures; *p;) {
        const char *e = strchr(p, ',');
        size_t len = e ? (size_t)(e - p) : strlen(p);
        if (len == n && !strncmp(p, fig_id, n)) return 1;
        if (!e) break;
        p = e + 1;
    }
    return 0;
}

/* ---- run helpers -------------------------------------------------------------------------- */

int wr_rp_wanted(const repro_run *run, const char *fig_id) { return wr_repro_wanted(&run->o, fig_id); }

int wr_rp_progress(repro_run *run, const char *fmt, ...)
{
    if (run->stopped) return 1;
    if (!run->progress) return 0;
    char msg[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (run->progress(run->pctx, msg)) run->stopped = 1;
    return run->stopped;
}

void wr_rp_param(repro_run *run, const char *fmt, ...)
{
    wr_repro_result *r = run->r;
    if (r->nparams >= (int)(sizeof r->params / sizeof *r->params)) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(r->params[r->nparams++], sizeof r->params[0], fmt, ap);
    va_end(ap);
}

wr_repro_figure *wr_rp_fig_new(repro_run *run, const char *id, const char *title)
{
    wr_repro_result *r = run->r;
    if (r->nfigs >= WR_REPRO_MAXFIGS) return NULL;
    wr_repro_figure *f = &r->figs[r->nfigs++];
    memset(f, 0, sizeof *f);
    snprintf(f->id, sizeof f->id, "%s", id);
    snprintf(f->title, sizeof f->title, "%s", title);
    f->computed = 1;
    return f;
}

void wr_rp_fig_skip(wr_repro_figure *fig, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(fig->reason, sizeof fig->reason, fmt, ap);
    va_end(ap);
    fig->computed = 0;
}

void wr_rp_fig_value(wr_repro_figure *fig, const char *name, double v)
{
    if (fig->nvalues >= (int)(sizeof fig->values / sizeof *fig->values)) return;
    wr_repro_value *x = &fig->values[fig->nvalues++];
    snprintf(x->name, sizeof x->name, "%s", name);
    x->value = v;
}

void wr_rp_claim_set(repro_run *run, int id, int verdict, const char *tolerance, const char *why,
                     const char *fmt, ...)
{
    if (id < 1 || id > WR_REPRO_NCLAIMS) return;
    wr_repro_claim *k = &run->r->claims[id - 1];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(k->wrsim, sizeof k->wrsim, fmt, ap);
    va_end(ap);
    snprintf(k->tolerance, sizeof k->tolerance, "%s", tolerance ? tolerance : "");
    snprintf(k->why, sizeof k->why, "%s", why ? why : "");
    k->verdict = verdict;
}

void wr_rp_claim_value(repro_run *run, int id, const char *name, double v)
{
    if (id < 1 || id > WR_REPRO_NCLAIMS) return;
    wr_repro_claim *k = &run->r->claims[id - 1];
    if (k->nvalues >= WR_REPRO_MAXVALUES) return;
    wr_repro_value *x = &k->values[k->nvalues++];
    snprintf(x->name, sizeof x->name, "%s", name);
    x->value = v;
}

void wr_rp_claim_values(repro_run *run, int id, int n, const char *const *names, const double *v)
{
    for (int i = 0; i < n; i++) wr_rp_claim_value(run, id, names[i], v[i]);
}

wr_complex wr_rp_tf_alpha(const void *ctx, double f_Hz) { return wr_tf_eval(ctx, 2.0 * M_PI * f_Hz); }

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- the run ------------------------------------------------------------------------------ */

static int stage(repro_run *run, int (*fn)(repro_run *, wr_error *), const char *name,
                 const char *what, wr_error *err)
{
    if (run->stopped) return wr_error_set(err, WR_ESTOP, "stopped by the progress callback");
    double t = now_s();
    wr_error e = {0};
    int rc = fn(run, &e);
    wr_rp_param(run, "stage %s: %.2f s", name, now_s() - t);
    if (rc == WR_ESTOP || (!rc && run->stopped))
        return wr_error_set(err, WR_ESTOP, "stopped by the progress callback");
    if (rc) return wr_error_set(err, rc, "%s: %s", what, e.msg);
    if (run->nomem) return wr_error_set(err, WR_ENOMEM, "%s: out of memory (result tables)", what);
    return WR_OK;
}

int wr_repro_run(const wr_repro_options *o, wr_repro_progress progress, void *ctx,
                 wr_repro_result **out, wr_error *err)
{
    int rc;
    if (out) *out = NULL;
    if (!o || !out) return wr_error_set(err, WR_EINVAL, "reproduce: no options or no result");
    if ((rc = wr_repro_options_check(o, err))) return rc;
    wr_repro_result *r = calloc(1, sizeof *r);
    char *figs = o->figures ? malloc(strlen(o->figures) + 1) : NULL;
    if (!r || (o->figures && !figs)) {
        free(r);
        free(figs);
        return wr_error_set(err, WR_ENOMEM, "reproduce: out of memory");
    }
    repro_run run = {.o = *o, .r = r, .progress = progress, .pctx = ctx};
    if (figs) {
        strcpy(figs, o->figures);
        run.o.figures = figs;
    }
    if (!run.o.realisations)
        run.o.realisations = o->quick ? REPRO_NREAL_QUICK : REPRO_NREAL_DEFAULT;
    r->options = run.o;
    for (int i = 0; i < WR_REPRO_NCLAIMS; i++) {
        wr_repro_claim *k = &r->claims[i];
        k->id = i + 1;
        k->claim = CLAIMS[i].claim;
        k->where = CLAIMS[i].where;
        k->paper = CLAIMS[i].paper;
        k->random = CLAIMS[i].random;
        k->reconstructed = CLAIMS[i].reconstructed;
        k->verdict = WR_REPRO_PENDING;
    }
    double t0 = now_s();
    rc = stage(&run, wr_rp_track, "track (Figs 2, 3, Table 2)", "track study", err);
    if (!rc) rc = stage(&run, wr_rp_harm, "harmonic (Figs 4-10)", "harmonic study", err);
    if (!rc) rc = stage(&run, wr_rp_random, "random (Figs 11-15)", "random study", err);
    r->compute_s = now_s() - t0;
    if (rc) {
        wr_repro_result_destroy(r);
        return rc;
    }
    *out = r;
    return WR_OK;
}

void wr_repro_result_destroy(wr_repro_result *r)
{
    if (!r) return;
    for (int i = 0; i < r->ntables; i++) wr_rp_table_free(r->tables[i]);
    free((char *)r->options.figures);
    free(r);
}

/* ---- getters ------------------------------------------------------------------------------ */

const wr_repro_figure *wr_repro_figure_get(const wr_repro_result *r, const char *id)
{
    for (int i = 0; r && i < r->nfigs; i++)
        if (!strcmp(r->figs[i].id, id)) return &r->figs[i];
    return NULL;
}

const wr_table *wr_repro_table_get(const wr_repro_result *r, const char *name)
{
    for (int i = 0; r && i < r->ntables; i++)
        if ((r->tables[i]->name[0] && !strcmp(r->tables[i]->name, name)) ||
            !strcmp(r->tables[i]->title, name))
            return r->tables[i];
    return NULL;
}

const wr_repro_claim *wr_repro_claim_get(const wr_repro_result *r, int id)
{
    return r && id >= 1 && id <= WR_REPRO_NCLAIMS ? &r->claims[id - 1] : NULL;
}

const char *wr_repro_verdict_str(int v)
{
    return v == WR_REPRO_AGREES ? "agrees" : v == WR_REPRO_DIFFERS ? "differs" : "not computed";
}

double wr_repro_claim_value(const wr_repro_claim *k, const char *name)
{
    for (int i = 0; k && i < k->nvalues; i++)
        if (!strcmp(k->values[i].name, name)) return k->values[i].value;
    return NAN;
}
