/*
 * The impact specs of wrsim impact, --joint step:H[:GAP] and --dip D:L: the library's parser
 * (wrsim/noise.h wr_impact_parse, wr_impact_describe) in the shape the fuzz target
 * (fuzz/fuzz_impact_spec.c) calls (cli.h cli_impact_spec).
 */
#include <stdio.h>

#include "cli.h"

int cli_impact_spec(const char *joint, const char *dip, wr_impact *imp, char *what, size_t nw,
                    char *msg, size_t n)
{
    wr_error err = {0};
    if (wr_impact_parse(joint, dip, imp, &err)) {
        snprintf(msg, n, "%s", err.msg);
        return -1;
    }
    wr_impact_describe(imp, what, nw);
    return 0;
}
