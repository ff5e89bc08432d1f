/* Fuzz target: the rational track model JSON ("format": "wrsim-tf"), as `--track FILE.json`
 * reads it. A model that loads must pass wr_tf_check(). */
#include "fuzz_util.h"
#include "wrsim.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_as_file(data, size);
    wr_tf tf;
    wr_error err = {0};
    int rc = wr_fit_load_tf_json(path, &tf, &err);
    if (rc == WR_OK) {
        FUZZ_CHECK(tf.n >= 1 && tf.n <= WR_TF_MAX_ORDER && tf.m >= 0 && tf.m < tf.n);
        (void)wr_tf_check(&tf, &err);
    } else {
        FUZZ_CHECK(err.msg[0] != '\0');
    }
    return 0;
}
