/* bench_poly.c — geom-poly's speed, with its error: polygon triangulation (CGAL and the ear
 * clipping fallback: microseconds a polygon, area error against the exact shoelace area),
 * a 320,000-quad PointsPolygons torus and a Blobby through libri's front end into the
 * recording pipeline (fake_build.c).  `--small` runs tiny sizes (the test suite's smoke run).
 */
#include "fake_build.h"
#include "geom_poly.h"

#include <ri.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define PI 3.14159265358979323846

static double now(void)
{
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + t.tv_nsec * 1e-9;
}

/* A star of n corners (n even), radii 1 and 0.4. */
static void star(int n, float *P)
{
  for (int i = 0; i < n; i++) {
    double a = 2 * PI * i / n, r = i % 2 ? 0.4 : 1;
    P[3 * i] = (float)(r * cos(a)), P[3 * i + 1] = (float)(r * sin(a)), P[3 * i + 2] = 0;
  }
}

static void triangulation(int small)
{
  static const int sizes[3] = {10, 100, 1000};
  for (int s = 0; s < (small ? 1 : 3); s++) {
    int n = sizes[s];
    float *P = malloc(sizeof *P * 3 * (size_t)n);
    int *cells = malloc(sizeof *cells * 4 * (size_t)RENDER_POLY_CELLS(n));
    if (!P || !cells) exit(1);
    star(n, P);
    double want = 0;
    for (int i = 0; i < n; i++) {
      int j = (i + 1) % n;
      want += ((double)P[3 * i] * P[3 * j + 1] - (double)P[3 * j] * P[3 * i + 1]) / 2;
    }
    for (int mode = 0; mode < 2; mode++) {
      if (mode == RENDER_TRI_AUTO && !render_poly_have_cgal()) continue;
      int reps = small ? 10 : n <= 10 ? 20000 : n <= 100 ? 2000 : 20, nc = 0;
      unsigned fl;
      double t0 = now();
      for (int r = 0; r < reps; r++) nc = render_poly_cells(n, P, 1, &n, mode, cells, &fl);
      double t = (now() - t0) / reps, sum = 0;
      for (int q = 0; q < nc; q++) { /* half the cross product of the diagonals */
        const float *a = P + 3 * cells[4 * q], *b = P + 3 * cells[4 * q + 1],
                    *c = P + 3 * cells[4 * q + 2], *d = P + 3 * cells[4 * q + 3];
        sum += ((double)(d[0] - a[0]) * (c[1] - b[1]) - (double)(d[1] - a[1]) * (c[0] - b[0])) / 2;
      }
      printf("star %5d corners  %-12s %5d cells  %9.1f us  area error %.1e\n", n,
             mode == RENDER_TRI_AUTO ? "CGAL" : "ear clipping", nc, t * 1e6,
             fabs(sum - want) / want);
    }
    free(P), free(cells);
  }
}

static void torus(int small)
{
  int nu = small ? 40 : 800, nv = small ? 20 : 400, n = nu * nv;
  RtPoint *P = malloc(sizeof *P * (size_t)n);
  RtInt *nverts = malloc(sizeof *nverts * (size_t)n), *vi = malloc(sizeof *vi * 4 * (size_t)n);
  if (!P || !nverts || !vi) exit(1);
  for (int j = 0; j < nv; j++)
    for (int i = 0; i < nu; i++) {
      double u = 2 * PI * i / nu, v = 2 * PI * j / nv;
      RtFloat *p = P[j * nu + i];
      p[0] = (RtFloat)((1 + 0.35 * cos(v)) * cos(u));
      p[1] = (RtFloat)((1 + 0.35 * cos(v)) * sin(u));
      p[2] = (RtFloat)(0.35 * sin(v) + 5);
      int f = j * nu + i, i1 = (i + 1) % nu, j1 = (j + 1) % nv;
      nverts[f] = 4;
      vi[4 * f] = f, vi[4 * f + 1] = j * nu + i1, vi[4 * f + 2] = j1 * nu + i1;
      vi[4 * f + 3] = j1 * nu + i;
    }
  fake_begin(640, 480, 40);
  double t0 = now();
  RiPointsPolygons(n, nverts, vi, "P", P, RI_NULL);
  double t = now() - t0;
  /* the pieces' area against the torus's, 4 pi^2 R r (the quads are inscribed) */
  double area = 0;
  for (int i = 0; i < fake.npieces; i++) {
    float a[3], b[3], c[3], d[3];
    fake_eval(i, 0, 0, a), fake_eval(i, 1, 0, b), fake_eval(i, 1, 1, c), fake_eval(i, 0, 1, d);
    double x[3], y[3];
    for (int k = 0; k < 3; k++) x[k] = c[k] - a[k], y[k] = d[k] - b[k];
    double cx = x[1] * y[2] - x[2] * y[1], cy = x[2] * y[0] - x[0] * y[2],
           cz = x[0] * y[1] - x[1] * y[0];
    area += sqrt(cx * cx + cy * cy + cz * cz) / 2;
  }
  double want = 4 * PI * PI * 0.35;
  printf("PointsPolygons torus %d quads: %d pieces, %.3f s (front end + build), "
         "area error %.1e\n", n, fake.npieces, t, fabs(area - want) / want);
  fake_end();
  free(P), free(nverts), free(vi);
}

static void blobby(int small)
{
  int nb = small ? 4 : 64;
  RtInt *code = malloc(sizeof *code * (size_t)(2 * nb + 2 + nb));
  RtFloat *f = malloc(sizeof *f * 16 * (size_t)nb);
  if (!code || !f) exit(1);
  int nc = 0;
  for (int i = 0; i < nb; i++) {
    code[nc++] = 1001, code[nc++] = 16 * i;
    float *m = f + 16 * i;
    memset(m, 0, sizeof *m * 16);
    m[0] = m[5] = m[10] = 0.3f, m[15] = 1;
    double a = 2 * PI * i / nb;
    m[12] = (float)cos(a), m[13] = (float)sin(a), m[14] = (float)(0.2 * sin(5 * a));
  }
  code[nc++] = 0, code[nc++] = nb;
  for (int i = 0; i < nb; i++) code[nc++] = i;
  fake_begin(640, 480, 40);
  RiTranslate(0, 0, 4);
  double t0 = now();
  RiBlobbyV(nb, nc, code, 16 * nb, f, 0, NULL, 0, NULL, NULL);
  double t = now() - t0;
  int samples = 0;
  t0 = now();
  for (int i = 0; i < fake.npieces; i++)
    for (int k = 0; k < 4; k++, samples++) {
      float P[3];
      fake_eval(i, (k & 1) * 0.8f + 0.1f, (k >> 1) * 0.8f + 0.1f, P);
    }
  double te = now() - t0;
  printf("Blobby %d ellipsoids: %d triangles, build %.3f s, eval %.2f us a point\n", nb,
         fake.npieces, t, samples ? te / samples * 1e6 : 0);
  fake_end();
  free(code), free(f);
}

int main(int argc, char **argv)
{
  int small = argc > 1 && !strcmp(argv[1], "--small");
  RiErrorHandler(RiErrorIgnore);
  triangulation(small);
  torus(small);
  blobby(small);
  return 0;
}
