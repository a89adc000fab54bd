/* Hot reload through libslc + libslvm: a broken save keeps the last good
 * shader (and its image) and reports the compiler's file:line:col error; a
 * fixed save takes effect and keeps the user's parameter values. */
#include "testutil.h"

#include "pv_int.h"

#include <stdlib.h>
#include <string.h>

static const char good[] =
    "surface reloadme(float Kd = 0.8;)\n"
    "{\n"
    "    Oi = Os;\n"
    "    Ci = Os * Cs * Kd * (0.5 + 0.5 * v);\n"
    "}\n";
static const char broken[] =
    "surface reloadme(float Kd = 0.8;)\n"
    "{\n"
    "    Oi = Os;\n"
    "    Ci = Os * Cs * Kd * ;\n"
    "}\n";
static const char darker[] =
    "surface reloadme(float Kd = 0.8;)\n"
    "{\n"
    "    Oi = Os;\n"
    "    Ci = 0.5 * Os * Cs * Kd * (0.5 + 0.5 * v);\n"
    "}\n";

static char *render(pv_app *app, const char *name, size_t *len)
{
    char err[1024], path[1024];
    snprintf(path, sizeof path, "%s", tu_temp_path(name));
    assert_int_equal(0, pv_app_shade(app, app->shading_rate));
    if (pv_offscreen_render(app, path, err, sizeof err) != 0)
        fail_msg("offscreen: %s", err);
    char *img = tu_read_file(path, len);
    assert_non_null(img);
    return img;
}

static void test_reload(void **state)
{
    (void)state;
    char path[1024], err[2048];
    snprintf(path, sizeof path, "%s", tu_temp_path("reloadme.sl"));
    assert_int_equal(0, tu_write_file(path, good, strlen(good)));

    pv_app app;
    pv_app_init(&app);
    pv_camera_init(&app.cam, 64, 64);
    app.shader = pv_shader_load(path, err, sizeof err);
    if (!app.shader)
        fail_msg("load: %s", err);
    assert_string_equal("reloadme", pv_shader_name(app.shader));
    assert_int_equal(0, pv_shader_set_text(app.shader, "Kd", "0.6", err, sizeof err));
    size_t la, lb, lc;
    char *a = render(&app, "a.ppm", &la);

    /* a broken save: error with position, the old shader and image stay */
    assert_int_equal(0, tu_write_file(path, broken, strlen(broken)));
    assert_int_equal(-1, pv_app_reload(&app, 1));
    assert_non_null(strstr(app.error, "reloadme.sl:4:"));
    assert_non_null(strstr(app.error, "error"));
    assert_non_null(app.shader);
    char *b = render(&app, "b.ppm", &lb);
    assert_int_equal(la, lb);
    assert_memory_equal(a, b, la);

    /* the fix takes effect; Kd = 0.6 set before survives */
    assert_int_equal(0, tu_write_file(path, darker, strlen(darker)));
    assert_int_equal(0, pv_app_reload(&app, 1));
    assert_string_equal("", app.error);
    assert_true(pv_shader_param(app.shader, pv_shader_find(app.shader, "Kd"))->val[0] == 0.6f);
    char *c = render(&app, "c.ppm", &lc);
    assert_int_equal(la, lc);
    /* the centre pixel is darker now (PPM: header then RGB rows) */
    size_t centre = lc - (size_t)(32 * 64 + 32) * 3;
    assert_true((unsigned char)c[centre] < (unsigned char)a[centre]);

    /* unchanged files are not reloaded */
    assert_int_equal(1, pv_app_reload(&app, 0));
    free(a);
    free(b);
    free(c);
    pv_app_finish(&app);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_reload)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
