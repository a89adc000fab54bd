/* backend.c — librender as libri's "render" backend.
 *
 * libri validates every Ri call, keeps the graphics state and forwards the call here.
 * Options calls fill a render_options (FrameBegin saves them, FrameEnd restores them);
 * WorldBegin builds the camera and starts a frame; each primitive takes the attribute and
 * transform snapshot, becomes a parametric surface and is diced, shaded and handed to the
 * frame; WorldEnd renders the frame and delivers it to the displays.
 */
#include "render_int.h"
#include "prim.h"
#ifdef GOBO_HAVE_SLVM
#include "shade.h"
#endif

#include <ri.h>
#include <ri/backend.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef struct rbackend {
  render_options opt;    /* the current options */
  render_options saved;  /* at FrameBegin */
  int have_saved;
  render_frame *frame;   /* between WorldBegin and WorldEnd */
  double w2c[4][4];      /* world -> camera of the frame */
  float ctm[16];         /* the CTM after the last transform before WorldBegin */
  double t_world;        /* when WorldBegin came (thread CPU time) */
  char *shader_path;     /* Option "searchpath" "shader" */
#ifdef GOBO_HAVE_SLVM
  render_shaders *shaders; /* of the frame */
#endif
  long prims;
} rbackend;

static render_settings settings;

void render_backend_configure(const render_settings *s)
{
  if (s) settings = *s;
  else memset(&settings, 0, sizeof settings);
}

/* CPU time of this thread (dicing and shading happen here): stable on a loaded machine. */
static double cpu_now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

static const ri_param *param(const ri_call *c, const char *name)
{
  for (int i = 0; i < c->nparams; i++)
    if (!strcmp(c->params[i].name, name)) return &c->params[i];
  return NULL;
}

static void record_ctm(rbackend *b)
{
  ri_state *s = ri_state_current();
  if (!s) return;
  memcpy(b->ctm, ri_state_ctm(s), sizeof b->ctm);
  ri_state_unref(s);
}

/* ------------------------------------------------------------------ options */

static void on_xform(void *self, const ri_call *c)
{
  (void)c;
  rbackend *b = self;
  if (!b->frame) record_ctm(b);
}

static void on_format(void *self, const ri_call *c)
{
  rbackend *b = self;
  if (c->args[0].i > 0) b->opt.xres = c->args[0].i;
  if (c->args[1].i > 0) b->opt.yres = c->args[1].i;
  if (c->args[2].f > 0) b->opt.pixel_aspect = c->args[2].f;
}

static void on_frame_aspect(void *self, const ri_call *c)
{
  ((rbackend *)self)->opt.frame_aspect = c->args[0].f;
}

static void on_screen(void *self, const ri_call *c)
{
  rbackend *b = self;
  for (int i = 0; i < 4; i++) b->opt.screen[i] = c->args[i].f;
  b->opt.screen_set = 1;
}

static void on_crop(void *self, const ri_call *c)
{
  rbackend *b = self;
  for (int i = 0; i < 4; i++) {
    float v = c->args[i].f;
    b->opt.crop[i] = v < 0 ? 0 : v > 1 ? 1 : v;
  }
}

static void on_projection(void *self, const ri_call *c)
{
  rbackend *b = self;
  const char *name = c->args[0].s;
  /* transforms given before Projection become part of camera -> screen */
  for (int i = 0; i < 16; i++) b->opt.pre_projection[i / 4][i % 4] = b->ctm[i];
  if (name && !strcmp(name, "perspective")) {
    b->opt.projection = RENDER_PROJ_PERSPECTIVE;
    const ri_param *p = param(c, "fov");
    b->opt.fov = p && p->nvalues >= 1 ? ((const RtFloat *)p->value)[0] : 90;
  } else if (name && !strcmp(name, "orthographic")) {
    b->opt.projection = RENDER_PROJ_ORTHOGRAPHIC;
  } else {
    if (name) render_msg(&b->opt, RENDER_WARNING, "Projection \"%s\" is unknown: none used", name);
    b->opt.projection = RENDER_PROJ_NONE;
  }
  memset(b->ctm, 0, sizeof b->ctm);
  for (int i = 0; i < 4; i++) b->ctm[5 * i] = 1;
}

static void on_clipping(void *self, const ri_call *c)
{
  rbackend *b = self;
  b->opt.near_clip = c->args[0].f;
  b->opt.far_clip = c->args[1].f;
}

static void on_dof(void *self, const ri_call *c)
{
  rbackend *b = self;
  b->opt.fstop = c->args[0].f;
  b->opt.focal_length = c->args[1].f;
  b->opt.focal_distance = c->args[2].f;
}

static void on_shutter(void *self, const ri_call *c)
{
  rbackend *b = self;
  b->opt.shutter[0] = c->args[0].f;
  b->opt.shutter[1] = c->args[1].f;
}

static void on_samples(void *self, const ri_call *c)
{
  rbackend *b = self;
  b->opt.xsamples = c->args[0].f < 1 ? 1 : c->args[0].f;
  b->opt.ysamples = c->args[1].f < 1 ? 1 : c->args[1].f;
}

static void on_filter(void *self, const ri_call *c)
{
  rbackend *b = self;
  render_filter_fn f = NULL;
  if (c->filter) f = (render_filter_fn)c->filter; /* RtFilterFunc: the same signature */
  else f = render_filter_by_name(c->args[0].s);
  if (!f) {
    render_msg(&b->opt, RENDER_WARNING, "PixelFilter \"%s\" is unknown: gaussian used",
               c->args[0].s ? c->args[0].s : "?");
    f = render_filter_gaussian;
  }
  b->opt.filter = f;
  b->opt.filter_width[0] = c->args[1].f;
  b->opt.filter_width[1] = c->args[2].f;
}

static void on_exposure(void *self, const ri_call *c)
{
  rbackend *b = self;
  b->opt.gain = c->args[0].f;
  b->opt.gamma = c->args[1].f > 0 ? c->args[1].f : 1;
}

static void on_quantize(void *self, const ri_call *c)
{
  rbackend *b = self;
  render_quantize q = {c->args[1].i, c->args[2].i, c->args[3].i, c->args[4].f};
  const char *t = c->args[0].s ? c->args[0].s : "";
  if (!strcmp(t, "rgba")) b->opt.color_quant = q;
  else if (!strcmp(t, "z")) b->opt.depth_quant = q;
  else render_msg(&b->opt, RENDER_WARNING, "Quantize \"%s\": only rgba and z are known", t);
}

static void on_display(void *self, const ri_call *c)
{
  rbackend *b = self;
  render_param ps[32];
  int n = 0;
  for (int i = 0; i < c->nparams && n < 32; i++) {
    const ri_param *p = &c->params[i];
    char t = p->decl.type == GOBO_TYPE_STRING ? 's' : p->decl.type == GOBO_TYPE_INTEGER ? 'i'
                                                                                   : 'f';
    ps[n++] = (render_param){p->name, t, p->nvalues, p->value};
  }
  if (render_options_display(&b->opt, c->args[0].s, c->args[1].s, c->args[2].s, n, ps))
    render_msg(&b->opt, RENDER_ERROR, "Display \"%s\" was not recorded",
               c->args[0].s ? c->args[0].s : "");
}

static void on_hider(void *self, const ri_call *c)
{
  rbackend *b = self;
  const char *t = c->args[0].s ? c->args[0].s : "hidden";
  b->opt.hider_null = !strcmp(t, "null");
  if (strcmp(t, "null") && strcmp(t, "hidden"))
    render_msg(&b->opt, RENDER_WARNING, "Hider \"%s\" is unknown: \"hidden\" used", t);
}

/* A search path value: '&' is the previous value, '@' the default (".", then the
   built-in places the loaders add themselves). */
static void set_path(char **dst, const char *v)
{
  const char *prev = *dst ? *dst : "";
  size_t len = 0;
  for (const char *s = v; *s; s++) len += *s == '&' ? strlen(prev) : *s == '@' ? 1 : 1;
  char *out = malloc(len + 1), *o = out;
  if (!out) return;
  for (const char *s = v; *s; s++) {
    if (*s == '&') {
      strcpy(o, prev);
      o += strlen(prev);
    } else if (*s == '@') {
      *o++ = '.';
    } else {
      *o++ = *s;
    }
  }
  *o = 0;
  free(*dst);
  *dst = out;
}

static void on_option(void *self, const ri_call *c)
{
  rbackend *b = self;
  if (!c->args[0].s || strcmp(c->args[0].s, "searchpath")) return;
  for (int i = 0; i < c->nparams; i++) {
    const ri_param *p = &c->params[i];
    if (p->decl.type != GOBO_TYPE_STRING || p->nvalues < 1) continue;
    const char *v = ((const RtString *)p->value)[0];
    if (!strcmp(p->name, "display")) set_path(&b->opt.display_path, v);
    else if (!strcmp(p->name, "shader")) set_path(&b->shader_path, v);
  }
}

static void on_frame_begin(void *self, const ri_call *c)
{
  (void)c;
  rbackend *b = self;
  if (b->have_saved) render_options_finish(&b->saved);
  b->have_saved = render_options_copy(&b->saved, &b->opt) == RENDER_OK;
}

static void on_frame_end(void *self, const ri_call *c)
{
  (void)c;
  rbackend *b = self;
  if (!b->have_saved) return;
  render_options_finish(&b->opt);
  b->opt = b->saved;
  b->have_saved = 0;
}

/* ------------------------------------------------------------------ world */

static void on_world_begin(void *self, const ri_call *c)
{
  (void)c;
  rbackend *b = self;
  ri_state *s = ri_state_current();
  if (s) {
    const RtFloat *m = ri_state_world_to_camera(s);
    for (int i = 0; i < 16; i++) b->opt.world_to_camera[i / 4][i % 4] = m[i];
    ri_state_unref(s);
  }
  render_mat_from_float(b->w2c, b->opt.world_to_camera);
  render_options o;
  if (render_options_copy(&o, &b->opt)) return;
  o.threads = settings.threads;
  o.progress = settings.progress;
  o.grid_sink = settings.grid_sink;
  o.grid_sink_user = settings.grid_sink_user;
  o.sink_only = settings.sink_only;
  if (settings.crop_set) memcpy(o.crop, settings.crop, sizeof o.crop);
  if (settings.output) {
    if (o.ndisplays == 0) {
      render_options_display(&o, settings.output, "file", "rgba", 0, NULL);
    } else {
      render_display *d = &o.displays[0];
      free(d->name);
      d->name = render_strdup(settings.output);
      if (!strcmp(d->type, "framebuffer")) {
        free(d->type);
        d->type = render_strdup("file");
      }
    }
  }
  b->frame = render_frame_create(&o);
  render_options_finish(&o);
#ifdef GOBO_HAVE_SLVM
  b->shaders = render_shaders_create(b->shader_path, &b->opt);
#endif
  b->t_world = cpu_now();
  b->prims = 0;
}

static void on_world_end(void *self, const ri_call *c)
{
  (void)c;
  rbackend *b = self;
  if (!b->frame) return;
  double c0 = cpu_now(), t0 = now();
  int rc = render_frame_finish(b->frame);
  double t1 = now();
  if (rc && rc != RENDER_ENODISPLAY)
    render_msg(&b->opt, RENDER_ERROR, "the frame failed to render (error %d)", rc);
  if (settings.stats) {
    render_stats st;
    render_frame_stats(b->frame, &st);
    fprintf(stderr,
            "rendrib stats: primitives %ld, grids %ld (bucket culls %ld), micropolygons %ld, "
            "samples %ld, sample tests %ld, fragments %ld\n"
            "rendrib stats: CPU seconds: dice+shade %.3f, sample+hide %.3f, filter %.3f, "
            "display %.3f (summed over threads); hider wall %.3f s; peak bucket %.1f KiB\n",
            b->prims, st.grids, st.grids_culled, st.micropolygons, st.samples,
            st.sample_tests, st.fragments, c0 - b->t_world, st.t_sample, st.t_filter,
            st.t_display, t1 - t0, st.peak_bucket_bytes / 1024.0);
  }
  render_frame_destroy(b->frame);
  b->frame = NULL;
#ifdef GOBO_HAVE_SLVM
  render_shaders_destroy(b->shaders);
  b->shaders = NULL;
#endif
}

/* ------------------------------------------------------------------ primitives */

/* The graphics state of the primitive now arriving; 0 when there is no frame. */
static int prim_env(rbackend *b, const ri_call *c, render_prim_env *env)
{
  if (!b->frame) return 0;
  ri_state *s = ri_state_current();
  if (!s) return 0;
  memset(env, 0, sizeof *env);
  env->frame = b->frame;
  double ctm[4][4];
  const RtFloat *m = ri_state_ctm(s);
  for (int i = 0; i < 16; i++) ctm[i / 4][i % 4] = m[i];
  render_mat_mul(env->obj_to_cam, ctm, b->w2c);
  int n = 0;
  const RtFloat *cs = ri_state_color(s, &n);
  for (int k = 0; k < 3; k++) env->Cs[k] = cs && n > 0 ? cs[k < n ? k : n - 1] : 1;
  const RtFloat *os = ri_state_opacity(s, &n);
  for (int k = 0; k < 3; k++) env->Os[k] = os && n > 0 ? os[k < n ? k : n - 1] : 1;
  /* a constant or uniform Cs / Os on the primitive wins (varying ones: not yet) */
  const ri_param *p;
  if ((p = param(c, "Cs")) && p->nvalues >= 3)
    for (int k = 0; k < 3; k++) env->Cs[k] = ((const RtFloat *)p->value)[k];
  if ((p = param(c, "Os")) && p->nvalues >= 3)
    for (int k = 0; k < 3; k++) env->Os[k] = ((const RtFloat *)p->value)[k];
  env->shading_rate = ri_state_shading_rate(s);
  env->matte = ri_state_matte(s);
  env->smooth = 1; /* micropolygons are small: Gouraud costs little and hides facets */
#ifdef GOBO_HAVE_SLVM
  if (b->shaders) {
    render_surface *r = render_surface_begin(b->shaders, s, render_frame_camera(b->frame),
                                             (const double(*)[4])env->obj_to_cam,
                                             (const double(*)[4])b->w2c);
    if (r) env->shade = render_surface_shade, env->shade_ctx = r;
  }
#endif
  ri_state_unref(s);
  b->prims++;
  return 1;
}

/* After a primitive is diced. */
static void prim_done(render_prim_env *env)
{
#ifdef GOBO_HAVE_SLVM
  render_surface_end(env->shade_ctx);
#endif
  env->shade_ctx = NULL;
}

static void quadric_args(int kind, const ri_call *c, render_quadric *q)
{
  q->kind = kind;
  memset(q->a, 0, sizeof q->a);
  if (kind == RENDER_HYPERBOLOID) {
    for (int k = 0; k < 3; k++) {
      q->a[k] = c->args[0].fv ? c->args[0].fv[k] : 0;
      q->a[3 + k] = c->args[1].fv ? c->args[1].fv[k] : 0;
    }
    q->a[6] = c->args[2].f;
    return;
  }
  for (int i = 0; i < c->nargs && i < 8; i++) q->a[i] = c->args[i].f;
}

static void quadric(void *self, const ri_call *c, int kind)
{
  rbackend *b = self;
  render_prim_env env;
  if (!prim_env(b, c, &env)) return;
  render_quadric q0, q1;
  quadric_args(kind, c, &q0);
  int moving = c->nkeys > 1 && c->keys;
  if (moving) quadric_args(kind, &c->keys[c->nkeys - 1], &q1);
  if (render_prim_dice(&env, render_quadric_eval, &q0, moving ? &q1 : NULL) == RENDER_ENOMEM)
    render_msg(&b->opt, RENDER_ERROR, "%s: out of memory", c->info->name);
  prim_done(&env);
}

static void on_sphere(void *self, const ri_call *c) { quadric(self, c, RENDER_SPHERE); }
static void on_cone(void *self, const ri_call *c) { quadric(self, c, RENDER_CONE); }
static void on_cylinder(void *self, const ri_call *c) { quadric(self, c, RENDER_CYLINDER); }
static void on_hyperboloid(void *self, const ri_call *c) { quadric(self, c, RENDER_HYPERBOLOID); }
static void on_paraboloid(void *self, const ri_call *c) { quadric(self, c, RENDER_PARABOLOID); }
static void on_disk(void *self, const ri_call *c) { quadric(self, c, RENDER_DISK); }
static void on_torus(void *self, const ri_call *c) { quadric(self, c, RENDER_TORUS); }

/* A convex polygon of n points (3 floats each) as a fan of degenerate bilinear patches. */
static void polygon(rbackend *b, const render_prim_env *env, const RtFloat *P, const int *idx,
                    int n, int npoints)
{
  for (int k = 1; k + 1 < n; k++) {
    int i0 = idx ? idx[0] : 0, i1 = idx ? idx[k] : k, i2 = idx ? idx[k + 1] : k + 1;
    if (i0 < 0 || i1 < 0 || i2 < 0 || i0 >= npoints || i1 >= npoints || i2 >= npoints) {
      render_msg(&b->opt, RENDER_ERROR, "polygon vertex index out of range");
      return;
    }
    render_bilinear q;
    memcpy(q.p[0], P + 3 * i0, sizeof q.p[0]);
    memcpy(q.p[1], P + 3 * i1, sizeof q.p[1]);
    memcpy(q.p[2], P + 3 * i0, sizeof q.p[2]);
    memcpy(q.p[3], P + 3 * i2, sizeof q.p[3]);
    render_prim_dice(env, render_bilinear_eval, &q, NULL);
  }
}

static const RtFloat *points(rbackend *b, const ri_call *c, int *n)
{
  const ri_param *p = param(c, "P");
  if (!p || p->decl.type == GOBO_TYPE_STRING || p->nvalues < 3) {
    render_msg(&b->opt, RENDER_ERROR, "%s without \"P\"", c->info->name);
    return NULL;
  }
  *n = p->nvalues / 3;
  return p->value;
}

static void on_polygon(void *self, const ri_call *c)
{
  rbackend *b = self;
  render_prim_env env;
  int n;
  const RtFloat *P = points(b, c, &n);
  if (!P || !prim_env(b, c, &env)) return;
  polygon(b, &env, P, NULL, n, n);
  prim_done(&env);
}

static void on_points_polygons(void *self, const ri_call *c)
{
  rbackend *b = self;
  render_prim_env env;
  int n;
  const RtFloat *P = points(b, c, &n);
  if (!P || !prim_env(b, c, &env)) return;
  const RtInt *nv = c->args[0].iv, *vi = c->args[1].iv;
  int off = 0;
  for (int f = 0; f < c->args[0].n; f++) {
    if (nv[f] < 3 || off + nv[f] > c->args[1].n) break;
    polygon(b, &env, P, vi + off, nv[f], n);
    off += nv[f];
  }
  prim_done(&env);
}

static void on_patch(void *self, const ri_call *c)
{
  rbackend *b = self;
  render_prim_env env;
  const char *type = c->args[0].s ? c->args[0].s : "";
  if (strcmp(type, "bilinear")) {
    render_msg(&b->opt, RENDER_WARNING, "Patch \"%s\": only bilinear patches render yet", type);
    return;
  }
  int n;
  const RtFloat *P = points(b, c, &n);
  if (!P || n < 4 || !prim_env(b, c, &env)) return;
  render_bilinear q;
  memcpy(q.p, P, sizeof q.p);
  render_prim_dice(&env, render_bilinear_eval, &q, NULL);
  prim_done(&env);
}

/* ------------------------------------------------------------------ the table */

static int rb_begin(void *self)
{
  (void)self;
  return 0;
}

static void rb_end(void *self)
{
  rbackend *b = self;
  if (b->frame) render_frame_destroy(b->frame);
#ifdef GOBO_HAVE_SLVM
  render_shaders_destroy(b->shaders);
#endif
  free(b->shader_path);
  if (b->have_saved) render_options_finish(&b->saved);
  render_options_finish(&b->opt);
  free(b);
}

static ri_backend_impl impl;

static int factory(const char *target, void *user, const ri_backend_impl **out, void **self)
{
  (void)target, (void)user;
  rbackend *b = calloc(1, sizeof *b);
  if (!b) return RIE_NOMEM;
  render_options_init(&b->opt);
  for (int i = 0; i < 4; i++) b->ctm[5 * i] = 1;
  *out = &impl;
  *self = b;
  return 0;
}

int render_register_backend(void)
{
  impl.name = "render";
  impl.flags = GOBO_BACKEND_EXPAND_OBJECTS;
  impl.begin = rb_begin;
  impl.end = rb_end;
  static const ri_req xforms[] = {GOBO_REQ_Identity, GOBO_REQ_Transform,
                                  GOBO_REQ_ConcatTransform, GOBO_REQ_Perspective,
                                  GOBO_REQ_Translate, GOBO_REQ_Rotate, GOBO_REQ_Scale,
                                  GOBO_REQ_Skew, GOBO_REQ_CoordSysTransform,
                                  GOBO_REQ_TransformBegin, GOBO_REQ_TransformEnd};
  for (size_t i = 0; i < sizeof xforms / sizeof xforms[0]; i++) impl.call[xforms[i]] = on_xform;
  impl.call[GOBO_REQ_Format] = on_format;
  impl.call[GOBO_REQ_FrameAspectRatio] = on_frame_aspect;
  impl.call[GOBO_REQ_ScreenWindow] = on_screen;
  impl.call[GOBO_REQ_CropWindow] = on_crop;
  impl.call[GOBO_REQ_Projection] = on_projection;
  impl.call[GOBO_REQ_Clipping] = on_clipping;
  impl.call[GOBO_REQ_DepthOfField] = on_dof;
  impl.call[GOBO_REQ_Shutter] = on_shutter;
  impl.call[GOBO_REQ_PixelSamples] = on_samples;
  impl.call[GOBO_REQ_PixelFilter] = on_filter;
  impl.call[GOBO_REQ_Exposure] = on_exposure;
  impl.call[GOBO_REQ_Quantize] = on_quantize;
  impl.call[GOBO_REQ_Display] = on_display;
  impl.call[GOBO_REQ_Hider] = on_hider;
  impl.call[GOBO_REQ_Option] = on_option;
  impl.call[GOBO_REQ_FrameBegin] = on_frame_begin;
  impl.call[GOBO_REQ_FrameEnd] = on_frame_end;
  impl.call[GOBO_REQ_WorldBegin] = on_world_begin;
  impl.call[GOBO_REQ_WorldEnd] = on_world_end;
  impl.call[GOBO_REQ_Sphere] = on_sphere;
  impl.call[GOBO_REQ_Cone] = on_cone;
  impl.call[GOBO_REQ_Cylinder] = on_cylinder;
  impl.call[GOBO_REQ_Hyperboloid] = on_hyperboloid;
  impl.call[GOBO_REQ_Paraboloid] = on_paraboloid;
  impl.call[GOBO_REQ_Disk] = on_disk;
  impl.call[GOBO_REQ_Torus] = on_torus;
  impl.call[GOBO_REQ_Polygon] = on_polygon;
  impl.call[GOBO_REQ_PointsPolygons] = on_points_polygons;
  impl.call[GOBO_REQ_Patch] = on_patch;
  return ri_backend_register("render", factory, NULL);
}

#if defined(__GNUC__)
/* Linking librender is enough for RiBegin(RI_NULL) to render. */
__attribute__((constructor)) static void auto_register(void)
{
  render_register_backend();
}
#endif
