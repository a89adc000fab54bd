/* camera.c — the camera pipeline: camera -> screen -> NDC -> raster (ri-api §11).
 *
 * RenderMan matrices act on row vectors, p' = p M, so a chain "first A then B" is A B.
 * RiProjection appends the projection to the transforms given before it: as libri's front
 * end composes it, camera->screen = pre-projection CTM x projection (the CTM acts first).
 */
#include "render_int.h"

#include <math.h>
#include <string.h>

void render_mat_identity(double m[4][4])
{
  memset(m, 0, 16 * sizeof(double));
  for (int i = 0; i < 4; i++) m[i][i] = 1;
}

void render_mat_mul(double out[4][4], const double a[4][4], const double b[4][4])
{
  double r[4][4];
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 4; j++) {
      double s = 0;
      for (int k = 0; k < 4; k++) s += a[i][k] * b[k][j];
      r[i][j] = s;
    }
  memcpy(out, r, sizeof r);
}

/* out = a^-1 by Gauss-Jordan with partial pivoting: 0, or -1 when a is singular. */
int render_mat_invert(const double a[4][4], double out[4][4])
{
  double m[4][8];
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 8; j++) m[i][j] = j < 4 ? a[i][j] : (j - 4 == i);
  for (int c = 0; c < 4; c++) {
    int piv = c;
    for (int r = c + 1; r < 4; r++)
      if (fabs(m[r][c]) > fabs(m[piv][c])) piv = r;
    if (fabs(m[piv][c]) < 1e-300) return -1;
    if (piv != c)
      for (int j = 0; j < 8; j++) {
        double t = m[c][j];
        m[c][j] = m[piv][j];
        m[piv][j] = t;
      }
    double d = m[c][c];
    for (int j = 0; j < 8; j++) m[c][j] /= d;
    for (int r = 0; r < 4; r++)
      if (r != c) {
        double f = m[r][c];
        for (int j = 0; j < 8; j++) m[r][j] -= f * m[c][j];
      }
  }
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 4; j++) out[i][j] = m[i][j + 4];
  return 0;
}

void render_mat_from_float(double out[4][4], const float m[4][4])
{
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 4; j++) out[i][j] = m[i][j];
}

double render_mat_xform(const double m[4][4], const double p[3], double out[3])
{
  double r[4];
  for (int j = 0; j < 4; j++) r[j] = p[0] * m[0][j] + p[1] * m[1][j] + p[2] * m[2][j] + m[3][j];
  out[0] = r[0], out[1] = r[1], out[2] = r[2];
  return r[3];
}

static int clampi(int v, int lo, int hi)
{
  return v < lo ? lo : v > hi ? hi : v;
}

int render_camera_init(render_camera *cam, const render_options *opt)
{
  memset(cam, 0, sizeof *cam);
  if (opt->xres <= 0 || opt->yres <= 0 || !(opt->pixel_aspect > 0)) {
    render_msg(opt, RENDER_ERROR, "Format %d %d %g is invalid", opt->xres, opt->yres,
               opt->pixel_aspect);
    return RENDER_EBADARG;
  }
  cam->xres = opt->xres;
  cam->yres = opt->yres;
  cam->pixel_aspect = opt->pixel_aspect;
  cam->frame_aspect = opt->frame_aspect > 0 ? opt->frame_aspect
                                            : opt->xres * opt->pixel_aspect / opt->yres;
  if (opt->screen_set) {
    memcpy(cam->screen, opt->screen, sizeof cam->screen);
  } else if (cam->frame_aspect >= 1) {
    cam->screen[0] = -cam->frame_aspect, cam->screen[1] = cam->frame_aspect;
    cam->screen[2] = -1, cam->screen[3] = 1;
  } else {
    cam->screen[0] = -1, cam->screen[1] = 1;
    cam->screen[2] = -1 / cam->frame_aspect, cam->screen[3] = 1 / cam->frame_aspect;
  }
  double l = cam->screen[0], r = cam->screen[1], b = cam->screen[2], t = cam->screen[3];
  if (r == l || t == b) {
    render_msg(opt, RENDER_ERROR, "ScreenWindow %g %g %g %g is empty", l, r, b, t);
    return RENDER_EBADARG;
  }
  double n = opt->near_clip, f = opt->far_clip;
  if (!(n > 0) || !(f > n)) {
    render_msg(opt, RENDER_ERROR, "Clipping %g %g is invalid", n, f);
    return RENDER_EBADARG;
  }
  cam->near_clip = (float)n;
  cam->far_clip = (float)f;
  cam->projection = opt->projection;

  double proj[4][4];
  render_mat_identity(proj);
  if (opt->projection == RENDER_PROJ_PERSPECTIVE) {
    double fov = opt->fov;
    if (!(fov > 0 && fov < 180)) {
      render_msg(opt, RENDER_ERROR, "perspective fov %g is out of (0, 180)", fov);
      return RENDER_EBADARG;
    }
    double s = tan(fov * RENDER_PI / 360.0);
    memset(proj, 0, sizeof proj);
    proj[0][0] = 1 / s;
    proj[1][1] = 1 / s;
    proj[2][2] = f / (f - n);
    proj[2][3] = 1;
    proj[3][2] = -n * f / (f - n);
  } else if (opt->projection == RENDER_PROJ_ORTHOGRAPHIC) {
    proj[2][2] = 1 / (f - n);
    proj[3][2] = -n / (f - n);
  }
  double pre[4][4];
  render_mat_from_float(pre, opt->pre_projection);
  render_mat_mul(cam->cam_to_screen, pre, proj);

  double sr[4][4];
  render_mat_identity(sr);
  sr[0][0] = cam->xres / (r - l);
  sr[1][1] = -cam->yres / (t - b);
  sr[3][0] = -l * cam->xres / (r - l);
  sr[3][1] = t * cam->yres / (t - b);
  memcpy(cam->screen_to_raster, sr, sizeof sr);
  render_mat_mul(cam->cam_to_raster, cam->cam_to_screen, sr);
  render_mat_from_float(cam->world_to_camera, opt->world_to_camera);
  render_mat_mul(cam->world_to_raster, cam->world_to_camera, cam->cam_to_raster);

  cam->crop_px[0] = clampi((int)ceil(cam->xres * opt->crop[0]), 0, cam->xres - 1);
  cam->crop_px[1] = clampi((int)ceil(cam->xres * opt->crop[1] - 1), 0, cam->xres - 1);
  cam->crop_px[2] = clampi((int)ceil(cam->yres * opt->crop[2]), 0, cam->yres - 1);
  cam->crop_px[3] = clampi((int)ceil(cam->yres * opt->crop[3] - 1), 0, cam->yres - 1);
  if (cam->crop_px[1] < cam->crop_px[0] || cam->crop_px[3] < cam->crop_px[2]) {
    render_msg(opt, RENDER_ERROR, "CropWindow %g %g %g %g is empty", opt->crop[0],
               opt->crop[1], opt->crop[2], opt->crop[3]);
    return RENDER_EBADARG;
  }

  if (opt->projection == RENDER_PROJ_PERSPECTIVE && opt->fstop > 0 && opt->fstop < 1e30f &&
      opt->focal_length > 0 && opt->focal_distance > 0) {
    cam->lens_radius = opt->focal_length / (2 * opt->fstop);
    cam->focal_distance = opt->focal_distance;
    cam->coc_raster[0] = (float)(cam->lens_radius * cam->cam_to_raster[0][0]);
    cam->coc_raster[1] = (float)(cam->lens_radius * cam->cam_to_raster[1][1]);
  }
  cam->shutter[0] = opt->shutter[0];
  cam->shutter[1] = opt->shutter[1];
  return RENDER_OK;
}

int render_camera_project(const render_camera *cam, const float p[3], float out[3])
{
  double q[3] = {p[0], p[1], p[2]}, r[3];
  double w = render_mat_xform(cam->cam_to_raster, q, r);
  if (cam->projection == RENDER_PROJ_PERSPECTIVE && !(w > 0)) return 0;
  if (w == 0) return 0;
  out[0] = (float)(r[0] / w);
  out[1] = (float)(r[1] / w);
  out[2] = p[2];
  return 1;
}
