/*
 * Wheels moving at constant speed V over the infinite periodically supported rail (method B
 * track): the Floquet-Bloch moving-load receptance and the harmonic balance of the
 * sleeper-passing forces (wrsim/periodic.h). Hysteretic damping exact.
 *
 * Symbols (SI): d sleeper spacing (m); V speed (m/s); Omega = 2 pi V/d (rad/s); kappa
 * wavenumber (1/m), kappa_m = kappa + 2 pi m/d; w frequency (rad/s); EI = E(1 + i eta_r) I
 * (N m^2), kGA = kappa_s G(1 + i eta_r) A (N), rhoA (kg/m), rhoI (kg m), c_r (N s/m^2) as
 * wr_beam_coef_from_rail; K_s(w) support stiffness (N/m, wr_support_stiffness); D(kappa; w)
 * free-rail dynamic stiffness per wavenumber (N/m^2); U_n (m^2/N); Q_n (m/N).
 *
 * 1. Bloch wave of one wavenumber (derivation; model.md 3.2 for the lattice sum). A
 *    distributed load e^{i kappa x} at frequency w on the rail with supports K_s at x = l d
 *    excites u_kappa(x) = e^{i kappa x} p_kappa(x), p_kappa d-periodic:
 *      u_kappa(x) = e^{i kappa x}/D(kappa) - K_s u_0 S(x),
 *      S(x) = sum_l e^{i kappa l d} g(x - l d),   u_0 = u_kappa(0) = 1/(D(kappa)(1 + K_s G)),
 *      G = S(0),
 *    g the free rail's point receptance. g is the inverse Fourier transform of 1/D, so by
 *    Poisson summation S(x) = (1/d) sum_m e^{i kappa_m x}/D(kappa_m), and the Fourier
 *    coefficients of p_kappa(x) = sum_n U_n e^{i 2 pi n x/d} are, with
 *    G' = G - 1/(d D(kappa)) = (1/d) sum_{m != 0} 1/D(kappa_m),
 *      Delta = D(kappa)(1 + K_s G) = D(kappa)(1 + K_s G') + K_s/d,
 *      U_0   = (1 + K_s G')/Delta,          U_n = -K_s/(d D(kappa_n) Delta)  (n != 0).   (1)
 *    Form (1) has no difference of large terms: the free-rail poles D(kappa) = 0, which the
 *    two terms of u_kappa cancel in the textbook form, have gone analytically (Delta -> K_s/d
 *    there), and so has the free rail's rigid-body limit D -> 0 as w, kappa -> 0, where the
 *    closed-form lattice sum of discrete.c, sum_j c_j (1 - z_j^2)/(...), would cancel terms of
 *    size 1/(EI k_j^2) to leave O(d^3/EI). A pole D(kappa_n) = 0 of U_n (n != 0) is met by the
 *    same term of G' inside Delta; the product D(kappa_n) Delta stays accurate in floating
 *    point (no subtraction). What remains are the zeros of Delta, the supported track's own
 *    Bloch waves, off the real axis by the damping.
 *    Free rail (Timoshenko; N/m^2), with R = rhoI w^2 and Q = rhoA w^2 - i w c_r:
 *      D(kappa) = kGA kappa^2 (EI kappa^2 - R)/(EI kappa^2 + kGA - R) - Q,
 *    whose zeros in kappa^2 are the roots of the quadratic of wr_rail_waves_compute (s = 0);
 *    Euler-Bernoulli D = EI kappa^4 - Q. Hysteresis: for w < 0, EI, kGA and K_s are replaced
 *    by their conjugates (the structure is real); then U_n(kappa; w) = conj U_{-n}(-kappa; -w).
 *
 * 2. Lattice sum G'. Terms m in a window of 2 M + 1 around the m that makes |kappa_m| smallest
 *    are summed exactly; beyond it the asymptotic series of 1/D in s = kappa^2,
 *      Timoshenko: D = kGA s [1 - a/s + b/s^2 + O(s^-3)], a = (Q + kGA^2/EI)/kGA,
 *        b = kGA (kGA - R)/EI^2, so 1/D = [1/s + a/s^2 + (a^2 - b)/s^3]/kGA + O(s^-4),
 *      Euler-Bernoulli: 1/D = 1/(EI s^2) + Q/(EI^2 s^4) + Q^2/(EI^3 s^6) + ...,
 *    is summed with sum_{j >= 0} (x + j)^-p by Euler-Maclaurin (five terms). M is chosen per
 *    load frequency so that the window edge is >= WR_PER_ASYM times every free wavenumber
 *    scale over the kappa range (the series' ratio <= 1/WR_PER_ASYM^2 there). Measured against a
 *    brute-force Poisson sum of 4e5 terms: 1e-14 relative at 300 Hz, 1e-9 at 1500 Hz (the
 *    closed form of discrete.c differs by up to 2e-7 where its pole factors cancel).
 *
 * 3. Moving load. F e^{i omega t} delta(x - x_F - V t) = (F/2pi) int dkappa e^{i kappa (x - x_F)}
 *    e^{i (omega - kappa V) t}: component kappa is a distributed load at frequency
 *    w = omega - kappa V. Under the moving point x_R + V t the response is
 *    F e^{i omega t} sum_n Q_n e^{i n Omega t} with
 *      Q_n = e^{i 2 pi n xi_R/d} (1/2pi) int dkappa e^{i kappa (x_R - x_F)}
 *                                             U_n(kappa; omega - kappa V),                (2)
 *    xi_R = x_R mod d: the Fourier coefficients in time exactly (no sampling, no aliasing). At
 *    V -> 0, sum_n Q_n e^{i 2 pi n s/d} -> method B's alpha(x_R + s <- x_F + s; omega) (tested).
 *
 * 4. Quadrature of (2). U_0 ~ 1/((kGA - rhoA V^2) kappa^2) and U_n ~ kappa^-4 for large |kappa|.
 *    The integral runs over [-K, K], K = (2 pi/d) max(n_max + WR_PER_KAPPA_PAD,
 *    WR_PER_KAPPA_MIN) (the Bloch images that feed Q_n sit near kappa = -2 pi n/d), plus tails:
 *    at s = x_R - x_F = 0, U_0's is the free rail's int_K^inf dkappa/D(kappa; omega - kappa V)
 *    (substitution kappa = K/t, 16-point Gauss-Legendre on t in (0, 1], split where w = 0; no
 *    pole there below the shear-wave critical speed) plus the support's remainder U_0 - 1/D
 *    taken as R(K) K^4/kappa^4, and U_n's (n != 0) A/kappa^4 with A = K^4 U_n(+-K); at s != 0,
 *    U_0's A/kappa^2 with A = K^2 U_0(+-K), integrated against e^{i kappa s} exactly (Si, Ci, or
 *    the asymptotic series for K |s| large; the tail is ~ 1/(kGA K^2 s)), U_n's left. Measured
 *    by doubling K (24 -> 48 images): Q_0 changes by <= 5e-9, Q_1, Q_2 by <= 5e-7, 2e-6 of
 *    themselves (~1e-8 of Q_0; the U_n tails carry the Bloch factor 1/(1 + K_s G), periodic in
 *    kappa, which A/kappa^4 does not follow). Breakpoints at +-K and at kappa* = omega/V, where
 *    w = 0 and the hysteretic damping jumps (the integrand is discontinuous there, not
 *    singular). Adaptive vector
 *    Gauss-Kronrod (7/15): initial panels <= pi/(2d), every component (all n at x_R = x_F)
 *    gets |K15 - G7| summed over panels <= rel_tol max(|I_n|, WR_PER_FLOOR |I_0|); each round
 *    bisects every panel whose worst error/tolerance exceeds 1/(2 n_panels), which leaves at
 *    most half of every tolerance in the panels kept. Separations s = x_R - x_F != 0 reuse
 *    those panels: U is interpolated at the 15 Kronrod nodes (degree 14) and integrated
 *    against e^{i kappa s} exactly (Filon-type: the Legendre moments
 *    int_{-1}^{1} P_j(t) e^{i w t} dt = 2 i^j j_j(w), spherical Bessel functions), so far-apart
 *    wheels cost no extra evaluations of U however fast e^{i kappa s} oscillates.
 *
 * 5. Harmonic balance (linear contact). Wheel i (rigid mass M_i, alpha_W = -1/(M_i w^2)),
 *    contact spring K_i, force f_i = sum_h F_{i,h} e^{i h Omega t}, F_{i,0} = W_i,
 *    F_{i,-h} = conj F_{i,h}. The rail under wheel i has harmonic m
 *    Y_{i,m} = sum_{j,h} Qhat_ij(m - h; h) F_{j,h}, Qhat_ij(n; h) the coefficients (2) for
 *    x_R = x_i, x_F = x_j, omega = h Omega; the wheel moves Z = -alpha_W F and F = K (Z - Y), so
 *    for m = +-1..+-H:
 *      (alpha_W,i(m Omega) + 1/K_i) F_{i,m} + sum_{j, h != 0} Qhat_ij(m - h; h) F_{j,h}
 *          = -sum_j Qhat_ij(m; 0) W_j,                                              (3)
 *    a dense complex system of 2 H N unknowns (LAPACKE zgesv). Qhat(n; -h) = conj Qhat(-n; h),
 *    so only h = 0..H are integrated (on wr_get_num_threads() threads, one h each). The
 *    solution's symmetry F_{-h} = conj F_h is not imposed; its defect is reported.
 *
 * Valid range: damped supports (K_s with a loss factor or viscous part), any rail damping
 * (eta_r = 0 leaves free-rail poles on the axis, met only at isolated points); speeds well
 * below the rail's shear and bending critical speeds (the quadrature grows with V). Special
 * case: the hysteretic model is non-causal, and its jump at w = 0 makes the moving response
 * carry a term ~ 1/|x_R - x_F| at large separations (the Hilbert transform in space of the
 * moving load): far wheels are weakly but not exponentially decoupled.
 */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_sf_expint.h>
#include <lapacke.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "wrsim/periodic.h"
#include "track/track_internal.h"

#define WR_TWO_PI 6.283185307179586476925286766559
#define WR_PER_KAPPA_PAD 8       /* K = (2 pi/d)(n_max + pad): Bloch images beyond n_max */
#define WR_PER_KAPPA_MIN 24      /* ... and K >= (2 pi/d) 24 (the tail models, section 4) */
#define WR_PER_ASYM 20.0         /* lattice window edge / largest free wavenumber scale */
#define WR_PER_WINDOW_MIN 8      /* smallest lattice window half-width M */
#define WR_PER_FLOOR 1e-3        /* absolute tolerance scale, relative to |I_0| at s = 0 */
#define WR_PER_ROUNDS 60         /* adaptive rounds at most */
#define WR_PER_NODES 15          /* Kronrod nodes per panel */
#define WR_PER_TAIL_ASYM 50.0    /* K |s| above which the kappa^-2 tail uses its series */
#define WR_PER_SEP_ZERO 1e-9     /* m: separations below this are treated as 0 in the tail */

/* ---- Gauss-Kronrod 7/15 (QUADPACK qk15), nodes ascending on [-1, 1] ---- */
static const double XGK[8] = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.0};
static const double WGK[8] = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
static const double WG[4] = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

/* node k = 0..14 ascending: t_k, its Kronrod weight and its Gauss weight (0: Kronrod only) */
static void gk_node(int k, double *t, double *wk, double *wg)
{
    int i = k < 7 ? k : 14 - k; /* index into the half tables */
    *t = k < 7 ? -XGK[i] : XGK[i];
    *wk = WGK[i];
    *wg = i % 2 == 1 ? WG[i / 2] : 0.0; /* the Gauss nodes are XGK[1, 3, 5, 7] */
}

/* ---- the track at one frequency ---- */

typedef struct per_track {
    int timo;
    double complex EI, kGA; /* at w > 0 */
    double rhoA, rhoI, c;
    wr_support_eval sup; /* the support, its causal layers fitted once */
    double d;
} per_track;

/* Material and loads at signed frequency w (hysteretic conjugate for w < 0). */
typedef struct per_mat {
    int timo;
    double complex EI, kGA, Q, Ks;
    double R;
} per_mat;

static void per_mat_at(const per_track *tr, double w, per_mat *m)
{
    int neg = w < 0.0;
    m->timo = tr->timo;
    m->EI = neg ? conj(tr->EI) : tr->EI;
    m->kGA = neg ? conj(tr->kGA) : tr->kGA;
    m->R = tr->rhoI * w * w;
    m->Q = tr->rhoA * w * w - WR_I * w * tr->c;
    double complex Ks = wr_support_eval_at(&tr->sup, fabs(w) / WR_TWO_PI);
    m->Ks = neg ? conj(Ks) : Ks;
}

/* D(kappa) (section 1) as num/den and its inverse. */
static double complex per_dstiff(const per_mat *m, double k)
{
    double s = k * k;
    if (!m->timo) return m->EI * s * s - m->Q;
    double complex den = m->EI * s + m->kGA - m->R;
    return (m->kGA * s * (m->EI * s - m->R) - m->Q * den) / den;
}

static double complex per_dinv(const per_mat *m, double k)
{
    double s = k * k;
    if (!m->timo) return 1.0 / (m->EI * s * s - m->Q);
    double complex den = m->EI * s + m->kGA - m->R;
    return den / (m->kGA * s * (m->EI * s - m->R) - m->Q * den);
}

/* Coefficients of the asymptotic series of 1/D in powers of 1/s (section 2): c[i] multiplies
 * s^-p[i], s = kappa^2. */
static void per_asym(const per_mat *m, double complex c[3], int p[3])
{
    if (m->timo) {
        double complex al = (m->Q + m->kGA * m->kGA / m->EI) / m->kGA;
        double complex be = m->kGA * (m->kGA - m->R) / (m->EI * m->EI);
        c[0] = 1.0 / m->kGA;
        c[1] = al / m->kGA;
        c[2] = (al * al - be) / m->kGA;
        p[0] = 1, p[1] = 2, p[2] = 3;
    } else {
        c[0] = 1.0 / m->EI;
        c[1] = m->Q / (m->EI * m->EI);
        c[2] = m->Q * m->Q / (m->EI * m->EI * m->EI);
        p[0] = 2, p[1] = 4, p[2] = 6;
    }
}

/* Hurwitz zeta sum_{j >= 0} (x + j)^-q, x >= WR_PER_WINDOW_MIN + 1/2, q >= 2 even, by
 * Euler-Maclaurin: x^{1-q}/(q-1) + x^-q/2 + q x^{-q-1}/12 - q(q+1)(q+2) x^{-q-3}/720
 * + q(q+1)(q+2)(q+3)(q+4) x^{-q-5}/30240 (next term below 1e-9 of the sum for x >= 8.5). */
static double per_hzeta(int q, double x)
{
    double dq = (double)q, xq = pow(x, -dq), x2 = 1.0 / (x * x);
    return xq * (x / (dq - 1.0) + 0.5 + dq / (12.0 * x) -
                 dq * (dq + 1.0) * (dq + 2.0) * x2 / (720.0 * x) +
                 dq * (dq + 1.0) * (dq + 2.0) * (dq + 3.0) * (dq + 4.0) * x2 * x2 / (30240.0 * x));
}

typedef struct per_ctx {
    per_track tr;
    double V, omega; /* speed, load frequency */
    int n_max;       /* U_n for n = -n_max..n_max */
    int M;           /* lattice window half-width */
} per_ctx;

/* U_n(kappa; omega - kappa V), n = -n_max..n_max, into U[n + n_max] (eq. 1). */
static void per_eval_U(const per_ctx *p, double kappa, double complex *U)
{
    const double d = p->tr.d, q0 = WR_TWO_PI / d;
    per_mat m;
    per_mat_at(&p->tr, p->omega - kappa * p->V, &m);
    double a = kappa / q0;
    long mc = -lround(a);
    double b = a + (double)mc; /* kappa_mc = q0 b, |b| <= 1/2 */
    double complex S = 0.0;
    for (int j = -p->M; j <= p->M; j++) {
        if (mc + j == 0) continue;
        S += per_dinv(&m, q0 * (b + (double)j));
    }
    double complex c[3];
    int pw[3];
    per_asym(&m, c, pw);
    double x1 = (double)p->M + 1.0;
    for (int i = 0; i < 3; i++) {
        double T = (per_hzeta(2 * pw[i], x1 + b) + per_hzeta(2 * pw[i], x1 - b)) /
                   pow(q0, 2.0 * pw[i]);
        S += c[i] * T;
        if (labs(mc) > p->M) /* m = 0 lies in the tail: take its asymptotic term out */
            S -= c[i] * pow(kappa, -2.0 * pw[i]);
    }
    double complex Gp = S / d;
    double complex one = 1.0 + m.Ks * Gp;
    double complex Delta = per_dstiff(&m, kappa) * one + m.Ks / d;
    for (int n = -p->n_max; n <= p->n_max; n++)
        U[n + p->n_max] = n == 0 ? one / Delta
                                 : -m.Ks * per_dinv(&m, kappa + q0 * (double)n) / (d * Delta);
}

/* ---- Filon weights for e^{i kappa s} on a panel ---- */

/* Spherical Bessel j_l(x), l = 0..L (L <= 14), x >= 0: the power series for x < 1, the upward
 * recurrence j_{l+1} = (2l+1)/x j_l - j_{l-1} for x >= L (stable for l <= x), else Miller's
 * downward recurrence from l = L + 20 + x, normalised by sum_l (2l+1) j_l^2 = 1 with the sign
 * of the larger of the closed forms j_0 = sin x/x, j_1 = sin x/x^2 - cos x/x. */
static void per_sph_bessel(int L, double x, double *j)
{
    if (x < 1.0) {
        double xl = 1.0, dfac = 1.0; /* x^l, (2l+1)!! */
        for (int l = 0; l <= L; l++) {
            dfac *= 2.0 * l + 1.0;
            double term = 1.0, sum = 1.0;
            for (int k = 1; k < 12; k++) {
                term *= -0.5 * x * x / ((double)k * (2.0 * l + 2.0 * k + 1.0));
                sum += term;
            }
            j[l] = xl / dfac * sum;
            xl *= x;
        }
        return;
    }
    double j0 = sin(x) / x, j1 = sin(x) / (x * x) - cos(x) / x;
    if (x >= (double)L) {
        j[0] = j0;
        if (L >= 1) j[1] = j1;
        for (int l = 1; l < L; l++) j[l + 1] = (2.0 * l + 1.0) / x * j[l] - j[l - 1];
        return;
    }
    double f[64];
    int top = L + 20 + (int)x; /* < 64: x < L <= 14 */
    f[top + 1] = 0.0;
    f[top] = 1.0; /* grows by at most prod (2l+1)/x < 1e80 on the way down: no overflow */
    for (int l = top; l >= 1; l--) f[l - 1] = (2.0 * l + 1.0) / x * f[l] - f[l + 1];
    double sum = 0.0;
    for (int l = 0; l <= top; l++) sum += (2.0 * l + 1.0) * f[l] * f[l];
    double scale = 1.0 / sqrt(sum);
    if (fabs(j0) >= fabs(j1) ? (j0 * f[0] < 0.0) : (j1 * f[1] < 0.0)) scale = -scale;
    for (int l = 0; l <= L; l++) j[l] = scale * f[l];
}

/* Vinv[j][k]: Legendre coefficients of the Lagrange basis at the 15 Kronrod nodes
 * (L_k = sum_j Vinv[j][k] P_j). */
static int per_lagrange_legendre(double Vinv[WR_PER_NODES][WR_PER_NODES], wr_error *err)
{
    double V[WR_PER_NODES * WR_PER_NODES], B[WR_PER_NODES * WR_PER_NODES];
    lapack_int ipiv[WR_PER_NODES];
    for (int k = 0; k < WR_PER_NODES; k++) {
        double t, wk, wg;
        gk_node(k, &t, &wk, &wg);
        double p0 = 1.0, p1 = t;
        V[k * WR_PER_NODES + 0] = 1.0;
        V[k * WR_PER_NODES + 1] = t;
        for (int j = 1; j < WR_PER_NODES - 1; j++) { /* Bonnet */
            double p2 = ((2.0 * j + 1.0) * t * p1 - (double)j * p0) / (j + 1.0);
            V[k * WR_PER_NODES + j + 1] = p2;
            p0 = p1;
            p1 = p2;
        }
    }
    for (int i = 0; i < WR_PER_NODES * WR_PER_NODES; i++) B[i] = 0.0;
    for (int i = 0; i < WR_PER_NODES; i++) B[i * WR_PER_NODES + i] = 1.0;
    lapack_int info = LAPACKE_dgesv(LAPACK_ROW_MAJOR, WR_PER_NODES, WR_PER_NODES, V,
                                    WR_PER_NODES, ipiv, B, WR_PER_NODES);
    if (info != 0)
        return wr_error_set(err, WR_ENUMERIC, "periodic: Kronrod interpolation matrix singular "
                            "(info = %d)", (int)info);
    for (int j = 0; j < WR_PER_NODES; j++)
        for (int k = 0; k < WR_PER_NODES; k++) Vinv[j][k] = B[j * WR_PER_NODES + k];
    return WR_OK;
}

/* w_k = int_a^b L_k(kappa) e^{i kappa s} dkappa (L_k the Lagrange basis at the panel's nodes):
 * r e^{i c s} sum_j Vinv[j][k] 2 i^j j_j(r s), c, r the panel's centre and half-width. */
static void per_filon_weights(const double Vinv[WR_PER_NODES][WR_PER_NODES], double a, double b,
                              double s, double complex *w)
{
    double c = 0.5 * (a + b), r = 0.5 * (b - a), x = r * s, jl[WR_PER_NODES];
    per_sph_bessel(WR_PER_NODES - 1, fabs(x), jl);
    double complex mom[WR_PER_NODES], ij = 1.0;
    for (int j = 0; j < WR_PER_NODES; j++) {
        double sg = (x < 0.0 && j % 2 == 1) ? -1.0 : 1.0; /* j_l(-x) = (-1)^l j_l(x) */
        mom[j] = 2.0 * ij * sg * jl[j];
        ij *= WR_I;
    }
    double complex ph = r * cexp(WR_I * c * s);
    for (int k = 0; k < WR_PER_NODES; k++) {
        double complex acc = 0.0;
        for (int j = 0; j < WR_PER_NODES; j++) acc += Vinv[j][k] * mom[j];
        w[k] = ph * acc;
    }
}

/* int_K^inf e^{i kappa s} kappa^-2 dkappa (K > 0): 1/K for s = 0; for K|s| below
 * WR_PER_TAIL_ASYM e^{iKs}/K + i s E_1 with E_1 = -Ci(K|s|) + i sgn(s)(pi/2 - Si(K|s|)); above,
 * -(e^{iKs}/(i s K^2)) sum_k (k+1)!/(i s K)^k (integration by parts, asymptotic). */
static double complex per_tail2(double K, double s)
{
    if (fabs(s) < WR_PER_SEP_ZERO) return 1.0 / K;
    double x = K * fabs(s);
    double complex e = cexp(WR_I * K * s);
    if (x <= WR_PER_TAIL_ASYM) {
        double sg = s > 0.0 ? 1.0 : -1.0;
        double complex E1 = -gsl_sf_Ci(x) + WR_I * sg * (0.5 * M_PI - gsl_sf_Si(x));
        return e / K + WR_I * s * E1;
    }
    double complex z = 1.0 / (WR_I * s * K), term = 1.0, sum = 0.0;
    for (int k = 0; k < 30; k++) {
        sum += term;
        term *= (double)(k + 2) * z;
        if (cabs(term) < 1e-17) break;
    }
    return -e / (WR_I * s * K * K) * sum;
}

/* ---- the wavenumber integrals ---- */

/* 1/D(kappa; omega - kappa V) of the free rail (section 1). */
static double complex per_free_dinv(const per_ctx *p, double kappa)
{
    per_mat m;
    per_mat_at(&p->tr, p->omega - kappa * p->V, &m);
    return per_dinv(&m, kappa);
}

/* int over kappa beyond K on one side (side = +1: kappa > K; -1: kappa < -K) of the free
 * rail's 1/D(kappa; omega - kappa V): kappa = side K/t, dkappa = K/t^2 dt, t in (0, 1], where
 * the integrand tends to K/(t^2 (kGA - rhoA V^2) kappa^2) = const (Timoshenko; EB -> 0);
 * 16-point Gauss-Legendre on each piece, split at t* = K/|kappa*| if w = 0 lies in the tail. */
static double complex per_free_tail(const per_ctx *p, double K, int side)
{
    static const double X[8] = {0.0950125098376374, 0.2816035507792589, 0.4580167776572274,
                                0.6178762444026438, 0.7554044083550030, 0.8656312023878318,
                                0.9445750230732326, 0.9894009349916499};
    static const double Wt[8] = {0.1894506104550685, 0.1826034150449236, 0.1691565193950025,
                                 0.1495959888165767, 0.1246289712555339, 0.0951585116824928,
                                 0.0622535239386479, 0.0271524594117541};
    double edges[3] = {0.0, 1.0, 1.0};
    int np = 1;
    double ks = side * p->omega / p->V; /* kappa* on this side, as a positive distance */
    if (ks > K) edges[1] = K / ks, np = 2;
    double complex sum = 0.0;
    for (int q = 0; q < np; q++) {
        double c = 0.5 * (edges[q] + edges[q + 1]), r = 0.5 * (edges[q + 1] - edges[q]);
        for (int k = 0; k < 16; k++) {
            double t = c + r * (k < 8 ? -X[7 - k] : X[k - 8]);
            double wgt = r * Wt[k < 8 ? 7 - k : k - 8];
            sum += wgt * K / (t * t) * per_free_dinv(p, side * K / t);
        }
    }
    return sum;
}

typedef struct per_panel_set {
    long n, cap;
    double *a, *b;
    double complex *val; /* n x C: K15 integral per component */
    double *err;         /* n x C: |K15 - G7| */
    double complex *U;   /* n x 15 x C: U at the nodes (kept when separations need them) */
} per_panel_set;

static void per_panels_free(per_panel_set *ps)
{
    free(ps->a);
    free(ps->b);
    free(ps->val);
    free(ps->err);
    free(ps->U);
    memset(ps, 0, sizeof *ps);
}

static int per_panels_reserve(per_panel_set *ps, long n, int C, int keepU)
{
    if (n <= ps->cap) return WR_OK;
    long cap = ps->cap ? ps->cap : 64;
    while (cap < n) cap *= 2;
    double *a = realloc(ps->a, sizeof(double) * (size_t)cap);
    if (a) ps->a = a;
    double *b = realloc(ps->b, sizeof(double) * (size_t)cap);
    if (b) ps->b = b;
    double complex *v = realloc(ps->val, sizeof(double complex) * (size_t)(cap * C));
    if (v) ps->val = v;
    double *e = realloc(ps->err, sizeof(double) * (size_t)(cap * C));
    if (e) ps->err = e;
    double complex *u = ps->U;
    if (keepU) {
        u = realloc(ps->U, sizeof(double complex) * (size_t)(cap * WR_PER_NODES * C));
        if (u) ps->U = u;
    }
    if (!a || !b || !v || !e || (keepU && !u)) return WR_ENOMEM;
    ps->cap = cap;
    return WR_OK;
}

/* Append panel [a, b]: K15 and |K15 - G7| of every U_n, and U at its nodes if keepU. */
static int per_panel_add(const per_ctx *p, per_panel_set *ps, double a, double b, int keepU,
                         double complex *Ubuf)
{
    const int C = 2 * p->n_max + 1;
    if (per_panels_reserve(ps, ps->n + 1, C, keepU)) return WR_ENOMEM;
    long i = ps->n++;
    ps->a[i] = a;
    ps->b[i] = b;
    double complex *val = ps->val + i * C;
    double *err = ps->err + i * C;
    double complex *Ug = Ubuf + WR_PER_NODES * C; /* Gauss sum scratch */
    for (int c = 0; c < C; c++) val[c] = Ug[c] = 0.0;
    double cm = 0.5 * (a + b), r = 0.5 * (b - a);
    for (int k = 0; k < WR_PER_NODES; k++) {
        double t, wk, wg;
        gk_node(k, &t, &wk, &wg);
        double complex *Uk = keepU ? ps->U + (i * WR_PER_NODES + k) * C : Ubuf;
        per_eval_U(p, cm + r * t, Uk);
        for (int c = 0; c < C; c++) {
            val[c] += wk * Uk[c];
            if (wg != 0.0) Ug[c] += wg * Uk[c];
        }
    }
    for (int c = 0; c < C; c++) {
        val[c] *= r;
        err[c] = cabs(val[c] - r * Ug[c]);
    }
    return WR_OK;
}

typedef struct per_result {
    long n_points;
    double quad_rel_err;
} per_result;

/* Iout[is * C + n + n_max] = (1/2pi) int e^{i kappa s_is} U_n dkappa for the ns separations
 * sep[] (sep[0] must be 0), n = -n_max..n_max (eq. 2 without the phase e^{i 2 pi n xi_R/d}). */
static int per_integrals(const per_ctx *p, double rel_tol, long max_points, int ns,
                         const double *sep, double Kmax, double complex *Iout, per_result *res,
                         wr_error *err)
{
    const int C = 2 * p->n_max + 1;
    const double d = p->tr.d;
    int keepU = ns > 1, rc = WR_OK;
    per_panel_set cur = {0}, nxt = {0};
    double complex *Ubuf = malloc(sizeof(double complex) * (size_t)((WR_PER_NODES + 1) * C));
    double complex *tot = malloc(sizeof(double complex) * (size_t)C);
    double *etot = malloc(sizeof(double) * (size_t)C), *tol = malloc(sizeof(double) * (size_t)C);
    double complex *Utail = malloc(sizeof(double complex) * (size_t)(2 * C));
    if (!Ubuf || !tot || !etot || !tol || !Utail) {
        rc = wr_error_set(err, WR_ENOMEM, "periodic: out of memory");
        goto fail;
    }
    /* initial partition: breakpoints -K, kappa* = omega/V (w = 0), K; panels <= pi/(2d) */
    double bp[3] = {-Kmax, p->omega / p->V, Kmax};
    int nbp = 3;
    if (!(bp[1] > -Kmax && bp[1] < Kmax)) bp[1] = Kmax, nbp = 2;
    double w0 = 0.5 * M_PI / d;
    for (int s = 0; s + 1 < nbp; s++) {
        long np = (long)ceil((bp[s + 1] - bp[s]) / w0);
        if (np < 1) np = 1;
        for (long i = 0; i < np; i++) {
            double a = bp[s] + (bp[s + 1] - bp[s]) * (double)i / (double)np;
            double b = i + 1 == np ? bp[s + 1]
                                   : bp[s] + (bp[s + 1] - bp[s]) * (double)(i + 1) / (double)np;
            if (per_panel_add(p, &cur, a, b, keepU, Ubuf)) goto nomem;
        }
    }
    long points = cur.n * WR_PER_NODES;
    double worst = 0.0;
    for (int round = 0;; round++) {
        for (int c = 0; c < C; c++) tot[c] = 0.0, etot[c] = 0.0;
        for (long i = 0; i < cur.n; i++)
            for (int c = 0; c < C; c++) tot[c] += cur.val[i * C + c], etot[c] += cur.err[i * C + c];
        double floor_abs = WR_PER_FLOOR * cabs(tot[p->n_max]);
        int finite = isfinite(floor_abs);
        worst = 0.0;
        for (int c = 0; c < C; c++) {
            double scale = fmax(cabs(tot[c]), floor_abs);
            finite = finite && isfinite(scale) && isfinite(etot[c]);
            tol[c] = rel_tol * scale;
            if (scale > 0.0) worst = fmax(worst, etot[c] / scale);
        }
        if (!finite) {
            rc = wr_error_set(err, WR_ENUMERIC, "periodic: moving receptance not finite at "
                              "%g rad/s, V = %g m/s", p->omega, p->V);
            goto fail;
        }
        if (worst <= rel_tol) break;
        if (round >= WR_PER_ROUNDS || points > max_points) {
            rc = wr_error_set(err, WR_ECONVERGE,
                              "periodic: wavenumber quadrature at %g rad/s, V = %g m/s not "
                              "converged to rel_tol = %g within max_points = %ld (error %g; "
                              "are the supports undamped?)",
                              p->omega, p->V, rel_tol, max_points, worst);
            goto fail;
        }
        double thr = 1.0 / (2.0 * (double)cur.n);
        nxt.n = 0;
        for (long i = 0; i < cur.n; i++) {
            double bad = 0.0;
            for (int c = 0; c < C; c++)
                if (tol[c] > 0.0) bad = fmax(bad, cur.err[i * C + c] / tol[c]);
            if (bad > thr) {
                double mid = 0.5 * (cur.a[i] + cur.b[i]);
                if (per_panel_add(p, &nxt, cur.a[i], mid, keepU, Ubuf) ||
                    per_panel_add(p, &nxt, mid, cur.b[i], keepU, Ubuf))
                    goto nomem;
                points += 2 * WR_PER_NODES;
            } else { /* keep: copy */
                if (per_panels_reserve(&nxt, nxt.n + 1, C, keepU)) goto nomem;
                long j = nxt.n++;
                nxt.a[j] = cur.a[i];
                nxt.b[j] = cur.b[i];
                memcpy(nxt.val + j * C, cur.val + i * C, sizeof(double complex) * (size_t)C);
                memcpy(nxt.err + j * C, cur.err + i * C, sizeof(double) * (size_t)C);
                if (keepU)
                    memcpy(nxt.U + j * WR_PER_NODES * C, cur.U + i * WR_PER_NODES * C,
                           sizeof(double complex) * (size_t)(WR_PER_NODES * C));
            }
        }
        per_panel_set t = cur;
        cur = nxt;
        nxt = t;
    }
    /* U at +-K for the tails (section 4) */
    per_eval_U(p, Kmax, Utail);
    per_eval_U(p, -Kmax, Utail + C);
    double complex tail0 = 0.0;
    for (int side = -1; side <= 1; side += 2) {
        double complex Uk = Utail[(side > 0 ? 0 : C) + p->n_max];
        tail0 += per_free_tail(p, Kmax, side) + (Uk - per_free_dinv(p, side * Kmax)) * Kmax / 3.0;
    }
    points += 2 + 2 * 2 * 16;
    double Vinv[WR_PER_NODES][WR_PER_NODES];
    if (ns > 1 && (rc = per_lagrange_legendre(Vinv, err))) goto fail;
    for (int is = 0; is < ns; is++) {
        double complex *Is = Iout + is * C;
        double s = sep[is];
        if (is == 0) {
            for (int c = 0; c < C; c++) Is[c] = tot[c];
        } else {
            double complex w[WR_PER_NODES];
            for (int c = 0; c < C; c++) Is[c] = 0.0;
            for (long i = 0; i < cur.n; i++) {
                per_filon_weights(Vinv, cur.a[i], cur.b[i], s, w);
                for (int k = 0; k < WR_PER_NODES; k++) {
                    const double complex *Uk = cur.U + (i * WR_PER_NODES + k) * C;
                    for (int c = 0; c < C; c++) Is[c] += w[k] * Uk[c];
                }
            }
        }
        if (fabs(s) < WR_PER_SEP_ZERO) {
            Is[p->n_max] += tail0;
            for (int c = 0; c < C; c++) /* U_n ~ A/kappa^4, A = K^4 U_n(+-K) */
                if (c != p->n_max) Is[c] += (Utail[c] + Utail[C + c]) * Kmax / 3.0;
        } else {
            double complex A_p = Kmax * Kmax * Utail[p->n_max];
            double complex A_m = Kmax * Kmax * Utail[C + p->n_max];
            Is[p->n_max] += A_p * per_tail2(Kmax, s) + A_m * per_tail2(Kmax, -s);
        }
        for (int c = 0; c < C; c++) Is[c] /= WR_TWO_PI;
    }
    if (res) {
        res->n_points = points;
        res->quad_rel_err = worst;
    }
    goto done;
nomem:
    rc = wr_error_set(err, WR_ENOMEM, "periodic: out of memory (%ld panels)", cur.n + nxt.n);
fail:
done:
    per_panels_free(&cur);
    per_panels_free(&nxt);
    free(Ubuf);
    free(tot);
    free(etot);
    free(tol);
    free(Utail);
    return rc;
}

/* Context for load frequency omega: window M from the largest |w| on [-K, K] (section 2). */
static void per_ctx_init(per_ctx *p, const wr_track_discrete *td, double V, double omega,
                         int n_max, double Kmax)
{
    wr_beam_coef bc;
    wr_beam_coef_from_rail(&td->rail, &bc);
    p->tr.timo = bc.timoshenko;
    p->tr.EI = bc.EI;
    p->tr.kGA = bc.kGA;
    p->tr.rhoA = bc.rhoA;
    p->tr.rhoI = bc.rhoI;
    p->tr.c = bc.c;
    wr_support_eval_init(&td->support, &p->tr.sup);
    p->tr.d = td->d_m;
    p->V = V;
    p->omega = omega;
    p->n_max = n_max;
    double wmax = fabs(omega) + Kmax * V, EI = cabs(bc.EI);
    double Qmax = bc.rhoA * wmax * wmax + wmax * bc.c;
    double kscale = pow(Qmax / EI, 0.25); /* bending */
    if (bc.timoshenko) {
        double kGA = cabs(bc.kGA);
        kscale = fmax(kscale, sqrt(kGA / EI));             /* shear / bending transition */
        kscale = fmax(kscale, sqrt(Qmax / kGA));           /* shear wave */
        kscale = fmax(kscale, wmax * sqrt(bc.rhoI / EI));  /* rotary inertia */
    }
    double q0 = WR_TWO_PI / td->d_m;
    int M = (int)ceil(WR_PER_ASYM * kscale / q0 - 0.5);
    p->M = M < WR_PER_WINDOW_MIN ? WR_PER_WINDOW_MIN : M;
}

/* The numerical wavenumber range K (section 4). */
static double per_kappa_max(double d, int n_max)
{
    int m = n_max + WR_PER_KAPPA_PAD;
    return WR_TWO_PI / d * (double)(m > WR_PER_KAPPA_MIN ? m : WR_PER_KAPPA_MIN);
}

/* ---- public ---- */

void wr_periodic_params_default(wr_periodic_params *p)
{
    p->n_harmonics = 8;
    p->rel_tol = 1e-6;
    p->max_points = 1 << 18;
}

int wr_periodic_params_check(const wr_periodic_params *p, wr_error *err)
{
    if (!p) return wr_error_set(err, WR_EINVAL, "periodic params must not be NULL");
    if (p->n_harmonics < 1 || p->n_harmonics > WR_PERIODIC_MAX_HARMONICS)
        return wr_error_set(err, WR_EINVAL, "n_harmonics = %d (harmonics of V/d): must be 1..%d",
                            p->n_harmonics, WR_PERIODIC_MAX_HARMONICS);
    if (!(isfinite(p->rel_tol) && p->rel_tol > 0.0 && p->rel_tol <= 1e-2))
        return wr_error_set(err, WR_EINVAL, "rel_tol = %g (relative): must be in (0, 1e-2]",
                            p->rel_tol);
    if (p->max_points < 4096)
        return wr_error_set(err, WR_EINVAL, "max_points = %d (quadrature points): must be >= 4096",
                            p->max_points);
    return WR_OK;
}

static int per_check_track_speed(const wr_track_discrete *td, double V, wr_error *err)
{
    int rc;
    if ((rc = wr_track_discrete_check(td, err))) return rc;
    return wr_check_positive(err, "speed_m_s", V, "m/s");
}

int wr_periodic_receptance(const wr_track_discrete *td, double speed_m_s, double x_force_m,
                           double x_resp_m, double f_Hz, int n_max, const wr_periodic_params *p,
                           double complex *Q_m_N, wr_error *err)
{
    int rc;
    wr_periodic_params def;
    if (!p) {
        wr_periodic_params_default(&def);
        p = &def;
    }
    if ((rc = per_check_track_speed(td, speed_m_s, err)) ||
        (rc = wr_periodic_params_check(p, err)) ||
        (rc = wr_check_finite(err, "x_force_m", x_force_m, "m")) ||
        (rc = wr_check_finite(err, "x_resp_m", x_resp_m, "m")) ||
        (rc = wr_check_finite(err, "f_Hz", f_Hz, "Hz")))
        return rc;
    if (n_max < 0 || n_max > 2 * WR_PERIODIC_MAX_HARMONICS)
        return wr_error_set(err, WR_EINVAL, "n_max = %d (harmonics of V/d): must be 0..%d", n_max,
                            2 * WR_PERIODIC_MAX_HARMONICS);
    if (!Q_m_N) return wr_error_set(err, WR_EINVAL, "Q_m_N must not be NULL");
    const double d = td->d_m, Kmax = per_kappa_max(d, n_max);
    double sep[2] = {0.0, x_resp_m - x_force_m};
    int ns = sep[1] == 0.0 ? 1 : 2, C = 2 * n_max + 1;
    double complex *Iv = malloc(sizeof(double complex) * (size_t)(ns * C));
    if (!Iv) return wr_error_set(err, WR_ENOMEM, "periodic: out of memory");
    per_ctx ctx;
    per_ctx_init(&ctx, td, speed_m_s, WR_TWO_PI * f_Hz, n_max, Kmax);
    rc = per_integrals(&ctx, p->rel_tol, p->max_points, ns, sep, Kmax, Iv, NULL, err);
    if (rc == WR_OK) {
        double xi = x_resp_m - d * floor(x_resp_m / d);
        for (int n = -n_max; n <= n_max; n++)
            Q_m_N[n + n_max] = cexp(WR_I * WR_TWO_PI * n * xi / d) * Iv[(ns - 1) * C + n + n_max];
    }
    free(Iv);
    return rc;
}

static int per_check_wheels(int N, const double *x0, const double *M, const double *W,
                            const double *K, wr_error *err)
{
    int rc;
    char name[48];
    if (N < 1 || N > WR_PERIODIC_MAX_WHEELS)
        return wr_error_set(err, WR_EINVAL, "n_wheels = %d: must be 1..%d", N,
                            WR_PERIODIC_MAX_WHEELS);
    if (!x0 || !M || !W || !K)
        return wr_error_set(err, WR_EINVAL,
                            "x0_m, mass_kg, load_N and K_contact_N_m must not be NULL");
    for (int i = 0; i < N; i++) {
        snprintf(name, sizeof name, "x0_m[%d]", i);
        if ((rc = wr_check_finite(err, name, x0[i], "m"))) return rc;
        snprintf(name, sizeof name, "mass_kg[%d]", i);
        if ((rc = wr_check_positive(err, name, M[i], "kg"))) return rc;
        snprintf(name, sizeof name, "load_N[%d]", i);
        if ((rc = wr_check_positive(err, name, W[i], "N"))) return rc;
        snprintf(name, sizeof name, "K_contact_N_m[%d]", i);
        if ((rc = wr_check_positive(err, name, K[i], "N/m"))) return rc;
    }
    return WR_OK;
}

/* Assemble and solve the balance (3). Qh[h][is * C + n + 2H] for h = 0..H are the integrals
 * I of per_integrals (n = -2H..2H), sidx[i * N + j] the separation of x_i - x_j. */
static int per_balance(int N, int H, const double *x0, const double *Mw, const double *W,
                       const double *K, double d, double V, double complex *const *Qh,
                       const int *sidx, double complex *F, double *defect, wr_error *err)
{
    const int C = 4 * H + 1, nu = 2 * H * N;
    const double Omega = WR_TWO_PI * V / d;
    int rc = WR_OK;
    double complex *A = calloc((size_t)nu * (size_t)nu, sizeof(double complex));
    double complex *rhs = malloc(sizeof(double complex) * (size_t)nu);
    double complex *ph = malloc(sizeof(double complex) * (size_t)(N * C));
    lapack_int *ipiv = malloc(sizeof(lapack_int) * (size_t)nu);
    if (!A || !rhs || !ph || !ipiv) {
        rc = wr_error_set(err, WR_ENOMEM, "periodic: out of memory (balance of %d unknowns)", nu);
        goto done;
    }
    for (int i = 0; i < N; i++) { /* e^{i 2 pi n xi_i/d} */
        double xi = x0[i] - d * floor(x0[i] / d);
        for (int n = -2 * H; n <= 2 * H; n++)
            ph[i * C + n + 2 * H] = cexp(WR_I * WR_TWO_PI * n * xi / d);
    }
#define PER_IDX(i, h) ((i) * 2 * H + ((h) > 0 ? (h) - 1 : H - (h) - 1))
    /* Qhat_ij(n; h), h = -H..H, |n| <= 2H */
#define PER_Q(i, j, n, h)                                                                          \
    ((h) >= 0 ? ph[(i) * C + (n) + 2 * H] * Qh[(h)][sidx[(i) * N + (j)] * C + (n) + 2 * H]         \
              : conj(ph[(i) * C - (n) + 2 * H] * Qh[-(h)][sidx[(i) * N + (j)] * C - (n) + 2 * H]))
    for (int i = 0; i < N; i++) {
        for (int m = -H; m <= H; m++) {
            if (m == 0) continue;
            int r = PER_IDX(i, m);
            double wm = Omega * m;
            double complex b = 0.0;
            for (int j = 0; j < N; j++) {
                b -= PER_Q(i, j, m, 0) * W[j];
                for (int h = -H; h <= H; h++) {
                    if (h == 0) continue;
                    A[(size_t)r * (size_t)nu + (size_t)PER_IDX(j, h)] += PER_Q(i, j, m - h, h);
                }
            }
            A[(size_t)r * (size_t)nu + (size_t)r] += -1.0 / (Mw[i] * wm * wm) + 1.0 / K[i];
            rhs[r] = b;
        }
    }
    lapack_int info = LAPACKE_zgesv(LAPACK_ROW_MAJOR, nu, 1, A, nu, ipiv, rhs, 1);
    if (info != 0) {
        rc = wr_error_set(err, WR_ENUMERIC, "periodic: harmonic balance singular (zgesv info = %d)",
                          (int)info);
        goto done;
    }
    double fmax_ = 0.0, dmax = 0.0;
    for (int i = 0; i < N; i++) {
        F[i * (H + 1)] = W[i];
        for (int h = 1; h <= H; h++) {
            double complex Fp = rhs[PER_IDX(i, h)], Fm = rhs[PER_IDX(i, -h)];
            F[i * (H + 1) + h] = 0.5 * (Fp + conj(Fm));
            fmax_ = fmax(fmax_, cabs(Fp));
            dmax = fmax(dmax, cabs(Fm - conj(Fp)));
        }
    }
    *defect = fmax_ > 0.0 ? dmax / fmax_ : 0.0;
#undef PER_Q
#undef PER_IDX
done:
    free(A);
    free(rhs);
    free(ph);
    free(ipiv);
    return rc;
}

int wr_periodic_sleeper_passing(const wr_track_discrete *td, int n_wheels, const double *x0_m,
                                const double *mass_kg, const double *load_N,
                                const double *K_contact_N_m, double speed_m_s,
                                const wr_periodic_params *p, double complex *F_N,
                                wr_periodic_stats *stats, wr_error *err)
{
    int rc;
    wr_periodic_params def;
    if (!p) {
        wr_periodic_params_default(&def);
        p = &def;
    }
    if ((rc = per_check_track_speed(td, speed_m_s, err)) ||
        (rc = wr_periodic_params_check(p, err)) ||
        (rc = per_check_wheels(n_wheels, x0_m, mass_kg, load_N, K_contact_N_m, err)))
        return rc;
    if (!F_N) return wr_error_set(err, WR_EINVAL, "F_N must not be NULL");
    const int N = n_wheels, H = p->n_harmonics, C = 4 * H + 1;
    const double d = td->d_m, V = speed_m_s, Omega = WR_TWO_PI * V / d;
    const double Kmax = per_kappa_max(d, 2 * H);
    /* distinct separations x_i - x_j, sep[0] = 0 */
    double sep[WR_PERIODIC_MAX_WHEELS * WR_PERIODIC_MAX_WHEELS];
    int sidx[WR_PERIODIC_MAX_WHEELS * WR_PERIODIC_MAX_WHEELS], ns = 1;
    sep[0] = 0.0;
    for (int i = 0; i < N; i++) {
        for (int j = 0; j < N; j++) {
            double s = x0_m[i] - x0_m[j];
            int k = 0;
            while (k < ns && sep[k] != s) k++;
            if (k == ns) sep[ns++] = s;
            sidx[i * N + j] = k;
        }
    }
    double complex *Qbuf = malloc(sizeof(double complex) * (size_t)((H + 1) * ns * C));
    double complex *Qh[WR_PERIODIC_MAX_HARMONICS + 1];
    int hrc[WR_PERIODIC_MAX_HARMONICS + 1];
    wr_error herr[WR_PERIODIC_MAX_HARMONICS + 1];
    per_result hres[WR_PERIODIC_MAX_HARMONICS + 1];
    if (!Qbuf) return wr_error_set(err, WR_ENOMEM, "periodic: out of memory");
    for (int h = 0; h <= H; h++) Qh[h] = Qbuf + (size_t)h * (size_t)(ns * C);
    int nthreads = wr_get_num_threads();
#ifdef _OPENMP
    if (omp_in_parallel()) nthreads = 1; /* called from the caller's own parallel region */
#else
    (void)nthreads;
#endif
#pragma omp parallel for schedule(dynamic, 1) num_threads(nthreads)
    for (int h = 0; h <= H; h++) {
        per_ctx ctx;
        per_ctx_init(&ctx, td, V, Omega * h, 2 * H, Kmax);
        herr[h].status = 0;
        herr[h].msg[0] = '\0';
        hrc[h] = per_integrals(&ctx, p->rel_tol, p->max_points, ns, sep, Kmax, Qh[h], &hres[h],
                               &herr[h]);
    }
    for (int h = 0; h <= H; h++) {
        if (hrc[h]) {
            rc = wr_error_set(err, hrc[h], "harmonic %d (%g Hz): %s", h, h * V / d, herr[h].msg);
            goto done;
        }
    }
    double defect = 0.0;
    if ((rc = per_balance(N, H, x0_m, mass_kg, load_N, K_contact_N_m, d, V, Qh, sidx, F_N,
                          &defect, err)))
        goto done;
    if (stats) {
        stats->n_points = 0;
        stats->quad_rel_err = 0.0;
        for (int h = 0; h <= H; h++) {
            stats->n_points += hres[h].n_points;
            stats->quad_rel_err = fmax(stats->quad_rel_err, hres[h].quad_rel_err);
        }
        stats->kappa_max_rad_m = Kmax;
        stats->symmetry_defect = defect;
    }
done:
    free(Qbuf);
    return rc;
}

double wr_periodic_amplitude_N(const double complex *F_N, int n_harmonics, int wheel, int h)
{
    if (!F_N || n_harmonics < 1 || n_harmonics > WR_PERIODIC_MAX_HARMONICS || wheel < 0 ||
        wheel >= WR_PERIODIC_MAX_WHEELS || h < 0 || h > n_harmonics)
        return NAN;
    double complex F = F_N[wheel * (n_harmonics + 1) + h];
    return h == 0 ? cabs(F) : 2.0 * cabs(F);
}
