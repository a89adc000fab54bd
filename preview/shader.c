/* shader.c — the shader behind the panel: loaded (a .sl compiled in-process
 * by libslc, or a .slo), its parameter list read from the loaded shader
 * (what the panel edits, what -p sets, what the RIB line prints), and its
 * .slo written into a private folder that every frame puts first on the
 * renderer's shader path.  librender then finds it by name, as it finds any
 * shader a RIB names: the previewer shades through the renderer's path only.
 *
 * Each load gets its own folder, so a frame still rendering with the last
 * good shader is not disturbed by a reload writing the next one.
 */
#include "pv_int.h"

#include <slc.h>
#include <slvm/slvm.h>

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifndef PV_SHADER_DIR
#define PV_SHADER_DIR "shaders"
#endif

struct pv_shader {
    char name[PV_NAME_MAX];
    char path[1024];        /* the file given */
    char dir[1024];         /* the private folder holding name.slo */
    char slo[1100];         /* dir/name.slo */
    int role;
    int nparams;
    pv_param *params;
};

const char *pv_source_shader_dir(void)
{
    const char *e = getenv("GOBO_SHADER_DIR");
    return e && *e ? e : PV_SHADER_DIR;
}

/* ---- parameters ------------------------------------------------------------- */

/* A slider range from the default and the name. */
static void param_range(pv_param *p)
{
    float d = p->def[0];
    const char *n = p->name;
    if (strstr(n, "rough") || (d >= 0 && d <= 1 && p->type == PV_T_FLOAT)) {
        p->lo = 0;
        p->hi = 1;
    } else if (d > 1) {
        p->lo = 0;
        p->hi = 4 * d;
    } else {
        p->lo = 4 * d;
        p->hi = -4 * d;
    }
    if (p->type == PV_T_FLOAT && strstr(n, "rough"))
        p->lo = 0.001f;
    if (p->type == PV_T_FLOAT && strstr(n, "intensity") && d > 0) {
        p->lo = 0; /* point and spot lights fall off with distance squared */
        p->hi = 16 * d;
    }
}

int pv_split_assign(const char *arg, char *name, size_t nlen, const char **value)
{
    const char *eq = strchr(arg, '=');
    if (!eq || eq == arg || (size_t)(eq - arg) >= nlen)
        return -1;
    memcpy(name, arg, (size_t)(eq - arg));
    name[eq - arg] = '\0';
    *value = eq + 1;
    return 0;
}

const char *pv_shader_name(const pv_shader *sh) { return sh->name; }
const char *pv_shader_path(const pv_shader *sh) { return sh->path; }
const char *pv_shader_dir(const pv_shader *sh) { return sh->dir; }
int pv_shader_role(const pv_shader *sh) { return sh->role; }
int pv_shader_nparams(const pv_shader *sh) { return sh->nparams; }
pv_param *pv_shader_param(pv_shader *sh, int i) { return &sh->params[i]; }
const pv_param *pv_shader_cparam(const pv_shader *sh, int i) { return &sh->params[i]; }

const char *pv_role_name(int role)
{
    static const char *const n[] = {"surface", "light", "displacement", "volume"};
    return role >= 0 && role <= PV_ROLE_VOLUME ? n[role] : "?";
}

int pv_shader_find(const pv_shader *sh, const char *name)
{
    for (int i = 0; i < sh->nparams; i++)
        if (strcmp(sh->params[i].name, name) == 0)
            return i;
    return -1;
}

int pv_shader_set_text(pv_shader *sh, const char *name, const char *value, char *err, size_t errlen)
{
    int i = pv_shader_find(sh, name);
    if (i < 0) {
        snprintf(err, errlen, "shader '%s' has no parameter '%s'", sh->name, name);
        return -1;
    }
    pv_param *p = &sh->params[i];
    if (!p->editable) {
        snprintf(err, errlen, "parameter '%s' cannot be set here (array or output)", name);
        return -1;
    }
    if (p->type == PV_T_STRING) {
        snprintf(p->sval, sizeof p->sval, "%s", value);
        return 0;
    }
    float f[16];
    int n = 0;
    const char *s = value;
    while (n < 16) {
        char *end;
        double x = strtod(s, &end);
        if (end == s)
            break;
        f[n++] = (float)x;
        s = end;
        while (*s == ' ' || *s == ',')
            s++;
    }
    if (*s != '\0' || !(n == p->nf || n == 1)) {
        snprintf(err, errlen, "parameter '%s' wants %d number%s, not \"%s\"", name, p->nf,
                 p->nf == 1 ? "" : "s", value);
        return -1;
    }
    for (int k = 0; k < p->nf; k++)
        p->val[k] = f[n == 1 ? 0 : k];
    return 0;
}

void pv_shader_copy_values(pv_shader *to, const pv_shader *from)
{
    for (int i = 0; i < to->nparams; i++) {
        pv_param *p = &to->params[i];
        int j = pv_shader_find(from, p->name);
        if (j < 0 || from->params[j].type != p->type || from->params[j].nf != p->nf)
            continue;
        memcpy(p->val, from->params[j].val, sizeof p->val);
        memcpy(p->sval, from->params[j].sval, sizeof p->sval);
    }
}

void pv_shader_reset(pv_shader *sh)
{
    for (int i = 0; i < sh->nparams; i++) {
        memcpy(sh->params[i].val, sh->params[i].def, sizeof sh->params[i].val);
        memcpy(sh->params[i].sval, sh->params[i].sdef, sizeof sh->params[i].sval);
    }
}

static const char *type_word(int t)
{
    static const char *const w[] = {"float", "color", "point", "vector", "normal", "string", "matrix", "?"};
    return w[t >= 0 && t <= PV_T_OTHER ? t : PV_T_OTHER];
}

int pv_shader_rib(const pv_shader *sh, char *buf, size_t len)
{
    static const char *const word[] = {"Surface", "LightSource", "Displacement", "Atmosphere"};
    size_t at = 0;
#define PUT(...)                                                                    \
    do {                                                                            \
        int w_ = snprintf(buf + (at < len ? at : len), at < len ? len - at : 0, __VA_ARGS__); \
        if (w_ > 0)                                                                 \
            at += (size_t)w_;                                                       \
    } while (0)
    PUT("%s \"%s\"", word[sh->role], sh->name);
    if (sh->role == PV_ROLE_LIGHT)
        PUT(" 1");
    for (int i = 0; i < sh->nparams; i++) {
        const pv_param *p = &sh->params[i];
        if (!p->editable)
            continue;
        if (p->type == PV_T_STRING) {
            if (strcmp(p->sval, p->sdef) != 0)
                PUT(" \"string %s\" [\"%s\"]", p->name, p->sval);
            continue;
        }
        if (memcmp(p->val, p->def, (size_t)p->nf * sizeof(float)) == 0)
            continue;
        PUT(" \"%s %s\" [", type_word(p->type), p->name);
        for (int k = 0; k < p->nf; k++)
            PUT(k ? " %g" : "%g", p->val[k]);
        PUT("]");
    }
#undef PUT
    return (int)at;
}

/* ---- loading ------------------------------------------------------------------ */

typedef struct diag_buf {
    char *buf;
    size_t len, at;
} diag_buf;

static void on_diag(void *ud, const slc_diag *d)
{
    diag_buf *b = ud;
    if (d->severity == SLC_NOTE && b->at > 0)
        return;
    int w = snprintf(b->buf + b->at, b->len - b->at, "%s", d->text);
    if (w > 0)
        b->at = b->at + (size_t)w < b->len ? b->at + (size_t)w : b->len - 1;
}

static int ends_with(const char *s, const char *suf)
{
    size_t a = strlen(s), b = strlen(suf);
    return a >= b && strcmp(s + a - b, suf) == 0;
}

/* Compiles a .sl: the result holding its .slo bytes, or NULL + message. */
static slc_result *compile(const char *path, char *err, size_t errlen)
{
    const char *inc[1] = {pv_source_shader_dir()};
    slc_options opt;
    memset(&opt, 0, sizeof opt);
    opt.include_dirs = inc;
    opt.n_include_dirs = 1;
    opt.optimize = 1;
    diag_buf b = {err, errlen, 0};
    err[0] = '\0';
    slc_result *r = slc_compile_file(path, &opt, on_diag, &b);
    if (!r) {
        snprintf(err, errlen, "%s: out of memory compiling", path);
        return NULL;
    }
    if (slc_result_errors(r) > 0 || slc_result_count(r) < 1) {
        if (!err[0])
            snprintf(err, errlen, "%s: no shader compiled", path);
        slc_result_destroy(r);
        return NULL;
    }
    return r;
}

static int pv_type(slvm_type t)
{
    switch (t) {
    case SLVM_T_FLOAT: return PV_T_FLOAT;
    case SLVM_T_COLOR: return PV_T_COLOR;
    case SLVM_T_POINT: return PV_T_POINT;
    case SLVM_T_VECTOR: return PV_T_VECTOR;
    case SLVM_T_NORMAL: return PV_T_NORMAL;
    case SLVM_T_STRING: return PV_T_STRING;
    case SLVM_T_MATRIX: return PV_T_MATRIX;
    default: return PV_T_OTHER;
    }
}

static int read_params(pv_shader *sh, const slvm_shader *vs)
{
    int np = slvm_shader_nparams(vs);
    sh->params = calloc(np > 0 ? (size_t)np : 1, sizeof *sh->params);
    if (!sh->params)
        return -1;
    for (int i = 0; i < np; i++) {
        slvm_param_info info;
        pv_param *p = &sh->params[sh->nparams];
        if (slvm_shader_param(vs, i, &info) != 0)
            continue;
        memset(p, 0, sizeof *p);
        snprintf(p->name, sizeof p->name, "%s", info.name);
        p->type = pv_type(info.type);
        p->nf = p->type == PV_T_FLOAT ? 1 : p->type == PV_T_MATRIX ? 16 :
                p->type == PV_T_STRING || p->type == PV_T_OTHER ? 0 : 3;
        p->editable = !info.is_output && info.arraylen == 0 && p->type != PV_T_OTHER &&
                      p->type != PV_T_MATRIX;
        if (info.arraylen == 0) {
            const char *s[1] = {NULL};
            float f[16] = {0};
            if (slvm_shader_param_default(vs, i, f, s, 16) > 0) {
                memcpy(p->def, f, sizeof p->def);
                if (s[0])
                    snprintf(p->sdef, sizeof p->sdef, "%s", s[0]);
            }
        }
        memcpy(p->val, p->def, sizeof p->val);
        memcpy(p->sval, p->sdef, sizeof p->sval);
        param_range(p);
        sh->nparams++;
    }
    return 0;
}

/* A .slo given as a file goes into the folder as it is, chunk by chunk. */
static int copy_file(const char *from, const char *to, char *err, size_t errlen)
{
    FILE *in = fopen(from, "rb"), *out = in ? fopen(to, "wb") : NULL;
    unsigned char chunk[16384];
    size_t n;
    int rc = in && out ? 0 : -1;
    while (rc == 0 && (n = fread(chunk, 1, sizeof chunk, in)) > 0)
        if (fwrite(chunk, 1, n, out) != n)
            rc = -1;
    if (in && ferror(in))
        rc = -1;
    if (out && fclose(out) != 0)
        rc = -1;
    if (in)
        fclose(in);
    if (rc < 0)
        snprintf(err, errlen, "%s -> %s: %s", from, to, strerror(errno));
    return rc;
}

static int write_all(const char *path, const unsigned char *b, size_t len, char *err, size_t errlen)
{
    FILE *f = fopen(path, "wb");
    if (!f || fwrite(b, 1, len, f) != len || fclose(f) != 0) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        if (f)
            fclose(f);
        return -1;
    }
    return 0;
}

pv_shader *pv_shader_load(const char *path, char *err, size_t errlen)
{
    pv_shader *sh = calloc(1, sizeof *sh);
    if (!sh) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    if (!path || !*path)
        snprintf(sh->path, sizeof sh->path, "%s/plastic.sl", pv_source_shader_dir());
    else
        snprintf(sh->path, sizeof sh->path, "%s", path);
    slc_result *res = NULL;
    const unsigned char *slo = NULL; /* a compiled .sl's bytes; NULL for a .slo file */
    size_t len = 0;
    slvm_shader *vs = NULL;
    if (ends_with(sh->path, ".slo")) {
        vs = slvm_load_file(sh->path, NULL, err, errlen);
    } else if ((res = compile(sh->path, err, errlen))) {
        slo = slc_result_slo(res, 0, &len);
        vs = slvm_load_memory(slo, len, NULL, err, errlen);
    }
    if (!vs)
        goto fail;
    slo_kind kind = slvm_shader_kind(vs);
    sh->role = kind == SLO_SURFACE ? PV_ROLE_SURFACE : kind == SLO_LIGHT ? PV_ROLE_LIGHT :
               kind == SLO_DISPLACEMENT ? PV_ROLE_DISPLACEMENT : kind == SLO_VOLUME ?
               PV_ROLE_VOLUME : -1;
    if (sh->role < 0) {
        snprintf(err, errlen, "%s: a %s shader: the previewer shows surface, light, "
                 "displacement and volume shaders", sh->path, slo_kind_name(kind));
        goto fail;
    }
    snprintf(sh->name, sizeof sh->name, "%s", slvm_shader_name(vs));
    if (read_params(sh, vs) < 0) {
        snprintf(err, errlen, "out of memory");
        goto fail;
    }
    const char *tmp = getenv("TMPDIR");
    snprintf(sh->dir, sizeof sh->dir, "%s/slpreview-XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!mkdtemp(sh->dir)) {
        snprintf(err, errlen, "%s: %s", sh->dir, strerror(errno));
        sh->dir[0] = '\0';
        goto fail;
    }
    snprintf(sh->slo, sizeof sh->slo, "%s/%s.slo", sh->dir, sh->name);
    if ((slo ? write_all(sh->slo, slo, len, err, errlen)
             : copy_file(sh->path, sh->slo, err, errlen)) < 0) {
        remove(sh->slo);
        sh->slo[0] = '\0';
        goto fail;
    }
    slvm_shader_destroy(vs);
    slc_result_destroy(res);
    return sh;
fail:
    slvm_shader_destroy(vs);
    slc_result_destroy(res);
    pv_shader_destroy(sh);
    return NULL;
}

void pv_shader_destroy(pv_shader *sh)
{
    if (!sh)
        return;
    if (sh->slo[0])
        remove(sh->slo);
    if (sh->dir[0])
        rmdir(sh->dir);
    free(sh->params);
    free(sh);
}
