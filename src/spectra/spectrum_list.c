/*
 * A list of spectrum expressions, "S1,S2,..", resolved to band spectra
 * (wrsim/roughness_spectrum.h, wr_random_spectrum_list): the spectra of `wrsim study
 * --spectra` and of the binding's wr_api_study. No computation of its own: each item is
 * wr_random_spectrum_bands (a built-in name, a CSV file or an A+B expression, mapped at the
 * speed) followed by the check every random study applies, wr_band_spectrum_check (band levels
 * within +-WR_ROUGHNESS_MAX_LEVEL_DB dB re 1 um).
 *
 * The list is split on commas as given: an empty item (",," or a comma at either end) is an
 * error, not skipped, so that a typo does not silently drop a spectrum.
 */
#define _POSIX_C_SOURCE 200809L /* strtok_r */
#include "wrsim/roughness_spectrum.h"

#include <string.h>

int wr_random_spectrum_list(const char *list, const char *data_dir, double speed_m_s,
                            double fmin_Hz, double fmax_Hz, int max, wr_band_spectrum *bs,
                            wr_random_spectrum_info *info, int *n, wr_error *err)
{
    char buf[WR_SPECTRUM_LIST_MAX_CHARS + 1];
    *n = 0;
    if (!list || !bs || !info)
        return wr_error_set(err, WR_EINVAL, "--spectra: no list or no room for its spectra");
    const size_t len = strlen(list);
    if (len > WR_SPECTRUM_LIST_MAX_CHARS)
        return wr_error_set(err, WR_EINVAL, "--spectra: a list of %zu characters, longer than %d",
                            len, WR_SPECTRUM_LIST_MAX_CHARS);
    if (len == 0 || list[0] == ',' || list[len - 1] == ',' || strstr(list, ",,"))
        return wr_error_set(err, WR_EINVAL, "--spectra '%s': empty item in the list", list);
    memcpy(buf, list, len + 1);
    for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok;
         tok = strtok_r(NULL, ",", &save)) {
        if (*n >= max) return wr_error_set(err, WR_EINVAL, "--spectra: at most %d spectra", max);
        wr_random_spectrum_info *in = &info[*n];
        memset(in, 0, sizeof *in);
        wr_error e = {0};
        int rc = wr_random_spectrum_bands(tok, data_dir, speed_m_s, fmin_Hz, fmax_Hz, &bs[*n], in,
                                          &e);
        if (rc) /* a wavelength-domain spectrum without a speed: say which option gives it */
            return wr_error_set(err, rc, "%s%s", e.msg,
                                in->needs_speed ? " (give --speed M/S)" : "");
        if ((rc = wr_band_spectrum_check(&bs[*n], &e)))
            return wr_error_set(err, rc, "spectrum '%s': %s", tok, e.msg);
        (*n)++;
    }
    return WR_OK;
}
