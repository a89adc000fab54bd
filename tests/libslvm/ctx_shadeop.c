/* A test DSO shadeop: float whichctx(float) answers the ctx its init was
 * given, so a test sees which thread's initdata each call got; the counters
 * say how many inits and cleanups ran. */
#include <stdlib.h>

#include <slvm/shadeop.h>

SHADEOP_TABLE(whichctx) = {
    {"float whichctx_f(float)", "whichctx_init", "whichctx_cleanup"},
    {"", "", ""},
};

int whichctx_inits, whichctx_cleanups;   /* read by the test through dlsym */

typedef struct ctx_state {
    int ctx;
    long calls;   /* written without a lock: the point of per-thread initdata */
} ctx_state;

SHADEOP_INIT(whichctx_init)
{
    (void)texturectx;
    ctx_state *s = calloc(1, sizeof *s);
    if (s)
        s->ctx = ctx;
    __atomic_add_fetch(&whichctx_inits, 1, __ATOMIC_SEQ_CST);
    return s;
}

SHADEOP_CLEANUP(whichctx_cleanup)
{
    free(initdata);
    __atomic_add_fetch(&whichctx_cleanups, 1, __ATOMIC_SEQ_CST);
}

SHADEOP(whichctx_f)
{
    float *r = argv[0];
    ctx_state *s = initdata;
    (void)argc;
    if (s)
        s->calls++;
    *r = s ? (float)s->ctx : -1.0f;
    return 0;
}
