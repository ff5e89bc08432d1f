/*
 * Spectrum expressions: a band spectrum from built-in names or spectrum files joined by '+'
 * (model.md 5.1; docs/roughness.md).
 *
 * Roughness terms combine by energy sum, L = 10 log10(sum_i 10^(L_i/10)) (incoherent wheel and
 * rail roughness); filter terms (filter_dB files, e.g. the CNOSSOS contact filters) are then
 * added in dB, L += D_j. Wavelength-domain terms are mapped to frequency at one speed V
 * (f = V / lambda): the given speed, else the speed the terms' files state (they must agree).
 * Symbols: L band level (dB re 1 um), D filter level change (dB), V speed (m/s), lambda
 * wavelength (m), f frequency (Hz).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "wrsim/roughness_spectrum.h"

/* Load one term (a built-in name or a CSV path) of a spectrum expression. */
static int load_term(const char *term, const char *data_dir, wr_rough_spectrum **s,
                     wr_error *err)
{
    size_t len = strlen(term);
    int is_path = strchr(term, '/') != NULL || (len > 4 && strcmp(term + len - 4, ".csv") == 0);
    return is_path ? wr_rough_spectrum_load(term, s, err)
                   : wr_rough_spectrum_builtin(term, data_dir, s, err);
}

/* Terms split at '+' (at most 8), loaded, checked for one speed, converted to bands at it and
 * combined: roughness terms first (energy sum), then filters (dB). */
int wr_random_spectrum_bands(const char *spec, const char *data_dir, double speed_m_s,
                             double fmin_Hz, double fmax_Hz, wr_band_spectrum *out,
                             wr_random_spectrum_info *info, wr_error *err)
{
    wr_random_spectrum_info loc;
    wr_random_spectrum_info *in = info ? info : &loc;
    memset(in, 0, sizeof *in);
    in->speed_m_s = NAN;
    if (!spec || !*spec) return wr_error_set(err, WR_EINVAL, "no roughness spectrum given");
    if (!isnan(speed_m_s) && !(speed_m_s > 0.0 && isfinite(speed_m_s)))
        return wr_error_set(err, WR_EINVAL, "speed = %g m/s: must be a positive speed",
                            speed_m_s);
    enum { MAXTERMS = 8 };
    char buf[1024];
    size_t sl = strlen(spec);
    if (sl >= sizeof buf)
        return wr_error_set(err, WR_EINVAL, "spectrum expression of %zu characters: longer than "
                            "%zu", sl, sizeof buf - 1);
    memcpy(buf, spec, sl + 1);
    if (buf[0] == '+' || buf[sl - 1] == '+' || strstr(buf, "++"))
        return wr_error_set(err, WR_EINVAL, "spectrum '%s': empty term", spec);
    char *terms[MAXTERMS];
    int nt = 0;
    for (char *save = NULL, *t = strtok_r(buf, "+", &save); t; t = strtok_r(NULL, "+", &save)) {
        if (nt == MAXTERMS)
            return wr_error_set(err, WR_EINVAL, "spectrum '%s': more than %d terms", spec,
                                MAXTERMS);
        terms[nt++] = t;
    }
    if (nt == 0) return wr_error_set(err, WR_EINVAL, "spectrum '%s': no term", spec);
    wr_rough_spectrum *s[MAXTERMS] = {0};
    int rc = WR_OK, nrough = 0;
    double V = speed_m_s;
    for (int i = 0; i < nt; i++) {
        if ((rc = load_term(terms[i], data_dir, &s[i], err))) goto done;
        nrough += !s[i]->is_filter;
        if (isnan(speed_m_s) && isfinite(s[i]->speed_m_s)) {
            if (isfinite(V) && fabs(V - s[i]->speed_m_s) > 1e-9 * V) {
                rc = wr_error_set(err, WR_EINVAL,
                                  "spectrum '%s': its terms state different speeds (%g and %g "
                                  "m/s): give the train speed",
                                  spec, V, s[i]->speed_m_s);
                goto done;
            }
            V = s[i]->speed_m_s;
        }
    }
    if (nrough == 0) {
        rc = wr_error_set(err, WR_EINVAL, "'%s' is a contact filter (filter_dB), not a roughness "
                          "spectrum", spec);
        goto done;
    }
    snprintf(in->name, sizeof in->name, "%s", nt == 1 ? s[0]->name : spec);
    in->domain = s[0]->domain;
    for (int i = 0; i < nt; i++)
        if (s[i]->domain == WR_ROUGH_WAVELENGTH && !(V > 0.0 && isfinite(V))) {
            in->needs_speed = 1;
            in->domain = WR_ROUGH_WAVELENGTH;
            rc = wr_error_set(err, WR_EINVAL, "spectrum '%s' is in the wavelength domain and "
                              "states no speed: a train speed is needed to map it to frequency "
                              "(f = V/lambda)", terms[i]);
            goto done;
        }
    in->speed_m_s = isfinite(V) ? V : (double)NAN;
    int speed_used = 0; /* does any term map with the speed? */
    for (int i = 0; i < nt; i++)
        speed_used |= s[i]->domain == WR_ROUGH_WAVELENGTH || isfinite(s[i]->speed_m_s);
    if (!isnan(speed_m_s) && !speed_used) {
        rc = wr_error_set(err, WR_EINVAL, "spectrum '%s' is in the frequency domain and states no "
                          "speed: a train speed does not apply to it (speed = %g m/s)",
                          spec, speed_m_s);
        goto done;
    }
    if (!speed_used) in->speed_m_s = NAN;
    int first = 1;
    for (int pass = 0; pass < 2; pass++) /* roughness terms, then filters */
        for (int i = 0; i < nt; i++) {
            if (s[i]->is_filter != pass) continue;
            wr_band_spectrum b;
            int next = 0;
            if ((rc = wr_rough_to_bands(s[i], isfinite(V) ? V : 0.0, fmin_Hz, fmax_Hz, &b, &next,
                                        err)))
                goto done;
            in->n_extrapolated += next;
            if (first) *out = b;
            else if (pass == 0) rc = wr_band_spectrum_energy_sum(out, &b, out, err);
            else rc = wr_band_spectrum_add_dB(out, &b, err);
            if (rc) goto done;
            first = 0;
        }
done:
    for (int i = 0; i < nt; i++) wr_rough_spectrum_destroy(s[i]);
    return rc;
}
