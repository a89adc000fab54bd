/* bi_geom.c — the geometric builtins (RI Spec 3.2 §15.2): components,
 * length, normalize, distance, ptlined, rotate, faceforward, reflect,
 * refract, fresnel and the transform family.
 *
 * Zero-length vectors never produce NaN: normalize(0) is 0, faceforward
 * treats a zero dot product as "already facing", refract returns 0 on total
 * internal reflection.
 */
/* The batch loops must vectorise: -O2's "very cheap" cost model refuses
   loops that need a run-time alias check (see exec.c). */
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("tree-vectorize", "vect-cost-model=dynamic")
#endif

#include "bi.h"

static float dot3(const float a[3], const float b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* The tiny or huge case of slvm_k_normalize, in double so nothing
   underflows to 0 or overflows to inf. */
static void normalize_wide(float fx, float fy, float fz, float r[3])
{
    double x = fx, y = fy, z = fz, l = sqrt(x * x + y * y + z * z);
    if (l > 0.0 && l < HUGE_VAL) {
        r[0] = (float)(x / l), r[1] = (float)(y / l), r[2] = (float)(z / l);
    } else {
        r[0] = r[1] = r[2] = 0.0f;
    }
}

/* GCC's SLP vectoriser reads v[0] and v[1] as one 8-byte load (for the
   double conversion), and a load spanning two 4-byte stores the caller
   just made is not forwarded: a stall of ~20 cycles on every call, which
   made this ~20 ns.  Scalar loads here. */
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC push_options
#pragma GCC optimize("no-tree-slp-vectorize")
#endif
void slvm_k_normalize(const float v[3], float r[3])
{
    float x = v[0], y = v[1], z = v[2], l2 = x * x + y * y + z * z;
    if (l2 > 1e-30f && l2 < 1e30f) { /* the usual case, in float */
        float k = 1.0f / sqrtf(l2);
        r[0] = x * k, r[1] = y * k, r[2] = z * k;
        return;
    }
    normalize_wide(x, y, z, r);
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC pop_options
#endif

SLVM_WIDE void slvm_k_normalize_n(float *x, float *y, float *z, int n)
{
    float l2[SLVM_CHUNK], s[SLVM_CHUNK];
    for (int i0 = 0; i0 < n; i0 += SLVM_CHUNK) {
        int m = n - i0 < SLVM_CHUNK ? n - i0 : SLVM_CHUNK, slow = 0;
        float *px = x + i0, *py = y + i0, *pz = z + i0;
        for (int j = 0; j < m; j++) {
            l2[j] = px[j] * px[j] + py[j] * py[j] + pz[j] * pz[j];
            s[j] = l2[j];
        }
        slvm_k_sqrt_n(s, m);
        /* slvm_k_normalize's float case; the others are left for below */
        for (int j = 0; j < m; j++) {
            int ok = l2[j] > 1e-30f && l2[j] < 1e30f;
            float k = 1.0f / s[j];
            slow |= !ok;
            px[j] = ok ? px[j] * k : px[j];
            py[j] = ok ? py[j] * k : py[j];
            pz[j] = ok ? pz[j] * k : pz[j];
        }
        if (slow)
            for (int j = 0; j < m; j++)
                if (!(l2[j] > 1e-30f && l2[j] < 1e30f)) {
                    float v[3] = {px[j], py[j], pz[j]};
                    slvm_k_normalize(v, v);
                    px[j] = v[0], py[j] = v[1], pz[j] = v[2];
                }
    }
}

float slvm_k_ptlined(const float p0[3], const float p1[3], const float q[3])
{
    double d[3], e[3], de = 0, ee = 0, t, r = 0;
    for (int k = 0; k < 3; k++) {
        d[k] = (double)q[k] - p0[k];
        e[k] = (double)p1[k] - p0[k];
        de += d[k] * e[k];
        ee += e[k] * e[k];
    }
    t = ee > 0.0 ? de / ee : 0.0;
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    for (int k = 0; k < 3; k++) {
        double w = d[k] - t * e[k];
        r += w * w;
    }
    return (float)sqrt(r);
}

void slvm_k_reflect(const float I[3], const float N[3], float r[3])
{
    float d = 2.0f * dot3(I, N);
    float x = I[0] - d * N[0], y = I[1] - d * N[1], z = I[2] - d * N[2];
    r[0] = x, r[1] = y, r[2] = z;
}

void slvm_k_refract(const float I[3], const float N[3], float eta, float r[3])
{
    float IdotN = dot3(I, N);
    float k = 1.0f - eta * eta * (1.0f - IdotN * IdotN);
    if (k < 0.0f) {
        r[0] = r[1] = r[2] = 0.0f;
        return;
    }
    {
        float a = eta * IdotN + sqrtf(k);
        for (int c = 0; c < 3; c++)
            r[c] = eta * I[c] - a * N[c];
    }
}

void slvm_k_fresnel(const float I[3], const float N[3], float eta, float *Kr, float *Kt)
{
    /* n = 1 / eta (index entered over index of I's side); c = cos of the
       angle of incidence, from a unit I pointing at the surface. */
    double c = -((double)I[0] * N[0] + (double)I[1] * N[1] + (double)I[2] * N[2]);
    double n, g2, g, rs, rp, kr;
    if (eta == 0.0f) {
        *Kr = 1.0f, *Kt = 0.0f;
        return;
    }
    if (c < 0.0)
        c = -c; /* from the other side: the same coefficients */
    if (c > 1.0)
        c = 1.0;
    n = 1.0 / (double)eta;
    g2 = n * n - 1.0 + c * c;
    if (g2 < 0.0) {
        *Kr = 1.0f, *Kt = 0.0f; /* total internal reflection */
        return;
    }
    g = sqrt(g2);
    if (c + g == 0.0) {
        *Kr = 1.0f, *Kt = 0.0f;
        return;
    }
    rs = (c - g) / (c + g);
    rp = (n * n * c - g) / (n * n * c + g);
    kr = 0.5 * (rs * rs + rp * rp);
    kr = kr < 0.0 ? 0.0 : (kr > 1.0 ? 1.0 : kr);
    *Kr = (float)kr;
    *Kt = (float)(1.0 - kr);
}

void slvm_k_rotate_point(const float q[3], float angle, const float p0[3], const float p1[3], float r[3])
{
    float axis[3], m[16], d[3];
    for (int k = 0; k < 3; k++) {
        axis[k] = p1[k] - p0[k];
        d[k] = q[k] - p0[k];
    }
    slvm_m_rotate(angle, axis, m);
    slvm_m_xform_vector(m, d, d);
    for (int k = 0; k < 3; k++)
        r[k] = d[k] + p0[k];
}

/* ---- builtins ---- */

static void getcomp(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs, int c)
{
    (void)nargs;
    const float *a = bi_c(ex, &args[0], c);
    int sa = bi_st(&args[0]);
    BI_FOR(ex, ret, i) ret->f[i] = a[i * sa];
}

static void setcomp(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs, int c)
{
    (void)ret, (void)nargs;
    float *a = bi_c(ex, &args[0], c);
    const float *x = args[1].f;
    int sx = bi_st(&args[1]);
    BI_FOR(ex, &args[0], i) a[i] = x[i * sx];
}

BI_FORWARD(bi_xcomp, getcomp, 0)
BI_FORWARD(bi_ycomp, getcomp, 1)
BI_FORWARD(bi_zcomp, getcomp, 2)
BI_FORWARD(bi_setxcomp, setcomp, 0)
BI_FORWARD(bi_setycomp, setcomp, 1)
BI_FORWARD(bi_setzcomp, setcomp, 2)
/* comp(triple, index) / setcomp(output triple, index, value): bounds-checked. */
void bi_comp(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs)
{
    bi_view av[16];
    bi_views(ex, args, nargs, av);
    (void)nargs;
    BI_FOR(ex, ret, i)
    {
        int k = bi_index(ex, "comp", bi_vf(&av[1], i), 3);
        ret->f[i] = k < 0 ? 0.0f : bi_c(ex, &args[0], k)[i * bi_st(&args[0])];
    }
}

void bi_setcomp(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs)
{
    bi_view av[16];
    bi_views(ex, args, nargs, av);
    (void)ret, (void)nargs;
    BI_FOR(ex, &args[0], i)
    {
        int k = bi_index(ex, "setcomp", bi_vf(&av[1], i), 3);
        if (k >= 0)
            bi_c(ex, &args[0], k)[i] = bi_vf(&av[2], i);
    }
}

void bi_length(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs)
{
    const float *x = bi_c(ex, &args[0], 0), *y = bi_c(ex, &args[0], 1), *z = bi_c(ex, &args[0], 2);
    int s = bi_st(&args[0]);
    (void)nargs;
    BI_FOR(ex, ret, i) ret->f[i] = sqrtf(x[i * s] * x[i * s] + y[i * s] * y[i * s] + z[i * s] * z[i * s]);
}

void bi_distance(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs)
{
    bi_view av[16];
    bi_views(ex, args, nargs, av);
    (void)nargs;
    BI_FOR(ex, ret, i)
    {
        float a[3], b[3];
        bi_vget(&av[0], i, a);
        bi_vget(&av[1], i, b);
        a[0] -= b[0], a[1] -= b[1], a[2] -= b[2];
        ret->f[i] = sqrtf(dot3(a, a));
    }
}

void bi_normalize(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs)
{
    bi_view a = bi_view_of(ex, &args[0]), r = bi_view_of(ex, ret);
    const unsigned char *mask = bi_wmask(ex, ret);
    int n = bi_n(ex, ret);
    float v[3][SLVM_CHUNK];
    (void)nargs;
    for (int i0 = 0; i0 < n; i0 += SLVM_CHUNK) {
        int m = n - i0 < SLVM_CHUNK ? n - i0 : SLVM_CHUNK;
        for (int c = 0; c < 3; c++)
            bi_gather(v[c], a.c[c], a.st, i0, m);
        slvm_k_normalize_n(v[0], v[1], v[2], m);
        for (int c = 0; c < 3; c++)
            bi_scatter(r.c[c], v[c], i0, m, mask);
    }
}

void bi_ptlined(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs)
{
    bi_view av[16];
    bi_views(ex, args, nargs, av);
    (void)nargs;
    BI_FOR(ex, ret, i)
    {
        float a[3], b[3], q[3];
        bi_vget(&av[0], i, a);
        bi_vget(&av[1], i, b);
        bi_vget(&av[2], i, q);
        ret->f[i] = slvm_k_ptlined(a, b, q);
    }
}

void bi_rotate_p(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs)
{
    bi_view av[16];
    bi_view rv = bi_view_of(ex, ret);
    bi_views(ex, args, nargs, av);
    (void)nargs;
    BI_FOR(ex, ret, i)
    {
        float q[3], a[3], b[3], r[3];
        bi_vget(&av[0], i, q);
        bi_vget(&av[2], i, a);
        bi_vget(&av[3], i, b);
        slvm_k_rotate_point(q, bi_vf(&av[1], i), a, b, r);
        bi_vput(&rv, i, r);
    }
}

/* One chunk of faceforward: n flipped by the signs below; a zero reference
   is replaced by n itself. */
SLVM_WIDE static void ff_chunk(float n[3][SLVM_CHUNK], float I[3][SLVM_CHUNK], float r[3][SLVM_CHUNK], int m)
{
    for (int j = 0; j < m; j++) {
        float rr = r[0][j] * r[0][j] + r[1][j] * r[1][j] + r[2][j] * r[2][j];
        float rx = rr == 0.0f ? n[0][j] : r[0][j], ry = rr == 0.0f ? n[1][j] : r[1][j];
        float rz = rr == 0.0f ? n[2][j] : r[2][j];
        float di = I[0][j] * rx + I[1][j] * ry + I[2][j] * rz;
        float dn = n[0][j] * rx + n[1][j] * ry + n[2][j] * rz;
        float s = (-di < 0.0f ? -1.0f : 1.0f) * (dn < 0.0f ? -1.0f : 1.0f);
        n[0][j] *= s, n[1][j] *= s, n[2][j] *= s;
    }
}

/* faceforward(N, I [, Nref]): N flipped to face against I as seen from
   Nref (default Ng; N itself when Ng is not bound), the robust form
   sign(-I.Nref) * sign(N.Nref) * N with sign(0) = 1. */
void bi_faceforward(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs)
{
    bi_view av[16];
    bi_view rv = bi_view_of(ex, ret);
    bi_views(ex, args, nargs, av);
    const slvm_val *ref = nargs >= 3 ? &args[2] : slvm_exec_global(ex, SLVM_G_NG);
    if (ref && !ref->f)
        ref = NULL;
    bi_view fv = ref ? bi_view_of(ex, ref) : av[0];
    const unsigned char *mask = bi_wmask(ex, ret);
    int n = bi_n(ex, ret);
    float v[3][SLVM_CHUNK], I[3][SLVM_CHUNK], nr[3][SLVM_CHUNK];
    for (int i0 = 0; i0 < n; i0 += SLVM_CHUNK) {
        int m = n - i0 < SLVM_CHUNK ? n - i0 : SLVM_CHUNK;
        for (int c = 0; c < 3; c++) {
            bi_gather(v[c], av[0].c[c], av[0].st, i0, m);
            bi_gather(I[c], av[1].c[c], av[1].st, i0, m);
            bi_gather(nr[c], fv.c[c], fv.st, i0, m);
        }
        ff_chunk(v, I, nr, m);
        for (int c = 0; c < 3; c++)
            bi_scatter(rv.c[c], v[c], i0, m, mask);
    }
}

void bi_reflect(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs)
{
    bi_view av[16];
    bi_view rv = bi_view_of(ex, ret);
    bi_views(ex, args, nargs, av);
    (void)nargs;
    BI_FOR(ex, ret, i)
    {
        float I[3], n[3];
        bi_vget(&av[0], i, I);
        bi_vget(&av[1], i, n);
        slvm_k_reflect(I, n, I);
        bi_vput(&rv, i, I);
    }
}

void bi_refract(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs)
{
    bi_view av[16];
    bi_view rv = bi_view_of(ex, ret);
    bi_views(ex, args, nargs, av);
    (void)nargs;
    BI_FOR(ex, ret, i)
    {
        float I[3], n[3], r[3];
        bi_vget(&av[0], i, I);
        bi_vget(&av[1], i, n);
        slvm_k_refract(I, n, bi_vf(&av[2], i), r);
        bi_vput(&rv, i, r);
    }
}

/* fresnel(I, N, eta, output Kr, Kt [, output R, T]); the outputs are
   written where the run mask is on (all of them for uniform outputs). */
void bi_fresnel(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs)
{
    bi_view av[16];
    bi_views(ex, args, nargs, av);
    const slvm_val *kr = &args[3], *kt = &args[4];
    (void)ret;
    BI_FOR(ex, kr, i)
    {
        float I[3], n[3], a, b;
        bi_vget(&av[0], i, I);
        bi_vget(&av[1], i, n);
        slvm_k_fresnel(I, n, bi_vf(&av[2], i), &a, &b);
        kr->f[i] = a;
        kt->f[i * bi_st(kt)] = b;
        if (nargs >= 7) {
            float r[3];
            slvm_k_reflect(I, n, r);
            bi_put3(ex, (slvm_val *)&args[5], i * bi_st(&args[5]), r);
            slvm_k_refract(I, n, bi_vf(&av[2], i), r);
            bi_put3(ex, (slvm_val *)&args[6], i * bi_st(&args[6]), r);
        }
    }
}

/* ---- transforms ----
 * The space matrix of a call: named spaces come from the core
 * (slvm_exec_space: from -> to, p' = p * m).  Space names are read at the
 * first point and assumed uniform (RSL requires a literal, in practice a
 * uniform string); a varying name is looked up again when it changes. */
typedef struct space_cache {
    const char *from, *to;
    float m[16];
    int ok;
} space_cache;

static int space(slvm_exec *ex, space_cache *sc, const char *from, const char *to)
{
    if (sc->from && strcmp(sc->from, from) == 0 && strcmp(sc->to, to) == 0)
        return sc->ok;
    sc->from = from, sc->to = to;
    sc->ok = slvm_exec_space(ex, from, to, sc->m) == 0 ? 0 : -1;
    if (sc->ok != 0) {
        slvm_exec_fail(ex, "unknown coordinate system: '%s' to '%s'", from, to);
        slvm_m_identity(sc->m);
    }
    return sc->ok;
}

enum { X_POINT, X_VECTOR, X_NORMAL };

/* transform(to, p) | (from, to, p) | (matrix, p) | (from, matrix, p):
   the matrix of point i into m. */
static int xform_matrix(slvm_exec *ex, const slvm_val *args, const bi_view *av, int nargs, int i,
                        space_cache *sc, float m[16])
{
    if (nargs == 2 && args[0].type == SLVM_T_STRING)
        return space(ex, sc, "current", bi_gets(&args[0], i)) == 0 ? (memcpy(m, sc->m, 64), 0) : -1;
    if (nargs == 2) {
        bi_vgetm(&av[0], i, m);
        return 0;
    }
    if (args[1].type == SLVM_T_STRING)
        return space(ex, sc, bi_gets(&args[0], i), bi_gets(&args[1], i)) == 0 ? (memcpy(m, sc->m, 64), 0)
                                                                               : -1;
    /* (from, matrix, p): p from `from` into current, then through the matrix */
    {
        float b[16];
        if (space(ex, sc, bi_gets(&args[0], i), "current") != 0)
            return -1;
        bi_vgetm(&av[1], i, b);
        slvm_m_mul(sc->m, b, m);
        return 0;
    }
}

static void xform(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs, int kind)
{
    bi_view rv = bi_view_of(ex, ret), av[4];
    space_cache sc;
    float m[16], nm[16];
    int have = 0;
    /* matrices taken from uniform arguments are computed once */
    int uni = 1;
    for (int k = 0; k < nargs - 1; k++)
        if (args[k].varying)
            uni = 0;
    memset(&sc, 0, sizeof sc);
    bi_views(ex, args, nargs < 4 ? nargs : 4, av);
    BI_FOR(ex, ret, i)
    {
        float v[3];
        if (!uni || !have) {
            if (xform_matrix(ex, args, av, nargs, i, &sc, m) != 0)
                slvm_m_identity(m);
            if (kind == X_NORMAL)
                slvm_m_normal_matrix(m, nm);
            have = 1;
        }
        bi_vget(&av[nargs - 1], i, v);
        if (kind == X_POINT)
            slvm_m_xform_point(m, v, v);
        else if (kind == X_VECTOR)
            slvm_m_xform_vector(m, v, v);
        else
            slvm_m_xform_vector(nm, v, v);
        bi_vput(&rv, i, v);
    }
}

/* transform() follows its argument's type: points move, vectors ignore the
   translation, normals use the inverse transpose. */
void bi_transform(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs)
{
    int t = args[nargs - 1].type;
    xform(ex, ret, args, nargs, t == SLVM_T_VECTOR ? X_VECTOR : (t == SLVM_T_NORMAL ? X_NORMAL : X_POINT));
}

BI_FORWARD(bi_vtransform, xform, X_VECTOR)
BI_FORWARD(bi_ntransform, xform, X_NORMAL)
