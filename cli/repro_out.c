/*
 * Files of the `wrsim reproduce` result set. The directory itself is a cli_outdir
 * (cli/outdir.c): built in DIR.tmp.XXXXXX, renamed into place only when complete, replacing
 * only an earlier result set (marker REPRO_MARKER) or an empty directory.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "repro.h"

int repro_dir_begin(repro_ctx *c)
{
    if (cli_outdir_open(&c->od, c->out_dir, REPRO_MARKER, REPRO_CMD)) return -1;
    snprintf(c->dir, sizeof c->dir, "%s", c->od.tmp);
    return 0;
}

int repro_dir_commit(repro_ctx *c)
{
    if (cli_outdir_commit(&c->od, REPRO_CMD)) {
        c->dir[0] = '\0';
        return -1;
    }
    snprintf(c->dir, sizeof c->dir, "%s", c->out_dir);
    return 0;
}

void repro_dir_abort(repro_ctx *c)
{
    cli_outdir_abort(&c->od);
    c->dir[0] = '\0';
}

FILE *repro_open(repro_ctx *c, const char *name)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", c->dir, name);
    FILE *fp = fopen(path, "w");
    if (!fp) {
        cli_error(REPRO_CMD, "cannot write '%s': %s", path, strerror(errno));
        c->io_failed = 1;
    }
    return fp;
}

int repro_close(repro_ctx *c, FILE *fp)
{
    if (!fp) return -1;
    int bad = ferror(fp);
    if (fclose(fp) != 0) bad = 1;
    if (bad) {
        cli_error(REPRO_CMD, "write error in '%s': %s", c->dir, strerror(errno));
        c->io_failed = 1;
        return -1;
    }
    return 0;
}

unsigned char *repro_slurp(const repro_ctx *c, const char *name, size_t *len)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", c->dir, name);
    FILE *fp = fopen(path, "rb");
    if (!fp) return NULL;
    unsigned char *buf = NULL;
    size_t n = 0, cap = 0;
    for (;;) {
        if (n == cap) {
            cap = cap ? 2 * cap : 65536;
            unsigned char *nb = realloc(buf, cap);
            if (!nb) {
                free(buf);
                fclose(fp);
                return NULL;
            }
            buf = nb;
        }
        size_t r = fread(buf + n, 1, cap - n, fp);
        n += r;
        if (r == 0) break;
    }
    int bad = ferror(fp);
    fclose(fp);
    if (bad) {
        free(buf);
        return NULL;
    }
    *len = n;
    return buf;
}

void repro_csv_field(FILE *fp, const char *s)
{
    if (!strpbrk(s, ",\"\n")) {
        fputs(s, fp);
        return;
    }
    fputc('"', fp);
    for (; *s; s++) {
        if (*s == '"') fputc('"', fp);
        fputc(*s, fp);
    }
    fputc('"', fp);
}

void repro_base64(FILE *fp, const unsigned char *buf, size_t len)
{
    static const char T[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    size_t i = 0;
    for (; i + 2 < len; i += 3) {
        unsigned v = (unsigned)buf[i] << 16 | (unsigned)buf[i + 1] << 8 | buf[i + 2];
        fputc(T[v >> 18], fp);
        fputc(T[(v >> 12) & 63], fp);
        fputc(T[(v >> 6) & 63], fp);
        fputc(T[v & 63], fp);
    }
    if (i < len) {
        unsigned v = (unsigned)buf[i] << 16 | (i + 1 < len ? (unsigned)buf[i + 1] << 8 : 0u);
        fputc(T[v >> 18], fp);
        fputc(T[(v >> 12) & 63], fp);
        fputc(i + 1 < len ? T[(v >> 6) & 63] : '=', fp);
        fputc('=', fp);
    }
}
