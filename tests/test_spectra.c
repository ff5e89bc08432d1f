/*
 * The spectra module's provenance rule (wr_random_spectrum_tm852) and the input checks of
 * wr_sim_check_contact_step and wr_pole_mode at their edges:
 *   - a '+' term counts as a reconstructed TM 852 spectrum by its name or file name only
 *     ("corrugated", ".../extreme.csv", "corrugated+iso3095"), not by a substring
 *     ("my/extreme_site.csv", "iso3095", "extremely");
 *   - the contact-step check refuses dt <= 0, a non-positive mass and a negative K_t, each
 *     message naming the quantity and its unit; K_t = 0 (no contact stiffness) passes;
 *   - a pole at 0 has f = 0 Hz and zeta = NaN (undefined), as lti.h says.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

#include "wrsim.h"

static void tm852_by_term_name(void **state)
{
    (void)state;
    const char *yes[] = {"corrugated", "tread-braked", "intermediate", "extreme",
                         "data/roughness/extreme.csv", "corrugated+iso3095",
                         "iso3095+./x/tread-braked.csv", "extreme.csv"};
    const char *no[] = {"iso3095", "my/extreme_site.csv", "extremely", "cnossos-disc+iso3095",
                        "corrugated2.csv", "", "x/corrugated/other.csv"};
    for (size_t i = 0; i < sizeof yes / sizeof *yes; i++)
        assert_int_equal(wr_random_spectrum_tm852(yes[i]), 1);
    for (size_t i = 0; i < sizeof no / sizeof *no; i++)
        assert_int_equal(wr_random_spectrum_tm852(no[i]), 0);
    assert_int_equal(wr_random_spectrum_tm852(NULL), 0);
}

static void contact_step_refuses_bad_input(void **state)
{
    (void)state;
    wr_error err = {0};
    assert_int_equal(wr_sim_check_contact_step(1e9, 600, 0.0, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "dt = 0 s"));
    assert_int_equal(wr_sim_check_contact_step(1e9, 600, -1e-5, &err), WR_EINVAL);
    assert_int_equal(wr_sim_check_contact_step(1e9, 0.0, 1e-5, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "M_w = 0 kg"));
    assert_int_equal(wr_sim_check_contact_step(-1.0, 600, 1e-5, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "K_t = -1 N/m"));
    assert_int_equal(wr_sim_check_contact_step(NAN, 600, 1e-5, &err), WR_EINVAL);
    assert_int_equal(wr_sim_check_contact_step(0.0, 600, 1e-5, &err), WR_OK);
}

static void pole_at_zero(void **state)
{
    (void)state;
    double f = 1, z = 0;
    wr_pole_mode(0.0, &f, &z);
    assert_true(f == 0.0);
    assert_true(isnan(z));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(tm852_by_term_name),
        cmocka_unit_test(contact_step_refuses_bad_input),
        cmocka_unit_test(pole_at_zero),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
