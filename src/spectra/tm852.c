/*
 * Provenance of a spectrum expression (wrsim/roughness_spectrum.h, wr_random_spectrum_tm852):
 * does it use one of TM 852's Fig. 11 spectra, which data/ holds as reconstructions of the
 * figure (README "Reconstructed input")? Each '+' term is a built-in name or a path; a term
 * counts when its name, or its file name without directory and ".csv", is one of the four
 * (so "corrugated", "data/roughness/extreme.csv" and "corrugated+iso3095" count,
 * "my/extreme_site.csv" does not).
 */
#include <string.h>

#include "wrsim/roughness_spectrum.h"

static int is_tm852_term(const char *t, size_t n)
{
    static const char *const names[] = {"tread-braked", "intermediate", "corrugated", "extreme"};
    const char *base = t;
    for (size_t i = 0; i < n; i++)
        if (t[i] == '/') base = t + i + 1;
    size_t len = n - (size_t)(base - t);
    if (len >= 4 && !strncmp(base + len - 4, ".csv", 4)) len -= 4;
    for (size_t i = 0; i < sizeof names / sizeof *names; i++)
        if (strlen(names[i]) == len && !strncmp(base, names[i], len)) return 1;
    return 0;
}

int wr_random_spectrum_tm852(const char *name_or_expr)
{
    if (!name_or_expr) return 0;
    const char *t = name_or_expr;
    for (;;) {
        const char *plus = strchr(t, '+');
        size_t n = plus ? (size_t)(plus - t) : strlen(t);
        if (is_tm852_term(t, n)) return 1;
        if (!plus) return 0;
        t = plus + 1;
    }
}
