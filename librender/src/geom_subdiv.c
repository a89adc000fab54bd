/* geom_subdiv.c — SubdivisionMesh as pieces for the pipeline (geom.h). */
#include "geom.h"

const render_geom_entry render_geom_subdivs[] = {
  {GOBO_REQ_COUNT, NULL},
};
