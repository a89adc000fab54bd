/* exec.c — the interpreter: runs a loaded shader over a grid of points.
 *
 * Every instruction works on whole registers (structure of arrays: n floats
 * per component when varying) under the run mask.  The inner loops have no
 * per-point switch: each op picks one of a few loop shapes (all points on /
 * masked, varying / uniform operands) once per instruction, and the loops
 * themselves are plain array arithmetic the compiler vectorises.  Varying
 * control flow keeps a stack of masks (ops.def explains the entries).
 * Dispatch is a switch through vmdispatch/vmcase/vmbreak (the names of Lua's
 * lvm.c) so computed goto can replace it without touching the cases.
 */
/* The op loops must vectorise.  GCC's -O2 uses the "very cheap" cost model,
   which refuses loops that need a run-time alias check (a destination may
   be one of the sources: x = x + y), so ask for the dynamic model here. */
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("tree-vectorize", "vect-cost-model=dynamic")
#endif

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bi_kernels.h"
#include "slvm_int.h"

#define vmdispatch(o) switch (o)
#define vmcase(l) case l:
#define vmbreak break

enum { ENT_IF, ENT_LOOP };

struct slvm_mask_entry {
    int kind;
    unsigned char *a; /* IF: saved; LOOP: saved */
    unsigned char *b; /* IF: then;  LOOP: looping */
    int cursor;       /* illuminance: current light */
};

/* ---- errors, strings ----------------------------------------------------- */

void slvm_exec_fail(slvm_exec *ex, const char *fmt, ...)
{
    if (ex->failed)
        return;
    ex->failed = 1;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(ex->err, sizeof ex->err, fmt, ap);
    va_end(ap);
}

const char *slvm_exec_error(const slvm_exec *ex) { return ex->err; }

const char *slvm_exec_strdup(slvm_exec *ex, const char *s)
{
    if (!s)
        s = "";
    if (ex->nstrs == ex->capstrs) {
        int nc = ex->capstrs ? ex->capstrs * 2 : 64;
        char **ns = realloc(ex->strs, (size_t)nc * sizeof *ns);
        if (!ns) {
            slvm_exec_fail(ex, "out of memory");
            return "";
        }
        ex->strs = ns;
        ex->capstrs = nc;
    }
    size_t l = strlen(s) + 1;
    char *d = malloc(l);
    if (!d) {
        slvm_exec_fail(ex, "out of memory");
        return "";
    }
    memcpy(d, s, l);
    ex->strs[ex->nstrs++] = d;
    return d;
}

static void free_strs(slvm_exec *ex)
{
    for (int i = 0; i < ex->nstrs; i++)
        free(ex->strs[i]);
    ex->nstrs = 0;
}

const slvm_host *slvm_exec_host(slvm_exec *ex) { return &ex->host; }

const slvm_val *slvm_exec_global(slvm_exec *ex, int g)
{
    if (g < 0 || g >= SLVM_G_COUNT)
        return NULL;
    return &ex->gvals[g];
}

int slvm_exec_space(slvm_exec *ex, const char *from, const char *to, float m[16])
{
    for (int i = 0; i < 16; i++)
        m[i] = (i % 5 == 0) ? 1.0f : 0.0f;
    if (!from || !to || strcmp(from, to) == 0)
        return 0;
    if (!ex->host.space)
        return 0; /* no host: every space is the current one */
    return ex->host.space(ex->host.user, from, to, m);
}

/* ---- mask helpers -------------------------------------------------------- */

static void mask_update(slvm_exec *ex)
{
    int n = ex->n, c = 0;
    const unsigned char *r = ex->run;
    for (int i = 0; i < n; i++)
        c += r[i] != 0;
    ex->all_on = c == n;
    ex->none_on = c == 0;
}

static slvm_mask_entry *push(slvm_exec *ex, int kind)
{
    if (ex->depth >= ex->maxdepth) {
        slvm_exec_fail(ex, "mask stack overflow (unbalanced varying control flow)");
        return NULL;
    }
    slvm_mask_entry *e = &ex->stack[ex->depth++];
    e->kind = kind;
    e->cursor = -1;
    memcpy(e->a, ex->run, (size_t)ex->n);
    return e;
}

static slvm_mask_entry *top(slvm_exec *ex, int kind, const char *op)
{
    if (ex->depth == 0 || ex->stack[ex->depth - 1].kind != kind) {
        slvm_exec_fail(ex, "%s without its %s (unbalanced varying control flow)", op,
                       kind == ENT_IF ? "IFV" : "LOOPV");
        return NULL;
    }
    return &ex->stack[ex->depth - 1];
}

/* break (is_break) or continue k levels: running points leave the entries. */
static void leave(slvm_exec *ex, uint32_t k, int is_break)
{
    int n = ex->n;
    uint32_t level = 0;
    int d;
    for (d = ex->depth - 1; d >= 0; d--) {
        slvm_mask_entry *e = &ex->stack[d];
        if (e->kind == ENT_LOOP && ++level == k) {
            if (is_break)
                for (int i = 0; i < n; i++)
                    e->b[i] &= (unsigned char)!ex->run[i];
            break;
        }
        for (int i = 0; i < n; i++) {
            unsigned char off = (unsigned char)!ex->run[i];
            e->a[i] &= off;
            if (e->kind == ENT_LOOP)
                e->b[i] &= off;
        }
    }
    if (d < 0) {
        slvm_exec_fail(ex, "%s %u outside %u enclosing loops", is_break ? "break" : "continue",
                       (unsigned)k, (unsigned)level);
        return;
    }
    memset(ex->run, 0, (size_t)n);
    ex->all_on = 0;
    ex->none_on = 1;
}

/* ---- loop kernels ------------------------------------------------------- */

/* D[i] = EXPR(A, B) over n points; sx/sy: operand varying; the four operand
   shapes and the masked/unmasked cases each get their own plain loop. */
#define KERN2(D, X, Y, sx, sy, EXPR)                                             \
    do {                                                                         \
        float *D_ = (D);                                                         \
        const float *X_ = (X), *Y_ = (Y);                                        \
        if (ex->all_on) {                                                        \
            if ((sx) && (sy))                                                    \
                for (int i = 0; i < n; i++) {                                    \
                    float A = X_[i], B = Y_[i];                                  \
                    D_[i] = (EXPR);                                              \
                }                                                                \
            else if (sx) {                                                       \
                float B = Y_[0];                                                 \
                for (int i = 0; i < n; i++) {                                    \
                    float A = X_[i];                                             \
                    D_[i] = (EXPR);                                              \
                }                                                                \
            } else if (sy) {                                                     \
                float A = X_[0];                                                 \
                for (int i = 0; i < n; i++) {                                    \
                    float B = Y_[i];                                             \
                    D_[i] = (EXPR);                                              \
                }                                                                \
            } else {                                                             \
                float A = X_[0], B = Y_[0], R_ = (EXPR);                         \
                for (int i = 0; i < n; i++)                                      \
                    D_[i] = R_;                                                  \
            }                                                                    \
        } else {                                                                 \
            const unsigned char *M_ = ex->run;                                   \
            int sx_ = (sx) ? 1 : 0, sy_ = (sy) ? 1 : 0;                          \
            for (int i = 0; i < n; i++) {                                        \
                float A = X_[i * sx_], B = Y_[i * sy_];                          \
                float R_ = (EXPR);                                               \
                D_[i] = M_[i] ? R_ : D_[i];                                      \
            }                                                                    \
        }                                                                        \
    } while (0)

#define KERN1(D, X, sx, EXPR)                                                    \
    do {                                                                         \
        float *D_ = (D);                                                         \
        const float *X_ = (X);                                                   \
        if (ex->all_on && (sx))                                                  \
            for (int i = 0; i < n; i++) {                                        \
                float A = X_[i];                                                 \
                D_[i] = (EXPR);                                                  \
            }                                                                    \
        else {                                                                   \
            const unsigned char *M_ = ex->run;                                   \
            int all_ = ex->all_on, sx_ = (sx) ? 1 : 0;                           \
            for (int i = 0; i < n; i++) {                                        \
                float A = X_[i * sx_];                                           \
                float R_ = (EXPR);                                               \
                D_[i] = (all_ || M_[i]) ? R_ : D_[i];                            \
            }                                                                    \
        }                                                                        \
    } while (0)

/* component c of register value v */
static inline float *comp(const slvm_exec *ex, const slvm_val *v, int c)
{
    return v->f + (size_t)c * (v->varying ? (size_t)ex->n : 1u);
}

/* Binary float-per-component op: d has nd comps; x, y have nx, ny comps
   (1 means the float is used for every component). */
#define BINOP(NC, EXPR)                                                          \
    do {                                                                         \
        slvm_val *d_ = &V[a[0]];                                                 \
        const slvm_val *x_ = &V[a[1]], *y_ = &V[a[2]];                           \
        int nx_ = slvm_type_ncomp((slvm_type)x_->type) == 1 ? 0 : 1;             \
        int ny_ = slvm_type_ncomp((slvm_type)y_->type) == 1 ? 0 : 1;             \
        if (!d_->varying) {                                                      \
            for (int c = 0; c < (NC); c++) {                                     \
                float A = comp(ex, x_, c * nx_)[0], B = comp(ex, y_, c * ny_)[0];\
                d_->f[c] = (EXPR);                                               \
            }                                                                    \
        } else if (!ex->none_on) {                                               \
            int n = ex->n;                                                       \
            for (int c = 0; c < (NC); c++)                                       \
                KERN2(comp(ex, d_, c), comp(ex, x_, c * nx_), comp(ex, y_, c * ny_), \
                      x_->varying, y_->varying, EXPR);                           \
        }                                                                        \
    } while (0)

#define UNOP(NC, EXPR)                                                           \
    do {                                                                         \
        slvm_val *d_ = &V[a[0]];                                                 \
        const slvm_val *x_ = &V[a[1]];                                           \
        int nx_ = slvm_type_ncomp((slvm_type)x_->type) == 1 ? 0 : 1;             \
        if (!d_->varying) {                                                      \
            for (int c = 0; c < (NC); c++) {                                     \
                float A = comp(ex, x_, c * nx_)[0];                              \
                d_->f[c] = (EXPR);                                               \
            }                                                                    \
        } else if (!ex->none_on) {                                               \
            int n = ex->n;                                                       \
            for (int c = 0; c < (NC); c++)                                       \
                KERN1(comp(ex, d_, c), comp(ex, x_, c * nx_), x_->varying, EXPR); \
        }                                                                        \
    } while (0)

/* Generic copy of k floats-per-point blocks (MOV, GETC, AGET...): dst block
   from src block, src broadcast when uniform. */
SLVM_WIDE static void copy_block(slvm_exec *ex, float *dst, int dvar, const float *src, int svar)
{
    int n = ex->n;
    if (!dvar) {
        dst[0] = src[0];
        return;
    }
    if (ex->all_on) {
        if (svar)
            memmove(dst, src, (size_t)n * sizeof *dst);
        else
            for (int i = 0; i < n; i++)
                dst[i] = src[0];
    } else {
        const unsigned char *m = ex->run;
        int s = svar ? 1 : 0;
        for (int i = 0; i < n; i++)
            dst[i] = m[i] ? src[i * s] : dst[i];
    }
}

static void copy_sblock(slvm_exec *ex, const char **dst, int dvar, const char *const *src, int svar)
{
    int n = ex->n;
    if (!dvar) {
        dst[0] = src[0];
        return;
    }
    for (int i = 0; i < n; i++)
        if (ex->all_on || ex->run[i])
            dst[i] = src[svar ? i : 0];
}

/* Whole-register move (also arrays). */
static void mov(slvm_exec *ex, slvm_val *d, const slvm_val *s)
{
    if (d->type == SLVM_T_STRING) {
        for (int e = 0; e < d->count; e++)
            copy_sblock(ex, d->s + (size_t)e * (d->varying ? (size_t)ex->n : 1u), d->varying,
                        s->s + (size_t)e * (s->varying ? (size_t)ex->n : 1u), s->varying);
        return;
    }
    int k = slvm_type_ncomp((slvm_type)d->type) * d->count;
    if (d->varying && ex->none_on)
        return;
    for (int c = 0; c < k; c++)
        copy_block(ex, comp(ex, d, c), d->varying, comp(ex, s, c), s->varying);
}

/* ---- matrices ------------------------------------------------------------ */

static void mat_mul(const float *x, const float *y, float *r)
{
    float t[16];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            float s = 0;
            for (int k = 0; k < 4; k++)
                s += x[i * 4 + k] * y[k * 4 + j];
            t[i * 4 + j] = s;
        }
    memcpy(r, t, sizeof t);
}

/* The builtins' Gauss-Jordan inverse (bi_matrix.c); singular gives zeros here,
   where the builtin's own callers want the identity. */
int slvm_mat_invert(const float *m, float *out)
{
    if (slvm_m_inverse(m, out) == 0)
        return 0;
    memset(out, 0, 16 * sizeof *out);
    return -1;
}

/* m &= (c != 0) per point: the condition of a varying if or while. */
static void mask_and(unsigned char *m, const slvm_val *c, int n)
{
    if (c->varying) {
        for (int i = 0; i < n; i++)
            m[i] = m[i] && c->f[i] != 0;
    } else if (c->f[0] == 0) {
        memset(m, 0, (size_t)n);
    }
}

static void getm(const slvm_exec *ex, const slvm_val *v, int i, float *m)
{
    int s = v->varying ? 1 : 0;
    for (int k = 0; k < 16; k++)
        m[k] = comp(ex, v, k)[i * s];
}

static void putm(const slvm_exec *ex, slvm_val *v, int i, const float *m)
{
    for (int k = 0; k < 16; k++)
        comp(ex, v, k)[i] = m[k];
}

/* Points an op with destination d computes: 1 for uniform, else n. */
static int npts(const slvm_exec *ex, const slvm_val *d) { return d->varying ? ex->n : 1; }
static int on(const slvm_exec *ex, const slvm_val *d, int i)
{
    return !d->varying || ex->all_on || ex->run[i];
}

/* ---- lights -------------------------------------------------------------- */

static int cat_match(const char *want, const char *have)
{
    int neg = 0;
    if (!want || !*want)
        return 1;
    if (*want == '-')
        neg = 1, want++;
    int found = 0;
    size_t wl = strlen(want);
    const char *p = have ? have : "";
    while (*p) {
        const char *q = strchr(p, ',');
        size_t l = q ? (size_t)(q - p) : strlen(p);
        while (l && *p == ' ')
            p++, l--;
        size_t l2 = l;
        while (l2 && p[l2 - 1] == ' ')
            l2--;
        if (l2 == wl && strncmp(p, want, wl) == 0)
            found = 1;
        if (!q)
            break;
        p = q + 1;
    }
    return neg ? !found : found;
}

static void free_lights(slvm_exec *ex)
{
    free(ex->lights);
    free(ex->lightbuf);
    free(ex->lightmask);
    ex->lights = NULL;
    ex->lightbuf = NULL;
    ex->lightmask = NULL;
    ex->lights_cap = 0;
    ex->nlights = 0;
    ex->lights_valid = 0;
}

/* Runs the host's lights for the points Ps (3n SoA).  The buffers belong to
 * the exec (one per thread) and are kept from grid to grid, grown when the
 * host has more lights; each light's slot is zeroed before its light_run
 * (the slvm_light_grid contract). */
static int run_lights(slvm_exec *ex, const float *Ps)
{
    int n = ex->n;
    size_t sn = (size_t)n;
    ex->nlights = 0;
    ex->lights_valid = 1;
    if (!ex->host.light_count || !ex->host.light_run)
        return 0;
    int nl = ex->host.light_count(ex->host.user);
    if (nl <= 0)
        return 0;
    if (nl > ex->lights_cap) {
        free_lights(ex);
        ex->lights_valid = 1;
        ex->lights = calloc((size_t)nl, sizeof *ex->lights);
        ex->lightbuf = malloc(((size_t)nl * 12 + 3) * sn * sizeof(float));
        ex->lightmask = malloc((size_t)nl * sn);
        if (!ex->lights || !ex->lightbuf || !ex->lightmask) {
            free_lights(ex);
            slvm_exec_fail(ex, "out of memory for %d lights", nl);
            return -1;
        }
        ex->lights_cap = nl;
    }
    const slvm_val *N = &ex->gvals[SLVM_G_N];
    float *Nbuf = NULL;
    if (!N->varying) {
        Nbuf = ex->lightbuf + (size_t)ex->lights_cap * 12 * sn;
        for (int c = 0; c < 3; c++)
            for (int i = 0; i < n; i++)
                Nbuf[c * n + i] = N->f[c];
    }
    int k = 0;
    for (int j = 0; j < nl; j++) {
        slvm_light *l = &ex->lights[k];
        slvm_light_grid g;
        memset(&g, 0, sizeof g);
        g.n = n;
        g.nu = ex->nu;
        g.nv = ex->nv;
        g.Ps = Ps;
        g.N = Nbuf ? Nbuf : N->f;
        g.mask = ex->hostmask;
        g.L = ex->lightbuf + (size_t)k * 12 * sn;
        g.Cl = g.L + 3 * sn;
        g.Ol = g.Cl + 3 * sn;
        g.on = ex->lightmask + (size_t)k * sn;
        memset(g.L, 0, 9 * sn * sizeof(float));
        memset(g.on, 0, sn);
        g.category = "";
        if (ex->host.light_run(ex->host.user, j, &g) != 0)
            continue; /* a light that fails lights nothing */
        for (size_t i = 0; i < 3 * sn; i++)
            g.L[i] = -g.L[i]; /* surface to light */
        memset(l, 0, sizeof *l);
        l->L = g.L;
        l->Cl = g.Cl;
        l->Ol = g.Ol;
        l->Ln = g.Ol + 3 * sn;
        l->ln_ready = 0;
        l->on = g.on;
        l->ambient = g.ambient;
        l->category = g.category ? g.category : "";
        l->handle = g.handle;
        l->nonspecular = g.nonspecular != 0;
        l->nondiffuse = g.nondiffuse != 0;
        k++;
    }
    ex->nlights = k;
    return 0;
}

/* P as a 3n array (expanding a uniform binding into scratch). */
static const float *varying_P(slvm_exec *ex, const slvm_val *p)
{
    if (p->varying)
        return p->f;
    int n = ex->n;
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < n; i++)
            ex->pscratch[c * n + i] = p->f[c];
    return ex->pscratch;
}

int slvm_exec_lights(slvm_exec *ex, slvm_light **lights)
{
    if (!ex->lights_valid) {
        ex->lights_pos = ex->sh->global_reg[SLVM_G_P];
        run_lights(ex, varying_P(ex, &ex->gvals[SLVM_G_P]));
    }
    *lights = ex->lights;
    return ex->nlights;
}

/* d = sign * (p - q) where run is on (p, q strides 1 varying, 0 uniform):
   L of illuminate (Ps - pos) and solar (+-axis or -N, q = 0: exact). */
SLVM_WIDE static void light_dir(float *d, const float *p, int sp, const float *q, int sq, float sign,
                                const unsigned char *run, int n)
{
    if (sp && !sq) {
        float q0 = q[0];
        for (int i = 0; i < n; i++)
            d[i] = run[i] ? sign * (p[i] - q0) : d[i];
    } else if (sp && sq) {
        for (int i = 0; i < n; i++)
            d[i] = run[i] ? sign * (p[i] - q[i]) : d[i];
    } else {
        for (int i = 0; i < n; i++)
            d[i] = run[i] ? sign * (p[0] - q[i * sq]) : d[i];
    }
}

/* run[i] &= L within angle of the axis (cos cosang): L.A >= cos * |L||A|, a
   zero L or axis counting as inside. */
SLVM_WIDE static void light_cone(unsigned char *run, const float *L, const slvm_exec *ex,
                                 const slvm_val *axis, float cosang, int n)
{
    const float *lx = L, *ly = L + n, *lz = L + 2 * n;
    const float *ax = axis->f, *ay = comp(ex, axis, 1), *az = comp(ex, axis, 2);
    if (!axis->varying) {
        float x = ax[0], y = ay[0], z = az[0], aa = x * x + y * y + z * z;
        for (int i = 0; i < n; i++) {
            float d = lx[i] * x + ly[i] * y + lz[i] * z;
            float len = sqrtf((lx[i] * lx[i] + ly[i] * ly[i] + lz[i] * lz[i]) * aa);
            run[i] = run[i] && (len == 0.0f || d >= cosang * len);
        }
        return;
    }
    for (int i = 0; i < n; i++) {
        float d = lx[i] * ax[i] + ly[i] * ay[i] + lz[i] * az[i];
        float len = sqrtf((lx[i] * lx[i] + ly[i] * ly[i] + lz[i] * lz[i]) *
                          (ax[i] * ax[i] + ay[i] * ay[i] + az[i] * az[i]));
        run[i] = run[i] && (len == 0.0f || d >= cosang * len);
    }
}

/* ILLUMNEXT: advances the top LOOP entry to the next light reaching a point. */
static int illum_next(slvm_exec *ex, const uint32_t *a)
{
    slvm_val *V = ex->vals;
    slvm_mask_entry *e = top(ex, ENT_LOOP, "ILLUMNEXT");
    if (!e)
        return 0;
    int n = ex->n;
    if (!ex->lights_valid || ex->lights_pos != (int)a[1]) {
        ex->lights_pos = (int)a[1];
        run_lights(ex, varying_P(ex, &V[a[1]]));
        if (ex->failed)
            return 0;
    }
    const char *cat = a[0] != SLO_NONE ? (V[a[0]].s[0] ? V[a[0]].s[0] : "") : NULL;
    const slvm_val *axis = a[2] != SLO_NONE ? &V[a[2]] : NULL;
    float cosang = -2;
    if (axis && a[3] != SLO_NONE) {
        float ang = V[a[3]].f[0];
        cosang = ang >= 3.14159265f ? -2.0f : cosf(ang);
    }
    for (int j = e->cursor + 1; j < ex->nlights; j++) {
        const slvm_light *l = &ex->lights[j];
        if (l->ambient || (cat && !cat_match(cat, l->category)))
            continue;
        int any = 0;
        for (int i = 0; i < n; i++)
            ex->run[i] = e->b[i] && l->on[i];
        if (cosang > -1.5f)
            light_cone(ex->run, l->L, ex, axis, cosang, n);
        for (int i = 0; i < n; i++)
            any |= ex->run[i];
        if (!any)
            continue;
        e->cursor = j;
        /* L, Cl, Ol read this light */
        int gl = ex->sh->global_reg[SLVM_G_L], gc = ex->sh->global_reg[SLVM_G_CL],
            go = ex->sh->global_reg[SLVM_G_OL];
        if (gl >= 0)
            V[gl].f = l->L, V[gl].varying = 1;
        if (gc >= 0)
            V[gc].f = l->Cl, V[gc].varying = 1;
        if (go >= 0)
            V[go].f = l->Ol, V[go].varying = 1;
        ex->gvals[SLVM_G_L].f = l->L;
        ex->gvals[SLVM_G_CL].f = l->Cl;
        ex->gvals[SLVM_G_OL].f = l->Ol;
        ex->cur_light = l;
        mask_update(ex);
        return 1;
    }
    e->cursor = ex->nlights;
    ex->cur_light = NULL;
    memset(ex->run, 0, (size_t)n);
    mask_update(ex);
    return 0;
}

const slvm_light *slvm_exec_current_light(slvm_exec *ex) { return ex->cur_light; }

/* ILLUMINATE / SOLAR in a light shader. */
static int illuminate(slvm_exec *ex, const uint32_t *a, int solar)
{
    slvm_val *V = ex->vals;
    int n = ex->n;
    slvm_mask_entry *e = push(ex, ENT_IF);
    if (!e)
        return 0;
    slvm_val *L = &ex->gvals[SLVM_G_L];
    static const float zero = 0.0f;
    if (solar) {
        const slvm_val *axis = a[0] != SLO_NONE ? &V[a[0]] : NULL;
        const slvm_val *N = &ex->gvals[SLVM_G_N];
        const slvm_val *src = axis ? axis : N;
        for (int c = 0; c < 3; c++)
            light_dir(comp(ex, L, c), comp(ex, src, c), src->varying, &zero, 0, axis ? 1.0f : -1.0f,
                      ex->run, n);
    } else {
        const slvm_val *pos = &V[a[0]];
        const slvm_val *Ps = &ex->gvals[SLVM_G_PS];
        const slvm_val *axis = a[1] != SLO_NONE ? &V[a[1]] : NULL;
        const slvm_val *angle = a[2] != SLO_NONE ? &V[a[2]] : NULL;
        for (int c = 0; c < 3; c++)
            light_dir(comp(ex, L, c), comp(ex, Ps, c), Ps->varying, comp(ex, pos, c), pos->varying,
                      1.0f, ex->run, n);
        /* the points outside the cone (an angle of PI or more: none) */
        if (axis && angle && angle->f[0] < 3.14159265f)
            light_cone(ex->run, L->f, ex, axis, cosf(angle->f[0]), n);
    }
    memcpy(e->b, ex->run, (size_t)n);
    for (int i = 0; i < n; i++)
        ex->illum_on[i] |= ex->run[i];
    ex->illum_ran = 1;
    mask_update(ex);
    return !ex->none_on;
}

/* ---- the interpreter ----------------------------------------------------- */

/* One copy of the interpreter per vector width (SLVM_WIDE): the op loops
   above are inlined into it, so each copy runs them in its own vectors. */
SLVM_WIDE static int run_code(slvm_exec *ex, uint32_t pc, uint32_t end)
{
    const slvm_shader *sh = ex->sh;
    const uint32_t *code = sh->code;
    slvm_val *V = ex->vals;
    slvm_val args[256];
    while (pc < end && !ex->failed) {
        uint32_t w = code[pc];
        const uint32_t *a = code + pc + 1;
        uint32_t nops = (w >> 8) & 0xFF;
        uint32_t next = pc + 1 + nops;
        ex->pc = pc;
        if (ex->step_limit && ++ex->steps > ex->step_limit) {
            slvm_exec_fail(ex, "step limit of %ld instructions reached", ex->step_limit);
            break;
        }
        vmdispatch(w & 0xFF)
        {
            vmcase(SLVM_OP_NOP) vmbreak;
            vmcase(SLVM_OP_MOV)
            {
                mov(ex, &V[a[0]], &V[a[1]]);
                vmbreak;
            }
            vmcase(SLVM_OP_FTOT) UNOP(3, A); vmbreak;
            vmcase(SLVM_OP_FTOM) UNOP(16, (c % 5 == 0) ? A : 0.0f); vmbreak;
            vmcase(SLVM_OP_TRIPLE)
            {
                slvm_val *d = &V[a[0]];
                if (d->varying && ex->none_on)
                    vmbreak;
                for (int c = 0; c < 3; c++)
                    copy_block(ex, comp(ex, d, c), d->varying, V[a[1 + c]].f, V[a[1 + c]].varying);
                vmbreak;
            }
            vmcase(SLVM_OP_MAT16)
            {
                slvm_val *d = &V[a[0]];
                if (d->varying && ex->none_on)
                    vmbreak;
                for (int c = 0; c < 16; c++)
                    copy_block(ex, comp(ex, d, c), d->varying, V[a[1 + c]].f, V[a[1 + c]].varying);
                vmbreak;
            }
            vmcase(SLVM_OP_GETC)
            {
                slvm_val *d = &V[a[0]];
                const slvm_val *s = &V[a[1]];
                if (d->varying && ex->none_on)
                    vmbreak;
                copy_block(ex, d->f, d->varying, comp(ex, s, (int)a[2]), s->varying);
                vmbreak;
            }
            vmcase(SLVM_OP_SETC)
            {
                slvm_val *d = &V[a[0]];
                const slvm_val *s = &V[a[2]];
                if (d->varying && ex->none_on)
                    vmbreak;
                copy_block(ex, comp(ex, d, (int)a[1]), d->varying, s->f, s->varying);
                vmbreak;
            }
            vmcase(SLVM_OP_AGET)
            vmcase(SLVM_OP_ASET)
            {
                int get = (w & 0xFF) == SLVM_OP_AGET;
                slvm_val *arr = &V[a[get ? 1 : 0]];
                slvm_val *x = &V[a[get ? 0 : 2]];
                const slvm_val *idx = &V[a[get ? 2 : 1]];
                int len = arr->count, n = ex->n;
                int nc = arr->type == SLVM_T_STRING ? 1 : slvm_type_ncomp((slvm_type)arr->type);
                size_t astride = arr->varying ? (size_t)n : 1u;
                size_t xstride = x->varying ? (size_t)n : 1u;
                slvm_val *d = get ? x : arr;
                if (d->varying && ex->none_on)
                    vmbreak;
                if (!idx->varying) {
                    float fi = floorf(idx->f[0]);
                    if (!(fi >= 0 && fi < (float)len)) {
                        slvm_exec_fail(ex, "array index %g out of range [0,%d)", (double)fi, len);
                        vmbreak;
                    }
                    int e = (int)fi;
                    for (int c = 0; c < nc; c++) {
                        size_t ai = ((size_t)e * (size_t)nc + (size_t)c) * astride;
                        size_t xi = (size_t)c * xstride;
                        if (arr->type == SLVM_T_STRING) {
                            if (get)
                                copy_sblock(ex, x->s + xi, x->varying, arr->s + ai, arr->varying);
                            else
                                copy_sblock(ex, arr->s + ai, arr->varying, x->s + xi, x->varying);
                        } else if (get) {
                            copy_block(ex, x->f + xi, x->varying, arr->f + ai, arr->varying);
                        } else {
                            copy_block(ex, arr->f + ai, arr->varying, x->f + xi, x->varying);
                        }
                    }
                    vmbreak;
                }
                /* varying index: per point (d is varying here) */
                for (int i = 0; i < n; i++) {
                    if (!ex->all_on && !ex->run[i])
                        continue;
                    float fi = floorf(idx->f[i]);
                    if (!(fi >= 0 && fi < (float)len)) {
                        slvm_exec_fail(ex, "array index %g out of range [0,%d)", (double)fi, len);
                        break;
                    }
                    int e = (int)fi;
                    size_t ap = arr->varying ? (size_t)i : 0u, xp = x->varying ? (size_t)i : 0u;
                    for (int c = 0; c < nc; c++) {
                        size_t ai = ((size_t)e * (size_t)nc + (size_t)c) * astride + ap;
                        size_t xi = (size_t)c * xstride + xp;
                        if (arr->type == SLVM_T_STRING) {
                            if (get)
                                x->s[xi] = arr->s[ai];
                            else
                                arr->s[ai] = x->s[xi];
                        } else if (get) {
                            x->f[xi] = arr->f[ai];
                        } else {
                            arr->f[ai] = x->f[xi];
                        }
                    }
                }
                vmbreak;
            }
            vmcase(SLVM_OP_SELECT)
            {
                slvm_val *d = &V[a[0]];
                const slvm_val *c = &V[a[1]], *x = &V[a[2]], *y = &V[a[3]];
                int n = ex->n;
                if (d->varying && ex->none_on)
                    vmbreak;
                if (d->type == SLVM_T_STRING) {
                    for (int i = 0; i < npts(ex, d); i++)
                        if (on(ex, d, i))
                            d->s[i] = c->f[c->varying ? i : 0] != 0 ? x->s[x->varying ? i : 0]
                                                                    : y->s[y->varying ? i : 0];
                    vmbreak;
                }
                int nc = slvm_type_ncomp((slvm_type)d->type);
                for (int k = 0; k < nc; k++) {
                    float *D = comp(ex, d, k);
                    const float *X = comp(ex, x, k), *Y = comp(ex, y, k);
                    int sx = x->varying, sy = y->varying, sc = c->varying;
                    if (!d->varying) {
                        D[0] = c->f[0] != 0 ? X[0] : Y[0];
                        continue;
                    }
                    for (int i = 0; i < n; i++) {
                        float r = c->f[i * sc] != 0 ? X[i * sx] : Y[i * sy];
                        D[i] = (ex->all_on || ex->run[i]) ? r : D[i];
                    }
                }
                vmbreak;
            }
            vmcase(SLVM_OP_ADDF) BINOP(1, A + B); vmbreak;
            vmcase(SLVM_OP_SUBF) BINOP(1, A - B); vmbreak;
            vmcase(SLVM_OP_MULF) BINOP(1, A * B); vmbreak;
            vmcase(SLVM_OP_DIVF) BINOP(1, A / B); vmbreak;
            vmcase(SLVM_OP_NEGF) UNOP(1, -A); vmbreak;
            vmcase(SLVM_OP_ADDT) BINOP(3, A + B); vmbreak;
            vmcase(SLVM_OP_SUBT) BINOP(3, A - B); vmbreak;
            vmcase(SLVM_OP_MULT) BINOP(3, A * B); vmbreak;
            vmcase(SLVM_OP_DIVT) BINOP(3, A / B); vmbreak;
            vmcase(SLVM_OP_NEGT) UNOP(3, -A); vmbreak;
            vmcase(SLVM_OP_MULTF) BINOP(3, A * B); vmbreak;
            vmcase(SLVM_OP_DIVTF) BINOP(3, A / B); vmbreak;
            vmcase(SLVM_OP_DOT)
            {
                slvm_val *d = &V[a[0]];
                const slvm_val *x = &V[a[1]], *y = &V[a[2]];
                if (d->varying && ex->none_on)
                    vmbreak;
                int n = npts(ex, d);
                const float *x0 = comp(ex, x, 0), *x1 = comp(ex, x, 1), *x2 = comp(ex, x, 2);
                const float *y0 = comp(ex, y, 0), *y1 = comp(ex, y, 1), *y2 = comp(ex, y, 2);
                int sx = x->varying, sy = y->varying;
                float *D = d->f;
                if (d->varying && ex->all_on && sx && sy) {
                    for (int i = 0; i < n; i++)
                        D[i] = x0[i] * y0[i] + x1[i] * y1[i] + x2[i] * y2[i];
                } else {
                    for (int i = 0; i < n; i++) {
                        float r = x0[i * sx] * y0[i * sy] + x1[i * sx] * y1[i * sy] +
                                  x2[i * sx] * y2[i * sy];
                        D[i] = on(ex, d, i) ? r : D[i];
                    }
                }
                vmbreak;
            }
            vmcase(SLVM_OP_CROSS)
            {
                slvm_val *d = &V[a[0]];
                const slvm_val *x = &V[a[1]], *y = &V[a[2]];
                if (d->varying && ex->none_on)
                    vmbreak;
                int n = npts(ex, d);
                const float *x0 = comp(ex, x, 0), *x1 = comp(ex, x, 1), *x2 = comp(ex, x, 2);
                const float *y0 = comp(ex, y, 0), *y1 = comp(ex, y, 1), *y2 = comp(ex, y, 2);
                float *d0 = comp(ex, d, 0), *d1 = comp(ex, d, 1), *d2 = comp(ex, d, 2);
                int sx = x->varying, sy = y->varying;
                for (int i = 0; i < n; i++) {
                    float ax = x0[i * sx], ay = x1[i * sx], az = x2[i * sx];
                    float bx = y0[i * sy], by = y1[i * sy], bz = y2[i * sy];
                    float rx = ay * bz - az * by, ry = az * bx - ax * bz, rz = ax * by - ay * bx;
                    if (on(ex, d, i)) {
                        d0[i] = rx;
                        d1[i] = ry;
                        d2[i] = rz;
                    }
                }
                vmbreak;
            }
            vmcase(SLVM_OP_MULMM)
            vmcase(SLVM_OP_DIVMM)
            {
                slvm_val *d = &V[a[0]];
                const slvm_val *x = &V[a[1]], *y = &V[a[2]];
                if (d->varying && ex->none_on)
                    vmbreak;
                int div = (w & 0xFF) == SLVM_OP_DIVMM;
                float mx[16], my[16], r[16] = {0}; /* (set before use; -O3 cannot tell) */
                int uni = !x->varying && !y->varying;
                if (uni) {
                    getm(ex, x, 0, mx);
                    getm(ex, y, 0, my);
                    if (div)
                        slvm_mat_invert(my, my);
                    mat_mul(mx, my, r);
                }
                for (int i = 0; i < npts(ex, d); i++) {
                    if (!on(ex, d, i))
                        continue;
                    if (!uni) {
                        getm(ex, x, i, mx);
                        getm(ex, y, i, my);
                        if (div)
                            slvm_mat_invert(my, my);
                        mat_mul(mx, my, r);
                    }
                    putm(ex, d, i, r);
                }
                vmbreak;
            }
            vmcase(SLVM_OP_LTF) BINOP(1, (float)(A < B)); vmbreak;
            vmcase(SLVM_OP_LEF) BINOP(1, (float)(A <= B)); vmbreak;
            vmcase(SLVM_OP_GTF) BINOP(1, (float)(A > B)); vmbreak;
            vmcase(SLVM_OP_GEF) BINOP(1, (float)(A >= B)); vmbreak;
            vmcase(SLVM_OP_EQF) BINOP(1, (float)(A == B)); vmbreak;
            vmcase(SLVM_OP_NEF) BINOP(1, (float)(A != B)); vmbreak;
            vmcase(SLVM_OP_AND) BINOP(1, (float)(A != 0 && B != 0)); vmbreak;
            vmcase(SLVM_OP_OR) BINOP(1, (float)(A != 0 || B != 0)); vmbreak;
            vmcase(SLVM_OP_NOT) UNOP(1, (float)(A == 0)); vmbreak;
            vmcase(SLVM_OP_EQT)
            vmcase(SLVM_OP_NET)
            vmcase(SLVM_OP_EQM)
            vmcase(SLVM_OP_NEM)
            {
                int o = (int)(w & 0xFF);
                slvm_val *d = &V[a[0]];
                const slvm_val *x = &V[a[1]], *y = &V[a[2]];
                if (d->varying && ex->none_on)
                    vmbreak;
                int nc = (o == SLVM_OP_EQT || o == SLVM_OP_NET) ? 3 : 16;
                int neg = o == SLVM_OP_NET || o == SLVM_OP_NEM;
                int sx = x->varying, sy = y->varying;
                for (int i = 0; i < npts(ex, d); i++) {
                    if (!on(ex, d, i))
                        continue;
                    int eq = 1;
                    for (int c = 0; c < nc; c++)
                        eq &= comp(ex, x, c)[i * sx] == comp(ex, y, c)[i * sy];
                    d->f[i] = (float)(neg ? !eq : eq);
                }
                vmbreak;
            }
            vmcase(SLVM_OP_EQS)
            vmcase(SLVM_OP_NES)
            {
                slvm_val *d = &V[a[0]];
                const slvm_val *x = &V[a[1]], *y = &V[a[2]];
                int neg = (w & 0xFF) == SLVM_OP_NES;
                if (d->varying && ex->none_on)
                    vmbreak;
                for (int i = 0; i < npts(ex, d); i++) {
                    if (!on(ex, d, i))
                        continue;
                    const char *p = x->s[x->varying ? i : 0], *q = y->s[y->varying ? i : 0];
                    int eq = strcmp(p ? p : "", q ? q : "") == 0;
                    d->f[i] = (float)(neg ? !eq : eq);
                }
                vmbreak;
            }
            vmcase(SLVM_OP_JMP) next = a[0]; vmbreak;
            vmcase(SLVM_OP_BRT) if (V[a[0]].f[0] != 0) next = a[1]; vmbreak;
            vmcase(SLVM_OP_BRF) if (V[a[0]].f[0] == 0) next = a[1]; vmbreak;
            vmcase(SLVM_OP_JNONE) if (ex->none_on) next = a[0]; vmbreak;
            vmcase(SLVM_OP_HALT) next = end; vmbreak;
            vmcase(SLVM_OP_PARAM) if (ex->pset[a[0]]) next = a[1]; vmbreak;
            vmcase(SLVM_OP_IFV)
            {
                slvm_mask_entry *e = push(ex, ENT_IF);
                if (!e)
                    vmbreak;
                mask_and(ex->run, &V[a[0]], ex->n);
                memcpy(e->b, ex->run, (size_t)ex->n);
                mask_update(ex);
                if (ex->none_on)
                    next = a[1];
                vmbreak;
            }
            vmcase(SLVM_OP_ELSEV)
            {
                slvm_mask_entry *e = top(ex, ENT_IF, "ELSEV");
                if (!e)
                    vmbreak;
                for (int i = 0; i < ex->n; i++)
                    ex->run[i] = e->a[i] && !e->b[i];
                mask_update(ex);
                if (ex->none_on)
                    next = a[0];
                vmbreak;
            }
            vmcase(SLVM_OP_ENDV)
            {
                slvm_mask_entry *e = top(ex, ENT_IF, "ENDV");
                if (!e)
                    vmbreak;
                memcpy(ex->run, e->a, (size_t)ex->n);
                ex->depth--;
                mask_update(ex);
                vmbreak;
            }
            vmcase(SLVM_OP_LOOPV)
            {
                slvm_mask_entry *e = push(ex, ENT_LOOP);
                if (e)
                    memcpy(e->b, ex->run, (size_t)ex->n);
                vmbreak;
            }
            vmcase(SLVM_OP_WHILEV)
            {
                slvm_mask_entry *e = top(ex, ENT_LOOP, "WHILEV");
                if (!e)
                    vmbreak;
                mask_and(e->b, &V[a[0]], ex->n);
                memcpy(ex->run, e->b, (size_t)ex->n);
                mask_update(ex);
                if (ex->none_on)
                    next = a[1];
                vmbreak;
            }
            vmcase(SLVM_OP_NEXTV)
            {
                slvm_mask_entry *e = top(ex, ENT_LOOP, "NEXTV");
                if (!e)
                    vmbreak;
                memcpy(ex->run, e->b, (size_t)ex->n);
                mask_update(ex);
                vmbreak;
            }
            vmcase(SLVM_OP_ENDLOOPV)
            {
                slvm_mask_entry *e = top(ex, ENT_LOOP, "ENDLOOPV");
                if (!e)
                    vmbreak;
                memcpy(ex->run, e->a, (size_t)ex->n);
                ex->depth--;
                ex->cur_light = NULL;
                mask_update(ex);
                vmbreak;
            }
            vmcase(SLVM_OP_BREAKV) leave(ex, a[0], 1); vmbreak;
            vmcase(SLVM_OP_CONTV) leave(ex, a[0], 0); vmbreak;
            vmcase(SLVM_OP_ILLUMNEXT) if (!illum_next(ex, a)) next = a[4]; vmbreak;
            vmcase(SLVM_OP_ILLUMINATE) if (!illuminate(ex, a, 0)) next = a[3]; vmbreak;
            vmcase(SLVM_OP_SOLAR) if (!illuminate(ex, a, 1)) next = a[2]; vmbreak;
            vmcase(SLVM_OP_CALL)
            vmcase(SLVM_OP_DSOCALL)
            {
                const slvm_call *c = &sh->calls[a[0]];
                uint32_t res = a[1];
                int nargs = (int)nops - 2;
                slvm_val dummy = {NULL, NULL, SLVM_T_VOID, 0, 1};
                slvm_val *ret = res == SLO_NONE ? &dummy : &V[res];
                if (ex->none_on && (res == SLO_NONE || ret->varying))
                    vmbreak;
                for (int i = 0; i < nargs; i++)
                    args[i] = V[a[2 + i]];
                if ((w & 0xFF) == SLVM_OP_CALL)
                    c->fn(ex, ret, args, nargs);
                else
                    slvm_dso_call(ex, c, ret, args, nargs);
                vmbreak;
            }
        default:
            slvm_exec_fail(ex, "bad opcode %u", (unsigned)(w & 0xFF));
            vmbreak;
        }
        pc = next;
    }
    if (ex->failed) {
        char where[160];
        slvm_pc_line(sh, ex->pc, where, sizeof where);
        if (where[0]) {
            char msg[sizeof ex->err];
            size_t wl = strlen(where);
            if (wl + 2 < sizeof msg) {
                memcpy(msg, where, wl);
                msg[wl] = ':';
                msg[wl + 1] = ' ';
                size_t el = strlen(ex->err);
                if (el > sizeof msg - wl - 3)
                    el = sizeof msg - wl - 3;
                memcpy(msg + wl + 2, ex->err, el);
                msg[wl + 2 + el] = 0;
                memcpy(ex->err, msg, sizeof msg);
            }
        }
        return -1;
    }
    return 0;
}

/* ---- exec setup ---------------------------------------------------------- */

static size_t reg_floats(const slvm_reg *r, int n)
{
    if (r->type == SLVM_T_STRING)
        return 0;
    return (size_t)r->ncomp * (size_t)(r->arraylen ? r->arraylen : 1) *
           ((r->flags & SLO_R_VARYING) ? (size_t)n : 1u);
}

static size_t reg_strings(const slvm_reg *r, int n)
{
    if (r->type != SLVM_T_STRING)
        return 0;
    return (size_t)(r->arraylen ? r->arraylen : 1) * ((r->flags & SLO_R_VARYING) ? (size_t)n : 1u);
}

slvm_exec *slvm_exec_create(const slvm_instance *inst, const slvm_host *host, int nu, int nv)
{
    if (!inst || nu < 1 || nv < 1 || (long)nu * nv > (1L << 24))
        return NULL;
    const slvm_shader *sh = inst->sh;
    slvm_exec *ex = calloc(1, sizeof *ex);
    if (!ex)
        return NULL;
    int n = nu * nv;
    ex->n = n;
    ex->nu = nu;
    ex->nv = nv;
    ex->inst = inst;
    ex->sh = sh;
    if (host)
        ex->host = *host;
    size_t nf = 0, ns = 0;
    for (int i = 0; i < sh->nregs; i++) {
        nf += reg_floats(&sh->regs[i], n);
        ns += reg_strings(&sh->regs[i], n);
    }
    /* globals without a register still get storage (builtins read them) */
    for (int g = 0; g < SLVM_G_COUNT; g++)
        if (sh->global_reg[g] < 0 && slvm_global_type(g) != SLVM_T_STRING)
            nf += (size_t)slvm_type_ncomp(slvm_global_type(g)) * (slvm_global_varying(g) ? (size_t)n : 1u);
    ex->maxdepth = sh->npush + 1;
    ex->arena = calloc(nf + 1, sizeof(float));
    ex->sarena = calloc(ns + 1, sizeof(char *));
    ex->vals = calloc((size_t)sh->nregs + 1, sizeof *ex->vals);
    ex->run = calloc((size_t)n, 1);
    ex->hostmask = calloc((size_t)n, 1);
    ex->illum_on = calloc((size_t)n, 1);
    ex->pset = calloc((size_t)sh->nregs + 1, 1);
    ex->pbound = calloc((size_t)sh->nregs + 1, sizeof *ex->pbound);
    ex->stack = calloc((size_t)ex->maxdepth, sizeof *ex->stack);
    ex->stackbuf = calloc((size_t)ex->maxdepth * 2, (size_t)n);
    ex->pscratch = calloc(3 * (size_t)n, sizeof(float));
    if (!ex->arena || !ex->sarena || !ex->vals || !ex->run || !ex->hostmask || !ex->illum_on ||
        !ex->pset || !ex->pbound || !ex->stack || !ex->stackbuf || !ex->pscratch) {
        slvm_exec_destroy(ex);
        return NULL;
    }
    ex->mask = ex->run;
    for (int d = 0; d < ex->maxdepth; d++) {
        ex->stack[d].a = ex->stackbuf + (size_t)(2 * d) * (size_t)n;
        ex->stack[d].b = ex->stackbuf + (size_t)(2 * d + 1) * (size_t)n;
    }
    float *fp = ex->arena;
    const char **sp = ex->sarena;
    for (int i = 0; i < sh->nregs; i++) {
        const slvm_reg *r = &sh->regs[i];
        slvm_val *v = &ex->vals[i];
        v->type = r->type;
        v->varying = (r->flags & SLO_R_VARYING) != 0;
        v->count = r->arraylen ? r->arraylen : 1;
        if (r->type == SLVM_T_STRING) {
            v->s = sp;
            sp += reg_strings(r, n);
        } else {
            v->f = fp;
            fp += reg_floats(r, n);
        }
        if (r->flags & SLO_R_CONST) {
            size_t words = (size_t)(r->type == SLVM_T_STRING ? 1 : r->ncomp) * (size_t)v->count;
            for (size_t k = 0; k < words; k++) {
                uint32_t wv = sh->cwords[r->value + k];
                if (r->type == SLVM_T_STRING)
                    v->s[k] = sh->strings[wv];
                else
                    memcpy(&v->f[k], &wv, 4);
            }
        }
        if (r->type == SLVM_T_STRING)
            for (size_t k = 0; k < reg_strings(r, n); k++)
                if (!v->s[k])
                    v->s[k] = "";
    }
    for (int g = 0; g < SLVM_G_COUNT; g++) {
        slvm_val *gv = &ex->gstore[g];
        if (sh->global_reg[g] >= 0) {
            *gv = ex->vals[sh->global_reg[g]];
        } else {
            gv->type = slvm_global_type(g);
            gv->varying = slvm_global_varying(g);
            gv->count = 1;
            gv->f = fp;
            fp += (size_t)slvm_type_ncomp(gv->type) * (gv->varying ? (size_t)n : 1u);
        }
        ex->gvals[g] = *gv;
    }
    return ex;
}

void slvm_exec_destroy(slvm_exec *ex)
{
    if (!ex)
        return;
    free_strs(ex);
    free(ex->strs);
    free_lights(ex);
    free(ex->arena);
    free(ex->sarena);
    free(ex->vals);
    free(ex->run);
    free(ex->hostmask);
    free(ex->illum_on);
    free(ex->pset);
    free(ex->pbound);
    free(ex->stack);
    free(ex->stackbuf);
    free(ex->pscratch);
    free(ex);
}

int slvm_exec_bind(slvm_exec *ex, slvm_global g, float *data, int varying)
{
    if ((unsigned)g >= SLVM_G_COUNT)
        return -1;
    if (!data) {
        ex->gbind[g] = NULL;
        return 0;
    }
    if (!varying && slvm_global_varying((int)g) && (ex->sh->gwritten & (1u << g))) {
        ex->failed = 0;
        slvm_exec_fail(ex, "global %s is written by the shader: bind it varying",
                       slvm_global_name((int)g));
        ex->bind_failed = 1;
        return -1;
    }
    ex->gbind[g] = data;
    ex->gbind_varying[g] = varying != 0;
    return 0;
}

int slvm_exec_bind_param(slvm_exec *ex, const char *name, const float *data)
{
    int i = slvm_shader_param_index(ex->sh, name);
    if (i < 0)
        return -1;
    uint32_t r = ex->sh->params[i];
    if (!(ex->sh->regs[r].flags & SLO_R_VARYING) || ex->sh->regs[r].type == SLVM_T_STRING)
        return -1;
    ex->pbound[r] = data;
    return 0;
}

/* Puts the bindings and parameter values in place for a run. */
static void prepare(slvm_exec *ex, const unsigned char *mask)
{
    const slvm_shader *sh = ex->sh;
    const slvm_instance *inst = ex->inst;
    int n = ex->n;
    free_strs(ex);
    ex->failed = 0;
    ex->err[0] = 0;
    ex->steps = 0;
    ex->depth = 0;
    ex->lights_valid = 0;
    ex->cur_light = NULL;
    ex->illum_ran = 0;
    memset(ex->illum_on, 0, (size_t)n);
    for (int i = 0; i < n; i++)
        ex->run[i] = mask ? mask[i] != 0 : 1;
    memcpy(ex->hostmask, ex->run, (size_t)n);
    mask_update(ex);
    for (int g = 0; g < SLVM_G_COUNT; g++) {
        slvm_val v = ex->gstore[g];
        if (ex->gbind[g]) {
            v.f = ex->gbind[g];
            v.varying = ex->gbind_varying[g];
        }
        ex->gvals[g] = v;
        if (sh->global_reg[g] >= 0)
            ex->vals[sh->global_reg[g]] = v;
    }
    memset(ex->pset, 0, (size_t)sh->nregs);
    for (int p = 0; p < sh->nparams; p++) {
        uint32_t r = sh->params[p];
        slvm_val *v = &ex->vals[r];
        const slvm_reg *rg = &sh->regs[r];
        if (ex->pbound[r]) {
            memcpy(v->f, ex->pbound[r], reg_floats(rg, n) * sizeof(float));
            ex->pset[r] = 1;
        } else if (inst->set[p]) {
            int vary = v->varying;
            size_t per = (size_t)(rg->type == SLVM_T_STRING ? 1 : rg->ncomp) * (size_t)v->count;
            for (size_t k = 0; k < per; k++) {
                if (rg->type == SLVM_T_STRING) {
                    for (int i = 0; i < (vary ? n : 1); i++)
                        v->s[k * (vary ? (size_t)n : 1u) + (size_t)i] = inst->s[p][k];
                } else {
                    for (int i = 0; i < (vary ? n : 1); i++)
                        v->f[k * (vary ? (size_t)n : 1u) + (size_t)i] = inst->f[p][k];
                }
            }
            ex->pset[r] = 1;
        }
    }
}

int slvm_exec_run(slvm_exec *ex, const unsigned char *mask)
{
    if (ex->bind_failed) {
        ex->bind_failed = 0;
        return -1; /* the message of the failed slvm_exec_bind is in ex->err */
    }
    prepare(ex, mask);
    if (run_code(ex, 0, ex->sh->init_len))
        return -1;
    if (ex->depth) {
        slvm_exec_fail(ex, "unbalanced varying control flow in the defaults");
        return -1;
    }
    /* defaults run on all points of the host mask */
    memcpy(ex->run, ex->hostmask, (size_t)ex->n);
    mask_update(ex);
    if (run_code(ex, ex->sh->init_len, ex->sh->code_len))
        return -1;
    return 0;
}

void slvm_exec_set_step_limit(slvm_exec *ex, long steps) { ex->step_limit = steps; }

/* Runs only the defaults (slvm_shader_param_default). */
int slvm_exec_run_init(slvm_exec *ex)
{
    prepare(ex, NULL);
    return run_code(ex, 0, ex->sh->init_len);
}

int slvm_exec_param(slvm_exec *ex, const char *name, slvm_type *type, int *varying,
                    const float **f, const char *const **s)
{
    int i = slvm_shader_param_index(ex->sh, name);
    if (i < 0)
        return -1;
    const slvm_val *v = &ex->vals[ex->sh->params[i]];
    if (type)
        *type = (slvm_type)v->type;
    if (varying)
        *varying = v->varying;
    if (f)
        *f = v->f;
    if (s)
        *s = v->s;
    return 0;
}

/* ---- instances ----------------------------------------------------------- */

slvm_instance *slvm_instance_create(const slvm_shader *sh)
{
    slvm_instance *inst = calloc(1, sizeof *inst);
    if (!inst)
        return NULL;
    inst->sh = sh;
    inst->set = calloc((size_t)sh->nparams + 1, 1);
    inst->f = calloc((size_t)sh->nparams + 1, sizeof *inst->f);
    inst->s = calloc((size_t)sh->nparams + 1, sizeof *inst->s);
    if (!inst->set || !inst->f || !inst->s) {
        slvm_instance_destroy(inst);
        return NULL;
    }
    return inst;
}

void slvm_instance_destroy(slvm_instance *inst)
{
    if (!inst)
        return;
    if (inst->f && inst->s)
        for (int p = 0; p < inst->sh->nparams; p++) {
            free(inst->f[p]);
            if (inst->s[p]) {
                const slvm_reg *r = &inst->sh->regs[inst->sh->params[p]];
                for (int k = 0; k < (r->arraylen ? r->arraylen : 1); k++)
                    free(inst->s[p][k]);
                free(inst->s[p]);
            }
        }
    free(inst->set);
    free(inst->f);
    free(inst->s);
    free(inst);
}

const slvm_shader *slvm_instance_shader(const slvm_instance *inst) { return inst->sh; }

int slvm_instance_set(slvm_instance *inst, const char *name, slvm_type type, int count,
                      const float *f, const char *const *s, char *err, size_t errlen)
{
    const slvm_shader *sh = inst->sh;
    int p = slvm_shader_param_index(sh, name);
    if (p < 0) {
        if (err && errlen)
            snprintf(err, errlen, "shader '%s' has no parameter '%s'", slvm_shader_name(sh), name);
        return -1;
    }
    const slvm_reg *r = &sh->regs[sh->params[p]];
    int elems = r->arraylen ? r->arraylen : 1;
    if (r->type == SLVM_T_STRING || type == SLVM_T_STRING) {
        if (r->type != type || count != elems || !s) {
            if (err && errlen)
                snprintf(err, errlen, "parameter '%s' is a %s%s, given %d %s", name,
                         slvm_type_name(r->type), r->arraylen ? " array" : "", count,
                         slvm_type_name(type));
            return -1;
        }
        char **v = calloc((size_t)elems, sizeof *v);
        if (!v)
            return -1;
        for (int k = 0; k < elems; k++) {
            const char *src = s[k] ? s[k] : "";
            size_t l = strlen(src) + 1;
            v[k] = malloc(l);
            if (v[k])
                memcpy(v[k], src, l);
        }
        if (inst->s[p]) {
            for (int k = 0; k < elems; k++)
                free(inst->s[p][k]);
            free(inst->s[p]);
        }
        inst->s[p] = v;
        inst->set[p] = 1;
        return 0;
    }
    int nc = r->ncomp;
    int given = count * slvm_type_ncomp(type);
    int needed = elems * nc;
    float *v = malloc((size_t)needed * sizeof *v);
    if (!v || !f || count < 0) {
        free(v);
        return -1;
    }
    if (given == needed) {
        memcpy(v, f, (size_t)needed * sizeof *v);
    } else if (given == elems) {
        /* one float per element: replicated (a matrix gets f * identity) */
        for (int e = 0; e < elems; e++)
            for (int c = 0; c < nc; c++)
                v[e * nc + c] = (r->type == SLVM_T_MATRIX && c % 5 != 0) ? 0.0f : f[e];
    } else {
        free(v);
        if (err && errlen)
            snprintf(err, errlen, "parameter '%s' (%s%s) takes %d floats, given %d", name,
                     slvm_type_name(r->type), r->arraylen ? " array" : "", needed, given);
        return -1;
    }
    free(inst->f[p]);
    inst->f[p] = v;
    inst->set[p] = 1;
    return 0;
}

int slvm_shader_param_default(const slvm_shader *sh, int i, float *f, const char **s, int max)
{
    if (i < 0 || i >= sh->nparams)
        return -1;
    slvm_instance *inst = slvm_instance_create(sh);
    slvm_exec *ex = inst ? slvm_exec_create(inst, NULL, 1, 1) : NULL;
    int got = -1;
    if (ex && slvm_exec_run_init(ex) == 0) {
        const slvm_reg *r = &sh->regs[sh->params[i]];
        const slvm_val *v = &ex->vals[sh->params[i]];
        int k = (r->type == SLVM_T_STRING ? 1 : r->ncomp) * v->count;
        got = k < max ? k : max;
        for (int j = 0; j < got; j++) {
            if (r->type == SLVM_T_STRING) {
                /* constants point into the shader; anything else is lost with ex */
                const char *str = v->s[j];
                int inshader = 0;
                for (int q = 0; q < sh->nstrings; q++)
                    if (sh->strings[q] == str)
                        inshader = 1;
                if (s)
                    s[j] = inshader ? str : "";
            } else if (f) {
                f[j] = v->f[j];
            }
        }
        got = k;
    }
    slvm_exec_destroy(ex);
    slvm_instance_destroy(inst);
    return got;
}
