/*
 * sim_batch_kernel.h: one instance of the batched RK4 step, included by sim_batch.c once per
 * instruction set (the header undefines its parameters at the end) with
 *   WRB_NAME    the kernel's name            WRB_W      lanes per vector (doubles)
 *   WRB_VT      the vector type (WRB_W doubles)  WRB_VI the integer vector of the same size
 *   WRB_TARGET  the function attribute selecting the instruction set (may be empty)
 *   WRB_SQRT(v) lane-wise sqrt       WRB_FMA(a, b, c), WRB_FNMA(a, b, c): a b + c and c - a b,
 *               fused (one rounding) where the target has FMA, else two roundings
 *   WRB_BARRIER 1 where the target has FMA: WRB_ROUND(v) then passes v through an empty asm
 *               that owns it, so a product is rounded before any later add (no contraction)
 *
 * Both block steps are TM 852 eq. (7) by classical RK4, lane-wise, with the operations of the
 * scalar kernels of sim.c in the same order, so that every lane reproduces the scalar result
 * bit for bit:
 *   - Hertz blocks repeat run_obs4_hertz() (the fused kernel). Its FMA clone lets GCC contract
 *     a*b + c; the contractions GCC makes there (-fdump-tree-widening_mul, GCC 12) are written
 *     out here as explicit FMAs, every other product is rounded (WRB_ROUND), so the compiler
 *     has no choice left (checked lane by lane in tests/test_batch.c).
 *   - Linearised blocks repeat run_steps() of the generic loop, compiled without FMA: each of
 *     their products passes through WRB_ROUND so that it is rounded before it is added.
 * Symbols (per lane): x_0..x_3 track state (x_0 = x_r, m), x_4 = x_w (m), x_5 = v_w (m/s),
 * -a_i = A[i][0] and b_i = B[i] of the observable-form track, C_H (N/m^1.5), W (N), 1/M_w
 * (1/kg), dt (s), r_m and r_1 the roughness at the mid-step and end-of-step stage times (m).
 * Loss of contact, branch-free: f = (C_H u') sqrt(u') with u' = u where u > 0, else +0
 * (the scalar law's u > 0 ? (C_H u) sqrt(u) : 0, operation for operation).
 */

static inline __attribute__((always_inline)) WRB_TARGET WRB_VT WRB_CAT(round_, WRB_NAME)(WRB_VT v)
{
#if WRB_BARRIER
    __asm__("" : "+v"(v));
#endif
    return v;
}
#define WRB_ROUND(v) WRB_CAT(round_, WRB_NAME)(v)
#ifndef WRB_FMA
#define WRB_FMA(a, b, c) WRB_FMA_ROUNDED(a, b, c)
#define WRB_FNMA(a, b, c) WRB_FNMA_ROUNDED(a, b, c)
#endif

#define WRB_LD(r) (*(const WRB_VT *)(d + (r) * WRB_W))
#define WRB_ST(r, v) (*(WRB_VT *)(d + (r) * WRB_W) = (v))
/* m ? a : b lane-wise (m all ones or all zeros per lane) */
#define WRB_SEL(m, a, b) ((WRB_VT)(((WRB_VI)(a) & (m)) | ((WRB_VI)(b) & ~(m))))
/* store v into row r in the active lanes only: an inactive lane keeps its state */
#define WRB_STA(r, v) WRB_ST(r, WRB_SEL(act, v, WRB_LD(r)))

static inline __attribute__((always_inline)) WRB_TARGET WRB_VT WRB_CAT(hertz_, WRB_NAME)(WRB_VT C,
                                                                                     WRB_VT u)
{
    const WRB_VT zero = {0.0};
    WRB_VI in = u > zero;
    WRB_VT up = (WRB_VT)((WRB_VI)u & in);
    return WRB_ROUND(WRB_ROUND(C * up) * WRB_SQRT(up));
}

/* One step of nb Hertz blocks: run_obs4_hertz() lane-wise, with its multiply-adds fused where
 * the scalar FMA clone fuses them (fma(a, b, c) = a b + c rounded once; fnma = c - a b) and
 * rounded separately in the generic instance, like the scalar default clone. The blocks'
 * stages alternate in program order (stage i of block 0, of block 1, ...): each block's step
 * is a latency-bound chain (four sqrt), and the core overlaps the chains only when their
 * instructions are close together (a whole block step fills the scheduler). Each block's
 * operations, and so its results, are those of a step on its own. */
#define WRB_NBMAX 2
static inline __attribute__((always_inline)) WRB_TARGET void
WRB_CAT(hertz_steps_, WRB_NAME)(double *const *dd, const WRB_VI *actv, const int nb)
{
    const WRB_VT zero = {0.0}, two = zero + 2.0;
    WRB_VT a[WRB_NBMAX][4], b[WRB_NBMAX][4], C[WRB_NBMAX], W[WRB_NBMAX], iM[WRB_NBMAX];
    WRB_VT h2[WRB_NBMAX], h6[WRB_NBMAX], r1[WRB_NBMAX], f[WRB_NBMAX];
    WRB_VT cst[WRB_NBMAX][4], base_m[WRB_NBMAX], base_1[WRB_NBMAX];
    WRB_VT x[WRB_NBMAX][6], k[WRB_NBMAX][4][6], xs[WRB_NBMAX][6], P[WRB_NBMAX][4];
    for (int q = 0; q < nb; q++) {
        const double *d = dd[q];
        for (int i = 0; i < 4; i++) {
            a[q][i] = WRB_LD(R_A0 + i);
            b[q][i] = WRB_LD(R_B0 + i);
        }
        C[q] = WRB_LD(R_C);
        W[q] = WRB_LD(R_W);
        iM[q] = WRB_LD(R_IM);
        h2[q] = WRB_LD(R_H2);
        h6[q] = WRB_LD(R_H6);
        const WRB_VT rm = WRB_LD(R_RM);
        r1[q] = WRB_LD(R_R1);
        for (int j = 0; j < 6; j++) x[q][j] = WRB_LD(R_X0 + j);
        cst[q][0] = zero;
        cst[q][1] = cst[q][2] = h2[q];
        cst[q][3] = WRB_LD(R_DT);
        base_m[q] = x[q][4] - x[q][0] - rm;
        base_1[q] = x[q][4] - x[q][0] - r1[q];
        f[q] = WRB_LD(R_F);
    }
    for (int i = 0; i < 4; i++)
        for (int q = 0; q < nb; q++) {
            const WRB_VT *y = x[q];
            if (i > 0) {
                const WRB_VT c = cst[q][i];
                for (int j = 0; j < 6; j++) xs[q][j] = WRB_FMA(c, k[q][i - 1][j], x[q][j]);
                y = xs[q];
                WRB_VT base = i < 3 ? base_m[q] : base_1[q];
                WRB_VT u = WRB_FNMA(WRB_ROUND(c * b[q][0]), f[q],
                                    WRB_FMA(c, k[q][i - 1][4] - P[q][i - 1], base));
                f[q] = WRB_CAT(hertz_, WRB_NAME)(C[q], u);
            }
            P[q][i] = WRB_FMA(a[q][0], y[0], y[1]);
            k[q][i][0] = WRB_FMA(b[q][0], f[q], P[q][i]);
            k[q][i][1] = WRB_FMA(b[q][1], f[q], WRB_FMA(a[q][1], y[0], y[2]));
            k[q][i][2] = WRB_FMA(b[q][2], f[q], WRB_FMA(a[q][2], y[0], y[3]));
            k[q][i][3] = WRB_FMA(a[q][3], y[0], WRB_ROUND(b[q][3] * f[q]));
            k[q][i][4] = y[5];
            k[q][i][5] = WRB_ROUND((W[q] - f[q]) * iM[q]);
        }
    for (int q = 0; q < nb; q++) {
        double *d = dd[q];
        const WRB_VI act = actv[q];
        WRB_VT *xq = x[q];
        /* x_0 at the step end without its b_1 f_4 term, then u_end (see run_obs4_hertz) */
        WRB_VT sum0 = WRB_FMA(two, k[q][1][0] + k[q][2][0], k[q][0][0]);
        WRB_VT x0p = WRB_FMA(h6[q], sum0 + P[q][3], xq[0]);
        for (int j = 1; j < 6; j++)
            xq[j] = WRB_FMA(h6[q], WRB_FMA(two, k[q][1][j] + k[q][2][j], k[q][0][j]) + k[q][3][j],
                            xq[j]);
        xq[0] = WRB_FMA(h6[q], sum0 + k[q][3][0], xq[0]);
        WRB_VT u = WRB_FNMA(WRB_ROUND(h6[q] * b[q][0]), f[q], (xq[4] - x0p) - r1[q]);
        for (int j = 0; j < 6; j++) WRB_STA(R_X0 + j, xq[j]);
        const WRB_VT fe = WRB_CAT(hertz_, WRB_NAME)(C[q], u);
        WRB_STA(R_F, fe);
        /* the check of run_obs4_hertz(): u carries r1 (a NaN deflection gives f = 0) */
        WRB_ST(R_CHK, (u + fe) + ((xq[0] + xq[1]) + (xq[2] + xq[3])) + (xq[4] + xq[5]));
    }
}
#undef WRB_NBMAX

/* Right-hand side of a linearised lane (rhs_f() of sim.c), products rounded (no FMA). */
static inline __attribute__((always_inline)) WRB_TARGET void
WRB_CAT(lin_rhs_, WRB_NAME)(const WRB_VT *a, const WRB_VT *b, WRB_VT W, WRB_VT iM,
                            const WRB_VT *y, WRB_VT f, WRB_VT *dx)
{
    dx[0] = WRB_ROUND(a[0] * y[0]) + y[1] + WRB_ROUND(b[0] * f);
    dx[1] = WRB_ROUND(a[1] * y[0]) + y[2] + WRB_ROUND(b[1] * f);
    dx[2] = WRB_ROUND(a[2] * y[0]) + y[3] + WRB_ROUND(b[2] * f);
    dx[3] = WRB_ROUND(a[3] * y[0]) + WRB_ROUND(b[3] * f);
    dx[4] = y[5];
    dx[5] = WRB_ROUND((W - f) * iM);
}

/* f = W_l + K_t (u - u0), u = x_w - x_r - r (linear_force() of contact.c). */
#define WRB_LIN_F(y, r) (Wl + WRB_ROUND(Kt * (((y)[4] - (y)[0] - (r)) - u0)))

/* One step of a linearised block: run_steps() lane-wise. */
static inline __attribute__((always_inline)) WRB_TARGET void
WRB_CAT(lin_step_, WRB_NAME)(double *d, WRB_VI act)
{
    const WRB_VT a[4] = {WRB_LD(R_A0), WRB_LD(R_A0 + 1), WRB_LD(R_A0 + 2), WRB_LD(R_A0 + 3)};
    const WRB_VT b[4] = {WRB_LD(R_B0), WRB_LD(R_B0 + 1), WRB_LD(R_B0 + 2), WRB_LD(R_B0 + 3)};
    const WRB_VT Wl = WRB_LD(R_C), Kt = WRB_LD(R_K), u0 = WRB_LD(R_U0);
    const WRB_VT W = WRB_LD(R_W), iM = WRB_LD(R_IM);
    const WRB_VT dt = WRB_LD(R_DT), h2 = WRB_LD(R_H2), h6 = WRB_LD(R_H6);
    const WRB_VT rm = WRB_LD(R_RM), r1 = WRB_LD(R_R1);
    WRB_VT x[6], xs[6], k1[6], k2[6], k3[6], k4[6];
    for (int j = 0; j < 6; j++) x[j] = WRB_LD(R_X0 + j);
    WRB_CAT(lin_rhs_, WRB_NAME)(a, b, W, iM, x, WRB_LD(R_F), k1);
    for (int j = 0; j < 6; j++) xs[j] = x[j] + WRB_ROUND(h2 * k1[j]);
    WRB_CAT(lin_rhs_, WRB_NAME)(a, b, W, iM, xs, WRB_LIN_F(xs, rm), k2);
    for (int j = 0; j < 6; j++) xs[j] = x[j] + WRB_ROUND(h2 * k2[j]);
    WRB_CAT(lin_rhs_, WRB_NAME)(a, b, W, iM, xs, WRB_LIN_F(xs, rm), k3);
    for (int j = 0; j < 6; j++) xs[j] = x[j] + WRB_ROUND(dt * k3[j]);
    WRB_CAT(lin_rhs_, WRB_NAME)(a, b, W, iM, xs, WRB_LIN_F(xs, r1), k4);
    for (int j = 0; j < 6; j++)
        x[j] += WRB_ROUND(h6 * (k1[j] + WRB_ROUND(2.0 * (k2[j] + k3[j])) + k4[j]));
    for (int j = 0; j < 6; j++) WRB_STA(R_X0 + j, x[j]);
    const WRB_VT fe = WRB_LIN_F(x, r1);
    WRB_STA(R_F, fe);
    /* the check of run_steps() */
    WRB_ST(R_CHK, (fe + r1) + ((x[0] + x[1]) + (x[2] + x[3])) + (x[4] + x[5]));
}
#undef WRB_LIN_F

/* Times of step n of the active lanes: t_n+1 = t_start + (n+1) dt (row R_T1) and, for lanes
 * with unaligned roughness, t_n (row R_T0), rounded as the lane's scalar kernel rounds them
 * (the fused kernel's FMA clone fuses the product; the generic loop does not). */
static inline __attribute__((always_inline)) WRB_TARGET void
WRB_CAT(times_, WRB_NAME)(double *d, int linear, int all_aligned)
{
    const WRB_VT n = WRB_LD(R_NS), dt = WRB_LD(R_DT), ts = WRB_LD(R_TS);
    const WRB_VT n1 = n + 1.0;
    WRB_ST(R_T1, linear ? WRB_ROUND(n1 * dt) + ts : WRB_FMA(dt, n1, ts));
    if (!all_aligned) WRB_ST(R_T0, linear ? WRB_ROUND(n * dt) + ts : WRB_FMA(n, dt, ts));
}

#ifdef WRB_GATHER
/* block_roughness() for a block whose lanes all read aligned samples, in vector registers:
 * k1 = k + 1 (mod n), k2 = k1 + 1 (0 at n), r_m = samples[k1], r_1 = samples[k2] (gathered
 * from each lane's own table), k = k2 in the active lanes (step_roughness() of sim.c). Every
 * lane's table address is gathered, padding lanes included (copies of a real lane). */
static inline __attribute__((always_inline)) WRB_TARGET void
WRB_CAT(aligned_roughness_, WRB_NAME)(double *d, WRB_VI act)
{
    const WRB_VI k = (WRB_VI)WRB_LD(R_KIX), nr = (WRB_VI)WRB_LD(R_NRS);
    const WRB_VI base = (WRB_VI)WRB_LD(R_RSA);
    WRB_VI k1 = k + 1;
    k1 -= nr & (k1 >= nr);
    WRB_VI k2 = k1 + 1;
    k2 &= k2 < nr;
    /* active lanes only: a finished lane keeps its roughness (wr_sim.r_now) and index */
    WRB_STA(R_RM, WRB_GATHER(base + 8 * k1));
    WRB_STA(R_R1, WRB_GATHER(base + 8 * k2));
    WRB_ST(R_KIX, (WRB_VT)((k2 & act) | (k & ~act)));
}
#endif

/* end_step() of sim.c for the active lanes, lane-wise: step count, force extremes and the
 * time of the peak, steps out of contact and separations. */
static inline __attribute__((always_inline)) WRB_TARGET void WRB_CAT(stats_, WRB_NAME)(double *d,
                                                                                     WRB_VI act)
{
    const WRB_VT zero = {0.0}, one = zero + 1.0;
    const WRB_VT f = WRB_LD(R_F), mx = WRB_LD(R_MAX), mn = WRB_LD(R_MIN);
    WRB_VI up = (f > mx) & act, down = (f < mn) & act;
    WRB_ST(R_MAX, WRB_SEL(up, f, mx));
    WRB_ST(R_TMAX, WRB_SEL(up, WRB_LD(R_T1), WRB_LD(R_TMAX)));
    WRB_ST(R_MIN, WRB_SEL(down, f, mn));
    WRB_VI contact = f > zero, out = ~contact & act;
    WRB_VI was_in = WRB_LD(R_INC) > zero;
    WRB_ST(R_OUT, WRB_LD(R_OUT) + (WRB_VT)((WRB_VI)one & out));
    WRB_ST(R_SEP, WRB_LD(R_SEP) + (WRB_VT)((WRB_VI)one & out & was_in));
    WRB_ST(R_INC, WRB_SEL(act, (WRB_VT)((WRB_VI)one & contact), WRB_LD(R_INC)));
    WRB_ST(R_NS, WRB_LD(R_NS) + (WRB_VT)((WRB_VI)one & act));
}

/* The step loop over a chunk of blocks, step-major so that the blocks' dependency chains
 * interleave (one block's step is latency-bound). Lane l of a block is active at step
 * `step` while step < R_END[l] (its step count in this run; 0 for padding). */
WRB_TARGET static void WRB_NAME(wr_sim_batch *B, batch_block *const *blk, int nblk, size_t smax,
                                const wr_sim_observer *obs, void *const *ctx)
{
    for (size_t step = 0; step < smax; step++) {
        const WRB_VT sv = {0.0};
        const WRB_VT sd = sv + (double)step;
        double *hd[MAX_CHUNK_BLOCKS];
        WRB_VI ha[MAX_CHUNK_BLOCKS];
        int nh = 0;
        for (int q = 0; q < nblk; q++) {
            batch_block *K = blk[q];
            if (step >= K->smax) continue;
            double *d = K->d;
            const WRB_VI act = sd < WRB_LD(R_END);
            WRB_CAT(times_, WRB_NAME)(d, K->linear, K->all_aligned);
#ifdef WRB_GATHER
            if (K->all_aligned)
                WRB_CAT(aligned_roughness_, WRB_NAME)(d, act);
            else
#endif
                block_roughness(B, K, WRB_W, (double)step);
            if (K->linear) {
                WRB_CAT(lin_step_, WRB_NAME)(d, act);
            } else {
                hd[nh] = d;
                ha[nh++] = act;
            }
        }
        /* the Hertz blocks two by two (stages interleaved) */
        int h = 0;
        for (; h + 1 < nh; h += 2) WRB_CAT(hertz_steps_, WRB_NAME)(hd + h, ha + h, 2);
        if (h < nh) WRB_CAT(hertz_steps_, WRB_NAME)(hd + h, ha + h, 1);
        for (int q = 0; q < nblk; q++) {
            batch_block *K = blk[q];
            if (step >= K->smax) continue;
            double *d = K->d;
            const WRB_VI act = sd < WRB_LD(R_END);
            {
                /* a non-finite check sum (x - x != 0 for NaN and inf) stops its lane there */
                const WRB_VT c = WRB_LD(R_CHK);
                const WRB_VI bad = ~((c - c) == (WRB_VT){0.0}) & act;
                unsigned bits = 0;
                for (int l = 0; l < WRB_W; l++) bits |= (bad[l] != 0) << l;
                if (__builtin_expect(bits != 0, 0)) {
                    block_nonfinite(B, K, WRB_W, (double)step, bits);
                    WRB_CAT(stats_, WRB_NAME)(d, act & ~bad);
                } else {
                    WRB_CAT(stats_, WRB_NAME)(d, act);
                }
            }
            if (K->observed) block_observe(B, K, WRB_W, (double)step, obs, ctx);
        }
    }
}

#undef WRB_LD
#undef WRB_ROUND
#undef WRB_ST
#undef WRB_STA
#undef WRB_SEL
/* the instance's parameters, for the next instance */
#undef WRB_NAME
#undef WRB_W
#undef WRB_VT
#undef WRB_VI
#undef WRB_TARGET
#undef WRB_SQRT
#undef WRB_FMA
#undef WRB_FNMA
#undef WRB_BARRIER
#undef WRB_GATHER
