/* DSO shadeop init per thread (dso.c): every thread that calls a method gets
 * its own init(ctx) and initdata, ctx distinct per thread; cleanup runs once
 * per initialised thread when the shader goes.  Uses ctx_shadeop.c. */
#include "testutil.h"

#include <dlfcn.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include <slvm/slo.h>
#include <slvm/slvm.h>

#define NT 4
#define NU 4
#define NV 2

static const char *dso_dir;
static slvm_shader *g_sh;

static slvm_shader *load(void)
{
    slo_builder *b = slo_builder_create(SLO_SURFACE, "usectx");
    slo_begin_main(b);
    uint32_t u = slo_global(b, SLVM_G_U), ci = slo_global(b, SLVM_G_CI);
    uint32_t r = slo_reg(b, SLVM_T_FLOAT, 1, 0, "r");
    slo_emit_dsocall(b, "float whichctx(float)", r, 1, &u);
    slo_emit(b, SLVM_OP_FTOT, ci, r);
    unsigned char *d;
    size_t len;
    char err[256];
    if (slo_builder_to_memory(b, &d, &len, err, sizeof err))
        fail_msg("%s", err);
    slo_builder_destroy(b);
    slvm_shader *sh = slvm_load_memory(d, len, dso_dir, err, sizeof err);
    free(d);
    if (!sh)
        fail_msg("load: %s", err);
    return sh;
}

typedef struct job {
    float ci[3 * NU * NV];
    int rc;
} job;

static void *worker(void *arg)
{
    job *j = arg;
    float u[NU * NV];
    for (int k = 0; k < NU * NV; k++)
        u[k] = (float)k;
    slvm_host host;
    memset(&host, 0, sizeof host);
    slvm_instance *inst = slvm_instance_create(g_sh);
    slvm_exec *ex = inst ? slvm_exec_create(inst, &host, NU, NV) : NULL;
    j->rc = -1;
    if (ex) {
        slvm_exec_bind(ex, SLVM_G_U, u, 1);
        slvm_exec_bind(ex, SLVM_G_CI, j->ci, 1);
        j->rc = slvm_exec_run(ex, NULL);
        if (j->rc == 0)   /* a second grid on the same thread: the same initdata */
            j->rc = slvm_exec_run(ex, NULL);
        slvm_exec_destroy(ex);
    }
    slvm_instance_destroy(inst);
    return NULL;
}

static void test_init_per_thread(void **state)
{
    (void)state;
    char path[1024];
    snprintf(path, sizeof path, "%s/ctx_shadeop.so", dso_dir);
    void *h = dlopen(path, RTLD_NOW);   /* keeps the counters alive after the shader closes it */
    assert_non_null(h);
    int *inits = dlsym(h, "whichctx_inits"), *cleanups = dlsym(h, "whichctx_cleanups");
    assert_non_null(inits);
    assert_non_null(cleanups);
    g_sh = load();
    assert_int_equal(*inits, 0);   /* lazily: no thread has called it yet */
    job jobs[NT];
    pthread_t th[NT];
    for (int t = 0; t < NT; t++)
        assert_int_equal(pthread_create(&th[t], NULL, worker, &jobs[t]), 0);
    for (int t = 0; t < NT; t++)
        pthread_join(th[t], NULL);
    int seen[64] = {0};
    for (int t = 0; t < NT; t++) {
        assert_int_equal(jobs[t].rc, 0);
        int c = (int)jobs[t].ci[0];
        assert_true(c >= 0 && c < 64);
        for (int k = 0; k < NU * NV; k++)   /* every point of a thread: its own ctx */
            assert_float_equal(jobs[t].ci[k], (float)c, 0);
        assert_int_equal(seen[c], 0);       /* no two threads share one */
        seen[c] = 1;
    }
    assert_int_equal(*inits, NT);
    assert_int_equal(*cleanups, 0);
    slvm_shader_destroy(g_sh);
    assert_int_equal(*cleanups, NT);
    dlclose(h);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_dso_threads DSO_DIR\n");
        return 2;
    }
    dso_dir = argv[1];
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_init_per_thread),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
