/* prim.h — librender's primitives: parametric surfaces diced into grids (prim.c). */
#ifndef GOBO_RENDER_PRIM_H
#define GOBO_RENDER_PRIM_H

#include "render_int.h"

/* A surface: object-space P at (u, v) in [0,1]^2. */
typedef void (*render_surf_fn)(const void *ctx, float u, float v, float P[3]);

/* A grid's shading globals, structure of arrays (component c of point i at [c n + i]),
   camera space, n = nu nv; Ci and Oi are filled by the shader. */
typedef struct render_shade_grid {
  int nu, nv, n;
  float *P, *N, *Ng, *I, *dPdu, *dPdv, *u, *v, *du, *dv, *s, *t, *Cs, *Os, *Ci, *Oi;
  /* added for the material contract (shade.h): */
  float *E;                 /* 3 floats (uniform): the eye, camera-space origin */
  float time;               /* the shutter time the grid is shaded at */
  const double (*obj_to_cam)[4]; /* the primitive's object -> camera (for "object" space) */
  int npv;                  /* primitive variables asked for by render_material_var */
  const char *const *pv_name;
  const int *pv_ncomp;
  float *const *pv_data;    /* SoA ncomp x n each */
  float *aov[RENDER_MAX_AOV]; /* the frame's output variables (NULL: not wanted) */
  int sides;                /* Sides: 1 or 2 */
} render_shade_grid;

/* What dicing needs from the graphics state of one primitive. */
typedef struct render_prim_env {
  /* the surface shader: fills g->Ci, g->Oi and returns 0; NULL or -1: the headlight */
  int (*shade)(void *ctx, render_shade_grid *g);
  void *shade_ctx;
  render_frame *frame;
  double obj_to_cam[4][4]; /* object -> camera (CTM x world-to-camera) */
  float Cs[3], Os[3];
  float shading_rate;
  int matte, smooth;
} render_prim_env;

/* Dices the surface (ctx0 at shutter open, ctx1 at close or NULL), shades the grids and
   adds them to env->frame. */
int render_prim_dice(const render_prim_env *env, render_surf_fn fn, const void *ctx0,
                     const void *ctx1);

enum {
  RENDER_SPHERE, RENDER_CONE, RENDER_CYLINDER, RENDER_HYPERBOLOID, RENDER_PARABOLOID,
  RENDER_DISK, RENDER_TORUS
};
/* A quadric: kind and its RI arguments in order (Hyperboloid: the 6 point coordinates). */
typedef struct render_quadric {
  int kind;
  float a[8];
} render_quadric;
void render_quadric_eval(const void *ctx, float u, float v, float P[3]);

/* A bilinear patch: corners P00 P10 P01 P11 (u fastest). */
typedef struct render_bilinear {
  float p[4][3];
} render_bilinear;
void render_bilinear_eval(const void *ctx, float u, float v, float P[3]);

#endif
