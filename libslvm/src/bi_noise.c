/* bi_noise.c — noise, pnoise, cellnoise and random.
 *
 * Gradient noise after Perlin's "improved noise" (2002): a hashed gradient
 * at each lattice corner, dotted with the offset to the point, blended with
 * the quintic fade 6t^5 - 15t^4 + 10t^3.  Instead of a permutation table the
 * corner's gradient comes from an integer hash of its lattice coordinates,
 * so any integer cell (also near 1e6 or beyond 2^31, where coordinates wrap
 * modulo 2^32) gets a well-mixed gradient and periodic noise is the same
 * function with coordinates taken modulo the period.  The lattice split is
 * done in double (exact for any float), the rest in float with no
 * contraction into fused multiply-adds, so results are bit-identical on
 * every IEEE machine.
 */
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#endif

#include "bi.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

uint32_t slvm_hash32(uint32_t a, uint32_t b)
{
    uint32_t h = a * 0x9E3779B1u ^ (b + 0x7F4A7C15u + (a << 6) + (a >> 2));
    h ^= h >> 16;
    h *= 0x85EBCA6Bu;
    h ^= h >> 13;
    h *= 0xC2B2AE35u;
    h ^= h >> 16;
    return h;
}

float slvm_hash_unit(uint32_t h)
{
    return (float)(h >> 8) * (1.0f / 16777216.0f);
}

/* An integral double modulo 2^32: through int64 (exact) when it fits, else
   fmod (slow, only for |x| >= 2^62). */
static uint32_t lattice(double fl)
{
    if (fl > -4.6e18 && fl < 4.6e18)
        return (uint32_t)(uint64_t)(int64_t)fl;
    fl = fmod(fl, 4294967296.0);
    if (fl < 0)
        fl += 4294967296.0;
    return (uint32_t)fl;
}

/* The lattice cell of x (floor, as a 32-bit integer modulo 2^32) and the
   offset in [0, 1).  Non-finite x lands in cell 0 with offset 0. */
static uint32_t cell(float x, float *frac)
{
    double d = (double)x, fl;
    if (!(d == d) || d > 1e300 || d < -1e300) {
        *frac = 0.0f;
        return 0;
    }
    fl = floor(d);
    *frac = (float)(d - fl);
    if (*frac >= 1.0f) /* d - fl rounds to 1 for tiny negative d */
        *frac = 0.99999994f;
    return lattice(fl);
}

/* The period as an integer: round(p), 0 when not periodic. */
static uint32_t period(float p)
{
    double r = floor((double)p + 0.5);
    if (!(r >= 1.0))
        return 0;
    if (r > 4294967295.0)
        return 0;
    return (uint32_t)r;
}

/* For pnoise the cell must be reduced modulo the period from the true
   (signed) floor, not from the value already taken modulo 2^32. */
static uint32_t pcell(float x, float *frac, uint32_t p)
{
    double d = (double)x, fl, m;
    if (!p)
        return cell(x, frac);
    if (!(d == d) || d > 1e300 || d < -1e300) {
        *frac = 0.0f;
        return 0;
    }
    fl = floor(d);
    *frac = (float)(d - fl);
    if (*frac >= 1.0f)
        *frac = 0.99999994f;
    if (fl > -4.6e18 && fl < 4.6e18) {
        int64_t r = (int64_t)fl % (int64_t)p;
        return (uint32_t)(r < 0 ? r + (int64_t)p : r);
    }
    m = fmod(fl, (double)p);
    if (m < 0)
        m += (double)p;
    return (uint32_t)m;
}

static float fade(float t)
{
    return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f);
}

static float lerp(float t, float a, float b)
{
    return a + t * (b - a);
}

static uint32_t corner1(uint32_t x, uint32_t seed)
{
    return slvm_hash32(x, seed);
}
static uint32_t corner2(uint32_t x, uint32_t y, uint32_t seed)
{
    return slvm_hash32(slvm_hash32(x, seed), y);
}
static uint32_t corner3(uint32_t x, uint32_t y, uint32_t z, uint32_t seed)
{
    return slvm_hash32(slvm_hash32(slvm_hash32(x, seed), y), z);
}
static uint32_t corner4(uint32_t x, uint32_t y, uint32_t z, uint32_t w, uint32_t seed)
{
    return slvm_hash32(slvm_hash32(slvm_hash32(slvm_hash32(x, seed), y), z), w);
}

/* Gradients: 1D one of 16 slopes in [-1, 1]; 2D the 8 directions of a
   square's edges and diagonals; 3D the 12 cube edges (Perlin 2002, 4 of
   them twice); 4D the 32 tesseract edges. */
static float grad1(uint32_t h, float x)
{
    float g = (float)((h >> 28) & 7u) * (1.0f / 8.0f) + 0.125f;
    return (h & 0x80000000u) ? -g * x : g * x;
}
/* As tables of coefficients (0 and +-1), so a corner costs a multiply-add
   and no unpredictable branch; the sums are the same as the spelled-out
   "x + y" forms bit for bit (the zero terms add +-0). */
static const float G2[8][2] = {{1, 1}, {-1, 1}, {1, -1}, {-1, -1}, {1, 0}, {-1, 0}, {0, 1}, {0, -1}};
static const float G3[16][3] = {
    {1, 1, 0}, {-1, 1, 0}, {1, -1, 0}, {-1, -1, 0}, {1, 0, 1}, {-1, 0, 1}, {1, 0, -1}, {-1, 0, -1},
    {0, 1, 1}, {0, -1, 1}, {0, 1, -1}, {0, -1, -1}, {1, 1, 0}, {0, -1, 1}, {-1, 1, 0}, {0, -1, -1},
};
/* 4D: the tesseract's 32 edges: axis k >> 3 is zero, bits 0-2 negate the others */
static const float G4[32][4] = {
    {0, 1, 1, 1}, {0, -1, 1, 1}, {0, 1, -1, 1}, {0, -1, -1, 1},
    {0, 1, 1, -1}, {0, -1, 1, -1}, {0, 1, -1, -1}, {0, -1, -1, -1},
    {1, 0, 1, 1}, {-1, 0, 1, 1}, {1, 0, -1, 1}, {-1, 0, -1, 1},
    {1, 0, 1, -1}, {-1, 0, 1, -1}, {1, 0, -1, -1}, {-1, 0, -1, -1},
    {1, 1, 0, 1}, {-1, 1, 0, 1}, {1, -1, 0, 1}, {-1, -1, 0, 1},
    {1, 1, 0, -1}, {-1, 1, 0, -1}, {1, -1, 0, -1}, {-1, -1, 0, -1},
    {1, 1, 1, 0}, {-1, 1, 1, 0}, {1, -1, 1, 0}, {-1, -1, 1, 0},
    {1, 1, -1, 0}, {-1, 1, -1, 0}, {1, -1, -1, 0}, {-1, -1, -1, 0},
};

static float grad2(uint32_t h, float x, float y)
{
    const float *g = G2[h >> 29];
    return g[0] * x + g[1] * y;
}
static float grad3(uint32_t h, float x, float y, float z)
{
    const float *g = G3[h >> 28];
    return g[0] * x + g[1] * y + g[2] * z;
}
static float grad4(uint32_t h, float x, float y, float z, float w)
{
    const float *g = G4[h >> 27];
    return g[0] * x + g[1] * y + g[2] * z + g[3] * w;
}

/* Scales bringing each dimension's signed noise to about [-1, 1]; measured
   by dense sampling (tests/libslvm/test_builtins_noise.c checks the range),
   the final clamp only guards the far tails. */
#ifndef S1
#define S1 2.0f
#define S2 1.1f
#define S3 1.0f
#define S4 0.8f
#endif

static float to_unit(float s)
{
    float r = 0.5f + 0.5f * s;
    return r < 0.0f ? 0.0f : (r > 1.0f ? 1.0f : r);
}

static float snoise1(uint32_t X0, uint32_t X1, float fx, uint32_t seed)
{
    float u = fade(fx);
    return S1 * lerp(u, grad1(corner1(X0, seed), fx), grad1(corner1(X1, seed), fx - 1.0f));
}

static float snoise2(const uint32_t X[2], const uint32_t Y[2], float fx, float fy, uint32_t seed)
{
    float u = fade(fx), v = fade(fy);
    float n00 = grad2(corner2(X[0], Y[0], seed), fx, fy);
    float n10 = grad2(corner2(X[1], Y[0], seed), fx - 1.0f, fy);
    float n01 = grad2(corner2(X[0], Y[1], seed), fx, fy - 1.0f);
    float n11 = grad2(corner2(X[1], Y[1], seed), fx - 1.0f, fy - 1.0f);
    return S2 * lerp(v, lerp(u, n00, n10), lerp(u, n01, n11));
}

static float snoise3(const uint32_t X[2], const uint32_t Y[2], const uint32_t Z[2], float fx, float fy,
                     float fz, uint32_t seed)
{
    float u = fade(fx), v = fade(fy), w = fade(fz);
    float gx[2], gy[2], gz[2], n[2][2][2];
    int i, j, k;
    gx[0] = fx, gx[1] = fx - 1.0f;
    gy[0] = fy, gy[1] = fy - 1.0f;
    gz[0] = fz, gz[1] = fz - 1.0f;
    /* corner3 hashes x, then y, then z: share the partial hashes */
    for (i = 0; i < 2; i++) {
        uint32_t hx = corner1(X[i], seed);
        for (j = 0; j < 2; j++) {
            uint32_t hxy = slvm_hash32(hx, Y[j]);
            for (k = 0; k < 2; k++)
                n[k][j][i] = grad3(slvm_hash32(hxy, Z[k]), gx[i], gy[j], gz[k]);
        }
    }
    return S3 * lerp(w, lerp(v, lerp(u, n[0][0][0], n[0][0][1]), lerp(u, n[0][1][0], n[0][1][1])),
                     lerp(v, lerp(u, n[1][0][0], n[1][0][1]), lerp(u, n[1][1][0], n[1][1][1])));
}

static float snoise4(const uint32_t X[2], const uint32_t Y[2], const uint32_t Z[2], const uint32_t W[2],
                     float fx, float fy, float fz, float fw, uint32_t seed)
{
    float u = fade(fx), v = fade(fy), s = fade(fz), t = fade(fw);
    float gx[2], gy[2], gz[2], gw[2], n[2][2][2][2], a[2];
    int i, j, k, l;
    gx[0] = fx, gx[1] = fx - 1.0f;
    gy[0] = fy, gy[1] = fy - 1.0f;
    gz[0] = fz, gz[1] = fz - 1.0f;
    gw[0] = fw, gw[1] = fw - 1.0f;
    for (i = 0; i < 2; i++) {
        uint32_t hx = corner1(X[i], seed);
        for (j = 0; j < 2; j++) {
            uint32_t hxy = slvm_hash32(hx, Y[j]);
            for (k = 0; k < 2; k++) {
                uint32_t hxyz = slvm_hash32(hxy, Z[k]);
                for (l = 0; l < 2; l++)
                    n[l][k][j][i] = grad4(slvm_hash32(hxyz, W[l]), gx[i], gy[j], gz[k], gw[l]);
            }
        }
    }
    for (l = 0; l < 2; l++)
        a[l] = lerp(s, lerp(v, lerp(u, n[l][0][0][0], n[l][0][0][1]), lerp(u, n[l][0][1][0], n[l][0][1][1])),
                    lerp(v, lerp(u, n[l][1][0][0], n[l][1][0][1]), lerp(u, n[l][1][1][0], n[l][1][1][1])));
    return S4 * lerp(t, a[0], a[1]);
}

/* Next lattice coordinate, wrapping at the period (p == 0: modulo 2^32). */
static uint32_t next(uint32_t c, uint32_t p)
{
    return p ? (c + 1u == p ? 0u : c + 1u) : c + 1u;
}

float slvm_pnoise1(float x, float px, uint32_t seed)
{
    uint32_t p = period(px);
    float fx;
    uint32_t X0 = pcell(x, &fx, p);
    return to_unit(snoise1(X0, next(X0, p), fx, seed));
}

float slvm_pnoise2(float x, float y, float px, float py, uint32_t seed)
{
    uint32_t P[2], X[2], Y[2];
    float fx, fy;
    P[0] = period(px), P[1] = period(py);
    X[0] = pcell(x, &fx, P[0]), X[1] = next(X[0], P[0]);
    Y[0] = pcell(y, &fy, P[1]), Y[1] = next(Y[0], P[1]);
    return to_unit(snoise2(X, Y, fx, fy, seed));
}

float slvm_pnoise3(float x, float y, float z, float px, float py, float pz, uint32_t seed)
{
    uint32_t P[3], X[2], Y[2], Z[2];
    float fx, fy, fz;
    P[0] = period(px), P[1] = period(py), P[2] = period(pz);
    X[0] = pcell(x, &fx, P[0]), X[1] = next(X[0], P[0]);
    Y[0] = pcell(y, &fy, P[1]), Y[1] = next(Y[0], P[1]);
    Z[0] = pcell(z, &fz, P[2]), Z[1] = next(Z[0], P[2]);
    return to_unit(snoise3(X, Y, Z, fx, fy, fz, seed));
}

float slvm_pnoise4(float x, float y, float z, float w, float px, float py, float pz, float pw,
                   uint32_t seed)
{
    uint32_t P[4], X[2], Y[2], Z[2], W[2];
    float fx, fy, fz, fw;
    P[0] = period(px), P[1] = period(py), P[2] = period(pz), P[3] = period(pw);
    X[0] = pcell(x, &fx, P[0]), X[1] = next(X[0], P[0]);
    Y[0] = pcell(y, &fy, P[1]), Y[1] = next(Y[0], P[1]);
    Z[0] = pcell(z, &fz, P[2]), Z[1] = next(Z[0], P[2]);
    W[0] = pcell(w, &fw, P[3]), W[1] = next(W[0], P[3]);
    return to_unit(snoise4(X, Y, Z, W, fx, fy, fz, fw, seed));
}

float slvm_noise1(float x, uint32_t seed)
{
    float fx;
    uint32_t X0 = cell(x, &fx);
    return to_unit(snoise1(X0, X0 + 1u, fx, seed));
}

float slvm_noise2(float x, float y, uint32_t seed)
{
    uint32_t X[2], Y[2];
    float fx, fy;
    X[0] = cell(x, &fx), X[1] = X[0] + 1u;
    Y[0] = cell(y, &fy), Y[1] = Y[0] + 1u;
    return to_unit(snoise2(X, Y, fx, fy, seed));
}

float slvm_noise3(float x, float y, float z, uint32_t seed)
{
    uint32_t X[2], Y[2], Z[2];
    float fx, fy, fz;
    X[0] = cell(x, &fx), X[1] = X[0] + 1u;
    Y[0] = cell(y, &fy), Y[1] = Y[0] + 1u;
    Z[0] = cell(z, &fz), Z[1] = Z[0] + 1u;
    return to_unit(snoise3(X, Y, Z, fx, fy, fz, seed));
}

float slvm_noise4(float x, float y, float z, float w, uint32_t seed)
{
    uint32_t X[2], Y[2], Z[2], W[2];
    float fx, fy, fz, fw;
    X[0] = cell(x, &fx), X[1] = X[0] + 1u;
    Y[0] = cell(y, &fy), Y[1] = Y[0] + 1u;
    Z[0] = cell(z, &fz), Z[1] = Z[0] + 1u;
    W[0] = cell(w, &fw), W[1] = W[0] + 1u;
    return to_unit(snoise4(X, Y, Z, W, fx, fy, fz, fw, seed));
}

/* cellnoise: a hash of the cell, a different seed space from noise's. */
#define CELL_SEED 0x63656C6Cu

float slvm_cellnoise1(float x, uint32_t seed)
{
    float f;
    return slvm_hash_unit(corner1(cell(x, &f), seed ^ CELL_SEED));
}

float slvm_cellnoise2(float x, float y, uint32_t seed)
{
    float f;
    uint32_t X = cell(x, &f), Y = cell(y, &f);
    return slvm_hash_unit(corner2(X, Y, seed ^ CELL_SEED));
}

float slvm_cellnoise3(float x, float y, float z, uint32_t seed)
{
    float f;
    uint32_t X = cell(x, &f), Y = cell(y, &f), Z = cell(z, &f);
    return slvm_hash_unit(corner3(X, Y, Z, seed ^ CELL_SEED));
}

float slvm_cellnoise4(float x, float y, float z, float w, uint32_t seed)
{
    float f;
    uint32_t X = cell(x, &f), Y = cell(y, &f), Z = cell(z, &f), W = cell(w, &f);
    return slvm_hash_unit(corner4(X, Y, Z, W, seed ^ CELL_SEED));
}

/* ---- grid wrappers ----
 * The argument shapes of builtins.def: noise/cellnoise (float), (float,
 * float), (point), (point, float); pnoise the same followed by the periods.
 * The result's components use seeds 0, 1, 2 (a float result is component 0
 * of the colour/point result at the same place). */

enum { FAM_NOISE, FAM_PNOISE, FAM_CELL };

/* The coordinate streams of a call: up to 4 floats (x y z w) and as many
   periods, each a pointer and a point stride, resolved once per call. */
typedef struct streams {
    const float *p[4];
    int st[4];
    int n;
} streams;

static void add_streams(const slvm_exec *ex, const slvm_val *a, streams *s)
{
    int nc = bi_ncomp(a) == 3 ? 3 : 1;
    for (int c = 0; c < nc && s->n < 4; c++) {
        s->p[s->n] = bi_c(ex, a, c);
        s->st[s->n++] = bi_st(a);
    }
}

/* One loop per result component and dimension, the kernel called with
   the point's coordinates (no per-point dispatch). */
static void family(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs, int fam)
{
    streams x, per;
    int nc = bi_ncomp(ret), nfix = fam == FAM_PNOISE ? nargs / 2 : nargs;
    memset(&x, 0, sizeof x);
    memset(&per, 0, sizeof per);
    for (int k = 0; k < nfix; k++)
        add_streams(ex, &args[k], &x);
    for (int k = nfix; k < nargs; k++)
        add_streams(ex, &args[k], &per);
    if (x.n < 1 || (fam == FAM_PNOISE && per.n != x.n)) {
        slvm_exec_fail(ex, "noise: unexpected arguments");
        return;
    }
#define X_(d) x.p[d][i * x.st[d]]
#define P_(d) per.p[d][i * per.st[d]]
#define LOOP(expr)                                    \
    for (int c = 0; c < nc && c < 3; c++) {           \
        float *r = bi_c(ex, ret, c);                  \
        uint32_t seed = (uint32_t)c;                  \
        BI_FOR(ex, ret, i) r[i] = (expr);             \
    }                                                 \
    break
    switch (fam * 4 + x.n - 1) {
    case FAM_NOISE * 4 + 0: LOOP(slvm_noise1(X_(0), seed));
    case FAM_NOISE * 4 + 1: LOOP(slvm_noise2(X_(0), X_(1), seed));
    case FAM_NOISE * 4 + 2: LOOP(slvm_noise3(X_(0), X_(1), X_(2), seed));
    case FAM_NOISE * 4 + 3: LOOP(slvm_noise4(X_(0), X_(1), X_(2), X_(3), seed));
    case FAM_PNOISE * 4 + 0: LOOP(slvm_pnoise1(X_(0), P_(0), seed));
    case FAM_PNOISE * 4 + 1: LOOP(slvm_pnoise2(X_(0), X_(1), P_(0), P_(1), seed));
    case FAM_PNOISE * 4 + 2: LOOP(slvm_pnoise3(X_(0), X_(1), X_(2), P_(0), P_(1), P_(2), seed));
    case FAM_PNOISE * 4 + 3:
        LOOP(slvm_pnoise4(X_(0), X_(1), X_(2), X_(3), P_(0), P_(1), P_(2), P_(3), seed));
    case FAM_CELL * 4 + 0: LOOP(slvm_cellnoise1(X_(0), seed));
    case FAM_CELL * 4 + 1: LOOP(slvm_cellnoise2(X_(0), X_(1), seed));
    case FAM_CELL * 4 + 2: LOOP(slvm_cellnoise3(X_(0), X_(1), X_(2), seed));
    default: LOOP(slvm_cellnoise4(X_(0), X_(1), X_(2), X_(3), seed));
    }
#undef LOOP
#undef X_
#undef P_
}

BI_FORWARD(bi_noise, family, FAM_NOISE)
BI_FORWARD(bi_pnoise, family, FAM_PNOISE)
BI_FORWARD(bi_cellnoise, family, FAM_CELL)

/* random(): uniform in [0, 1) per component and point, the same numbers for
   the same scene whatever the thread count or the order grids are shaded in.
   A value is a hash of
     - the run: the exec and its grid (n and P at three points, so the
       renderer computes P when a shader calls random: bi_table.c), and k,
       the number of random() calls this run has made before (two calls, or
       two iterations of a loop, differ);
     - the point: its index and its P;
     - the component.
   A uniform result (`uniform float r = random()`, slc's CONTEXT rows) takes
   one number per grid.  The run counts live in a small per-thread table,
   one entry per exec seen lately: a light's run during the surface's
   illuminance has its own count and does not reset the surface's.  Known
   limit: two runs in a row of one exec over bit-identical P are taken for
   one run (the second continues the count). */
typedef struct rnd_run {
    const slvm_exec *ex;
    uint32_t grid;       /* hash of the grid the exec runs */
    uint32_t k;          /* random() calls made in that run */
} rnd_run;

#define RND_RUNS 8
typedef struct rnd_state {
    rnd_run run[RND_RUNS];
    unsigned next;       /* slot the next new exec replaces */
} rnd_state;

static pthread_key_t rnd_key;
static pthread_once_t rnd_once = PTHREAD_ONCE_INIT;
static int rnd_key_ok;

static void rnd_key_init(void) { rnd_key_ok = pthread_key_create(&rnd_key, free) == 0; }

static uint32_t fbits(float x)
{
    uint32_t u;
    memcpy(&u, &x, sizeof u);
    return u;
}

/* P of point i (component c), zero when P is not bound. */
static float pos(const slvm_val *P, int i, int c, int n)
{
    if (!P || !P->f)
        return 0;
    return P->f[(size_t)c * (P->varying ? (size_t)n : 1u) + (P->varying ? (size_t)i : 0u)];
}

static uint32_t grid_key(const slvm_exec *ex, const slvm_val *P)
{
    int n = ex->n, at[3] = {0, n / 2, n - 1};
    uint32_t h = slvm_hash32(0x67726964u, (uint32_t)n);
    for (int j = 0; j < 3; j++)
        for (int c = 0; c < 3; c++)
            h = slvm_hash32(h, fbits(pos(P, at[j], c, n)));
    return h;
}

/* The stream of this call: (grid, k) of the exec's run, k advanced. */
static uint32_t run_stream(const slvm_exec *ex, uint32_t grid)
{
    static uint32_t fallback;   /* no thread-local storage: still the same sequence each process */
    pthread_once(&rnd_once, rnd_key_init);
    rnd_state *st = rnd_key_ok ? pthread_getspecific(rnd_key) : NULL;
    if (!st && rnd_key_ok) {
        st = calloc(1, sizeof *st);
        if (st && pthread_setspecific(rnd_key, st) != 0) {
            free(st);
            st = NULL;
        }
    }
    if (!st)
        return slvm_hash32(grid, fallback++);
    rnd_run *r = NULL;
    for (int j = 0; j < RND_RUNS; j++)
        if (st->run[j].ex == ex)
            r = &st->run[j];
    if (!r) {
        r = &st->run[st->next];
        st->next = (st->next + 1) % RND_RUNS;
        r->ex = ex;
        r->grid = grid + 1;   /* anything but grid: a new run */
    }
    if (r->grid != grid) {
        r->grid = grid;
        r->k = 0;
    }
    return slvm_hash32(grid, r->k++);
}

float slvm_random_at(uint32_t stream, uint32_t point, uint32_t comp)
{
    return slvm_hash_unit(slvm_hash32(slvm_hash32(stream, 0x72616E64u + comp), point));
}

void bi_random(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs)
{
    int nc = bi_ncomp(ret), n = ex->n;
    const slvm_val *P = slvm_exec_global(ex, SLVM_G_P);
    uint32_t stream = run_stream(ex, grid_key(ex, P));
    (void)args, (void)nargs;
    if (!ret->varying) {
        for (int c = 0; c < nc; c++)
            bi_c(ex, ret, c)[0] = slvm_random_at(stream, 0xFFFFFFFFu, (uint32_t)c);
        return;
    }
    for (int c = 0; c < nc; c++) {
        float *r = bi_c(ex, ret, c);
        BI_FOR(ex, ret, i) {
            uint32_t pt = slvm_hash32((uint32_t)i, fbits(pos(P, i, 0, n)));
            pt = slvm_hash32(slvm_hash32(pt, fbits(pos(P, i, 1, n))), fbits(pos(P, i, 2, n)));
            r[i] = slvm_random_at(stream, pt, (uint32_t)c);
        }
    }
}
