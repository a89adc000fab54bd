/* offscreen_osmesa.c — `slpreview --offscreen`: the same scene, shading and
 * GL drawing as the window, into an OSMesa buffer, written as an image.
 *
 * app->mesh is drawn as it is (pv_app_shade fills it first).
 * OSMesa has no multisampling: the frame is drawn at twice the size and
 * averaged 2x2 (4 samples per pixel, as the window asks GLFW for).
 */
#include "pv_int.h"

#include <GL/osmesa.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static pv_glproc osmesa_proc(const char *name)
{
    return (pv_glproc)OSMesaGetProcAddress(name);
}

int pv_offscreen_render(pv_app *app, const char *out_path, char *err, size_t errlen)
{
    int w = app->cam.width, h = app->cam.height, W = 2 * w, H = 2 * h;
    int rc = -1;
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24,
                           OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, 0};
    OSMesaContext ctx = OSMesaCreateContextAttribs(attribs, NULL);
    unsigned char *buf = malloc((size_t)W * H * 4), *img = malloc((size_t)W * H * 4);
    unsigned char *out = malloc((size_t)w * h * 4);
    pv_gl *gl = NULL;
    if (!ctx) {
        snprintf(err, errlen, "OSMesa: cannot create a context");
        goto done;
    }
    if (!buf || !img || !out) {
        snprintf(err, errlen, "out of memory for a %dx%d image", w, h);
        goto done;
    }
    if (!OSMesaMakeCurrent(ctx, buf, GL_UNSIGNED_BYTE, W, H)) {
        snprintf(err, errlen, "OSMesa: cannot make the context current");
        goto done;
    }
    gl = pv_gl_create(osmesa_proc, err, errlen);
    if (!gl)
        goto done;
    if (app->verbose)
        fprintf(stderr, "slpreview: OSMesa renderer %s\n", pv_gl_renderer(gl));
    pv_gl_draw(gl, &app->mesh, &app->view, app->scene ? app->mesh.world_to_camera
                                                      : app->cam.world_to_camera, W, H, app->bg);
    pv_gl_read(gl, W, H, img);
    pv_image_downsample(img, w, h, out);
    rc = pv_image_write(out_path, w, h, out, err, errlen);
done:
    pv_gl_destroy(gl);
    if (ctx)
        OSMesaDestroyContext(ctx);
    free(buf);
    free(img);
    free(out);
    return rc;
}
