/* test_proc.c — Procedural requests as deferred pieces: each expands only when asked, in
 * the graphics state of its request, and what it makes arrives as pieces; nested
 * procedurals; the example RunProgram helper and DynamicLoad DSO; bad input. */
#include "testutil.h"
#include "fake_build.h"

#include <ri.h>
#include <ri/rib.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NEAR(want, got, tol) assert_true(fabs((double)(want) - (double)(got)) <= (tol))

static int count_class(const char *name)
{
  int n = 0;
  for (int i = 0; i < fake.npieces; i++) n += !strcmp(fake.pieces[i].cls->name, name);
  return n;
}

static void test_delayed_archive(void **state)
{
  (void)state;
  const char *path = tu_temp_path(".rib");
  const char *rib = "Polygon \"P\" [0 0 0  1 0 0  1 1 0  0 1 0]\n";
  assert_int_equal(0, tu_write_file(path, rib, strlen(rib)));
  fake_begin(64, 64, 90);
  RtBound bound = {0, 1, 0, 1, 0, 0};
  RtString args[1] = {(RtString)path};
  RtColor red = {1, 0, 0}, blue = {0, 0, 1};
  RiAttributeBegin();
  RiTranslate(0, 0, 5);
  RiColor(red);
  RiProcedural(args, bound, RiProcDelayedReadArchive, NULL);
  RiAttributeEnd();
  RiColor(blue);
  assert_int_equal(1, fake.npieces); /* nothing read yet */
  assert_non_null(fake.pieces[0].cls->expand);
  NEAR(1, fake.pieces[0].bound[1], 0);
  assert_int_equal(1, fake_expand_all());
  assert_int_equal(1, fake.npieces);
  const render_patch *p = &fake.pieces[0];
  assert_string_equal("polygon", p->cls->name);
  int n = 0;
  const RtFloat *cs = ri_state_color(p->geom->state, &n);
  assert_true(n >= 3);
  NEAR(1, cs[0], 0), NEAR(0, cs[2], 0); /* the Procedural's colour, not the later one */
  NEAR(5, p->geom->obj_to_cam[0][3][2], 1e-9);
  assert_int_equal(0, fake.nerrors);
  fake_end();
}

static void test_run_program(void **state)
{
  (void)state;
  const char *grass = getenv("GOBO_GRASS");
  if (!grass) skip();
  fake_begin(64, 64, 90);
  RtBound bound = {-1, 1, 0, 1, -1, 1};
  RtString args[2] = {(RtString)grass, "5 3 1"};
  RiTranslate(0, 0, 5);
  RiProcedural(args, bound, RiProcRunProgram, NULL);
  RtString args2[2] = {(RtString)grass, "7 4 1"};
  RiProcedural(args2, bound, RiProcRunProgram, NULL); /* the same helper answers both */
  assert_int_equal(2, fake.npieces);
  assert_int_equal(2, fake_expand_all());
  assert_int_equal(12, count_class("curves"));
  assert_int_equal(0, fake.nerrors);
  /* every blade inside the bound */
  for (int i = 0; i < fake.npieces; i++) {
    float b[6];
    fake.pieces[i].cls->bound(&fake.pieces[i], 0, 1, 0, 1, b);
    assert_true(b[0] >= -1.1f && b[1] <= 1.1f && b[2] >= -0.1f && b[3] <= 1.1f);
  }
  fake_end();
}

static void test_run_program_missing(void **state)
{
  (void)state;
  fake_begin(64, 64, 90);
  RtBound bound = {-1, 1, -1, 1, -1, 1};
  RtString args[2] = {"/nonexistent/gobo-helper", "1"};
  RiProcedural(args, bound, RiProcRunProgram, NULL);
  assert_int_equal(1, fake_expand_all());
  assert_int_equal(0, fake.npieces);
  assert_true(fake.nerrors > 0);
  assert_true(fake_said("gobo-helper"));
  fake_end();
}

static void test_dynamic_load_nested(void **state)
{
  (void)state;
  const char *cloud = getenv("GOBO_CLOUD");
  if (!cloud) skip();
  fake_begin(64, 64, 90);
  RtBound bound = {-1, 1, -1, 1, -1, 1};
  RtString args[2] = {(RtString)cloud, "200 1 7"};
  RiTranslate(0, 0, 3);
  RiProcedural(args, bound, RiProcDynamicLoad, NULL);
  assert_int_equal(1, fake.npieces);
  /* the ball covers most of the image: it splits into 8 octants, each expanded later */
  assert_int_equal(9, fake_expand_all());
  assert_int_equal(200, count_class("points"));
  for (int i = 0; i < fake.npieces; i++) {
    float c[3];
    fake_eval(i, 0, 0, c);
    NEAR(3, c[2], 1.0001); /* camera space: inside the ball at z = 3 */
  }
  assert_int_equal(0, fake.nerrors);
  fake_end();
}

static int freed;
static void count_free(RtPointer data)
{
  freed++;
  free(data);
}
static void never(RtPointer data, RtFloat detail) { (void)data, (void)detail; fail(); }

/* A procedural nobody looks at is never run, and its data is freed once. */
static void test_unexpanded_freed(void **state)
{
  (void)state;
  fake_begin(64, 64, 90);
  RtBound bound = {0, 1, 0, 1, 0, 1};
  freed = 0;
  RiProcedural(malloc(16), bound, never, count_free);
  assert_int_equal(1, fake.npieces);
  fake_reset();
  assert_int_equal(1, freed);
  fake_end();
}

/* A procedural that makes itself again forever: stopped at a depth, with an error. */
static int made;
static void again(RtPointer data, RtFloat detail)
{
  (void)detail;
  RtBound bound = {0, 1, 0, 1, 0, 1};
  made++;
  RiProcedural(data, bound, again, NULL);
}

static void test_endless_nesting(void **state)
{
  (void)state;
  fake_begin(64, 64, 90);
  RtBound bound = {0, 1, 0, 1, 0, 1};
  made = 0;
  RiProcedural(NULL, bound, again, NULL);
  assert_int_equal(100, fake_expand_all()); /* 100 deep; the 101st is refused */
  assert_int_equal(100, made);
  assert_int_equal(0, fake.npieces);
  assert_true(fake_said("nested 101 deep"));
  fake_end();
}

static void rib(const char *text)
{
  fake_reset();
  ri_rib_read_memory(text, strlen(text), "test.rib", 0);
}

static void test_bad_procedurals(void **state)
{
  (void)state;
  fake_begin(64, 64, 90);
  rib("Procedural \"Teleport\" [\"x\"] [0 1 0 1 0 1]\n");
  assert_int_equal(0, fake.npieces);
  assert_true(fake_said("unknown"));
  rib("Procedural \"DelayedReadArchive\" [\"a.rib\"] [1 0 0 1 0 1]\n");
  assert_int_equal(0, fake.npieces);
  assert_true(fake_said("bad bound"));
  rib("Procedural \"RunProgram\" [\"prog\"] [0 1 0 1 0 1]\n");
  assert_int_equal(0, fake.npieces);
  assert_true(fake_said("1 string(s) given, 2 needed"));
  rib("Procedural \"DynamicLoad\" [\"nosuch-dso\" \"\"] [0 1 0 1 0 1]\n");
  assert_int_equal(1, fake_expand_all());
  assert_true(fake_said("cannot find \"nosuch-dso\""));
  const char *cgal = getenv("GOBO_CGAL_PLUGIN");
  if (cgal && *cgal) { /* a DSO without the three entry points */
    char text[4200];
    snprintf(text, sizeof text, "Procedural \"DynamicLoad\" [\"%s\" \"\"] [0 1 0 1 0 1]\n", cgal);
    rib(text);
    assert_int_equal(1, fake_expand_all());
    assert_true(fake_said("incomplete"));
  }
  /* an archive that is not there: libri says so, nothing breaks */
  rib("Procedural \"DelayedReadArchive\" [\"/nonexistent.rib\"] [0 1 0 1 0 1]\n");
  assert_int_equal(1, fake_expand_all());
  assert_int_equal(0, fake.npieces);
  fake_end();
}

int main(void)
{
  RiErrorHandler(RiErrorIgnore); /* libri's own messages would clutter the log */
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_delayed_archive),
    cmocka_unit_test(test_run_program),
    cmocka_unit_test(test_run_program_missing),
    cmocka_unit_test(test_dynamic_load_nested),
    cmocka_unit_test(test_unexpanded_freed),
    cmocka_unit_test(test_endless_nesting),
    cmocka_unit_test(test_bad_procedurals),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
