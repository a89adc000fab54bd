/* Builtins answered through the host (bi_host.c), compiled from RSL by libslc
 * and run by the interpreter over a small grid with a host whose trace() is a
 * known function of the ray direction, so the expected values are integrals
 * that have closed forms. */
#include "testutil.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include <slc.h>
#include <slvm/slvm.h>

#define NU 4
#define NV 3
#define NPTS (NU * NV)

static float g_n[3 * NPTS], g_p[3 * NPTS], g_ci[3 * NPTS];
static int g_trace_calls;

/* trace: (Rz, Rz^2, 1) for unit R, whatever P is. */
static int trace_cb(void *user, int n, const unsigned char *mask, const float *P, const float *R, float *out)
{
    (void)user;
    (void)mask;
    (void)P;
    g_trace_calls++;
    for (int i = 0; i < n; i++) {
        float x = R[i], y = R[n + i], z = R[2 * n + i];
        float len = sqrtf(x * x + y * y + z * z);
        float c = len > 0 ? z / len : 0;
        out[i] = c;
        out[n + i] = c * c;
        out[2 * n + i] = 1;
    }
    return 0;
}

static slvm_shader *compile_src(const char *src)
{
    slc_options opt;
    memset(&opt, 0, sizeof opt);
    opt.optimize = 1;
    slc_result *r = slc_compile(src, strlen(src), "host_test.sl", &opt, NULL, NULL);
    assert_non_null(r);
    assert_int_equal(slc_result_errors(r), 0);
    size_t len;
    const unsigned char *slo = slc_result_slo(r, 0, &len);
    char err[256];
    slvm_shader *sh = slvm_load_memory(slo, len, NULL, err, sizeof err);
    if (!sh)
        fail_msg("load: %s", err);
    slc_result_destroy(r);
    return sh;
}

/* "NDC" is a perspective space here: p * M = (x, y, z, z), so the point
   transform divides by z and the matrix has a non-zero last column. */
static int persp_space(void *user, const char *from, const char *to, float m[16])
{
    (void)user;
    if (strcmp(from, "current") != 0 || strcmp(to, "NDC") != 0)
        return -1;
    memset(m, 0, 16 * sizeof *m);
    m[0] = m[5] = m[10] = 1;
    m[11] = 1;   /* row 2, column 3 */
    return 0;
}

/* Runs sh over a grid whose P is offset by `grid` (a different grid per
   value), Ci into ci (3 NPTS floats); persp: the host's space callback is
   persp_space.  No cmocka calls: threads use it. */
static int run_grid_host(const slvm_shader *sh, float grid, float *ci, int persp)
{
    float p[3 * NPTS], n[3 * NPTS];
    slvm_instance *inst = slvm_instance_create(sh);
    slvm_host host;
    memset(&host, 0, sizeof host);
    if (persp)
        host.space = persp_space;
    for (int k = 0; k < NPTS; k++)
        for (int c = 0; c < 3; c++) {
            p[c * NPTS + k] = (float)(k + c) + grid;
            n[c * NPTS + k] = c == 2 ? 1.0f : 0.0f;
            ci[c * NPTS + k] = -1;
        }
    slvm_exec *ex = inst ? slvm_exec_create(inst, &host, NU, NV) : NULL;
    int rc = -1;
    if (ex) {
        slvm_exec_bind(ex, SLVM_G_N, n, 1);
        slvm_exec_bind(ex, SLVM_G_P, p, 1);
        slvm_exec_bind(ex, SLVM_G_CI, ci, 1);
        rc = slvm_exec_run(ex, NULL);
        slvm_exec_destroy(ex);
    }
    slvm_instance_destroy(inst);
    return rc;
}

static int run_grid(const slvm_shader *sh, float grid, float *ci) { return run_grid_host(sh, grid, ci, 0); }

/* Compiles src, runs it with N = normal (per point: nz = +1, or tilted), Ci read back. */
static void run_src(const char *src, int with_trace, int tilt)
{
    slvm_shader *sh = compile_src(src);
    slvm_instance *inst = slvm_instance_create(sh);
    slvm_host host;
    memset(&host, 0, sizeof host);
    if (with_trace)
        host.trace = trace_cb;
    for (int k = 0; k < NPTS; k++) {
        /* tilted normals: the gathers must work in the frame of each N */
        float a = tilt ? 0.3f * (float)k : 0;
        g_n[k] = sinf(a);
        g_n[NPTS + k] = 0;
        g_n[2 * NPTS + k] = cosf(a);
        for (int c = 0; c < 3; c++) {
            g_p[c * NPTS + k] = (float)(k + c);
            g_ci[c * NPTS + k] = -1;
        }
    }
    g_trace_calls = 0;
    slvm_exec *ex = slvm_exec_create(inst, &host, NU, NV);
    assert_non_null(ex);
    slvm_exec_bind(ex, SLVM_G_N, g_n, 1);
    slvm_exec_bind(ex, SLVM_G_P, g_p, 1);
    slvm_exec_bind(ex, SLVM_G_CI, g_ci, 1);
    if (slvm_exec_run(ex, NULL))
        fail_msg("run: %s", slvm_exec_error(ex));
    slvm_exec_destroy(ex);
    slvm_instance_destroy(inst);
    slvm_shader_destroy(sh);
}

/* Cosine-weighted hemisphere around N = +z: E[cos] = 2/3, E[cos^2] = 1/2, E[1] = 1.
   The samples are stratified in cos^2, so the second is exact and the first
   within a stratum's error (256 samples: ~1e-5). */
static void test_indirectdiffuse_hemisphere(void **state)
{
    (void)state;
    run_src("surface t() { Ci = indirectdiffuse(P, N, 256); }", 1, 0);
    assert_int_equal(g_trace_calls, 256);
    for (int k = 0; k < NPTS; k++) {
        assert_float_equal(g_ci[k], 2.0f / 3.0f, 2e-4);
        assert_float_equal(g_ci[NPTS + k], 0.5f, 1e-4);
        assert_float_equal(g_ci[2 * NPTS + k], 1.0f, 1e-4);
    }
}

/* A cone of half-angle PI/4: cos^2 is uniform on [1/2, 1] under the cosine
   weight, mean 3/4; the mean of cos is (2/3)(1 - (1/2)^(3/2)) / (1/2). */
static void test_indirectdiffuse_cone(void **state)
{
    (void)state;
    run_src("surface t() { Ci = indirectdiffuse(P, N, 128, \"coneangle\", PI/4); }", 1, 0);
    double mean_cos = (2.0 / 3.0) * (1.0 - pow(0.5, 1.5)) / 0.5;
    for (int k = 0; k < NPTS; k++) {
        assert_float_equal(g_ci[k], (float)mean_cos, 3e-4);
        assert_float_equal(g_ci[NPTS + k], 0.75f, 1e-4);
    }
}

/* With tilted normals the same integrals hold in N's frame: trace's z is no
   longer the frame's axis, so only E[1] is known exactly -- and E[R.z] is
   (2/3) Nz by symmetry of the cone around N. */
static void test_indirectdiffuse_tilted(void **state)
{
    (void)state;
    run_src("surface t() { Ci = indirectdiffuse(P, normalize(N), 512); }", 1, 1);
    for (int k = 0; k < NPTS; k++) {
        float nz = cosf(0.3f * (float)k);
        assert_float_equal(g_ci[k], (2.0f / 3.0f) * nz, 3e-3);
        assert_float_equal(g_ci[2 * NPTS + k], 1.0f, 1e-4);
    }
}

/* Without a host trace: black, and no crash; occlusion: 0 (unoccluded). */
static void test_no_trace_and_occlusion(void **state)
{
    (void)state;
    run_src("surface t() { Ci = indirectdiffuse(P, N, 16) + color(0, occlusion(P, N, 16, \"maxdist\", 10), 0.5); }", 0, 0);
    for (int k = 0; k < NPTS; k++) {
        assert_float_equal(g_ci[k], 0.0f, 0);
        assert_float_equal(g_ci[NPTS + k], 0.0f, 0);
        assert_float_equal(g_ci[2 * NPTS + k], 0.5f, 0);
    }
}

/* Point clouds are not supported: bake3d and texture3d answer 0 (as PRMan
   for a missing file) and texture3d leaves its output where it was. */
static void test_pointclouds(void **state)
{
    (void)state;
    run_src("surface t() { color rad = color(0.25, 0.5, 0.75);\n"
            "  float b = bake3d(\"x.ptc\", \"\", P, N, \"_radiosity\", Cs);\n"
            "  float r = texture3d(\"x.ptc\", P, N, \"_radiosity\", rad);\n"
            "  Ci = rad + color(b + r); }", 0, 0);
    for (int k = 0; k < NPTS; k++) {
        assert_float_equal(g_ci[k], 0.25f, 0);
        assert_float_equal(g_ci[NPTS + k], 0.5f, 0);
        assert_float_equal(g_ci[2 * NPTS + k], 0.75f, 0);
    }
}

/* random(): [0, 1), a new number per point, per call and per loop iteration,
   one number per grid when stored uniform; and the same numbers for the same
   grid whatever else ran before or beside it (threads, other grids). */
static const char *random_src =
    "surface t() { uniform float i; float r0 = 0, r1 = 0;\n"
    "  for (i = 0; i < 2; i += 1) { float x = random(); if (i == 0) r0 = x; else r1 = x; }\n"
    "  uniform float g = random();\n"
    "  Ci = color(r0, r1, g); }";

static void test_random_values(void **state)
{
    (void)state;
    slvm_shader *sh = compile_src(random_src);
    float ci[3 * NPTS];
    assert_int_equal(run_grid(sh, 0, ci), 0);
    for (int k = 0; k < NPTS; k++) {
        for (int c = 0; c < 3; c++)
            assert_true(ci[c * NPTS + k] >= 0 && ci[c * NPTS + k] < 1);
        assert_true(ci[k] != ci[NPTS + k]);                      /* per iteration */
        assert_float_equal(ci[2 * NPTS + k], ci[2 * NPTS], 0);   /* uniform: one per grid */
        for (int j = 0; j < k; j++)
            assert_true(ci[k] != ci[j]);                         /* per point */
    }
    slvm_shader_destroy(sh);
}

typedef struct { const slvm_shader *sh; float grid; float ci[3 * NPTS]; int rc; } rnd_job;

static void *rnd_thread(void *arg)
{
    rnd_job *j = arg;
    for (int rep = 0; rep < 20 && j->rc == 0; rep++)   /* other grids between: no effect */
        j->rc = run_grid(j->sh, j->grid + 100 + (float)rep, j->ci);
    if (j->rc == 0)
        j->rc = run_grid(j->sh, j->grid, j->ci);
    return NULL;
}

static void test_random_deterministic(void **state)
{
    (void)state;
    slvm_shader *sh = compile_src(random_src);
    float ref[2][3 * NPTS];
    assert_int_equal(run_grid(sh, 0, ref[0]), 0);
    assert_int_equal(run_grid(sh, 1, ref[1]), 0);
    assert_true(memcmp(ref[0], ref[1], sizeof ref[0]) != 0);   /* another grid: other numbers */
    rnd_job jobs[4];
    pthread_t th[4];
    for (int t = 0; t < 4; t++) {
        jobs[t].sh = sh;
        jobs[t].grid = (float)(t % 2);
        jobs[t].rc = 0;
        assert_int_equal(pthread_create(&th[t], NULL, rnd_thread, &jobs[t]), 0);
    }
    for (int t = 0; t < 4; t++) {
        pthread_join(th[t], NULL);
        assert_int_equal(jobs[t].rc, 0);
        assert_memory_equal(jobs[t].ci, ref[t % 2], sizeof ref[0]);
    }
    slvm_shader_destroy(sh);
}

/* matrix "NDC" 1 in a perspective space: the whole matrix, last column
   included, so transform(m, P) is transform("NDC", P) (divided by w).  A
   matrix built from transformed basis vectors would have m[2][3] == 0. */
static void test_matrix_cast_perspective(void **state)
{
    (void)state;
    slvm_shader *sh = compile_src(
        "surface t() { matrix m = matrix \"NDC\" 1;\n"
        "  point a = transform(m, P), b = transform(\"NDC\", P);\n"
        "  Ci = color(comp(m, 2, 3), xcomp(a) - xcomp(b), zcomp(a)); }");
    float ci[3 * NPTS];
    assert_int_equal(run_grid_host(sh, 0, ci, 1), 0);
    for (int k = 0; k < NPTS; k++) {
        assert_float_equal(ci[k], 1.0f, 0);
        assert_float_equal(ci[NPTS + k], 0.0f, 1e-6);
        assert_float_equal(ci[2 * NPTS + k], 1.0f, 1e-6);   /* z / z */
    }
    slvm_shader_destroy(sh);
}

/* ---- the lookups the host answers: a fake host whose answers are known ---- */

/* texture: the mean of the four corners' s, plus 100 blur, plus 10 per channel */
static int tex_cb(void *user, const char *name, int nchan, const slvm_texopts *o, int n,
                  const unsigned char *mask, const float *const st[8], float *out)
{
    (void)user;
    (void)mask;
    if (strcmp(name, "m.tx") != 0)
        return -1;
    for (int c = 0; c < nchan; c++)
        for (int i = 0; i < n; i++)
            out[c * n + i] = (st[0][i] + st[2][i] + st[4][i] + st[6][i]) / 4 + 100 * o->sblur +
                             10 * (float)(o->first_channel + c);
    return 0;
}

/* environment: x of the first direction; shadow: 0.25 where P.x > 5 */
static int env_cb(void *user, const char *name, int nchan, const slvm_texopts *o, int n,
                  const unsigned char *mask, const float *const dir[4], float *out)
{
    (void)user, (void)name, (void)o, (void)mask;
    for (int c = 0; c < nchan; c++)
        for (int i = 0; i < n; i++)
            out[c * n + i] = dir[0][i];
    return 0;
}

static int shadow_cb(void *user, const char *name, const slvm_texopts *o, int n,
                     const unsigned char *mask, const float *const Pk[4], float *out)
{
    (void)user, (void)name, (void)o, (void)mask;
    for (int i = 0; i < n; i++)
        out[i] = Pk[0][i] > 5 ? 0.25f : 0.0f;
    return 0;
}

static int texinfo_cb(void *user, const char *name, const char *data, slvm_type type, int count,
                      float *f, const char **str)
{
    (void)user, (void)str;
    if (strcmp(name, "m.tx") || strcmp(data, "resolution") || type != SLVM_T_FLOAT || count != 2)
        return 0;
    f[0] = 512, f[1] = 256;
    return 1;
}

/* attribute "user:k" = 7, option "limits:n" = 3, rendererinfo "renderer" = "fake" */
static int attr_cb(void *user, const char *name, slvm_type type, int count, float *f, const char **str)
{
    (void)user, (void)str;
    if (strcmp(name, "user:k") || type != SLVM_T_FLOAT || count != 1)
        return 0;
    f[0] = 7;
    return 1;
}

static int option_cb(void *user, const char *name, slvm_type type, int count, float *f, const char **str)
{
    (void)user, (void)str;
    if (strcmp(name, "limits:n") || type != SLVM_T_FLOAT || count != 1)
        return 0;
    f[0] = 3;
    return 1;
}

static int rinfo_cb(void *user, const char *name, slvm_type type, int count, float *f, const char **str)
{
    (void)user, (void)f;
    if (strcmp(name, "renderer") || type != SLVM_T_STRING || count != 1)
        return 0;
    str[0] = "fake";
    return 1;
}

/* messages: surface("Kd") = 0.5, incident("density") = 2, others unknown */
static int message_cb(void *user, const char *which, void *light, const char *param, slvm_type type,
                      int count, int n, const unsigned char *mask, float *f, const char **str, int *varying)
{
    (void)user, (void)light, (void)count, (void)n, (void)mask, (void)str;
    if (type != SLVM_T_FLOAT)
        return 0;
    *varying = 0;
    if (!strcmp(which, "surface") && !strcmp(param, "Kd")) {
        f[0] = 0.5f;
        return 1;
    }
    if (!strcmp(which, "incident") && !strcmp(param, "density")) {
        f[0] = 2;
        return 1;
    }
    return 0;
}

static void test_host_lookups(void **state)
{
    (void)state;
    const char *src =
        "surface t() {\n"
        "  float a = texture(\"m.tx\", 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, \"blur\", 0.01);\n"
        "  float b = float texture(\"m.tx\"[2], 0.1, 0, 0.3, 0, 0.5, 0, 0.7, 0);\n"
        "  float c = float texture(\"none.tx\", 0.1, 0, 0.3, 0, 0.5, 0, 0.7, 0);\n"
        "  float e = float environment(\"env\", vector(0.75, 0, 0));\n"
        "  float sh = shadow(\"sm\", P);\n"
        "  float res[2]; float ok = textureinfo(\"m.tx\", \"resolution\", res);\n"
        "  float bad = 9; float okbad = textureinfo(\"m.tx\", \"nosuch\", bad);\n"
        "  float k = 0, nk = 0, lim = 0, kd = 0, dens = 0, none = -1; string r = \"\";\n"
        "  float oka = attribute(\"user:k\", k), okn = attribute(\"user:nope\", nk);\n"
        "  float oko = option(\"limits:n\", lim), okr = rendererinfo(\"renderer\", r);\n"
        "  float oks = surface(\"Kd\", kd), oki = incident(\"density\", dens);\n"
        "  float okx = opposite(\"density\", none) + atmosphere(\"x\", none) + displacement(\"x\", none);\n"
        "  float name = shadername() == \"t\" ? 1 : 0;\n"
        "  Ci = color(a + 1000 * b, c + 10 * e + 100 * sh, res[0] + res[1] / 1000 + ok / 10 + okbad + bad / 100);\n"
        "  Oi = color(k + 10 * lim + 100 * oka + 1000 * okn + nk,\n"
        "             kd + 10 * dens + 100 * (oks + oki + oko + okr) + 1000 * okx,\n"
        "             (r == \"fake\" ? 1 : 0) + 10 * name + 100 * none); }";
    slvm_shader *sh = compile_src(src);
    slvm_instance *inst = slvm_instance_create(sh);
    slvm_host host;
    memset(&host, 0, sizeof host);
    host.texture = tex_cb;
    host.environment = env_cb;
    host.shadow = shadow_cb;
    host.textureinfo = texinfo_cb;
    host.attribute = attr_cb;
    host.option = option_cb;
    host.rendererinfo = rinfo_cb;
    host.message = message_cb;
    float p[3 * NPTS], ci[3 * NPTS], oi[3 * NPTS];
    for (int k = 0; k < NPTS; k++)
        for (int c = 0; c < 3; c++)
            p[c * NPTS + k] = c == 0 ? (float)k : 0.0f;
    slvm_exec *ex = slvm_exec_create(inst, &host, NU, NV);
    assert_non_null(ex);
    slvm_exec_bind(ex, SLVM_G_P, p, 1);
    slvm_exec_bind(ex, SLVM_G_CI, ci, 1);
    slvm_exec_bind(ex, SLVM_G_OI, oi, 1);
    if (slvm_exec_run(ex, NULL))
        fail_msg("run: %s", slvm_exec_error(ex));
    for (int k = 0; k < NPTS; k++) {
        /* a: corners' mean 0.4 + blur 0.01 * 100; b: channel 2 -> 0.4 + 20 */
        assert_float_equal(ci[k], 1.4f + 1000 * 20.4f, 2e-2);
        /* c: unknown texture -> 0 (fill); e = 0.75; shadow 0.25 where x > 5 */
        assert_float_equal(ci[NPTS + k], 7.5f + (k > 5 ? 25.0f : 0.0f), 1e-4);
        /* resolution 512 256, ok 1; unknown data: 0 and the output untouched (9) */
        assert_float_equal(ci[2 * NPTS + k], 512 + 0.256f + 0.1f + 0 + 0.09f, 1e-3);
        assert_float_equal(oi[k], 7 + 30 + 100 + 0 + 0, 0);
        assert_float_equal(oi[NPTS + k], 0.5f + 20 + 400 + 0, 1e-5);
        assert_float_equal(oi[2 * NPTS + k], 1 + 10 - 100, 0);
    }
    slvm_exec_destroy(ex);
    slvm_instance_destroy(inst);
    slvm_shader_destroy(sh);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_indirectdiffuse_hemisphere),
        cmocka_unit_test(test_indirectdiffuse_cone),
        cmocka_unit_test(test_indirectdiffuse_tilted),
        cmocka_unit_test(test_no_trace_and_occlusion),
        cmocka_unit_test(test_pointclouds),
        cmocka_unit_test(test_random_values),
        cmocka_unit_test(test_random_deterministic),
        cmocka_unit_test(test_matrix_cast_perspective),
        cmocka_unit_test(test_host_lookups),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
