/* Front-end state machine: blocks and modes, copy-on-write attributes,
   transforms and coordinate systems, handles, motion, objects, errors. */
#include "testutil.h"
#include "recorder.h"
#include "front.h"

#include <math.h>

static void near3(const RtFloat *p, double x, double y, double z)
{
  assert_true(fabs(p[0] - x) < 1e-5 && fabs(p[1] - y) < 1e-5 && fabs(p[2] - z) < 1e-5);
}

static void test_hello_sphere(void **st)
{
  (void)st;
  rec_reset(0);
  RiBegin("recorder");
  RiWorldBegin();
  RiSphere(1.0f, -1.0f, 1.0f, 360.0f, RI_NULL);
  RiWorldEnd();
  RiEnd();
  assert_int_equal(rec_nerrors, 0);
  int i = rec_find(GOBO_REQ_Sphere, 0);
  assert_true(i >= 0);
  assert_int_equal(rec_log[i].nargs, 4);
  assert_true(rec_log[i].f0 == 1.0f);
  assert_int_equal(rec_log[i].count[GOBO_CLASS_VARYING], 4);
  assert_true(rec_find(GOBO_REQ_WorldBegin, 0) >= 0);
  assert_true(rec_find(GOBO_REQ_WorldEnd, 0) >= 0);
  assert_null(RiGetContext());
}

static void test_nesting_errors(void **st)
{
  (void)st;
  rec_reset(0);
  RiSphere(1, -1, 1, 360, RI_NULL); /* before RiBegin */
  assert_int_equal(rec_errors[0], RIE_NOTSTARTED);
  RiBegin("recorder");
  RiSphere(1, -1, 1, 360, RI_NULL); /* outside World */
  assert_int_equal(RiLastError, RIE_NOTPRIMS);
  RiWorldEnd();
  assert_int_equal(RiLastError, RIE_NESTING);
  assert_int_equal(rec_last_severity, RIE_ERROR);
  RiSolidBegin("union"); /* outside World */
  assert_int_equal(RiLastError, RIE_NOTPRIMS);
  RiWorldBegin();
  RiFormat(10, 10, 1); /* option inside World */
  assert_int_equal(RiLastError, RIE_NOTOPTIONS);
  assert_int_equal(rec_last_severity, RIE_ERROR);
  RiImager("background", RI_NULL); /* except Imager: PRMan files do it */
  assert_int_equal(rec_last_severity, RIE_WARNING);
  RiFrameBegin(1);
  assert_int_equal(RiLastError, RIE_NESTING);
  RiAttributeBegin();
  RiTransformBegin();
  RiAttributeEnd(); /* overlapping blocks */
  assert_int_equal(RiLastError, RIE_NESTING);
  RiTransformEnd();
  RiAttributeEnd();
  RiSolidBegin("frobnicate");
  assert_int_equal(RiLastError, RIE_BADSOLID);
  RiSolidEnd(); /* its SolidBegin was rejected */
  assert_int_equal(RiLastError, RIE_NESTING);
  RiMotionBegin(2, 0.0, 1.0);
  RiSides(1); /* not a moving request */
  assert_int_equal(RiLastError, RIE_BADMOTION);
  RiTranslate(1, 0, 0);
  RiTranslate(2, 0, 0);
  RiMotionEnd();
  RiWorldEnd();
  int n = rec_nerrors;
  RiEnd();
  assert_int_equal(rec_nerrors, n); /* balanced at the end */
  /* none of the rejected calls reached the backend */
  assert_int_equal(rec_find(GOBO_REQ_Sphere, 0), -1);
  assert_int_equal(rec_find(GOBO_REQ_Format, 0), -1);
  assert_int_equal(rec_find(GOBO_REQ_FrameBegin, 0), -1);
  assert_int_equal(rec_find(GOBO_REQ_Sides, 0), -1);
}

static void test_ranges(void **st)
{
  (void)st;
  rec_reset(0);
  RiBegin("recorder");
  RiClipping(0, 10);
  assert_int_equal(RiLastError, RIE_RANGE);
  RiClipping(2, 1);
  assert_int_equal(RiLastError, RIE_RANGE);
  RiCropWindow(0.5f, 0.25f, 0, 1);
  assert_int_equal(RiLastError, RIE_RANGE);
  RiScreenWindow(1, 1, -1, 1);
  assert_int_equal(RiLastError, RIE_RANGE);
  RiShutter(1, 0);
  assert_int_equal(RiLastError, RIE_RANGE);
  RiPixelFilter(RiGaussianFilter, 0, 2);
  assert_int_equal(RiLastError, RIE_RANGE);
  RiExposure(1, 0);
  assert_int_equal(RiLastError, RIE_RANGE);
  RiShadingRate(0);
  assert_int_equal(RiLastError, RIE_RANGE);
  int n = rec_nerrors;
  RiClipping(0.1f, RI_INFINITY);
  RiCropWindow(0, 0.5f, 0.25f, 1);
  RiShutter(0, 1);
  RiPixelFilter(RiCatmullRomFilter, 4, 4);
  RiDepthOfField(RI_INFINITY, 0, 0); /* pinhole, as the reader gives "DepthOfField" */
  assert_int_equal(rec_nerrors, n);
  int i = rec_find(GOBO_REQ_PixelFilter, 0);
  assert_true(i >= 0);
  assert_string_equal(rec_log[i].s0, "catmull-rom");
  RiEnd();
  assert_int_equal(rec_find(GOBO_REQ_Clipping, 1), -1); /* the bad ones did not go through */
}

static void test_filters(void **st)
{
  (void)st;
  assert_true(RiBoxFilter(0.3f, -0.7f, 2, 2) == 1.0f);
  assert_true(fabs(RiGaussianFilter(0, 0, 2, 2) - 1) < 1e-6);
  assert_true(fabs(RiGaussianFilter(1, 0, 2, 2) - exp(-2.0)) < 1e-6);
  assert_true(fabs(RiTriangleFilter(0.5f, 0, 2, 2) - 0.5) < 1e-6);
  assert_true(RiTriangleFilter(1.5f, 0, 2, 2) == 0);
  assert_true(fabs(RiCatmullRomFilter(0, 0, 4, 4) - 2) < 1e-6);
  assert_true(RiCatmullRomFilter(2, 0, 4, 4) == 0);
  assert_true(fabs(RiCatmullRomFilter(1, 0, 4, 4)) < 1e-6);
  assert_true(fabs(RiSincFilter(0, 0, 4, 4) - 1) < 1e-6);
  assert_true(fabs(RiSincFilter(3.14159265f, 0, 8, 8)) < 1e-5);
  /* the standard bases and their steps */
  assert_true(RiBezierBasis[0][0] == -1 && RiBezierBasis[3][0] == 1);
  assert_true(fabs(RiBSplineBasis[3][1] - 2.0 / 3) < 1e-7);
  assert_int_equal(RI_BEZIERSTEP, 3);
  assert_int_equal(RI_HERMITESTEP, 2);
  assert_int_equal(RI_POWERSTEP, 4);
  assert_string_equal(RI_NDC, "NDC");
  assert_string_equal(RI_CS, "Cs");
}

static void test_frames(void **st)
{
  (void)st;
  rec_reset(0);
  RiBegin("recorder");
  RtString path = "/tmp:&";
  RiFrameBegin(1);
  RiOption("searchpath", "string archive", &path, RI_NULL);
  assert_string_equal(ri_search_path("archive"), "/tmp:&");
  RiWorldBegin();
  RiWorldEnd();
  RiFrameEnd();
  assert_null(ri_search_path("archive")); /* options are per frame */
  RiFrameBegin(2);
  RiFrameBegin(3); /* frames do not nest */
  assert_int_equal(RiLastError, RIE_NESTING);
  RiFrameEnd();
  RiEnd();
  int i = rec_find(GOBO_REQ_FrameBegin, 1);
  assert_true(i >= 0);
  assert_int_equal(rec_log[i].i0, 2);
}

static void test_copy_on_write(void **st)
{
  (void)st;
  rec_reset(0);
  RiBegin("recorder");
  RiWorldBegin();
  ri_state *s1 = ri_state_current();
  long copies = ri_attrs_copies;
  RiAttributeBegin();
  ri_state *s2 = ri_state_current();
  assert_ptr_equal(s1, s2); /* a push copies nothing */
  RiAttributeBegin();
  RiTransformBegin();
  RiTransformEnd();
  RiAttributeEnd();
  assert_int_equal(ri_attrs_copies, copies);
  ri_state *s3 = ri_state_current();
  assert_ptr_equal(s1, s3);
  RtColor red = {1, 0, 0};
  RiColor(red);
  assert_int_equal(ri_attrs_copies, copies + 1);
  RiSides(1);
  RiShadingRate(4);
  assert_int_equal(ri_attrs_copies, copies + 1); /* unshared now: changed in place */
  ri_state *s4 = ri_state_current();
  assert_ptr_not_equal(s4, s1);
  near3(ri_state_color(s4, NULL), 1, 0, 0);
  near3(ri_state_color(s1, NULL), 1, 1, 1); /* the old snapshot is untouched */
  assert_int_equal(ri_state_sides(s4), 1);
  assert_int_equal(ri_state_sides(s1), 2);
  RiAttributeEnd();
  ri_state *s5 = ri_state_current();
  assert_ptr_equal(s5->attrs, s1->attrs); /* restored, not rebuilt */
  assert_true(ri_state_shading_rate(s5) == 1.0f);
  ri_state_unref(s1);
  ri_state_unref(s2);
  ri_state_unref(s3);
  ri_state_unref(s4);
  ri_state_unref(s5);
  RiWorldEnd();
  RiEnd();
  assert_int_equal(rec_nerrors, 0);
}

static void test_transforms(void **st)
{
  (void)st;
  rec_reset(0);
  RiBegin("recorder");
  RiTranslate(0, 0, 5); /* world -> camera */
  RiWorldBegin();
  RiTranslate(1, 2, 3);
  RiTransformBegin();
  RiScale(2, 2, 2);
  RiRotate(90, 0, 0, 1);
  RiTransformEnd();
  ri_state *s = ri_state_current();
  const RtFloat *m = ri_state_ctm(s);
  near3(m + 12, 1, 2, 3);
  near3(ri_state_world_to_camera(s) + 12, 0, 0, 5);
  ri_state_unref(s);

  RtPoint p[1] = {{0, 0, 0}};
  assert_non_null(RiTransformPoints("object", "world", 1, p));
  near3(p[0], 1, 2, 3);
  p[0][0] = p[0][1] = p[0][2] = 0;
  RiTransformPoints("object", "camera", 1, p);
  near3(p[0], 1, 2, 8);
  RiTransformPoints("camera", "object", 1, p);
  near3(p[0], 0, 0, 0);

  /* rotation: 90 degrees about z takes x to y */
  RiIdentity();
  RiRotate(90, 0, 0, 1);
  p[0][0] = 1; p[0][1] = 0; p[0][2] = 0;
  RiTransformPoints("object", "world", 1, p);
  near3(p[0], 0, 1, 0);

  /* skew 45 degrees: y axis tilts toward x (ri-api.md §8) */
  RiIdentity();
  RiTranslate(NAN, 0, 0); /* refused: the CTM stays finite */
  assert_int_equal(RiLastError, RIE_RANGE);
  RiSkew(45, 0, 1, 0, 1, 0, 0);
  p[0][0] = 0; p[0][1] = 1; p[0][2] = 0;
  RiTransformPoints("object", "world", 1, p);
  near3(p[0], 1, 1, 0);

  /* named systems */
  RiIdentity();
  RiTranslate(5, 0, 0);
  RiCoordinateSystem("five");
  RiIdentity();
  p[0][0] = p[0][1] = p[0][2] = 0;
  RiTransformPoints("five", "world", 1, p);
  near3(p[0], 5, 0, 0);
  RiAttributeBegin();
  RiTranslate(0, 7, 0);
  RiScopedCoordinateSystem("seven");
  RiAttributeEnd();
  RiAttributeBegin();
  RiCoordSysTransform("five");
  p[0][0] = p[0][1] = p[0][2] = 0;
  RiTransformPoints("object", "world", 1, p);
  near3(p[0], 5, 0, 0);
  RiAttributeEnd();
  RiAttributeBegin();
  RiTranslate(0, 0, 1);
  RiScopedCoordinateSystem("up");
  RiSphere(1, -1, 1, 360, RI_NULL);
  ri_state *sp = ri_state_current();
  RtFloat sm[16];
  assert_int_equal(ri_state_space(sp, "up", sm), 0);
  near3(sm + 12, 0, 0, 6); /* z 1 in world, world is at z 5 in camera */
  assert_int_equal(ri_state_space(sp, "five", sm), 0);
  near3(sm + 12, 5, 0, 5);
  assert_int_equal(ri_state_space(sp, "object", sm), 0);
  near3(sm + 12, 0, 0, 6);
  assert_int_equal(ri_state_space(sp, "nowhere", sm), -1);
  RiAttributeEnd();
  assert_int_equal(ri_state_space(sp, "up", sm), 0); /* the snapshot keeps its scope */
  ri_state_unref(sp);
  assert_null(RiTransformPoints("seven", "world", 1, p)); /* scoped: gone */
  assert_int_equal(RiLastError, RIE_BADTOKEN);
  assert_null(RiTransformPoints("nowhere", "world", 1, p));
  RiCoordSysTransform("nowhere");
  assert_int_equal(RiLastError, RIE_BADTOKEN);
  RiWorldEnd();
  RiEnd();
}

static void test_screen_spaces(void **st)
{
  (void)st;
  rec_reset(0);
  RiBegin("recorder");
  RiFormat(200, 100, 1);
  RtFloat fov = 90;
  RiProjection("perspective", "fov", &fov, RI_NULL);
  RiWorldBegin();
  /* a point on the axis at depth 2 projects to the screen centre, the
     raster centre (100, 50) */
  RtPoint p[1] = {{0, 0, 2}};
  assert_non_null(RiTransformPoints("camera", "raster", 1, p));
  near3(p[0], 100, 50, p[0][2]);
  RtPoint q[1] = {{0, 0, 2}};
  RiTransformPoints("camera", "NDC", 1, q);
  near3(q[0], 0.5, 0.5, q[0][2]);
  RiWorldEnd();
  RiEnd();
  assert_int_equal(rec_nerrors, 0);
}

static void test_light_handles(void **st)
{
  (void)st;
  rec_reset(0);
  RiBegin("recorder");
  RiWorldBegin();
  RtLightHandle a = RiLightSource("ambientlight", RI_NULL);
  RtLightHandle b = RiLightSource("pointlight", RI_NULL);
  assert_non_null(a);
  assert_non_null(b);
  assert_ptr_not_equal(a, b);
  ri_state *s = ri_state_current();
  assert_int_equal(ri_state_light_count(s), 2);
  assert_string_equal(ri_state_light(s, 1)->name, "pointlight");
  ri_state_unref(s);
  RiAttributeBegin();
  RiIlluminate(a, RI_FALSE);
  s = ri_state_current();
  assert_int_equal(ri_state_light_count(s), 1);
  ri_state_unref(s);
  RiAttributeEnd(); /* the light list is an attribute */
  s = ri_state_current();
  assert_int_equal(ri_state_light_count(s), 2);
  ri_state_unref(s);

  /* RIB-style handles: numbers and strings, "1" == 1 */
  ri_arg la[2];
  memset(la, 0, sizeof la);
  la[0].n = la[1].n = 1;
  la[0].s = "spotlight";
  la[1].s = "key";
  assert_int_equal(ri_dispatch(GOBO_REQ_LightSource, la, 2, 0, NULL), RIE_NOERROR);
  la[1].s = NULL;
  la[1].i = 7;
  assert_int_equal(ri_dispatch(GOBO_REQ_LightSource, la, 2, 0, NULL), RIE_NOERROR);
  ri_arg il[2];
  memset(il, 0, sizeof il);
  il[0].n = il[1].n = 1;
  il[0].s = "key";
  il[1].i = 0;
  assert_int_equal(ri_dispatch(GOBO_REQ_Illuminate, il, 2, 0, NULL), RIE_NOERROR);
  il[0].s = "7";
  assert_int_equal(ri_dispatch(GOBO_REQ_Illuminate, il, 2, 0, NULL), RIE_NOERROR);
  s = ri_state_current();
  assert_int_equal(ri_state_light_count(s), 2);
  ri_state_unref(s);
  il[0].s = "nosuch";
  assert_int_equal(ri_dispatch(GOBO_REQ_Illuminate, il, 2, 0, NULL), RIE_BADHANDLE);
  RiWorldEnd();
  RiIlluminate(a, RI_TRUE); /* died with the world */
  assert_int_equal(RiLastError, RIE_BADHANDLE);
  RiEnd();
  int i = rec_find(GOBO_REQ_LightSource, 2);
  assert_true(i >= 0);
  assert_string_equal(rec_log[i].s0, "spotlight");
}

static void test_objects_expanded(void **st)
{
  (void)st;
  rec_reset(GOBO_BACKEND_EXPAND_OBJECTS);
  RiBegin("recorder");
  RiWorldBegin();
  RtObjectHandle h = RiObjectBegin();
  RiAttributeBegin();
  RiSphere(1, -1, 1, 360, RI_NULL);
  RiAttributeEnd();
  RiDisk(0, 1, 360, RI_NULL);
  RiObjectEnd();
  assert_non_null(h);
  assert_int_equal(rec_find(GOBO_REQ_Sphere, 0), -1); /* retained, not drawn */
  RtColor green = {0, 1, 0};
  RiColor(green);
  RiObjectInstance(h);
  RiTranslate(1, 0, 0);
  RiObjectInstance(h);
  RiWorldEnd();
  RiEnd();
  assert_int_equal(rec_nerrors, 0);
  int a = rec_find(GOBO_REQ_Sphere, 0), b = rec_find(GOBO_REQ_Sphere, 1);
  assert_true(a >= 0 && b >= 0);
  assert_int_equal(rec_find(GOBO_REQ_Sphere, 2), -1);
  assert_true(rec_find(GOBO_REQ_Disk, 1) >= 0);
  assert_int_equal(rec_find(GOBO_REQ_ObjectBegin, 0), -1);
  assert_int_equal(rec_find(GOBO_REQ_ObjectInstance, 0), -1);
  /* each instance sees the attributes and transform at instancing */
  near3(ri_state_color(rec_log[a].state, NULL), 0, 1, 0);
  near3(ri_state_ctm(rec_log[b].state) + 12, 1, 0, 0);
}

static void test_objects_passed(void **st)
{
  (void)st;
  rec_reset(0);
  RiBegin("recorder");
  RiWorldBegin();
  RtObjectHandle h = RiObjectBegin();
  RiSphere(1, -1, 1, 360, RI_NULL);
  RiObjectEnd();
  RiObjectInstance(h);
  RiObjectInstance((RtObjectHandle)&h); /* not a handle */
  assert_int_equal(RiLastError, RIE_BADHANDLE);
  RiWorldEnd();
  RiEnd();
  assert_true(rec_find(GOBO_REQ_ObjectBegin, 0) >= 0);
  assert_true(rec_find(GOBO_REQ_Sphere, 0) > rec_find(GOBO_REQ_ObjectBegin, 0));
  assert_true(rec_find(GOBO_REQ_ObjectEnd, 0) >= 0);
  int i = rec_find(GOBO_REQ_ObjectInstance, 0);
  assert_true(i >= 0);
  assert_int_equal(rec_log[i].i0, rec_log[rec_find(GOBO_REQ_ObjectBegin, 0)].i0);
  assert_int_equal(rec_find(GOBO_REQ_ObjectInstance, 1), -1);
}

static void test_motion(void **st)
{
  (void)st;
  rec_reset(0);
  RiBegin("recorder");
  RiWorldBegin();
  RiMotionBegin(3, 0.0, 0.5, 1.0);
  RiTranslate(1, 0, 0);
  RiTranslate(2, 0, 0);
  RiTranslate(3, 0, 0);
  RiMotionEnd();
  assert_int_equal(rec_nerrors, 0);
  int i = rec_find(GOBO_REQ_Translate, 0);
  assert_true(i >= 0);
  assert_int_equal(rec_log[i].nkeys, 3);
  assert_true(rec_log[i].f0 == 1.0f);
  assert_int_equal(rec_find(GOBO_REQ_Translate, 1), -1);
  assert_int_equal(rec_find(GOBO_REQ_MotionBegin, 0), -1);
  ri_state *s = ri_state_current();
  near3(ri_state_ctm(s) + 12, 1, 0, 0); /* the state takes t0 */
  const RtFloat *times, *keys;
  assert_int_equal(ri_state_ctm_keys(s, &times, &keys), 3);
  assert_true(times[1] == 0.5f);
  near3(keys + 16 + 12, 2, 0, 0);
  near3(keys + 32 + 12, 3, 0, 0);
  ri_state_unref(s);
  RiTranslate(0, 1, 0); /* a static one moves every key */
  s = ri_state_current();
  assert_int_equal(ri_state_ctm_keys(s, &times, &keys), 3);
  near3(keys + 32 + 12, 3, 1, 0);
  ri_state_unref(s);
  RiTransformBegin();
  RiIdentity();
  s = ri_state_current();
  assert_int_equal(ri_state_ctm_keys(s, &times, &keys), 1);
  assert_null(times);
  ri_state_unref(s);
  RiTransformEnd();
  s = ri_state_current();
  assert_int_equal(ri_state_ctm_keys(s, &times, &keys), 3); /* restored */
  ri_state_unref(s);

  RiMotionBegin(2, 0.0, 1.0);
  RiTranslate(1, 0, 0);
  RiScale(1, 1, 1); /* another kind */
  assert_int_equal(RiLastError, RIE_BADMOTION);
  RiMotionEnd();
  assert_int_equal(RiLastError, RIE_BADMOTION); /* one key short */
  RiMotionBegin(2, 1.0, 0.5);
  assert_int_equal(RiLastError, RIE_BADMOTION);
  RiMotionBegin(2, 0.0, 1.0);
  RiSphere(1, -1, 1, 360, RI_NULL);
  RiSphere(2, -2, 2, 360, RI_NULL);
  RiMotionEnd();
  i = rec_find(GOBO_REQ_Sphere, 0);
  assert_true(i >= 0);
  assert_int_equal(rec_log[i].nkeys, 2);
  RiWorldEnd();
  RiEnd();
}

static void test_errors(void **st)
{
  (void)st;
  rec_reset(0);
  RiBegin("recorder");
  ri_set_position("scene.rib", 12, 0, -1);
  RiWorldEnd();
  assert_int_equal(RiLastError, RIE_NESTING);
  assert_true(strncmp(rec_last_msg, "scene.rib:12: ", 14) == 0);
  ri_set_position("scene.rib", 12, 7, -1); /* ASCII RIB: line and column */
  RiWorldEnd();
  assert_true(strncmp(rec_last_msg, "scene.rib:12:7: ", 16) == 0);
  ri_set_position("scene.rib", 0, 0, 345);
  RiAttributeEnd();
  assert_non_null(strstr(rec_last_msg, "byte 345"));
  ri_set_position(NULL, 0, 0, -1);
  RiErrorHandler(RiErrorIgnore);
  RiWorldEnd(); /* ignored, but still recorded as the last error */
  assert_int_equal(RiLastError, RIE_NESTING);
  int n = rec_nerrors;
  RiTransformEnd();
  assert_int_equal(rec_nerrors, n);
  /* the handler choice reaches the backend by name */
  int i = rec_find(GOBO_REQ_ErrorHandler, 0);
  assert_true(i >= 0);
  assert_string_equal(rec_log[i].s0, "ignore");
  RiEnd();
}

static void test_contexts(void **st)
{
  (void)st;
  rec_reset(0);
  RiBegin("recorder");
  RtContextHandle c1 = RiGetContext();
  RiWorldBegin();
  RiBegin("recorder");
  RtContextHandle c2 = RiGetContext();
  assert_ptr_not_equal(c1, c2);
  RiSphere(1, -1, 1, 360, RI_NULL); /* c2 is not in a world */
  assert_int_equal(RiLastError, RIE_NOTPRIMS);
  RiContext(c1);
  RiErrorHandler(rec_handler);
  int n = rec_nerrors;
  RiSphere(1, -1, 1, 360, RI_NULL); /* c1 is */
  assert_int_equal(rec_nerrors, n);
  RiWorldEnd();
  RiEnd();
  RiContext(c2);
  RiEnd();
  assert_null(RiGetContext());
  RiContext(c1); /* ended: refused */
  assert_int_equal(RiLastError, RIE_BADHANDLE);
  assert_null(RiGetContext());
}

static void test_conditionals(void **st)
{
  (void)st;
  rec_reset(0);
  RiBegin("recorder");
  RiWorldBegin();
  RiIfBegin("0");
  RiSphere(1, -1, 1, 360, RI_NULL);
  RiIfBegin("1");
  RiSphere(2, -1, 1, 360, RI_NULL);
  RiIfEnd();
  RiElseIf("1");
  RiDisk(0, 1, 360, RI_NULL);
  RiElse();
  RiCone(1, 1, 360, RI_NULL);
  RiIfEnd();
  RiWorldEnd();
  RiEnd();
  assert_int_equal(rec_nerrors, 0);
  assert_int_equal(rec_find(GOBO_REQ_Sphere, 0), -1);
  assert_true(rec_find(GOBO_REQ_Disk, 0) >= 0);
  assert_int_equal(rec_find(GOBO_REQ_Cone, 0), -1);

  /* expressions over user options, the frame number, regular expressions */
  static const struct { const char *cond; int want; } cases[] = {
    {"$pass == 'beauty'", 1}, {"$pass == \"shadow\"", 0}, {"$user:pass != 'x'", 1},
    {"${pass} =~ 'bea.*'", 1}, {"match('^sha', $pass)", 0}, {"defined(pass)", 1},
    {"defined(nosuch)", 0}, {"!defined(nosuch) && $Frame == 3", 1}, {"$Frame >= 4", 0},
    {"$level > 1.5 || 0", 1}, {"$level < 2", 0}, {"concat($pass, '-', $Frame) == 'beauty-3'", 1},
    {"(1 && (0 || true))", 1}, {"false", 0}, {"$nosuch", 0}, {"'0'", 0},
  };
  rec_reset(0);
  RiBegin("recorder");
  RtString pass = "beauty";
  RtInt level = 2;
  RiOption("user", "string pass", &pass, "integer level", &level, RI_NULL);
  RiFrameBegin(3);
  RiWorldBegin();
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    int before = rec_n;
    RiIfBegin((RtString)cases[k].cond);
    RiSphere(1, -1, 1, 360, RI_NULL);
    RiIfEnd();
    if ((rec_n > before) != cases[k].want)
      fail_msg("condition %s: expected %d", cases[k].cond, cases[k].want);
  }
  assert_int_equal(rec_nerrors, 0);
  int want = 0;
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++)
    want += cases[k].want;
  assert_int_equal(rec_find(GOBO_REQ_Sphere, want - 1) >= 0, 1);
  assert_int_equal(rec_find(GOBO_REQ_Sphere, want), -1);
  RiIfBegin("$pass ==");
  assert_int_equal(RiLastError, RIE_SYNTAX);
  RiSphere(1, -1, 1, 360, RI_NULL); /* a bad condition is false */
  RiIfEnd();
  RiIfEnd(); /* one too many */
  assert_int_equal(RiLastError, RIE_NESTING);
  RiWorldEnd();
  RiFrameEnd();
  RiEnd();
}

static void test_request_table(void **st)
{
  (void)st;
  assert_int_equal(ri_request_find("Sphere", -1), GOBO_REQ_Sphere);
  assert_int_equal(ri_request_find("WorldBeginX", 10), GOBO_REQ_WorldBegin);
  assert_int_equal(ri_request_find("World", -1), -1);
  assert_int_equal(ri_request_find("sphere", -1), -1);
  for (int i = 0; i < GOBO_REQ_COUNT; i++) {
    assert_int_equal(ri_request_find(ri_requests[i].name, -1), i);
    const char *s = ri_requests[i].shape;
    for (const char *p = s; *p; p++) {
      assert_non_null(strchr("fisFISMBcpbhLP", *p));
      if (*p == 'P')
        assert_int_equal(p[1], '\0'); /* P only last */
    }
  }
}

static void test_inline_archives(void **st)
{
  (void)st;
  rec_reset(0);
  RiBegin("recorder");
  RiArchiveBegin("unit", RI_NULL);
  RiSphere(1, -1, 1, 360, RI_NULL); /* outside World: checked when read */
  RiArchiveEnd();
  assert_int_equal(rec_nerrors, 0);
  assert_int_equal(rec_find(GOBO_REQ_Sphere, 0), -1);
  RiWorldBegin();
  RiReadArchive("unit", NULL, RI_NULL);
  RiTranslate(1, 0, 0);
  RiReadArchive("unit", NULL, RI_NULL);
  RiWorldEnd();
  RiEnd();
  assert_int_equal(rec_nerrors, 0);
  assert_true(rec_find(GOBO_REQ_Sphere, 1) >= 0);
  assert_int_equal(rec_find(GOBO_REQ_ArchiveBegin, 0), -1);
  assert_int_equal(rec_find(GOBO_REQ_ReadArchive, 0), -1);

  /* a writer-like backend keeps the structure */
  rec_reset(GOBO_BACKEND_PASS_ARCHIVES);
  RiBegin("recorder");
  RiArchiveBegin("unit", RI_NULL);
  RiSphere(1, -1, 1, 360, RI_NULL);
  RiArchiveEnd();
  RiReadArchive("unit", NULL, RI_NULL);
  RiEnd();
  assert_true(rec_find(GOBO_REQ_ArchiveBegin, 0) >= 0);
  assert_true(rec_find(GOBO_REQ_ReadArchive, 0) >= 0);
}

static void test_read_archive_file(void **st)
{
  (void)st;
  const char *path = tu_temp_path(".rib");
  const char *text = "AttributeBegin\nSurface \"matte\"\nSphere 2 -2 2 360\nAttributeEnd\n";
  assert_int_equal(tu_write_file(path, text, strlen(text)), 0);
  char dir[512], base[256];
  snprintf(dir, sizeof dir, "%s", path);
  char *slash = strrchr(dir, '/');
  assert_non_null(slash);
  snprintf(base, sizeof base, "%s", slash + 1);
  *slash = 0;
  rec_reset(0);
  RiBegin("recorder");
  RtString sp = dir;
  RiOption("searchpath", "string archive", &sp, RI_NULL);
  RtString sp2 = "/nonexistent:&";
  RiOption("searchpath", "string archive", &sp2, RI_NULL);
  char want[600];
  snprintf(want, sizeof want, "/nonexistent:%s", dir);
  assert_string_equal(ri_search_path("archive"), want);
  RiWorldBegin();
  RiReadArchive(base, NULL, RI_NULL);
  RiReadArchive("no-such-archive.rib", NULL, RI_NULL);
  assert_int_equal(RiLastError, RIE_NOFILE);
  RiWorldEnd();
  RiEnd();
  int i = rec_find(GOBO_REQ_Sphere, 0);
#ifdef GOBO_HAVE_RIB_READER
  assert_true(i >= 0);
  assert_true(rec_log[i].f0 == 2.0f);
  assert_string_equal(ri_state_shader(rec_log[i].state, GOBO_SLOT_SURFACE)->name, "matte");
#else
  (void)i;
#endif
  remove(path);
}

static int subdivided, freed;
static void my_subdiv(RtPointer data, RtFloat detail)
{
  (void)data;
  assert_true(detail == RI_INFINITY);
  subdivided++;
  RiSphere(1, -1, 1, 360, RI_NULL);
}
static void my_free(RtPointer data)
{
  (void)data;
  freed++;
}

static void test_procedural(void **st)
{
  (void)st;
  rec_reset(0);
  RiBegin("null");
  RiWorldBegin();
  RtBound b = {-1, 1, -1, 1, -1, 1};
  RiProcedural(NULL, b, my_subdiv, my_free);
  RiWorldEnd();
  RiEnd();
  /* no backend entry for Procedural: expanded at once, then freed */
  assert_int_equal(subdivided, 1);
  assert_int_equal(freed, 1);
  assert_int_equal(rec_nerrors, 0);

  /* retained in an object: expanded per instance, freed once with the object */
  RiBegin("null");
  RiWorldBegin();
  RtObjectHandle h = RiObjectBegin();
  RiProcedural(NULL, b, my_subdiv, my_free);
  RiObjectEnd();
  RiObjectInstance(h);
  RiObjectInstance(h);
  assert_int_equal(subdivided, 3);
  assert_int_equal(freed, 1);
  RiWorldEnd(); /* the object dies with the world */
  assert_int_equal(freed, 2);
  RiEnd();
  assert_int_equal(rec_nerrors, 0);
}

static void test_more_errors(void **st)
{
  (void)st;
  rec_reset(0);
  RiBegin("recorder");
  RiWorldBegin();
  RiObjectBegin();
  RiObjectBegin();
  assert_int_equal(RiLastError, RIE_NESTING);
  RiObjectEnd();
  RiObjectEnd();
  assert_int_equal(RiLastError, RIE_NESTING);
  RtInt nc[1] = {1}, ord[1] = {2}, n[1] = {2};
  RtFloat knot[4] = {0, 0, 1, 1}, mn[1] = {0}, mx[1] = {1}, uvw[2] = {0, 1};
  int e = rec_nerrors;
  RiTrimCurve(1, nc, ord, knot, mn, mx, n, uvw, uvw, uvw);
  assert_int_equal(rec_nerrors, e);
  RtInt badn[1] = {1};
  RiTrimCurve(1, nc, ord, knot, mn, mx, badn, uvw, uvw, uvw); /* fewer points than order */
  assert_int_equal(RiLastError, RIE_CONSISTENCY);
  RiSides(3);
  assert_int_equal(RiLastError, RIE_RANGE);
  RiOrientation("sideways");
  assert_int_equal(RiLastError, RIE_BADTOKEN);
  RiOrientation("inside");
  ri_state *s = ri_state_current();
  assert_int_equal(ri_state_orientation_inside(s), 1);
  ri_state_unref(s);
  RiReverseOrientation();
  s = ri_state_current();
  assert_int_equal(ri_state_orientation_inside(s), 0);
  ri_state_unref(s);
  RiScale(1, 1, -1); /* handedness flips: "rh" now means the default side */
  RiOrientation("rh");
  s = ri_state_current();
  assert_int_equal(ri_state_orientation_inside(s), 0);
  ri_state_unref(s);
  RtBasis odd = {{1, 2, 3, 4}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
  RiBasis(NULL, 1, RiBezierBasis, 3); /* refused, no crash */
  assert_int_equal(RiLastError, RIE_BADTOKEN);
  RiTransform(NULL);
  assert_int_equal(RiLastError, RIE_CONSISTENCY);
  RiColor(NULL);
  assert_int_equal(RiLastError, RIE_CONSISTENCY);
  assert_null(RiTransformPoints("object", "world", 2, NULL));
  RiPointsPolygons(1, NULL, NULL, RI_NULL);
  assert_true(RiLastError != RIE_NOERROR);
  RiBasis(odd, 2, RiCatmullRomBasis, 1);
  s = ri_state_current();
  int step;
  const RtFloat *bm = ri_state_basis(s, 0, &step);
  assert_int_equal(step, 2);
  assert_true(bm[1] == 2);
  bm = ri_state_basis(s, 1, &step);
  assert_int_equal(step, 1);
  assert_true(bm[0] == -0.5f);
  ri_state_unref(s);
  RiWorldEnd();
  RiEnd();
}

static void test_lenient(void **st)
{
  (void)st;
  rec_reset(GOBO_BACKEND_LENIENT);
  RiBegin("recorder");
  RiSphere(1, -1, 1, 360, RI_NULL); /* an archive fragment: passed on silently */
  assert_int_equal(rec_nerrors, 0);
  assert_true(rec_find(GOBO_REQ_Sphere, 0) >= 0);
  RiWorldBegin();
  RiExposure(1, 2);
  assert_int_equal(rec_errors[0], RIE_NOTOPTIONS);
  assert_int_equal(rec_last_severity, RIE_WARNING);
  assert_true(rec_find(GOBO_REQ_Exposure, 0) >= 0);
  RiShadingRate(-1); /* rejected value: still passed on to a converter */
  assert_int_equal(RiLastError, RIE_RANGE);
  assert_true(rec_find(GOBO_REQ_ShadingRate, 0) >= 0);
  RiAttributeEnd(); /* nesting errors still drop the call */
  assert_int_equal(rec_find(GOBO_REQ_AttributeEnd, 0), -1);
  RiWorldEnd();
  /* the RIB version request reaches the backend */
  ri_arg v;
  memset(&v, 0, sizeof v);
  v.n = 1;
  v.f = 3.03f;
  assert_int_equal(ri_dispatch(GOBO_REQ_version, &v, 1, 0, NULL), RIE_NOERROR);
  assert_true(rec_find(GOBO_REQ_version, 0) >= 0);
  /* conditionals pass through unevaluated, every branch */
  RiWorldBegin();
  RiIfBegin("0");
  RiSphere(1, -1, 1, 360, RI_NULL);
  RiElse();
  RiDisk(0, 1, 360, RI_NULL);
  RiIfEnd();
  RiWorldEnd();
  assert_true(rec_find(GOBO_REQ_IfBegin, 0) >= 0);
  assert_true(rec_find(GOBO_REQ_Sphere, 1) >= 0);
  assert_true(rec_find(GOBO_REQ_Else, 0) >= 0);
  assert_true(rec_find(GOBO_REQ_Disk, 0) >= 0);
  assert_true(rec_find(GOBO_REQ_IfEnd, 0) >= 0);
  /* PRMan's "mpoint" (Blobby) reads as 16 floats */
  ri_decl d;
  const char *name;
  size_t len;
  assert_int_equal(ri_decl_parse("vertex mpoint Pref", 1, &d, &name, &len), 0);
  assert_int_equal(d.type, GOBO_TYPE_MATRIX);
  RiEnd();
}

/* A renderer expanding a procedural late, from its WorldEnd call: the world
   is still open (its coordinate systems are there), the calls of the
   expansion see the Procedural's state, and what it leaves open is closed. */
static ri_state *late_state;
static int late_space_ok, late_sphere_at, late_warnings;
static void late_hook(const ri_call *c)
{
  if (c->req != GOBO_REQ_WorldEnd)
    return;
  RtFloat m[16];
  ri_state *cur = ri_state_current();
  late_space_ok = ri_state_space(cur, "myspace", m) == 0;
  const ri_param *o = ri_option("user", "quality");
  late_space_ok = late_space_ok && o && o->decl.type == GOBO_TYPE_FLOAT && o->nvalues == 1 &&
                  ((const RtFloat *)o->value)[0] == 3;
  late_space_ok = late_space_ok && !ri_option("user", "nothing");
  ri_state_unref(cur);
  assert_int_equal(ri_procedural_begin(late_state), 0);
  late_sphere_at = rec_n;
  RiSphere(1, -1, 1, 360, RI_NULL);
  RiAttributeBegin(); /* left open on purpose */
  RiTranslate(5, 0, 0);
  int before = rec_nerrors;
  ri_procedural_end();
  late_warnings = rec_nerrors - before;
  RiAttributeEnd(); /* the procedural's block cannot be closed from outside either */
}

static void test_late_procedural(void **st)
{
  (void)st;
  rec_reset(0);
  RiBegin("recorder");
  RiErrorHandler(rec_handler);
  RtFloat quality = 3;
  RiOption("user", "float quality", &quality, RI_NULL);
  RiWorldBegin();
  RiCoordinateSystem("myspace");
  RiAttributeBegin();
  RtColor red = {1, 0, 0};
  RiColor(red);
  RiTranslate(1, 2, 3);
  late_state = ri_state_current();
  RiAttributeEnd();
  rec_hook = late_hook;
  RiWorldEnd();
  rec_hook = NULL;
  assert_true(late_space_ok);
  assert_int_equal(rec_log[late_sphere_at].req, GOBO_REQ_Sphere);
  const ri_state *s = rec_log[late_sphere_at].state;
  assert_non_null(s);
  assert_true(ri_state_ctm(s)[12] == 1 && ri_state_ctm(s)[13] == 2 && ri_state_ctm(s)[14] == 3);
  int nc;
  assert_true(ri_state_color(s, &nc)[0] == 1 && ri_state_color(s, &nc)[1] == 0);
  assert_int_equal(late_warnings, 1); /* the block left open */
  /* after the WorldEnd call the world is closed as usual */
  RiSphere(1, -1, 1, 360, RI_NULL);
  assert_int_equal(RiLastError, RIE_NOTPRIMS);
  ri_state_unref(late_state);
  RiEnd();
  rec_reset(0);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_hello_sphere),
    cmocka_unit_test(test_nesting_errors),
    cmocka_unit_test(test_frames),
    cmocka_unit_test(test_ranges),
    cmocka_unit_test(test_filters),
    cmocka_unit_test(test_copy_on_write),
    cmocka_unit_test(test_transforms),
    cmocka_unit_test(test_screen_spaces),
    cmocka_unit_test(test_light_handles),
    cmocka_unit_test(test_objects_expanded),
    cmocka_unit_test(test_objects_passed),
    cmocka_unit_test(test_motion),
    cmocka_unit_test(test_errors),
    cmocka_unit_test(test_contexts),
    cmocka_unit_test(test_conditionals),
    cmocka_unit_test(test_request_table),
    cmocka_unit_test(test_inline_archives),
    cmocka_unit_test(test_read_archive_file),
    cmocka_unit_test(test_procedural),
    cmocka_unit_test(test_late_procedural),
    cmocka_unit_test(test_more_errors),
    cmocka_unit_test(test_lenient),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
