/* Fuzz target: option values as the CLI parses them (cli/util.c cli_parse): a list option
 * ("--track-b 1,2,3", with units), a number with a unit, an integer, a flag; the input is the
 * value of one of them, chosen by its first byte. */
#include "cli.h"
#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1) return 0;
    char *val = fuzz_as_string(data + 1, size - 1, 8192);
    if (!val) return 0;
    static const cli_cmd cmd = {"fuzz", "[options]", "fuzz target", NULL};
    cli_dlist list = {0}, loads = {0};
    double x = 0.0;
    int n = 0, flag = 0;
    cli_optset s = {0};
    cli_opt_add(&s, (cli_opt){"list", OPT_DLIST, Q_NUMBER, &list, "A,B", "a list", NULL});
    cli_opt_add(&s, (cli_opt){"loads", OPT_DLIST, Q_FORCE, &loads, "N,N", "a list of forces", NULL});
    cli_opt_add(&s, (cli_opt){"speed", OPT_DOUBLE, Q_SPEED, &x, "M/S", "a speed", NULL});
    cli_opt_add(&s, (cli_opt){"count", OPT_INT, Q_NUMBER, &n, "N", "an integer", NULL});
    cli_opt_add(&s, (cli_opt){"flag", OPT_FLAG, Q_NUMBER, &flag, NULL, "a flag", NULL});
    static const char *const names[4] = {"--list", "--loads", "--speed", "--count"};
    char opt[32];
    snprintf(opt, sizeof opt, "%s", names[data[0] & 3]);
    char *argv[4] = {(char *)"fuzz", opt, val, NULL};
    int ex = 0;
    int rc = cli_parse(&cmd, &s, 3, argv, &ex);
    /* Found by this target (reported; cli/util.c is not changed here): the first pass of
     * cli_parse() takes a VALUE "-h"/"--help" as --help (ex = 1) and a value "--case=F" as
     * a case file (WR_EXIT_FAIL when F cannot be opened). */
    FUZZ_CHECK(rc == 0 || rc == WR_EXIT_USAGE || rc == WR_EXIT_FAIL);
    if (rc == 0 && !ex && (data[0] & 3) < 2) {
        const cli_dlist *l = (data[0] & 3) == 0 ? &list : &loads;
        FUZZ_CHECK(l->n >= 1 && l->n <= WR_DLIST_MAX);
    }
    free(val);
    return 0;
}
