/* bi_light.c — ambient, diffuse, specular, specularbrdf, phong (RI Spec 3.2
 * §15.5), over the light list the core runs once per grid
 * (slvm_exec_lights).
 *
 * Each is the spec's illuminance loop written out: for every non-ambient
 * light, the points it reaches (on[i]) and whose surface-to-light vector L
 * lies within PI/2 of N (L.N > 0, the illuminance cone) add
 *     diffuse:  Cl * normalize(L).N
 *     specular: Cl * specularbrdf(normalize(L), N, V, roughness)
 *     phong:    Cl * pow(max(0, R.normalize(L)), size), R = reflect(-V, N)
 * with N and V normalised first.  specularbrdf is the RI Spec's example,
 * H = normalize(L + V), pow(max(0, N.H), 1 / roughness), scaled by
 * SLVM_SPECULAR_EXPONENT_SCALE (1: the spec; 8 gives the exponent Aqsis and
 * BMRT use to mimic PRMan's broader highlights).  Lights whose
 * __nondiffuse (__nonspecular) is set are skipped by diffuse (specular,
 * phong).  ambient() sums Cl of the ambient lights (no illuminate/solar).
 */
/* The batch loops must vectorise (see exec.c). */
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("tree-vectorize", "vect-cost-model=dynamic")
#endif

#include "bi.h"

#ifndef SLVM_SPECULAR_EXPONENT_SCALE
#define SLVM_SPECULAR_EXPONENT_SCALE 1.0f
#endif

static float dot3(const float a[3], const float b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

float slvm_k_specularbrdf(const float L[3], const float N[3], const float V[3], float roughness)
{
    float h[3] = {L[0] + V[0], L[1] + V[1], L[2] + V[2]}, d;
    float r = roughness > 1e-6f ? roughness : 1e-6f;
    slvm_k_normalize(h, h);
    d = dot3(N, h);
    if (!(d > 0.0f))
        return 0.0f;
    return powf(d, SLVM_SPECULAR_EXPONENT_SCALE / r);
}

void bi_ambient(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs)
{
    slvm_light *lights = NULL;
    int nl = slvm_exec_lights(ex, &lights), n = bi_n(ex, ret);
    const unsigned char *mask = bi_wmask(ex, ret);
    float acc[SLVM_CHUNK];
    (void)args, (void)nargs;
    for (int c = 0; c < 3; c++) {
        float *r = bi_c(ex, ret, c);
        for (int i0 = 0; i0 < n; i0 += SLVM_CHUNK) {
            int m = n - i0 < SLVM_CHUNK ? n - i0 : SLVM_CHUNK;
            memset(acc, 0, sizeof acc);
            for (int k = 0; k < nl; k++) {
                const float *cl = lights[k].Cl + (size_t)c * (size_t)ex->n + (size_t)i0;
                if (lights[k].ambient)
                    for (int j = 0; j < m; j++)
                        acc[j] += cl[j];
            }
            bi_scatter(r, acc, i0, m, mask);
        }
    }
}

enum { M_DIFFUSE, M_SPECULAR, M_PHONG };

/* Fills each non-ambient light's Ln = normalize(L) where it reaches (0
 * elsewhere), once a grid (run_lights clears ln_ready).  The exec is one
 * thread's. */
static void ln_fill(const slvm_exec *ex, slvm_light *lights, int nl)
{
    size_t n = (size_t)ex->n;
    for (int k = 0; k < nl; k++) {
        slvm_light *l = &lights[k];
        if (l->ambient || l->ln_ready || !l->Ln)
            continue; /* (no Ln: lights not from run_lights, e.g. a test's) */
        float *x = l->Ln, *y = l->Ln + n, *z = l->Ln + 2 * n;
        memcpy(l->Ln, l->L, 3 * n * sizeof *l->Ln);
        if (l->on) /* a unit stand-in where it does not reach: no slow path */
            for (size_t i = 0; i < n; i++) {
                x[i] = l->on[i] ? x[i] : 1.0f;
                y[i] = l->on[i] ? y[i] : 0.0f;
                z[i] = l->on[i] ? z[i] : 0.0f;
            }
        slvm_k_normalize_n(x, y, z, (int)n);
        if (l->on)
            for (size_t i = 0; i < n; i++) {
                x[i] = l->on[i] ? x[i] : 0.0f;
                y[i] = l->on[i] ? y[i] : 0.0f;
                z[i] = l->on[i] ? z[i] : 0.0f;
            }
        l->ln_ready = 1;
    }
}

/* One chunk of points of diffuse / specular / phong: N (normalised) and,
 * for the highlights, V (normalised) and the exponent argument par; acc
 * gets the sum over the lights.  The per-light loops are the scalar
 * formulas of the file's header in SoA form, same operations in the same
 * order (the same floats); only powf stays a call, in a loop of its own
 * over the points inside the cone. */
typedef struct lchunk {
    int i0, m;
    float N[3][SLVM_CHUNK], V[3][SLVM_CHUNK], par[SLVM_CHUNK];
    float L[3][SLVM_CHUNK], H[3][SLVM_CHUNK], d[SLVM_CHUNK], w[SLVM_CHUNK];
    float acc[3][SLVM_CHUNK];
    unsigned char in[SLVM_CHUNK];
} lchunk;

SLVM_WIDE static void chunk_light(lchunk *q, const slvm_light *l, int model, int lcache, size_t n)
{
    int m = q->m;
    size_t i0 = (size_t)q->i0;
    const float *src = lcache && l->ln_ready ? l->Ln : l->L;
    for (int c = 0; c < 3; c++)
        memcpy(q->L[c], src + (size_t)c * n + i0, (size_t)m * sizeof(float));
    if (!(lcache && l->ln_ready))
        slvm_k_normalize_n(q->L[0], q->L[1], q->L[2], m);
    for (int j = 0; j < m; j++) {
        float d = q->L[0][j] * q->N[0][j] + q->L[1][j] * q->N[1][j] + q->L[2][j] * q->N[2][j];
        /* the light reaches the point, within the illuminance cone (PI/2 about N) */
        q->in[j] = (!l->on || l->on[i0 + (size_t)j]) && d > 0.0f;
        q->d[j] = d;
    }
    if (model == M_DIFFUSE) {
        for (int j = 0; j < m; j++)
            q->w[j] = q->d[j];
    } else if (model == M_SPECULAR) {
        /* slvm_k_specularbrdf: H = normalize(L + V), pow(max(0, N.H), 1 / roughness) */
        for (int c = 0; c < 3; c++)
            for (int j = 0; j < m; j++)
                q->H[c][j] = q->L[c][j] + q->V[c][j];
        slvm_k_normalize_n(q->H[0], q->H[1], q->H[2], m);
        for (int j = 0; j < m; j++)
            q->d[j] = q->N[0][j] * q->H[0][j] + q->N[1][j] * q->H[1][j] + q->N[2][j] * q->H[2][j];
        for (int j = 0; j < m; j++) {
            float r = q->par[j] > 1e-6f ? q->par[j] : 1e-6f;
            q->w[j] = q->in[j] && q->d[j] > 0.0f ? powf(q->d[j], SLVM_SPECULAR_EXPONENT_SCALE / r) : 0.0f;
        }
    } else {
        /* R = reflect(-V, N) = -V - 2 (-V.N) N; pow(max(0, R.L), size) */
        for (int j = 0; j < m; j++) {
            float vx = -q->V[0][j], vy = -q->V[1][j], vz = -q->V[2][j];
            float t = 2.0f * (vx * q->N[0][j] + vy * q->N[1][j] + vz * q->N[2][j]);
            float rx = vx - t * q->N[0][j], ry = vy - t * q->N[1][j], rz = vz - t * q->N[2][j];
            q->d[j] = rx * q->L[0][j] + ry * q->L[1][j] + rz * q->L[2][j];
        }
        for (int j = 0; j < m; j++)
            q->w[j] = q->in[j] && q->d[j] > 0.0f ? powf(q->d[j], q->par[j]) : 0.0f;
    }
    for (int c = 0; c < 3; c++) {
        const float *cl = l->Cl + (size_t)c * n + i0;
        for (int j = 0; j < m; j++)
            q->acc[c][j] = q->in[j] ? q->acc[c][j] + cl[j] * q->w[j] : q->acc[c][j];
    }
}

static void illuminate(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs, int model)
{
    bi_view av[16], rv = bi_view_of(ex, ret);
    slvm_light *lights = NULL;
    int nl = slvm_exec_lights(ex, &lights), n = bi_n(ex, ret);
    const unsigned char *mask = bi_wmask(ex, ret);
    lchunk q;
    bi_views(ex, args, nargs, av);
    /* normalize(L) once a grid for each light, shared by diffuse, specular
     * and phong (the same kernel on the same L: the same floats) -- unless
     * the shader writes L, whose register is the light's buffer inside
     * illuminance. */
    int lcache = ex->sh && !(ex->sh->gwritten & (1u << SLVM_G_L));
    if (lcache)
        ln_fill(ex, lights, nl);
    for (q.i0 = 0; q.i0 < n; q.i0 += SLVM_CHUNK) {
        q.m = n - q.i0 < SLVM_CHUNK ? n - q.i0 : SLVM_CHUNK;
        for (int c = 0; c < 3; c++) {
            bi_gather(q.N[c], av[0].c[c], av[0].st, q.i0, q.m);
            if (model != M_DIFFUSE)
                bi_gather(q.V[c], av[1].c[c], av[1].st, q.i0, q.m);
            memset(q.acc[c], 0, sizeof q.acc[c]);
        }
        slvm_k_normalize_n(q.N[0], q.N[1], q.N[2], q.m);
        if (model != M_DIFFUSE) {
            slvm_k_normalize_n(q.V[0], q.V[1], q.V[2], q.m);
            bi_gather(q.par, av[2].c[0], av[2].st, q.i0, q.m);
        }
        for (int k = 0; k < nl; k++) {
            const slvm_light *l = &lights[k];
            if (!l->ambient && !(model == M_DIFFUSE ? l->nondiffuse : l->nonspecular))
                chunk_light(&q, l, model, lcache, (size_t)ex->n);
        }
        for (int c = 0; c < 3; c++)
            bi_scatter(rv.c[c], q.acc[c], q.i0, q.m, mask);
    }
}

BI_FORWARD(bi_diffuse, illuminate, M_DIFFUSE)
BI_FORWARD(bi_specular, illuminate, M_SPECULAR)
BI_FORWARD(bi_phong, illuminate, M_PHONG)

void bi_specularbrdf(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs)
{
    bi_view av[16];
    bi_views(ex, args, nargs, av);
    (void)nargs;
    BI_FOR(ex, ret, i)
    {
        float L[3], N[3], V[3], w;
        bi_vget(&av[0], i, L);
        bi_vget(&av[1], i, N);
        bi_vget(&av[2], i, V);
        w = slvm_k_specularbrdf(L, N, V, bi_vf(&av[3], i));
        bi_c(ex, ret, 0)[i] = w;
        bi_c(ex, ret, 1)[i] = w;
        bi_c(ex, ret, 2)[i] = w;
    }
}
