/* Patch, PatchMesh, NuPatch and Geometry "teapot" builders against direct evaluations of the
 * spec's formulas (RI Spec §5.5: p(u, v) = U B_u G B_v^T V^T, u fastest in the data), de Boor
 * for NURBS, and bad input through libri's front end. */
#include "testutil.h"
#include "fake_build.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

static unsigned rng = 12345u;
static float frand(void)
{
  rng = rng * 1664525u + 1013904223u;
  return (float)((rng >> 8) & 0xffff) / 65535.0f * 2 - 1;
}

/* "x y z x y z ..." of n random points, with a seed of its own */
static char *random_points(int n, int ncomp, float *keep)
{
  char *s = malloc((size_t)n * ncomp * 16 + 16);
  size_t len = 0;
  for (int i = 0; i < n * ncomp; i++) {
    float v = frand() * 2;
    if (ncomp == 4 && i % 4 == 3)
      v = 0.5f + fabsf(v); /* positive weights */
    keep[i] = v;
    len += (size_t)sprintf(s + len, "%.6g ", (double)v);
  }
  return s;
}

static const float bases[5][16] = {
  {-1, 3, -3, 1, 3, -6, 3, 0, -3, 3, 0, 0, 1, 0, 0, 0},
  {-1 / 6.f, 3 / 6.f, -3 / 6.f, 1 / 6.f, 3 / 6.f, -6 / 6.f, 3 / 6.f, 0, -3 / 6.f, 0,
   3 / 6.f, 0, 1 / 6.f, 4 / 6.f, 1 / 6.f, 0},
  {-0.5f, 1.5f, -1.5f, 0.5f, 1, -2.5f, 2, -0.5f, -0.5f, 0, 0.5f, 0, 0, 1, 0, 0},
  {2, 1, -2, 1, -3, -2, 3, -1, 0, 1, 0, 0, 1, 0, 0, 0},
  {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1},
};
static const char *basis_names[5] = {"bezier", "b-spline", "catmull-rom", "hermite", "power"};
static const int basis_steps[5] = {3, 1, 1, 2, 4};

/* The spec's formula for subpatch (pi, pj) of a mesh of nu x nv points (u fastest). */
static void spec_eval(const float *bu, int us, const float *bv, int vs, const float *G, int nu,
                      int nv, int uper, int vper, int pi, int pj, double u, double v,
                      double out[3])
{
  double U[4] = {u * u * u, u * u, u, 1}, V[4] = {v * v * v, v * v, v, 1};
  double wu[4], wv[4];
  for (int i = 0; i < 4; i++) {
    wu[i] = wv[i] = 0;
    for (int k = 0; k < 4; k++)
      wu[i] += U[k] * bu[k * 4 + i], wv[i] += V[k] * bv[k * 4 + i];
  }
  out[0] = out[1] = out[2] = 0;
  for (int j = 0; j < 4; j++)
    for (int i = 0; i < 4; i++) {
      int gi = pi * us + i, gj = pj * vs + j;
      if (uper) gi %= nu;
      if (vper) gj %= nv;
      const float *g = G + 3 * (gj * nu + gi);
      for (int k = 0; k < 3; k++)
        out[k] += wu[i] * wv[j] * g[k];
    }
}

static void check_inside(const render_patch *p, float u0, float u1, float v0, float v1)
{
  float b[6];
  assert_int_equal(p->cls->bound(p, u0, u1, v0, v1, b), 0);
  for (int a = 0; a <= 8; a++)
    for (int c = 0; c <= 8; c++) {
      float u = u0 + (u1 - u0) * a / 8, v = v0 + (v1 - v0) * c / 8, P[3];
      p->cls->eval(p, 0, 1, &u, &v, P);
      for (int k = 0; k < 3; k++) {
        assert_true(P[k] >= b[2 * k] && P[k] <= b[2 * k + 1]);
      }
    }
}

/* Every standard basis with its step, and a custom matrix, in a nonperiodic mesh and a mesh
   periodic in u, against the spec's formula; the convex-hull bound holds the samples. */
static void test_bases(void **state)
{
  (void)state;
  for (int bi = 0; bi < 6; bi++)
    for (int per = 0; per < 2; per++) {
      fake_begin();
      const float *B = bi < 5 ? bases[bi] : bases[2];
      int step = bi < 5 ? basis_steps[bi] : 1;
      float custom[16];
      for (int k = 0; k < 16; k++)
        custom[k] = bases[2][k] + 0.1f * frand();
      if (bi == 5)
        B = custom;
      int nu = per ? 4 * step : 4 + 2 * step, nv = 4 + step;
      float G[3 * 256];
      char *pts = random_points(nu * nv, 3, G);
      char rib[8192];
      if (bi < 5)
        snprintf(rib, sizeof rib, "Basis \"%s\" %d \"%s\" %d\n", basis_names[bi], step,
                 basis_names[bi], step);
      else {
        int n = snprintf(rib, sizeof rib, "Basis [");
        for (int k = 0; k < 16; k++)
          n += snprintf(rib + n, sizeof rib - n, "%.9g ", (double)custom[k]);
        n += snprintf(rib + n, sizeof rib - n, "] 1 [");
        for (int k = 0; k < 16; k++)
          n += snprintf(rib + n, sizeof rib - n, "%.9g ", (double)custom[k]);
        snprintf(rib + n, sizeof rib - n, "] 1\n");
      }
      size_t len = strlen(rib);
      snprintf(rib + len, sizeof rib - len,
               "PatchMesh \"bicubic\" %d \"%s\" %d \"nonperiodic\" \"P\" [%s]\n", nu,
               per ? "periodic" : "nonperiodic", nv, pts);
      free(pts);
      fake_rib(rib);
      int npu = per ? nu / step : (nu - 4) / step + 1, npv = (nv - 4) / step + 1;
      assert_int_equal(fake.nri, 0);
      assert_int_equal(fake.npieces, npu * npv);
      for (int q = 0; q < fake.npieces; q++) {
        const render_patch *p = &fake.pieces[q];
        int pi = q % npu, pj = q / npu;
        assert_int_equal(p->face, pj * npu + pi);
        assert_float_equal(p->gu[0], (float)pi / npu, 1e-6);
        assert_float_equal(p->gv[1], (float)(pj + 1) / npv, 1e-6);
        for (int a = 0; a <= 4; a++)
          for (int c = 0; c <= 4; c++) {
            double ref[3];
            float P[3];
            spec_eval(B, step, B, step, G, nu, nv, per, 0, pi, pj, a / 4.0, c / 4.0, ref);
            fake_eval(q, a / 4.0f, c / 4.0f, P);
            for (int k = 0; k < 3; k++)
              assert_float_equal(P[k], ref[k], 1e-4 * (1 + fabs(ref[k])));
          }
        check_inside(p, 0, 1, 0, 1);
        check_inside(p, 0.2f, 0.3f, 0.6f, 0.95f);
      }
      fake_end();
    }
}

/* A bicubic Bezier patch whose control points lie on a plane is that plane. */
static void test_plane(void **state)
{
  (void)state;
  fake_begin();
  char rib[4096];
  int n = snprintf(rib, sizeof rib, "Patch \"bicubic\" \"P\" [");
  for (int j = 0; j < 4; j++)
    for (int i = 0; i < 4; i++) {
      float x = i + 0.3f * frand(), y = j + 0.3f * frand();
      n += snprintf(rib + n, sizeof rib - n, "%.9g %.9g %.9g ", (double)x, (double)y,
                    (double)(0.25f * x - 0.5f * y + 2));
    }
  snprintf(rib + n, sizeof rib - n, "]\n");
  fake_rib(rib);
  assert_int_equal(fake.npieces, 1);
  for (int a = 0; a <= 10; a++)
    for (int c = 0; c <= 10; c++) {
      float P[3];
      fake_eval(0, a / 10.0f, c / 10.0f, P);
      assert_float_equal(P[2], 0.25f * P[0] - 0.5f * P[1] + 2, 1e-5);
    }
  fake_end();
}

/* The B-spline basis sums to 1: equal control points give that point everywhere, and
   moving all of them moves the surface by the same amount. */
static void test_bspline_partition(void **state)
{
  (void)state;
  fake_begin();
  fake_rib("Basis \"b-spline\" 1 \"b-spline\" 1\n"
           "PatchMesh \"bicubic\" 5 \"nonperiodic\" 4 \"nonperiodic\" \"P\" ["
           "1 2 3 1 2 3 1 2 3 1 2 3 1 2 3  1 2 3 1 2 3 1 2 3 1 2 3 1 2 3 "
           "1 2 3 1 2 3 1 2 3 1 2 3 1 2 3  1 2 3 1 2 3 1 2 3 1 2 3 1 2 3]\n");
  assert_int_equal(fake.npieces, 2);
  for (int q = 0; q < 2; q++)
    for (int a = 0; a <= 6; a++) {
      float P[3];
      fake_eval(q, a / 6.0f, 1 - a / 6.0f, P);
      assert_float_equal(P[0], 1, 1e-6);
      assert_float_equal(P[1], 2, 1e-6);
      assert_float_equal(P[2], 3, 1e-6);
    }
  fake_end();
}

/* A mesh periodic in u (b-spline, a ring of 8 x 4 points) closes without a gap: each
   subpatch's u = 1 edge is the next one's u = 0 edge, the last joins the first; the varying
   corners wrap too. */
static void test_periodic(void **state)
{
  (void)state;
  fake_begin();
  char rib[8192];
  int n = snprintf(rib, sizeof rib, "Basis \"b-spline\" 1 \"b-spline\" 1\n"
                                    "PatchMesh \"bicubic\" 8 \"periodic\" 5 \"nonperiodic\" "
                                    "\"P\" [");
  for (int j = 0; j < 5; j++)
    for (int i = 0; i < 8; i++) {
      double a = 2 * PI * i / 8;
      n += snprintf(rib + n, sizeof rib - n, "%g %g %d ", 2 * cos(a), 2 * sin(a), j);
    }
  snprintf(rib + n, sizeof rib - n, "] \"varying float f\" [%s]\n",
           "0 1 2 3 4 5 6 7  0 1 2 3 4 5 6 7  0 1 2 3 4 5 6 7");
  fake_rib(rib);
  assert_int_equal(fake.nri, 0);
  assert_int_equal(fake.npieces, 8 * 2);
  for (int q = 0; q < fake.npieces; q++) {
    int pi = q % 8, pj = q / 8;
    int next = pj * 8 + (pi + 1) % 8;
    for (int c = 0; c <= 8; c++) {
      float A[3], B[3];
      fake_eval(q, 1, c / 8.0f, A);
      fake_eval(next, 0, c / 8.0f, B);
      for (int k = 0; k < 3; k++)
        assert_float_equal(A[k], B[k], 1e-6);
    }
    const render_patch *p = &fake.pieces[q];
    assert_int_equal(p->varying[0], pj * 8 + pi);
    assert_int_equal(p->varying[1], pj * 8 + (pi + 1) % 8);
    assert_int_equal(p->varying[3], (pj + 1) * 8 + (pi + 1) % 8);
  }
  fake_end();
}

/* Bilinear: corners in the spec's order (0,0) (1,0) (0,1) (1,1); a periodic bilinear mesh;
   Pw rational against the formula; vertex variables follow the basis of P. */
static void test_bilinear_rational(void **state)
{
  (void)state;
  fake_begin();
  fake_rib("Patch \"bilinear\" \"P\" [0 0 0  1 0 0  0 1 0  1 1 1] \"vertex float q\" [0 1 2 3]\n");
  assert_int_equal(fake.npieces, 1);
  float P[3], q;
  fake_eval(0, 1, 0, P);
  assert_float_equal(P[0], 1, 1e-7);
  assert_float_equal(P[1], 0, 1e-7);
  fake_eval(0, 0.5f, 0.5f, P);
  assert_float_equal(P[2], 0.25f, 1e-7);
  const render_patch *p = &fake.pieces[0];
  int var = render_geom_find_pv(p->geom, "q");
  assert_true(var >= 0);
  float u = 0.25f, v = 0.75f;
  p->cls->eval_vertex(p, var, 1, &u, &v, &q);
  assert_float_equal(q, 1.75f, 1e-6); /* 0.25 (0.25) + 0.75 (0.75 2 + 0.25 3) */
  fake_reset();

  /* rational bicubic Bezier: p = sum B w P / sum B w */
  float H[64];
  char *pts = random_points(16, 4, H);
  char rib[4096];
  snprintf(rib, sizeof rib, "Patch \"bicubic\" \"Pw\" [%s] \"vertex float q\" [%s]\n", pts,
           "0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15");
  free(pts);
  fake_rib(rib);
  assert_int_equal(fake.npieces, 1);
  p = &fake.pieces[0];
  var = render_geom_find_pv(p->geom, "q");
  for (int a = 0; a <= 4; a++)
    for (int c = 0; c <= 4; c++) {
      double uu = a / 4.0, vv = c / 4.0, bu[4], bv[4];
      for (int i = 0; i < 4; i++) {
        static const double binom[4] = {1, 3, 3, 1};
        bu[i] = binom[i] * pow(uu, i) * pow(1 - uu, 3 - i);
        bv[i] = binom[i] * pow(vv, i) * pow(1 - vv, 3 - i);
      }
      double num[3] = {0, 0, 0}, den = 0, qn = 0;
      for (int j = 0; j < 4; j++)
        for (int i = 0; i < 4; i++) {
          const float *h = H + 4 * (j * 4 + i);
          double w = bu[i] * bv[j];
          for (int k = 0; k < 3; k++)
            num[k] += w * h[k]; /* Pw's x y z are already x w, y w, z w */
          den += w * h[3];
          qn += w * h[3] * (j * 4 + i);
        }
      u = (float)uu, v = (float)vv;
      fake_eval(0, u, v, P);
      for (int k = 0; k < 3; k++)
        assert_float_equal(P[k], num[k] / den, 1e-4);
      p->cls->eval_vertex(p, var, 1, &u, &v, &q);
      assert_float_equal(q, qn / den, 1e-4);
    }
  check_inside(p, 0, 1, 0, 1);
  check_inside(p, 0.5f, 0.6f, 0.1f, 0.2f);
  fake_reset();

  fake_rib("PatchMesh \"bilinear\" 3 \"periodic\" 2 \"nonperiodic\" \"P\" ["
           "0 0 0  1 0 0  0 1 0   0 0 1  1 0 1  0 1 1]\n");
  assert_int_equal(fake.npieces, 3);
  fake_eval(2, 1, 1, P); /* the third subpatch closes on the first column */
  assert_float_equal(P[0], 0, 1e-7);
  assert_float_equal(P[2], 1, 1e-7);
  fake_end();
}

/* A "Pz" height field: x, y on the unit square, z interpolated. */
static void test_pz(void **state)
{
  (void)state;
  fake_begin();
  fake_rib("PatchMesh \"bilinear\" 3 \"nonperiodic\" 2 \"nonperiodic\" \"Pz\" [0 1 2 3 4 5]\n");
  assert_int_equal(fake.npieces, 2);
  float P[3];
  fake_eval(1, 1, 1, P);
  assert_float_equal(P[0], 1, 1e-7);
  assert_float_equal(P[1], 1, 1e-7);
  assert_float_equal(P[2], 5, 1e-7);
  fake_reset();
  fake_rib("PatchMesh \"bilinear\" 3 \"periodic\" 2 \"nonperiodic\" \"Pz\" [0 1 2 3 4 5]\n");
  assert_int_equal(fake.npieces, 0);
  assert_true(fake.nerrors > 0);
  assert_non_null(strstr(fake.msg, "periodic"));
  fake_end();
}

/* The bound narrows with the part asked for (the pipeline's splitting relies on it). */
static void test_bound_narrows(void **state)
{
  (void)state;
  fake_begin();
  float G[48];
  char *pts = random_points(16, 3, G);
  char rib[2048];
  snprintf(rib, sizeof rib, "Patch \"bicubic\" \"P\" [%s]\n", pts);
  free(pts);
  fake_rib(rib);
  const render_patch *p = &fake.pieces[0];
  float whole[6], part[6];
  p->cls->bound(p, 0, 1, 0, 1, whole);
  p->cls->bound(p, 0.4f, 0.45f, 0.4f, 0.45f, part);
  double vw = 1, vp = 1;
  for (int k = 0; k < 3; k++)
    vw *= whole[2 * k + 1] - whole[2 * k], vp *= part[2 * k + 1] - part[2 * k];
  assert_true(vp < vw * 0.01);
  fake_end();
}

/* ---- NuPatch ---- */

/* de Boor: point of a B-spline of order k at t in 1D (ncomp floats, stride apart). */
static void deboor(const float *knot, int n, int k, const double *ctrl, int ncomp, double t,
                   double *out)
{
  int r = k - 1;
  while (r < n - 1 && t >= knot[r + 1])
    r++;
  double d[32][4];
  for (int i = 0; i < k; i++)
    for (int c = 0; c < ncomp; c++)
      d[i][c] = ctrl[(r - k + 1 + i) * ncomp + c];
  for (int l = 1; l < k; l++)
    for (int i = k - 1; i >= l; i--) {
      int gi = r - k + 1 + i;
      double den = knot[gi + k - l] - knot[gi];
      double a = den > 0 ? (t - knot[gi]) / den : 0;
      for (int c = 0; c < ncomp; c++)
        d[i][c] = (1 - a) * d[i - 1][c] + a * d[i][c];
    }
  for (int c = 0; c < ncomp; c++)
    out[c] = d[k - 1][c];
}

/* A NURBS circle of radius 1 (rational quadratic, 9 points, w = 1 and sqrt(2)/2), swept
   linearly along z: every point is at radius 1 within 1e-6. */
static void test_nurbs_circle(void **state)
{
  (void)state;
  fake_begin();
  static const double c[9][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0},
                                 {-1, -1}, {0, -1}, {1, -1}, {1, 0}};
  char rib[4096];
  int n = snprintf(rib, sizeof rib, "NuPatch 9 3 [0 0 0 0.25 0.25 0.5 0.5 0.75 0.75 1 1 1] 0 1 "
                                    "2 2 [0 0 1 1] 0 1 \"Pw\" [");
  for (int j = 0; j < 2; j++)
    for (int i = 0; i < 9; i++) {
      double w = i % 2 ? sqrt(0.5) : 1;
      n += snprintf(rib + n, sizeof rib - n, "%.17g %.17g %.17g %.17g ", c[i][0] * w,
                    c[i][1] * w, j * w, w);
    }
  snprintf(rib + n, sizeof rib - n, "]\n");
  fake_rib(rib);
  assert_int_equal(fake.nri, 0);
  assert_int_equal(fake.npieces, 4); /* four nonempty u spans, one v span */
  for (int q = 0; q < 4; q++) {
    const render_patch *p = &fake.pieces[q];
    assert_float_equal(p->gu[0], 0.25f * q, 1e-7); /* u is the knot value */
    for (int a = 0; a <= 16; a++) {
      float P[3];
      fake_eval(q, a / 16.0f, 0.5f, P);
      assert_float_equal(sqrt((double)P[0] * P[0] + (double)P[1] * P[1]), 1.0, 1e-6);
      assert_float_equal(P[2], 0.5, 1e-6);
    }
    check_inside(p, 0, 1, 0, 1);
  }
  fake_end();
}

/* A nonuniform cubic x quadratic NuPatch against de Boor, with umin/umax clipping: the
   pieces cover the clipped range, u, v are knot values, uniform and varying items count
   the spans (empty ones included). */
static void test_nurbs_deboor(void **state)
{
  (void)state;
  fake_begin();
  enum { NU = 7, UO = 4, NV = 4, VO = 3 };
  static const float uk[NU + UO] = {0, 0, 0, 0, 0.3f, 1, 1, 2, 2, 2, 2};
  static const float vk[NV + VO] = {-1, -1, -1, 0.5f, 3, 3, 3};
  float G[NU * NV * 3];
  char *pts = random_points(NU * NV, 3, G);
  char rib[8192];
  snprintf(rib, sizeof rib,
           "NuPatch %d %d [0 0 0 0 0.3 1 1 2 2 2 2] 0.1 1.5 %d %d [-1 -1 -1 0.5 3 3 3] -1 3 "
           "\"P\" [%s] \"vertex float q\" [%s]\n",
           NU, UO, NV, VO, pts,
           "0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27");
  free(pts);
  fake_rib(rib);
  assert_int_equal(fake.nri, 0);
  /* u spans [0,.3] [.3,1] [1,1] (empty) [1,2]; clipped to [0.1, 1.5]: 3 nonempty; v: 2 */
  assert_int_equal(fake.npieces, 3 * 2);
  for (int q = 0; q < fake.npieces; q++) {
    const render_patch *p = &fake.pieces[q];
    int su = p->face % 4, sv = p->face / 4; /* 4 u spans counted, the empty one too */
    assert_true(p->face >= 0 && p->face < 4 * 2 && su != 2);
    assert_int_equal(p->varying[0], sv * 5 + su);
    assert_int_equal(p->varying[3], (sv + 1) * 5 + su + 1);
    int var = render_geom_find_pv(p->geom, "q");
    for (int a = 0; a <= 5; a++)
      for (int c = 0; c <= 5; c++) {
        float u = p->u0 + (p->u1 - p->u0) * a / 5, v = p->v0 + (p->v1 - p->v0) * c / 5;
        double tu = p->gu[0] + u * (p->gu[1] - p->gu[0]);
        double tv = p->gv[0] + v * (p->gv[1] - p->gv[0]);
        assert_true(tu >= 0.1 - 1e-6 && tu <= 1.5 + 1e-6);
        /* tensor de Boor: along u for each v row, then along v */
        double rows[NV * 4], ref[4], ctrl[NU * 4];
        for (int j = 0; j < NV; j++) {
          for (int i = 0; i < NU; i++) {
            for (int k = 0; k < 3; k++)
              ctrl[i * 4 + k] = G[3 * (j * NU + i) + k];
            ctrl[i * 4 + 3] = j * NU + i;
          }
          deboor(uk, NU, UO, ctrl, 4, tu, rows + 4 * j);
        }
        deboor(vk, NV, VO, rows, 4, tv, ref);
        float P[3], qq;
        p->cls->eval(p, 0, 1, &u, &v, P);
        p->cls->eval_vertex(p, var, 1, &u, &v, &qq);
        for (int k = 0; k < 3; k++)
          assert_float_equal(P[k], ref[k], 1e-4);
        assert_float_equal(qq, ref[3], 1e-3);
      }
    check_inside(p, p->u0, p->u1, p->v0, p->v1);
  }
  fake_end();
}

/* Bad input: a clear message, no piece, no crash. */
static void test_bad_input(void **state)
{
  (void)state;
  static const char *bad[] = {
    /* knots decreasing */
    "NuPatch 4 2 [0 0 2 1 3 3] 0 3 2 2 [0 0 1 1] 0 1 \"P\" [0 0 0 1 0 0 2 0 0 3 0 0 "
    "0 1 0 1 1 0 2 1 0 3 1 0]\n",
    /* order > points */
    "NuPatch 2 3 [0 0 0 1 1] 0 1 2 2 [0 0 1 1] 0 1 \"P\" [0 0 0 1 0 0 0 1 0 1 1 0]\n",
    /* wrong P count */
    "Patch \"bicubic\" \"P\" [0 0 0 1 0 0]\n",
    "PatchMesh \"bicubic\" 5 \"nonperiodic\" 4 \"nonperiodic\" \"P\" [0 0 0]\n",
    /* unknown type and wrap */
    "Patch \"trilinear\" \"P\" [0 0 0 1 0 0 0 1 0 1 1 0]\n",
    "PatchMesh \"bilinear\" 2 \"sometimes\" 2 \"nonperiodic\" \"P\" [0 0 0 1 0 0 0 1 0 1 1 0]\n",
    /* no positions */
    "Patch \"bilinear\" \"Cs\" [1 0 0 1 0 0 1 0 0 1 0 0]\n",
    /* empty u range */
    "NuPatch 2 2 [0 0 1 1] 2 3 2 2 [0 0 1 1] 0 1 \"P\" [0 0 0 1 0 0 0 1 0 1 1 0]\n",
  };
  int first = fake_all_rejected(bad, (int)(sizeof bad / sizeof bad[0]));
  if (first >= 0)
    fail_msg("pieces or no error for: %s", bad[first]);
  /* NaN positions: the subpatch is dropped with a warning, the others stay */
  fake_begin();
  fake_rib("PatchMesh \"bilinear\" 3 \"nonperiodic\" 2 \"nonperiodic\" \"P\" ["
           "0 0 0 1 0 0 2 0 0  0 1 0 1 1 0 2 1 nan]\n");
  if (fake.nri == 0) { /* the reader took the NaN */
    assert_int_equal(fake.npieces, 1);
    assert_non_null(strstr(fake.msg, "NaN"));
  }
  fake_end();
}

/* P moving inside MotionBegin/End: one key per position, evaluated apart; the bound holds
   both. */
static void test_motion(void **state)
{
  (void)state;
  fake_begin();
  fake_rib("MotionBegin [0 1]\n"
           "Patch \"bilinear\" \"P\" [0 0 0  1 0 0  0 1 0  1 1 0]\n"
           "Patch \"bilinear\" \"P\" [0 0 2  1 0 2  0 1 2  1 1 2]\n"
           "MotionEnd\n");
  assert_int_equal(fake.npieces, 1);
  const render_patch *p = &fake.pieces[0];
  assert_int_equal(p->geom->npkeys, 2);
  float u = 0.5f, v = 0.5f, P0[3], P1[3], b[6];
  p->cls->eval(p, 0, 1, &u, &v, P0);
  p->cls->eval(p, 1, 1, &u, &v, P1);
  assert_float_equal(P0[2], 0, 1e-7);
  assert_float_equal(P1[2], 2, 1e-7);
  p->cls->bound(p, 0, 1, 0, 1, b);
  assert_true(b[4] <= 0 && b[5] >= 2);
  fake_end();
}

/* Geometry "teapot": 32 Bezier patches from the data set; corners on the table's points. */
static void test_teapot(void **state)
{
  (void)state;
  fake_begin();
  fake_rib("Geometry \"teapot\"\n");
  assert_int_equal(fake.npieces, GEOM_TEAPOT_PATCHES);
  float lo = 1e9f, hi = -1e9f;
  for (int q = 0; q < fake.npieces; q++) {
    float P[3];
    fake_eval(q, 1, 1, P);
    const float *t = geom_teapot_point[geom_teapot_patch[q][15]];
    for (int k = 0; k < 3; k++)
      assert_float_equal(P[k], t[k], 1e-6);
    float b[6];
    fake.pieces[q].cls->bound(&fake.pieces[q], 0, 1, 0, 1, b);
    lo = fminf(lo, b[4]), hi = fmaxf(hi, b[5]);
    check_inside(&fake.pieces[q], 0, 1, 0, 1);
  }
  assert_float_equal(lo, 0, 1e-5);    /* the bottom */
  assert_float_equal(hi, 3.15, 1e-5); /* the knob */
  fake_reset();
  fake_rib("Geometry \"kettle\"\n");
  assert_int_equal(fake.npieces, 0);
  assert_non_null(strstr(fake.msg, "kettle"));
  fake_end();
}

static unsigned rstate = 7;
static int rint_(int n)
{
  rstate = rstate * 1103515245u + 12345u;
  return (int)((rstate >> 8) % (unsigned)n);
}

/* Random PatchMesh and NuPatch calls (any basis, wrap, order, repeated knots, weights of
   both signs): each gives pieces or a message, every piece evaluates finite inside its bound
   (or has no bound when a weight is not positive). */
static void test_random(void **state)
{
  (void)state;
  static const char *basis[] = {"bezier", "b-spline", "catmull-rom", "hermite", "power"};
  static const int steps[] = {3, 1, 1, 2, 4};
  int built = 0;
  for (int round = 0; round < 80; round++) {
    char rib[16384];
    int n = 0, nu = 1 + rint_(9), nv = 1 + rint_(9), bi = rint_(5);
    if (round % 2 == 0) {
      n += snprintf(rib + n, sizeof rib - n, "Basis \"%s\" %d \"%s\" %d\nPatchMesh \"%s\" %d "
                    "\"%s\" %d \"%s\" \"P\" [", basis[bi], steps[bi], basis[bi], steps[bi],
                    rint_(2) ? "bicubic" : "bilinear", nu, rint_(2) ? "periodic" : "nonperiodic",
                    nv, rint_(2) ? "periodic" : "nonperiodic");
      for (int i = 0; i < nu * nv * 3; i++)
        n += snprintf(rib + n, sizeof rib - n, "%d ", rint_(7) - 3);
    } else {
      int uo = 1 + rint_(5), vo = 1 + rint_(5);
      n += snprintf(rib + n, sizeof rib - n, "NuPatch %d %d [", nu, uo);
      for (int i = 0, k = 0; i < nu + uo; i++)
        n += snprintf(rib + n, sizeof rib - n, "%d ", k += rint_(3) == 0);
      n += snprintf(rib + n, sizeof rib - n, "] 0 %d %d %d [", rint_(6), nv, vo);
      for (int i = 0, k = 0; i < nv + vo; i++)
        n += snprintf(rib + n, sizeof rib - n, "%d ", k += rint_(2));
      n += snprintf(rib + n, sizeof rib - n, "] %d 9 \"Pw\" [", rint_(3) - 1);
      for (int i = 0; i < nu * nv * 4; i++)
        n += snprintf(rib + n, sizeof rib - n, "%g ",
                      i % 4 == 3 ? (rint_(8) ? 0.5 + rint_(3) : -1.0) : rint_(7) - 3.0);
    }
    snprintf(rib + n, sizeof rib - n, "]\n");
    fake_begin();
    fake_rib(rib);
    if (!(fake.npieces > 0 || fake.nmsg + fake.nri > 0))
      fail_msg("nothing and no message for %s", rib);
    built += fake.npieces > 0;
    for (int i = 0; i < fake.npieces; i++) {
      const render_patch *p = &fake.pieces[i];
      float u = 0.5f * (p->u0 + p->u1), v = 0.5f * (p->v0 + p->v1), P[3], b[6];
      p->cls->eval(p, 0, 1, &u, &v, P);
      if (p->cls->bound) {
        p->cls->bound(p, p->u0, p->u1, p->v0, p->v1, b);
        for (int k = 0; k < 3; k++)
          assert_true(isfinite(P[k]) && P[k] >= b[2 * k] && P[k] <= b[2 * k + 1]);
      }
    }
    fake_end();
  }
  print_message("random patches: %d of 80 with pieces\n", built);
  assert_true(built >= 15);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_bases),
    cmocka_unit_test(test_plane),
    cmocka_unit_test(test_bspline_partition),
    cmocka_unit_test(test_periodic),
    cmocka_unit_test(test_bilinear_rational),
    cmocka_unit_test(test_pz),
    cmocka_unit_test(test_bound_narrows),
    cmocka_unit_test(test_nurbs_circle),
    cmocka_unit_test(test_nurbs_deboor),
    cmocka_unit_test(test_bad_input),
    cmocka_unit_test(test_motion),
    cmocka_unit_test(test_teapot),
    cmocka_unit_test(test_random),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
