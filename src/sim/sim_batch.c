/*
 * Batched RK4: independent simulations of TM 852 eq. (7) advanced side by side, one SIMD lane
 * per case (wrsim/sim_batch.h; docs/simd.md).
 *
 * Why: one RK4 step of the 4-state model is a chain of dependent operations (four contact
 * forces, each sqrt -> multiply -> multiply-add -> next deflection) and costs ~47 ns while the
 * core's execution ports stay mostly idle. Independent cases fill them: a vector of W lanes
 * costs about what one scalar step costs, and the steps of several vectors interleave.
 *
 * Layout (structure of arrays). Lanes are packed into blocks of W (8 AVX-512, 4 AVX2, 2
 * generic) of one law each: Hertz lanes first, then linearised lanes, in lane order. A block
 * owns NROWS rows of W doubles, 64-byte aligned: the state x_0..x_5, the force f at the
 * current state, the per-lane constants (track -a_i, b_i, law, W, 1/M_w, dt, dt/2, dt/6) and
 * the step's roughness r_m, r_1 and end time t_1. A partial block is padded with copies of
 * its last lane, computed and never written back.
 *
 * A step, per block: the lanes' roughness and t_1 are read as sim.c reads them
 * (step_roughness), the vector step is computed (sim_batch_kernel.h), and each active lane's
 * bookkeeping (statistics, observer) is done by the scalar kernel's own end_step(). The state
 * goes back into the lane's wr_sim when its steps are done. So a lane's wr_sim ends exactly as
 * wr_sim_run() would leave it (same operations in the same order; tested bit for bit).
 *
 * Dispatch: the kernel instance is chosen at create time from the CPU (x86-64-v4 -> AVX-512,
 * x86-64-v3 -> AVX2 + FMA, else generic): FMA is used exactly when the scalar fused kernel's
 * FMA clone (target_clones "arch=x86-64-v3" in sim.c) is, so both contract the same products.
 * Lanes the vector kernel does not cover (other tracks, laws, generic-only test handles) run
 * through wr_sim_run() in the same call.
 *
 * Threads: blocks are grouped into chunks of up to MAX_CHUNK_BLOCKS, enough chunks to occupy
 * every OpenMP thread, and the chunks (and scalar lanes) are scheduled dynamically. A lane's
 * result does not depend on the chunking (lanes never interact).
 */
#include "wrsim/sim_batch.h"
#include "sim/sim_internal.h"

#include <math.h>
#include <omp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define WRB_X86 1
#include <immintrin.h>
#else
#define WRB_X86 0
#endif

/* Up to this many blocks interleave in one thread's step loop (4 vectors hide most of the
 * ~40-cycle latency of a force evaluation). */
#define MAX_CHUNK_BLOCKS 4
/* Below this many case-steps per call the run stays on the calling thread. */
#define MIN_PARALLEL_WORK 20000
#define MAX_W 8

/* Rows of a block. */
enum {
    R_X0 = 0,  /* x_0..x_5: rows 0..5 */
    R_F = 6,   /* f at the current state (N) */
    R_A0 = 7,  /* -a_1..-a_4: rows 7..10 */
    R_B0 = 11, /* b_1..b_4: rows 11..14 */
    R_C = 15,  /* Hertz: C_H (N/m^1.5); linearised: W_l (N) */
    R_K = 16,  /* linearised: K_t (N/m) */
    R_U0 = 17, /* linearised: u0 (m) */
    R_W = 18,  /* W (N) */
    R_IM = 19, /* 1/M_w (1/kg) */
    R_DT = 20,
    R_H2 = 21,
    R_H6 = 22,
    R_RM = 23,   /* r at t_n + dt/2 */
    R_R1 = 24,   /* r at t_n+1 (after the run: r at the current state) */
    R_T1 = 25,   /* t_n+1 */
    R_T0 = 26,   /* t_n (lanes with unaligned roughness) */
    R_NS = 27,   /* n: steps since reset (exact in a double up to 2^53) */
    R_TS = 28,   /* t_start */
    R_END = 29,  /* steps of this run (0: padding); a lane is active while step < R_END */
    R_MAX = 30,  /* statistics of end_step(): max f, min f, time of max f, */
    R_MIN = 31,
    R_TMAX = 32,
    R_OUT = 33,  /* steps out of contact, separations, in contact (1/0) */
    R_SEP = 34,
    R_INC = 35,
    R_CHK = 36,  /* sum of the step's state, deflection and force: finite iff all of them are */
    /* blocks whose lanes all read aligned samples: the roughness by vector gather (int64 rows) */
    R_KIX = 37,  /* sample index of t_n (wr_sim.k_now) */
    R_RSA = 38,  /* address of the lane's samples */
    R_NRS = 39,  /* number of samples */
    NROWS = 40   /* a block of W >= 2 lanes is a multiple of 64 bytes */
};

typedef struct batch_block {
    int lane[MAX_W]; /* batch lane of each vector lane; padding repeats the last real one */
    int real;        /* real lanes */
    int linear;      /* 0: Hertz block, 1: linearised block */
    int all_aligned; /* every real lane reads aligned roughness samples by index */
    int observed;    /* some lane has an observer or a record in this run */
    size_t smax;     /* steps of this run: the most of its lanes */
    size_t n0[MAX_W]; /* n at the start of the run */
    size_t k[MAX_W];  /* aligned lanes: sample index of t_n (wr_sim.k_now) */
    double *d;        /* NROWS x W */
} batch_block;
/* A lane's record (wr_sim_batch_record) and, for scalar lanes, the observer it wraps. */
typedef struct lane_record {
    double *f, *r;       /* force and roughness (r may be NULL), or NULL */
    wr_sim_sample *smp;  /* whole samples (wr_sim_batch_record_samples_), or NULL */
    size_t n, pos;
    wr_sim_observer obs;
    void *ctx;
} lane_record;

typedef void (*batch_kernel)(wr_sim_batch *B, batch_block *const *blk, int nblk, size_t smax,
                             const wr_sim_observer *obs, void *const *ctx);

struct wr_sim_batch {
    int n;             /* lanes */
    wr_sim **sim;      /* borrowed */
    int *status;       /* per lane, this run */
    double *fail;      /* per lane: t_1, r_1, f of the step that went non-finite (3 doubles) */
    lane_record *rec;  /* per lane; f == NULL: not recorded */
    int *scalar;       /* lanes run by wr_sim_run(), nscalar of them */
    int nscalar;
    wr_simd_isa isa;
    int W;
    batch_kernel kernel;
    int gather;        /* the kernel reads aligned blocks' roughness by vector gather */
    int nblk;
    batch_block *blk;
    batch_block **order; /* blocks by chunk, filled per run */
    double *mem;
};

/* ---- per-lane work, shared by every instance ---------------------------------------------- */

/* Integer rows (R_KIX, R_RSA, R_NRS): int64 values in the bits of a double row. */
static inline void row_set_i(double *d, int row, int W, int l, int64_t v)
{
    memcpy(&d[row * W + l], &v, sizeof v);
}
static inline int64_t row_get_i(const double *d, int row, int W, int l)
{
    int64_t v;
    memcpy(&v, &d[row * W + l], sizeof v);
    return v;
}

static inline int lane_active(const double *d, int W, int l, double step)
{
    return step < d[R_END * W + l];
}

/* Roughness at the stage times of the step for the active lanes: by index for aligned
 * samples (step_roughness() of sim.c with the index kept in the block), else evaluated at
 * t_n + dt/2 and t_n+1 (rows R_T0, R_T1). */
static inline __attribute__((always_inline)) void block_roughness(wr_sim_batch *B, batch_block *K,
                                                                  const int W, double step)
{
    double *d = K->d;
    for (int l = 0; l < K->real; l++) {
        if (!lane_active(d, W, l, step)) continue;
        const wr_sim *s = B->sim[K->lane[l]];
        const wr_roughness_input *in = s->rough;
        if (s->aligned) {
            const size_t nr = in->n_samples, k = K->k[l];
            size_t k1s = k + 1 < nr ? k + 1 : k + 1 - nr;
            size_t k2s = k1s + 1 < nr ? k1s + 1 : 0;
            d[R_RM * W + l] = in->samples_m[k1s];
            d[R_R1 * W + l] = in->samples_m[k2s];
            K->k[l] = k2s;
        } else {
            d[R_RM * W + l] = wr_roughness_eval(in, d[R_T0 * W + l] + 0.5 * s->p.dt_s);
            d[R_R1 * W + l] = wr_roughness_eval(in, d[R_T1 * W + l]);
        }
    }
}

/* Append a sample to a lane's record; non-zero when the record is full (the lane stops). */
static inline int record_put(lane_record *rc, const wr_sim_sample *smp)
{
    if (rc->pos >= rc->n) return 1;
    if (rc->f) rc->f[rc->pos] = smp->force_N;
    if (rc->r) rc->r[rc->pos] = smp->roughness_m;
    if (rc->smp) rc->smp[rc->pos] = *smp;
    rc->pos++;
    return 0;
}

static inline int recorded(const lane_record *rc) { return rc->f || rc->smp; }

/* The records and observers of the active lanes (after the statistics, as in end_step()); a
 * lane whose observer stops, or whose record is full, becomes inactive from the next step. */
static void block_observe(wr_sim_batch *B, batch_block *K, const int W, double step,
                          const wr_sim_observer *obs, void *const *ctx)
{
    double *d = K->d;
    for (int l = 0; l < K->real; l++) {
        int ln = K->lane[l];
        wr_sim_observer o = obs ? obs[ln] : NULL;
        lane_record *rc = &B->rec[ln];
        if ((!o && !recorded(rc)) || !lane_active(d, W, l, step)) continue;
        /* the sample as end_step() of sim.c builds it, written field by field where it is
         * kept (a whole-struct copy from the stack would stall on store forwarding) */
        wr_sim_sample tmp, *smp = &tmp;
        int stop = recorded(rc) && rc->pos >= rc->n;
        if (recorded(rc) && !stop && rc->smp) smp = &rc->smp[rc->pos];
        smp->t_s = d[R_T1 * W + l];
        smp->roughness_m = d[R_R1 * W + l];
        smp->wheel_m = d[(R_X0 + 4) * W + l];
        smp->rail_m = d[R_X0 * W + l];
        smp->deflection_m = smp->wheel_m - smp->rail_m - smp->roughness_m;
        smp->force_N = d[R_F * W + l];
        if (recorded(rc) && !stop) {
            if (rc->f) rc->f[rc->pos] = smp->force_N;
            if (rc->r) rc->r[rc->pos] = smp->roughness_m;
            rc->pos++;
        }
        if (o && o(ctx ? ctx[ln] : NULL, smp)) stop = 1;
        if (stop) {
            B->status[ln] = WR_ESTOP;
            d[R_END * W + l] = step + 1.0;
        }
    }
}

/* Lanes of the step whose check sum (row R_CHK) is not finite: as end_step() of sim.c, the
 * lane stops at that step without counting it; its time, roughness and force are kept for
 * wr_sim_nonfinite_() after the run (scatter). Cold path. bad: lane mask bits. */
static __attribute__((noinline, cold)) void block_nonfinite(wr_sim_batch *B, batch_block *K,
                                                            const int W, double step,
                                                            unsigned bad)
{
    double *d = K->d;
    for (int l = 0; l < K->real; l++) {
        if (!(bad >> l & 1u)) continue;
        int ln = K->lane[l];
        B->status[ln] = WR_ENUMERIC;
        B->fail[3 * ln] = d[R_T1 * W + l];
        B->fail[3 * ln + 1] = d[R_R1 * W + l];
        B->fail[3 * ln + 2] = d[R_F * W + l];
        d[R_END * W + l] = step; /* inactive from this step on */
    }
}

/* Scalar lanes: the record and the caller's observer as one wr_sim observer. */
static int scalar_lane_observer(void *ctx, const wr_sim_sample *smp)
{
    lane_record *rc = ctx;
    int stop = recorded(rc) && record_put(rc, smp);
    if (rc->obs && rc->obs(rc->ctx, smp)) stop = 1;
    return stop;
}

/* ---- the kernel instances -------------------------------------------------------------- */

#define WRB_CAT_(a, b) a##b
#define WRB_CAT(a, b) WRB_CAT_(a, b)

/* GCC forms FMAs only with -fexpensive-optimizations (-O2, -O3, -Os; assumed wherever it
 * optimises): an -O0 build (the sanitizer build) runs the scalar FMA clone without any, and
 * the batch then rounds every product too. */
#if defined(__OPTIMIZE__)
#define WRB_CONTRACTS 1
#else
#define WRB_CONTRACTS 0
#endif
/* Products rounded separately (the FMA instances when the compiler does not contract). */
#define WRB_FMA_ROUNDED(a, b, c) (WRB_ROUND((a) * (b)) + (c))
#define WRB_FNMA_ROUNDED(a, b, c) ((c) - WRB_ROUND((a) * (b)))

typedef double wrb_v2d __attribute__((vector_size(16)));
typedef long long wrb_v2i __attribute__((vector_size(16)));

#if WRB_X86
typedef double wrb_v4d __attribute__((vector_size(32)));
typedef long long wrb_v4i __attribute__((vector_size(32)));
typedef double wrb_v8d __attribute__((vector_size(64)));
typedef long long wrb_v8i __attribute__((vector_size(64)));

#define WRB_NAME kernel_avx512
#define WRB_W 8
#define WRB_VT wrb_v8d
#define WRB_VI wrb_v8i
#define WRB_TARGET __attribute__((target("arch=x86-64-v4")))
#define WRB_SQRT(v) ((wrb_v8d)_mm512_sqrt_pd((__m512d)(v)))
#if WRB_CONTRACTS
#define WRB_FMA(a, b, c) ((wrb_v8d)_mm512_fmadd_pd((__m512d)(a), (__m512d)(b), (__m512d)(c)))
#define WRB_FNMA(a, b, c) ((wrb_v8d)_mm512_fnmadd_pd((__m512d)(a), (__m512d)(b), (__m512d)(c)))
#endif
#define WRB_BARRIER 1
#define WRB_GATHER(a) ((wrb_v8d)_mm512_i64gather_pd((__m512i)(a), (const void *)0, 1))
#include "sim/sim_batch_kernel.h"

#define WRB_NAME kernel_avx2
#define WRB_W 4
#define WRB_VT wrb_v4d
#define WRB_VI wrb_v4i
#define WRB_TARGET __attribute__((target("arch=x86-64-v3")))
#define WRB_SQRT(v) ((wrb_v4d)_mm256_sqrt_pd((__m256d)(v)))
#if WRB_CONTRACTS
#define WRB_FMA(a, b, c) ((wrb_v4d)_mm256_fmadd_pd((__m256d)(a), (__m256d)(b), (__m256d)(c)))
#define WRB_FNMA(a, b, c) ((wrb_v4d)_mm256_fnmadd_pd((__m256d)(a), (__m256d)(b), (__m256d)(c)))
#endif
#define WRB_BARRIER 1
#define WRB_GATHER(a) ((wrb_v4d)_mm256_i64gather_pd((const double *)0, (__m256i)(a), 1))
#include "sim/sim_batch_kernel.h"
#endif

#if defined(__SSE2__) && !WRB_X86
#include <emmintrin.h>
#endif
/* Generic: the build's baseline instruction set, contracting exactly as the scalar kernels'
 * default code does (no barrier needed). */
static inline wrb_v2d wrb_sqrt2(wrb_v2d v)
{
#if defined(__SSE2__)
    return (wrb_v2d)_mm_sqrt_pd((__m128d)v);
#else
    wrb_v2d r = {sqrt(v[0]), sqrt(v[1])};
    return r;
#endif
}
#define WRB_NAME kernel_generic
#define WRB_W 2
#define WRB_VT wrb_v2d
#define WRB_VI wrb_v2i
#define WRB_TARGET
#define WRB_SQRT(v) wrb_sqrt2(v)
#define WRB_FMA(a, b, c) ((a) * (b) + (c))
#define WRB_FNMA(a, b, c) ((c) - (a) * (b))
#define WRB_BARRIER 0
#include "sim/sim_batch_kernel.h"

/* ---- dispatch -------------------------------------------------------------------------- */

wr_simd_isa wr_simd_isa_best(void)
{
#if WRB_X86
    __builtin_cpu_init();
    if (__builtin_cpu_supports("x86-64-v4")) return WR_SIMD_AVX512;
    if (__builtin_cpu_supports("x86-64-v3")) return WR_SIMD_AVX2;
#endif
    return WR_SIMD_GENERIC;
}

const char *wr_simd_isa_name(wr_simd_isa isa)
{
    switch (isa) {
    case WR_SIMD_AVX512: return "avx512";
    case WR_SIMD_AVX2: return "avx2";
    default: return "generic";
    }
}

/* ---- create / run / destroy ------------------------------------------------------------ */

/* 0: scalar lane, 1: Hertz lane, 2: linearised lane. A linear law is recognised by its kind
 * and checked to compute W_l + K_t (u - u0) (a user law could carry the kind). */
static int lane_kind(const wr_sim *s)
{
    if (s->nt != 4 || !s->obs_ss || s->generic_only) return 0;
    if (s->C_H > 0.0) return 1;
    if (wr_contact_get_kind(&s->law) != WR_CONTACT_LINEAR) return 0;
    const double p[3] = {wr_contact_linear_load(&s->law), wr_contact_linear_stiffness(&s->law), wr_contact_linear_deflection(&s->law)};
    for (int i = 0; i < 2; i++) {
        double u = p[2] * (i ? 0.613 : 1.385);
        if (s->law.force(&s->law, u, NULL) != p[0] + p[1] * (u - p[2])) return 0;
    }
    return 2;
}

static int ptr_cmp(const void *a, const void *b)
{
    uintptr_t x = (uintptr_t) * (wr_sim *const *)a, y = (uintptr_t) * (wr_sim *const *)b;
    return x < y ? -1 : x > y;
}

static void fill_params(batch_block *K, const wr_sim_batch *B)
{
    const int W = B->W;
    double *d = K->d;
    for (int l = 0; l < W; l++) {
        const wr_sim *s = B->sim[K->lane[l]];
        const wr_ss *ss = s->obs_ss;
        for (int i = 0; i < 4; i++) {
            d[(R_A0 + i) * W + l] = ss->A[i * 4];
            d[(R_B0 + i) * W + l] = ss->B[i];
        }
        d[R_C * W + l] = K->linear ? wr_contact_linear_load(&s->law) : s->C_H;
        d[R_K * W + l] = K->linear ? wr_contact_linear_stiffness(&s->law) : 0.0;
        d[R_U0 * W + l] = K->linear ? wr_contact_linear_deflection(&s->law) : 0.0;
        d[R_W * W + l] = s->p.load_N;
        d[R_IM * W + l] = s->inv_M;
        const double dt = s->p.dt_s;
        d[R_DT * W + l] = dt;
        d[R_H2 * W + l] = 0.5 * dt;
        d[R_H6 * W + l] = dt / 6.0;
    }
}

/* isa < 0: choose by occupancy (see wr_sim_batch_create). */
static int batch_create(wr_sim *const *sims, int n, int isa, wr_sim_batch **out, wr_error *err)
{
    *out = NULL;
    if (n < 1 || !sims) return wr_error_set(err, WR_EINVAL, "batch of %d simulations: need >= 1", n);
    for (int i = 0; i < n; i++)
        if (!sims[i]) return wr_error_set(err, WR_EINVAL, "batch lane %d: no simulation given", i);
    if (isa >= 0 && (isa < (int)wr_simd_isa_best() || isa > WR_SIMD_GENERIC))
        return wr_error_set(err, WR_EINVAL, "SIMD instruction set %d (%s): not available on this CPU",
                            isa, wr_simd_isa_name((wr_simd_isa)isa));
    wr_sim_batch *B = calloc(1, sizeof *B);
    if (!B) return wr_error_set(err, WR_ENOMEM, "out of memory");
    int rc = WR_OK;
    B->n = n;
    int count[3] = {0, 0, 0};
    int *kind = malloc(sizeof(int) * (size_t)n);
    if (!kind) goto nomem;
    for (int i = 0; i < n; i++) count[kind[i] = lane_kind(sims[i])]++;
    if (isa < 0) {
        /* a law with one lane runs faster in the scalar kernel; a vector much wider than the
         * lanes of each law wastes most of its work */
        for (int k = 1; k <= 2; k++)
            if (count[k] == 1) {
                for (int i = 0; i < n; i++)
                    if (kind[i] == k) kind[i] = 0;
                count[0]++;
                count[k] = 0;
            }
        isa = (int)wr_simd_isa_best();
        if (isa == WR_SIMD_AVX512 && count[1] <= 4 && count[2] <= 4) isa = WR_SIMD_AVX2;
    }
    B->isa = (wr_simd_isa)isa;
    B->W = isa == WR_SIMD_AVX512 ? 8 : isa == WR_SIMD_AVX2 ? 4 : 2;
#if WRB_X86
    B->kernel = isa == WR_SIMD_AVX512 ? kernel_avx512 : isa == WR_SIMD_AVX2 ? kernel_avx2
                                                                             : kernel_generic;
    B->gather = isa != WR_SIMD_GENERIC;
#else
    B->kernel = kernel_generic;
#endif
    B->sim = malloc(sizeof(wr_sim *) * (size_t)n);
    B->status = calloc((size_t)n, sizeof(int));
    B->fail = calloc(3 * (size_t)n, sizeof(double));
    B->rec = calloc((size_t)n, sizeof(lane_record));
    B->scalar = malloc(sizeof(int) * (size_t)n);
    if (!B->sim || !B->status || !B->fail || !B->rec || !B->scalar) goto nomem;
    memcpy(B->sim, sims, sizeof(wr_sim *) * (size_t)n);
    qsort(B->sim, (size_t)n, sizeof(wr_sim *), ptr_cmp);
    for (int i = 1; i < n; i++)
        if (B->sim[i] == B->sim[i - 1]) {
            rc = wr_error_set(err, WR_EINVAL, "batch: the same simulation is given for two lanes");
            goto fail;
        }
    memcpy(B->sim, sims, sizeof(wr_sim *) * (size_t)n);
    const int W = B->W;
    B->nblk = (count[1] + W - 1) / W + (count[2] + W - 1) / W;
    B->blk = calloc((size_t)B->nblk + 1, sizeof(batch_block));
    B->order = calloc((size_t)B->nblk + 1, sizeof(batch_block *));
    size_t rowbytes = sizeof(double) * (size_t)(NROWS * W);
    if (B->nblk) B->mem = aligned_alloc(64, rowbytes * (size_t)B->nblk);
    if (!B->blk || !B->order || (B->nblk && !B->mem)) goto nomem;
    if (B->nblk) memset(B->mem, 0, rowbytes * (size_t)B->nblk);
    int nb = 0;
    for (int k = 1; k <= 2; k++) {
        batch_block *K = NULL;
        for (int i = 0; i < n; i++) {
            if (kind[i] != k) continue;
            if (!K || K->real == W) {
                K = &B->blk[nb];
                K->d = B->mem + (size_t)nb * (size_t)(NROWS * W);
                K->linear = k == 2;
                nb++;
            }
            K->lane[K->real++] = i;
        }
    }
    for (int b = 0; b < nb; b++) {
        batch_block *K = &B->blk[b];
        for (int l = K->real; l < W; l++) K->lane[l] = K->lane[K->real - 1];
        fill_params(K, B);
    }
    for (int i = 0; i < n; i++)
        if (!kind[i]) B->scalar[B->nscalar++] = i;
    free(kind);
    *out = B;
    return WR_OK;
nomem:
    rc = wr_error_set(err, WR_ENOMEM, "out of memory for a batch of %d simulations", n);
fail:
    free(kind);
    wr_sim_batch_destroy(B);
    return rc;
}

int wr_sim_batch_create_isa(wr_sim *const *sims, int n, wr_simd_isa isa, wr_sim_batch **out,
                            wr_error *err)
{
    return batch_create(sims, n, (int)isa, out, err);
}

int wr_sim_batch_create(wr_sim *const *sims, int n, wr_sim_batch **out, wr_error *err)
{
    return batch_create(sims, n, -1, out, err);
}

void wr_sim_batch_destroy(wr_sim_batch *b)
{
    if (!b) return;
    free(b->sim);
    free(b->status);
    free(b->fail);
    free(b->rec);
    free(b->scalar);
    free(b->blk);
    free(b->order);
    free(b->mem);
    free(b);
}

int wr_sim_batch_record(wr_sim_batch *b, int lane, double *force_N, double *roughness_m,
                        size_t n, wr_error *err)
{
    if (lane < 0 || lane >= b->n)
        return wr_error_set(err, WR_EINVAL, "batch record: lane %d of %d lanes", lane, b->n);
    if (!force_N != !roughness_m)
        return wr_error_set(err, WR_EINVAL, "batch record: lane %d needs both buffers or none",
                            lane);
    lane_record *rc = &b->rec[lane];
    rc->f = force_N;
    rc->r = roughness_m;
    rc->smp = NULL;
    rc->n = force_N ? n : 0;
    rc->pos = 0;
    return WR_OK;
}

int wr_sim_batch_record_samples_(wr_sim_batch *b, int lane, wr_sim_sample *samples,
                                 double *force_N, size_t n, wr_error *err)
{
    if (lane < 0 || lane >= b->n)
        return wr_error_set(err, WR_EINVAL, "batch record: lane %d of %d lanes", lane, b->n);
    lane_record *rc = &b->rec[lane];
    rc->smp = samples;
    rc->f = samples ? force_N : NULL;
    rc->r = NULL;
    rc->n = samples ? n : 0;
    rc->pos = 0;
    return WR_OK;
}

size_t wr_sim_batch_recorded(const wr_sim_batch *b, int lane)
{
    return lane >= 0 && lane < b->n ? b->rec[lane].pos : 0;
}

int wr_sim_batch_lanes(const wr_sim_batch *b, int *vector_lanes)
{
    if (vector_lanes) *vector_lanes = b->n - b->nscalar;
    return b->n;
}

wr_simd_isa wr_sim_batch_isa(const wr_sim_batch *b) { return b->isa; }

/* The lanes' state, statistics and step counts into the blocks' rows (padding included). */
static void gather(wr_sim_batch *B, const size_t *nsteps, const wr_sim_observer *obs)
{
    const int W = B->W;
    for (int b = 0; b < B->nblk; b++) {
        batch_block *K = &B->blk[b];
        double *d = K->d;
        K->smax = 0;
        K->observed = 0;
        K->all_aligned = 1;
        for (int l = 0; l < W; l++) {
            const int ln = K->lane[l];
            const wr_sim *s = B->sim[ln];
            for (int j = 0; j < 6; j++) d[(R_X0 + j) * W + l] = s->x[j];
            d[R_F * W + l] = s->f_now;
            d[R_RM * W + l] = d[R_R1 * W + l] = s->r_now;
            d[R_T0 * W + l] = d[R_T1 * W + l] = s->t_start;
            d[R_NS * W + l] = (double)s->n;
            d[R_TS * W + l] = s->t_start;
            d[R_MAX * W + l] = s->st.max_force_N;
            d[R_MIN * W + l] = s->st.min_force_N;
            d[R_TMAX * W + l] = s->st.t_max_force_s;
            d[R_OUT * W + l] = (double)s->st.steps_out_of_contact;
            d[R_SEP * W + l] = (double)s->st.separations;
            d[R_INC * W + l] = s->in_contact ? 1.0 : 0.0;
            const size_t m = l < K->real && !s->err.status ? nsteps[ln] : 0;
            d[R_END * W + l] = (double)m;
            if (s->aligned) {
                row_set_i(d, R_KIX, W, l, (int64_t)s->k_now);
                row_set_i(d, R_RSA, W, l, (int64_t)(intptr_t)s->rough->samples_m);
                row_set_i(d, R_NRS, W, l, (int64_t)s->rough->n_samples);
            }
            if (l >= K->real) continue;
            K->n0[l] = s->n;
            K->k[l] = s->k_now;
            if (!s->aligned) K->all_aligned = 0;
            if ((obs && obs[ln]) || recorded(&B->rec[ln])) K->observed = 1;
            if (m > K->smax) K->smax = m;
        }
    }
}

/* The rows back into the lanes' wr_sim: what end_step() would have left there. */
static void scatter(wr_sim_batch *B)
{
    const int W = B->W;
    for (int b = 0; b < B->nblk; b++) {
        batch_block *K = &B->blk[b];
        const double *d = K->d;
        for (int l = 0; l < K->real; l++) {
            wr_sim *s = B->sim[K->lane[l]];
            for (int j = 0; j < 6; j++) s->x[j] = d[(R_X0 + j) * W + l];
            s->f_now = d[R_F * W + l];
            s->r_now = d[R_R1 * W + l];
            s->n = (size_t)d[R_NS * W + l];
            s->k_now = K->all_aligned && B->gather ? (size_t)row_get_i(d, R_KIX, W, l) : K->k[l];
            s->st.steps += s->n - K->n0[l];
            s->st.max_force_N = d[R_MAX * W + l];
            s->st.min_force_N = d[R_MIN * W + l];
            s->st.t_max_force_s = d[R_TMAX * W + l];
            s->st.steps_out_of_contact = (size_t)d[R_OUT * W + l];
            s->st.separations = (size_t)d[R_SEP * W + l];
            s->in_contact = d[R_INC * W + l] > 0.0;
            if (B->status[K->lane[l]] == WR_ENUMERIC) {
                const double *fl = &B->fail[3 * K->lane[l]];
                wr_sim_nonfinite_(s, s->x, fl[0], fl[1], fl[2], 4);
            }
        }
    }
}

/* Task t of a run: chunk t of the active blocks, or (t >= nchunks) a scalar lane. */
static void run_task(wr_sim_batch *B, int t, int nchunks, int per, int active,
                     const size_t *nsteps, const wr_sim_observer *obs, void *const *obs_ctx)
{
    if (t < nchunks) {
        int c0 = t * per, c1 = c0 + per < active ? c0 + per : active;
        size_t smax = 0;
        for (int c = c0; c < c1; c++)
            if (B->order[c]->smax > smax) smax = B->order[c]->smax;
        B->kernel(B, B->order + c0, c1 - c0, smax, obs, obs_ctx);
    } else {
        int ln = B->scalar[t - nchunks];
        lane_record *rc = &B->rec[ln];
        rc->obs = obs ? obs[ln] : NULL;
        rc->ctx = obs_ctx ? obs_ctx[ln] : NULL;
        if (nsteps[ln])
            B->status[ln] = recorded(rc) ? wr_sim_run(B->sim[ln], nsteps[ln], scalar_lane_observer, rc)
                                  : wr_sim_run(B->sim[ln], nsteps[ln], rc->obs, rc->ctx);
    }
}

int wr_sim_batch_run(wr_sim_batch *B, const size_t *nsteps, const wr_sim_observer *obs,
                     void *const *obs_ctx, int *lane_status)
{
    return wr_sim_batch_run_on_(B, 0, nsteps, obs, obs_ctx, lane_status);
}

int wr_sim_batch_run_on_(wr_sim_batch *B, int threads, const size_t *nsteps,
                         const wr_sim_observer *obs, void *const *obs_ctx, int *lane_status)
{
    size_t work = 0;
    for (int i = 0; i < B->n; i++) {
        B->status[i] = B->sim[i]->err.status; /* a failed handle stays failed until reset */
        work += nsteps[i];
    }
    gather(B, nsteps, obs);
    int active = 0;
    for (int b = 0; b < B->nblk; b++)
        if (B->blk[b].smax) B->order[active++] = &B->blk[b];
    int nthreads = threads > 0 ? threads : omp_in_parallel() ? 1 : wr_get_num_threads();
    if (work < MIN_PARALLEL_WORK) nthreads = 1;
    int per = nthreads > 1 ? (active + nthreads - 1) / nthreads : MAX_CHUNK_BLOCKS;
    if (per > MAX_CHUNK_BLOCKS) per = MAX_CHUNK_BLOCKS;
    if (per < 1) per = 1;
    const int nchunks = (active + per - 1) / per;
    const int ntasks = nchunks + B->nscalar;
    if (nthreads > 1 && ntasks > 1) {
#pragma omp parallel for schedule(dynamic, 1) num_threads(nthreads)
        for (int t = 0; t < ntasks; t++) run_task(B, t, nchunks, per, active, nsteps, obs, obs_ctx);
    } else {
        /* no parallel construct: a scalar lane's callbacks see the caller's team */
        for (int t = 0; t < ntasks; t++) run_task(B, t, nchunks, per, active, nsteps, obs, obs_ctx);
    }
    scatter(B);
    int rc = WR_OK;
    for (int i = 0; i < B->n; i++) {
        if (lane_status) lane_status[i] = B->status[i];
        if (B->status[i]) rc = B->status[i];
    }
    return rc;
}
