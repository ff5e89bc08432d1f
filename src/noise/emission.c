/*
 * The rows of a CNOSSOS-EU emission from their specs (wrsim/noise.h, wr_emission_rows_load):
 * what `wrsim emission` and the binding's wr_api_emission read before wr_cnossos_emission.
 * No computation: each of the eight tables' row is loaded by wr_cnossos_row_load (the two
 * roughness rows by wr_cnossos_roughness_row_load, which also takes a roughness spectrum),
 * the interpolation named, and the one rule between the inputs applied: a joint density n_J
 * (joints per 100 m) belongs to an impact row L_r,IMPACT.
 *
 * Errors name the CLI's option of the row ("--wheel-roughness: ..."), so the CLI prints the
 * library's message as it stands and a binding reports the same words.
 */
#include "wrsim/noise.h"

#include <math.h>
#include <string.h>

void wr_emission_spec_default(wr_emission_spec *s)
{
    memset(s, 0, sizeof *s);
    s->wheel_roughness = "cnossos:3";  /* cast-iron tread */
    s->rail_roughness = "cnossos:3";   /* EN ISO 3095 */
    s->contact_filter = "cnossos:6";   /* 50 kN, 920 mm wheel */
    s->vehicle_transfer = "cnossos:6"; /* 1200 mm wheel */
    s->track_transfer = "cnossos:7";   /* bi-block sleepers, medium pad */
    s->interp = "energy";
}

/* The CLI's option of each table's row, and the order it reads them in (its first bad row is
 * the one reported). */
static const struct {
    const char *option;
    int table;
} ROWS[] = {
    {"wheel-roughness", WR_CNOSSOS_WHEEL_ROUGHNESS},
    {"rail-roughness", WR_CNOSSOS_RAIL_ROUGHNESS},
    {"contact-filter", WR_CNOSSOS_CONTACT_FILTER},
    {"vehicle-transfer", WR_CNOSSOS_VEHICLE_TRANSFER},
    {"track-transfer", WR_CNOSSOS_TRACK_TRANSFER},
    {"impact", WR_CNOSSOS_IMPACT_ROUGHNESS},
    {"superstructure-transfer", WR_CNOSSOS_SUPERSTRUCTURE},
    {"bridge", WR_CNOSSOS_BRIDGE}};
#define NROWS ((int)(sizeof ROWS / sizeof *ROWS))

int wr_emission_rows_load(const wr_emission_spec *s, wr_cnossos_row rows[WR_CNOSSOS_NTABLES],
                          wr_cnossos_input *in, wr_error *err)
{
    if (!s || !rows || !in) return wr_error_set(err, WR_EINVAL, "emission rows: missing argument");
    const char *interp = s->interp ? s->interp : "energy";
    if (strcmp(interp, "energy") == 0)
        in->interp = WR_CNOSSOS_INTERP_ENERGY;
    else if (strcmp(interp, "level") == 0)
        in->interp = WR_CNOSSOS_INTERP_LEVEL;
    else
        return wr_error_set(err, WR_EINVAL, "--interp %s: must be energy or level", interp);
    /* the spec strings and the members of in, in the order of ROWS */
    const char *const spec[NROWS] = {s->wheel_roughness, s->rail_roughness, s->contact_filter,
                                     s->vehicle_transfer, s->track_transfer, s->impact,
                                     s->superstructure_transfer, s->bridge};
    const wr_cnossos_row **dst[NROWS] = {&in->wheel_roughness, &in->rail_roughness,
                                         &in->contact_filter, &in->vehicle_transfer,
                                         &in->track_transfer, &in->impact, &in->superstructure,
                                         &in->bridge};
    for (int i = 0; i < NROWS; i++) {
        *dst[i] = NULL;
        if (!spec[i]) continue;
        const int t = ROWS[i].table;
        const int rough = t == WR_CNOSSOS_WHEEL_ROUGHNESS || t == WR_CNOSSOS_RAIL_ROUGHNESS;
        wr_error e = {0};
        int rc = rough ? wr_cnossos_roughness_row_load(t, spec[i], s->data_dir, &rows[t], &e)
                       : wr_cnossos_row_load(t, spec[i], s->data_dir, &rows[t], &e);
        if (rc) /* malformed content: WR_EINVAL / WR_EFORMAT; unreadable: WR_EIO */
            return wr_error_set(err, rc, "--%s: %s", ROWS[i].option, e.msg);
        *dst[i] = &rows[t];
    }
    if (!in->impact && !isnan(in->joint_density_per_100m))
        return wr_error_set(err, WR_EINVAL, "--joint-density applies to an --impact row");
    return WR_OK;
}
