/* shade.h — running the attributes' shaders over grids with libslvm (shade.c). */
#ifndef GOBO_RENDER_SHADE_H
#define GOBO_RENDER_SHADE_H

#include "prim.h"

#include <ri/backend.h>

/* The frame's loaded shaders, found on path (':'-separated, may be NULL) then
   $GOBO_SHADER_PATH, ".", the installed and the build tree's standard shaders. */
typedef struct render_shaders render_shaders;
render_shaders *render_shaders_create(const char *path, const render_options *opt);
void render_shaders_destroy(render_shaders *s);

/* One primitive's surface shader with its lights, from the state snapshot; NULL when it
   has no surface shader that loads (the headlight shades). */
typedef struct render_surface render_surface;
render_surface *render_surface_begin(render_shaders *s, const ri_state *st,
                                     const render_camera *cam, const double obj_to_cam[4][4],
                                     const double w2c[4][4]);
/* render_prim_env.shade: runs the surface shader over g. */
int render_surface_shade(void *ctx, render_shade_grid *g);
void render_surface_end(render_surface *r);

/* ---- The shading contract the new pipeline uses (render-shade session implements it;
 * the render_surface_* calls above go once the pipeline has moved). ----
 *
 * A render_material is the shading of one attribute snapshot: its displacement, surface,
 * atmosphere (and interior/exterior) instances with the lights on, made once per distinct
 * ri_state pointer and cached by the render_shaders until it is destroyed.  The pipeline
 * asks what to compute, fills a render_shade_grid with exactly that, and runs it.  Each
 * rendering thread has one render_shade_thread (slvm_exec buffers reused across grids).
 *
 * The grid's globals are SoA in camera space (component c of point i at [c n + i]); the
 * pipeline fills those in render_material_needs (bits 1u << SLVM_G_*; P, Ng and the
 * surface's dPdu/dPdv are always there), and for every name render_material_var asks for,
 * the primitive variable interpolated to the grid (pv_data, SoA too). */
typedef struct render_material render_material;
typedef struct render_shade_thread render_shade_thread;

/* The material of snapshot st for primitives with object-to-camera obj_to_cam (the
   snapshot's CTM x world-to-camera); never NULL for a valid st (no surface shader: the
   headlight).  Thread-safe. */
render_material *render_material_get(render_shaders *s, const ri_state *st,
                                     const render_camera *cam);
uint32_t render_material_needs(const render_material *m);
/* 1 when some shader of m takes a parameter called name (a primitive variable to bind). */
int render_material_var(const render_material *m, const char *name);
/* Displacement: 0 when there is none, else the camera-space distance a grid may move
   (Attribute "displacementbound" "sphere", in its "coordinatesystem"). */
int render_material_displaces(const render_material *m);
float render_material_displacement_bound(const render_material *m, const double obj_to_cam[4][4]);
/* Runs the displacement shader (P and N change; the pipeline re-bounds after). */
int render_material_displace(render_material *m, render_shade_thread *t, render_shade_grid *g);
/* Runs surface (lights on), then atmosphere: fills Ci, Oi and the grid's AOVs. */
int render_material_shade(render_material *m, render_shade_thread *t, render_shade_grid *g);

render_shade_thread *render_shade_thread_create(render_shaders *s);
void render_shade_thread_destroy(render_shade_thread *t);

#endif
