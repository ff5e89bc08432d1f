/*
 * wr_track_json describes the track from the track alone (the spec it was built from,
 * wr_track_get_spec): the model name and kind, the fit's orders equal to wr_track_tf's, the
 * length protocol (cap too small: WR_EINVAL with the whole length in *len, then the full text
 * in a buffer of len + 1), a NULL track refused, and wr_track_kind_name of each model class.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "wrsim.h"

static void json_of_a_continuous_track(void **state)
{
    (void)state;
    wr_error err = {0};
    wr_track_spec ts;
    wr_track_spec_default(&ts);
    char name[] = "continuous"; /* the track keeps its own copy of the name */
    ts.model = name;
    wr_track *t = NULL;
    assert_int_equal(wr_track_create(&ts, &t, &err), WR_OK);
    name[0] = 'X';
    assert_string_equal(wr_track_get_spec(t)->model, "continuous");
    size_t len = 0;
    char small[8];
    assert_int_equal(wr_track_json(t, small, sizeof small, &len, &err), WR_EINVAL);
    assert_true(len > sizeof small && strlen(small) == sizeof small - 1);
    char buf[8192];
    assert_true(len < sizeof buf);
    size_t len2 = 0;
    assert_int_equal(wr_track_json(t, buf, len + 1, &len2, &err), WR_OK);
    assert_int_equal(len2, len);
    assert_int_equal(strlen(buf), len);
    assert_non_null(strstr(buf, "{\"track\": \"continuous\""));
    assert_non_null(strstr(buf, "\"kind\": \"continuous\""));
    assert_string_equal(wr_track_kind_name("mdof"), "rational");
    assert_string_equal(wr_track_kind_name("my/fit.JSON"), "saved fit");
    assert_string_equal(wr_track_kind_name("rail.csv"), "measured");
    assert_string_equal(wr_track_kind_name("discrete"), "discrete");
    char orders[64];
    snprintf(orders, sizeof orders, "\"m\": %d, \"n\": %d", wr_track_tf(t)->m, wr_track_tf(t)->n);
    assert_non_null(strstr(buf, orders));
    wr_track_destroy(t);
    assert_int_equal(wr_track_json(NULL, buf, sizeof buf, NULL, &err), WR_EINVAL);
    assert_non_null(strstr(err.msg, "no track"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(json_of_a_continuous_track)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
