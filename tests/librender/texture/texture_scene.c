/* texture_scene.c — textures and shadows end to end below the RIB front end: grids made
 * here, shaded through the material API (shade.c -> texture.c), rendered by the hider to
 * the displays.  Two scenes:
 *
 *   texture_scene shadow OUT.tif DIR DISPLAY_DIR
 *     a depth pass from a spot light into the "zfile" display (the plug-in, with the
 *     display manager's NP / Nl), MakeShadow, then a beauty pass lit by shadowspot.  World:
 *     two spheres before a backdrop (z = 3); the light at (0, 0, -5) looks down +z; the
 *     camera sits at (0.8, 0.6, -6), looking down +z too, so each shadow shows beside its
 *     sphere.
 *   texture_scene plane OUT.tif DIR DISPLAY_DIR
 *     MakeTexture of a checker (periodic; a red block at s, t = 0) and a floor to the
 *     horizon shaded by txplane (texture(name, s, t), s = x / 2, t = z / 2): the checks
 *     repeat, and far away the MIP levels filter them to their mean instead of aliasing.
 *
 * DIR holds the test shaders (shadowspot.slo, txplane.slo) and receives the maps.
 */
#include "shade.h"

#include <ri.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct sphere {
  float c[3], r;
} sphere;

static const sphere balls[2] = {{{-0.3f, 0.2f, 0}, 0.7f}, {{0.9f, -0.6f, 1}, 0.4f}};

/* A grid of the scene's surfaces: world space, with every global the shaders may read. */
typedef struct surf {
  render_shade_grid g;
  float *buf;
} surf;

static int surf_init(surf *s, int nu, int nv)
{
  int n = nu * nv;
  memset(s, 0, sizeof *s);
  if (!(s->buf = calloc((size_t)n * 3 * 16 + 3, sizeof(float)))) return -1;
  render_shade_grid *g = &s->g;
  g->nu = nu, g->nv = nv, g->n = n;
  float **f[] = {&g->P, &g->N, &g->Ng, &g->I, &g->dPdu, &g->dPdv, &g->u, &g->v, &g->du,
                 &g->dv, &g->s, &g->t, &g->Cs, &g->Os, &g->Ci, &g->Oi};
  for (int k = 0; k < 16; k++) *f[k] = s->buf + (size_t)3 * n * k;
  g->E = s->buf + (size_t)3 * n * 16;
  g->sides = 2;
  return 0;
}

/* Point k: world position p, outward normal nrm, derivatives, parameters; colour cs. */
static void put(render_shade_grid *g, int k, const double p[3], const double nrm[3],
                const double dpdu[3], const double dpdv[3], double u, double v,
                const float cs[3], const double to_cam[3])
{
  int n = g->n;
  for (int q = 0; q < 3; q++) {
    g->P[q * n + k] = (float)(p[q] + to_cam[q]);
    g->I[q * n + k] = g->P[q * n + k];
    g->N[q * n + k] = g->Ng[q * n + k] = (float)nrm[q];
    g->dPdu[q * n + k] = (float)dpdu[q];
    g->dPdv[q * n + k] = (float)dpdv[q];
    g->Cs[q * n + k] = cs[q];
    g->Os[q * n + k] = 1;
  }
  g->u[k] = g->s[k] = (float)u;
  g->v[k] = g->t[k] = (float)v;
  g->du[k] = 1.0f / (g->nu - 1), g->dv[k] = 1.0f / (g->nv - 1);
}

/* Grid 0, 1: the spheres; 2: the backdrop, 16 x 16 at z = 3.  to_cam: the camera's
   translation (both cameras only translate). */
static int build(surf *s, int which, const double to_cam[3])
{
  static const float col[3][3] = {{0.9f, 0.4f, 0.3f}, {0.3f, 0.5f, 0.9f}, {0.8f, 0.8f, 0.7f}};
  int nu = which < 2 ? 48 : 192, nv = which < 2 ? 48 : 192;
  if (surf_init(s, nu, nv)) return -1;
  for (int j = 0; j < nv; j++)
    for (int i = 0; i < nu; i++) {
      double u = (double)i / (nu - 1), v = (double)j / (nv - 1);
      double p[3], nrm[3], du[3], dv[3];
      if (which < 2) {
        const sphere *b = &balls[which];
        double ph = 2 * RENDER_PI * u, th = RENDER_PI * v, r = b->r;
        nrm[0] = sin(th) * cos(ph), nrm[1] = sin(th) * sin(ph), nrm[2] = cos(th);
        for (int q = 0; q < 3; q++) p[q] = b->c[q] + r * nrm[q];
        du[0] = -2 * RENDER_PI * r * sin(th) * sin(ph), du[1] = 2 * RENDER_PI * r * sin(th) * cos(ph);
        du[2] = 0;
        dv[0] = RENDER_PI * r * cos(th) * cos(ph), dv[1] = RENDER_PI * r * cos(th) * sin(ph);
        dv[2] = -RENDER_PI * r * sin(th);
      } else {
        p[0] = -8 + 16 * u, p[1] = 8 - 16 * v, p[2] = 3;
        nrm[0] = 0, nrm[1] = 0, nrm[2] = -1;
        du[0] = 16, du[1] = du[2] = 0;
        dv[1] = -16, dv[0] = dv[2] = 0;
      }
      put(&s->g, j * nu + i, p, nrm, du, dv, u, v, col[which], to_cam);
    }
  return 0;
}

/* The hider's grid (xyz per point) of a shaded grid (SoA): P, Ci, Oi into aos (9n). */
static void to_hider(const render_shade_grid *s, float *aos, render_grid *g)
{
  int n = s->n;
  const float *src[3] = {s->P, s->Ci, s->Oi};
  for (int a = 0; a < 3; a++)
    for (int i = 0; i < n; i++)
      for (int q = 0; q < 3; q++) aos[(size_t)a * 3 * n + 3 * i + q] = src[a][q * n + i];
  memset(g, 0, sizeof *g);
  g->nu = s->nu, g->nv = s->nv;
  g->P = aos, g->Ci = aos + 3 * n, g->Oi = aos + 6 * n;
  g->smooth = 1;
}

static void on_msg(void *user, int severity, const char *message)
{
  int *bad = user;
  fprintf(stderr, "texture_scene: %s\n", message);
  if (severity >= RENDER_WARNING) ++*bad;
}

static void translation(float m[4][4], const double t[3])
{
  memset(m, 0, 16 * sizeof(float));
  for (int i = 0; i < 4; i++) m[i][i] = 1;
  for (int q = 0; q < 3; q++) m[3][q] = (float)t[q];
}

static int shadow_scene(char **argv)
{
  int bad = 0;
  char zpath[4096], shd[4096];
  snprintf(zpath, sizeof zpath, "%s/spot.z", argv[2]);
  snprintf(shd, sizeof shd, "%s/spot.shd", argv[2]);

  /* ---- the depth pass: the light's view, 128 x 128, fov 60 ---- */
  const double light_cam[3] = {0, 0, 5}, eye_cam[3] = {-0.8, -0.6, 6};
  render_options lo;
  render_options_init(&lo);
  lo.xres = lo.yres = 128;
  lo.projection = RENDER_PROJ_PERSPECTIVE;
  lo.fov = 60;
  lo.near_clip = 0.1f, lo.far_clip = 100;
  lo.xsamples = lo.ysamples = 2;
  lo.error = on_msg, lo.error_user = &bad;
  lo.display_path = render_strdup(argv[3]);
  translation(lo.world_to_camera, light_cam);
  if (render_options_display(&lo, zpath, "zfile", "z", 0, NULL)) return 1;
  render_frame *f = render_frame_create(&lo);
  if (!f) return 1;
  for (int w = 0; w < 3; w++) {
    surf s;
    if (build(&s, w, light_cam)) return 1;
    for (int i = 0; i < 3 * s.g.n; i++) s.g.Oi[i] = 1;
    render_grid g;
    float *aos = malloc(sizeof(float) * 9 * (size_t)s.g.n);
    if (!aos) return 1;
    to_hider(&s.g, aos, &g);
    render_frame_add_grid(f, &g);
    free(aos);
    free(s.buf);
  }
  if (render_frame_finish(f)) bad++;
  render_frame_destroy(f);
  render_options_finish(&lo);

  /* ---- MakeShadow ---- */
  render_options opt;
  render_options_init(&opt);
  opt.xres = 320, opt.yres = 240;
  opt.projection = RENDER_PROJ_PERSPECTIVE;
  opt.fov = 55;
  opt.near_clip = 0.1f, opt.far_clip = 100;
  opt.xsamples = opt.ysamples = 3;
  opt.error = on_msg, opt.error_user = &bad;
  translation(opt.world_to_camera, eye_cam);
  if (render_options_display(&opt, argv[1], "file", "rgba", 0, NULL)) return 1;
  render_camera cam;
  if (render_camera_init(&cam, &opt)) return 1;
  render_textures *tex = render_textures_create(&opt);
  if (!tex) return 1;
  render_textures_camera(tex, (const double(*)[4])cam.world_to_camera);
  ri_arg ma[2] = {{1, 0, 0, zpath, 0, 0, 0}, {1, 0, 0, shd, 0, 0, 0}};
  ri_call mc;
  memset(&mc, 0, sizeof mc);
  mc.req = GOBO_REQ_MakeShadow, mc.info = &ri_requests[GOBO_REQ_MakeShadow];
  mc.nargs = 2, mc.args = ma, mc.nkeys = 1;
  if (render_make(tex, &mc)) bad++;

  /* ---- the beauty pass: shadowspot through the material API ---- */
  render_shaders *sh = render_shaders_create(argv[2], &opt);
  render_shade_thread *t = sh ? render_shade_thread_create(sh) : NULL;
  if (!t) return 1;
  render_shaders_textures(sh, tex);
  RiBegin("/dev/null");
  RiTranslate((RtFloat)eye_cam[0], (RtFloat)eye_cam[1], (RtFloat)eye_cam[2]);
  RiWorldBegin();
  RiDeclare("shadowname", "uniform string");
  RiDeclare("samples", "uniform float");
  RiDeclare("blur", "uniform float");
  RiDeclare("bias", "uniform float");
  RtFloat amb = 0.08f, inten = 30, cone = 0.45f, delta = 0.08f, samples = 16, blur = 0.005f;
  RtFloat bias = 0.12f;
  RtPoint from = {0, 0, -5}, to = {0, 0, 0};
  RtString map = shd;
  RiLightSource("ambientlight", "intensity", &amb, RI_NULL);
  RiLightSource("shadowspot", "intensity", &inten, "from", from, "to", to, "coneangle", &cone,
                "conedeltaangle", &delta, "shadowname", &map, "samples", &samples, "blur",
                &blur, "bias", &bias, RI_NULL);
  RiSurface("matte", RI_NULL);
  ri_state *st = ri_state_current();
  render_material *m = render_material_get(sh, st, &cam);
  f = render_frame_create(&opt);
  if (!m || !f) return 1;
  for (int w = 0; w < 3; w++) {
    surf s;
    if (build(&s, w, eye_cam)) return 1;
    if (render_material_shade(m, t, &s.g)) bad++;
    render_grid g;
    float *aos = malloc(sizeof(float) * 9 * (size_t)s.g.n);
    if (!aos) return 1;
    to_hider(&s.g, aos, &g);
    render_frame_add_grid(f, &g);
    free(aos);
    free(s.buf);
  }
  ri_state_unref(st);
  RiWorldEnd();
  RiEnd();
  if (render_frame_finish(f)) bad++;
  render_frame_destroy(f);
  render_shade_thread_destroy(t);
  render_shaders_destroy(sh);
  render_textures_destroy(tex);
  render_options_finish(&opt);
  return bad ? 1 : 0;
}

/* The floor y = -1 from z = 1 to 200, its grid spread as the view spreads it (x within
   the frustum, z geometric) so micropolygons are about the same size on screen. */
static int floor_grid(surf *s)
{
  enum { NU = 96, NV = 160 };
  if (surf_init(s, NU, NV)) return -1;
  const double z0 = 1, z1 = 200, lr = log(z1 / z0), k = 0.8;
  static const float white[3] = {1, 1, 1};
  static const double none[3] = {0, 0, 0}, up[3] = {0, 1, 0};
  for (int j = 0; j < NV; j++)
    for (int i = 0; i < NU; i++) {
      double u = (double)i / (NU - 1), v = (double)j / (NV - 1), z = z0 * exp(v * lr);
      double x = (2 * u - 1) * k * z;
      double p[3] = {x, -1, z}, du[3] = {2 * k * z, 0, 0}, dv[3] = {x * lr, 0, z * lr};
      put(&s->g, j * NU + i, p, up, du, dv, u, v, white, none);
      s->g.s[j * NU + i] = (float)(x / 2);
      s->g.t[j * NU + i] = (float)(z / 2);
    }
  return 0;
}

static int plane_scene(char **argv)
{
  int bad = 0;
  char pic[4096], tx[4096];
  snprintf(pic, sizeof pic, "%s/checker.ppm", argv[2]);
  snprintf(tx, sizeof tx, "%s/checker.tex", argv[2]);
  /* 128 x 128, 8 x 8 checks of yellow and blue, a red block over the first check */
  enum { R = 128 };
  FILE *fp = fopen(pic, "wb");
  if (!fp) return 1;
  fprintf(fp, "P6\n%d %d\n255\n", R, R);
  for (int j = 0; j < R; j++)
    for (int i = 0; i < R; i++) {
      int red = i < 12 && j < 12, even = (i / 16 + j / 16) % 2 == 0;
      unsigned char c[3] = {230, 215, 70};
      if (!even) c[0] = 40, c[1] = 80, c[2] = 180;
      if (red) c[0] = 220, c[1] = 30, c[2] = 30;
      fwrite(c, 1, 3, fp);
    }
  fclose(fp);

  render_options opt;
  render_options_init(&opt);
  opt.xres = 320, opt.yres = 240;
  opt.projection = RENDER_PROJ_PERSPECTIVE;
  opt.fov = 50;
  /* the window shifted down: the horizon a quarter from the top */
  opt.screen_set = 1;
  opt.screen[0] = -4.0f / 3, opt.screen[1] = 4.0f / 3, opt.screen[2] = -1.5f, opt.screen[3] = 0.5f;
  opt.near_clip = 0.1f, opt.far_clip = 1000;
  opt.xsamples = opt.ysamples = 3;
  opt.error = on_msg, opt.error_user = &bad;
  if (render_options_display(&opt, argv[1], "file", "rgba", 0, NULL)) return 1;
  render_camera cam;
  if (render_camera_init(&cam, &opt)) return 1;
  render_textures *tex = render_textures_create(&opt);
  if (!tex) return 1;
  render_textures_camera(tex, (const double(*)[4])cam.world_to_camera);
  ri_arg ma[7] = {{1, 0, 0, pic, 0, 0, 0}, {1, 0, 0, tx, 0, 0, 0},
                  {1, 0, 0, "periodic", 0, 0, 0}, {1, 0, 0, "periodic", 0, 0, 0},
                  {1, 0, 0, "gaussian", 0, 0, 0}, {1, 2, 0, 0, 0, 0, 0}, {1, 2, 0, 0, 0, 0, 0}};
  ri_call mc;
  memset(&mc, 0, sizeof mc);
  mc.req = GOBO_REQ_MakeTexture, mc.info = &ri_requests[GOBO_REQ_MakeTexture];
  mc.nargs = 7, mc.args = ma, mc.nkeys = 1;
  if (render_make(tex, &mc)) bad++;

  render_shaders *sh = render_shaders_create(argv[2], &opt);
  render_shade_thread *t = sh ? render_shade_thread_create(sh) : NULL;
  if (!t) return 1;
  render_shaders_textures(sh, tex);
  RiBegin("/dev/null");
  RiWorldBegin();
  RtFloat amb = 0.35f, dist = 0.8f;
  RtPoint from = {1, 4, 1}, to = {0, 0, 0};
  RtString map = tx;
  RiLightSource("ambientlight", "intensity", &amb, RI_NULL);
  RiLightSource("distantlight", "intensity", &dist, "from", from, "to", to, RI_NULL);
  RiDeclare("texturename", "uniform string");
  RiSurface("txplane", "texturename", &map, RI_NULL);
  ri_state *st = ri_state_current();
  render_material *m = render_material_get(sh, st, &cam);
  render_frame *f = render_frame_create(&opt);
  surf s;
  if (!m || !f || floor_grid(&s)) return 1;
  if (render_material_shade(m, t, &s.g)) bad++;
  render_grid g;
  float *aos = malloc(sizeof(float) * 9 * (size_t)s.g.n);
  if (!aos) return 1;
  to_hider(&s.g, aos, &g);
  render_frame_add_grid(f, &g);
  free(aos);
  free(s.buf);
  ri_state_unref(st);
  RiWorldEnd();
  RiEnd();
  if (render_frame_finish(f)) bad++;
  render_frame_destroy(f);
  render_shade_thread_destroy(t);
  render_shaders_destroy(sh);
  render_textures_destroy(tex);
  render_options_finish(&opt);
  return bad ? 1 : 0;
}

int main(int argc, char **argv)
{
  if (argc != 5 || (strcmp(argv[1], "shadow") && strcmp(argv[1], "plane"))) {
    fprintf(stderr, "usage: texture_scene shadow|plane OUT.tif DIR DISPLAY_DIR\n");
    return 2;
  }
  return !strcmp(argv[1], "shadow") ? shadow_scene(argv + 1) : plane_scene(argv + 1);
}
