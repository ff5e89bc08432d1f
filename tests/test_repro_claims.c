/*
 * The claims regression test (issue 10): wr_repro_run in quick mode (2 realisations, seeds
 * 1 and 2, every figure) against the answer file tests/data/claims_answer.csv, so that a
 * change that flips a verdict of TM 852's 17 claims, or moves one of the numbers behind a
 * verdict, fails CI.
 *
 * Answer file: one row per (claim, quantity): id,quantity,verdict,value,rel_tol,abs_tol.
 * A row passes when the claim's verdict is the expected one and
 *     |wrsim - value| <= max(rel_tol |value|, abs_tol)
 * (NaN expects NaN: e.g. "no peak"). Every claim must appear in the file and every quantity a
 * claim reports must have a row, so a new quantity cannot slip in unchecked.
 * Tolerances used: 1e-6 relative (abs 1e-9) for every value. The quick study is
 * deterministic (fixed seeds, results independent of the thread count, the SIMD batches
 * bit-identical to scalar runs), so this only absorbs last-digit differences between
 * compilers and libm versions; a real model change moves these values by far more.
 *
 * To regenerate the file after an intended change:
 *     build/tests/test_repro_claims --write tests/data/claims_answer.csv
 * and review the diff (every changed line is a changed paper result).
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

#include "wrsim.h"

#define ANSWER WRSIM_TEST_DIR "/data/claims_answer.csv"
#define REL_TOL 1e-6
#define ABS_TOL 1e-9

static wr_repro_result *run_quick(void)
{
    wr_repro_options o;
    wr_repro_options_default(&o);
    o.quick = 1;
    wr_repro_result *r = NULL;
    wr_error err = {0};
    int rc = wr_repro_run(&o, NULL, NULL, &r, &err);
    if (rc) print_message("wr_repro_run: %s\n", err.msg);
    assert_int_equal(rc, WR_OK);
    assert_non_null(r);
    return r;
}

static int write_answers(const char *path)
{
    wr_repro_result *r = run_quick();
    FILE *fp = fopen(path, "w");
    if (!fp) return 1;
    fprintf(fp, "id,quantity,verdict,value,rel_tol,abs_tol\n");
    for (int i = 0; i < WR_REPRO_NCLAIMS; i++) {
        const wr_repro_claim *k = &r->claims[i];
        for (int j = 0; j < k->nvalues; j++)
            fprintf(fp, "%d,%s,%s,%.17g,%g,%g\n", k->id, k->values[j].name,
                    wr_repro_verdict_str(k->verdict), k->values[j].value, REL_TOL, ABS_TOL);
    }
    wr_repro_result_destroy(r);
    return fclose(fp) != 0;
}

typedef struct answer {
    int id;
    char quantity[64], verdict[32];
    double value, rel_tol, abs_tol;
} answer;

/* The answer file's rows (at most max); -1 if it cannot be read or a row is malformed. */
static int read_answers(const char *path, answer *a, int max)
{
    FILE *fp = fopen(path, "r");
    if (!fp) return -1;
    char line[512];
    int n = 0, lineno = 0;
    while (fgets(line, sizeof line, fp)) {
        if (++lineno == 1) continue; /* header */
        if (n == max) break;
        char val[64];
        answer *x = &a[n];
        if (sscanf(line, "%d,%63[^,],%31[^,],%63[^,],%lf,%lf", &x->id, x->quantity, x->verdict, val,
                   &x->rel_tol, &x->abs_tol) != 6) {
            print_message("%s:%d: malformed row: %s", path, lineno, line);
            fclose(fp);
            return -1;
        }
        x->value = strtod(val, NULL); /* accepts "nan" */
        n++;
    }
    fclose(fp);
    return n;
}

static int matches(double got, const answer *x)
{
    if (isnan(x->value)) return isnan(got);
    return fabs(got - x->value) <= fmax(x->rel_tol * fabs(x->value), x->abs_tol);
}

static void every_claim_verdict_and_value_matches_the_answer_file(void **state)
{
    (void)state;
    static answer a[WR_REPRO_NCLAIMS * WR_REPRO_MAXVALUES];
    int na = read_answers(ANSWER, a, (int)(sizeof a / sizeof *a));
    assert_true(na > 0);
    wr_repro_result *r = run_quick();
    int bad = 0, seen[WR_REPRO_NCLAIMS + 1] = {0};
    for (int i = 0; i < na; i++) {
        const wr_repro_claim *k = wr_repro_claim_get(r, a[i].id);
        if (!k) {
            print_message("row %d: no claim %d\n", i + 2, a[i].id);
            bad++;
            continue;
        }
        seen[k->id] = 1;
        const char *v = wr_repro_verdict_str(k->verdict);
        double got = wr_repro_claim_value(k, a[i].quantity);
        int vok = !strcmp(v, a[i].verdict), nok = matches(got, &a[i]);
        if (!vok || !nok) bad++;
        print_message("%s claim %2d %-40s %-8s %.10g (expected %s %.10g)\n",
                      vok && nok ? "ok  " : "FAIL", k->id, a[i].quantity, v, got, a[i].verdict,
                      a[i].value);
    }
    /* every claim is checked, and every quantity a claim reports has its row */
    for (int i = 0; i < WR_REPRO_NCLAIMS; i++) {
        const wr_repro_claim *k = &r->claims[i];
        if (!seen[k->id]) {
            print_message("FAIL claim %d has no row in %s\n", k->id, ANSWER);
            bad++;
        }
        for (int j = 0; j < k->nvalues; j++) {
            int found = 0;
            for (int m = 0; m < na && !found; m++)
                found = a[m].id == k->id && !strcmp(a[m].quantity, k->values[j].name);
            if (!found) {
                print_message("FAIL claim %d quantity %s has no row in %s\n", k->id,
                              k->values[j].name, ANSWER);
                bad++;
            }
        }
    }
    wr_repro_result_destroy(r);
    assert_int_equal(bad, 0);
}

int main(int argc, char **argv)
{
    if (argc == 3 && !strcmp(argv[1], "--write")) return write_answers(argv[2]);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_claim_verdict_and_value_matches_the_answer_file),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
