/* geom_subdiv.c — SubdivisionMesh as pieces for the pipeline (geom.h).  The builder is in
 * geom_subdiv_cc.c, its pieces are geom_patch_bez.c's (see geom_patch.h). */
#include "geom_patch.h"

const render_geom_entry render_geom_subdivs[] = {
  {GOBO_REQ_SubdivisionMesh, geom_build_subdiv},
  {GOBO_REQ_COUNT, NULL},
};
