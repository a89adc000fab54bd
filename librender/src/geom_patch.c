/* geom_patch.c — Patch PatchMesh NuPatch as pieces for the pipeline (geom.h). */
#include "geom.h"

const render_geom_entry render_geom_patches[] = {
  {GOBO_REQ_COUNT, NULL},
};
