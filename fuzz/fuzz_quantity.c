/* Fuzz target: the number-with-unit parser of the CLI (cli/util.c wr_cli_quantity: "25kN",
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
        if (wr_cli_quantity(text, (wr_qty)q, &v, msg, sizeof msg) != 0)
            FUZZ_CHECK(msg[0] != '\0' && memchr(msg, '\0', sizeof msg));
        (void)wr_cli_unit((wr_qty)q);
    }
    free(text);
    return 0;
}
