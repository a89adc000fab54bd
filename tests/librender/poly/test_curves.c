/* test_curves.c — Points and Curves into camera-facing pieces: widths, orientation,
 * segments of every basis, periodic wrap, oriented ribbons, bounds, bad input. */
#include "testutil.h"
#include "fake_build.h"

#include <ri.h>

#include <math.h>
#include <string.h>

#define NEAR(want, got, tol) assert_true(fabs((double)(want) - (double)(got)) <= (tol))

static double dist(const float *a, const float *b)
{
  double s = 0;
  for (int k = 0; k < 3; k++) s += ((double)a[k] - b[k]) * ((double)a[k] - b[k]);
  return sqrt(s);
}

/* dPdu x dPdv at (u, v) by central differences, dotted with the eye ray: < 0 faces the eye. */
static double facing(int i, float u, float v)
{
  float a[3], b[3], c[3], d[3], e[3];
  const float h = 1e-3f;
  fake_eval(i, u + h, v, a), fake_eval(i, u - h, v, b);
  fake_eval(i, u, v + h, c), fake_eval(i, u, v - h, d);
  fake_eval(i, u, v, e);
  double du[3], dv[3];
  for (int k = 0; k < 3; k++) du[k] = a[k] - b[k], dv[k] = c[k] - d[k];
  double n[3] = {du[1] * dv[2] - du[2] * dv[1], du[2] * dv[0] - du[0] * dv[2],
                 du[0] * dv[1] - du[1] * dv[0]};
  return n[0] * e[0] + n[1] * e[1] + n[2] * e[2];
}

static void test_points_width(void **state)
{
  (void)state;
  fake_begin(64, 64, 90);
  RtPoint P[3] = {{0, 0, 5}, {1, 0, 5}, {0, 2, 8}};
  RtFloat w[3] = {0.2f, 0.4f, 0.6f};
  RiPoints(3, "P", P, "width", w, RI_NULL);
  assert_int_equal(3, fake.npieces);
  for (int i = 0; i < 3; i++) {
    assert_true(fake.pieces[i].cls->flags & RENDER_PATCH_CAMERA);
    float c[3], e[3];
    fake_eval(i, 0.5f, 0.5f, c);
    NEAR(0, dist(c, P[i]), 1e-6);
    for (int k = 0; k < 8; k++) {
      fake_eval(i, k & 1 ? 1.0f : 0.0f, k / 8.0f, e); /* the square's edges: the circle */
      NEAR(w[i] / 2, dist(c, e), 1e-5);
      /* the disc is square to the eye ray */
      double dot = 0, len = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
      for (int d = 0; d < 3; d++) dot += (e[d] - c[d]) * c[d] / len;
      NEAR(0, dot, 1e-5);
    }
    assert_true(facing(i, 0.5f, 0.3f) < 0);
    fake_bound_holds(i, 8);
  }
  fake_reset();
  RtFloat cw = 0.5f;
  RiAttributeBegin();
  RiScale(2, 2, 2); /* widths are object-space lengths */
  RiPoints(1, "P", P, "constantwidth", &cw, RI_NULL);
  RiAttributeEnd();
  assert_int_equal(1, fake.npieces);
  float c[3], e[3];
  fake_eval(0, 0.5f, 0.5f, c), fake_eval(0, 1, 0.25f, e);
  NEAR(0.5, dist(c, e), 1e-5); /* 0.5 wide, twice: radius 0.5 */
  NEAR(10, c[2], 1e-5);
  fake_bound_holds(0, 8); /* a camera-space box, like eval */
  fake_reset();
  RtFloat bad[3] = {0.1f, 0, -1};
  RiPoints(3, "P", P, "width", bad, RI_NULL);
  assert_int_equal(1, fake.npieces);
  assert_true(fake_said("dropped"));
  fake_end();
}

/* Points with N: discs square to N, their dPdu x dPdv along N. */
static void test_points_oriented(void **state)
{
  (void)state;
  fake_begin(64, 64, 90);
  RtPoint P[1] = {{0, 0, 5}};
  RtNormal N[1] = {{0, 1, 0}};
  RtFloat cw = 0.4f;
  RiPoints(1, "P", P, "N", N, "constantwidth", &cw, RI_NULL);
  assert_int_equal(1, fake.npieces);
  float c[3], e[3];
  fake_eval(0, 0.5f, 0.5f, c);
  for (int k = 0; k < 8; k++) {
    fake_eval(0, 1, k / 8.0f, e);
    NEAR(0, e[1] - c[1], 1e-6); /* in the plane y = 0 */
    NEAR(0.2, dist(c, e), 1e-5);
  }
  float a[3], b[3], d[3];
  fake_eval(0, 0.5f, 0.5f, a), fake_eval(0, 0.6f, 0.5f, b), fake_eval(0, 0.5f, 0.6f, d);
  double u[3], v[3];
  for (int k = 0; k < 3; k++) u[k] = b[k] - a[k], v[k] = d[k] - a[k];
  assert_true(u[2] * v[0] - u[0] * v[2] > 0); /* the y of dPdu x dPdv */
  fake_end();
}

/* A moving transform: camera pieces carry it as keys of their own (the pipeline does not
   transform them). */
static void test_points_moving_transform(void **state)
{
  (void)state;
  fake_begin(64, 64, 90);
  RtPoint P[1] = {{0, 0, 5}};
  RiMotionBegin(2, 0.0, 1.0);
  RiTranslate(0, 0, 0);
  RiTranslate(1, 0, 0);
  RiMotionEnd();
  RiPoints(1, "P", P, RI_NULL);
  assert_int_equal(1, fake.npieces);
  const render_patch *p = &fake.pieces[0];
  assert_int_equal(2, p->geom->nxkeys);
  assert_int_equal(2, p->geom->npkeys);
  float u = 0.5f, v = 0.5f, c0[3], c1[3], b[6];
  p->cls->eval(p, 0, 1, &u, &v, c0);
  p->cls->eval(p, 1, 1, &u, &v, c1);
  NEAR(0, c0[0], 1e-6);
  NEAR(1, c1[0], 1e-6);
  p->cls->bound(p, 0, 1, 0, 1, b);
  assert_true(b[0] <= -0.5f + 1e-6f && b[1] >= 1.5f - 1e-6f); /* both keys, radius 0.5 */
  fake_end();
}

static void test_linear_curves(void **state)
{
  (void)state;
  fake_begin(64, 64, 90);
  RtPoint P[3] = {{-1, 0, 5}, {0, 0, 5}, {1, 1, 5}};
  RtInt nv[1] = {3};
  RtFloat cw = 0.1f;
  RiCurves("linear", 1, nv, "nonperiodic", "P", P, "constantwidth", &cw, RI_NULL);
  assert_int_equal(2, fake.npieces);
  for (int i = 0; i < 2; i++) {
    const render_patch *p = &fake.pieces[i];
    assert_true(p->cls->flags & RENDER_PATCH_CAMERA);
    NEAR(i * 0.5, p->gv[0], 1e-6);
    NEAR((i + 1) * 0.5, p->gv[1], 1e-6);
    float a[3], b[3], m[3];
    fake_eval(i, 0, 0, a), fake_eval(i, 1, 0, b), fake_eval(i, 0.5f, 0, m);
    NEAR(0, dist(m, P[i]), 1e-6);
    NEAR(0.1, dist(a, b), 1e-5);
    fake_eval(i, 0.5f, 1, m);
    NEAR(0, dist(m, P[i + 1]), 1e-6);
    assert_true(facing(i, 0.5f, 0.5f) < 0);
    fake_bound_holds(i, 8);
  }
  /* the width is across the tangent: first segment along x, its width along y and z only */
  float a[3], b[3];
  fake_eval(0, 0, 0.5f, a), fake_eval(0, 1, 0.5f, b);
  NEAR(0, a[0] - b[0], 1e-6);
  fake_end();
}

static void test_cubic_bezier_varying_width(void **state)
{
  (void)state;
  fake_begin(64, 64, 90);
  RiBasis(RiBezierBasis, 3, RiBezierBasis, 3);
  RtPoint P[7] = {{0, 0, 5}, {1, 1, 5}, {2, 1, 5}, {3, 0, 5}, {4, -1, 5}, {5, -1, 6}, {6, 0, 6}};
  RtInt nv[1] = {7};
  RtFloat w[3] = {0.1f, 0.2f, 0.3f};
  RtColor Cs[7];
  memset(Cs, 0, sizeof Cs);
  RiCurves("cubic", 1, nv, "nonperiodic", "P", P, "width", w, "vertex color Cq", Cs, RI_NULL);
  assert_int_equal(2, fake.npieces);
  for (int i = 0; i < 2; i++) {
    float m[3], a[3], b[3];
    fake_eval(i, 0.5f, 0, m);
    NEAR(0, dist(m, P[3 * i]), 1e-5); /* bezier: through every third point */
    fake_eval(i, 0.5f, 1, m);
    NEAR(0, dist(m, P[3 * i + 3]), 1e-5);
    fake_eval(i, 0, 0, a), fake_eval(i, 1, 0, b);
    NEAR(w[i], dist(a, b), 1e-5);
    fake_eval(i, 0, 1, a), fake_eval(i, 1, 1, b);
    NEAR(w[i + 1], dist(a, b), 1e-5);
    assert_non_null(fake.pieces[i].cls->eval_vertex);
    fake_bound_holds(i, 8);
  }
  /* a vertex variable follows the basis: P's own coordinates as a colour */
  const render_patch *p = &fake.pieces[1];
  int cq = render_geom_find_pv(p->geom, "Cq");
  assert_true(cq >= 0);
  memcpy(p->geom->pv[cq].data, P, sizeof P);
  float u = 0.5f, v = 0.37f, out[3], at[3];
  p->cls->eval_vertex(p, cq, 1, &u, &v, out);
  fake_eval(1, 0.5f, 0.37f, at);
  NEAR(0, dist(out, at), 1e-5);
  fake_end();
}

/* "vertex float width": the width follows the curve's basis like P. */
static void test_vertex_width(void **state)
{
  (void)state;
  fake_begin(64, 64, 90);
  RiBasis(RiBezierBasis, 3, RiBezierBasis, 3);
  RtPoint P[4] = {{0, 0, 5}, {1, 0, 5}, {2, 0, 5}, {3, 0, 5}};
  RtInt nv[1] = {4};
  RtFloat w[4] = {0.1f, 0.5f, 0.5f, 0.3f};
  RiCurves("cubic", 1, nv, "nonperiodic", "P", P, "vertex float width", w, RI_NULL);
  assert_int_equal(1, fake.npieces);
  float a[3], b[3];
  for (int k = 0; k <= 4; k++) {
    float t = k / 4.0f, s = 1 - t;
    double want = s * s * s * w[0] + 3 * s * s * t * w[1] + 3 * s * t * t * w[2] + t * t * t * w[3];
    fake_eval(0, 0, t, a), fake_eval(0, 1, t, b);
    NEAR(want, dist(a, b), 1e-5);
  }
  fake_bound_holds(0, 8);
  fake_end();
}

static void test_periodic_bspline(void **state)
{
  (void)state;
  fake_begin(64, 64, 90);
  RiBasis(RiBSplineBasis, 1, RiBSplineBasis, 1);
  RtPoint P[4] = {{-1, -1, 5}, {1, -1, 5}, {1, 1, 5}, {-1, 1, 5}};
  RtInt nv[1] = {4};
  RtFloat cw = 0.05f;
  RiCurves("cubic", 1, nv, "periodic", "P", P, "constantwidth", &cw, RI_NULL);
  assert_int_equal(4, fake.npieces);
  for (int i = 0; i < 4; i++) {
    float e[3], s[3];
    fake_eval(i, 0.5f, 1, e), fake_eval((i + 1) % 4, 0.5f, 0, s);
    NEAR(0, dist(e, s), 1e-5); /* closed and continuous */
    fake_bound_holds(i, 8);
  }
  fake_end();
}

static void test_catmull_rom_bound(void **state)
{
  (void)state;
  fake_begin(64, 64, 90);
  RiBasis(RiCatmullRomBasis, 1, RiCatmullRomBasis, 1);
  /* catmull-rom overshoots its control points' hull: the bound must still hold */
  RtPoint P[5] = {{0, 0, 5}, {0, 0, 5}, {1, 3, 5}, {2, -3, 5}, {3, 0, 5}};
  RtInt nv[1] = {5};
  RtFloat cw = 0.01f;
  RiCurves("cubic", 1, nv, "nonperiodic", "P", P, "constantwidth", &cw, RI_NULL);
  assert_int_equal(2, fake.npieces);
  for (int i = 0; i < 2; i++) {
    fake_bound_holds(i, 8);
    const render_patch *p = &fake.pieces[i];
    float b[6], m[3];
    p->cls->bound(p, 0, 1, 0.25f, 0.5f, b); /* a part of the segment */
    for (int k = 0; k <= 8; k++) {
      fake_eval(i, 0.5f, 0.25f + k / 32.0f, m);
      for (int d = 0; d < 3; d++) assert_true(m[d] >= b[2 * d] - 1e-5f && m[d] <= b[2 * d + 1] + 1e-5f);
    }
  }
  fake_end();
}

static void test_oriented_ribbon(void **state)
{
  (void)state;
  fake_begin(64, 64, 90);
  RtPoint P[2] = {{-1, 0, 5}, {1, 0, 5}};
  RtNormal N[2] = {{0, 1, 0}, {0, 1, 0}};
  RtInt nv[1] = {2};
  RtFloat cw = 0.2f;
  RiCurves("linear", 1, nv, "nonperiodic", "P", P, "N", N, "constantwidth", &cw, RI_NULL);
  assert_int_equal(1, fake.npieces);
  float a[3], b[3];
  fake_eval(0, 0, 0.5f, a), fake_eval(0, 1, 0.5f, b);
  NEAR(0, a[0] - b[0], 1e-6);
  NEAR(0, a[1] - b[1], 1e-6); /* across N and the tangent: along z */
  NEAR(0.2, fabs(a[2] - b[2]), 1e-5);
  fake_end();
}

static void test_bad_curves(void **state)
{
  (void)state;
  fake_begin(64, 64, 90);
  RtFloat P[3 * 5] = {0};
  ri_param par = {"P", "P", {GOBO_CLASS_VERTEX, GOBO_TYPE_POINT, 1}, GOBO_DECL_STANDARD, 15, P};
  RtInt nv[1] = {5};
  ri_arg a[3];
  memset(a, 0, sizeof a);
  a[0].s = "cubic", a[1].n = 1, a[1].iv = nv, a[2].s = "nonperiodic";
  ri_call c;
  memset(&c, 0, sizeof c);
  c.req = GOBO_REQ_Curves;
  c.info = &ri_requests[GOBO_REQ_Curves];
  c.nargs = 3, c.args = a, c.nparams = 1, c.params = &par, c.nkeys = 1;
  for (int k = 0; k < GOBO_CLASS_COUNT; k++) c.count[k] = 5;
  const render_geom_entry *e = render_geom_curves;
  while (e->req != GOBO_REQ_Curves) e++;
  RiBasis(RiBezierBasis, 3, RiBezierBasis, 3);
  fake.c = &c;
  assert_true(e->build(&fake, &c) != 0); /* 5 is not 4 + 3k */
  assert_true(fake_said("Curves: curve 0 has 5 vertices"));
  assert_int_equal(0, fake.npieces);
  a[0].s = "quintic";
  fake_reset();
  assert_true(e->build(&fake, &c) != 0);
  assert_true(fake_said("unknown type"));
  a[0].s = "linear", nv[0] = 6; /* more vertices than points */
  fake_reset();
  assert_true(e->build(&fake, &c) != 0);
  assert_true(fake_said("need 6 points"));
  fake.c = NULL;
  fake_end();
}

/* ---- Blobby ---- */

static double fall(double r2) { return r2 >= 1 ? 0 : (1 - r2) * (1 - r2) * (1 - r2); }

static void test_blobby_sphere(void **state)
{
  (void)state;
  fake_begin(64, 64, 90);
  RiTranslate(0, 0, 5);
  RtInt code[2] = {1001, 0};
  RtFloat m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  RiBlobby(1, 2, code, 16, m, 0, NULL, RI_NULL);
  assert_true(fake.npieces > 50);
  double r0 = sqrt(1 - cbrt(0.5)), area = 0;
  for (int i = 0; i < fake.npieces; i++) {
    for (int k = 0; k < 5; k++) {
      float P[3];
      fake_eval(i, k / 4.0f, (k * 3 % 5) / 4.0f, P);
      NEAR(r0, sqrt(P[0] * P[0] + P[1] * P[1] + P[2] * P[2]), 1e-4); /* on the surface */
    }
    float a[3], b[3], c[3];
    fake_eval(i, 0, 0, a), fake_eval(i, 1, 0, b), fake_eval(i, 0, 1, c);
    double u[3], v[3];
    for (int k = 0; k < 3; k++) u[k] = b[k] - a[k], v[k] = c[k] - a[k];
    double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    assert_true(n[0] * a[0] + n[1] * a[1] + n[2] * a[2] > 0); /* wound outwards */
    area += sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) / 2;
    fake_bound_holds(i, 4);
  }
  /* the facets are inscribed (corners on the sphere): a little less than its area; 408
     facets at the 8-cell minimum give 3.0% less */
  assert_true(area < 4 * 3.14159265 * r0 * r0);
  NEAR(4 * 3.14159265 * r0 * r0, area, 0.05 * 4 * 3.14159265 * r0 * r0);
  fake_end();
}

static void test_blobby_ops(void **state)
{
  (void)state;
  fake_begin(64, 64, 90);
  RiTranslate(0, 0, 5);
  /* two blobs added, minus a segment blob */
  RtInt code[] = {1001, 0, 1001, 16, 0, 2, 0, 1, 1002, 32, 4, 2, 3}; /* (0 + 1) - 3 */
  RtFloat f[16 + 16 + 23] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -0.4f, 0, 0, 1,
                             1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0.4f, 0, 0, 1,
                             0, -1, 0, 0, 1, 0, 0.1f,
                             1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  RiBlobby(3, 13, code, 55, f, 0, NULL, RI_NULL);
  assert_true(fake.npieces > 50);
  for (int i = 0; i < fake.npieces; i += 7) {
    float P[3];
    fake_eval(i, 0.3f, 0.3f, P);
    double x = P[0], y = P[1], z = P[2];
    double d2 = x * x + z * z; /* to the segment on the y axis, |y| < 1 */
    double field = fall((x + 0.4) * (x + 0.4) + y * y + z * z) +
                   fall((x - 0.4) * (x - 0.4) + y * y + z * z) - fall(d2 / 0.01);
    if (fabs(field - 0.5) > 1e-3) fprintf(stderr, "piece %d at %g %g %g: field %g\n", i, x, y, z, field);
    NEAR(0.5, field, 1e-3);
  }
  fake_reset();
  RtInt bad1[] = {1001, 50};
  RiBlobby(1, 2, bad1, 16, f, 0, NULL, RI_NULL);
  assert_true(fake_said("reads floats 50..65 of 16"));
  RtInt bad2[] = {1001, 0, 0, 2, 0, 1};
  RiBlobby(1, 6, bad2, 16, f, 0, NULL, RI_NULL);
  assert_true(fake_said("uses 1, not an earlier instruction"));
  RtInt bad3[] = {1001, 0, 77};
  RiBlobby(1, 3, bad3, 16, f, 0, NULL, RI_NULL);
  assert_true(fake_said("unknown opcode 77"));
  RtInt bad4[] = {1001, 0, 0, 5, 0};
  RiBlobby(1, 5, bad4, 16, f, 0, NULL, RI_NULL);
  assert_true(fake_said("ends inside instruction 1"));
  RtInt bad5[] = {1001, 0, 1001, 0};
  RiBlobby(1, 4, bad5, 16, f, 0, NULL, RI_NULL);
  assert_true(fake_said("more leaves"));
  assert_int_equal(0, fake.npieces);
  fake_end();
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_points_width),
    cmocka_unit_test(test_points_oriented),
    cmocka_unit_test(test_points_moving_transform),
    cmocka_unit_test(test_linear_curves),
    cmocka_unit_test(test_cubic_bezier_varying_width),
    cmocka_unit_test(test_vertex_width),
    cmocka_unit_test(test_periodic_bspline),
    cmocka_unit_test(test_catmull_rom_bound),
    cmocka_unit_test(test_oriented_ribbon),
    cmocka_unit_test(test_bad_curves),
    cmocka_unit_test(test_blobby_sphere),
    cmocka_unit_test(test_blobby_ops),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
