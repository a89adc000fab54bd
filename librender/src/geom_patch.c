/* geom_patch.c — Patch PatchMesh NuPatch Geometry as pieces for the pipeline (geom.h).  The
 * builders are in geom_patch_mesh.c (patches, NuPatch) and geom_patch_teapot.c (Geometry),
 * their piece class in geom_patch_bez.c (see geom_patch.h). */
#include "geom_patch.h"

const render_geom_entry render_geom_patches[] = {
  {GOBO_REQ_Patch, geom_build_patch},
  {GOBO_REQ_PatchMesh, geom_build_patch_mesh},
  {GOBO_REQ_NuPatch, geom_build_nupatch},
  {GOBO_REQ_Geometry, geom_build_geometry},
  {GOBO_REQ_COUNT, NULL},
};
