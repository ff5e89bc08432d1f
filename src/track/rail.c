/*
 * Rail sections, supports and the continuously supported rail (model.md 2; docs/track.md).
 *
 * Symbols (SI): E, G (Pa), rho (kg/m^3), A (m^2), I (m^4), kappa (-), eta_r (-);
 * EI = E(1 + i eta_r) I (N m^2), kGA = kappa G(1 + i eta_r) A (N), rhoA (kg/m: rho A, or the
 * given mass per metre m_kg_m), rhoI (kg m), c_r rail viscous damping per metre (N s/m^2);
 * s(omega): foundation stiffness per metre (N/m^2); omega = 2 pi f (rad/s);
 * q = k^2 (1/m^2), k_j wavenumbers (1/m) with Im k_j < 0 (waves exp(i(omega t - k x)) that
 * decay for x > 0).
 */
#include <ctype.h>
#include <math.h>
#include <string.h>

#include "track/track_internal.h"

#define WR_TWO_PI 6.283185307179586476925286766559

void wr_rail_default(wr_rail *rail)
{
    /* TM 852 Table 1 (model.md 1.1). */
    rail->beam = WR_BEAM_TIMOSHENKO;
    rail->E_Pa = 2.1e11;
    rail->G_Pa = 0.77e11;
    rail->rho_kg_m3 = 7850.0;
    rail->eta = 0.01;
    rail->A_m2 = 7.69e-3;
    rail->I_m4 = 30.55e-6;
    rail->kappa = 0.4;
    rail->m_kg_m = 0.0;
    rail->c_N_s_m2 = 0.0;
}

/* Section library. A and I (vertical bending, about the horizontal axis):
 *   UIC60: UIC leaflet 861-3 (1969), A = 76.86 cm^2, I = 3055 cm^4, the values TM 852 Table 1
 *          rounds to 7.69e-3 m^2 and 30.55e-6 m^4;
 *   60E1:  EN 13674-1:2011 Annex A, A = 76.70 cm^2, I = 3038.3 cm^4;
 *   UIC54: UIC 861-3, A = 69.34 cm^2, I = 2346 cm^4;
 *   54E1:  EN 13674-1:2011 Annex A, A = 69.77 cm^2, I = 2337.9 cm^4.
 * The EN/UIC figures are quoted from the standards' tables as commonly reproduced; they
 * were not re-checked against the standards' text (docs/track.md). Material: rail steel
 * E = 2.1e11 Pa, nu = 0.3 so G = E / 2.6 = 0.81e11 Pa, rho = 7850 kg/m^3; kappa = 0.4 for
 * vertical bending of a flat-bottom rail (Thompson, Railway Noise and Vibration, 2009, 3.2). */
typedef struct section_entry {
    const char *name;
    double A_m2, I_m4, G_Pa;
} section_entry;

static const section_entry SECTIONS[] = {
    {"TM852", 7.69e-3, 30.55e-6, 0.77e11}, {"UIC60", 76.86e-4, 3055e-8, 0.81e11},
    {"60E1", 76.70e-4, 3038.3e-8, 0.81e11}, {"UIC54", 69.34e-4, 2346e-8, 0.81e11},
    {"54E1", 69.77e-4, 2337.9e-8, 0.81e11},
};

static int name_equal_nocase(const char *a, const char *b)
{
    for (; *a && *b; a++, b++)
        if (tolower((unsigned char)*a) != tolower((unsigned char)*b))
            return 0;
    return *a == *b;
}

int wr_rail_section(const char *name, wr_rail *rail, wr_error *err)
{
    if (!name || !rail)
        return wr_error_set(err, WR_EINVAL, "rail section: name and rail must not be NULL");
    for (size_t i = 0; i < sizeof SECTIONS / sizeof SECTIONS[0]; i++) {
        if (name_equal_nocase(name, SECTIONS[i].name)) {
            wr_rail_default(rail);
            rail->A_m2 = SECTIONS[i].A_m2;
            rail->I_m4 = SECTIONS[i].I_m4;
            rail->G_Pa = SECTIONS[i].G_Pa;
            return WR_OK;
        }
    }
    return wr_error_set(err, WR_EINVAL,
                        "rail section '%s' unknown (known: TM852, UIC60, 60E1, UIC54, 54E1)",
                        name);
}

int wr_rail_check(const wr_rail *rail, wr_error *err)
{
    int rc;
    if (!rail)
        return wr_error_set(err, WR_EINVAL, "rail must not be NULL");
    if (rail->beam != WR_BEAM_TIMOSHENKO && rail->beam != WR_BEAM_EULER_BERNOULLI)
        return wr_error_set(err, WR_EINVAL, "rail beam = %d: must be Timoshenko (0) or "
                            "Euler-Bernoulli (1)", (int)rail->beam);
    if ((rc = wr_check_positive(err, "rail E_Pa", rail->E_Pa, "Pa")) ||
        (rc = wr_check_positive(err, "rail rho_kg_m3", rail->rho_kg_m3, "kg/m^3")) ||
        (rc = wr_check_positive(err, "rail A_m2", rail->A_m2, "m^2")) ||
        (rc = wr_check_positive(err, "rail I_m4", rail->I_m4, "m^4")) ||
        (rc = wr_check_nonnegative(err, "rail eta", rail->eta, "(loss factor)")) ||
        (rc = wr_check_nonnegative(err, "rail m_kg_m", rail->m_kg_m, "kg/m")) ||
        (rc = wr_check_nonnegative(err, "rail c_N_s_m2", rail->c_N_s_m2, "N s/m^2")))
        return rc;
    if (rail->beam == WR_BEAM_TIMOSHENKO &&
        ((rc = wr_check_positive(err, "rail G_Pa", rail->G_Pa, "Pa")) ||
         (rc = wr_check_positive(err, "rail kappa", rail->kappa, "(shear coefficient)"))))
        return rc;
    return WR_OK;
}

int wr_rail_pinned_pinned_Hz(const wr_rail *rail, double d_m, double *f_Hz, wr_error *err)
{
    /* model.md 3.4: free rail, k = pi/d, lowest root in omega^2 of
     *   rhoA rhoI w^4 - [k^2 (kGA rhoI + EI rhoA) + rhoA kGA] w^2 + EI kGA k^4 = 0.
     * Lossless EI and kGA. Euler-Bernoulli: w = k^2 sqrt(EI / rhoA). */
    int rc;
    if ((rc = wr_rail_check(rail, err)) || (rc = wr_check_positive(err, "d_m", d_m, "m")))
        return rc;
    if (!f_Hz)
        return wr_error_set(err, WR_EINVAL, "f_Hz must not be NULL");
    double k = M_PI / d_m, EI = rail->E_Pa * rail->I_m4;
    double rhoA = wr_rail_mass_kg_m(rail);
    double w2;
    if (rail->beam == WR_BEAM_EULER_BERNOULLI) {
        w2 = k * k * k * k * EI / rhoA;
    } else {
        double kGA = rail->kappa * rail->G_Pa * rail->A_m2, rhoI = rail->rho_kg_m3 * rail->I_m4;
        double a = rhoA * rhoI, b = -(k * k * (kGA * rhoI + EI * rhoA) + rhoA * kGA);
        double c = EI * kGA * k * k * k * k;
        double disc = sqrt(b * b - 4.0 * a * c);
        w2 = 2.0 * c / (-b + disc); /* the smaller root, without cancellation */
    }
    *f_Hz = sqrt(w2) / WR_TWO_PI;
    return WR_OK;
}

/* ---- supports ---- */

void wr_foundation_default(wr_foundation *fdn)
{
    /* TM 852 Table 1, per metre of rail (model.md 1.1). */
    fdn->layers = 2;
    fdn->k_pad_N_m2 = 5.83e8;
    fdn->eta_pad = 0.25;
    fdn->c_pad_N_s_m2 = 0.0;
    fdn->m_sleeper_kg_m = 270.0;
    fdn->k_ballast_N_m2 = 8.33e7;
    fdn->eta_ballast = 1.0;
    fdn->c_ballast_N_s_m2 = 0.0;
    fdn->damping = WR_DAMPING_HYSTERETIC;
}

void wr_support_default(wr_support *sup)
{
    wr_foundation fdn;
    wr_foundation_default(&fdn);
    (void)wr_support_from_foundation(&fdn, 0.6, sup, NULL);
}

/* Per-metre and per-sleeper supports share one layout, in this order:
 * 0 pad stiffness, 1 pad loss factor, 2 pad viscous coefficient, 3 sleeper mass,
 * 4 ballast stiffness, 5 ballast loss factor, 6 ballast viscous coefficient. */
static void foundation_fields(const wr_foundation *f, double v[7])
{
    v[0] = f->k_pad_N_m2, v[1] = f->eta_pad, v[2] = f->c_pad_N_s_m2, v[3] = f->m_sleeper_kg_m;
    v[4] = f->k_ballast_N_m2, v[5] = f->eta_ballast, v[6] = f->c_ballast_N_s_m2;
}

static void support_fields(const wr_support *s, double v[7])
{
    v[0] = s->K_pad_N_m, v[1] = s->eta_pad, v[2] = s->C_pad_N_s_m, v[3] = s->M_sleeper_kg;
    v[4] = s->K_ballast_N_m, v[5] = s->eta_ballast, v[6] = s->C_ballast_N_s_m;
}

/* Every field non-negative, the stiffnesses in use positive; the pad alone for one layer. */
static int check_layers(wr_error *err, int layers, int damping, const char *const names[7],
                        const double v[7], const char *const units[7])
{
    int rc;
    if (layers != 1 && layers != 2)
        return wr_error_set(err, WR_EINVAL, "support layers = %d: must be 1 or 2", layers);
    int nfield = layers == 2 ? 7 : 3;
    for (int i = 0; i < nfield; i++) {
        if ((rc = wr_check_nonnegative(err, names[i], v[i], units[i])))
            return rc;
    }
    if ((rc = wr_check_positive(err, names[0], v[0], units[0])))
        return rc;
    if (layers == 2 && (rc = wr_check_positive(err, names[4], v[4], units[4])))
        return rc;
    if (damping != WR_DAMPING_HYSTERETIC && damping != WR_DAMPING_CAUSAL)
        return wr_error_set(err, WR_EINVAL, "support damping = %d: must be 0 (hysteretic) or "
                            "1 (causal)", damping);
    if (damping == WR_DAMPING_CAUSAL) {
        for (int i = 1; i < nfield; i += 4)
            if (v[i] > 2.0)
                return wr_error_set(err, WR_EINVAL, "%s = %g %s: causal support damping "
                                    "takes loss factors 0..2", names[i], v[i], units[i]);
    }
    return WR_OK;
}

int wr_foundation_check(const wr_foundation *f, wr_error *err)
{
    static const char *const names[7] = {"k_pad_N_m2",     "eta_pad",     "c_pad_N_s_m2",
                                         "m_sleeper_kg_m", "k_ballast_N_m2", "eta_ballast",
                                         "c_ballast_N_s_m2"};
    static const char *const units[7] = {"N/m^2", "(loss factor)", "N s/m^2", "kg/m",
                                         "N/m^2", "(loss factor)", "N s/m^2"};
    double v[7];
    if (!f)
        return wr_error_set(err, WR_EINVAL, "foundation must not be NULL");
    foundation_fields(f, v);
    return check_layers(err, f->layers, f->damping, names, v, units);
}

int wr_support_check(const wr_support *s, wr_error *err)
{
    static const char *const names[7] = {"K_pad_N_m",     "eta_pad",     "C_pad_N_s_m",
                                         "M_sleeper_kg",  "K_ballast_N_m", "eta_ballast",
                                         "C_ballast_N_s_m"};
    static const char *const units[7] = {"N/m", "(loss factor)", "N s/m", "kg",
                                         "N/m", "(loss factor)", "N s/m"};
    double v[7];
    if (!s)
        return wr_error_set(err, WR_EINVAL, "support must not be NULL");
    support_fields(s, v);
    return check_layers(err, s->layers, s->damping, names, v, units);
}

int wr_support_from_foundation(const wr_foundation *fdn, double d_m, wr_support *sup,
                               wr_error *err)
{
    int rc;
    if ((rc = wr_foundation_check(fdn, err)) || (rc = wr_check_positive(err, "d_m", d_m, "m")))
        return rc;
    if (!sup)
        return wr_error_set(err, WR_EINVAL, "support must not be NULL");
    sup->layers = fdn->layers;
    sup->K_pad_N_m = fdn->k_pad_N_m2 * d_m;
    sup->eta_pad = fdn->eta_pad;
    sup->C_pad_N_s_m = fdn->c_pad_N_s_m2 * d_m;
    sup->M_sleeper_kg = fdn->m_sleeper_kg_m * d_m;
    sup->K_ballast_N_m = fdn->k_ballast_N_m2 * d_m;
    sup->eta_ballast = fdn->eta_ballast;
    sup->C_ballast_N_s_m = fdn->c_ballast_N_s_m2 * d_m;
    sup->damping = fdn->damping;
    return WR_OK;
}

double complex wr_track_element(double k, double eta, double c, double omega)
{
    return k * (1.0 + WR_I * eta) + WR_I * omega * c;
}

double complex wr_track_two_layer(double complex kp, double complex kb, double m, double omega)
{
    /* model.md 2.1: pad in series with (ballast spring - sleeper mass). */
    double complex kbm = kb - omega * omega * m;
    return kp * kbm / (kp + kbm);
}

/* Stiffness of a pad (k_p, eta_p, c_p) over a sleeper mass m on ballast (k_b, eta_b, c_b),
 * or of the pad alone for one layer: per metre and per sleeper alike. pad, ballast: the
 * fitted causal layers (k (a0 + sum ...) + i omega c, src/track/causal.c), or NULL for the
 * hysteretic k (1 + i eta) + i omega c. */
static double complex layered(int layers, const double v[7], const wr_causal_layer *pad,
                              const wr_causal_layer *ballast, double w)
{
    const double complex kp = pad ? v[0] * wr_causal_layer_eval(pad, w) + WR_I * w * v[2]
                                  : wr_track_element(v[0], v[1], v[2], w);
    if (layers == 1)
        return kp;
    const double complex kb = ballast ? v[4] * wr_causal_layer_eval(ballast, w) + WR_I * w * v[6]
                                      : wr_track_element(v[4], v[5], v[6], w);
    return wr_track_two_layer(kp, kb, v[3], w);
}

/* The causal layers of v (loss factors v[1], v[5]; checked 0..2 by wr_support_check and
 * wr_foundation_check): 0, or -1 if a fit fails. */
static int fit_layers(int layers, const double v[7], wr_causal_layer *pad, wr_causal_layer *ballast)
{
    if (wr_causal_layer_default(0, v[1], pad, NULL) != WR_OK) return -1;
    if (layers == 2 && wr_causal_layer_default(1, v[5], ballast, NULL) != WR_OK) return -1;
    return 0;
}

/* The layered stiffness, the causal layers fitted for this call (NaN if a fit fails, which
 * every receptance caller reports); wr_support_eval fits them once for many frequencies. */
static double complex support_stiffness(int layers, const double v[7], int damping,
                                        double f_Hz)
{
    const double w = WR_TWO_PI * f_Hz;
    if (damping != WR_DAMPING_CAUSAL) return layered(layers, v, NULL, NULL, w);
    wr_causal_layer pad, ballast;
    if (fit_layers(layers, v, &pad, &ballast)) return NAN;
    return layered(layers, v, &pad, &ballast, w);
}

void wr_support_eval_init(const wr_support *sup, wr_support_eval *se)
{
    memset(se, 0, sizeof *se);
    se->sup = *sup;
    double v[7];
    support_fields(sup, v);
    se->ok = sup->damping != WR_DAMPING_CAUSAL || !fit_layers(sup->layers, v, &se->pad, &se->ballast);
}

double complex wr_support_eval_at(const wr_support_eval *se, double f_Hz)
{
    const wr_support *s = &se->sup;
    if (s->damping != WR_DAMPING_CAUSAL) return wr_support_stiffness(s, f_Hz);
    if (!se->ok) return NAN;
    double v[7];
    support_fields(s, v);
    return layered(s->layers, v, &se->pad, &se->ballast, WR_TWO_PI * f_Hz);
}

double complex wr_foundation_stiffness(const wr_foundation *f, double f_Hz)
{
    double v[7];
    foundation_fields(f, v);
    return support_stiffness(f->layers, v, f->damping, f_Hz);
}

double complex wr_support_stiffness(const wr_support *s, double f_Hz)
{
    double v[7];
    support_fields(s, v);
    return support_stiffness(s->layers, v, s->damping, f_Hz);
}

/* ---- the rail's two waves ---- */

/* rho A = m_kg_m if given, else rho A_m2 (header). */
double wr_rail_mass_kg_m(const wr_rail *r) { return r->m_kg_m > 0.0 ? r->m_kg_m : r->rho_kg_m3 * r->A_m2; }

void wr_beam_coef_from_rail(const wr_rail *r, wr_beam_coef *bc)
{
    bc->timoshenko = r->beam == WR_BEAM_TIMOSHENKO;
    bc->EI = r->E_Pa * (1.0 + WR_I * r->eta) * r->I_m4;
    bc->kGA = r->kappa * r->G_Pa * (1.0 + WR_I * r->eta) * r->A_m2;
    bc->rhoA = wr_rail_mass_kg_m(r);
    bc->rhoI = r->rho_kg_m3 * r->I_m4;
    bc->c = r->c_N_s_m2;
}

/* The root of k^2 = q with Im k < 0; for a lossless real q > 0, Re k > 0. */
static double complex decaying_root(double complex q)
{
    double complex k = csqrt(q);
    if (cimag(k) > 0.0 || (cimag(k) == 0.0 && creal(k) < 0.0))
        k = -k;
    return k;
}

int wr_rail_waves_compute(const wr_beam_coef *bc, double omega, double complex s,
                          wr_rail_waves *w, wr_error *err)
{
    /* Timoshenko (model.md 2.3, 2.4): with D = s - rhoA omega^2 and R = rhoI omega^2,
     *   EI kGA q^2 + [EI D - kGA R] q + D (kGA - R) = 0,
     *   alpha(x) = -i / (2 EI kGA (q1 - q2)) [ (EI q1 + kGA - R) e^{-i k1|x|} / k1
     *                                        - (EI q2 + kGA - R) e^{-i k2|x|} / k2 ].
     * Euler-Bernoulli (model.md 2.5): k1^4 = -D / EI, k1 the root with Re > 0, Im < 0,
     *   k2 = -i k1, alpha(x) = -i/(2 EI (q1 - q2)) [e^{-ik1|x|}/k1 - e^{-ik2|x|}/k2].
     * The quadratic is solved without cancellation (q1 = t/a, q2 = c/t). The rail's viscous
     * damping per metre c_r enters as part of the foundation: s -> s + i omega c_r. */
    double complex D = s + WR_I * omega * bc->c - bc->rhoA * omega * omega;
    double complex q1, q2, n1, n2, den;
    if (bc->timoshenko) {
        double R = bc->rhoI * omega * omega;
        double complex a = bc->EI * bc->kGA, b = bc->EI * D - bc->kGA * R;
        double complex c = D * (bc->kGA - R);
        double complex disc = csqrt(b * b - 4.0 * a * c);
        if (creal(conj(b) * disc) < 0.0)
            disc = -disc;
        double complex t = -0.5 * (b + disc);
        q1 = t / a;
        q2 = c / t;
        n1 = bc->EI * q1 + bc->kGA - R;
        n2 = bc->EI * q2 + bc->kGA - R;
        den = 2.0 * bc->EI * bc->kGA * (q1 - q2);
        w->k[0] = decaying_root(q1);
        w->k[1] = decaying_root(q2);
    } else {
        double complex k1 = cpow(-D / bc->EI, 0.25); /* arg in (-pi/4, pi/4] */
        if (cimag(k1) > 0.0)
            k1 *= -WR_I;
        w->k[0] = k1;
        w->k[1] = -WR_I * k1;
        q1 = k1 * k1;
        q2 = -q1;
        n1 = n2 = 1.0;
        den = 2.0 * bc->EI * (q1 - q2);
    }
    w->c[0] = -WR_I * n1 / (den * w->k[0]);
    w->c[1] = WR_I * n2 / (den * w->k[1]);
    for (int j = 0; j < 2; j++) {
        if (!isfinite(creal(w->c[j])) || !isfinite(cimag(w->c[j])) || !isfinite(creal(w->k[j])) ||
            !isfinite(cimag(w->k[j])))
            return wr_error_set(err, WR_ENUMERIC,
                                "rail wavenumbers degenerate at omega = %g rad/s (s = %g%+gi "
                                "N/m^2): the receptance is not finite there",
                                omega, creal(s), cimag(s));
    }
    return WR_OK;
}

double complex wr_rail_waves_eval(const wr_rail_waves *w, double x_m)
{
    double ax = fabs(x_m);
    return w->c[0] * cexp(-WR_I * w->k[0] * ax) + w->c[1] * cexp(-WR_I * w->k[1] * ax);
}

/* ---- continuous track ---- */

void wr_track_continuous_default(wr_track_continuous *tc)
{
    wr_rail_default(&tc->rail);
    wr_foundation_default(&tc->foundation);
}

int wr_track_continuous_check(const wr_track_continuous *tc, wr_error *err)
{
    int rc;
    if (!tc)
        return wr_error_set(err, WR_EINVAL, "continuous track must not be NULL");
    if ((rc = wr_rail_check(&tc->rail, err)) || (rc = wr_foundation_check(&tc->foundation, err)))
        return rc;
    return WR_OK;
}

int wr_track_continuous_receptance(const wr_track_continuous *tc, double x_m, double f_Hz,
                                   double complex *alpha_m_N, wr_error *err)
{
    /* model.md 2.4 / 2.5 with s = s(omega) of model.md 2.1. Exact for the infinite rail. */
    int rc;
    if ((rc = wr_track_continuous_check(tc, err)) ||
        (rc = wr_check_finite(err, "x_m", x_m, "m")) ||
        (rc = wr_check_nonnegative(err, "f_Hz", f_Hz, "Hz")))
        return rc;
    if (!alpha_m_N)
        return wr_error_set(err, WR_EINVAL, "alpha_m_N must not be NULL");
    wr_beam_coef bc;
    wr_rail_waves w;
    wr_beam_coef_from_rail(&tc->rail, &bc);
    if ((rc = wr_rail_waves_compute(&bc, WR_TWO_PI * f_Hz,
                                    wr_foundation_stiffness(&tc->foundation, f_Hz), &w, err)))
        return rc;
    *alpha_m_N = wr_rail_waves_eval(&w, x_m);
    return WR_OK;
}
