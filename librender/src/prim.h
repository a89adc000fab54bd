/* prim.h — the shading grid the pipeline fills (pipeline.c) and the shaders read
 * (shade.c); prim.c itself holds the fallback geometry (pipeline.h). */
#ifndef GOBO_RENDER_PRIM_H
#define GOBO_RENDER_PRIM_H

#include "render_int.h"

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

#endif
