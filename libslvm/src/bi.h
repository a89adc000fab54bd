/* bi.h — what the builtin implementations (bi_*.c) share: the value access
 * helpers and the macros that turn a scalar expression into a grid wrapper.
 *
 * A wrapper runs one builtin over the grid: for every component of the
 * result, one simple loop over the points (no per-point type switch).  A
 * uniform argument is read with stride 0, so one loop serves every mix of
 * uniform and varying arguments; a uniform result is computed once.  A
 * varying result is written only where the run mask is on.
 */
#ifndef SLVM_BI_H
#define SLVM_BI_H

#include <math.h>
#include <string.h>

#include "bi_kernels.h"
#include "slvm_int.h"

/* Declarations of every C function of builtins.def (bi_host_* included). */
#define BI(p, fn, fl) void fn(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs);
#include "slvm/builtins.def"

/* The table row of a prototype (any spelling slvm_proto_parse reads; it is
   canonicalised first); NULL when builtins.def has no such row. */
const slvm_builtin *slvm_builtin_find(const char *proto);
/* All rows, in builtins.def order. */
const slvm_builtin *slvm_builtin_table(int *count);
/* Globals the builtin of a prototype reads that its arguments do not show
   (bits 1 << SLVM_G_*): for the .slo's globals-read set (slo_use_global). */
uint32_t slvm_builtin_implicit_reads(const char *proto);

/* The text of format(fmt, args...) at point i (bi_string.c): a malloc'd
   string in *out (the caller frees it); -1 when out of memory.  printf
   and format share it. */
int slvm_format_point(slvm_exec *ex, const char *fmt, const slvm_val *args, int nargs, int i,
                      char **out);

/* Floats of v's type per element (float 1, triples 3, matrix 16). */
static inline int bi_ncomp(const slvm_val *v)
{
    /* slvm_type_ncomp, inline: wrappers call this per point */
    return v->type == SLVM_T_FLOAT ? 1 : (v->type == SLVM_T_MATRIX ? 16 : (v->type == SLVM_T_STRING || v->type == SLVM_T_VOID ? 0 : 3));
}

/* Point stride of v: 1 when varying, 0 when uniform. */
static inline int bi_st(const slvm_val *v)
{
    return v->varying ? 1 : 0;
}

/* Component c of v (element 0): point i is at [i * bi_st(v)].  A float
   value serves every component (float promotes to a triple). */
static inline float *bi_c(const slvm_exec *ex, const slvm_val *v, int c)
{
    if (bi_ncomp(v) == 1)
        c = 0;
    return v->f + (size_t)c * (v->varying ? (size_t)ex->n : 1u);
}

/* Component c of array element e of v. */
static inline float *bi_ec(const slvm_exec *ex, const slvm_val *v, int e, int c)
{
    size_t k = (size_t)e * (size_t)bi_ncomp(v) + (size_t)c;
    return v->f + k * (v->varying ? (size_t)ex->n : 1u);
}

/* Points a wrapper computes: all n for a varying result, 1 for a uniform one. */
static inline int bi_n(const slvm_exec *ex, const slvm_val *ret)
{
    return ret->varying ? ex->n : 1;
}

/* The loop over the points of ret: `BI_FOR(ex, ret, i) body;` runs body for
   every point to write (the mask is not read when all points are on). */
#define BI_FOR(ex, ret, i)                                                           \
    for (int bi_n_ = bi_n((ex), (ret)), bi_all_ = !(ret)->varying || (ex)->all_on, \
             i = 0;                                                                  \
         i < bi_n_; i++)                                                             \
        if (bi_all_ || (ex)->mask[i])

/* The first nuse arguments' component c for a BI_MAP wrapper: p[k] and
   stride st[k]; unused slots read a constant 0 with stride 0. */
static inline void bi_map_args(const slvm_exec *ex, const slvm_val *args, int nuse, int c,
                               const float *p[3], int st[3])
{
    static const float zero = 0.0f;
    for (int k = 0; k < 3; k++) {
        p[k] = k < nuse ? bi_c(ex, &args[k], c) : &zero;
        st[k] = k < nuse ? bi_st(&args[k]) : 0;
    }
}

/* Wrappers from a scalar expression, componentwise over the result's type:
   X, Y, Z name the first three arguments' values at the point (floats; a
   float argument serves every component of a triple result). */
#define BI_MAP(fname, nuse, expr)                                                 \
    void fname(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs)     \
    {                                                                             \
        int nc = bi_ncomp(ret);                                                   \
        (void)nargs;                                                              \
        for (int c = 0; c < nc; c++) {                                            \
            float *r = bi_c(ex, ret, c);                                          \
            const float *p_[3];                                                   \
            int s_[3];                                                            \
            bi_map_args(ex, args, (nuse), c, p_, s_);                             \
            BI_FOR(ex, ret, i)                                                    \
            {                                                                     \
                float X = p_[0][i * s_[0]], Y = p_[1][i * s_[1]];                 \
                float Z = p_[2][i * s_[2]];                                       \
                (void)Y, (void)Z;                                                 \
                r[i] = (expr);                                                    \
            }                                                                     \
        }                                                                         \
    }
#define BI_MAP1(fname, expr) BI_MAP(fname, 1, expr)
#define BI_MAP2(fname, expr) BI_MAP(fname, 2, expr)
#define BI_MAP3(fname, expr) BI_MAP(fname, 3, expr)

/* A builtin that forwards to a shared helper with extra constant
   arguments: helper(ex, ret, args, nargs, ...). */
#define BI_FORWARD(fname, helper, ...)                                            \
    void fname(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs)     \
    {                                                                             \
        helper(ex, ret, args, nargs, __VA_ARGS__);                                \
    }

/* An index argument as an integer in [0, hi); -1 (after failing the run
   with "what: index ... out of range") when outside. */
int bi_index(slvm_exec *ex, const char *what, float f, int hi);

/* A value's component pointers resolved once per call (locals, so the
   compiler need not reload them after every float store: the project
   builds with -fno-strict-aliasing).  Component c of point i is
   c[c][i * st]; a float fills c[0..2] with its one component. */
typedef struct bi_view {
    float *c[16];
    int st;
} bi_view;

static inline bi_view bi_view_of(const slvm_exec *ex, const slvm_val *v)
{
    bi_view w;
    int nc = bi_ncomp(v) > 3 ? 16 : 3;
    for (int k = 0; k < nc; k++)
        w.c[k] = v->f ? bi_c(ex, v, k) : NULL;
    for (int k = nc; k < 16; k++)
        w.c[k] = NULL;
    w.st = bi_st(v);
    return w;
}

/* Views of up to 16 arguments (the rest left unset). */
static inline void bi_views(const slvm_exec *ex, const slvm_val *args, int nargs, bi_view *av)
{
    for (int k = 0; k < nargs && k < 16; k++)
        av[k] = args[k].type == SLVM_T_STRING ? (bi_view){{NULL}, 0} : bi_view_of(ex, &args[k]);
}

static inline void bi_vget(const bi_view *w, int i, float v[3])
{
    v[0] = w->c[0][i * w->st];
    v[1] = w->c[1][i * w->st];
    v[2] = w->c[2][i * w->st];
}

static inline void bi_vput(const bi_view *w, int i, const float v[3])
{
    w->c[0][i * w->st] = v[0];
    w->c[1][i * w->st] = v[1];
    w->c[2][i * w->st] = v[2];
}

static inline float bi_vf(const bi_view *w, int i)
{
    return w->c[0][i * w->st];
}

static inline void bi_vgetm(const bi_view *w, int i, float m[16])
{
    for (int k = 0; k < 16; k++)
        m[k] = w->c[k][i * w->st];
}

static inline void bi_vputm(const bi_view *w, int i, const float m[16])
{
    for (int k = 0; k < 16; k++)
        w->c[k][i * w->st] = m[k];
}

/* Points i0 .. i0+m-1 of a component (stride st: 1 varying, 0 uniform)
   into dst[0..m-1]: the batch kernels' gather. */
static inline void bi_gather(float *dst, const float *src, int st, int i0, int m)
{
    if (st)
        memcpy(dst, src + i0, (size_t)m * sizeof *dst);
    else
        for (int j = 0; j < m; j++)
            dst[j] = src[0];
}

/* src[0..m-1] into points i0.. of a result component, where mask is on
   (mask NULL: every point). */
static inline void bi_scatter(float *dst, const float *src, int i0, int m,
                              const unsigned char *mask)
{
    if (!mask) {
        memcpy(dst + i0, src, (size_t)m * sizeof *dst);
        return;
    }
    for (int j = 0; j < m; j++)
        dst[i0 + j] = mask[i0 + j] ? src[j] : dst[i0 + j];
}

/* The mask a wrapper writes ret under: NULL when every point is written. */
static inline const unsigned char *bi_wmask(const slvm_exec *ex, const slvm_val *ret)
{
    return !ret->varying || ex->all_on ? NULL : ex->mask;
}

/* A triple argument read at point i into v[3]. */
static inline void bi_get3(const slvm_exec *ex, const slvm_val *a, int i, float v[3])
{
    int s = bi_st(a);
    v[0] = bi_c(ex, a, 0)[i * s];
    v[1] = bi_c(ex, a, 1)[i * s];
    v[2] = bi_c(ex, a, 2)[i * s];
}

static inline void bi_put3(const slvm_exec *ex, slvm_val *r, int i, const float v[3])
{
    bi_c(ex, r, 0)[i] = v[0];
    bi_c(ex, r, 1)[i] = v[1];
    bi_c(ex, r, 2)[i] = v[2];
}

/* A float argument at point i. */
static inline float bi_getf(const slvm_val *a, int i)
{
    return a->f[i * bi_st(a)];
}

/* A string argument at point i (NULL strings read as ""). */
static inline const char *bi_gets(const slvm_val *a, int i)
{
    const char *s = a->s ? a->s[a->varying ? i : 0] : NULL;
    return s ? s : "";
}

#endif
