/*
 * Wheel radial modes from a CSV file f_Hz,modal_mass_kg,damping_ratio (header line first, one
 * mode a line; '#' comments and blank lines skipped), read with the bounded reader
 * (common/textio.h). alpha_n = 1/(m_n (w_n^2 - w^2 + 2 i zeta_n w_n w)) (docs/multibody.md).
 */
#include "wrsim/model.h"
#include "common/textio.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A mode (f_Hz, modal_mass_kg, damping_ratio) within the ranges wrsim/model.h states. */
static int mode_ok(const double v[3])
{
    return v[0] >= WR_WHEEL_MODE_FMIN_HZ && v[0] <= WR_WHEEL_MODE_FMAX_HZ &&
           v[1] >= WR_WHEEL_MODE_MMIN_KG && v[1] <= WR_WHEEL_MODE_MMAX_KG && v[2] >= 0 &&
           v[2] < 1;
}
#define RANGES "need %g <= f <= %g Hz, %g <= m <= %g kg, 0 <= zeta < 1"

int wr_wheel_modes_set(wr_wheel_params *p, int n, const double *v, wr_error *err)
{
    if (n < 1 || n > WR_WHEEL_MAX_MODES)
        return wr_error_set(err, WR_EINVAL, "wheel modes: %d, need 1..%d", n,
                            WR_WHEEL_MAX_MODES);
    for (int k = 0; k < n; k++)
        if (!mode_ok(v + 3 * k))
            return wr_error_set(err, WR_EINVAL, "wheel mode %d: %g Hz, modal mass %g kg, damping "
                                "ratio %g: " RANGES, k + 1, v[3 * k], v[3 * k + 1], v[3 * k + 2],
                                WR_WHEEL_MODE_FMIN_HZ, WR_WHEEL_MODE_FMAX_HZ,
                                WR_WHEEL_MODE_MMIN_KG, WR_WHEEL_MODE_MMAX_KG);
    for (int k = 0; k < n; k++) {
        p->modes[k].f_Hz = v[3 * k];
        p->modes[k].modal_mass_kg = v[3 * k + 1];
        p->modes[k].damping_ratio = v[3 * k + 2];
    }
    p->n_modes = n;
    return WR_OK;
}

int wr_wheel_modes_load_csv(const char *path, wr_wheel_params *p, wr_error *err)
{
    wr_lines r;
    wr_text_limits lim;
    wr_text_limits_default(&lim);
    lim.max_lines = 10000;
    int rc = wr_lines_open(&r, path, &lim, err);
    if (rc) return rc;
    char *line;
    int header = 0, n = 0;
    while ((rc = wr_lines_next(&r, &line, err)) == 1) {
        while (*line == ' ' || *line == '\t') line++;
        if (!*line || *line == '#') continue;
        if (!header) {
            if (strncmp(line, "f_Hz,modal_mass_kg,damping_ratio", 32) != 0) {
                rc = wr_error_set(err, WR_EFORMAT, "%s line %zu: the header must be "
                                  "f_Hz,modal_mass_kg,damping_ratio", path, r.lineno);
                break;
            }
            header = 1;
            continue;
        }
        double v[3];
        char *s = line, *e;
        int k;
        for (k = 0; k < 3; k++) {
            v[k] = strtod(s, &e);
            if (e == s) break;
            s = e;
            while (*s == ' ' || *s == '\t') s++;
            if (k < 2) {
                if (*s != ',') break;
                s++;
            }
        }
        if (k < 3 || *s) {
            rc = wr_error_set(err, WR_EFORMAT, "%s line %zu: expected three numbers "
                              "f_Hz,modal_mass_kg,damping_ratio", path, r.lineno);
            break;
        }
        if (n >= WR_WHEEL_MAX_MODES) {
            rc = wr_error_set(err, WR_EFORMAT, "%s line %zu: more than %d modes", path,
                              r.lineno, WR_WHEEL_MAX_MODES);
            break;
        }
        if (!mode_ok(v)) {
            rc = wr_error_set(err, WR_EFORMAT, "%s line %zu: mode %g Hz, modal mass %g kg, "
                              "damping ratio %g: " RANGES, path, r.lineno, v[0], v[1], v[2],
                              WR_WHEEL_MODE_FMIN_HZ, WR_WHEEL_MODE_FMAX_HZ, WR_WHEEL_MODE_MMIN_KG,
                              WR_WHEEL_MODE_MMAX_KG);
            break;
        }
        p->modes[n].f_Hz = v[0];
        p->modes[n].modal_mass_kg = v[1];
        p->modes[n].damping_ratio = v[2];
        n++;
    }
    wr_lines_close(&r);
    if (rc < 0 || rc > 1) return rc;
    if (!header || n == 0)
        return wr_error_set(err, WR_EFORMAT, "%s: no modes (header f_Hz,modal_mass_kg,"
                            "damping_ratio and one mode a line)", path);
    p->n_modes = n;
    return WR_OK;
}
