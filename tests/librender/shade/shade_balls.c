/* shade_balls.c — the standard shaders on shader balls, through the material API alone
 * (no dicing, no hider): a golden image of shading that the pipeline's changes cannot move.
 *
 *   shade_balls OUT.ppm TEXTURE_DIR
 *
 * Each 64 x 64 tile is one grid: pixel (i, j) is the point of a unit sphere centred at
 * (0, 0, 3) in camera space seen along +z at x = (i + 0.5) / 32 - 1, y = 1 - (j + 0.5) / 32
 * (world space is camera space).  The same four lights (ambient, distant, point, spot)
 * light every ball; tiles: constant, matte, plastic, metal, shinymetal (environment map),
 * paintedplastic (texture), matte in fog, matte with depthcue, plastic with bumpy
 * displacement (the texture as bump map).  The "background" imager fills what no ball
 * covers.  The image is 8-bit PPM, values clamped, no gamma.
 */
#include "shade.h"

#include <ri.h>
#include <slvm/slvm.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef SHADE_TEST_DIR
#error "SHADE_TEST_DIR must name the folder of the compiled test shaders"
#endif

#define TILE 64
#define COLS 3
#define ROWS 3

static void lights(void)
{
  RtFloat amb = 0.1f, dist = 0.6f, pt = 3, spot = 5, cone = 0.35f;
  RtPoint dfrom = {2, 2, -1}, dto = {0, 0, 3}, pfrom = {-2, 1, 1}, sfrom = {0, 3, 2};
  RtColor warm = {1, 0.85f, 0.7f};
  RiLightSource("ambientlight", "intensity", &amb, RI_NULL);
  RiLightSource("distantlight", "intensity", &dist, "from", dfrom, "to", dto, RI_NULL);
  RiLightSource("pointlight", "intensity", &pt, "from", pfrom, "lightcolor", warm, RI_NULL);
  RiLightSource("spotlight", "intensity", &spot, "from", sfrom, "to", dto, "coneangle", &cone,
                RI_NULL);
}

/* One tile's attributes. */
static void tile_setup(int k)
{
  RtString checker = "checker.tif", env = "env.tif";
  RtFloat rough = 0.15f, one = 1, dist = 2.5f, mind = 0.25f, maxd = 0.5f, amp = 0.04f;
  RtColor fogc = {0.2f, 0.3f, 0.6f};
  switch (k) {
  case 0: RiSurface("constant", RI_NULL); break;
  case 1: RiSurface("matte", RI_NULL); break;
  case 2: RiSurface("plastic", "roughness", &rough, RI_NULL); break;
  case 3: RiSurface("metal", "roughness", &rough, RI_NULL); break;
  case 4: RiSurface("shinymetal", "texturename", &env, "Kr", &one, RI_NULL); break;
  case 5: RiSurface("paintedplastic", "texturename", &checker, RI_NULL); break;
  case 6:
    RiAtmosphere("fog", "distance", &dist, "background", fogc, RI_NULL);
    RiSurface("matte", RI_NULL);
    break;
  case 7:
    RiAtmosphere("depthcue", "mindistance", &mind, "maxdistance", &maxd, "background", fogc,
                 RI_NULL);
    RiSurface("matte", RI_NULL);
    break;
  case 8:
    RiDisplacement("bumpy", "texturename", &checker, "amplitude", &amp, RI_NULL);
    RiSurface("plastic", "roughness", &rough, RI_NULL);
    break;
  }
}

/* The ball's grid: every global the standard shaders read. */
typedef struct ball {
  render_shade_grid g;
  float *buf, E[3];
  unsigned char *in;
} ball;

static int ball_init(ball *b)
{
  int n = TILE * TILE;
  memset(b, 0, sizeof *b);
  b->buf = calloc((size_t)n * 16 * 3, sizeof(float));
  b->in = calloc((size_t)n, 1);
  if (!b->buf || !b->in) return -1;
  render_shade_grid *g = &b->g;
  g->nu = g->nv = TILE, g->n = n;
  float **f[] = {&g->P, &g->N, &g->Ng, &g->I, &g->dPdu, &g->dPdv, &g->u, &g->v, &g->du,
                 &g->dv, &g->s, &g->t, &g->Cs, &g->Os, &g->Ci, &g->Oi};
  for (int k = 0; k < 16; k++) *f[k] = b->buf + (size_t)3 * n * k;
  g->E = b->E;
  g->sides = 1;
  for (int j = 0; j < TILE; j++)
    for (int i = 0; i < TILE; i++) {
      int k = j * TILE + i;
      double x = (i + 0.5) / (TILE / 2) - 1, y = 1 - (j + 0.5) / (TILE / 2), r2 = x * x + y * y;
      b->in[k] = r2 < 1;
      if (r2 > 0.998) { /* outside: on the silhouette (shaded, then not shown) */
        double s = sqrt(0.998 / r2);
        x *= s, y *= s, r2 = 0.998;
      }
      double h = sqrt(1 - r2), hc = h > 0.05 ? h : 0.05;
      double P[3] = {x, y, 3 - h}, N[3] = {x, y, -h};
      /* x = 2u - 1, y = 1 - 2v on the front of the sphere */
      double dPdu[3] = {2, 0, 2 * x / hc}, dPdv[3] = {0, -2, -2 * y / hc};
      double c[3] = {dPdu[1] * dPdv[2] - dPdu[2] * dPdv[1], dPdu[2] * dPdv[0] - dPdu[0] * dPdv[2],
                     dPdu[0] * dPdv[1] - dPdu[1] * dPdv[0]};
      double cl = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
      float cs[3] = {0.8f, 0.5f, 0.3f};
      for (int q = 0; q < 3; q++) {
        g->P[q * n + k] = (float)P[q];
        g->I[q * n + k] = (float)P[q];
        g->N[q * n + k] = (float)N[q];
        g->Ng[q * n + k] = (float)(N[q] * cl); /* facing the eye, |dPdu x dPdv| long */
        g->dPdu[q * n + k] = (float)dPdu[q];
        g->dPdv[q * n + k] = (float)dPdv[q];
        g->Cs[q * n + k] = cs[q];
        g->Os[q * n + k] = 1;
      }
      g->u[k] = g->s[k] = (float)i / (TILE - 1);
      g->v[k] = g->t[k] = (float)j / (TILE - 1);
      g->du[k] = g->dv[k] = 1.0f / (TILE - 1);
    }
  return 0;
}

static void on_msg(void *user, int severity, const char *message)
{
  int *bad = user;
  fprintf(stderr, "shade_balls: %s\n", message);
  if (severity >= RENDER_WARNING) ++*bad;
}

int main(int argc, char **argv)
{
  if (argc != 3) {
    fprintf(stderr, "usage: shade_balls OUT.ppm TEXTURE_DIR\n");
    return 2;
  }
  int bad = 0, W = COLS * TILE, H = ROWS * TILE;
  render_options opt;
  render_options_init(&opt);
  opt.xres = W, opt.yres = H;
  opt.near_clip = 1, opt.far_clip = 5; /* depthcue's depth(): (z - 1) / 4 */
  opt.error = on_msg;
  opt.error_user = &bad;
  render_camera cam;
  if (render_camera_init(&cam, &opt)) return 1;
  render_shaders *s = render_shaders_create(SHADE_TEST_DIR, &opt);
  render_textures *tex = render_textures_create(&opt);
  render_shade_thread *t = render_shade_thread_create(s);
  float *px = calloc((size_t)W * H * 4, sizeof(float));
  if (!s || !tex || !t || !px) return 1;
  render_textures_searchpath(tex, argv[2]);
  render_textures_camera(tex, (const double(*)[4])cam.world_to_camera);
  render_shaders_textures(s, tex);
  RiBegin("/dev/null");
  RiWorldBegin();
  lights();
  for (int k = 0; k < COLS * ROWS; k++) {
    ball b;
    if (ball_init(&b)) return 1;
    RiAttributeBegin();
    tile_setup(k);
    ri_state *st = ri_state_current();
    render_material *m = render_material_get(s, st, &cam);
    if (!m || (render_material_displaces(m) && render_material_displace(m, t, &b.g)) ||
        render_material_shade(m, t, &b.g))
      bad++;
    ri_state_unref(st);
    RiAttributeEnd();
    int n = b.g.n, x0 = (k % COLS) * TILE, y0 = (k / COLS) * TILE;
    for (int j = 0; j < TILE; j++)
      for (int i = 0; i < TILE; i++) {
        int q = j * TILE + i;
        float *o = px + 4 * ((size_t)(y0 + j) * W + x0 + i);
        if (!b.in[q]) continue;
        for (int c = 0; c < 3; c++) o[c] = b.g.Ci[c * n + q];
        o[3] = 1;
      }
    free(b.buf);
    free(b.in);
  }
  RiWorldEnd();
  RiEnd();
  RtColor bg = {0.1f, 0.1f, 0.15f};
  ri_param p;
  memset(&p, 0, sizeof p);
  p.name = p.token = "background";
  p.decl.cls = GOBO_CLASS_UNIFORM, p.decl.type = GOBO_TYPE_COLOR, p.decl.arraylen = 1;
  p.nvalues = 3;
  p.value = bg;
  if (render_shaders_imager(s, "background", 1, &p) ||
      render_shaders_imager_run(s, 0, 0, W, H, 4, px))
    bad++;
  FILE *f = fopen(argv[1], "wb");
  if (!f) return 1;
  fprintf(f, "P6\n%d %d\n255\n", W, H);
  for (int k = 0; k < W * H; k++)
    for (int c = 0; c < 3; c++) {
      float v = px[4 * k + c];
      fputc((int)lrintf(255 * (v < 0 ? 0 : v > 1 ? 1 : v)), f);
    }
  fclose(f);
  free(px);
  render_shade_thread_destroy(t);
  render_shaders_destroy(s);
  render_textures_destroy(tex);
  render_options_finish(&opt);
  return bad ? 1 : 0;
}
