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
/* Shades s with m (NULL: a depth pass, opaque and unshaded), gives it to the hider (which
   wants xyz per point where the shading grid has SoA) and frees it; the failures, counted. */
static int add_surf(render_frame *f, render_material *m, render_shade_thread *t, surf *s)
{
  render_shade_grid *sg = &s->g;
  int n = sg->n, bad = 0;
  if (!m)
    for (int i = 0; i < 3 * n; i++) sg->Oi[i] = 1;
  else if (render_material_shade(m, t, sg))
    bad++;
  float *aos = malloc(sizeof(float) * 9 * (size_t)n);
  if (aos) {
    const float *src[3] = {sg->P, sg->Ci, sg->Oi};
    for (int a = 0; a < 3; a++)
      for (int i = 0; i < n; i++)
        for (int q = 0; q < 3; q++) aos[(size_t)a * 3 * n + 3 * i + q] = src[a][q * n + i];
    render_grid g;
    memset(&g, 0, sizeof g);
    g.nu = sg->nu, g.nv = sg->nv;
    g.P = aos, g.Ci = aos + 3 * n, g.Oi = aos + 6 * n;
    g.smooth = 1;
    if (render_frame_add_grid(f, &g)) bad++;
  } else {
    bad++;
  }
  free(aos);
  free(s->buf);
  return bad;
}

static void on_msg(void *user, int severity, const char *message)
{
  int *bad = user;
  fprintf(stderr, "texture_scene: %s\n", message);
  if (severity >= RENDER_WARNING) ++*bad;
}

/* A frame's options: size, perspective fov, PixelSamples ss, a camera that only translates
   (world -> camera p + move), one display; messages count into *bad. */
static void frame_options(render_options *o, int w, int h, float fov, int ss,
                          const double move[3], int *bad)
{
  render_options_init(o);
  o->xres = w, o->yres = h;
  o->projection = RENDER_PROJ_PERSPECTIVE;
  o->fov = fov;
  o->near_clip = 0.1f, o->far_clip = 1000;
  o->xsamples = o->ysamples = (float)ss;
  o->error = on_msg, o->error_user = bad;
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 4; j++) o->world_to_camera[i][j] = i == j;
  for (int q = 0; q < 3; q++) o->world_to_camera[3][q] = (float)move[q];
}

/* A Make* request with positional arguments a. */
static int make(render_textures *tex, ri_req req, const ri_arg *a, int nargs)
{
  ri_call c;
  memset(&c, 0, sizeof c);
  c.req = req, c.info = &ri_requests[req], c.nargs = nargs, c.args = a, c.nkeys = 1;
  return render_make(tex, &c);
}

static ri_arg S(const char *s) { ri_arg a = {1, 0, 0, (RtString)s, 0, 0, 0}; return a; }
static ri_arg F(float f) { ri_arg a = {1, f, 0, 0, 0, 0, 0}; return a; }

/* The shading of a beauty pass: textures, shaders, one thread, and libri's state with the
   camera's move before WorldBegin (so "shader" and "world" spaces are right). */
typedef struct shading {
  render_camera cam;
  render_textures *tex;
  render_shaders *sh;
  render_shade_thread *t;
} shading;

static int shading_begin(shading *sd, const render_options *o, const char *dir,
                         const double move[3])
{
  memset(sd, 0, sizeof *sd);
  if (render_camera_init(&sd->cam, o) || !(sd->tex = render_textures_create(o)) ||
      !(sd->sh = render_shaders_create(dir, o)) || !(sd->t = render_shade_thread_create(sd->sh)))
    return -1;
  render_textures_camera(sd->tex, (const double(*)[4])sd->cam.world_to_camera);
  render_shaders_textures(sd->sh, sd->tex);
  RiBegin("/dev/null");
  RiTranslate((RtFloat)move[0], (RtFloat)move[1], (RtFloat)move[2]);
  RiWorldBegin();
  return 0;
}

/* The material of what was declared since shading_begin (NULL on failure). */
static render_material *shading_material(shading *sd)
{
  ri_state *st = ri_state_current();
  render_material *m = render_material_get(sd->sh, st, &sd->cam);
  ri_state_unref(st);
  return m;
}

static void shading_end(shading *sd)
{
  RiWorldEnd();
  RiEnd();
  render_shade_thread_destroy(sd->t);
  render_shaders_destroy(sd->sh);
  render_textures_destroy(sd->tex);
}

/* Renders the grids made by mk(k) for k < count with material m into a frame of o. */
static int render_grids(const render_options *o, render_material *m, render_shade_thread *t,
                        int count, int (*mk)(surf *, int, const double *), const double *move)
{
  render_frame *f = render_frame_create(o);
  if (!f) return 1;
  int bad = 0;
  for (int k = 0; k < count; k++) {
    surf s;
    if (mk(&s, k, move)) {
      bad++;
      break;
    }
    bad += add_surf(f, m, t, &s);
  }
  if (render_frame_finish(f)) bad++;
  render_frame_destroy(f);
  return bad;
}

static int shadow_scene(char **argv)
{
  int bad = 0;
  char zpath[4096], shd[4096];
  snprintf(zpath, sizeof zpath, "%s/spot.z", argv[2]);
  snprintf(shd, sizeof shd, "%s/spot.shd", argv[2]);
  const double light_cam[3] = {0, 0, 5}, eye_cam[3] = {-0.8, -0.6, 6};

  /* the depth pass: the light's view, 128 x 128, fov 60, into the zfile plug-in */
  render_options lo;
  frame_options(&lo, 128, 128, 60, 2, light_cam, &bad);
  lo.display_path = render_strdup(argv[3]);
  if (render_options_display(&lo, zpath, "zfile", "z", 0, NULL)) return 1;
  bad += render_grids(&lo, NULL, NULL, 3, build, light_cam);
  render_options_finish(&lo);

  /* MakeShadow, then the beauty pass lit by shadowspot */
  render_options opt;
  frame_options(&opt, 320, 240, 55, 3, eye_cam, &bad);
  if (render_options_display(&opt, argv[1], "file", "rgba", 0, NULL)) return 1;
  shading sd;
  if (shading_begin(&sd, &opt, argv[2], eye_cam)) return 1;
  ri_arg ma[2] = {S(zpath), S(shd)};
  if (make(sd.tex, GOBO_REQ_MakeShadow, ma, 2)) bad++;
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
  render_material *m = shading_material(&sd);
  bad += m ? render_grids(&opt, m, sd.t, 3, build, eye_cam) : 1;
  shading_end(&sd);
  render_options_finish(&opt);
  return bad ? 1 : 0;
}

/* The floor y = -1 from z = 1 to 200, its grid spread as the view spreads it (x within
   the frustum, z geometric) so micropolygons are about the same size on screen. */
static int floor_grid(surf *s, int which, const double *move)
{
  (void)which, (void)move;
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

  static const double eye[3] = {0, 0, 0};
  render_options opt;
  frame_options(&opt, 320, 240, 50, 3, eye, &bad);
  /* the window shifted down: the horizon a quarter from the top */
  opt.screen_set = 1;
  opt.screen[0] = -4.0f / 3, opt.screen[1] = 4.0f / 3, opt.screen[2] = -1.5f, opt.screen[3] = 0.5f;
  if (render_options_display(&opt, argv[1], "file", "rgba", 0, NULL)) return 1;
  shading sd;
  if (shading_begin(&sd, &opt, argv[2], eye)) return 1;
  ri_arg ma[7] = {S(pic), S(tx), S("periodic"), S("periodic"), S("gaussian"), F(2), F(2)};
  if (make(sd.tex, GOBO_REQ_MakeTexture, ma, 7)) bad++;
  RtFloat amb = 0.35f, dist = 0.8f;
  RtPoint from = {1, 4, 1}, to = {0, 0, 0};
  RtString map = tx;
  RiLightSource("ambientlight", "intensity", &amb, RI_NULL);
  RiLightSource("distantlight", "intensity", &dist, "from", from, "to", to, RI_NULL);
  RiDeclare("texturename", "uniform string");
  RiSurface("txplane", "texturename", &map, RI_NULL);
  render_material *m = shading_material(&sd);
  bad += m ? render_grids(&opt, m, sd.t, 1, floor_grid, eye) : 1;
  shading_end(&sd);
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
