/*
 * A model's description as JSON members (wr_model_json, wrsim/model.h): what the CLI's
 * --json summaries of several wheels or a rolling wheel carry beside "track_model" (the
 * wheels' count, the wheel, the integrator, the time-domain track and its fit report, the
 * speed), and what the binding returns under the same keys. No computation.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>

#include "wrsim/model.h"
#include "json_internal.h"

static void model_json(FILE *f, const wr_model *m, const char *ind)
{
    const wr_model_spec *sp = wr_model_get_spec(m);
    wr_model_fit_report rep;
    wr_model_fit_report_get(m, &rep);
    fprintf(f, "\"n_wheels\": %d,\n%s\"moving\": %s,\n%s\"wheel\": {\"mass_kg\": ",
            sp->n_wheels, ind, sp->moving ? "true" : "false", ind);
    json_num(f, sp->wheel.mass_kg);
    fprintf(f, ", \"modes\": [");
    for (int k = 0; k < sp->wheel.n_modes; k++) {
        fprintf(f, "%s{\"f_Hz\": ", k ? ", " : "");
        json_num(f, sp->wheel.modes[k].f_Hz);
        fprintf(f, ", \"modal_mass_kg\": ");
        json_num(f, sp->wheel.modes[k].modal_mass_kg);
        fprintf(f, ", \"damping_ratio\": ");
        json_num(f, sp->wheel.modes[k].damping_ratio);
        fprintf(f, "}");
    }
    fprintf(f, "], \"suspension_stiffness_N_m\": ");
    json_num(f, sp->wheel.k_susp_N_m);
    fprintf(f, ", \"suspension_damping_N_s_m\": ");
    json_num(f, sp->wheel.c_susp_N_s_m);
    fprintf(f, ", \"bogie_mass_kg\": ");
    json_num(f, sp->wheel.bogie_mass_kg);
    fprintf(f, "},\n%s\"integrator\": \"%s\"", ind,
            sp->integrator == WR_INTEGRATOR_EXP ? "exponential" : "rk4");
    if (rep.ring) {
        fprintf(f, ",\n%s\"track_time_domain\": {\"kind\": \"ring\", \"length_m\": ", ind);
        json_num(f, rep.ring_length_m);
        fprintf(f, ", \"n_modes\": %d, \"n_states\": %d, \"point_rms_dB\": ", rep.n_poles,
                rep.n_states);
        json_num(f, rep.rms_dB);
        fprintf(f, ", \"point_max_dB\": ");
        json_num(f, rep.max_dB);
        if (sp->exact && sp->exact->kind == WR_TRACK_FINITE) {
            fprintf(f, ", \"carries\": \"the infinite discrete track of the same supports\", "
                       "\"finite_truncation_dB\": ");
            json_num(f, rep.finite_truncation_dB);
        }
        if (rep.ring_reason[0]) {
            fprintf(f, ", \"chosen_because\": ");
            json_str(f, rep.ring_reason);
        }
        fprintf(f, "}");
    }
    if (sp->moving) {
        static const char *const sn[] = {"C", "B", "SQRT"};
        fprintf(f, ",\n%s\"speed_m_s\": ", ind);
        json_num(f, sp->speed_m_s);
        fprintf(f, ",\n%s\"start_position_m\": ", ind);
        json_num(f, sp->exact->x_m);
        if (!rep.ring) fprintf(f, ",\n%s\"moving_split\": \"%s\"", ind, sn[sp->moving_split]);
    }
    if (rep.fitted) {
        fprintf(f, ",\n%s\"track_fit\": {\"kind\": \"%s\", \"n_poles\": %d, \"n_states\": %d, "
                "\"rms_dB\": ", ind, sp->moving ? "moving-bay" : "mimo-common-poles",
                rep.n_poles, rep.n_states);
        json_num(f, rep.rms_dB);
        fprintf(f, ", \"max_dB\": ");
        json_num(f, rep.max_dB);
        if (rep.n_poles_held) fprintf(f, ", \"poles_held\": %d", rep.n_poles_held);
        if (!sp->moving) {
            fprintf(f, ", \"n_blocks\": %d, \"decouple_tol\": ", rep.n_blocks);
            json_num(f, sp->decouple_tol);
            fprintf(f, ", \"decoupled_max_ratio\": ");
            json_num(f, rep.decoupled_max_ratio);
            const wr_passivity_report *p = &rep.passivity;
            fprintf(f, ", \"passivity\": {\"fmin_Hz\": ");
            json_num(f, sp->pass_fmin_Hz);
            fprintf(f, ", \"fmax_Hz\": ");
            json_num(f, sp->pass_fmax_Hz);
            fprintf(f, ", \"checked\": %d, \"violations_before\": %d, \"passive\": %s, "
                    "\"enforced\": %s, \"refused\": %s, \"min_eig_before\": ", p->n_checked,
                    p->n_violations, p->passive ? "true" : "false",
                    p->enforced ? "true" : "false", p->refused ? "true" : "false");
            json_num(f, p->min_eig);
            fprintf(f, ", \"min_eig_after\": ");
            json_num(f, p->enforced ? p->min_eig_after : p->min_eig);
            fprintf(f, ", \"f_worst_Hz\": ");
            json_num(f, p->f_worst_Hz);
            fprintf(f, "}");
        }
        fprintf(f, "}");
    }
}

int wr_model_json(const wr_model *m, const char *indent, char *buf, size_t cap, size_t *len,
                  wr_error *err)
{
    char *text = NULL;
    size_t n = 0;
    FILE *f = open_memstream(&text, &n);
    if (!f) return wr_error_set(err, WR_ENOMEM, "out of memory for the model description");
    model_json(f, m, indent ? indent : "");
    if (fclose(f)) {
        free(text);
        return wr_error_set(err, WR_ENOMEM, "out of memory for the model description");
    }
    if (len) *len = n;
    int rc = WR_OK;
    if (buf && cap > n) memcpy(buf, text, n + 1);
    else if (buf || cap) rc = wr_error_set(err, WR_EINVAL, "model description: %zu bytes, "
                                           "room for %zu", n + 1, cap);
    free(text);
    return rc;
}
