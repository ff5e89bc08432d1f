/*
 * Batched RK4 kernel (wrsim/sim_batch.h): every lane must end where the scalar kernel ends.
 *
 * Tolerance. With GCC on x86-64 and no -march flags (the project's build) the batch repeats
 * the scalar kernels' operations and FMA contractions exactly: the tests assert 0 ulp (bit
 * identity) for the state, the force and every statistic, for every instruction set the CPU
 * has (AVX-512, AVX2, generic). Other compilers/flags: 1e-9 relative (the agreement of the
 * fused and the generic scalar kernels, test_core.c). Against the generic scalar loop (other
 * operation order for Hertz lanes) the tolerance is that same 1e-9 of the peak force.
 *
 * Lanes differ in load, wheel mass, step, roughness (harmonic tables, synthesised random
 * roughness, a roughness function, an interpolated non-periodic series), amplitude (with and
 * without loss of contact) and length; lane counts are odd (11, 7) so blocks are partial.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wrsim.h"
#include "sim/sim_internal.h"

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__FMA__) &&      \
    !defined(__AVX512F__)
#define EXPECT_BIT_IDENTICAL 1
#else
#define EXPECT_BIT_IDENTICAL 0
#endif
#define REL_TOL 1e-9

#define MAXL 16

typedef enum rough_kind { R_TABLE, R_RANDOM, R_FUNCTION, R_NONPERIODIC } rough_kind;

typedef struct lane_case {
    double *table;
    wr_rough_series *series;
    wr_harmonic_roughness h;
    wr_roughness_input in;
    wr_sim_params p;
    wr_contact law;
    size_t nsteps;
} lane_case;

typedef struct fixture {
    wr_tf tf;
    wr_ss *ss;
    wr_track_ops ops;
    wr_band_spectrum bs;
    lane_case c[MAXL];
    int n;
    double t_start_s; /* if > 0: lane i restarts from its equilibrium at t_start_s (1 + 0.1 i) */
} fixture;

static int setup(void **state)
{
    static fixture fx;
    memset(&fx, 0, sizeof fx);
    wr_tf_table2(&fx.tf);
    if (wr_ss_from_tf(&fx.tf, WR_SS_OBSERVABLE, &fx.ss, NULL)) return -1;
    wr_track_ops_from_ss(fx.ss, &fx.ops);
    if (wr_random_spectrum_bands("corrugated", WRSIM_DATA_DIR, NAN, 50, 5000, &fx.bs, NULL, NULL))
        return -1;
    *state = &fx;
    return 0;
}

static void free_cases(fixture *fx)
{
    for (int i = 0; i < fx->n; i++) {
        free(fx->c[i].table);
        wr_rough_series_destroy(fx->c[i].series);
    }
    memset(fx->c, 0, sizeof fx->c);
    fx->n = 0;
    fx->t_start_s = 0.0;
}

static int teardown(void **state)
{
    fixture *fx = *state;
    free_cases(fx);
    wr_ss_destroy(fx->ss);
    return 0;
}

/* Case i: load, wheel mass, step and length vary with i; linear: the linearisation of Hertz
 * about the case's load; bounce: an amplitude that loses contact. */
static void make_case(fixture *fx, int i, rough_kind rk, int linear, int bounce)
{
    lane_case *c = &fx->c[i];
    memset(c, 0, sizeof *c);
    wr_sim_params_default(&c->p);
    c->p.load_N = 25e3 * (0.6 + 0.137 * i);
    c->p.wheel_mass_kg = 600.0 * (1.0 + 0.031 * i);
    c->nsteps = 1500 + 211 * (size_t)i;
    wr_contact hz;
    assert_int_equal(wr_contact_hertz(WR_TABLE1_C_H * (1.0 + 0.013 * i), &hz, NULL), WR_OK);
    c->law = hz;
    if (linear) assert_int_equal(wr_contact_linearise(&hz, c->p.load_N, &c->law, NULL), WR_OK);
    const double A = bounce ? 160e-6 : 18e-6;
    if (rk == R_TABLE) {
        /* f = 150 + 41 i Hz, N steps per period, samples every dt/2 (as wr_harmonic_run) */
        double f = 150.0 + 41.0 * i;
        int N = 90 + 7 * i;
        c->p.dt_s = 1.0 / (f * N);
        c->table = malloc(sizeof(double) * (size_t)(2 * N));
        for (int k = 0; k < 2 * N; k++)
            c->table[k] = A * sin(M_PI * k / N) + 0.07 * A * sin(3.0 * M_PI * k / N + 0.4);
        c->in.samples_m = c->table;
        c->in.n_samples = (size_t)(2 * N);
        c->in.sample_dt_s = 0.5 * c->p.dt_s;
        c->in.periodic = 1;
    } else if (rk == R_FUNCTION) {
        c->h.amplitude_m = A;
        c->h.freq_Hz = 170.0 + 23.0 * i;
        c->h.phase_rad = 0.3 * i;
        c->in.fn = wr_roughness_harmonic;
        c->in.ctx = &c->h;
        c->p.dt_s *= 1.0 + 0.01 * i;
    } else {
        wr_synth_params sp;
        wr_synth_params_default(&sp);
        sp.seed = 17u + (uint32_t)i;
        assert_int_equal(wr_rough_synth(&fx->bs, &sp, &c->series, NULL), WR_OK);
        if (bounce)
            for (size_t k = 0; k < c->series->n; k++) c->series->r_m[k] *= 3.0;
        wr_rough_series_input(c->series, &c->in);
        c->in.t0_s = 0.0;
        c->p.dt_s = 2.0 * c->series->dt_s; /* stages on samples */
        if (rk == R_NONPERIODIC) {
            c->in.periodic = 0;
            c->p.dt_s = 0.77 * c->series->dt_s; /* interpolated */
        }
    }
    if (i >= fx->n) fx->n = i + 1;
}

static wr_sim *sim_of(fixture *fx, int i)
{
    wr_sim *s = NULL;
    wr_error err = {0};
    int rc = wr_sim_create(&fx->c[i].p, &fx->c[i].law, &fx->ops, &fx->c[i].in, &s, &err);
    if (rc) print_error("lane %d: %s\n", i, err.msg);
    assert_int_equal(rc, WR_OK);
    if (fx->t_start_s > 0.0) {
        double x[6];
        wr_sim_get_state(s, x);
        wr_sim_set_state(s, fx->t_start_s * (1.0 + 0.1 * i), x);
    }
    return s;
}

/* Distance in units in the last place between two finite doubles of the same sign. */
static double ulps(double a, double b)
{
    if (a == b) return 0.0;
    double m = fmax(fabs(a), fabs(b));
    return fabs(a - b) / (nextafter(m, INFINITY) - m);
}

typedef struct diff {
    double ulp;     /* largest, over state, force and force statistics */
    double rel;     /* largest |a - b| / scale */
    int counts_ok;  /* steps, losses of contact, separations equal */
} diff;

/* exact: bit identity expected (counts must match exactly; otherwise within 2 steps). */
static diff compare(const wr_sim *a, const wr_sim *b, int exact)
{
    diff d = {0.0, 0.0, 1};
    double xa[6], xb[6];
    wr_sim_get_state(a, xa);
    wr_sim_get_state(b, xb);
    wr_sim_stats sa, sb;
    wr_sim_get_stats(a, &sa);
    wr_sim_get_stats(b, &sb);
    wr_sim_sample ca, cb;
    wr_sim_current(a, &ca);
    wr_sim_current(b, &cb);
    double va[10] = {xa[0], xa[1], xa[2], xa[3], xa[4], xa[5],
                     ca.force_N, sa.max_force_N, sa.min_force_N, sa.t_max_force_s};
    double vb[10] = {xb[0], xb[1], xb[2], xb[3], xb[4], xb[5],
                     cb.force_N, sb.max_force_N, sb.min_force_N, sb.t_max_force_s};
    for (int k = 0; k < 10; k++) {
        d.ulp = fmax(d.ulp, ulps(va[k], vb[k]));
        /* each state component on its own scale (v_w: at least 1 mm/s), forces on the peak */
        double scale = k < 6 ? fmax(fmax(fabs(va[k]), fabs(vb[k])), k == 5 ? 1e-3 : 1e-300)
                             : k == 9 ? 1.0 : sa.max_force_N;
        d.rel = fmax(d.rel, fabs(va[k] - vb[k]) / scale);
    }
    long dl = labs((long)sa.steps_out_of_contact - (long)sb.steps_out_of_contact);
    long ds = labs((long)sa.separations - (long)sb.separations);
    d.counts_ok = sa.steps == sb.steps && wr_sim_time(a) == wr_sim_time(b) &&
                  ca.roughness_m == cb.roughness_m && dl <= (exact ? 0 : 2) &&
                  ds <= (exact ? 0 : 1);
    return d;
}

/* Bit identity is expected where the batch's FMA use is the scalar kernel's: GCC x86-64 and
 * any instance but the generic one on an FMA machine (there the scalar fused kernel runs its
 * FMA clone and the generic instance has no FMA, like the scalar default clone). */
static int exact_for(wr_simd_isa isa)
{
    return EXPECT_BIT_IDENTICAL && (isa != WR_SIMD_GENERIC || wr_simd_isa_best() == WR_SIMD_GENERIC);
}

static void assert_equal_to_scalar(const diff *d, int lane, const char *what, int exact)
{
    if (exact && d->ulp != 0.0)
        print_error("lane %d (%s): %.3g ulp from the scalar kernel\n", lane, what, d->ulp);
    if (exact) assert_true(d->ulp == 0.0);
    assert_true(d->rel <= REL_TOL);
    assert_true(d->counts_ok);
}

/* Run fx's n cases through the scalar kernel and through a batch with instruction set isa;
 * compare lane by lane. Returns the number of lanes that lost contact. */
static int batch_vs_scalar(fixture *fx, wr_simd_isa isa, const char *label)
{
    const int n = fx->n;
    wr_sim *ref[MAXL] = {0}, *bat[MAXL] = {0};
    size_t ns[MAXL];
    for (int i = 0; i < n; i++) {
        ref[i] = sim_of(fx, i);
        bat[i] = sim_of(fx, i);
        ns[i] = fx->c[i].nsteps;
        assert_int_equal(wr_sim_run(ref[i], ns[i], NULL, NULL), WR_OK);
    }
    wr_sim_batch *b = NULL;
    wr_error err = {0};
    assert_int_equal(wr_sim_batch_create_isa(bat, n, isa, &b, &err), WR_OK);
    int vec;
    assert_int_equal(wr_sim_batch_lanes(b, &vec), n);
    assert_int_equal(vec, n); /* every lane here is vectorised */
    /* in two calls: the batch continues where it stopped, like wr_sim_run */
    size_t first[MAXL];
    for (int i = 0; i < n; i++) {
        first[i] = ns[i] / 3;
        ns[i] -= first[i];
    }
    assert_int_equal(wr_sim_batch_run(b, first, NULL, NULL, NULL), WR_OK);
    assert_int_equal(wr_sim_batch_run(b, ns, NULL, NULL, NULL), WR_OK);
    int lost = 0;
    double worst = 0.0;
    for (int i = 0; i < n; i++) {
        diff d = compare(ref[i], bat[i], exact_for(isa));
        worst = fmax(worst, d.ulp);
        assert_equal_to_scalar(&d, i, label, exact_for(isa));
        wr_sim_stats st;
        wr_sim_get_stats(bat[i], &st);
        if (st.steps_out_of_contact > 0) lost++;
        wr_sim_destroy(ref[i]);
        wr_sim_destroy(bat[i]);
    }
    print_message("  %-8s %-28s %2d lanes (%d lose contact): largest difference %.3g ulp%s\n",
                  wr_simd_isa_name(isa), label, n, lost, worst,
                  exact_for(isa) || worst == 0.0 ? "" : " (no FMA vs the scalar FMA clone)");
    wr_sim_batch_destroy(b);
    return lost;
}

static void for_each_isa(fixture *fx, const char *label, int expect_lost)
{
    for (int isa = wr_simd_isa_best(); isa <= WR_SIMD_GENERIC; isa++) {
        int lost = batch_vs_scalar(fx, (wr_simd_isa)isa, label);
        if (expect_lost) assert_true(lost >= 2 && lost < fx->n);
    }
}

static void hertz_lanes_equal_the_fused_kernel_harmonic_input(void **state)
{
    fixture *fx = *state;
    for (int i = 0; i < 11; i++) make_case(fx, i, R_TABLE, 0, i % 3 == 1);
    for_each_isa(fx, "Hertz, harmonic tables", 1);
    free_cases(fx);
}

static void hertz_lanes_equal_the_fused_kernel_random_input(void **state)
{
    fixture *fx = *state;
    for (int i = 0; i < 7; i++) make_case(fx, i, R_RANDOM, 0, i % 2);
    for_each_isa(fx, "Hertz, random roughness", 1);
    free_cases(fx);
}

static void linear_lanes_equal_the_generic_loop(void **state)
{
    fixture *fx = *state;
    for (int i = 0; i < 7; i++) make_case(fx, i, i % 2 ? R_RANDOM : R_TABLE, 1, i % 3 == 0);
    for_each_isa(fx, "linearised", 0);
    free_cases(fx);
}

/* Hertz and linearised lanes mixed, interpolated and function roughness (not aligned). */
static void mixed_lanes_and_unaligned_roughness_equal_the_scalar_kernels(void **state)
{
    fixture *fx = *state;
    for (int i = 0; i < 9; i++)
        make_case(fx, i, i % 3 == 0 ? R_FUNCTION : i % 3 == 1 ? R_NONPERIODIC : R_TABLE, i % 2,
                  i % 4 == 1);
    for_each_isa(fx, "mixed, unaligned roughness", 0);
    free_cases(fx);
}

/* A run that starts at t > 0 (wr_sim_set_state): the step times t_start + n dt are rounded
 * as each lane's scalar kernel rounds them (fused in the FMA clone, not in the generic loop). */
static void lanes_started_later_equal_the_scalar_kernels(void **state)
{
    fixture *fx = *state;
    for (int i = 0; i < 8; i++)
        make_case(fx, i, i % 4 == 0 ? R_FUNCTION : i % 4 == 1 ? R_NONPERIODIC : R_TABLE, i % 2, 0);
    fx->t_start_s = 0.01234567;
    for_each_isa(fx, "started at t > 0", 0);
    free_cases(fx);
}

/* Second method: the generic scalar loop (another summation order for the Hertz deflection)
 * agrees with every batched lane to REL_TOL; linear lanes (the generic loop is their scalar
 * kernel) bit for bit. */
static void batch_agrees_with_the_generic_loop(void **state)
{
    fixture *fx = *state;
    for (int i = 0; i < 5; i++) make_case(fx, i, R_TABLE, i >= 3, i == 1);
    const int n = fx->n;
    wr_sim *gen[MAXL], *bat[MAXL];
    size_t ns[MAXL];
    for (int i = 0; i < n; i++) {
        gen[i] = sim_of(fx, i);
        wr_sim_use_generic_kernel(gen[i], 1);
        bat[i] = sim_of(fx, i);
        ns[i] = fx->c[i].nsteps;
        assert_int_equal(wr_sim_run(gen[i], ns[i], NULL, NULL), WR_OK);
    }
    wr_sim_batch *b = NULL;
    assert_int_equal(wr_sim_batch_create(bat, n, &b, NULL), WR_OK);
    assert_int_equal(wr_sim_batch_run(b, ns, NULL, NULL, NULL), WR_OK);
    for (int i = 0; i < n; i++) {
        diff d = compare(gen[i], bat[i], 0);
        print_message("  lane %d (%s): generic loop vs batch %.3g ulp, %.2e relative\n", i,
                      i >= 3 ? "linear" : "Hertz", d.ulp, d.rel);
        assert_true(d.rel <= REL_TOL);
        if (i >= 3 && EXPECT_BIT_IDENTICAL) assert_true(d.ulp == 0.0);
        wr_sim_destroy(gen[i]);
        wr_sim_destroy(bat[i]);
    }
    wr_sim_batch_destroy(b);
    free_cases(fx);
}

/* ---- observers, stopping, scalar lanes ---------------------------------------------------- */

typedef struct trace {
    double f[4000];
    double t[4000];
    size_t n, stop_at;
} trace;

static int trace_obs(void *ctx, const wr_sim_sample *s)
{
    trace *tr = ctx;
    if (tr->n < 4000) {
        tr->f[tr->n] = s->force_N;
        tr->t[tr->n] = s->t_s;
    }
    tr->n++;
    return tr->stop_at && tr->n == tr->stop_at;
}

/* Each lane's observer sees the samples the scalar observer sees; a lane that stops leaves the
 * others running; a lane the vector kernel does not cover (a power law, p = 2) and the only
 * lane of a law are run by the scalar kernel in the same call. */
static void observers_see_the_scalar_samples_and_a_stop_stops_one_lane(void **state)
{
    fixture *fx = *state;
    for (int i = 0; i < 6; i++) make_case(fx, i, R_TABLE, i == 4, i == 2);
    assert_int_equal(wr_contact_power(WR_TABLE1_C_H * 7e2, 2.0, &fx->c[5].law, NULL), WR_OK);
    const int n = fx->n;
    static trace tr_ref[6], tr_bat[6];
    wr_sim *ref[6], *bat[6];
    size_t ns[6];
    wr_sim_observer obs[6];
    void *ctx[6];
    memset(tr_ref, 0, sizeof tr_ref);
    memset(tr_bat, 0, sizeof tr_bat);
    tr_ref[3].stop_at = tr_bat[3].stop_at = 777;
    for (int i = 0; i < n; i++) {
        ref[i] = sim_of(fx, i);
        bat[i] = sim_of(fx, i);
        ns[i] = fx->c[i].nsteps;
        obs[i] = i == 1 ? NULL : trace_obs;
        ctx[i] = &tr_bat[i];
        int rc = wr_sim_run(ref[i], ns[i], obs[i], &tr_ref[i]);
        assert_int_equal(rc, i == 3 ? WR_ESTOP : WR_OK);
    }
    wr_sim_batch *b = NULL;
    /* automatic choice: the power law and the only linearised lane run scalar */
    assert_int_equal(wr_sim_batch_create(bat, n, &b, NULL), WR_OK);
    int vec, st[6];
    wr_sim_batch_lanes(b, &vec);
    assert_int_equal(vec, n - 2);
    wr_sim_batch_destroy(b);
    /* the widest instruction set, every lane it covers vectorised: the power law only scalar */
    assert_int_equal(wr_sim_batch_create_isa(bat, n, wr_simd_isa_best(), &b, NULL), WR_OK);
    wr_sim_batch_lanes(b, &vec);
    assert_int_equal(vec, n - 1);
    assert_int_equal(wr_sim_batch_run(b, ns, obs, ctx, st), WR_ESTOP);
    for (int i = 0; i < n; i++) {
        assert_int_equal(st[i], i == 3 ? WR_ESTOP : WR_OK);
        const int exact = exact_for(wr_simd_isa_best());
        diff d = compare(ref[i], bat[i], exact);
        assert_equal_to_scalar(&d, i, "observed", exact);
        assert_int_equal(tr_bat[i].n, tr_ref[i].n);
        size_t m = tr_ref[i].n < 4000 ? tr_ref[i].n : 4000;
        double worst = 0.0;
        for (size_t k = 0; k < m; k++) {
            assert_true(tr_bat[i].t[k] == tr_ref[i].t[k]);
            worst = fmax(worst, fabs(tr_bat[i].f[k] - tr_ref[i].f[k]));
        }
        if (exact) assert_true(worst == 0.0);
        assert_true(worst <= REL_TOL * fx->c[i].p.load_N * 10.0);
    }
    assert_int_equal(tr_bat[3].n, 777);
    for (int i = 0; i < n; i++) {
        wr_sim_destroy(ref[i]);
        wr_sim_destroy(bat[i]);
    }
    wr_sim_batch_destroy(b);
    free_cases(fx);
}

/* wr_sim_batch_record: the recorded forces and roughness are the scalar observer's samples,
 * for a vector lane and a scalar lane (power law p = 2); a full record stops its lane after
 * the step that did not fit (as an observer returning non-zero). */
static void record_holds_the_scalar_samples_and_a_full_record_stops_the_lane(void **state)
{
    fixture *fx = *state;
    for (int i = 0; i < 3; i++) make_case(fx, i, R_TABLE, i == 1, i == 0);
    assert_int_equal(wr_contact_power(WR_TABLE1_C_H * 7e2, 2.0, &fx->c[2].law, NULL), WR_OK);
    static trace tr[3];
    static double f[3][4000], r[3][4000];
    memset(tr, 0, sizeof tr);
    wr_sim *ref[3], *bat[3];
    size_t ns[3];
    const size_t cap[3] = {4000, 100, 4000};
    for (int i = 0; i < 3; i++) {
        ref[i] = sim_of(fx, i);
        bat[i] = sim_of(fx, i);
        ns[i] = fx->c[i].nsteps;
        if (i == 1) tr[i].stop_at = cap[1] + 1;
        wr_sim_run(ref[i], ns[i], trace_obs, &tr[i]);
    }
    wr_sim_batch *b = NULL;
    wr_error err = {0};
    assert_int_equal(wr_sim_batch_create_isa(bat, 3, wr_simd_isa_best(), &b, &err), WR_OK);
    int vec;
    wr_sim_batch_lanes(b, &vec);
    assert_int_equal(vec, 2); /* lanes 0, 1 vector, the power law scalar */
    for (int i = 0; i < 3; i++)
        assert_int_equal(wr_sim_batch_record(b, i, f[i], r[i], cap[i], &err), WR_OK);
    assert_int_equal(wr_sim_batch_record(b, 3, f[0], r[0], 1, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "lane 3"));
    int st[3];
    assert_int_equal(wr_sim_batch_run(b, ns, NULL, NULL, st), WR_ESTOP);
    for (int i = 0; i < 3; i++) {
        assert_int_equal(st[i], i == 1 ? WR_ESTOP : WR_OK);
        size_t n = wr_sim_batch_recorded(b, i);
        assert_int_equal(n, i == 1 ? cap[1] : ns[i]);
        double worst = 0.0;
        for (size_t k = 0; k < n; k++) worst = fmax(worst, fabs(f[i][k] - tr[i].f[k]));
        print_message("  lane %d: %zu samples recorded, largest force difference %.3g N\n", i, n,
                      worst);
        if (exact_for(wr_simd_isa_best())) assert_true(worst == 0.0);
        assert_true(worst <= REL_TOL * fx->c[i].p.load_N * 10.0);
        assert_true(r[i][n - 1] != 0.0 || fx->c[i].in.samples_m[0] == 0.0);
        diff d = compare(ref[i], bat[i], exact_for(wr_simd_isa_best()));
        assert_equal_to_scalar(&d, i, "recorded", exact_for(wr_simd_isa_best()));
        wr_sim_destroy(ref[i]);
        wr_sim_destroy(bat[i]);
    }
    wr_sim_batch_destroy(b);
    free_cases(fx);
}

/* Whole-sample records (wr_sim_batch_record_samples_, used by the sweep in lanes): every field
 * of every sample equals what the scalar kernel's observer sees, for Hertz, linearised and
 * scalar (power-law) lanes; a full record stops its lane. */
typedef struct sample_trace {
    wr_sim_sample s[4000];
    size_t n;
} sample_trace;

static int sample_obs(void *ctx, const wr_sim_sample *s)
{
    sample_trace *tr = ctx;
    if (tr->n < 4000) tr->s[tr->n] = *s;
    tr->n++;
    return 0;
}

static void sample_records_hold_the_observed_samples(void **state)
{
    fixture *fx = *state;
    enum { NL = 5 };
    for (int i = 0; i < NL; i++) make_case(fx, i, R_TABLE, i >= 3, i == 0);
    assert_int_equal(wr_contact_power(WR_TABLE1_C_H * 7e2, 2.0, &fx->c[4].law, NULL), WR_OK);
    static sample_trace tr[NL];
    static wr_sim_sample rec[NL][4000];
    static double f[NL][4000];
    memset(tr, 0, sizeof tr);
    wr_sim *ref[NL], *bat[NL];
    size_t ns[NL];
    for (int i = 0; i < NL; i++) {
        ref[i] = sim_of(fx, i);
        bat[i] = sim_of(fx, i);
        ns[i] = fx->c[i].nsteps < 4000 ? fx->c[i].nsteps : 4000;
        wr_sim_run(ref[i], ns[i], sample_obs, &tr[i]);
    }
    const size_t cap[NL] = {4000, 4000, 50, 4000, 4000};
    wr_sim_batch *b = NULL;
    wr_error err = {0};
    assert_int_equal(wr_sim_batch_create_isa(bat, NL, wr_simd_isa_best(), &b, &err), WR_OK);
    for (int i = 0; i < NL; i++)
        assert_int_equal(wr_sim_batch_record_samples_(b, i, rec[i], i % 2 ? f[i] : NULL, cap[i],
                                                      &err),
                         WR_OK);
    int st[NL];
    assert_int_equal(wr_sim_batch_run(b, ns, NULL, NULL, st), WR_ESTOP);
    const int exact = exact_for(wr_simd_isa_best());
    for (int i = 0; i < NL; i++) {
        size_t n = wr_sim_batch_recorded(b, i);
        assert_int_equal(st[i], i == 2 ? WR_ESTOP : WR_OK);
        assert_int_equal(n, i == 2 ? cap[2] : ns[i]);
        double worst = 0.0;
        for (size_t k = 0; k < n; k++) {
            const wr_sim_sample *a = &rec[i][k], *e = &tr[i].s[k];
            assert_true(a->t_s == e->t_s && a->roughness_m == e->roughness_m);
            worst = fmax(worst, fabs(a->force_N - e->force_N) / fx->c[i].p.load_N);
            worst = fmax(worst, fabs(a->deflection_m - e->deflection_m) / 1e-4);
            if (exact) assert_memory_equal(a, e, sizeof *a);
            if (i % 2) assert_true(f[i][k] == a->force_N);
        }
        print_message("  lane %d: %zu samples, largest relative difference %.3g\n", i, n, worst);
        assert_true(worst <= REL_TOL * 10.0);
        wr_sim_destroy(ref[i]);
        wr_sim_destroy(bat[i]);
    }
    wr_sim_batch_destroy(b);
    free_cases(fx);
}

static double complex alpha_tf(const void *ctx, double f_Hz)
{
    return wr_tf_eval(ctx, 2 * M_PI * f_Hz);
}

/* wr_random_run_many (the random study's realisations side by side in lanes) gives each run
 * exactly the result of wr_random_run on its own: periodic and non-periodic input, different
 * loads, and a run that fails (record longer than its roughness) failing alone. */
static void random_runs_side_by_side_equal_single_runs(void **state)
{
    fixture *fx = *state;
    enum { M = 5 };
    wr_contact hz;
    assert_int_equal(wr_contact_hertz(WR_TABLE1_C_H, &hz, NULL), WR_OK);
    wr_random_params p[M];
    const wr_random_params *pp[M];
    wr_rough_series *s[M];
    const wr_rough_series *cs[M];
    for (int i = 0; i < M; i++) {
        wr_random_params_default(&p[i]);
        p[i].sim.load_N = 25e3 * (1.0 + 0.31 * i);
        wr_synth_params sp;
        wr_synth_params_default(&sp);
        sp.seed = 3u + (uint32_t)i;
        assert_int_equal(wr_rough_synth(&fx->bs, &sp, &s[i], NULL), WR_OK);
        if (i == 1 || i == 3) { /* non-periodic: Welch after a fixed transient */
            s[i]->periodic = 0;
            p[i].nonperiodic_transient_s = 0.05;
            p[i].welch_segment_s = 0.1;
        }
        if (i == 3) p[i].record_s = 10.0; /* longer than the record: fails */
        pp[i] = &p[i];
        cs[i] = s[i];
    }
    static wr_random_result many[M], one[M];
    int st[M];
    wr_error err = {0};
    assert_int_equal(wr_random_run_many(pp, &hz, &fx->ops, cs, M, alpha_tf, &fx->tf, many, st,
                                        &err),
                     WR_EINVAL);
    assert_non_null(strstr(err.msg, "record_s"));
    for (int i = 0; i < M; i++) {
        int rc = wr_random_run(&p[i], &hz, &fx->ops, s[i], alpha_tf, &fx->tf, NULL, NULL, &one[i],
                               NULL);
        assert_int_equal(st[i], rc);
        assert_int_equal(rc, i == 3 ? WR_EINVAL : WR_OK);
        if (rc) continue;
        print_message("  run %d (%s, %.0f N): mean |dL| %.6f dB, loss %.4f %%, peak/W %.6f\n", i,
                      one[i].periodic ? "periodic" : "Welch", p[i].sim.load_N,
                      many[i].mean_abs_diff_dB, 100 * many[i].nl.loss_of_contact_fraction,
                      many[i].max_force_over_load);
        assert_memory_equal(&many[i], &one[i], sizeof one[i]);
        assert_true(many[i].nl.rms_dynamic_force_N > 0.0);
    }
    for (int i = 0; i < M; i++) wr_rough_series_destroy(s[i]);
}

static void batch_rejects_bad_input(void **state)
{
    fixture *fx = *state;
    for (int i = 0; i < 2; i++) make_case(fx, i, R_TABLE, 0, 0);
    wr_sim *s[3] = {sim_of(fx, 0), sim_of(fx, 1), NULL};
    wr_sim_batch *b = (wr_sim_batch *)s; /* must be reset to NULL on failure */
    wr_error err = {0};
    assert_int_equal(wr_sim_batch_create(s, 0, &b, &err), WR_EINVAL);
    assert_null(b);
    assert_non_null(strstr(err.msg, "0 simulations"));
    assert_int_equal(wr_sim_batch_create(s, 3, &b, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "lane 2"));
    s[2] = s[0];
    assert_int_equal(wr_sim_batch_create(s, 3, &b, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "same simulation"));
    if (wr_simd_isa_best() != WR_SIMD_AVX512) {
        assert_int_equal(wr_sim_batch_create_isa(s, 2, WR_SIMD_AVX512, &b, &err), WR_EINVAL);
        assert_non_null(strstr(err.msg, "avx512"));
    }
    /* zero steps: nothing moves */
    assert_int_equal(wr_sim_batch_create(s, 2, &b, &err), WR_OK);
    size_t zero[2] = {0, 0};
    double x0[6], x1[6];
    wr_sim_get_state(s[0], x0);
    assert_int_equal(wr_sim_batch_run(b, zero, NULL, NULL, NULL), WR_OK);
    wr_sim_get_state(s[0], x1);
    assert_memory_equal(x0, x1, sizeof x0);
    wr_sim_batch_destroy(b);
    wr_sim_batch_destroy(NULL);
    wr_sim_destroy(s[0]);
    wr_sim_destroy(s[1]);
    free_cases(fx);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(hertz_lanes_equal_the_fused_kernel_harmonic_input, setup, teardown),
        cmocka_unit_test_setup_teardown(hertz_lanes_equal_the_fused_kernel_random_input, setup, teardown),
        cmocka_unit_test_setup_teardown(linear_lanes_equal_the_generic_loop, setup, teardown),
        cmocka_unit_test_setup_teardown(mixed_lanes_and_unaligned_roughness_equal_the_scalar_kernels, setup, teardown),
        cmocka_unit_test_setup_teardown(lanes_started_later_equal_the_scalar_kernels, setup, teardown),
        cmocka_unit_test_setup_teardown(batch_agrees_with_the_generic_loop, setup, teardown),
        cmocka_unit_test_setup_teardown(observers_see_the_scalar_samples_and_a_stop_stops_one_lane, setup, teardown),
        cmocka_unit_test_setup_teardown(record_holds_the_scalar_samples_and_a_full_record_stops_the_lane, setup, teardown),
        cmocka_unit_test_setup_teardown(sample_records_hold_the_observed_samples, setup, teardown),
        cmocka_unit_test_setup_teardown(random_runs_side_by_side_equal_single_runs, setup, teardown),
        cmocka_unit_test_setup_teardown(batch_rejects_bad_input, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
