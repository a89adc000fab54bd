/* bi_matrix.c — matrix kernels and the matrix builtins (RI Spec 3.2 §15.4).
 *
 * Convention (RI Spec §2.1): row vectors, p' = p * M, matrices row-major
 * (m[4 * row + col]); the translation is in the last row.  translate, rotate
 * and scale "post-concatenate" like RiTranslate...: the new transform is
 * applied to points before m, so the result is T * m.  Angles in radians.
 */
#include "bi.h"

void slvm_m_identity(float m[16])
{
    for (int k = 0; k < 16; k++)
        m[k] = (k % 5 == 0) ? 1.0f : 0.0f;
}

void slvm_m_mul(const float a[16], const float b[16], float r[16])
{
    float t[16];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            double s = 0.0;
            for (int k = 0; k < 4; k++)
                s += (double)a[4 * i + k] * (double)b[4 * k + j];
            t[4 * i + j] = (float)s;
        }
    memcpy(r, t, sizeof t);
}

double slvm_m_det(const float m[16])
{
    double a[16], d = 1.0;
    for (int k = 0; k < 16; k++)
        a[k] = m[k];
    for (int c = 0; c < 4; c++) {
        int p = c;
        for (int r = c + 1; r < 4; r++)
            if (fabs(a[4 * r + c]) > fabs(a[4 * p + c]))
                p = r;
        if (a[4 * p + c] == 0.0)
            return 0.0;
        if (p != c) {
            for (int k = 0; k < 4; k++) {
                double t = a[4 * c + k];
                a[4 * c + k] = a[4 * p + k];
                a[4 * p + k] = t;
            }
            d = -d;
        }
        d *= a[4 * c + c];
        for (int r = c + 1; r < 4; r++) {
            double f = a[4 * r + c] / a[4 * c + c];
            for (int k = c; k < 4; k++)
                a[4 * r + k] -= f * a[4 * c + k];
        }
    }
    return d;
}

int slvm_m_inverse(const float m[16], float r[16])
{
    double a[4][8];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 8; j++)
            a[i][j] = j < 4 ? (double)m[4 * i + j] : (j - 4 == i ? 1.0 : 0.0);
    for (int c = 0; c < 4; c++) {
        int p = c;
        for (int i = c + 1; i < 4; i++)
            if (fabs(a[i][c]) > fabs(a[p][c]))
                p = i;
        if (a[p][c] == 0.0) {
            slvm_m_identity(r);
            return -1;
        }
        if (p != c)
            for (int j = 0; j < 8; j++) {
                double t = a[c][j];
                a[c][j] = a[p][j];
                a[p][j] = t;
            }
        {
            double f = 1.0 / a[c][c];
            for (int j = 0; j < 8; j++)
                a[c][j] *= f;
        }
        for (int i = 0; i < 4; i++)
            if (i != c && a[i][c] != 0.0) {
                double f = a[i][c];
                for (int j = 0; j < 8; j++)
                    a[i][j] -= f * a[c][j];
            }
    }
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            r[4 * i + j] = (float)a[i][j + 4];
    return 0;
}

void slvm_m_xform_point(const float m[16], const float p[3], float r[3])
{
    double x = p[0], y = p[1], z = p[2];
    double o[4];
    for (int j = 0; j < 4; j++)
        o[j] = x * m[j] + y * m[4 + j] + z * m[8 + j] + m[12 + j];
    if (o[3] != 1.0 && o[3] != 0.0) {
        o[0] /= o[3], o[1] /= o[3], o[2] /= o[3];
    }
    r[0] = (float)o[0], r[1] = (float)o[1], r[2] = (float)o[2];
}

void slvm_m_xform_vector(const float m[16], const float v[3], float r[3])
{
    double x = v[0], y = v[1], z = v[2];
    float o[3];
    for (int j = 0; j < 3; j++)
        o[j] = (float)(x * m[j] + y * m[4 + j] + z * m[8 + j]);
    r[0] = o[0], r[1] = o[1], r[2] = o[2];
}

void slvm_m_normal_matrix(const float m[16], float r[16])
{
    float inv[16];
    slvm_m_inverse(m, inv);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            r[4 * i + j] = inv[4 * j + i];
}

void slvm_m_translate(const float t[3], float r[16])
{
    slvm_m_identity(r);
    r[12] = t[0], r[13] = t[1], r[14] = t[2];
}

void slvm_m_scale(const float s[3], float r[16])
{
    slvm_m_identity(r);
    r[0] = s[0], r[5] = s[1], r[10] = s[2];
}

void slvm_m_rotate(float angle, const float axis[3], float r[16])
{
    double x = axis[0], y = axis[1], z = axis[2];
    double len = sqrt(x * x + y * y + z * z), c, s, t;
    slvm_m_identity(r);
    if (len == 0.0)
        return;
    x /= len, y /= len, z /= len;
    c = cos((double)angle), s = sin((double)angle), t = 1.0 - c;
    /* The transpose of the column-vector (right-hand rule) rotation, so
       p * R rotates p by angle about axis. */
    r[0] = (float)(t * x * x + c), r[1] = (float)(t * x * y + s * z), r[2] = (float)(t * x * z - s * y);
    r[4] = (float)(t * x * y - s * z), r[5] = (float)(t * y * y + c), r[6] = (float)(t * y * z + s * x);
    r[8] = (float)(t * x * z + s * y), r[9] = (float)(t * y * z - s * x), r[10] = (float)(t * z * z + c);
}

/* ---- builtins ---- */

int bi_index(slvm_exec *ex, const char *what, float f, int hi)
{
    float fl = floorf(f);
    if (!(fl >= 0.0f && fl < (float)hi)) {
        slvm_exec_fail(ex, "%s: index %g out of range 0..%d", what, (double)f, hi - 1);
        return -1;
    }
    return (int)fl;
}

void bi_comp_m(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs)
{
    bi_view av[16];
    bi_views(ex, args, nargs, av);
    (void)nargs;
    BI_FOR(ex, ret, i)
    {
        int r = bi_index(ex, "comp", bi_vf(&av[1], i), 4);
        int c = bi_index(ex, "comp", bi_vf(&av[2], i), 4);
        if (r < 0 || c < 0) {
            ret->f[i] = 0.0f;
            continue;
        }
        ret->f[i] = bi_c(ex, &args[0], 4 * r + c)[i * bi_st(&args[0])];
    }
}

void bi_setcomp_m(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs)
{
    bi_view av[16];
    bi_views(ex, args, nargs, av);
    const slvm_val *m = &args[0];
    (void)ret, (void)nargs;
    BI_FOR(ex, m, i)
    {
        int r = bi_index(ex, "setcomp", bi_vf(&av[1], i), 4);
        int c = bi_index(ex, "setcomp", bi_vf(&av[2], i), 4);
        if (r < 0 || c < 0)
            continue;
        bi_c(ex, m, 4 * r + c)[i] = bi_vf(&av[3], i);
    }
}

void bi_determinant(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs)
{
    bi_view av[16];
    bi_views(ex, args, nargs, av);
    (void)nargs;
    BI_FOR(ex, ret, i)
    {
        float m[16];
        bi_vgetm(&av[0], i, m);
        ret->f[i] = (float)slvm_m_det(m);
    }
}

/* T * m for the transform T that make(args[1..]) builds at point i. */
static void premul(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs, int kind)
{
    bi_view av[16];
    bi_view rv = bi_view_of(ex, ret);
    bi_views(ex, args, nargs, av);
    BI_FOR(ex, ret, i)
    {
        float m[16], t[16], v[3];
        bi_vgetm(&av[0], i, m);
        if (kind == 0) {
            bi_vget(&av[1], i, v);
            slvm_m_translate(v, t);
        } else if (kind == 1) {
            bi_vget(&av[2], i, v);
            slvm_m_rotate(bi_vf(&av[1], i), v, t);
        } else {
            bi_vget(&av[1], i, v);
            slvm_m_scale(v, t);
        }
        slvm_m_mul(t, m, m);
        bi_vputm(&rv, i, m);
    }
}

BI_FORWARD(bi_translate_m, premul, 0)
BI_FORWARD(bi_rotate_m, premul, 1)
BI_FORWARD(bi_scale_m, premul, 2)

/* __spacematrix(from, to): the space matrix (p' = p * m) as the core gives it,
   all 16 entries: a perspective space's last column is kept, which building
   the matrix from transformed basis vectors would lose.  Space names are
   read at the first point (slc passes literals). */
void bi_spacematrix(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs)
{
    float m[16];
    const char *from = args[0].s && args[0].s[0] ? args[0].s[0] : "";
    const char *to = args[1].s && args[1].s[0] ? args[1].s[0] : "";
    (void)nargs;
    if (slvm_exec_space(ex, from, to, m) != 0) {
        slvm_exec_fail(ex, "unknown coordinate system: '%s' to '%s'", from, to);
        slvm_m_identity(m);
    }
    bi_view r = bi_view_of(ex, ret);
    BI_FOR(ex, ret, i) bi_vputm(&r, i, m);
}
