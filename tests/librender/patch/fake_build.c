/* fake_build.c — see fake_build.h. */
#include "fake_build.h"

#include <ri/rib.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

fake_state fake;

struct render_build {
  int unused;
};
static render_build the_build;

static int floats_per(ri_type t)
{
  switch (t) {
  case GOBO_TYPE_FLOAT: case GOBO_TYPE_INTEGER: return 1;
  case GOBO_TYPE_COLOR: case GOBO_TYPE_POINT: case GOBO_TYPE_VECTOR: case GOBO_TYPE_NORMAL:
    return 3;
  case GOBO_TYPE_HPOINT: return 4;
  case GOBO_TYPE_MATRIX: return 16;
  default: return 0;
  }
}

render_geom *render_geom_new(render_build *b, const ri_call *c, void *data,
                             void (*free_data)(void *data))
{
  (void)b;
  render_geom *g = calloc(1, sizeof *g);
  g->refs = 1;
  g->state = ri_state_current();
  g->nxkeys = 1;
  for (int i = 0; i < 4; i++) /* object space is camera space here */
    g->obj_to_cam[0][i][i] = 1;
  g->npkeys = c->nkeys > 1 ? (c->nkeys < RENDER_MAX_KEYS ? c->nkeys : RENDER_MAX_KEYS) : 1;
  for (int k = 0; k < g->npkeys; k++)
    g->ptimes[k] = c->times ? c->times[k] : 0;
  g->pv = calloc((size_t)c->nparams + 1, sizeof *g->pv);
  for (int i = 0; i < c->nparams; i++) {
    const ri_param *p = &c->params[i];
    if (!strcmp(p->name, "P") || !strcmp(p->name, "Pw") || !strcmp(p->name, "Pz"))
      continue;
    int fp = floats_per(p->decl.type);
    if (!fp)
      continue;
    ri_class cls = p->decl.cls == GOBO_CLASS_FACEVERTEX ? GOBO_CLASS_FACEVARYING : p->decl.cls;
    render_pv *v = &g->pv[g->npv];
    v->ncomp = fp * (p->decl.arraylen > 0 ? p->decl.arraylen : 1);
    v->nitems = c->count[cls];
    if (p->nvalues != v->nitems * v->ncomp)
      continue;
    v->name = strdup(p->name);
    v->cls = cls;
    v->type = p->decl.type;
    v->data = malloc(sizeof(float) * (size_t)(p->nvalues ? p->nvalues : 1));
    for (int k = 0; k < p->nvalues; k++)
      v->data[k] = p->decl.type == GOBO_TYPE_INTEGER ? (float)((const RtInt *)p->value)[k]
                                                     : ((const RtFloat *)p->value)[k];
    g->npv++;
  }
  g->data = data;
  g->free_data = free_data;
  return g;
}

int render_geom_find_pv(const render_geom *g, const char *name)
{
  for (int i = 0; i < g->npv; i++)
    if (!strcmp(g->pv[i].name, name))
      return i;
  return -1;
}

void render_geom_ref(render_geom *g) { g->refs++; }

void render_geom_unref(render_geom *g)
{
  if (!g || --g->refs > 0)
    return;
  if (g->free_data)
    g->free_data(g->data);
  for (int i = 0; i < g->npv; i++)
    free(g->pv[i].name), free(g->pv[i].data);
  free(g->pv);
  ri_state_unref(g->state);
  free(g);
}

float *render_build_points(render_build *b, const ri_call *c, int key, int nu, int nv, int *n,
                           float **hw)
{
  const ri_call *kc = c->nkeys > 1 && c->keys && key < c->nkeys ? &c->keys[key] : c;
  int count = c->count[GOBO_CLASS_VERTEX];
  *n = 0;
  if (hw)
    *hw = NULL;
  for (int i = 0; i < kc->nparams; i++) {
    const ri_param *p = &kc->params[i];
    const float *v = p->value;
    float *out = malloc(sizeof(float) * 3 * (size_t)(count ? count : 1));
    float *w = hw ? malloc(sizeof(float) * (size_t)(count ? count : 1)) : NULL;
    int ok = 1;
    if (!strcmp(p->name, "P") && p->nvalues == 3 * count) {
      memcpy(out, v, sizeof(float) * 3 * (size_t)count);
      for (int k = 0; w && k < count; k++)
        w[k] = 1;
    } else if (!strcmp(p->name, "Pw") && p->nvalues == 4 * count) {
      for (int k = 0; k < count; k++) {
        for (int j = 0; j < 3; j++)
          out[3 * k + j] = v[4 * k + j] / v[4 * k + 3];
        if (w)
          w[k] = v[4 * k + 3];
      }
    } else if (!strcmp(p->name, "Pz") && p->nvalues == count && nu * nv == count) {
      for (int k = 0; k < count; k++) {
        out[3 * k] = nu > 1 ? (float)(k % nu) / (nu - 1) : 0;
        out[3 * k + 1] = nv > 1 ? (float)(k / nu) / (nv - 1) : 0;
        out[3 * k + 2] = v[k];
        if (w)
          w[k] = 1;
      }
    } else
      ok = 0;
    if (ok) {
      *n = count;
      if (hw)
        *hw = w;
      return out;
    }
    free(out), free(w);
  }
  render_build_msg(b, RENDER_ERROR, "%s: no positions", c->info->name);
  return NULL;
}

int render_submit(render_build *b, const render_patch *p)
{
  (void)b;
  if (fake.npieces == fake.cap) {
    fake.cap = fake.cap ? 2 * fake.cap : 64;
    fake.pieces = realloc(fake.pieces, sizeof *fake.pieces * (size_t)fake.cap);
  }
  fake.pieces[fake.npieces++] = *p;
  render_geom_ref(p->geom);
  return 0;
}

void render_build_msg(render_build *b, int severity, const char *fmt, ...)
{
  (void)b;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(fake.msg, sizeof fake.msg, fmt, ap);
  va_end(ap);
  fake.nmsg++;
  if (severity >= RENDER_ERROR)
    fake.nerrors++;
}

const render_camera *render_build_camera(const render_build *b)
{
  (void)b;
  return fake.cam;
}

/* ---- the "patchtest" backend ---- */

static render_geom_fn find_builder(const render_geom_entry *t, ri_req req)
{
  for (; t->req != GOBO_REQ_COUNT; t++)
    if (t->req == req)
      return t->build;
  return NULL;
}

static void on_geometry(void *self, const ri_call *c)
{
  (void)self;
  render_geom_fn fn = find_builder(render_geom_patches, c->req);
  if (!fn)
    fn = find_builder(render_geom_subdivs, c->req);
  if (!fn)
    return;
  fake.built++;
  if (fn(&the_build, c))
    fake.failed++;
}

static void on_end(void *self) { (void)self; }

static ri_backend_impl impl;

static int factory(const char *target, void *user, const ri_backend_impl **out, void **self)
{
  (void)target, (void)user;
  impl.name = "patchtest";
  impl.flags = GOBO_BACKEND_EXPAND_OBJECTS;
  impl.end = on_end;
  impl.call[GOBO_REQ_Patch] = on_geometry;
  impl.call[GOBO_REQ_PatchMesh] = on_geometry;
  impl.call[GOBO_REQ_NuPatch] = on_geometry;
  impl.call[GOBO_REQ_SubdivisionMesh] = on_geometry;
  impl.call[GOBO_REQ_Geometry] = on_geometry;
  *out = &impl;
  *self = &the_build;
  return 0;
}

static void record_ri(RtInt code, RtInt severity, char *msg)
{
  (void)code, (void)severity;
  fake.nri++;
  snprintf(fake.rimsg, sizeof fake.rimsg, "%s", msg);
}

void fake_reset(void)
{
  for (int i = 0; i < fake.npieces; i++)
    render_geom_unref(fake.pieces[i].geom);
  free(fake.pieces);
  const render_camera *cam = fake.cam;
  memset(&fake, 0, sizeof fake);
  fake.cam = cam; /* kept until the test changes it */
}

void fake_begin(void)
{
  fake_reset();
  fake.cam = NULL; /* a test sets its camera after fake_begin */
  ri_backend_register("patchtest", factory, NULL);
  RiErrorHandler(record_ri);
  RiBegin("patchtest");
  RiWorldBegin();
}

void fake_end(void)
{
  RiWorldEnd();
  RiEnd();
  fake_reset();
}

void fake_rib(const char *text)
{
  ri_rib_read_memory(text, strlen(text), "test.rib", 0);
}

void fake_eval(int i, float u, float v, float P[3])
{
  const render_patch *p = &fake.pieces[i];
  p->cls->eval(p, 0, 1, &u, &v, P);
}

int fake_all_rejected(const char *const *ribs, int n)
{
  for (int i = 0; i < n; i++) {
    fake_begin();
    fake_rib(ribs[i]);
    int ok = fake.npieces == 0 && fake.nri + fake.nerrors > 0;
    fake_end();
    if (!ok)
      return i;
  }
  return -1;
}
