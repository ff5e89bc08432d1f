/*
 * JSON save (atomic) and load of a wr_tf (wrsim/fit.h), with cJSON.
 *   {"format": "wrsim-tf", "version": 1, "n": 4, "m": 3, "a": [...], "b": [...],
 *    "units": "H in m/N, s in rad/s"}
 * Coefficients are written with 17 significant digits, so a save/load round trip is exact.
 */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wrsim/atomic.h"
#include "common/textio.h"
#include "fit/fit_internal.h"

static int emit_text(FILE *fp, const void *ctx)
{
    const char *s = ctx;
    return fputs(s, fp) < 0 || fputc('\n', fp) == EOF;
}

int wr_fit_save_tf_json(const char *path, const wr_tf *tf, wr_error *err)
{
    int rc;
    char *text = NULL;
    cJSON *root = NULL, *a = NULL, *b = NULL;
    if ((rc = wr_tf_check(tf, err)))
        return rc;
    root = cJSON_CreateObject();
    a = cJSON_CreateDoubleArray(tf->a, tf->n);
    b = cJSON_CreateDoubleArray(tf->b, tf->m + 1);
    if (!root || !a || !b) {
        cJSON_Delete(a);
        cJSON_Delete(b);
        rc = wr_error_set(err, WR_ENOMEM, "tf JSON: out of memory");
        goto fail;
    }
    cJSON_AddStringToObject(root, "format", "wrsim-tf");
    cJSON_AddNumberToObject(root, "version", 1);
    cJSON_AddNumberToObject(root, "n", tf->n);
    cJSON_AddNumberToObject(root, "m", tf->m);
    cJSON_AddItemToObject(root, "a", a);
    cJSON_AddItemToObject(root, "b", b);
    cJSON_AddStringToObject(root, "units", "H in m/N, s in rad/s");
    text = cJSON_Print(root);
    if (!text) {
        rc = wr_error_set(err, WR_ENOMEM, "tf JSON: out of memory printing");
        goto fail;
    }
    rc = wr_atomic_write(path, emit_text, text, err);
fail:
    free(text);
    cJSON_Delete(root);
    return rc;
}

static int read_array(const cJSON *root, const char *key, int len, double *out,
                      const char *path, wr_error *err)
{
    const cJSON *arr = cJSON_GetObjectItemCaseSensitive(root, key);
    if (!cJSON_IsArray(arr) || cJSON_GetArraySize(arr) != len)
        return wr_error_set(err, WR_EFORMAT, "%s: \"%s\" must be an array of %d numbers", path,
                            key, len);
    int i = 0;
    const cJSON *it;
    cJSON_ArrayForEach(it, arr)
    {
        if (!cJSON_IsNumber(it) || !isfinite(it->valuedouble))
            return wr_error_set(err, WR_EFORMAT, "%s: \"%s\"[%d] is not a finite number", path,
                                key, i);
        out[i++] = it->valuedouble;
    }
    return WR_OK;
}

int wr_fit_load_tf_json(const char *path, wr_tf *tf, wr_error *err)
{
    int rc = WR_OK;
    char *text = NULL;
    cJSON *root = NULL;
    if (!path || !tf)
        return wr_error_set(err, WR_EINVAL, "tf JSON: path and tf must not be NULL");
    size_t len;
    if ((rc = wr_text_read_all(path, WR_TEXT_MAX_JSON_BYTES, &text, &len, err)))
        return rc;
    root = cJSON_Parse(text);
    if (!root) {
        rc = wr_error_set(err, WR_EFORMAT, "%s: not valid JSON", path);
        goto fail;
    }
    const cJSON *fmt = cJSON_GetObjectItemCaseSensitive(root, "format");
    const cJSON *jn = cJSON_GetObjectItemCaseSensitive(root, "n");
    const cJSON *jm = cJSON_GetObjectItemCaseSensitive(root, "m");
    if (!cJSON_IsString(fmt) || strcmp(fmt->valuestring, "wrsim-tf") != 0 ||
        !cJSON_IsNumber(jn) || !cJSON_IsNumber(jm)) {
        rc = wr_error_set(err, WR_EFORMAT, "%s: expected {\"format\": \"wrsim-tf\", \"n\", "
                          "\"m\", \"a\", \"b\"}", path);
        goto fail;
    }
    wr_tf t;
    memset(&t, 0, sizeof t);
    /* orders must be whole numbers: 1.9 is not truncated to 1 */
    double dn = jn->valuedouble, dm = jm->valuedouble;
    if (dn != floor(dn) || dm != floor(dm) || !(fabs(dn) <= 1e6) || !(fabs(dm) <= 1e6)) {
        rc = wr_error_set(err, WR_EFORMAT, "%s: orders \"n\": %.15g, \"m\": %.15g: must be "
                          "whole numbers", path, dn, dm);
        goto fail;
    }
    t.n = (int)dn;
    t.m = (int)dm;
    if (t.n < 1 || t.n > WR_TF_MAX_ORDER || t.m < 0 || t.m >= t.n) {
        rc = wr_error_set(err, WR_EFORMAT, "%s: orders n = %d, m = %d: need 1 <= n <= %d and "
                          "0 <= m < n", path, t.n, t.m, WR_TF_MAX_ORDER);
        goto fail;
    }
    if ((rc = read_array(root, "a", t.n, t.a, path, err)) ||
        (rc = read_array(root, "b", t.m + 1, t.b, path, err)))
        goto fail;
    *tf = t;
fail:
    cJSON_Delete(root);
    free(text);
    return rc;
}
