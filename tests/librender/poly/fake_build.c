/* fake_build.c — the recording pipeline of fake_build.h. */
#include "fake_build.h"

#include <ri/backend.h>

#include "testutil.h" /* cmocka, for fake_bound_holds */

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

render_build fake;
static render_options fake_opt;

static int type_floats(ri_type t)
{
  switch (t) {
  case GOBO_TYPE_COLOR: case GOBO_TYPE_POINT: case GOBO_TYPE_VECTOR: case GOBO_TYPE_NORMAL:
    return 3;
  case GOBO_TYPE_HPOINT: return 4;
  case GOBO_TYPE_MATRIX: return 16;
  default: return 1;
  }
}

int render_geom_find_pv(const render_geom *g, const char *name)
{
  for (int i = 0; i < g->npv; i++)
    if (!strcmp(g->pv[i].name, name)) return i;
  return -1;
}

void render_geom_ref(render_geom *g) { g->refs++; }

void render_geom_unref(render_geom *g)
{
  if (!g || --g->refs > 0) return;
  if (g->free_data) g->free_data(g->data);
  for (int i = 0; i < g->npv; i++) {
    free(g->pv[i].name);
    free(g->pv[i].data);
  }
  free(g->pv);
  ri_state_unref(g->state);
  free(g);
}

render_geom *render_geom_new(render_build *b, const ri_call *c, void *data,
                             void (*free_data)(void *data))
{
  (void)b;
  render_geom *g = calloc(1, sizeof *g);
  if (!g) return NULL;
  g->refs = 1;
  g->state = ri_state_current();
  const RtFloat *times = NULL, *keys = NULL, *w2c = ri_state_world_to_camera(g->state);
  g->nxkeys = ri_state_ctm_keys(g->state, &times, &keys);
  if (g->nxkeys > RENDER_MAX_KEYS) g->nxkeys = RENDER_MAX_KEYS;
  for (int k = 0; k < g->nxkeys; k++) {
    double a[4][4], w[4][4];
    for (int i = 0; i < 16; i++) a[i / 4][i % 4] = keys[16 * k + i], w[i / 4][i % 4] = w2c[i];
    render_mat_mul(g->obj_to_cam[k], a, w);
    g->xtimes[k] = times ? times[k] : 0;
  }
  g->npkeys = c->nkeys > 1 ? c->nkeys : 1;
  g->pv = calloc((size_t)c->nparams + 1, sizeof *g->pv);
  for (int i = 0; i < c->nparams; i++) {
    const ri_param *p = &c->params[i];
    if (!strcmp(p->name, "P") || !strcmp(p->name, "Pw") || !strcmp(p->name, "Pz") ||
        p->decl.type == GOBO_TYPE_STRING)
      continue;
    render_pv *v = &g->pv[g->npv++];
    v->name = strdup(p->name);
    v->cls = p->decl.cls;
    v->type = p->decl.type;
    v->ncomp = type_floats(p->decl.type) * p->decl.arraylen;
    v->nitems = c->count[p->decl.cls];
    v->data = malloc(sizeof(float) * (size_t)p->nvalues + 1);
    for (int k = 0; k < p->nvalues; k++)
      v->data[k] = p->decl.type == GOBO_TYPE_INTEGER ? (float)((const RtInt *)p->value)[k]
                                                     : ((const RtFloat *)p->value)[k];
  }
  g->data = data;
  g->free_data = free_data;
  return g;
}

float *render_build_points(render_build *b, const ri_call *c, int key, int nu, int nv, int *n,
                           float **hw)
{
  (void)nu, (void)nv;
  const ri_call *k = key > 0 && c->keys ? &c->keys[key] : c;
  for (int i = 0; i < k->nparams; i++) {
    const ri_param *p = &k->params[i];
    int w = !strcmp(p->name, "Pw");
    if (strcmp(p->name, "P") && !w) continue;
    int np = p->nvalues / (w ? 4 : 3);
    float *out = malloc(sizeof *out * 3 * (size_t)(np ? np : 1));
    const RtFloat *v = p->value;
    for (int j = 0; j < np; j++)
      for (int d = 0; d < 3; d++) out[3 * j + d] = w ? v[4 * j + d] / v[4 * j + 3] : v[3 * j + d];
    if (hw) *hw = NULL;
    *n = np;
    return out;
  }
  render_build_msg(b, RENDER_ERROR, "%s without \"P\"", c->info->name);
  return NULL;
}

int render_submit(render_build *b, const render_patch *p)
{
  if (b->npieces == b->cap) {
    b->cap = b->cap ? 2 * b->cap : 64;
    b->pieces = realloc(b->pieces, sizeof *b->pieces * (size_t)b->cap);
  }
  b->pieces[b->npieces++] = *p;
  render_geom_ref(p->geom);
  return 0;
}

void render_build_msg(render_build *b, int severity, const char *fmt, ...)
{
  size_t len = strlen(b->msgs);
  const char *req = b->c && b->c->info ? b->c->info->name : "geometry";
  if (len + strlen(req) + 4 < sizeof b->msgs) {
    strcat(b->msgs, req);
    strcat(b->msgs, ": ");
  }
  size_t at = strlen(b->msgs);
  va_list ap;
  va_start(ap, fmt);
  if (at + 2 < sizeof b->msgs) vsnprintf(b->msgs + at, sizeof b->msgs - at - 1, fmt, ap);
  va_end(ap);
  len = strlen(b->msgs);
  if (len + 1 < sizeof b->msgs) strcat(b->msgs, "\n");
  if (severity >= RENDER_ERROR) b->nerrors++;
  else if (severity == RENDER_WARNING) b->nwarnings++;
  if (getenv("FAKE_VERBOSE")) fprintf(stderr, "fake: %s", b->msgs + len - (len > 0));
}

const render_camera *render_build_camera(const render_build *b) { return &b->cam; }

int fake_said(const char *text) { return strstr(fake.msgs, text) != NULL; }

void fake_reset(void)
{
  for (int i = 0; i < fake.npieces; i++) render_geom_unref(fake.pieces[i].geom);
  fake.npieces = 0;
  fake.nerrors = fake.nwarnings = 0;
  fake.msgs[0] = 0;
}

int fake_expand_all(void)
{
  int n = 0;
  for (int i = 0; i < fake.npieces; i++) {
    if (!fake.pieces[i].cls->expand) continue;
    render_patch p = fake.pieces[i];
    fake.pieces[i] = fake.pieces[--fake.npieces];
    i--;
    const ri_call *outer = fake.c;
    fake.c = NULL; /* as pipeline.c: an expand has no request */
    p.cls->expand(&p, &fake);
    fake.c = outer;
    render_geom_unref(p.geom);
    n++;
  }
  return n;
}

void fake_eval(int i, float u, float v, float P[3])
{
  const render_patch *p = &fake.pieces[i];
  p->cls->eval(p, 0, 1, &u, &v, P);
}

void fake_bound_holds(int i, int steps)
{
  const render_patch *p = &fake.pieces[i];
  float b[6];
  assert_int_equal(0, p->cls->bound(p, 0, 1, 0, 1, b));
  for (int j = 0; j <= steps; j++)
    for (int k = 0; k <= steps; k++) {
      float P[3];
      fake_eval(i, (float)j / steps, (float)k / steps, P);
      for (int d = 0; d < 3; d++) {
        assert_true(P[d] >= b[2 * d] - 1e-5f);
        assert_true(P[d] <= b[2 * d + 1] + 1e-5f);
      }
    }
}

/* ---- the backend: every request of the three tables to its builder ---- */

static const render_geom_entry *const tables[] = {render_geom_polys, render_geom_curves,
                                                  render_geom_procs};

static void on_geom(void *self, const ri_call *c)
{
  (void)self;
  for (size_t t = 0; t < sizeof tables / sizeof tables[0]; t++)
    for (const render_geom_entry *e = tables[t]; e->build; e++)
      if (e->req == c->req) {
        const ri_call *outer = fake.c; /* procedurals nest */
        fake.c = c;
        e->build(&fake, c);
        fake.c = outer;
        return;
      }
}

static ri_backend_impl impl;
static int fb_begin(void *self) { (void)self; return 0; }
static void fb_end(void *self) { (void)self; }
static int factory(const char *target, void *user, const ri_backend_impl **out, void **self)
{
  (void)target, (void)user;
  *out = &impl;
  *self = &fake;
  return 0;
}

void fake_begin(int xres, int yres, float fov)
{
  impl.name = "geomtest";
  impl.flags = GOBO_BACKEND_EXPAND_OBJECTS;
  impl.begin = fb_begin;
  impl.end = fb_end;
  for (size_t t = 0; t < sizeof tables / sizeof tables[0]; t++)
    for (const render_geom_entry *e = tables[t]; e->build; e++) impl.call[e->req] = on_geom;
  ri_backend_register("geomtest", factory, NULL);
  render_options_init(&fake_opt);
  fake_opt.xres = xres, fake_opt.yres = yres;
  fake_opt.projection = fov > 0 ? RENDER_PROJ_PERSPECTIVE : RENDER_PROJ_ORTHOGRAPHIC;
  fake_opt.fov = fov;
  render_camera_init(&fake.cam, &fake_opt);
  RiBegin("geomtest");
  RiFormat(xres, yres, 1);
  RiWorldBegin();
}

void fake_end(void)
{
  fake_reset();
  RiWorldEnd();
  RiEnd();
  free(fake.pieces);
  fake.pieces = NULL;
  fake.cap = 0;
  render_options_finish(&fake_opt);
}
