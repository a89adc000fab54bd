// shadowmap.h — writes a shadow map: a float TIFF (OpenEXR when the name ends in .exr) of
// camera-space depths, texture format "Shadow", with the light view's "worldtoscreen" (NP)
// and "worldtocamera" (Nl) matrices (Pixar's TIFF tags 33305 / 33306; zfile.h gives their
// conventions).  C++ (OpenImageIO), inline so the shadow display driver and librender's
// MakeShadow share it without a symbol of their own.
#ifndef GOBO_SHADOWMAP_H
#define GOBO_SHADOWMAP_H

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <sstream>
#include <string>

// The OIIO format of a texture file named path: OpenEXR for .exr, else TIFF whatever the
// extension (.tex, .shd, .tx and none are all TIFF textures for RenderMan).
static inline const char *gobo_texture_format(const std::string &path)
{
  size_t dot = path.rfind('.'), slash = path.rfind('/');
  std::string ext = dot == std::string::npos || (slash != std::string::npos && dot < slash)
                        ? "" : path.substr(dot + 1);
  for (char &c : ext) c = (char)(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  return ext == "exr" ? "openexr" : "tiff";
}

static inline bool gobo_shadowmap_write(const std::string &path, int width, int height,
                                        const float *z, const float NP[16], const float Nl[16],
                                        std::string *err)
{
  OIIO::ImageSpec spec(width, height, 1, OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"Z"};
  spec.z_channel = 0;
  OIIO::ImageBuf buf(spec, (void *)z);
  OIIO::ImageSpec config;
  config.format = OIIO::TypeDesc::FLOAT;
  config.attribute("worldtoscreen", OIIO::TypeDesc::TypeMatrix, NP);
  config.attribute("worldtocamera", OIIO::TypeDesc::TypeMatrix, Nl);
  config.attribute("maketx:fileformatname", gobo_texture_format(path));
  config.attribute("Software", "Gobo librender");
  std::stringstream log;
  if (!OIIO::ImageBufAlgo::make_texture(OIIO::ImageBufAlgo::MakeTxShadow, buf, path, config,
                                        &log)) {
    if (err) *err = OIIO::geterror() + log.str();
    return false;
  }
  return true;
}

#endif
