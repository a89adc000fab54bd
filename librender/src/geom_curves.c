/* geom_curves.c — Points Curves Blobby as pieces for the pipeline (geom.h). */
#include "geom.h"

const render_geom_entry render_geom_curves[] = {
  {GOBO_REQ_COUNT, NULL},
};
