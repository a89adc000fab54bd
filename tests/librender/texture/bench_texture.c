/* bench_texture.c — lookups per second through texture.h, batched as the VM asks (grids
 * of 16 x 16 points), with their error against the exact answer:
 *   texture: a 512^2 checker of 64-texel squares, each point's footprint a quarter texel
 *            inside one square: exact value 0 or 1;
 *   environment: a lat-long map whose red channel is s: exact s = 1/2 + atan2(y,x)/2pi;
 *   shadow: a half-plane occluder, a blur region straddling its edge: exact fraction
 *           hidden = the region's share left of the edge.
 * bench_texture [--small]: --small runs a few grids only (the test suite's smoke run). */
#include "texture.h"
#include "zfile.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts); /* the machine is shared: CPU time */
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static ri_arg S(const char *s) { ri_arg a = {1, 0, 0, (RtString)s, 0, 0, 0}; return a; }
static ri_arg F(float f) { ri_arg a = {1, f, 0, 0, 0, 0, 0}; return a; }

static int make(render_textures *t, ri_req req, const ri_arg *a, int nargs)
{
  ri_call c;
  memset(&c, 0, sizeof c);
  c.req = req, c.info = &ri_requests[req], c.nargs = nargs, c.args = a, c.nkeys = 1;
  return render_make(t, &c);
}

static void write_ppm(const char *path, int w, int h, const unsigned char *rgb)
{
  FILE *f = fopen(path, "wb");
  if (!f) exit(1);
  fprintf(f, "P6\n%d %d\n255\n", w, h);
  fwrite(rgb, 3, (size_t)w * h, f);
  fclose(f);
}

enum { G = 256 }; /* points per grid */

int main(int argc, char **argv)
{
  int small = argc > 1 && !strcmp(argv[1], "--small");
  int grids = small ? 20 : 4000;
  char dir[] = "/tmp/gobo-bench-texXXXXXX";
  if (!mkdtemp(dir)) return 1;
  char pic[256], tex[256], envpic[256], env[256], zf[256];
  snprintf(pic, sizeof pic, "%s/checker.ppm", dir);
  snprintf(tex, sizeof tex, "%s/checker.tex", dir);
  snprintf(envpic, sizeof envpic, "%s/env.ppm", dir);
  snprintf(env, sizeof env, "%s/env.tex", dir);
  snprintf(zf, sizeof zf, "%s/half.z", dir);

  enum { N = 512 };
  unsigned char *rgb = malloc(3 * N * N);
  for (int j = 0; j < N; j++)
    for (int i = 0; i < N; i++)
      for (int c = 0; c < 3; c++)
        rgb[3 * (j * N + i) + c] = ((i / 64 + j / 64) % 2) ? 0 : 255;
  write_ppm(pic, N, N, rgb);
  for (int j = 0; j < N / 2; j++)
    for (int i = 0; i < N; i++) {
      rgb[3 * (j * N + i) + 0] = (unsigned char)lrint((i + 0.5) / N * 255);
      rgb[3 * (j * N + i) + 1] = rgb[3 * (j * N + i) + 2] = 0;
    }
  write_ppm(envpic, N, N / 2, rgb);
  free(rgb);
  /* zfile: NP = Nl = identity, occluder at depth 1 for x < 0 */
  {
    FILE *f = fopen(zf, "wb");
    uint32_t magic = GOBO_ZFILE_MAGIC;
    int16_t wh[2] = {N, N};
    float id[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    fwrite(&magic, 4, 1, f);
    fwrite(wh, 2, 2, f);
    fwrite(id, 4, 16, f);
    fwrite(id, 4, 16, f);
    for (int j = 0; j < N; j++)
      for (int i = 0; i < N; i++) {
        float z = i < N / 2 ? 1.0f : 1e38f;
        fwrite(&z, 4, 1, f);
      }
    fclose(f);
  }
  render_options opt;
  render_options_init(&opt);
  render_textures *t = render_textures_create(&opt);
  ri_arg mt[7] = {S(pic), S(tex), S("periodic"), S("periodic"), S("gaussian"), F(2), F(2)};
  ri_arg ml[5] = {S(envpic), S(env), S("gaussian"), F(2), F(2)};
  ri_arg ms[2] = {S(zf), S(zf)};
  if (make(t, GOBO_REQ_MakeTexture, mt, 7) || make(t, GOBO_REQ_MakeLatLongEnvironment, ml, 5) ||
      make(t, GOBO_REQ_MakeShadow, ms, 2))
    return 1;

  static float st[8][G], out[3 * G], P[3 * G], D[3 * G];
  unsigned char mask[G];
  memset(mask, 1, sizeof mask);
  slvm_texopts o;
  memset(&o, 0, sizeof o);
  o.swidth = o.twidth = 1, o.samples = 16, o.filter = "";
  unsigned seed = 1;
#define RND() ((seed = seed * 1664525u + 1013904223u) >> 8) * (1.0 / 16777216.0)

  /* texture */
  const float *stp[8];
  for (int k = 0; k < 8; k++) stp[k] = st[k];
  double tt = 0, err2 = 0;
  long npts = 0;
  for (int g = 0; g < grids; g++) {
    double exact[G];
    for (int i = 0; i < G; i++) {
      /* a texel centre at least 4 texels inside a square, a quarter-texel footprint */
      int sq = (int)(RND() * 64), x = sq % 8 * 64 + 4 + (int)(RND() * 56),
          y = sq / 8 * 64 + 4 + (int)(RND() * 56);
      float s = (x + 0.5f) / N, u = (y + 0.5f) / N, d = 0.25f / N;
      float c[8] = {s, u, s + d, u, s + d, u + d, s, u + d};
      for (int k = 0; k < 8; k++) st[k][i] = c[k];
      exact[i] = ((x / 64 + y / 64) % 2) ? 0 : 1;
    }
    double t0 = now();
    render_texture_lookup(t, tex, 3, &o, G, mask, stp, out);
    tt += now() - t0;
    for (int i = 0; i < G; i++) err2 += (out[i] - exact[i]) * (out[i] - exact[i]);
    npts += G;
  }
  printf("texture      %8.0f ns/lookup (color, 16x16 grids)   rmse %.2g  (%ld lookups)\n",
         1e9 * tt / npts, sqrt(err2 / npts), npts);

  /* environment */
  const float *dirs[4] = {D, D, D, D};
  tt = 0, err2 = 0, npts = 0;
  for (int g = 0; g < grids; g++) {
    double exact[G];
    for (int i = 0; i < G; i++) {
      /* away from the seam at s = 0/1 and the poles */
      double phi = (RND() * 0.9 - 0.45) * 2 * RENDER_PI, th = (0.2 + 0.6 * RND()) * RENDER_PI;
      D[i] = (float)(sin(th) * cos(phi)), D[G + i] = (float)(sin(th) * sin(phi));
      D[2 * G + i] = (float)cos(th);
      exact[i] = 0.5 + atan2(D[G + i], D[i]) / (2 * RENDER_PI);
    }
    double t0 = now();
    render_environment_lookup(t, env, 3, &o, G, mask, dirs, out);
    tt += now() - t0;
    for (int i = 0; i < G; i++) err2 += (out[i] - exact[i]) * (out[i] - exact[i]);
    npts += G;
  }
  printf("environment  %8.0f ns/lookup (color)                rmse %.2g  (8-bit map: 1/255 = %.1g)\n",
         1e9 * tt / npts, sqrt(err2 / npts), 1 / 255.0);

  /* shadow: blur 0.02 (about 10 texels) around points within 0.01 of the edge */
  const float *Pp[4] = {P, P, P, P};
  o.sblur = o.tblur = 0.02f;
  for (int pass = 0; pass < 2; pass++) {
    o.samples = pass ? 64 : 16;
    tt = 0, err2 = 0, npts = 0;
    for (int g = 0; g < grids; g++) {
      double exact[G];
      for (int i = 0; i < G; i++) {
        double x = (RND() - 0.5) * 0.02, y = RND() - 0.5;
        P[i] = (float)x, P[G + i] = (float)y, P[2 * G + i] = 2;
        /* the region is 0.02 of the map wide (0.04 in screen units) around x */
        double lo = x - 0.02, hi = x + 0.02, f = (0 - lo) / (hi - lo);
        exact[i] = f < 0 ? 0 : f > 1 ? 1 : f;
      }
      double t0 = now();
      render_shadow_lookup(t, zf, &o, G, mask, Pp, out);
      tt += now() - t0;
      for (int i = 0; i < G; i++) err2 += (out[i] - exact[i]) * (out[i] - exact[i]);
      npts += G;
    }
    printf("shadow %2.0f    %8.0f ns/lookup (PCF, %2.0f samples)      rmse %.2g  (against the exact "
           "hidden share)\n", o.samples, 1e9 * tt / npts, o.samples, sqrt(err2 / npts));
  }
  render_textures_destroy(t);
  unlink(pic), unlink(tex), unlink(envpic), unlink(env), unlink(zf);
  rmdir(dir);
  return 0;
}
