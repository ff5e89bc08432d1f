/*
 * The threshold study on a one-wheel model (wrsim/threshold_study.h): g(x) for loss of contact
 * or a non-linear/linear difference, searched by wr_threshold_find (src/study/threshold.c).
 *
 * Measure (symbols: x the varied parameter, W the static load in N, F_min the minimum contact
 * force in N, q the fraction of time out of contact, d the difference in dB, L the level):
 *   LOSS, L = 0:   g = F_min / W if q = 0, else -q        (sign change at the first loss)
 *   LOSS, L > 0:   g = L/100 - q
 *   NLDIFF:        g = L - d, harmonic d = |20 log10(F_NL / F_L)| of the maximum dynamic
 *                  forces, random d = mean |L_NL - L_L| over the bands (dB).
 * Runs: harmonic, f = freq_Hz or V / wavelength_m (over speed), R = x (over amplitude), or
 * amplitude_m, or wr_fig4_amplitude_m(f, amp_scale); random, the spectrum's bands at
 * V = x (over speed) or speed_m_s, raised by 20 log10(x) dB over amplitude (an amplitude factor
 * x on every line, phases those of the seed: wr_rough_synth draws the phases from the seed
 * alone), synthesised and run on both contact models (wr_random_run_model).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wrsim/threshold_study.h"
#include "model/model_internal.h" /* the one-wheel entries */

#define TS_FMIN_HZ 50.0
#define TS_FMAX_HZ 5000.0

void wr_threshold_study_default(wr_threshold_study *s)
{
    memset(s, 0, sizeof *s);
    s->quantity = WR_THRESHOLD_LOSS;
    s->level = 0;
    s->over = WR_THRESHOLD_OVER_AMPLITUDE;
    wr_threshold_params_default(&s->search);
    wr_harmonic_params_default(&s->harmonic);
    s->freq_Hz = 200;
    s->wavelength_m = NAN;
    s->amplitude_m = NAN;
    s->amp_scale = 1.0;
    wr_random_params_default(&s->random_params);
    s->speed_m_s = NAN;
    wr_synth_params_default(&s->synth);
}

static int over_ok(wr_threshold_over o)
{
    return o == WR_THRESHOLD_OVER_AMPLITUDE || o == WR_THRESHOLD_OVER_LOAD ||
           o == WR_THRESHOLD_OVER_SPEED;
}

void wr_threshold_study_range(int random, wr_threshold_over over, double *from, double *to)
{
    static const double DFLT[2][3][2] = {{{1e-6, 1e-3}, {1e3, 3e5}, {5, 150}},  /* harmonic */
                                         {{0.1, 10}, {1e3, 3e5}, {5, 150}}};   /* random */
    int r = random != 0, o = over_ok(over) ? (int)over : 0;
    *from = DFLT[r][o][0];
    *to = DFLT[r][o][1];
}

const char *wr_threshold_study_unit(int random, wr_threshold_over over)
{
    static const char *const UNIT[2][3] = {{"m", "N", "m/s"}, {"-", "N", "m/s"}};
    return over_ok(over) ? UNIT[random != 0][over] : "";
}

const char *wr_threshold_study_level_unit(wr_threshold_quantity q)
{
    return q == WR_THRESHOLD_LOSS ? "%" : "dB";
}

static void resolve_search(const wr_threshold_study *s, wr_threshold_params *tp)
{
    double from, to;
    wr_threshold_study_range(s->random, s->over, &from, &to);
    *tp = s->search;
    if (isnan(tp->from)) tp->from = from;
    if (isnan(tp->to)) tp->to = to;
}

static const char *const QUANTITY_NAMES[] = {"loss-of-contact", "nl-difference"};
static const char *const OVER_NAMES[] = {"amplitude", "load", "speed"};

const char *wr_threshold_study_quantity_name(wr_threshold_quantity q)
{
    return q == WR_THRESHOLD_LOSS || q == WR_THRESHOLD_NLDIFF ? QUANTITY_NAMES[q] : "";
}

const char *wr_threshold_study_over_name(wr_threshold_over o)
{
    return over_ok(o) ? OVER_NAMES[o] : "";
}

void wr_threshold_options_default(wr_threshold_options *o)
{
    memset(o, 0, sizeof *o);
    o->level = NAN;
    wr_threshold_params_default(&o->search);
    o->freq_Hz = NAN;
    o->wavelength_m = NAN;
    o->amplitude_m = NAN;
    o->amp_scale = 1.0;
    o->speed_m_s = NAN;
    o->contact = "hertz";
}

/* v among the n names (the option's), or WR_EINVAL listing them. */
static int name_of(const char *opt, const char *v, const char *const *names, int n, int *out,
                   wr_error *err)
{
    for (int i = 0; i < n; i++)
        if (v && !strcmp(v, names[i])) {
            *out = i;
            return WR_OK;
        }
    return wr_error_set(err, WR_EINVAL, "--%s %s: unknown (%s%s%s%s%s)", opt, v ? v : "(missing)",
                        names[0], n > 1 ? ", " : "", n > 1 ? names[1] : "", n > 2 ? " or " : "",
                        n > 2 ? names[2] : "");
}

/* The roughness options: one kind, and only the options that kind and parameter use. */
static int options_roughness(const wr_threshold_options *o, const wr_threshold_study *s,
                             wr_error *err)
{
    const int nharm = !isnan(o->freq_Hz) + !isnan(o->wavelength_m);
    const int speed = s->over == WR_THRESHOLD_OVER_SPEED;
    const int given = !isnan(o->amplitude_m) || o->amp_scale != 1.0; /* amplitude or scale */
    if (s->random == (nharm > 0) || nharm > 1)
        return wr_error_set(err, WR_EINVAL, "give one roughness: --freq HZ or --wavelength M "
                            "(harmonic), or --spectrum NAME (random)");
    if (!s->random && speed != !isnan(o->wavelength_m))
        return wr_error_set(err, WR_EINVAL, "%s",
                            speed ? "--over speed with harmonic roughness needs --wavelength M "
                                    "(f = V/lambda)"
                                  : "--wavelength applies to --over speed (otherwise give --freq)");
    if (!s->random && s->over == WR_THRESHOLD_OVER_AMPLITUDE && given)
        return wr_error_set(err, WR_EINVAL, "--amplitude and --amp-scale: the amplitude is what "
                            "--over amplitude varies");
    if (!isnan(o->amplitude_m) && o->amp_scale != 1.0)
        return wr_error_set(err, WR_EINVAL, "give --amplitude or --amp-scale, not both");
    if (s->random && given)
        return wr_error_set(err, WR_EINVAL, "--amplitude and --amp-scale apply to harmonic "
                            "roughness");
    if (!s->random && o->synth_option)
        return wr_error_set(err, WR_EINVAL, "--%s applies to random roughness (--spectrum); "
                            "harmonic roughness (--freq, --wavelength) synthesises nothing",
                            o->synth_option);
    if (!s->random && !isnan(o->speed_m_s))
        return wr_error_set(err, WR_EINVAL, "--speed applies to --spectrum (harmonic roughness: "
                            "--freq, or --wavelength with --over speed)");
    if (s->random && speed && !isnan(o->speed_m_s))
        return wr_error_set(err, WR_EINVAL, "--speed: the speed is what --over speed varies");
    const int linear = o->contact && strcmp(o->contact, "hertz") != 0;
    if (s->quantity == WR_THRESHOLD_NLDIFF && linear)
        return wr_error_set(err, WR_EINVAL, "--contact %s: nl-difference compares the Hertz law "
                            "with its linearisation (both always run)", o->contact);
    if (s->random && linear)
        return wr_error_set(err, WR_EINVAL, "--contact %s: random roughness runs the Hertz law "
                            "(and its linearisation) always", o->contact);
    return WR_OK;
}

/* The level, the scan range and the roughness values: in range. */
static int options_values(const wr_threshold_options *o, wr_threshold_study *s, wr_error *err)
{
    const double level = isnan(o->level) ? (s->quantity == WR_THRESHOLD_NLDIFF ? 1.0 : 0.0)
                                          : o->level;
    if (!(level >= 0 && isfinite(level)) || (s->quantity == WR_THRESHOLD_LOSS && level >= 100) ||
        (s->quantity == WR_THRESHOLD_NLDIFF && !(level > 0)))
        return wr_error_set(err, WR_EINVAL, "--level %g: %s", level,
                            s->quantity == WR_THRESHOLD_LOSS
                                ? "a percentage of the time, 0 <= level < 100"
                                : "a positive difference in dB");
    s->level = level;
    s->search = o->search;
    wr_threshold_params range;
    resolve_search(s, &range); /* from/to NAN: the default range of the parameter */
    s->search = range;
    int rc = wr_threshold_params_check(&s->search, err);
    if (rc) return rc;
    const wr_threshold_params *tp = &s->search;
    if (!(fmin(tp->from, tp->to) > 0))
        return wr_error_set(err, WR_EINVAL, "--from %g, --to %g: the %s must stay positive",
                            tp->from, tp->to, OVER_NAMES[s->over]);
    if (!isnan(o->freq_Hz) && !(o->freq_Hz > 0 && isfinite(o->freq_Hz)))
        return wr_error_set(err, WR_EINVAL, "--freq %g Hz: must be a positive frequency",
                            o->freq_Hz);
    if (!isnan(o->wavelength_m) && !(o->wavelength_m > 0 && isfinite(o->wavelength_m)))
        return wr_error_set(err, WR_EINVAL, "--wavelength %g m: must be positive",
                            o->wavelength_m);
    if (!(o->amp_scale > 0 && isfinite(o->amp_scale)) ||
        (!isnan(o->amplitude_m) && !(o->amplitude_m > 0 && isfinite(o->amplitude_m))))
        return wr_error_set(err, WR_EINVAL, "roughness amplitude (--amplitude %g m, --amp-scale "
                            "%g): must be positive", o->amplitude_m, o->amp_scale);
    return WR_OK;
}

int wr_threshold_study_from_options(const wr_threshold_options *o, wr_threshold_study *s,
                                    wr_error *err)
{
    int q = 0, ov = 0, rc;
    if ((rc = name_of("quantity", o->quantity, QUANTITY_NAMES, 2, &q, err)) ||
        (rc = name_of("over", o->over, OVER_NAMES, 3, &ov, err)))
        return rc;
    s->quantity = (wr_threshold_quantity)q;
    s->over = (wr_threshold_over)ov;
    s->spectrum = o->spectrum;
    s->random = o->spectrum != NULL;
    if ((rc = options_roughness(o, s, err)) || (rc = options_values(o, s, err))) return rc;
    s->linear = s->quantity == WR_THRESHOLD_LOSS && o->contact && !strcmp(o->contact, "linear");
    s->freq_Hz = o->freq_Hz;
    s->wavelength_m = o->wavelength_m;
    s->amplitude_m = o->amplitude_m;
    s->amp_scale = o->amp_scale;
    s->speed_m_s = o->speed_m_s;
    return WR_OK;
}


static int check_random_spectrum(const wr_threshold_study *s, const wr_threshold_params *tp,
                                 wr_error *err)
{
    if (!s->spectrum)
        return wr_error_set(err, WR_EINVAL, "threshold study: random roughness needs a spectrum");
    wr_band_spectrum *b = malloc(2 * sizeof *b);
    if (!b) return wr_error_set(err, WR_ENOMEM, "out of memory");
    wr_random_spectrum_info info;
    int speed = s->over == WR_THRESHOLD_OVER_SPEED;
    double V1 = speed ? tp->from : s->speed_m_s, V2 = speed ? tp->to : s->speed_m_s;
    int rc = wr_random_spectrum_bands(s->spectrum, s->data_dir, V1, TS_FMIN_HZ, TS_FMAX_HZ, &b[0],
                                      &info, err);
    if (!rc && speed)
        rc = wr_random_spectrum_bands(s->spectrum, s->data_dir, V2, TS_FMIN_HZ, TS_FMAX_HZ, &b[1],
                                      &info, err);
    wr_error e = {0};
    for (int k = 0; !rc && k < 1 + speed; k++) /* levels within +-200 dB, as every study's */
        if (wr_band_spectrum_check(&b[k], &e))
            rc = wr_error_set(err, e.status, "spectrum '%s': %s", s->spectrum, e.msg);
    if (!rc && speed && !memcmp(b[0].level_dB, b[1].level_dB, sizeof b[0].level_dB))
        rc = wr_error_set(err, WR_EINVAL,
                          "threshold over speed: spectrum '%s' is the same at %g and %g m/s (a "
                          "frequency-domain spectrum; speed changes nothing)",
                          s->spectrum, V1, V2);
    free(b);
    return rc;
}

int wr_threshold_study_check(const wr_model *m, const wr_threshold_study *s, wr_error *err)
{
    if (s->quantity != WR_THRESHOLD_LOSS && s->quantity != WR_THRESHOLD_NLDIFF)
        return wr_error_set(err, WR_EINVAL, "threshold quantity %d: unknown (loss of contact 0, "
                            "non-linear/linear difference 1)", (int)s->quantity);
    if (!over_ok(s->over))
        return wr_error_set(err, WR_EINVAL, "threshold parameter (over) %d: unknown (amplitude 0, "
                            "load 1, speed 2)", (int)s->over);
    if (s->quantity == WR_THRESHOLD_LOSS ? !(s->level >= 0 && s->level < 100)
                                         : !(s->level > 0 && isfinite(s->level)))
        return wr_error_set(err, WR_EINVAL, "threshold level %g %s: %s", s->level,
                            wr_threshold_study_level_unit(s->quantity),
                            s->quantity == WR_THRESHOLD_LOSS
                                ? "a percentage of the time, 0 <= level < 100"
                                : "a positive difference in dB");
    wr_threshold_params tp;
    resolve_search(s, &tp);
    int rc = wr_threshold_params_check(&tp, err);
    if (rc) return rc;
    if (!(fmin(tp.from, tp.to) > 0))
        return wr_error_set(err, WR_EINVAL, "threshold scan range %g .. %g %s: must stay positive",
                            tp.from, tp.to, wr_threshold_study_unit(s->random, s->over));
    const wr_model_spec *ms = wr_model_get_spec(m);
    if ((s->random || s->quantity == WR_THRESHOLD_NLDIFF) && !wr_contact_is_hertz(&ms->law))
        return wr_error_set(err, WR_EINVAL, "threshold study: %s needs the model's law to be "
                            "Hertz (it runs the law and its linearisation)",
                            s->random ? "random roughness" : "the non-linear/linear difference");
    if (s->linear && (s->random || s->quantity != WR_THRESHOLD_LOSS))
        return wr_error_set(err, WR_EINVAL, "threshold study: linear = 1 applies to harmonic "
                            "loss of contact (both laws always run otherwise)");
    if (s->random) {
        if ((rc = wr_synth_params_check(&s->synth, err))) return rc;
        return check_random_spectrum(s, &tp, err);
    }
    int speed = s->over == WR_THRESHOLD_OVER_SPEED;
    if (speed ? !(s->wavelength_m > 0 && isfinite(s->wavelength_m)) || !isnan(s->freq_Hz)
              : !(s->freq_Hz > 0 && isfinite(s->freq_Hz)) || !isnan(s->wavelength_m))
        return wr_error_set(err, WR_EINVAL, "threshold study: harmonic roughness %s (freq_Hz = %g "
                            "Hz, wavelength_m = %g m)",
                            speed ? "over speed needs a positive wavelength and no frequency"
                                  : "needs a positive frequency and no wavelength",
                            s->freq_Hz, s->wavelength_m);
    if (s->over == WR_THRESHOLD_OVER_AMPLITUDE && (!isnan(s->amplitude_m) || s->amp_scale != 1.0))
        return wr_error_set(err, WR_EINVAL, "threshold over amplitude: amplitude_m = %g m, "
                            "amp_scale = %g: the amplitude is what is varied (give NAN and 1)",
                            s->amplitude_m, s->amp_scale);
    if (!(s->amp_scale > 0 && isfinite(s->amp_scale)) ||
        (!isnan(s->amplitude_m) && !(s->amplitude_m > 0 && isfinite(s->amplitude_m))))
        return wr_error_set(err, WR_EINVAL, "threshold study: roughness amplitude %g m, scale %g: "
                            "must be positive", s->amplitude_m, s->amp_scale);
    return WR_OK;
}

typedef struct tctx {
    wr_model *m;
    const wr_threshold_study *s;
    int sim_runs;
} tctx;

/* g > 0 where the condition does not hold (the measure above). */
static double measure(const wr_threshold_study *s, double min_force_N, double loc_fraction,
                      double nl_diff_dB, double W_N)
{
    if (s->quantity == WR_THRESHOLD_NLDIFF) return s->level - nl_diff_dB;
    if (s->level > 0) return s->level / 100.0 - loc_fraction;
    return loc_fraction > 0 ? -loc_fraction : min_force_N / W_N;
}

static int eval_harmonic(tctx *c, double x, double W, double *g, wr_error *err)
{
    const wr_threshold_study *s = c->s;
    wr_harmonic_params hp = s->harmonic;
    hp.freq_Hz = s->over == WR_THRESHOLD_OVER_SPEED ? x / s->wavelength_m : s->freq_Hz;
    hp.amplitude_m = s->over == WR_THRESHOLD_OVER_AMPLITUDE ? x
                     : isnan(s->amplitude_m) ? wr_fig4_amplitude_m(hp.freq_Hz, s->amp_scale)
                                             : s->amplitude_m;
    wr_harmonic_result nl, lin;
    int nld = s->quantity == WR_THRESHOLD_NLDIFF;
    int rc = wr_harmonic_run_model(c->m, &hp, s->linear, &nl, NULL, NULL, err);
    c->sim_runs++;
    if (!rc && nld) {
        rc = wr_harmonic_run_model(c->m, &hp, 1, &lin, NULL, NULL, err);
        c->sim_runs++;
    }
    if (rc) return rc;
    if (!nl.converged || (nld && !lin.converged))
        return wr_error_set(err, WR_ECONVERGE,
                            "no periodic steady state at %g (f = %g Hz, R = %g m) within "
                            "t_max_s = %g s", x, hp.freq_Hz, hp.amplitude_m, hp.t_max_s);
    double d = nld ? fabs(20 * log10(nl.max_dynamic_force_N / lin.max_dynamic_force_N)) : 0;
    *g = measure(s, nl.min_force_N, nl.loss_of_contact_fraction, d, W);
    return WR_OK;
}

static int eval_random(tctx *c, double x, double W, double *g, wr_error *err)
{
    const wr_threshold_study *s = c->s;
    wr_band_spectrum bs;
    wr_random_spectrum_info info;
    double V = s->over == WR_THRESHOLD_OVER_SPEED ? x : s->speed_m_s;
    int rc = wr_random_spectrum_bands(s->spectrum, s->data_dir, V, TS_FMIN_HZ, TS_FMAX_HZ, &bs,
                                      &info, err);
    if (rc) return rc;
    if (s->over == WR_THRESHOLD_OVER_AMPLITUDE) /* every line times x: the seed's phases */
        for (int b = 0; b < bs.bands.n; b++) bs.level_dB[b] += 20 * log10(x);
    wr_rough_series *r = NULL;
    if ((rc = wr_rough_synth(&bs, &s->synth, &r, err))) return rc;
    wr_random_result *res = malloc(sizeof *res);
    if (!res) {
        wr_rough_series_destroy(r);
        return wr_error_set(err, WR_ENOMEM, "out of memory");
    }
    rc = wr_random_run_model(c->m, &s->random_params, r, NULL, NULL, res, err);
    c->sim_runs++;
    wr_rough_series_destroy(r);
    if (!rc)
        *g = measure(s, res->nl.min_force_N, res->nl.loss_of_contact_fraction,
                     res->mean_abs_diff_dB, W);
    free(res);
    return rc;
}

static int eval(void *vctx, double x, double *g, wr_error *err)
{
    tctx *c = vctx;
    if (c->s->over == WR_THRESHOLD_OVER_LOAD) {
        int rc = wr_model_set_load(c->m, 0, x, err);
        if (rc) return rc;
    }
    double W = wr_model_get_spec(c->m)->load_N[0];
    return c->s->random ? eval_random(c, x, W, g, err) : eval_harmonic(c, x, W, g, err);
}

int wr_threshold_study_run(wr_model *m, const wr_threshold_study *s,
                           wr_threshold_study_result *res, wr_error *err)
{
    memset(res, 0, sizeof *res);
    res->value = NAN;
    res->unit = wr_threshold_study_unit(s->random, s->over); /* "" for an unknown parameter */
    res->level_unit = wr_threshold_study_level_unit(s->quantity);
    int rc = wr_threshold_study_check(m, s, err);
    if (rc) return rc;
    resolve_search(s, &res->search);
    tctx c = {m, s, 0};
    const double W0 = wr_model_get_spec(m)->load_N[0];
    rc = wr_threshold_find(&res->search, eval, &c, &res->bracket, err);
    if (s->over == WR_THRESHOLD_OVER_LOAD && wr_model_get_spec(m)->load_N[0] != W0) {
        /* W0 was the model's load, so this succeeds; a first failure is kept */
        int rc2 = wr_model_set_load(m, 0, W0, rc ? NULL : err);
        if (!rc) rc = rc2;
    }
    res->simulations = c.sim_runs;
    res->converged = !rc && res->bracket.found;
    if (res->converged) res->value = res->bracket.value;
    return rc;
}
