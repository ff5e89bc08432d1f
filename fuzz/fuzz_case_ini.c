/* Fuzz target: case files (INI, read with inih through cli/opt.c cli_parse, exactly as
 * `--case FILE` is read), with options of every kind. */
#include "cli.h"
#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_as_file(data, size);
    static const cli_cmd cmd = {"harmonic", "[options]", "fuzz target", NULL};
    cli_dlist list = {0};
    double load = 0.0, freq = 0.0;
    int n = 0, flag = 0;
    const char *str = NULL;
    cli_optset s = {0};
    cli_opt_add(&s, (cli_opt){"load", OPT_DOUBLE, Q_FORCE, &load, "N", "load", NULL});
    cli_opt_add(&s, (cli_opt){"freq", OPT_DOUBLE, Q_FREQ, &freq, "HZ", "frequency", NULL});
    cli_opt_add(&s, (cli_opt){"track-b", OPT_DLIST, Q_NUMBER, &list, "B", "list", NULL});
    cli_opt_add(&s, (cli_opt){"points", OPT_INT, Q_NUMBER, &n, "N", "integer", NULL});
    cli_opt_add(&s, (cli_opt){"track", OPT_STRING, Q_NUMBER, &str, "NAME", "string", NULL});
    cli_opt_add(&s, (cli_opt){"json", OPT_FLAG, Q_NUMBER, &flag, NULL, "flag", NULL});
    char p[64];
    snprintf(p, sizeof p, "%s", path);
    char *argv[4] = {(char *)"harmonic", (char *)"--case", p, NULL};
    int ex = 0;
    int rc = cli_parse(&cmd, &s, 3, argv, &ex);
    FUZZ_CHECK(rc == 0 || rc == WR_EXIT_USAGE || rc == WR_EXIT_FAIL);
    FUZZ_CHECK(list.n >= 0 && list.n <= WR_DLIST_MAX);
    return 0;
}
