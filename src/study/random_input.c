/*
 * The rules of a random case's roughness input (wr_random_input_check, wrsim/random.h): a
 * synthesised spectrum or a measured record, and the options that belong to each. The CLI's
 * `wrsim random` and the binding's wr_api_random both call it; messages name the CLI's
 * options (the binding's settings are named after them).
 */
#include <math.h>
#include <string.h>

#include "wrsim/random.h"

void wr_random_input_default(wr_random_input *in)
{
    memset(in, 0, sizeof *in);
    in->duration_s = NAN;
}

/* Options of a synthesised spectrum given with a record: the first, in the CLI's order. */
static const char *synth_only(unsigned given)
{
    static const struct { unsigned bit; const char *name; } s[] = {
        {WR_RANDOM_GIVEN_SEED, "seed"}, {WR_RANDOM_GIVEN_FS, "fs"}, {WR_RANDOM_GIVEN_DF, "df"},
        {WR_RANDOM_GIVEN_REALISATIONS, "realisations"},
        {WR_RANDOM_GIVEN_CONTACT_FILTER, "contact-filter"}};
    for (size_t i = 0; i < sizeof s / sizeof *s; i++)
        if (given & s[i].bit) return s[i].name;
    return NULL;
}

int wr_random_input_check(const wr_random_input *in, wr_error *err)
{
    const unsigned g = in->given;
    const int file = in->file != NULL, welch = (g & (WR_RANDOM_GIVEN_WELCH |
                                                     WR_RANDOM_GIVEN_TRANSIENT)) != 0;
    const int cf = (g & WR_RANDOM_GIVEN_CONTACT_FILTER) != 0;
    if (in->wheels && (file || cf))
        return wr_error_set(err, WR_EINVAL, "--%s: with the multibody options (--wheels, "
                            "--rail-spectrum, --wheel-modes, --moving, ...) random synthesises "
                            "the roughness of each wheel from a spectrum",
                            file ? "roughness-file" : "contact-filter");
    if (in->wheels && in->spectrum && in->wheel_spectra)
        return wr_error_set(err, WR_EINVAL, "--spectrum means independent roughness at each "
                            "wheel: give it, or --rail-spectrum and/or --wheel-spectrum, not "
                            "both");
    if (!(in->spectrum || in->wheel_spectra) == !file)
        return wr_error_set(err, WR_EINVAL, "give exactly one of --spectrum NAME and "
                            "--roughness-file FILE");
    if (!file && welch)
        return wr_error_set(err, WR_EINVAL, "--welch-segment and --transient apply to a "
                            "non-periodic --roughness-file only (a synthesised series is "
                            "periodic)");
    const int period = (g & WR_RANDOM_GIVEN_PERIOD) != 0;
    if (file && period && welch)
        return wr_error_set(err, WR_EINVAL, "--welch-segment and --transient apply to a "
                            "non-periodic file; with --period it is analysed in whole periods");
    const char *so = file ? synth_only(g) : NULL;
    if (so)
        return wr_error_set(err, WR_EINVAL, "--%s applies to a synthesised --spectrum, not to a "
                            "--roughness-file (a measured time series)", so);
    if (file && (g & (WR_RANDOM_GIVEN_TOL | WR_RANDOM_GIVEN_MAX_TRANSIENT)) && !period)
        return wr_error_set(err, WR_EINVAL, "--tol-dB and --max-transient-periods apply to "
                            "periodic roughness (a --spectrum, or a file with --period)");
    if (!isnan(in->duration_s) && !(in->duration_s > 0 && isfinite(in->duration_s)))
        return wr_error_set(err, WR_EINVAL, "--duration %g s: must be positive", in->duration_s);
    if (period && !file)
        return wr_error_set(err, WR_EINVAL, "--period applies to --roughness-file only");
    if (!file && in->contact_filter && strcmp(in->contact_filter, "none") &&
        strcmp(in->contact_filter, "hertz"))
        return wr_error_set(err, WR_EINVAL, "--contact-filter %s: unknown (none or hertz)",
                            in->contact_filter);
    return WR_OK;
}
