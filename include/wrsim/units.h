/*
 * wrsim/units.h: values with units, as the CLI's options and the binding's settings take them:
 * "25000", "25kN", "1e-5", "10um", "100km/h" (a decimal number, optionally followed by one unit
 * suffix of the quantity). The library works in SI inside; this is the one conversion of text
 * with units into SI, used by the CLI's option parser and by wr_api_set_text for numeric
 * settings (so Python takes load='25kN' exactly as `wrsim --load 25kN`).
 *
 * Thread safety: all functions are pure and thread-safe.
 */
#ifndef WRSIM_UNITS_H
#define WRSIM_UNITS_H

#include "wrsim/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The physical quantity of a value: its SI unit and the suffixes accepted. */
typedef enum wr_qty {
    WR_Q_NUMBER = 0, /* dimensionless: no suffix */
    WR_Q_FORCE,      /* N (N, kN, MN) */
    WR_Q_MASS,       /* kg (g, kg, t) */
    WR_Q_LENGTH,     /* m (nm, um, µm, mm, cm, m) */
    WR_Q_TIME,       /* s (us, µs, ms, s) */
    WR_Q_FREQ,       /* Hz (Hz, kHz) */
    WR_Q_SPEED,      /* m/s (m/s, km/h, mph) */
    WR_Q_STIFFNESS,  /* N/m (N/m, kN/m, MN/m, GN/m) */
    WR_Q_STIFF_PM,   /* N/m^2, per metre of track (N/m2, MN/m2, N/m^2, MN/m^2) */
    WR_Q_HERTZ,      /* N/m^1.5 */
    WR_Q_DAMPING,    /* N s/m (Ns/m, kNs/m) */
    WR_Q_DAMP_PM,    /* N s/m^2 (Ns/m2, kNs/m2) */
    WR_Q_MASS_PM,    /* kg/m */
    WR_Q_COUNT
} wr_qty;

/* The SI unit of q as text ("N", "m/s", "-" for a number); "?" out of range. */
WR_API const char *wr_qty_unit(wr_qty q);

/* The quantity named `kind` ("number", "force", "mass", "length", "time", "freq", "speed",
 * "stiffness", "stiffness_per_m", "hertz", "damping", "damping_per_m", "mass_per_m") into *q.
 * WR_EINVAL for another name. */
WR_API int wr_qty_from_name(const char *kind, wr_qty *q, wr_error *err);

/* Parse text as a value of quantity q into *out (SI): a decimal number (not hexadecimal, not
 * NaN, within double range), spaces allowed before the suffix, at most one unit suffix of q.
 * WR_EINVAL with the message "'<text>': unknown unit '<u>' (expected <SI unit>)" and the like;
 * the caller prefixes the option's or setting's name. */
WR_API int wr_quantity_parse(const char *text, wr_qty q, double *out, wr_error *err);

#ifdef __cplusplus
}
#endif
#endif
