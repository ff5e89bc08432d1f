/*
 * Provenance of a spectrum expression (wrsim/roughness_spectrum.h, wr_random_spectrum_tm852): does it use
 * one of TM 852's Fig. 11 spectra, which data/ holds as reconstructions of the figure (README
 * "Reconstructed input")? A plain substring test on the expression (a name, A+B, a path).
 */
#include <string.h>

#include "wrsim/roughness_spectrum.h"

int wr_random_spectrum_tm852(const char *name_or_expr)
{
    static const char *const names[] = {"tread-braked", "intermediate", "corrugated", "extreme"};
    for (size_t i = 0; name_or_expr && i < sizeof names / sizeof *names; i++)
        if (strstr(name_or_expr, names[i])) return 1;
    return 0;
}
