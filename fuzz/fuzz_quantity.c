/* Fuzz target: the number-with-unit parser of the CLI (cli/opt.c cli_quantity: "25kN",
 * "100km/h", "10um"), for every quantity kind. */
#include "cli.h"
#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = fuzz_as_string(data, size, 256);
    if (!text) return 0;
    for (int q = Q_NUMBER; q <= Q_MASS_PM; q++) {
        double v = 0.0;
        char msg[256];
        msg[0] = '\0';
        if (cli_quantity(text, (cli_qty)q, &v, msg, sizeof msg) != 0)
            FUZZ_CHECK(msg[0] != '\0' && memchr(msg, '\0', sizeof msg));
        (void)cli_unit((cli_qty)q);
    }
    free(text);
    return 0;
}
