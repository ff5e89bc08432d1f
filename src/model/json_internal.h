/*
 * JSON text of the model module's descriptions (wr_track_json, wr_model_json): numbers as
 * %.17g (null when not finite), strings JSON-escaped.
 */
#ifndef WRSIM_MODEL_JSON_INTERNAL_H
#define WRSIM_MODEL_JSON_INTERNAL_H

#include <math.h>
#include <stdio.h>

static inline void json_str(FILE *f, const char *s)
{
    fputc('"', f);
    for (const unsigned char *c = (const unsigned char *)s; *c; c++) {
        if (*c == '"' || *c == '\\') fprintf(f, "\\%c", *c);
        else if (*c < 0x20) fprintf(f, "\\u%04x", *c);
        else fputc(*c, f);
    }
    fputc('"', f);
}

static inline void json_num(FILE *f, double v)
{
    if (isfinite(v)) fprintf(f, "%.17g", v);
    else fputs("null", f);
}

static inline void json_kv(FILE *f, const char *sep, const char *key, double v)
{
    fprintf(f, "%s\"%s\": ", sep, key);
    json_num(f, v);
}

#endif
