/* geom_proc.c — Procedural Geometry as pieces for the pipeline (geom.h). */
#include "geom.h"

const render_geom_entry render_geom_procs[] = {
  {GOBO_REQ_COUNT, NULL},
};
