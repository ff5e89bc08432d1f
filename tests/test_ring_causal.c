/* The causal-damping checks of tests/test_ring.c (its section 4) as their own executable, so
 * that CTest runs the two in parallel. */
#define RING_CAUSAL_TESTS 1
#pragma GCC diagnostic ignored "-Wunused-function"
#include "test_ring.c"
