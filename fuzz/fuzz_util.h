/*
 * Helpers shared by the fuzz targets (fuzz/README.md). Each target defines
 * LLVMFuzzerTestOneInput(); built with clang -fsanitize=fuzzer it is a libFuzzer binary, built
 * with replay_main.c (any compiler) it replays files through the same function.
 *
 * The file readers take a path, so the input is put in an anonymous memory file (memfd) and
 * its /proc/self/fd path is passed: no disk traffic, a fresh file each call.
 * FUZZ_CHECK(cond) traps when an invariant of a successful parse fails, so that a parser
 * that accepts an input and returns a wrong result is a finding like a crash.
 */
#ifndef WRSIM_FUZZ_UTIL_H
#define WRSIM_FUZZ_UTIL_H

#ifndef _GNU_SOURCE
#define _GNU_SOURCE /* memfd_create */
#endif
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define FUZZ_CHECK(cond)                                                                     \
    do {                                                                                     \
        if (!(cond)) {                                                                       \
            fprintf(stderr, "fuzz invariant failed: %s (%s:%d)\n", #cond, __FILE__, __LINE__); \
            abort();                                                                         \
        }                                                                                    \
    } while (0)

/* The input as a file: returns its path (valid until the next call). */
static inline const char *fuzz_as_file(const uint8_t *data, size_t size)
{
    static int fd = -1;
    static char path[64];
    if (fd < 0) {
        fd = memfd_create("wrsim-fuzz", 0);
        if (fd < 0) abort();
        snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
    }
    if (ftruncate(fd, 0) != 0) abort();
    size_t off = 0;
    while (off < size) {
        ssize_t w = pwrite(fd, data + off, size - off, (off_t)off);
        if (w <= 0) abort();
        off += (size_t)w;
    }
    return path;
}

/* The input as a NUL-terminated string of at most max bytes (a copy; free() it), or NULL
 * if it holds a NUL byte or is longer (then the target skips it). */
static inline char *fuzz_as_string(const uint8_t *data, size_t size, size_t max)
{
    if (size > max || memchr(data, '\0', size)) return NULL;
    char *s = malloc(size + 1);
    if (!s) abort();
    memcpy(s, data, size);
    s[size] = '\0';
    return s;
}

#endif
