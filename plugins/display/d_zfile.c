/* d_zfile.c — the "zfile" display: writes a depth pass (mode "z") as a Pixar zfile, the
 * input MakeShadow turns into a shadow map.  Layout and matrices: zfile.h. */
#include "dspy_driver.h"
#include "zfile.h"

#include <stdio.h>

typedef struct zfile_image {
  gobo_depthmap m;
  char *filename;
} zfile_image;

static PtDspyError zfile_open(PtDspyImageHandle *image, const char *drivername,
                              const char *filename, int width, int height, int paramCount,
                              const UserParameter *parameters, int formatCount,
                              PtDspyDevFormat *format, PtFlagStuff *flagstuff)
{
  (void)drivername, (void)flagstuff;
  if (!filename || !*filename) return PkDspyErrorBadParams;
  zfile_image *im = calloc(1, sizeof *im);
  if (!im) return PkDspyErrorNoMemory;
  PtDspyError e = gobo_depthmap_open(&im->m, "zfile", width, height, paramCount, parameters,
                                     formatCount, format);
  size_t len = strlen(filename) + 1;
  if (e == PkDspyErrorNone && !(im->filename = malloc(len))) e = PkDspyErrorNoMemory;
  if (e != PkDspyErrorNone) {
    free(im->m.z);
    free(im);
    return e;
  }
  memcpy(im->filename, filename, len);
  *image = im;
  return PkDspyErrorNone;
}

static PtDspyError zfile_query(PtDspyImageHandle image, PtDspyQueryType type, int datalen,
                               void *data)
{
  const zfile_image *im = image;
  return gobo_depthmap_query(im ? &im->m : NULL, type, datalen, data);
}

static PtDspyError zfile_data(PtDspyImageHandle image, int xmin, int xmax1, int ymin, int ymax1,
                              int entrysize, const unsigned char *data)
{
  zfile_image *im = image;
  return gobo_depthmap_data(im ? &im->m : NULL, xmin, xmax1, ymin, ymax1, entrysize, data);
}

static PtDspyError zfile_close(PtDspyImageHandle image)
{
  zfile_image *im = image;
  if (!im) return PkDspyErrorBadParams;
  PtDspyError rc = PkDspyErrorNone;
  FILE *f = fopen(im->filename, "wb");
  uint32_t magic = GOBO_ZFILE_MAGIC;
  int16_t wh[2] = {(int16_t)im->m.width, (int16_t)im->m.height};
  size_t npx = (size_t)im->m.width * (size_t)im->m.height;
  if (!f || fwrite(&magic, 4, 1, f) != 1 || fwrite(wh, 2, 2, f) != 2 ||
      fwrite(im->m.NP, 4, 16, f) != 16 || fwrite(im->m.Nl, 4, 16, f) != 16 ||
      fwrite(im->m.z, 4, npx, f) != npx) {
    DspyError("zfile", "%s: cannot write the depth map", im->filename);
    rc = PkDspyErrorNoResource;
  }
  if (f && fclose(f) != 0 && rc == PkDspyErrorNone) {
    DspyError("zfile", "%s: cannot write the depth map", im->filename);
    rc = PkDspyErrorNoResource;
  }
  free(im->m.z);
  free(im->filename);
  free(im);
  return rc;
}

GOBO_DSPY_DRIVER(zfile, zfile_open, zfile_query, zfile_data, zfile_close)
