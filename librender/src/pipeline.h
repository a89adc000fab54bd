/* pipeline.h — the geometry half of REYES (pipeline.c): the libri backend hands it each
 * geometry request; it dispatches the request to the geometry tables (geom.h), bounds
 * the pieces they submit and files them in the frame's buckets (render_int.h), then
 * splits, dices, interpolates primitive variables, displaces and shades them when the
 * hider asks. */
#ifndef GOBO_RENDER_PIPELINE_H
#define GOBO_RENDER_PIPELINE_H

#include "geom.h"
#include "render_int.h"

#include <ri/backend.h>

typedef struct render_pipeline render_pipeline;
struct render_shaders;

/* The pipeline of frame f (installs itself with render_frame_set_pipe).  shaders may be
   NULL (the headlight shades); w2c: the frame's world -> camera.  opt is kept (messages)
   and must outlive the pipeline.  Destroy it after the frame. */
render_pipeline *render_pipeline_create(render_frame *f, const render_options *opt,
                                        struct render_shaders *shaders,
                                        const double w2c[4][4]);
void render_pipeline_destroy(render_pipeline *pl); /* accepts NULL */
/* What renders while a geometry session has no entry for a request (prim.c): bilinear
   Patch, convex Polygon and PointsPolygons as bilinear pieces. */
extern const render_geom_entry render_geom_fallbacks[];

/* 1 when some geometry table has an entry for request req. */
int render_pipeline_handles(ri_req req);
/* Runs geometry request c through its table (reported when no table has it). */
void render_pipeline_request(render_pipeline *pl, const ri_call *c);

typedef struct render_pipeline_stats {
  long requests;       /* geometry requests handled */
  long shaded_points;  /* grid vertices shaded */
  double t_displace;   /* CPU seconds in displacement shaders (within process) */
} render_pipeline_stats;
void render_pipeline_get_stats(const render_pipeline *pl, render_pipeline_stats *st);

#endif
