/* prim.c — primitives as parametric surfaces: estimate, split, dice into grids, shade.
 *
 * Every surface here is a function P(u, v) on [0,1]^2 in object space.  Dicing samples it
 * coarsely, measures its length along u and v in raster space and picks grid sizes so
 * that a micropolygon is about sqrt(ShadingRate) pixels on a side; a piece that needs more
 * than RENDER_GRID_MAX micropolygons a side is split in two (in its longer direction) and
 * each half measured again, so grids follow the raster size of each part of the surface.
 * Pieces wholly off screen are dropped before they are diced.  Shading, until shaders run: Ci = Os Cs |N.I| (a headlight), Oi = Os.
 */
#include "render_int.h"
#include "prim.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define RENDER_GRID_MAX 32
#define COARSE 9
/* How much of the facing-camera length a foreshortened piece keeps (see estimate). */
#ifndef FACING_WEIGHT
#define FACING_WEIGHT 0.5
#endif

static void to_camera(const render_prim_env *env, const float in[3], double out[3])
{
  double p[3] = {in[0], in[1], in[2]};
  double w = render_mat_xform(env->obj_to_cam, p, out);
  if (w != 0 && w != 1) out[0] /= w, out[1] /= w, out[2] /= w;
}

static void cross(const double a[3], const double b[3], double o[3])
{
  o[0] = a[1] * b[2] - a[2] * b[1];
  o[1] = a[2] * b[0] - a[0] * b[2];
  o[2] = a[0] * b[1] - a[1] * b[0];
}

/* Shades a grid of camera-space points (nu x nv) into Ci, Oi. */
static void shade_headlight(const render_prim_env *env, int nu, int nv, const double *P,
                            float *Ci, float *Oi)
{
  int persp = render_frame_camera(env->frame)->projection == RENDER_PROJ_PERSPECTIVE;
  for (int j = 0; j < nv; j++)
    for (int i = 0; i < nu; i++) {
      int i0 = i > 0 ? i - 1 : i, i1 = i < nu - 1 ? i + 1 : i;
      int j0 = j > 0 ? j - 1 : j, j1 = j < nv - 1 ? j + 1 : j;
      double du[3], dv[3], n[3];
      for (int c = 0; c < 3; c++) {
        du[c] = P[3 * (j * nu + i1) + c] - P[3 * (j * nu + i0) + c];
        dv[c] = P[3 * (j1 * nu + i) + c] - P[3 * (j0 * nu + i) + c];
      }
      cross(du, dv, n);
      double nl = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      if (nl < 1e-12) { /* a pole or a collapsed edge: the diagonals instead */
        for (int c = 0; c < 3; c++) {
          du[c] = P[3 * (j1 * nu + i1) + c] - P[3 * (j0 * nu + i0) + c];
          dv[c] = P[3 * (j1 * nu + i0) + c] - P[3 * (j0 * nu + i1) + c];
        }
        cross(du, dv, n);
        nl = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      }
      const double *p = P + 3 * (j * nu + i);
      double I[3] = {0, 0, 1};
      if (persp) {
        double l = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        if (l > 0) I[0] = p[0] / l, I[1] = p[1] / l, I[2] = p[2] / l;
      }
      double d = nl > 0 ? fabs(n[0] * I[0] + n[1] * I[1] + n[2] * I[2]) / nl : 0;
      int k = 3 * (j * nu + i);
      for (int c = 0; c < 3; c++) {
        Ci[k + c] = (float)(env->Os[c] * env->Cs[c] * d);
        Oi[k + c] = env->Os[c];
      }
    }
}

/* Length of the surface along u (max over rows) and v in pixels: per coarse segment the
   larger of its projected length and FACING_WEIGHT times its length as if it faced the
   camera (camera-space length times the raster scale at its depth), so foreshortened
   parts near silhouettes are not diced much coarser than facing ones.  rb: the raster bound of
   the coarse points.  Returns 0 when no point projects. */
static int estimate(const render_prim_env *env, render_surf_fn fn, const void *ctx,
                    double *lu, double *lv, float rb[4])
{
  const render_camera *cam = render_frame_camera(env->frame);
  double C[COARSE][COARSE][3], S[COARSE][COARSE];
  float R[COARSE][COARSE][2];
  int ok[COARSE][COARSE], any = 0;
  int persp = cam->projection == RENDER_PROJ_PERSPECTIVE;
  double sx = fabs(cam->cam_to_raster[0][0]), sy = fabs(cam->cam_to_raster[1][1]);
  double scale = sx > sy ? sx : sy;
  rb[0] = rb[2] = INFINITY, rb[1] = rb[3] = -INFINITY;
  for (int j = 0; j < COARSE; j++)
    for (int i = 0; i < COARSE; i++) {
      float P[3], pc[3], r[3];
      double *c = C[j][i];
      fn(ctx, (float)i / (COARSE - 1), (float)j / (COARSE - 1), P);
      to_camera(env, P, c);
      pc[0] = (float)c[0], pc[1] = (float)c[1], pc[2] = (float)c[2];
      ok[j][i] = isfinite(pc[0]) && isfinite(pc[1]) && pc[2] >= cam->near_clip &&
                 render_camera_project(cam, pc, r);
      if (ok[j][i]) {
        any = 1;
        rb[0] = fminf(rb[0], r[0]), rb[1] = fmaxf(rb[1], r[0]);
        rb[2] = fminf(rb[2], r[1]), rb[3] = fmaxf(rb[3], r[1]);
        S[j][i] = persp ? scale / c[2] : scale;
        R[j][i][0] = r[0], R[j][i][1] = r[1];
      }
    }
  /* a segment counts at most the screen's size: near the eye plane lengths explode, and
     more micropolygons than pixels across the screen never help */
  double segmax = (double)cam->xres + cam->yres;
  *lu = *lv = 0;
  for (int j = 0; j < COARSE; j++) {
    double su = 0, sv = 0;
    for (int i = 0; i + 1 < COARSE; i++) {
      if (ok[j][i] && ok[j][i + 1]) {
        const double *a = C[j][i], *b = C[j][i + 1];
        double d = sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) +
                        (b[2] - a[2]) * (b[2] - a[2]));
        double d2 = hypot(R[j][i + 1][0] - R[j][i][0], R[j][i + 1][1] - R[j][i][1]);
        su += fmin(segmax, fmax(d2, FACING_WEIGHT * d * fmax(S[j][i], S[j][i + 1])));
      }
      if (ok[i][j] && ok[i + 1][j]) {
        const double *a = C[i][j], *b = C[i + 1][j];
        double d = sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) +
                        (b[2] - a[2]) * (b[2] - a[2]));
        double d2 = hypot(R[i + 1][j][0] - R[i][j][0], R[i + 1][j][1] - R[i][j][1]);
        sv += fmin(segmax, fmax(d2, FACING_WEIGHT * d * fmax(S[i][j], S[i + 1][j])));
      }
    }
    if (su > *lu) *lu = su;
    if (sv > *lv) *lv = sv;
  }
  return any;
}

static int dice_ceil(double len, double mp)
{
  double n = ceil(len / mp);
  if (!(n >= 1)) n = 1;
  if (n > 8192) n = 8192;
  return (int)n;
}

/* A surface restricted to [u0,u1] x [v0,v1] of another (what splitting makes). */
typedef struct sub {
  render_surf_fn fn;
  const void *ctx;
  float u0, u1, v0, v1;
} sub;

static void sub_eval(const void *ctx, float u, float v, float P[3])
{
  const sub *s = ctx;
  s->fn(s->ctx, s->u0 + u * (s->u1 - s->u0), s->v0 + v * (s->v1 - s->v0), P);
}

/* Runs env->shade over a grid of camera-space points P (AoS): builds the globals,
   returns the shader's Ci, Oi as AoS.  -1 when the shader failed (or no memory). */
static int shade_vm(const render_prim_env *env, const sub *s, int vu, int vv, const double *P,
                    float *Ci, float *Oi)
{
  int n = vu * vv;
  float *buf = malloc(sizeof(float) * (size_t)n * 37);
  if (!buf) return -1;
  render_shade_grid g;
  float *b = buf;
  g.nu = vu, g.nv = vv, g.n = n;
  g.P = b, b += 3 * n;
  g.N = b, b += 3 * n;
  g.Ng = b, b += 3 * n;
  g.I = b, b += 3 * n;
  g.dPdu = b, b += 3 * n;
  g.dPdv = b, b += 3 * n;
  g.Cs = b, b += 3 * n;
  g.Os = b, b += 3 * n;
  g.Ci = b, b += 3 * n;
  g.Oi = b, b += 3 * n;
  g.u = b, b += n;
  g.v = b, b += n;
  g.du = b, b += n;
  g.dv = b, b += n;
  g.s = b, b += n;
  g.t = b, b += n;
  int persp = render_frame_camera(env->frame)->projection == RENDER_PROJ_PERSPECTIVE;
  float dus = (s->u1 - s->u0) / (vu - 1), dvs = (s->v1 - s->v0) / (vv - 1);
  for (int j = 0; j < vv; j++)
    for (int i = 0; i < vu; i++) {
      int k = j * vu + i;
      int i0 = i > 0 ? i - 1 : i, i1 = i < vu - 1 ? i + 1 : i;
      int j0 = j > 0 ? j - 1 : j, j1 = j < vv - 1 ? j + 1 : j;
      double du[3], dv[3], nn[3];
      for (int c = 0; c < 3; c++) {
        du[c] = (P[3 * (j * vu + i1) + c] - P[3 * (j * vu + i0) + c]) / ((i1 - i0) * dus);
        dv[c] = (P[3 * (j1 * vu + i) + c] - P[3 * (j0 * vu + i) + c]) / ((j1 - j0) * dvs);
      }
      cross(du, dv, nn);
      if (nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2] < 1e-24) {
        /* a pole: the normal of the neighbouring row */
        int jj = j == 0 ? 1 : j - 1;
        double a[3], c2[3];
        for (int c = 0; c < 3; c++) {
          a[c] = P[3 * (jj * vu + i1) + c] - P[3 * (jj * vu + i0) + c];
          c2[c] = dv[c];
        }
        cross(a, c2, nn);
      }
      for (int c = 0; c < 3; c++) {
        g.P[c * n + k] = (float)P[3 * k + c];
        g.dPdu[c * n + k] = (float)du[c];
        g.dPdv[c * n + k] = (float)dv[c];
        g.N[c * n + k] = g.Ng[c * n + k] = (float)nn[c];
        g.I[c * n + k] = persp ? (float)P[3 * k + c] : (c == 2 ? (float)P[3 * k + 2] : 0);
        g.Cs[c * n + k] = env->Cs[c];
        g.Os[c * n + k] = env->Os[c];
        g.Ci[c * n + k] = 0;
        g.Oi[c * n + k] = 0;
      }
      g.u[k] = g.s[k] = s->u0 + i * dus;
      g.v[k] = g.t[k] = s->v0 + j * dvs;
      g.du[k] = dus;
      g.dv[k] = dvs;
    }
  int rc = env->shade(env->shade_ctx, &g);
  if (rc == 0)
    for (int k = 0; k < n; k++)
      for (int c = 0; c < 3; c++) {
        Ci[3 * k + c] = g.Ci[c * n + k];
        Oi[3 * k + c] = g.Oi[c * n + k];
      }
  free(buf);
  return rc;
}

/* Dices one piece into an nu x nv micropolygon grid. */
static int dice_grid(const render_prim_env *env, const sub *s0, const sub *s1, int nu, int nv)
{
  int vu = nu + 1, vv = nv + 1, n = vu * vv;
  double *P = malloc(sizeof(double) * 3 * n);
  float *Pf = malloc(sizeof(float) * 3 * n), *P1 = s1 ? malloc(sizeof(float) * 3 * n) : NULL;
  float *Ci = malloc(sizeof(float) * 3 * n), *Oi = malloc(sizeof(float) * 3 * n);
  int rc = RENDER_OK;
  if (!P || !Pf || !Ci || !Oi || (s1 && !P1)) {
    rc = RENDER_ENOMEM;
    goto out;
  }
  for (int j = 0; j < vv; j++)
    for (int i = 0; i < vu; i++) {
      float u = (float)i / nu, v = (float)j / nv, o[3];
      int k = 3 * (j * vu + i);
      sub_eval(s0, u, v, o);
      to_camera(env, o, P + k);
      for (int c = 0; c < 3; c++) Pf[k + c] = (float)P[k + c];
      if (s1) {
        double q[3];
        sub_eval(s1, u, v, o);
        to_camera(env, o, q);
        for (int c = 0; c < 3; c++) P1[k + c] = (float)q[c];
      }
    }
  if (!env->shade || shade_vm(env, s0, vu, vv, P, Ci, Oi) != 0)
    shade_headlight(env, vu, vv, P, Ci, Oi);
  render_grid g;
  memset(&g, 0, sizeof g);
  g.nu = vu, g.nv = vv;
  g.P = Pf, g.P1 = P1, g.Ci = Ci, g.Oi = Oi;
  g.matte = env->matte;
  g.smooth = env->smooth;
  rc = render_frame_add_grid(env->frame, &g);
out:
  free(P), free(Pf), free(P1), free(Ci), free(Oi);
  return rc;
}

/* Bound -> cull -> split until the piece fits a grid -> dice. */
/* Pieces one primitive may be split into: beyond, the rest is dropped (with a warning),
   as REYES renderers drop what straddles the eye plane and never becomes diceable. */
#define RENDER_SPLIT_BUDGET 4096

static int split_dice(const render_prim_env *env, const sub *s0, const sub *s1, int depth,
                      int *budget)
{
  if (*budget <= 0) return RENDER_OK;
  --*budget;
  const render_camera *cam = render_frame_camera(env->frame);
  double lu, lv;
  float rb[4];
  if (!estimate(env, sub_eval, s0, &lu, &lv, rb)) return RENDER_OK;
  if (s1) {
    double lu1, lv1;
    float rb1[4];
    if (estimate(env, sub_eval, s1, &lu1, &lv1, rb1)) {
      lu = fmax(lu, lu1), lv = fmax(lv, lv1);
      rb[0] = fminf(rb[0], rb1[0]), rb[1] = fmaxf(rb[1], rb1[1]);
      rb[2] = fminf(rb[2], rb1[2]), rb[3] = fmaxf(rb[3], rb1[3]);
    }
  }
  /* off screen, with a margin for what the coarse samples miss */
  float cap = 0.25f * (cam->xres + cam->yres);
  float mx = fminf(0.5f * (rb[1] - rb[0]), cap) + 2, my = fminf(0.5f * (rb[3] - rb[2]), cap) + 2;
  if (rb[1] + mx < 0 || rb[0] - mx > cam->xres || rb[3] + my < 0 || rb[2] - my > cam->yres)
    return RENDER_OK;
  double mp = sqrt(env->shading_rate > 0 ? env->shading_rate : 1);
  int nu = dice_ceil(lu, mp), nv = dice_ceil(lv, mp);
  if ((nu > RENDER_GRID_MAX || nv > RENDER_GRID_MAX) && depth < 20) {
    sub a0 = *s0, b0 = *s0, a1, b1;
    int in_u = nu >= nv;
    float mid = in_u ? 0.5f * (s0->u0 + s0->u1) : 0.5f * (s0->v0 + s0->v1);
    if (in_u) a0.u1 = b0.u0 = mid;
    else a0.v1 = b0.v0 = mid;
    if (s1) {
      a1 = *s1, b1 = *s1;
      if (in_u) a1.u1 = b1.u0 = mid;
      else a1.v1 = b1.v0 = mid;
    }
    int rc = split_dice(env, &a0, s1 ? &a1 : NULL, depth + 1, budget);
    if (!rc) rc = split_dice(env, &b0, s1 ? &b1 : NULL, depth + 1, budget);
    return rc;
  }
  if (nu > 4 * RENDER_GRID_MAX) nu = 4 * RENDER_GRID_MAX;
  if (nv > 4 * RENDER_GRID_MAX) nv = 4 * RENDER_GRID_MAX;
  return dice_grid(env, s0, s1, nu, nv);
}

int render_prim_dice(const render_prim_env *env, render_surf_fn fn, const void *ctx0,
                     const void *ctx1)
{
  sub s0 = {fn, ctx0, 0, 1, 0, 1}, s1 = {fn, ctx1, 0, 1, 0, 1};
  int budget = RENDER_SPLIT_BUDGET;
  int rc = split_dice(env, &s0, ctx1 ? &s1 : NULL, 0, &budget);
  if (budget <= 0)
    render_msg(NULL, RENDER_WARNING,
               "a primitive needed more than %d splits (it crosses the eye plane?): "
               "part of it was dropped", RENDER_SPLIT_BUDGET);
  return rc;
}

/* ------------------------------------------------------------------ the surfaces */

static float rad(float deg)
{
  return deg * (float)(RENDER_PI / 180);
}

void render_quadric_eval(const void *ctx, float u, float v, float P[3])
{
  const render_quadric *q = ctx;
  const float *a = q->a;
  float th, r, z, phi, c, s;
  switch (q->kind) {
  case RENDER_SPHERE: { /* radius zmin zmax thetamax */
    float R = a[0];
    float lo = fmaxf(-1, fminf(1, a[1] / R)), hi = fmaxf(-1, fminf(1, a[2] / R));
    float p0 = asinf(lo), p1 = asinf(hi);
    phi = p0 + v * (p1 - p0);
    th = u * rad(a[3]);
    P[0] = R * cosf(phi) * cosf(th), P[1] = R * cosf(phi) * sinf(th), P[2] = R * sinf(phi);
    return;
  }
  case RENDER_CONE: /* height radius thetamax */
    th = u * rad(a[2]), r = a[1] * (1 - v);
    P[0] = r * cosf(th), P[1] = r * sinf(th), P[2] = v * a[0];
    return;
  case RENDER_CYLINDER: /* radius zmin zmax thetamax */
    th = u * rad(a[3]);
    P[0] = a[0] * cosf(th), P[1] = a[0] * sinf(th), P[2] = a[1] + v * (a[2] - a[1]);
    return;
  case RENDER_HYPERBOLOID: { /* point1 point2 thetamax */
    float x = a[0] + v * (a[3] - a[0]), y = a[1] + v * (a[4] - a[1]);
    th = u * rad(a[6]), c = cosf(th), s = sinf(th);
    P[0] = x * c - y * s, P[1] = x * s + y * c, P[2] = a[2] + v * (a[5] - a[2]);
    return;
  }
  case RENDER_PARABOLOID: /* rmax zmin zmax thetamax */
    z = a[1] + v * (a[2] - a[1]);
    r = a[2] > 0 && z > 0 ? a[0] * sqrtf(z / a[2]) : 0;
    th = u * rad(a[3]);
    P[0] = r * cosf(th), P[1] = r * sinf(th), P[2] = z;
    return;
  case RENDER_DISK: /* height radius thetamax */
    th = u * rad(a[2]), r = a[1] * (1 - v);
    P[0] = r * cosf(th), P[1] = r * sinf(th), P[2] = a[0];
    return;
  case RENDER_TORUS: /* majorradius minorradius phimin phimax thetamax */
    phi = rad(a[2] + v * (a[3] - a[2]));
    th = u * rad(a[4]);
    r = a[0] + a[1] * cosf(phi);
    P[0] = r * cosf(th), P[1] = r * sinf(th), P[2] = a[1] * sinf(phi);
    return;
  default:
    P[0] = P[1] = P[2] = 0;
  }
}

void render_bilinear_eval(const void *ctx, float u, float v, float P[3])
{
  const render_bilinear *b = ctx;
  for (int c = 0; c < 3; c++) {
    float lo = b->p[0][c] + u * (b->p[1][c] - b->p[0][c]);
    float hi = b->p[2][c] + u * (b->p[3][c] - b->p[2][c]);
    P[c] = lo + v * (hi - lo);
  }
}
