/* dso.c — DSO shadeops (RenderMan's classic SHADEOP_TABLE interface).
 *
 * A library on the search path exports "<name>_shadeops", an array of
 * SHADEOP_SPEC rows ended by an empty prototype (slvm/shadeop.h).  Like Lua's
 * loadlib.c building "luaopen_" + name, the loader needs no registration:
 * it opens each *.so of each folder and looks the symbol up.  Prototypes are
 * read by the one parser (slvm_proto_parse); the word after the return type
 * is the C symbol of the method.
 *
 * Policy: a library stays open while a shader that uses it is loaded.  Its
 * init runs once per thread that calls the method, before that thread's
 * first call, with ctx = the thread's index (0, 1, ... in the order threads
 * first call a DSO), and each thread's method calls get that thread's
 * initdata: per-thread state needs no locks (spec/plugin-interfaces.md, "Init
 * / cleanup and threads").  Cleanup runs once per initialised thread when
 * the shader is destroyed.  The method runs per point when anything varies.
 */
#include <dirent.h>
#include <dlfcn.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <slvm/shadeop.h>

#include "slvm_int.h"

typedef struct slvm_dso_fn {
    slvm_shadeop_method method;
    slvm_shadeop_init init;       /* NULL: none (initdata stays NULL) */
    slvm_shadeop_cleanup cleanup;
    pthread_mutex_t lock;         /* guards the per-thread arrays */
    void **initdata;              /* [ctx]: that thread's init result */
    unsigned char *inited;        /* [ctx]: init has run for that thread */
    int nctx;                     /* room in both arrays */
} slvm_dso_fn;

/* The calling thread's index for init(ctx): given on its first DSO call. */
static pthread_key_t ctx_key;
static pthread_once_t ctx_once = PTHREAD_ONCE_INIT;
static pthread_mutex_t ctx_lock = PTHREAD_MUTEX_INITIALIZER;
static int ctx_key_ok, ctx_next;

static void ctx_key_init(void) { ctx_key_ok = pthread_key_create(&ctx_key, NULL) == 0; }

static int thread_ctx(void)
{
    pthread_once(&ctx_once, ctx_key_init);
    if (!ctx_key_ok)
        return 0;
    intptr_t v = (intptr_t)pthread_getspecific(ctx_key);
    if (v)
        return (int)(v - 1);
    pthread_mutex_lock(&ctx_lock);
    int c = ctx_next++;
    pthread_mutex_unlock(&ctx_lock);
    pthread_setspecific(ctx_key, (void *)(intptr_t)(c + 1));
    return c;
}

/* This thread's initdata of fn, running init first when this thread has not
   yet: NULL on no init (and when init returned NULL). */
static void *thread_initdata(slvm_dso_fn *fn)
{
    if (!fn->init)
        return NULL;
    int ctx = thread_ctx();
    void *d = NULL;
    pthread_mutex_lock(&fn->lock);
    if (ctx >= fn->nctx) {
        int n = ctx + 8;
        void **a = realloc(fn->initdata, (size_t)n * sizeof *a);
        unsigned char *b = a ? realloc(fn->inited, (size_t)n) : NULL;
        if (a)
            fn->initdata = a;
        if (!b) {
            pthread_mutex_unlock(&fn->lock);
            return NULL;
        }
        fn->inited = b;
        for (int i = fn->nctx; i < n; i++)
            fn->initdata[i] = NULL, fn->inited[i] = 0;
        fn->nctx = n;
    }
    if (!fn->inited[ctx]) {
        fn->inited[ctx] = 1;
        fn->initdata[ctx] = fn->init(ctx, NULL);
    }
    d = fn->initdata[ctx];
    pthread_mutex_unlock(&fn->lock);
    return d;
}

struct slvm_dso_lib {
    void *handle;
    slvm_dso_fn *fns;
    int nfns;
    struct slvm_dso_lib *next;
};

static int has_suffix(const char *s, const char *suf)
{
    size_t a = strlen(s), b = strlen(suf);
    return a >= b && strcmp(s + a - b, suf) == 0;
}

/* Calls fn(path, arg) for every *.so on the ':'-separated path; stops when
   fn returns non-zero and returns that. */
static int each_library(const char *searchpath, int (*fn)(const char *, void *), void *arg)
{
    if (!searchpath)
        return 0;
    const char *p = searchpath;
    while (*p) {
        const char *q = strchr(p, ':');
        size_t l = q ? (size_t)(q - p) : strlen(p);
        char dir[1024];
        if (l && l < sizeof dir) {
            memcpy(dir, p, l);
            dir[l] = 0;
            DIR *d = opendir(dir);
            if (d) {
                struct dirent *e;
                /* sorted order would be nicer; readdir order is fine for a
                   search that takes the first match per overload */
                while ((e = readdir(d))) {
                    if (!has_suffix(e->d_name, ".so"))
                        continue;
                    char path[2048];
                    snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
                    int r = fn(path, arg);
                    if (r) {
                        closedir(d);
                        return r;
                    }
                }
                closedir(d);
            }
        }
        if (!q)
            break;
        p = q + 1;
    }
    return 0;
}

/* Reads the table of name from an open library: calls row(proto, spec, arg)
   for each row; -1 with err for a malformed row. */
static const SHADEOP_SPEC *table_of(void *h, const char *name)
{
    char sym[SLVM_PROTO_NAMELEN + 16];
    snprintf(sym, sizeof sym, "%s_shadeops", name);
    return (const SHADEOP_SPEC *)dlsym(h, sym);
}

static int parse_row(const SHADEOP_SPEC *row, const char *name, const char *path, slvm_proto *p,
                     char *err, size_t errlen)
{
    char perr[128];
    if (slvm_proto_parse(row->prototype, p, perr, sizeof perr)) {
        snprintf(err, errlen, "DSO %s: %s_shadeops row \"%s\": %s", path, name, row->prototype,
                 perr);
        return -1;
    }
    snprintf(p->cname, sizeof p->cname, "%s", p->name);
    snprintf(p->name, sizeof p->name, "%s", name);
    return 0;
}

typedef struct find_ctx {
    const char *name;
    slvm_proto *protos;
    int max, n;
    char *err;
    size_t errlen;
    int failed;
} find_ctx;

static int find_one(const char *path, void *arg)
{
    find_ctx *c = arg;
    void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!h)
        return 0; /* not loadable: not ours */
    const SHADEOP_SPEC *t = table_of(h, c->name);
    for (int i = 0; t && i < 1000 && t[i].prototype && t[i].prototype[0]; i++) {
        slvm_proto p;
        if (parse_row(&t[i], c->name, path, &p, c->err, c->errlen)) {
            c->failed = 1;
            break;
        }
        if (c->n < c->max)
            c->protos[c->n] = p;
        c->n++;
    }
    dlclose(h);
    return c->failed;
}

int slvm_dso_find(const char *searchpath, const char *name, slvm_proto *protos, int max,
                  char *err, size_t errlen)
{
    char dummy[8];
    if (!err || !errlen)
        err = dummy, errlen = sizeof dummy;
    err[0] = 0;
    if (!name || strlen(name) >= SLVM_PROTO_NAMELEN)
        return 0;
    find_ctx c = {name, protos, max, 0, err, errlen, 0};
    each_library(searchpath, find_one, &c);
    if (c.failed)
        return -1;
    return c.n < max ? c.n : max;
}

typedef struct resolve_ctx {
    slvm_shader *sh;
    slvm_call *call;
    char *err;
    size_t errlen;
    int failed, found;
} resolve_ctx;

static int same_sig(const slvm_proto *a, const slvm_proto *b)
{
    if (a->ret != b->ret || a->nargs != b->nargs || a->varargs != b->varargs)
        return 0;
    for (int i = 0; i < a->nargs; i++)
        if (a->args[i].type != b->args[i].type || a->args[i].is_output != b->args[i].is_output ||
            a->args[i].is_array != b->args[i].is_array)
            return 0;
    return 1;
}

static int resolve_one(const char *path, void *arg)
{
    resolve_ctx *c = arg;
    const char *name = c->call->p.name;
    void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!h)
        return 0;
    const SHADEOP_SPEC *t = table_of(h, name);
    for (int i = 0; t && i < 1000 && t[i].prototype && t[i].prototype[0]; i++) {
        slvm_proto p;
        if (parse_row(&t[i], name, path, &p, c->err, c->errlen)) {
            c->failed = 1;
            break;
        }
        if (!same_sig(&p, &c->call->p))
            continue;
        slvm_shadeop_method m = NULL;
        *(void **)&m = dlsym(h, p.cname);
        if (!m) {
            snprintf(c->err, c->errlen, "DSO %s: method %s of \"%s\" missing", path, p.cname,
                     t[i].prototype);
            c->failed = 1;
            break;
        }
        struct slvm_dso_lib *lib = calloc(1, sizeof *lib);
        slvm_dso_fn *fn = calloc(1, sizeof *fn);
        if (!lib || !fn) {
            free(lib);
            free(fn);
            snprintf(c->err, c->errlen, "out of memory");
            c->failed = 1;
            break;
        }
        fn->method = m;
        if (t[i].init && t[i].init[0]) {
            slvm_shadeop_init in = NULL;
            *(void **)&in = dlsym(h, t[i].init);
            if (!in) {
                free(lib);
                free(fn);
                snprintf(c->err, c->errlen, "DSO %s: init %s missing", path, t[i].init);
                c->failed = 1;
                break;
            }
            fn->init = in;   /* run per thread at its first call (thread_initdata) */
        }
        if (t[i].cleanup && t[i].cleanup[0]) {
            *(void **)&fn->cleanup = dlsym(h, t[i].cleanup);
            if (!fn->cleanup) {
                free(lib);
                free(fn);
                snprintf(c->err, c->errlen, "DSO %s: cleanup %s missing", path, t[i].cleanup);
                c->failed = 1;
                break;
            }
        }
        pthread_mutex_init(&fn->lock, NULL);
        lib->handle = h;
        lib->fns = fn;
        lib->nfns = 1;
        lib->next = c->sh->dsos;
        c->sh->dsos = lib;
        c->call->dso = fn;
        c->found = 1;
        return 1;
    }
    dlclose(h);
    return c->failed;
}

int slvm_dso_resolve(slvm_shader *sh, slvm_call *c, const char *searchpath, char *err,
                     size_t errlen)
{
    resolve_ctx rc = {sh, c, err, errlen, 0, 0};
    err[0] = 0;
    each_library(searchpath, resolve_one, &rc);
    if (rc.failed)
        return -1;
    if (!rc.found) {
        char canon[512];
        slvm_proto_format(&c->p, canon, sizeof canon);
        snprintf(err, errlen, "DSO shadeop \"%s\" not found on the path \"%s\"", canon,
                 searchpath ? searchpath : "");
        return -1;
    }
    return 0;
}

void slvm_dso_free(struct slvm_dso_lib *libs)
{
    while (libs) {
        struct slvm_dso_lib *next = libs->next;
        for (int i = 0; i < libs->nfns; i++) {
            slvm_dso_fn *fn = &libs->fns[i];
            for (int c = 0; c < fn->nctx; c++)
                if (fn->inited[c] && fn->cleanup)
                    fn->cleanup(fn->initdata[c]);
            free(fn->initdata);
            free(fn->inited);
            pthread_mutex_destroy(&fn->lock);
        }
        free(libs->fns);
        dlclose(libs->handle);
        free(libs);
        libs = next;
    }
}

/* One call per point (or once when nothing varies): values gathered into
   per-argument buffers, outputs and the result scattered back. */
void slvm_dso_call(slvm_exec *ex, const slvm_call *c, slvm_val *ret, const slvm_val *args,
                   int nargs)
{
    slvm_dso_fn *fn = c->dso;
    void *initdata = thread_initdata(fn);
    int n = ex->n;
    int vary = ret->varying;
    for (int k = 0; k < nargs; k++)
        vary |= args[k].varying;
    if (nargs > SLVM_PROTO_MAXARGS) {
        slvm_exec_fail(ex, "DSO %s: too many arguments", c->p.name);
        return;
    }
    float buf[SLVM_PROTO_MAXARGS + 1][16];
    STRING_DESC sd[SLVM_PROTO_MAXARGS + 1];
    void *argv[SLVM_PROTO_MAXARGS + 1];
    const slvm_val *vals[SLVM_PROTO_MAXARGS + 1];
    vals[0] = ret;
    for (int k = 0; k < nargs; k++)
        vals[k + 1] = &args[k];
    for (int i = 0; i < (vary ? n : 1); i++) {
        if (vary && !ex->all_on && !ex->mask[i])
            continue;
        for (int k = 0; k <= nargs; k++) {
            const slvm_val *v = vals[k];
            memset(&sd[k], 0, sizeof sd[k]);
            if (v->type == SLVM_T_VOID) {
                argv[k] = buf[k];
            } else if (v->type == SLVM_T_STRING) {
                sd[k].s = (char *)(v->s ? v->s[v->varying ? i : 0] : "");
                argv[k] = &sd[k];
            } else {
                int nc = slvm_type_ncomp((slvm_type)v->type);
                for (int q = 0; q < nc; q++)
                    buf[k][q] = v->f[(size_t)q * (v->varying ? (size_t)n : 1u) +
                                     (v->varying ? (size_t)i : 0u)];
                argv[k] = buf[k];
            }
        }
        fn->method(initdata, nargs + 1, argv);
        for (int k = 0; k <= nargs; k++) {
            int out = k == 0 || (k - 1 < c->p.nargs && c->p.args[k - 1].is_output);
            slvm_val *v = (slvm_val *)vals[k];
            if (!out || v->type == SLVM_T_VOID)
                continue;
            if (!v->varying && vary && i > 0)
                continue; /* checked at load: no uniform outputs of varying calls */
            size_t at = v->varying ? (size_t)i : 0u;
            if (v->type == SLVM_T_STRING) {
                v->s[at] = slvm_exec_strdup(ex, sd[k].s ? sd[k].s : "");
            } else {
                int nc = slvm_type_ncomp((slvm_type)v->type);
                for (int q = 0; q < nc; q++)
                    v->f[(size_t)q * (v->varying ? (size_t)n : 1u) + at] = buf[k][q];
            }
        }
    }
}
