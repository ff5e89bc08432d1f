/*
 * The impact specs of wrsim impact (cli/cmd_impact.c): --joint step:H[:GAP] and --dip D:L,
 * lengths with units (cli.h cli_impact_spec). A file of its own so that the fuzz target
 * (fuzz/fuzz_impact_spec.c) links it without the command.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"

/* "A[:B]" with both quantities in metres (suffixes allowed); B optional (NAN). */
static int two_lengths(const char *text, double *a, double *b, char *msg, size_t n)
{
    char buf[128];
    if (strlen(text) >= sizeof buf) {
        snprintf(msg, n, "'%.40s...' too long", text);
        return -1;
    }
    snprintf(buf, sizeof buf, "%s", text);
    char *c = strchr(buf, ':');
    *b = NAN;
    if (c) {
        *c = '\0';
        if (cli_quantity(c + 1, Q_LENGTH, b, msg, n)) return -1;
    }
    return cli_quantity(buf, Q_LENGTH, a, msg, n);
}

int cli_impact_spec(const char *joint, const char *dip, wr_impact *imp, char *what, size_t nw,
                    char *msg, size_t n)
{
    char m[256];
    if (joint) {
        if (strncmp(joint, "step:", 5) != 0) {
            snprintf(msg, n, "--joint %.60s: expected step:H[:GAP], e.g. step:2mm or "
                     "step:-1mm:10mm", joint);
            return -1;
        }
        double h, g;
        if (two_lengths(joint + 5, &h, &g, m, sizeof m)) {
            snprintf(msg, n, "--joint %.60s: %s", joint, m);
            return -1;
        }
        imp->kind = WR_IMPACT_JOINT;
        imp->joint.height_m = h;
        if (!isnan(g)) imp->joint.gap_m = g;
        snprintf(what, nw, "step joint %+.3g mm, gap %.3g mm", 1e3 * h, 1e3 * imp->joint.gap_m);
    }
    if (dip) {
        double d, L;
        if (two_lengths(dip, &d, &L, m, sizeof m) || isnan(L)) {
            snprintf(msg, n, "--dip %.60s: expected D:L, e.g. 1mm:0.6m%s%s", dip,
                     isnan(L) ? "" : ": ", isnan(L) ? "" : m);
            return -1;
        }
        imp->kind = WR_IMPACT_DIP;
        imp->dip = (wr_dip){d, L};
        imp->dip_with_joint = joint != NULL;
        size_t w = (size_t)snprintf(what, nw, "dipped joint %.3g mm over %.3g m", 1e3 * d, L);
        if (joint && w < nw)
            snprintf(what + w, nw - w, " with a %+.3g mm step", 1e3 * imp->joint.height_m);
    }
    return 0;
}
