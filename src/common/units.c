/*
 * Values with units (wrsim/units.h): the unit suffixes of the CLI's options and the binding's
 * settings, converted to SI by one factor each (km/h = 1/3.6 m/s, mph = 0.44704 m/s exactly).
 */
#include "wrsim/units.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *const UNITS[WR_Q_COUNT] = {"-",   "N",     "kg",      "m",     "s",
                                               "Hz",  "m/s",   "N/m",     "N/m^2", "N/m^1.5",
                                               "N s/m", "N s/m^2", "kg/m"};
static const char *const NAMES[WR_Q_COUNT] = {
    "number", "force", "mass", "length", "time", "freq", "speed", "stiffness",
    "stiffness_per_m", "hertz", "damping", "damping_per_m", "mass_per_m"};

const char *wr_qty_unit(wr_qty q) { return q >= 0 && q < WR_Q_COUNT ? UNITS[q] : "?"; }

int wr_qty_from_name(const char *kind, wr_qty *q, wr_error *err)
{
    for (int i = 0; kind && i < WR_Q_COUNT; i++)
        if (!strcmp(kind, NAMES[i])) {
            *q = (wr_qty)i;
            return WR_OK;
        }
    return wr_error_set(err, WR_EINVAL, "unknown quantity '%s' (number, force, mass, length, "
                        "time, freq, speed, stiffness, stiffness_per_m, hertz, damping, "
                        "damping_per_m, mass_per_m)", kind ? kind : "(null)");
}

typedef struct suffix {
    const char *s;
    wr_qty q;
    double factor;
} suffix;

static const suffix SUFFIXES[] = {
    {"N", WR_Q_FORCE, 1.0},          {"kN", WR_Q_FORCE, 1e3},       {"MN", WR_Q_FORCE, 1e6},
    {"kg", WR_Q_MASS, 1.0},          {"t", WR_Q_MASS, 1e3},         {"g", WR_Q_MASS, 1e-3},
    {"m", WR_Q_LENGTH, 1.0},         {"mm", WR_Q_LENGTH, 1e-3},     {"cm", WR_Q_LENGTH, 1e-2},
    {"um", WR_Q_LENGTH, 1e-6},       {"µm", WR_Q_LENGTH, 1e-6},     {"nm", WR_Q_LENGTH, 1e-9},
    {"s", WR_Q_TIME, 1.0},           {"ms", WR_Q_TIME, 1e-3},       {"us", WR_Q_TIME, 1e-6},
    {"µs", WR_Q_TIME, 1e-6},         {"Hz", WR_Q_FREQ, 1.0},        {"kHz", WR_Q_FREQ, 1e3},
    {"m/s", WR_Q_SPEED, 1.0},        {"km/h", WR_Q_SPEED, 1.0 / 3.6}, {"mph", WR_Q_SPEED, 0.44704},
    {"N/m", WR_Q_STIFFNESS, 1.0},    {"kN/m", WR_Q_STIFFNESS, 1e3}, {"MN/m", WR_Q_STIFFNESS, 1e6},
    {"GN/m", WR_Q_STIFFNESS, 1e9},   {"N/m2", WR_Q_STIFF_PM, 1.0},  {"MN/m2", WR_Q_STIFF_PM, 1e6},
    {"N/m^2", WR_Q_STIFF_PM, 1.0},   {"MN/m^2", WR_Q_STIFF_PM, 1e6}, {"N/m^1.5", WR_Q_HERTZ, 1.0},
    {"Ns/m", WR_Q_DAMPING, 1.0},     {"kNs/m", WR_Q_DAMPING, 1e3},  {"Ns/m2", WR_Q_DAMP_PM, 1.0},
    {"kNs/m2", WR_Q_DAMP_PM, 1e3},   {"kg/m", WR_Q_MASS_PM, 1.0},
};

int wr_quantity_parse(const char *text, wr_qty q, double *out, wr_error *err)
{
    const char *u = wr_qty_unit(q);
    if (!text || !*text)
        return wr_error_set(err, WR_EINVAL, "empty value (expected a number in %s)", u);
    char *end = NULL;
    errno = 0;
    double v = strtod(text, &end);
    int hex = 0; /* strtod also reads hexadecimal ("0x10"): refuse it */
    for (const char *c = text; c < end; c++) hex |= *c == 'x' || *c == 'X';
    if (end == text || errno == ERANGE || hex)
        return wr_error_set(err, WR_EINVAL, "'%s' is not a decimal number (expected %s)", text,
                            q == WR_Q_NUMBER ? "a number" : u);
    while (*end == ' ') end++;
    if (*end) {
        const suffix *hit = NULL;
        for (size_t i = 0; i < sizeof SUFFIXES / sizeof *SUFFIXES; i++)
            if (strcmp(end, SUFFIXES[i].s) == 0) hit = &SUFFIXES[i];
        if (!hit)
            return wr_error_set(err, WR_EINVAL, "'%s': unknown unit '%s' (expected %s)", text,
                                end, u);
        if (hit->q != q)
            return wr_error_set(err, WR_EINVAL, "'%s': unit '%s' is not a unit of %s", text,
                                end, u);
        v *= hit->factor;
    }
    if (isnan(v))
        return wr_error_set(err, WR_EINVAL, "'%s' is NaN (expected %s%s)", text,
                            q == WR_Q_NUMBER ? "a number" : "a number in ",
                            q == WR_Q_NUMBER ? "" : u);
    *out = v;
    return WR_OK;
}
