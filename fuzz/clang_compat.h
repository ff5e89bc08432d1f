/* Forced include of the clang fuzz build: glibc's <complex.h> defines CMPLX only for GCC
 * (__builtin_complex); clang 14 builds the same value with its complex initialiser list. */
#ifndef CMPLX
#define CMPLX(x, y) ((double _Complex){(x), (y)})
#endif
