/* The batch kernels the VM's speed rests on give the same floats as the
 * scalar kernels they stand for, on whichever vector path this CPU takes
 * (slvm_k_sqrt_n: SSE2 / AVX / AVX-512; slvm_k_normalize_n: the
 * target_clones copies): every length 1..200 (vector bodies and tails) and
 * the hard cases (zero, tiny, huge, denormal, inf, NaN, negative zero). */
#include "testutil.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "bi_kernels.h"

static uint32_t rng = 12345;

static uint32_t next(void)
{
    rng = rng * 1664525u + 1013904223u;
    return rng;
}

/* Random floats over many magnitudes, with the hard values mixed in. */
static float sample(void)
{
    static const float hard[] = {0.0f, -0.0f, 1e-30f, 1e-20f, 3e-39f, 1e-45f, 1e15f, 1e19f,
                                 3e38f, -3e38f, INFINITY, -INFINITY, NAN, 1.0f, -1.0f};
    uint32_t r = next();
    if (r % 7 == 0)
        return hard[(r >> 8) % (sizeof hard / sizeof hard[0])];
    float m = (float)(next() >> 8) / 16777216.0f * 2.0f - 1.0f;
    int e = (int)((next() >> 8) % 80) - 40;
    return ldexpf(m, e);
}

static int same_bits(float a, float b)
{
    uint32_t x, y;
    memcpy(&x, &a, 4);
    memcpy(&y, &b, 4);
    return x == y || (a != a && b != b);
}

static void test_sqrt_n(void **state)
{
    (void)state;
    float x[256], want[256];
    for (int n = 0; n <= 200; n++) {
        for (int i = 0; i < n; i++) {
            x[i] = fabsf(sample());
            want[i] = sqrtf(x[i]);
        }
        slvm_k_sqrt_n(x, n);
        for (int i = 0; i < n; i++)
            if (!same_bits(x[i], want[i]))
                fail_msg("n %d, i %d: %a, sqrtf %a", n, i, (double)x[i], (double)want[i]);
    }
}

static void test_normalize_n(void **state)
{
    (void)state;
    static float x[300], y[300], z[300];
    for (int n = 0; n <= 200; n++) {
        float w[300][3];
        for (int i = 0; i < n; i++) {
            float v[3] = {sample(), sample(), sample()};
            x[i] = v[0], y[i] = v[1], z[i] = v[2];
            slvm_k_normalize(v, w[i]);
        }
        slvm_k_normalize_n(x, y, z, n);
        for (int i = 0; i < n; i++)
            if (!same_bits(x[i], w[i][0]) || !same_bits(y[i], w[i][1]) || !same_bits(z[i], w[i][2]))
                fail_msg("n %d, i %d: (%a %a %a), scalar (%a %a %a)", n, i, (double)x[i], (double)y[i],
                         (double)z[i], (double)w[i][0], (double)w[i][1], (double)w[i][2]);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sqrt_n),
        cmocka_unit_test(test_normalize_n),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
