/*
 * wrsim/common.h: status codes, error details and conventions shared by every module.
 *
 * Conventions (see docs/theory.md):
 *   - SI units inside the library; names at the API boundary carry their unit
 *     (load_N, dt_s, level_dB_re_1um).
 *   - Harmonic time dependence e^{+i omega t}.
 *   - Displacements positive downward, the direction of the contact force on the rail.
 *   - Roughness r positive for a dip, negative for an asperity (TM 852 section 4.2).
 *
 * Errors: every fallible call returns an int status, WR_OK (0) or a negative wr_status.
 * Details (which parameter, its value and unit) go into a caller-owned wr_error, which
 * may be NULL when the caller does not want them. The library never prints, exits or aborts.
 *
 * Thread safety: wr_strerror and wr_version return static text; wr_error_set and the checks
 * write only to the caller's err; wr_set_num_threads/wr_get_num_threads are atomic. All are
 * safe from any thread (for distinct err structs).
 */
#ifndef WRSIM_COMMON_H
#define WRSIM_COMMON_H

#include <stddef.h>

/* WR_API marks the functions and objects libwrsim exports. The library is compiled with
 * -fvisibility=hidden, so a function declared in a public header without WR_API is not
 * reachable from the shared library (it still links from the static one). */
#if defined(_WIN32) || defined(__CYGWIN__)
#define WR_API
#elif defined(__GNUC__) && __GNUC__ >= 4
#define WR_API __attribute__((visibility("default")))
#else
#define WR_API
#endif

/* Complex numbers at the API: C99 double _Complex in C, std::complex<double> in C++.
 * Both are two doubles, real part first (C11 6.2.5p13; C++11 [complex.numbers] p4), and on
 * the ELF ABIs wrsim targets (x86-64 System V, AArch64 AAPCS64) they are passed and returned
 * alike, so a C++ caller passes std::complex<double> where the C prototype has
 * double _Complex (the approach of LAPACKE's lapack_complex_double). Arrays of wr_complex
 * are interleaved re, im pairs; a caller holding separate re/im arrays must interleave them. */
#ifdef __cplusplus
#include <complex>
typedef std::complex<double> wr_complex;
#else
#include <complex.h>
typedef double _Complex wr_complex;
#endif

#ifdef __cplusplus
extern "C" {
#endif

#define WRSIM_VERSION "0.3.0"

typedef enum wr_status {
    WR_OK = 0,
    WR_EINVAL = -1,    /* a parameter is NaN, out of range or inconsistent */
    WR_ENOMEM = -2,    /* allocation failed */
    WR_EUNSTABLE = -3, /* a model has poles in the closed right half-plane */
    WR_EIO = -4,       /* a file could not be read or written */
    WR_EFORMAT = -5,   /* malformed input file */
    WR_ECONVERGE = -6, /* an iteration did not converge */
    WR_ENUMERIC = -7,  /* a numerical library call failed or a result is ill-conditioned */
    WR_ESTOP = -8      /* a user callback asked to stop */
} wr_status;

/* Caller-owned error details. msg is always NUL-terminated. */
typedef struct wr_error {
    int status;
    char msg[512];
} wr_error;

/* The library's version at run time (WRSIM_VERSION is the header's); never NULL. */
WR_API const char *wr_version(void);

/* Threads. The parallel loops (wr_harmonic_sweep, wr_random_realisations, wr_random_study) run
 * on wr_get_num_threads() OpenMP threads. wr_set_num_threads(n): n >= 1 uses n threads from
 * the next parallel call on, in every thread of the process; n = 0 restores the default
 * (OpenMP's: OMP_NUM_THREADS, else one per processor); n < 0 or n > WR_MAX_THREADS is
 * WR_EINVAL (the OpenMP runtime allocates per thread: 10^9 exhausted memory). Results never
 * depend on the count. Both are thread-safe (an atomic value, the only process-wide state of
 * the library); the setting does not touch the application's own OpenMP regions. */
#define WR_MAX_THREADS 4096
WR_API int wr_set_num_threads(int n, wr_error *err);
WR_API int wr_get_num_threads(void);
/* The BLAS/LAPACK under the fits and the ring's eigenproblems made single-threaded
 * (OpenBLAS: openblas_set_num_threads(1)), so that their results are the same bytes whatever
 * OPENBLAS_NUM_THREADS says (a threaded BLAS sums in an order that depends on the thread
 * count: issue 20, 28264.342156078361 N with one thread, ...23 with two). Process-wide, for
 * the application's own BLAS calls too; call it once at start-up (the wrsim command and the
 * Python package do). Returns 1 if the BLAS has that control, 0 if it has none (a
 * single-threaded reference BLAS needs none). */
WR_API int wr_blas_serial(void);

/* Static text for a status code; never NULL. */
WR_API const char *wr_strerror(int status);

/* Record status and a printf-style message in err (if err is not NULL); returns status. */
WR_API int wr_error_set(wr_error *err, int status, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Parameter checks: return WR_OK, or WR_EINVAL with a message naming name, value and unit. */
WR_API int wr_check_finite(wr_error *err, const char *name, double value, const char *unit);
WR_API int wr_check_positive(wr_error *err, const char *name, double value, const char *unit);
WR_API int wr_check_nonnegative(wr_error *err, const char *name, double value, const char *unit);

/* The one callback type for a complex frequency response H(f) at f_Hz (Hz), called with the
 * caller's context ctx (e^{+i omega t}). Where the API takes a receptance (alpha_R, the rail
 * receptance of eq. (1): wr_harmonic_sweep, the random and noise studies, wr_model) H is a
 * displacement per force in m/N; a function taking another response states its unit
 * (wr_lines_band_ms: the contact force per roughness F/R in N/m). Called from the library's
 * worker threads when the study runs in parallel, so it must be thread-safe for a shared ctx. */
typedef wr_complex (*wr_receptance_fn)(const void *ctx, double f_Hz);

#ifdef __cplusplus
}
#endif
#endif
