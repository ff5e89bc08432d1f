/*
 * The harmonic sweep (TM 852 section 3, Fig. 5) with its runs in SIMD lanes.
 *
 * Each row of the sweep is two harmonic runs (wr_harmonic_run: RK4 of TM 852 eq. (7) from
 * static equilibrium under r(t) = R sin(2 pi f t) until periodic steady state), one with the
 * non-linear law and one with its linearisation, and eq. (1) F = -R/(alpha_W + alpha_C +
 * alpha_R) for comparison. A run's length is not known in advance: after every period of N
 * steps (N = T/dt, its own per row) its steady-state test decides whether it goes on.
 *
 * Driver: one OpenMP parallel region for the whole sweep. Each thread owns a group of up to
 * L lanes (L = lanes_per_thread, fewer when there are fewer runs per thread) and keeps them
 * full: a lane whose run is over is refilled with the next run from a shared atomic counter
 * (runs ordered by N, longest periods first, so the long runs start early and lanes that run
 * together have similar N). The group's simulations advance together in one wr_sim_batch on
 * the owning thread (rebuilt when the group changes, i.e. once per finished run); each call
 * advances every lane by min(S, steps left in its period), S chosen among the lanes' steps
 * left to make the most of the lanes per call (a lane at its period end is idle for the rest
 * of the call; each call costs a fixed overhead per lane). At its period end a lane runs the
 * steady-state test (wr_harmonic_period_done_).
 *
 * Results: a simulation does not depend on how its steps are split into calls, and a lane of
 * wr_sim_batch ends exactly as wr_sim_run() would leave it (sim_batch.h), so every row is bit
 * for bit the row of one-at-a-time runs (tests/test_harmonic_lanes.c checks it row by row),
 * whatever the thread count, lane count or order of completion.
 */
#include "study/harmonic_internal.h"

#include <complex.h>
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "sim/sim_internal.h"

/* Fixed cost of one batch call per lane, in lane-steps (gather, scatter, block set-up). */
#define CALL_COST_STEPS 16
#define MAX_LANES 64

typedef struct sweep_run {
    int row, linear; /* which run of which row */
    /* wr_harmonic_run_many: this run's own inputs and result (p NULL: a sweep row's run) */
    const wr_harmonic_params *p;
    const wr_contact *law;
    const wr_track_ops *track;
    wr_harmonic_result *res;
    wr_harmonic_state h;
    int status;
    wr_error err;
} sweep_run;

typedef struct sweep_job {
    const wr_harmonic_params *base;
    const wr_contact *nl, *lin;
    const wr_track_ops *track;
    wr_sweep_row *rows;
    sweep_run *run; /* in the order they are handed out */
    int nrun;
    int next; /* next run to hand out (atomic) */
} sweep_job;

/* Steps per period of row i (as wr_harmonic_begin_ computes it). */
static int row_steps(const wr_harmonic_params *base, double f_Hz)
{
    double T = 1.0 / f_Hz;
    double n = ceil(T / base->sim.dt_s - 1e-9);
    if (!(n < 1e8)) n = 1e8; /* rejected by the run's own check */
    int N = (int)n;
    return N < base->min_steps_per_period ? base->min_steps_per_period : N;
}

/* Hand out the next run and begin it; NULL when none are left. A run that cannot begin is
 * over at once (its status set). */
static sweep_run *claim(sweep_job *J, wr_harmonic_buf *buf)
{
    for (;;) {
        int k;
#pragma omp atomic capture
        k = J->next++;
        if (k >= J->nrun) return NULL;
        sweep_run *r = &J->run[k];
        if (r->p) { /* wr_harmonic_run_many */
            r->status = wr_harmonic_begin_(&r->h, r->p, r->law, r->track, r->res, buf, &r->err);
            if (!r->status) return r;
            continue;
        }
        wr_sweep_row *row = &J->rows[r->row];
        wr_harmonic_params hp = *J->base;
        hp.freq_Hz = row->f_Hz;
        hp.amplitude_m = row->amplitude_m;
        r->status = wr_harmonic_begin_(&r->h, &hp, r->linear ? J->lin : J->nl, J->track,
                                       r->linear ? &row->lin : &row->nl, buf, &r->err);
        if (!r->status) return r;
    }
}

static void finish(sweep_job *J, sweep_run *r, int rc)
{
    if (r->p) { /* wr_harmonic_run_many */
        r->status = wr_harmonic_finish_(&r->h, rc, r->res, NULL, NULL, &r->err);
        return;
    }
    wr_sweep_row *row = &J->rows[r->row];
    r->status = wr_harmonic_finish_(&r->h, rc, r->linear ? &row->lin : &row->nl, NULL, NULL,
                                    &r->err);
}

/* The call length: the S among the lanes' steps left that maximises the useful lane-steps
 * per lane-step spent, sum_i min(left_i, S) / (n (S + CALL_COST_STEPS)). */
static size_t call_length(const size_t *left, int n)
{
    size_t best = left[0];
    double best_eff = -1.0;
    for (int c = 0; c < n; c++) {
        size_t S = left[c];
        double useful = 0.0;
        for (int i = 0; i < n; i++) useful += (double)(left[i] < S ? left[i] : S);
        double eff = useful / ((double)S + CALL_COST_STEPS);
        if (eff > best_eff || (eff == best_eff && S < best)) {
            best_eff = eff;
            best = S;
        }
    }
    return best;
}

/* One thread's lanes until no run is left. */
static void lane_group(sweep_job *J, int L)
{
    sweep_run *lane[MAX_LANES];
    wr_sim *sim[MAX_LANES];
    size_t left[MAX_LANES], ns[MAX_LANES];
    wr_sim_observer obs[MAX_LANES];
    void *octx[MAX_LANES];
    int st[MAX_LANES];
    /* ring storage per lane, lent to the runs the lane takes in turn (the first, longest
     * periods first, sets its size) */
    wr_harmonic_buf buf[MAX_LANES];
    memset(buf, 0, sizeof buf);
    int bufof[MAX_LANES]; /* lane i's run uses buf[bufof[i]] */
    int freebuf[MAX_LANES], nfree = L;
    for (int i = 0; i < L; i++) freebuf[i] = L - 1 - i;
    int n = 0, changed = 1;
    wr_sim_batch *b = NULL;
    for (;;) {
        while (n < L) {
            int bi = freebuf[nfree - 1];
            sweep_run *r = claim(J, &buf[bi]);
            if (!r) break;
            nfree--;
            bufof[n] = bi;
            lane[n] = r;
            left[n] = (size_t)r->h.N;
            n++;
            changed = 1;
        }
        if (n == 0) break;
        if (changed) {
            wr_sim_batch_destroy(b);
            b = NULL;
            for (int i = 0; i < n; i++) {
                sim[i] = lane[i]->h.sim;
                obs[i] = wr_harmonic_ring_obs_;
                octx[i] = &lane[i]->h.rg;
            }
            /* without a batch (out of memory) the lanes run one by one below */
            if (n > 1 && wr_sim_batch_create(sim, n, &b, NULL)) b = NULL;
            changed = 0;
        }
        const size_t S = call_length(left, n);
        for (int i = 0; i < n; i++) ns[i] = left[i] < S ? left[i] : S;
        if (b) {
            /* the lanes write their samples straight into their rings (no observer call) */
            for (int i = 0; i < n; i++) {
                wr_hring *rg = &lane[i]->h.rg;
                wr_sim_batch_record_samples_(b, i, rg->s + rg->head, rg->f2 + rg->head, ns[i],
                                             NULL);
            }
            wr_sim_batch_run_on_(b, 1, ns, NULL, NULL, st);
            for (int i = 0; i < n; i++)
                wr_harmonic_ring_advance_(&lane[i]->h.rg, wr_sim_batch_recorded(b, i));
        } else {
            for (int i = 0; i < n; i++) st[i] = wr_sim_run(sim[i], ns[i], obs[i], octx[i]);
        }
        int m = 0;
        for (int i = 0; i < n; i++) {
            sweep_run *r = lane[i];
            int over = 0;
            if (st[i]) {
                finish(J, r, st[i]);
                over = 1;
            } else if ((left[i] -= ns[i]) == 0) {
                if (wr_harmonic_period_done_(&r->h)) {
                    finish(J, r, WR_OK);
                    over = 1;
                } else {
                    left[i] = (size_t)r->h.N;
                }
            }
            if (over) {
                freebuf[nfree++] = bufof[i];
                changed = 1;
                continue;
            }
            lane[m] = r;
            left[m] = left[i];
            bufof[m] = bufof[i];
            m++;
        }
        n = m;
    }
    wr_sim_batch_destroy(b);
    for (int i = 0; i < L; i++) wr_harmonic_buf_free_(&buf[i]);
}

/* Longest periods first; ties in row order, the non-linear run first. */
static int run_cmp(const void *pa, const void *pb)
{
    const sweep_run *a = pa, *b = pb;
    if (a->h.N != b->h.N) return a->h.N > b->h.N ? -1 : 1;
    if (a->row != b->row) return a->row < b->row ? -1 : 1;
    return a->linear - b->linear;
}

int wr_harmonic_sweep_lanes_(const wr_harmonic_params *base, const double *f_Hz, int nf,
                             double amp_scale, const wr_contact *nl, const wr_contact *lin,
                             const wr_track_ops *track, wr_receptance_fn alpha_R, const void *ctx,
                             wr_sweep_row *rows, int lanes_per_thread, wr_error *err)
{
    if (nf <= 0) return WR_OK;
    double *amp = malloc(sizeof(double) * (size_t)nf);
    if (!amp) return wr_error_set(err, WR_ENOMEM, "out of memory for a sweep of %d rows", nf);
    for (int i = 0; i < nf; i++) amp[i] = wr_fig4_amplitude_m(f_Hz[i], amp_scale);
    int rc = wr_harmonic_sweep_rows_(base, f_Hz, amp, nf, nl, lin, track, alpha_R, ctx, rows,
                                     lanes_per_thread, err);
    free(amp);
    return rc;
}

int wr_harmonic_sweep_rows_(const wr_harmonic_params *base, const double *f_Hz,
                            const double *amplitude_m, int nf, const wr_contact *nl,
                            const wr_contact *lin, const wr_track_ops *track,
                            wr_receptance_fn alpha_R, const void *ctx, wr_sweep_row *rows,
                            int lanes_per_thread, wr_error *err)
{
    if (nf <= 0) return WR_OK;
    const double K_t = wr_contact_linear_stiffness(lin);
    sweep_run *run = calloc(2 * (size_t)nf, sizeof *run);
    if (!run) return wr_error_set(err, WR_ENOMEM, "out of memory for a sweep of %d rows", nf);
    for (int i = 0; i < nf; i++) {
        memset(&rows[i], 0, sizeof rows[i]);
        rows[i].f_Hz = f_Hz[i];
        rows[i].amplitude_m = amplitude_m[i];
        for (int k = 0; k < 2; k++) {
            sweep_run *r = &run[2 * i + k];
            r->row = i;
            r->linear = k;
            r->h.N = row_steps(base, f_Hz[i]); /* sort key; begin sets it again */
        }
    }
    qsort(run, 2 * (size_t)nf, sizeof *run, run_cmp);
    sweep_job J = {base, nl, lin, track, rows, run, 2 * nf, 0};
    int L = lanes_per_thread < 1 ? 1 : lanes_per_thread > MAX_LANES ? MAX_LANES : lanes_per_thread;
    int nth = wr_get_num_threads();
    if (nth > 2 * nf) nth = 2 * nf;
#pragma omp parallel num_threads(nth)
    {
        /* enough lanes per thread to share the runs out, at most L */
        const int team = omp_get_num_threads();
        int per = (2 * nf + team - 1) / team;
        lane_group(&J, per < L ? per : L);
    }
    /* Per row, as one-at-a-time runs report it: the non-linear run's failure (then no linear
     * run and no eq. 1), else the linear run's, else eq. (1)'s; err: the first failing row's. */
    const sweep_run **by_row = malloc(2 * (size_t)nf * sizeof *by_row);
    if (!by_row) {
        free(run);
        return wr_error_set(err, WR_ENOMEM, "out of memory for a sweep of %d rows", nf);
    }
    for (int k = 0; k < 2 * nf; k++) by_row[2 * run[k].row + run[k].linear] = &run[k];
    int first_bad = -1;
    for (int i = 0; i < nf; i++) {
        wr_sweep_row *r = &rows[i];
        const sweep_run *a = by_row[2 * i], *b = by_row[2 * i + 1];
        wr_error e = {0};
        int s = a->status;
        if (s) {
            e = a->err;
            memset(&r->lin, 0, sizeof r->lin);
        } else if ((s = b->status)) {
            e = b->err;
        } else {
            wr_eq1 q;
            s = wr_eq1_eval(f_Hz[i], base->sim.wheel_mass_kg, K_t, alpha_R(ctx, f_Hz[i]), &q, &e);
            if (!s) {
                r->max_force_eq1_N = cabs(q.F_over_R) * r->amplitude_m;
                r->deflection_ratio_eq1 = cabs(q.U_over_R);
            }
        }
        r->status = s;
        if (s && first_bad < 0) {
            first_bad = i;
            if (err) *err = e;
        }
    }
    free(by_row);
    free(run);
    return first_bad < 0 ? WR_OK : rows[first_bad].status;
}

/* Steps per period of the run p (as wr_harmonic_begin_ computes it). */
static int run_steps(const wr_harmonic_params *p)
{
    return p->freq_Hz > 0 ? row_steps(p, p->freq_Hz) : p->min_steps_per_period;
}

/* Longest periods first; ties in input order. */
static int many_cmp(const void *pa, const void *pb)
{
    const sweep_run *a = pa, *b = pb;
    if (a->h.N != b->h.N) return a->h.N > b->h.N ? -1 : 1;
    return a->row < b->row ? -1 : a->row > b->row;
}

/*
 * wr_harmonic_run_many: n independent harmonic runs (TM 852 eq. (7) under R sin(2 pi f t) to
 * periodic steady state, as wr_harmonic_run), run i with its own parameters p[i] (frequency,
 * amplitude, load, time step, tolerances, ...), law[i] and track[i], advanced side by side in
 * SIMD lanes by the sweep's lane driver above (up to lanes_per_thread lanes per thread, runs
 * ordered by steps per period, each lane refilled as its run ends). Each res[i]/status[i]/
 * err[i] is exactly wr_harmonic_run(p[i], law[i], track[i], &res[i], NULL, NULL, &err[i])'s
 * (bit for bit: the lanes repeat the scalar kernel, sim_batch.h).
 */
int wr_harmonic_run_many_lanes_(const wr_harmonic_params *const *p, const wr_contact *const *law,
                                const wr_track_ops *const *track, int n, wr_harmonic_result *res,
                                int *status, wr_error *err, int lanes_per_thread)
{
    if (n <= 0) return WR_OK;
    sweep_run *run = calloc((size_t)n, sizeof *run);
    if (!run) {
        for (int i = 0; i < n; i++) {
            if (status) status[i] = WR_ENOMEM;
            if (err) wr_error_set(&err[i], WR_ENOMEM, "out of memory for %d harmonic runs", n);
        }
        return WR_ENOMEM;
    }
    for (int i = 0; i < n; i++) {
        sweep_run *r = &run[i];
        r->row = i;
        r->p = p[i];
        r->law = law[i];
        r->track = track[i];
        r->res = &res[i];
        r->h.N = run_steps(p[i]); /* sort key; begin sets it again */
    }
    qsort(run, (size_t)n, sizeof *run, many_cmp);
    sweep_job J = {NULL, NULL, NULL, NULL, NULL, run, n, 0};
    int L = lanes_per_thread < 1 ? 1 : lanes_per_thread > MAX_LANES ? MAX_LANES : lanes_per_thread;
    int nth = wr_get_num_threads();
    if (nth > n) nth = n;
#pragma omp parallel num_threads(nth)
    {
        const int team = omp_get_num_threads();
        int per = (n + team - 1) / team;
        lane_group(&J, per < L ? per : L);
    }
    int first = WR_OK, first_i = n;
    for (int k = 0; k < n; k++) {
        const sweep_run *r = &run[k];
        if (status) status[r->row] = r->status;
        if (err) err[r->row] = r->err;
        if (r->status && r->row < first_i) {
            first_i = r->row;
            first = r->status;
        }
    }
    free(run);
    return first;
}

int wr_harmonic_run_many(const wr_harmonic_params *const *p, const wr_contact *const *law,
                         const wr_track_ops *const *track, int n, wr_harmonic_result *res,
                         int *status, wr_error *err)
{
    if (n < 0 || (n > 0 && (!p || !law || !track || !res)))
        return wr_error_set(err, WR_EINVAL, "harmonic runs: n = %d with missing arrays", n);
    for (int i = 0; i < n; i++)
        if (!p[i] || !law[i] || !track[i]) {
            if (err) wr_error_set(&err[i], WR_EINVAL, "harmonic run %d: parameters, law or "
                                                      "track not given", i);
            return WR_EINVAL;
        }
    return wr_harmonic_run_many_lanes_(p, law, track, n, res, status, err, WR_HARMONIC_SWEEP_LANES);
}
