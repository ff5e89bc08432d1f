/*
 * The built track as JSON text (wrsim/track_spec.h, wr_track_json): the description the CLI's
 * --json summaries carry as "track_model" and the Python binding returns under the same key.
 * Numbers as %.17g (null when not finite), strings JSON-escaped; no computation.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wrsim/track_spec.h"
#include "json_internal.h"

static void exact_json(FILE *f, const wr_track_spec *s, const wr_track_model *tm)
{
    int cont = tm->kind == WR_TRACK_CONTINUOUS;
    const wr_rail *r = cont ? &tm->continuous.rail : &tm->discrete.rail;
    fprintf(f, ",\n    \"rail\": {\"section\": ");
    json_str(f, s->rail);
    fprintf(f, ", \"beam\": \"%s\"", r->beam == WR_BEAM_EULER_BERNOULLI ? "euler" : "timoshenko");
    const struct { const char *k; double v; } rv[] = {
        {"E_Pa", r->E_Pa}, {"G_Pa", r->G_Pa}, {"density_kg_m3", r->rho_kg_m3},
        {"area_m2", r->A_m2}, {"I_m4", r->I_m4}, {"shear_coefficient", r->kappa},
        {"mass_kg_m", wr_rail_mass_kg_m(r)}, {"loss_factor", r->eta}, {"damping_N_s_m2", r->c_N_s_m2}};
    for (size_t i = 0; i < sizeof rv / sizeof *rv; i++) json_kv(f, ", ", rv[i].k, rv[i].v);
    fprintf(f, "}");
    /* per metre (continuous) or per support: pad stiffness, loss factor, damping, sleeper
     * mass, ballast stiffness, loss factor, damping (the last four only with two layers) */
    static const char *const keys[2][7] = {
        {"pad_stiffness_N_m2", "pad_loss_factor", "pad_damping_N_s_m2", "sleeper_mass_kg_m",
         "ballast_stiffness_N_m2", "ballast_loss_factor", "ballast_damping_N_s_m2"},
        {"pad_stiffness_N_m", "pad_loss_factor", "pad_damping_N_s_m", "sleeper_mass_kg",
         "ballast_stiffness_N_m", "ballast_loss_factor", "ballast_damping_N_s_m"}};
    const wr_foundation *fd = &tm->continuous.foundation;
    const wr_support *sp = &tm->discrete.support;
    const double vc[7] = {fd->k_pad_N_m2, fd->eta_pad, fd->c_pad_N_s_m2, fd->m_sleeper_kg_m,
                          fd->k_ballast_N_m2, fd->eta_ballast, fd->c_ballast_N_s_m2};
    const double vd[7] = {sp->K_pad_N_m, sp->eta_pad, sp->C_pad_N_s_m, sp->M_sleeper_kg,
                          sp->K_ballast_N_m, sp->eta_ballast, sp->C_ballast_N_s_m};
    const double *v = cont ? vc : vd;
    int layers = cont ? fd->layers : sp->layers;
    fprintf(f, ",\n    \"%s\": {\"layers\": %d", cont ? "foundation_per_metre" : "support", layers);
    fprintf(f, ", \"damping\": \"%s\"",
            (cont ? fd->damping : sp->damping) == WR_DAMPING_CAUSAL ? "causal" : "hysteretic");
    for (int i = 0; i < (layers == 2 ? 7 : 3); i++) json_kv(f, ", ", keys[!cont][i], v[i]);
    fprintf(f, "}");
    if (!cont) {
        json_kv(f, ",\n    ", "sleeper_spacing_m", tm->discrete.d_m);
        json_kv(f, ", ", "force_position_m", tm->x_m);
        if (tm->kind == WR_TRACK_FINITE) fprintf(f, ", \"n_supports\": %d", s->n_supports);
    }
}

int wr_track_json(const wr_track *t, char *buf, size_t cap, size_t *len, wr_error *err)
{
    if (!t) return wr_error_set(err, WR_EINVAL, "track description: no track");
    const wr_track_spec *s = wr_track_get_spec(t);
    char *text = NULL;
    size_t n = 0;
    FILE *f = open_memstream(&text, &n);
    if (!f) return wr_error_set(err, WR_ENOMEM, "out of memory for the track description");
    const wr_tf *tf = wr_track_tf(t);
    const wr_track_fit_report *rep = wr_track_fit_get(t);
    const wr_track_model *ex = wr_track_exact(t);
    fprintf(f, "{\"track\": ");
    json_str(f, s->model);
    fprintf(f, ", \"kind\": \"%s\"", wr_track_kind_name(s->model));
    if (ex) exact_json(f, s, ex);
    if (rep->fitted) {
        fprintf(f, ",\n    \"fit\": {\"method\": \"%s\", \"m\": %d, \"n\": %d",
                rep->method == WR_FIT_VECTOR ? "vf" : "invfreqs", tf->m, tf->n);
        json_kv(f, ", ", "fmin_Hz", s->fit_fmin_Hz);
        json_kv(f, ", ", "fmax_Hz", s->fit_fmax_Hz);
        fprintf(f, ", \"points\": %d", rep->points);
        json_kv(f, ", ", "rms_error_dB", rep->fit.rms_dB);
        json_kv(f, ", ", "max_error_dB", rep->fit.max_dB);
        if (rep->fit.n_poles_held > 0) { /* held at the limit (track_spec.h) */
            fprintf(f, ", \"poles_held\": %d", rep->fit.n_poles_held);
            json_kv(f, ", ", "pole_max_Hz", WR_FIT_POLE_MAX_FACTOR * s->fit_fmax_Hz);
        }
        fprintf(f, "}");
    }
    fprintf(f, ",\n    \"a\": [");
    for (int i = 0; i < tf->n; i++) {
        fprintf(f, "%s", i ? ", " : "");
        json_num(f, tf->a[i]);
    }
    fprintf(f, "], \"b\": [");
    for (int i = 0; i <= tf->m; i++) {
        fprintf(f, "%s", i ? ", " : "");
        json_num(f, tf->b[i]);
    }
    fprintf(f, "]}");
    if (fclose(f) || !text) {
        free(text);
        return wr_error_set(err, WR_ENOMEM, "out of memory for the track description");
    }
    if (len) *len = n;
    int rc = WR_OK;
    if (cap > 0) {
        size_t k = n < cap ? n : cap - 1;
        memcpy(buf, text, k);
        buf[k] = '\0';
    }
    if (n >= cap)
        rc = wr_error_set(err, WR_EINVAL, "track description of %zu bytes: buffer of %zu bytes "
                          "too small", n + 1, cap);
    free(text);
    return rc;
}
