// d_shadow.cpp — the "shadow" display: writes a depth pass (mode "z") directly as a shadow
// map (shadowmap.h), ready for shadow() without MakeShadow.
#include "dspy_driver.h"
#include "shadowmap.h"
#include "zfile.h"

#include <new>

namespace {

struct ShadowImage {
  gobo_depthmap m;
  std::string filename;
};

PtDspyError shadow_open(PtDspyImageHandle *image, const char *drivername, const char *filename,
                        int width, int height, int paramCount, const UserParameter *parameters,
                        int formatCount, PtDspyDevFormat *format, PtFlagStuff *flagstuff)
{
  (void)drivername, (void)flagstuff;
  if (!filename || !*filename) return PkDspyErrorBadParams;
  ShadowImage *im = new (std::nothrow) ShadowImage;
  if (!im) return PkDspyErrorNoMemory;
  PtDspyError e = gobo_depthmap_open(&im->m, "shadow", width, height, paramCount, parameters,
                                     formatCount, format);
  if (e != PkDspyErrorNone) {
    free(im->m.z);
    delete im;
    return e;
  }
  im->filename = filename;
  *image = im;
  return PkDspyErrorNone;
}

PtDspyError shadow_query(PtDspyImageHandle image, PtDspyQueryType type, int datalen, void *data)
{
  const ShadowImage *im = static_cast<const ShadowImage *>(image);
  return gobo_depthmap_query(im ? &im->m : nullptr, type, datalen, data);
}

PtDspyError shadow_data(PtDspyImageHandle image, int xmin, int xmax1, int ymin, int ymax1,
                        int entrysize, const unsigned char *data)
{
  ShadowImage *im = static_cast<ShadowImage *>(image);
  return gobo_depthmap_data(im ? &im->m : nullptr, xmin, xmax1, ymin, ymax1, entrysize, data);
}

PtDspyError shadow_close(PtDspyImageHandle image)
{
  ShadowImage *im = static_cast<ShadowImage *>(image);
  if (!im) return PkDspyErrorBadParams;
  std::string err;
  PtDspyError rc = PkDspyErrorNone;
  if (!gobo_shadowmap_write(im->filename, im->m.width, im->m.height, im->m.z, im->m.NP,
                            im->m.Nl, &err)) {
    DspyError("shadow", "%s: %s", im->filename.c_str(), err.c_str());
    rc = PkDspyErrorNoResource;
  }
  free(im->m.z);
  delete im;
  return rc;
}

}  // namespace

GOBO_DSPY_DRIVER(shadow, shadow_open, shadow_query, shadow_data, shadow_close)
