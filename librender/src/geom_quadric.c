/* geom_quadric.c — Sphere Cone Cylinder Hyperboloid Paraboloid Disk Torus (the render-core session) as pieces for the pipeline (geom.h). */
#include "geom.h"

const render_geom_entry render_geom_quadrics[] = {
  {GOBO_REQ_COUNT, NULL},
};
