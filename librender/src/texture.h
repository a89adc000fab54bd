/* texture.h — textures, environments and shadow maps for the shaders, and the Make*
 * requests (texture.c, with OpenImageIO behind a thin C++ adapter).
 *
 * The lookups have libslvm's host signatures (slvm.h, slvm_host) minus the user pointer,
 * so shade.c forwards its host callbacks here.  Names are found on the "texture" search
 * path.  Positions given to render_shadow_lookup are in camera ("current") space; the
 * frame's camera is set with render_textures_camera so a shadow map's own world-to-camera
 * and world-to-screen matrices (stored in the map) can be applied.  Thread-safe: lookups
 * come from every rendering thread at once.
 */
#ifndef GOBO_RENDER_TEXTURE_H
#define GOBO_RENDER_TEXTURE_H

#include "render_int.h"

#include <ri/backend.h>
#include <slvm/slvm.h>

typedef struct render_textures render_textures;

/* NULL only without memory. */
render_textures *render_textures_create(const render_options *opt);
void render_textures_destroy(render_textures *t); /* accepts NULL */
/* ':'-separated folders for texture names ("" or NULL: the current folder only). */
void render_textures_searchpath(render_textures *t, const char *path);
/* The frame's world-to-camera matrix (row vectors, p' = p M). */
void render_textures_camera(render_textures *t, const double world_to_camera[4][4]);

int render_texture_lookup(render_textures *t, const char *name, int nchan,
                          const slvm_texopts *o, int n, const unsigned char *mask,
                          const float *const st[8], float *out);
int render_environment_lookup(render_textures *t, const char *name, int nchan,
                              const slvm_texopts *o, int n, const unsigned char *mask,
                              const float *const dir[4], float *out);
int render_shadow_lookup(render_textures *t, const char *name, const slvm_texopts *o, int n,
                         const unsigned char *mask, const float *const P[4], float *out);
int render_textureinfo(render_textures *t, const char *name, const char *data,
                       slvm_type type, int count, float *f, const char **s);

/* MakeTexture, MakeShadow, MakeLatLongEnvironment, MakeCubeFaceEnvironment (and
   MakeBump when it can): runs the request c; 0, or an error already reported through
   the options' error callback. */
int render_make(render_textures *t, const ri_call *c);

#endif
