/* bi_math.c — the math builtins (RI Spec 3.2 §15.1): trigonometry, powers,
 * rounding, mod, min/max/clamp/mix, step/smoothstep, componentwise on any
 * float or triple type.
 *
 * Domain rules (no NaN from a finite argument): asin/acos clamp to [-1, 1];
 * sqrt of a negative is 0; pow of a negative base with a non-integer
 * exponent is 0; mod(a, 0) is 0; log of a non-positive argument follows C
 * (-inf / NaN), since no finite answer is right.
 */
#include "bi.h"

#include <float.h>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define BI_X86 1
#endif

#define BI_PI 3.14159265358979323846

float slvm_k_mod(float a, float b)
{
    double r;
    float f;
    if (b == 0.0f)
        return 0.0f;
    r = (double)a - (double)b * floor((double)a / (double)b);
    f = (float)r;
    /* the [0, b) representative even when rounding lands on b */
    if (b > 0.0f ? f >= b : f <= b)
        f = nextafterf(b, 0.0f);
    if (b > 0.0f ? f < 0.0f : f > 0.0f)
        f = 0.0f;
    return f;
}

float slvm_k_pow(float x, float y)
{
    if (x < 0.0f && floorf(y) != y)
        return 0.0f;
    return powf(x, y);
}

float slvm_k_smoothstep(float lo, float hi, float x)
{
    float t;
    if (x < lo)
        return 0.0f;
    if (x >= hi)
        return 1.0f;
    t = (x - lo) / (hi - lo);
    return t * t * (3.0f - 2.0f * t);
}

#ifdef BI_X86
/* One body per vector width; the tail (and all of x on other CPUs) goes
   through sqrtf, which gives the same bits as the instruction. */
__attribute__((target("avx512f"))) static void sqrt_avx512(float *x, int n)
{
    int i = 0;
    for (; i + 16 <= n; i += 16)
        _mm512_storeu_ps(x + i, _mm512_sqrt_ps(_mm512_loadu_ps(x + i)));
    for (; i < n; i++)
        x[i] = sqrtf(x[i]);
}

__attribute__((target("avx"))) static void sqrt_avx(float *x, int n)
{
    int i = 0;
    for (; i + 8 <= n; i += 8)
        _mm256_storeu_ps(x + i, _mm256_sqrt_ps(_mm256_loadu_ps(x + i)));
    for (; i < n; i++)
        x[i] = sqrtf(x[i]);
}

static void sqrt_sse2(float *x, int n)
{
    int i = 0;
    for (; i + 4 <= n; i += 4)
        _mm_storeu_ps(x + i, _mm_sqrt_ps(_mm_loadu_ps(x + i)));
    for (; i < n; i++)
        x[i] = sqrtf(x[i]);
}
#endif

void slvm_k_sqrt_n(float *x, int n)
{
#ifdef BI_X86
    /* __builtin_cpu_supports reads what libgcc's constructor found: a load
       and a test per call, no state of our own to race on */
    if (__builtin_cpu_supports("avx512f"))
        sqrt_avx512(x, n);
    else if (__builtin_cpu_supports("avx"))
        sqrt_avx(x, n);
    else
        sqrt_sse2(x, n);
#else
    for (int i = 0; i < n; i++)
        x[i] = sqrtf(x[i]);
#endif
}

static float clamp1(float x)
{
    return x < -1.0f ? -1.0f : (x > 1.0f ? 1.0f : x);
}

static float sign(float x)
{
    return x > 0.0f ? 1.0f : (x < 0.0f ? -1.0f : 0.0f);
}

BI_MAP1(bi_radians, X * (float)(BI_PI / 180.0))
BI_MAP1(bi_degrees, X * (float)(180.0 / BI_PI))
BI_MAP1(bi_sin, sinf(X))
BI_MAP1(bi_cos, cosf(X))
BI_MAP1(bi_tan, tanf(X))
BI_MAP1(bi_asin, asinf(clamp1(X)))
BI_MAP1(bi_acos, acosf(clamp1(X)))
BI_MAP1(bi_atan, atanf(X))
BI_MAP2(bi_atan2, atan2f(X, Y))
BI_MAP1(bi_exp, expf(X))
BI_MAP1(bi_sqrt, X > 0.0f ? sqrtf(X) : 0.0f)
BI_MAP1(bi_inversesqrt, 1.0f / sqrtf(X > 0.0f ? X : 0.0f))
BI_MAP1(bi_log, logf(X))
BI_MAP2(bi_log2, logf(X) / logf(Y))
BI_MAP2(bi_pow, slvm_k_pow(X, Y))
BI_MAP1(bi_abs, fabsf(X))
BI_MAP1(bi_sign, sign(X))
BI_MAP1(bi_floor, floorf(X))
BI_MAP1(bi_ceil, ceilf(X))
BI_MAP1(bi_round, roundf(X))
BI_MAP2(bi_mod, slvm_k_mod(X, Y))
BI_MAP3(bi_clamp, X < Y ? Y : (X > Z ? Z : X))
BI_MAP3(bi_mix, X * (1.0f - Z) + Y * Z)
BI_MAP2(bi_step, Y < X ? 0.0f : 1.0f)
BI_MAP3(bi_smoothstep, slvm_k_smoothstep(X, Y, Z))

/* min and max take two or more values of the result's type. */
static void minmax(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs, int want_max)
{
    int nc = bi_ncomp(ret);
    for (int c = 0; c < nc; c++) {
        float *r = bi_c(ex, ret, c);
        const float *a = bi_c(ex, &args[0], c);
        int sa = bi_st(&args[0]);
        BI_FOR(ex, ret, i) r[i] = a[i * sa];
        for (int k = 1; k < nargs; k++) {
            const float *b = bi_c(ex, &args[k], c);
            int sb = bi_st(&args[k]);
            if (want_max) {
                BI_FOR(ex, ret, i) r[i] = b[i * sb] > r[i] ? b[i * sb] : r[i];
            } else {
                BI_FOR(ex, ret, i) r[i] = b[i * sb] < r[i] ? b[i * sb] : r[i];
            }
        }
    }
}

BI_FORWARD(bi_min, minmax, 0)
BI_FORWARD(bi_max, minmax, 1)

