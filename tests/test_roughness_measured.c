/*
 * Measured roughness (include/wrsim/roughness.h "Measured roughness"; docs/roughness.md
 * section 6; issue 21 part 1): series and profiles with units in their headers, uniformity
 * judged against the printed precision, resampling, the 1/3-octave wavelength analysis against
 * analytic sines and a synthesised roughness of a known spectrum, and the CNOSSOS-EU tables
 * addressed from both vocabularies. Seeds are fixed and printed.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "wrsim.h"

static char tmp_path[64];

/* A temporary CSV written by fn(fp, ctx); its path in tmp_path. */
static const char *write_csv(void (*fn)(FILE *, const void *), const void *ctx)
{
    if (tmp_path[0]) unlink(tmp_path); /* the previous one */
    snprintf(tmp_path, sizeof tmp_path, "/tmp/wrsim_test_meas_XXXXXX");
    int fd = mkstemp(tmp_path);
    assert_true(fd >= 0);
    FILE *fp = fdopen(fd, "w");
    assert_non_null(fp);
    fn(fp, ctx);
    fclose(fp);
    return tmp_path;
}

typedef struct series_spec {
    const char *header, *xfmt;
    size_t n;
    double dx;      /* in the file's unit */
    double jitter;  /* fraction of dx, deterministic */
    double lambda;  /* sine wavelength in the file's unit (0: zeros) */
    double amp;     /* in the file's roughness unit */
} series_spec;

static void write_series(FILE *fp, const void *ctx)
{
    const series_spec *s = ctx;
    fprintf(fp, "# a measured record\n%s\n", s->header);
    for (size_t i = 0; i < s->n; i++) {
        double x = (double)i * s->dx;
        if (i > 0 && i + 1 < s->n) x += s->jitter * s->dx * sin(1.7 * (double)i);
        fprintf(fp, s->xfmt, x);
        fprintf(fp, ",%.9g\n", s->lambda > 0 ? s->amp * sin(2 * M_PI * x / s->lambda) : 0.0);
    }
}

static void rounded_and_unit_named_records_load_with_their_step(void **state)
{
    (void)state;
    wr_error err = {0};
    wr_rough_series *s = NULL;
    wr_rough_load_params p;
    wr_rough_load_params_default(&p);
    p.speed_m_s = 30.0;
    /* the two refusals: 10 significant digits over 1 m at 0.27 mm, and x in metres
     * with 4 decimals at a 0.25 mm step */
    series_spec a = {"x_m,roughness_um", "%.10g", 3688, 0.000271267361, 0, 0.01, 5.0};
    assert_int_equal(wr_rough_series_load_params(write_csv(write_series, &a), &p, &s, &err), WR_OK);
    printf("  10 digits: dt %.9g s (x step %.9g m)\n", s->dt_s, s->dt_s * 30.0);
    assert_true(fabs(s->dt_s * 30.0 - a.dx) < 1e-9 * a.dx && !s->resampled);
    wr_rough_series_destroy(s);
    series_spec b = {"x_m,roughness_um", "%.4f", 4001, 0.00025, 0, 0.01, 5.0};
    assert_int_equal(wr_rough_series_load_params(write_csv(write_series, &b), &p, &s, &err), WR_OK);
    printf("  4 decimals: x step %.9g m\n", s->dt_s * 30.0);
    assert_true(fabs(s->dt_s * 30.0 - 0.00025) < 1e-12 && s->n == 4001);
    wr_rough_series_destroy(s);
    /* units: x_mm and roughness_mm give the same series in SI as x_m, roughness_m */
    series_spec c = {"x_mm,roughness_mm", "%.6f", 1000, 0.5, 0, 10.0, 0.002};
    assert_int_equal(wr_rough_series_load_params(write_csv(write_series, &c), &p, &s, &err), WR_OK);
    assert_true(fabs(s->dt_s - 0.5e-3 / 30.0) < 1e-15);
    /* sample 11: x = 5.5 mm on a 10 mm wavelength, 0.002 mm amplitude */
    assert_true(fabs(s->r_m[11] - 2e-6 * sin(2 * M_PI * 0.55)) < 1e-14);
    wr_rough_series_destroy(s);
    /* time in ms */
    p.speed_m_s = NAN;
    series_spec d = {"t_ms,roughness_m", "%.6f", 100, 0.025, 0, 1.0, 1e-6};
    assert_int_equal(wr_rough_series_load_params(write_csv(write_series, &d), &p, &s, &err), WR_OK);
    assert_true(fabs(s->dt_s - 25e-6) < 1e-15);
    wr_rough_series_destroy(s);
    /* an unknown unit is refused naming the header */
    series_spec e = {"t_s,roughness_in", "%.6f", 10, 0.001, 0, 0, 0};
    assert_int_equal(wr_rough_series_load_params(write_csv(write_series, &e), &p, &s, &err),
                     WR_EFORMAT);
    printf("  -> %s\n", err.msg);
    assert_non_null(strstr(err.msg, "roughness_in"));
    unlink(tmp_path);
}

static void nonuniform_is_refused_or_resampled_and_gaps_refused(void **state)
{
    (void)state;
    wr_error err = {0};
    wr_rough_series *s = NULL;
    wr_rough_load_params p;
    wr_rough_load_params_default(&p);
    p.speed_m_s = 1.0;
    /* a 30 % jitter written with 9 decimals: not rounding */
    series_spec j = {"x_m,roughness_m", "%.9f", 2000, 0.0005, 0.3, 0.02, 1e-6};
    const char *path = write_csv(write_series, &j);
    assert_int_equal(wr_rough_series_load_params(path, &p, &s, &err), WR_EFORMAT);
    printf("  -> %s\n", err.msg);
    assert_non_null(strstr(err.msg, ":4:")); /* comment, header, sample 0, 1: line 4 */
    assert_non_null(strstr(err.msg, "--resample"));
    p.resample = 1;
    assert_int_equal(wr_rough_series_load_params(path, &p, &s, &err), WR_OK);
    assert_true(s->resampled && s->max_dev_rel > 0.3 && s->max_dev_rel < 0.61);
    /* the spline through the jittered samples of a 20 mm sine (40 samples per wavelength)
     * against the sine on the uniform grid */
    double worst = 0;
    for (size_t i = 0; i < s->n; i++)
        worst = fmax(worst, fabs(s->r_m[i] - 1e-6 * sin(2 * M_PI * (double)i * 0.0005 / 0.02)));
    printf("  resampled: max |r - sine| = %.3g of the amplitude (max interval deviation %.3g)\n",
           worst / 1e-6, s->max_dev_rel);
    assert_true(worst < 1e-4 * 1e-6);
    wr_rough_series_destroy(s);
    /* a gap of 3 intervals is refused even with resample */
    FILE *fp = fopen(path, "w");
    fprintf(fp, "x_m,roughness_m\n");
    for (int i = 0; i < 40; i++)
        if (i < 10 || i > 12) fprintf(fp, "%.6f,0\n", 0.001 * i);
    fclose(fp);
    assert_int_equal(wr_rough_series_load_params(path, &p, &s, &err), WR_EFORMAT);
    printf("  -> %s\n", err.msg);
    assert_non_null(strstr(err.msg, "gap"));
    /* numbers too coarse to tell: "0.001" beside "0.0025" at a 1 mm step */
    p.resample = 0;
    fp = fopen(path, "w");
    fprintf(fp, "x_m,roughness_m\n0,0\n0.001,0\n0.0025,0\n0.003,0\n0.004,0\n");
    fclose(fp);
    assert_int_equal(wr_rough_series_load_params(path, &p, &s, &err), WR_EFORMAT);
    printf("  -> %s\n", err.msg);
    assert_non_null(strstr(err.msg, "too few digits"));
    /* whereas a %g-written uniform grid (0.001 ... exact) loads */
    fp = fopen(path, "w");
    fprintf(fp, "x_m,roughness_m\n0,0\n0.001,0\n0.002,0\n0.003,0\n0.004,0\n");
    fclose(fp);
    assert_int_equal(wr_rough_series_load_params(path, &p, &s, &err), WR_OK);
    wr_rough_series_destroy(s);
    unlink(path);
}

/* A profile in memory: n samples at dx, lines filled by the caller. */
static wr_rough_profile *profile_new(size_t n, double dx, int lines)
{
    wr_rough_profile *p = calloc(1, sizeof *p);
    p->n = n;
    p->dx_m = dx;
    p->n_lines = lines;
    for (int l = 0; l < lines; l++) {
        p->r_m[l] = calloc(n, sizeof(double));
        snprintf(p->name[l], sizeof p->name[l], "line%d", l + 1);
    }
    return p;
}

static void sine_gives_its_rms_level_in_its_band(void **state)
{
    (void)state;
    wr_error err = {0};
    const double dx = 0.25e-3, A = 10e-6;
    const size_t n = 5013; /* 1.25 m: no wavelength below holds a whole number of cycles */
    const double lams[] = {0.05, 0.02, 0.01, 0.005, 0.0025, 0.0016};
    wr_profile_analysis_params pp;
    wr_profile_analysis_params_default(&pp);
    for (size_t k = 0; k < sizeof lams / sizeof *lams; k++) {
        wr_rough_profile *p = profile_new(n, dx, 1);
        /* the band-centre wavelength, a slope and an offset (removed by the detrend) */
        wr_band b;
        assert_int_equal(wr_band_nearest(1.0 / lams[k], 3, &b, &err), WR_OK);
        const double lam = 1.0 / b.centre_Hz;
        for (size_t i = 0; i < n; i++)
            p->r_m[0][i] = 3e-6 + 2e-6 * (double)i / (double)n +
                           A * sin(2 * M_PI * (double)i * dx / lam + 0.3);
        wr_profile_spectrum ps;
        assert_int_equal(wr_rough_profile_analyse(p, &pp, &ps, &err), WR_OK);
        int hit = -1;
        for (int j = 0; j < ps.n_bands; j++)
            if (fabs(ps.lambda_centre_m[j] / lam - 1.0) < 1e-9) hit = j;
        assert_true(hit >= 0);
        const double want = 20 * log10(A / sqrt(2.0) / 1e-6);
        double next = -INFINITY;
        for (int j = 0; j < ps.n_bands; j++)
            if (j != hit) next = fmax(next, ps.level_dB_re_1um[j]);
        printf("  lambda %6.2f mm (label %g mm): %.4f dB (want %.4f), next band %.1f dB\n",
               1e3 * lam, 1e3 * ps.lambda_nominal_m[hit], ps.level_dB_re_1um[hit], want, next);
        assert_true(fabs(ps.level_dB_re_1um[hit] - want) <= 0.2);
        assert_true(next < want - 30.0);
        wr_rough_profile_destroy(p);
    }
}

static void synthesised_roughness_of_a_known_spectrum_is_recovered(void **state)
{
    (void)state;
    wr_error err = {0};
    wr_rough_spectrum *iso = NULL;
    assert_int_equal(wr_rough_spectrum_builtin("iso3095", NULL, &iso, &err), WR_OK);
    /* at V = 1 m/s frequency is wavenumber: bands 1/lambda from 10 1/m (100 mm) to 630 1/m
     * (1.6 mm); 4 lines (seeds 11..14) of 5 m at 0.1 mm */
    wr_band_spectrum bs;
    assert_int_equal(wr_rough_to_bands(iso, 1.0, 10.0, 630.0, &bs, NULL, &err), WR_OK);
    wr_synth_params sp;
    wr_synth_params_default(&sp);
    sp.df_Hz = 0.2;     /* 5 m */
    sp.fs_Hz = 10000.0; /* 0.1 mm */
    sp.low_cutoff_Hz = 0.0;
    const int L = 4;
    wr_rough_profile *p = profile_new(50000, 1e-4, L);
    for (int l = 0; l < L; l++) {
        sp.seed = 11u + (uint32_t)l;
        wr_rough_series *r = NULL;
        assert_int_equal(wr_rough_synth(&bs, &sp, &r, &err), WR_OK);
        memcpy(p->r_m[l], r->r_m, p->n * sizeof(double));
        wr_rough_series_destroy(r);
    }
    printf("  seeds 11..14\n");
    wr_profile_analysis_params pp;
    wr_profile_analysis_params_default(&pp);
    pp.lambda_min_m = 1.6e-3;
    pp.lambda_max_m = 0.1;
    wr_profile_spectrum ps;
    assert_int_equal(wr_rough_profile_analyse(p, &pp, &ps, &err), WR_OK);
    assert_int_equal(ps.n_bands, bs.bands.n);
    double worst = 0, worst_line = 0;
    for (int j = 0; j < ps.n_bands; j++) {
        const int b = j; /* both ascend in wavenumber (ps: longest wavelength first) */
        const double d = ps.level_dB_re_1um[j] - bs.level_dB[b];
        worst = fmax(worst, fabs(d));
        for (int l = 0; l < L; l++)
            worst_line = fmax(worst_line, fabs(ps.line_dB_re_1um[l][j] - bs.level_dB[b]));
    }
    printf("  %d bands: averaged within %.3f dB of the spectrum (single lines %.3f dB)\n",
           ps.n_bands, worst, worst_line);
    assert_true(worst <= 1.0);
    /* energy against level averaging: two lines 6.02 dB apart */
    for (size_t i = 0; i < p->n; i++) p->r_m[1][i] = 2.0 * p->r_m[0][i];
    p->n_lines = 2;
    assert_int_equal(wr_rough_profile_analyse(p, &pp, &ps, &err), WR_OK);
    const double e = ps.level_dB_re_1um[3];
    pp.average = WR_PROFILE_AVERAGE_LEVEL;
    assert_int_equal(wr_rough_profile_analyse(p, &pp, &ps, &err), WR_OK);
    const double lv = ps.level_dB_re_1um[3], l1 = ps.line_dB_re_1um[0][3];
    assert_true(fabs(lv - (l1 + 10 * log10(4.0) / 2)) < 1e-9);
    assert_true(fabs(e - (l1 + 10 * log10(2.5))) < 1e-9);
    p->n_lines = L;
    /* the averaged spectrum as a spectrum file's data */
    wr_rough_spectrum *as = NULL;
    assert_int_equal(wr_profile_spectrum_to_spectrum(&ps, "measured", &as, &err), WR_OK);
    assert_true(as->domain == WR_ROUGH_WAVELENGTH && (int)as->n == ps.n_bands &&
                as->x[0] < as->x[as->n - 1]);
    wr_rough_spectrum_destroy(as);
    wr_rough_profile_destroy(p);
    wr_rough_spectrum_destroy(iso);
}

static void profile_file_and_refusals(void **state)
{
    (void)state;
    wr_error err = {0};
    if (tmp_path[0]) unlink(tmp_path);
    snprintf(tmp_path, sizeof tmp_path, "/tmp/wrsim_test_meas_XXXXXX");
    int fd = mkstemp(tmp_path);
    FILE *fp = fdopen(fd, "w");
    fprintf(fp, "x_mm,left_um,centre_um,right_mm\n");
    for (int i = 0; i < 4000; i++)
        fprintf(fp, "%.2f,%.5f,%.5f,%.8f\n", 0.25 * i, 10 * sin(2 * M_PI * 0.25 * i / 10.0), 0.0,
                1e-3 * 5 * sin(2 * M_PI * 0.25 * i / 40.0));
    fclose(fp);
    wr_rough_load_params lp;
    wr_rough_load_params_default(&lp);
    wr_rough_profile *p = NULL;
    assert_int_equal(wr_rough_profile_load(tmp_path, &lp, &p, &err), WR_OK);
    assert_int_equal(p->n_lines, 3);
    assert_string_equal(p->name[2], "right");
    assert_true(fabs(p->dx_m - 0.25e-3) < 1e-15);
    assert_true(fabs(p->r_m[2][10] - 5e-6 * sin(2 * M_PI * 2.5 / 40.0)) < 1e-11);
    assert_true(fabs(p->r_m[0][10] - 10e-6 * sin(2 * M_PI * 2.5 / 10.0)) < 1e-11);
    wr_profile_analysis_params pp;
    wr_profile_analysis_params_default(&pp);
    wr_profile_spectrum ps;
    assert_int_equal(wr_rough_profile_analyse(p, &pp, &ps, &err), WR_OK);
    printf("  %d bands %g .. %g mm from a 1 m profile at 0.25 mm\n", ps.n_bands,
           1e3 * ps.lambda_nominal_m[0], 1e3 * ps.lambda_nominal_m[ps.n_bands - 1]);
    assert_true(fabs(ps.lambda_nominal_m[0] - 0.1) < 1e-12);      /* 8 cycles of the longest */
    assert_true(fabs(ps.lambda_nominal_m[ps.n_bands - 1] - 0.0008) < 1e-12); /* > 2 samples */
    wr_rough_profile_destroy(p);
    /* the profile reader judges rounding too: x in metres with 4 decimals at a 0.25 mm step */
    fp = fopen(tmp_path, "w");
    fprintf(fp, "x_m,a_um,b_um\n");
    for (int i = 0; i < 2001; i++) fprintf(fp, "%.4f,%.3f,0\n", 0.00025 * i, sin(0.05 * i));
    fclose(fp);
    assert_int_equal(wr_rough_profile_load(tmp_path, &lp, &p, &err), WR_OK);
    assert_true(fabs(p->dx_m - 0.00025) < 1e-12 && !p->resampled && p->n == 2001);
    wr_rough_profile_destroy(p);
    pp.lambda_min_m = 0.5;
    p = profile_new(100, 1e-3, 1);
    assert_int_equal(wr_rough_profile_analyse(p, &pp, &ps, &err), WR_EINVAL);
    printf("  -> %s\n", err.msg);
    assert_non_null(strstr(err.msg, "no 1/3-octave band"));
    wr_rough_profile_destroy(p);
    fp = fopen(tmp_path, "w");
    fprintf(fp, "t_s,a_um\n0,0\n1,0\n");
    fclose(fp);
    assert_int_equal(wr_rough_profile_load(tmp_path, &lp, &p, &err), WR_EFORMAT);
    assert_non_null(strstr(err.msg, "x_m or x_mm"));
    fp = fopen(tmp_path, "w");
    fprintf(fp, "x_m,a_um,b\n0,0,0\n1,0,0\n");
    fclose(fp);
    assert_int_equal(wr_rough_profile_load(tmp_path, &lp, &p, &err), WR_EFORMAT);
    printf("  -> %s\n", err.msg);
    assert_non_null(strstr(err.msg, "'b'"));
    fp = fopen(tmp_path, "w");
    fprintf(fp, "x_m,a_um,b_um\n0,0,0\n1,0\n");
    fclose(fp);
    assert_int_equal(wr_rough_profile_load(tmp_path, &lp, &p, &err), WR_EFORMAT);
    printf("  -> %s\n", err.msg);
    assert_non_null(strstr(err.msg, ":3:"));
    unlink(tmp_path);
}

static void cnossos_tables_both_ways(void **state)
{
    (void)state;
    wr_error err = {0};
    /* a row read through the spectrum vocabulary equals the table row */
    const struct { const char *name, *row; int table; } pairs[] = {
        {"cnossos-rail", "cnossos:4", WR_CNOSSOS_RAIL_ROUGHNESS},
        {"cnossos-rail:3", "cnossos:3", WR_CNOSSOS_RAIL_ROUGHNESS},
        {"cnossos-wheel:5", "cnossos:5", WR_CNOSSOS_WHEEL_ROUGHNESS}};
    for (size_t k = 0; k < sizeof pairs / sizeof *pairs; k++) {
        wr_cnossos_row a, b;
        assert_int_equal(wr_cnossos_roughness_row_load(pairs[k].table, pairs[k].name, NULL, &a,
                                                       &err), WR_OK);
        assert_int_equal(wr_cnossos_row_load(pairs[k].table, pairs[k].row, NULL, &b, &err), WR_OK);
        double worst = 0;
        for (int j = 0; j < WR_CNOSSOS_NLAMBDA; j++)
            worst = fmax(worst, fabs(a.value_dB[j] - b.value_dB[j]));
        printf("  %s vs %s: max |dL| = %.3g dB\n", pairs[k].name, pairs[k].row, worst);
        assert_true(worst < 1e-9);
    }
    /* and a table row as a spectrum maps to the same frequency bands as the file */
    wr_band_spectrum x, y;
    assert_int_equal(wr_random_spectrum_bands("cnossos-rail:4", NULL, 30.0, 50, 5000, &x, NULL,
                                              &err), WR_OK);
    assert_int_equal(wr_random_spectrum_bands("cnossos-rail", NULL, 30.0, 50, 5000, &y, NULL,
                                              &err), WR_OK);
    for (int b = 0; b < x.bands.n; b++) assert_true(fabs(x.level_dB[b] - y.level_dB[b]) < 1e-9);
    wr_rough_spectrum *s = NULL;
    assert_int_equal(wr_rough_spectrum_builtin("cnossos-rail:x", NULL, &s, &err), WR_EINVAL);
    printf("  -> %s\n", err.msg);
    assert_int_equal(wr_rough_spectrum_builtin("cnossos-wheel:99", NULL, &s, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "99"));
    /* a frequency-domain spectrum is no CNOSSOS roughness row */
    wr_cnossos_row r;
    assert_int_equal(wr_cnossos_roughness_row_load(WR_CNOSSOS_RAIL_ROUGHNESS, "corrugated", NULL,
                                                   &r, &err), WR_EINVAL);
    printf("  -> %s\n", err.msg);
    assert_non_null(strstr(err.msg, "frequency domain"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(rounded_and_unit_named_records_load_with_their_step),
        cmocka_unit_test(nonuniform_is_refused_or_resampled_and_gaps_refused),
        cmocka_unit_test(sine_gives_its_rms_level_in_its_band),
        cmocka_unit_test(synthesised_roughness_of_a_known_spectrum_is_recovered),
        cmocka_unit_test(profile_file_and_refusals),
        cmocka_unit_test(cnossos_tables_both_ways),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
