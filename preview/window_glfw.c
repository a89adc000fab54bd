/* window_glfw.c — the interactive front end: a GLFW window showing the
 * shaded object, the parameter panel, mouse orbit (left drag), zoom (right
 * drag, wheel) and pan (middle drag), keys 1-4 for the object, +/- for the
 * shading rate, R to reload, Esc to quit.
 *
 * Re-shading is progressive and off the window's thread: a worker thread
 * renders each request through librender (pv_frame_render) into a back mesh
 * while the window keeps drawing the last one (an orbit shows at once: the
 * mesh is re-projected to the camera now).  While a slider or the mouse is
 * held the object is diced at 16x the shading rate (a coarse, fast frame),
 * and once it is released the full rate follows.  Requests made while the
 * worker is busy collapse into the latest.  The .sl (and its includes) is polled
 * twice a second; a failed compile keeps the last good shader on screen and
 * shows the error in the panel.
 *
 * --script FILE drives the window for tests: one command per line, run one
 * per frame after the frame is drawn:
 *     set NAME VALUE | object NAME | orbit AZ EL | rate R | reload |
 *     shot FILE.png | rib | wait FRAMES | quit        (# starts a comment)
 *     drag NAME FROM TO FRAMES: moves a float as a held slider does, one
 *         value per frame (coarse re-shades), then lets go (full rate), and
 *         prints the frames per second while it moved.
 *     waitfile PATH: waits (drawing) until PATH exists (at most 30 s), so a
 *         test can edit the shader at a known point;
 *     poll: the file watch's check, now (as the twice-a-second poll does);
 *     expect error | expect ok: fails the run unless the last reload
 *         failed (the error shown) / succeeded.
 */
#include "pv_int.h"

#include <GLFW/glfw3.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define COARSE 16.0f

/* The re-shade worker: one request slot (the latest wins), one back mesh. */
typedef struct worker {
    pthread_t th;
    pthread_mutex_t lock;
    pthread_cond_t cv;
    int started;
    int have_req, busy, done, quit;
    pv_frame req;          /* the pending request (owned while have_req) */
    int req_full;
    pv_mesh mesh;          /* what the worker renders into */
    pv_view view;
    pv_frame shown;        /* the request the finished mesh came from */
    int full;              /* it was a full-rate frame */
    double ms;
    int rc;
    char err[2048];
} worker;

typedef struct win {
    pv_app *app;
    worker wk;
    int pending;      /* a request is queued or rendering */
    int dirty;        /* frames to draw: an event came or a re-shade arrived */
    int panel_held;   /* a panel slider was held at the last panel frame */
    GLFWwindow *w;
    pv_gl *gl;
    int need_shade;   /* 0 none, 1 coarse, 2 full */
    int coarse_shown; /* the frame on screen is coarse: refine when idle */
    double mx, my;    /* last mouse position */
    int button;       /* held mouse button or -1 */
    FILE *script;
    int wait;         /* frames to wait before the next script line */
    char drag_name[64]; /* script "drag": the parameter, values, frames left */
    float drag_from, drag_to;
    int drag_frames, drag_done;
    double drag_t0, drag_shade_ms;
    int hold;         /* the script holds a slider: coarse frames */
    char waitfile[512]; /* script "waitfile": the path, and when the wait began */
    double waitfile_t0;
    int quit;
    int status;       /* exit status */
} win;

static void on_error(int code, const char *msg)
{
    fprintf(stderr, "slpreview: GLFW error %d: %s\n", code, msg);
}

static void *work(void *p)
{
    worker *k = p;
    pthread_mutex_lock(&k->lock);
    for (;;) {
        while (!k->have_req && !k->quit)
            pthread_cond_wait(&k->cv, &k->lock);
        if (k->quit)
            break;
        pv_frame f = k->req;
        int full = k->req_full;
        k->have_req = 0;
        k->busy = 1;
        pthread_mutex_unlock(&k->lock);
        double t0 = pv_now_ms();
        char err[sizeof k->err];
        int rc = pv_frame_render(&f, &k->mesh, &k->view, err, sizeof err);
        double ms = pv_now_ms() - t0;
        pthread_mutex_lock(&k->lock);
        pv_frame_free(&k->shown);
        k->shown = f;
        k->full = full;
        k->rc = rc;
        k->ms = ms;
        snprintf(k->err, sizeof k->err, "%s", rc < 0 ? err : "");
        k->busy = 0;
        k->done = 1;
    }
    pthread_mutex_unlock(&k->lock);
    return NULL;
}

static int worker_start(worker *k)
{
    pv_mesh_init(&k->mesh);
    if (pthread_mutex_init(&k->lock, NULL) != 0)
        return -1;
    if (pthread_cond_init(&k->cv, NULL) != 0) {
        pthread_mutex_destroy(&k->lock);
        return -1;
    }
    if (pthread_create(&k->th, NULL, work, k) != 0) {
        pthread_cond_destroy(&k->cv);
        pthread_mutex_destroy(&k->lock);
        return -1;
    }
    k->started = 1;
    return 0;
}

static void worker_stop(worker *k)
{
    if (k->started) {
        pthread_mutex_lock(&k->lock);
        k->quit = 1;
        pthread_cond_signal(&k->cv);
        pthread_mutex_unlock(&k->lock);
        pthread_join(k->th, NULL);
        pthread_cond_destroy(&k->cv);
        pthread_mutex_destroy(&k->lock);
    }
    if (k->have_req)
        pv_frame_free(&k->req);
    pv_frame_free(&k->shown);
    pv_mesh_free(&k->mesh);
}

/* The worker is rendering or has a request: the shader must not change under it. */
static int worker_idle(worker *k)
{
    pthread_mutex_lock(&k->lock);
    int idle = !k->busy && !k->have_req;
    pthread_mutex_unlock(&k->lock);
    return idle;
}

/* Queues a re-shade of the app as it is now (replacing one not yet started). */
static void reshade(win *W, int full)
{
    pv_app *app = W->app;
    float rate = full ? app->shading_rate : app->shading_rate * COARSE;
    pv_frame f;
    if (pv_frame_snapshot(&f, app, rate) < 0) {
        snprintf(app->error, sizeof app->error, "out of memory");
        return;
    }
    worker *k = &W->wk;
    pthread_mutex_lock(&k->lock);
    if (k->have_req)
        pv_frame_free(&k->req);
    k->req = f;
    k->req_full = full;
    k->have_req = 1;
    pthread_cond_signal(&k->cv);
    pthread_mutex_unlock(&k->lock);
    W->pending = 1;
}

/* A finished frame becomes the one on screen (its grids swapped in); 1 when
   one came. */
static int collect(win *W)
{
    worker *k = &W->wk;
    pv_app *app = W->app;
    pthread_mutex_lock(&k->lock);
    if (!k->done) {
        pthread_mutex_unlock(&k->lock);
        return 0;
    }
    k->done = 0;
    if (k->rc == 0) {
        pv_mesh t = app->mesh, *a = &app->mesh, *b = &k->mesh;
        /* swap the storage, each keeps its own lock */
        a->g = b->g, a->n = b->n, a->cap = b->cap, a->points = b->points;
        a->zmin = b->zmin, a->zmax = b->zmax, a->failed = b->failed;
        memcpy(a->world_to_camera, b->world_to_camera, sizeof a->world_to_camera);
        b->g = t.g, b->n = t.n, b->cap = t.cap;
        app->view = k->view;
        app->shade_ms = k->ms;
        pv_app_check_frame(app, &k->shown, &app->mesh);
        W->coarse_shown = !k->full;
        if (app->error[0] && strstr(app->error, "re-shade: ") == app->error)
            app->error[0] = '\0';
    } else {
        snprintf(app->error, sizeof app->error, "re-shade: %.2000s", k->err);
    }
    if (app->verbose)
        fprintf(stderr, "slpreview: re-shade at rate %g: %.1f ms, %ld points\n", k->shown.rate,
                k->ms, app->mesh.points);
    W->pending = k->busy || k->have_req;
    pthread_mutex_unlock(&k->lock);
    return 1;
}

static void screenshot(win *W, const char *path)
{
    int fw, fh;
    glfwGetFramebufferSize(W->w, &fw, &fh);
    unsigned char *px = malloc((size_t)fw * fh * 4);
    char err[1024];
    if (!px) {
        fprintf(stderr, "slpreview: out of memory for a screenshot\n");
        W->status = 1;
        return;
    }
    pv_gl_read(W->gl, fw, fh, px);
    if (pv_image_write(path, fw, fh, px, err, sizeof err) < 0) {
        fprintf(stderr, "slpreview: %s\n", err);
        W->status = 1;
    } else {
        printf("shot %s %dx%d\n", path, fw, fh);
    }
    free(px);
}

/* Runs one script line; the screen holds the frame just drawn. */
static void script_step(win *W)
{
    char line[1024];
    pv_app *app = W->app;
    if (W->wait > 0) {
        W->wait--;
        return;
    }
    if (W->waitfile[0]) {
        FILE *f = fopen(W->waitfile, "r");
        if (f) {
            fclose(f);
            W->waitfile[0] = '\0';
        } else if (pv_now_ms() - W->waitfile_t0 > 30000) {
            fprintf(stderr, "slpreview: script: %s did not appear in 30 s\n", W->waitfile);
            W->status = 1;
            W->quit = 1;
        }
        return;
    }
    if (W->drag_frames > 0) {
        if (W->drag_done == W->drag_frames) { /* every value shown: let go */
            double ms = pv_now_ms() - W->drag_t0;
            printf("drag %s: %d frames in %.1f ms: %.1f fps, coarse re-shade %.2f ms mean\n",
                   W->drag_name, W->drag_frames, ms, W->drag_frames * 1000.0 / ms,
                   W->drag_shade_ms / W->drag_frames);
            W->drag_frames = 0;
            W->hold = 0;
            return;
        }
        if (W->drag_done == 0)
            W->drag_t0 = pv_now_ms();
        else
            W->drag_shade_ms += app->shade_ms;
        float t = W->drag_frames > 1 ? (float)W->drag_done / (float)(W->drag_frames - 1) : 1;
        char v[64], err[512];
        snprintf(v, sizeof v, "%g", W->drag_from + (W->drag_to - W->drag_from) * t);
        if (pv_shader_set_text(app->shader, W->drag_name, v, err, sizeof err) < 0) {
            fprintf(stderr, "slpreview: script: %s\n", err);
            W->status = 1;
            W->drag_frames = 0;
            W->hold = 0;
            return;
        }
        W->drag_done++;
        W->need_shade = 1;
        return;
    }
    if (!fgets(line, sizeof line, W->script)) {
        W->quit = 1;
        return;
    }
    line[strcspn(line, "\r\n")] = '\0';
    char cmd[64] = "", a[512] = "", b[512] = "";
    if (sscanf(line, " %63s %511s %511[^\n]", cmd, a, b) < 1 || cmd[0] == '#')
        return;
    char err[1024];
    if (strcmp(cmd, "set") == 0) {
        if (pv_shader_set_text(app->shader, a, b, err, sizeof err) < 0) {
            fprintf(stderr, "slpreview: script: %s\n", err);
            W->status = 1;
        }
        W->need_shade = 2;
    } else if (strcmp(cmd, "object") == 0) {
        int o = pv_object_from_name(a);
        if (o < 0) {
            fprintf(stderr, "slpreview: script: unknown object '%s'\n", a);
            W->status = 1;
        } else {
            app->object = o;
            W->need_shade = 2;
        }
    } else if (strcmp(cmd, "orbit") == 0) {
        app->cam.azimuth = (float)atof(a);
        app->cam.elevation = (float)atof(b);
        pv_camera_update(&app->cam);
        W->need_shade = 2;
    } else if (strcmp(cmd, "rate") == 0) {
        app->shading_rate = (float)atof(a);
        W->need_shade = 2;
    } else if (strcmp(cmd, "reload") == 0) {
        int r = pv_app_reload(app, 1); /* the worker is idle: script lines wait for it */
        if (r < 0)
            fprintf(stderr, "slpreview: reload failed, keeping the last good shader:\n%s\n", app->error);
        W->need_shade = 2;
    } else if (strcmp(cmd, "shot") == 0) {
        screenshot(W, a);
    } else if (strcmp(cmd, "rib") == 0) {
        char rib[4096];
        pv_shader_rib(app->shader, rib, sizeof rib);
        printf("%s\n", rib);
    } else if (strcmp(cmd, "drag") == 0) {
        float from, to;
        int frames;
        if (sscanf(b, "%f %f %d", &from, &to, &frames) != 3 || frames < 1) {
            fprintf(stderr, "slpreview: script: drag NAME FROM TO FRAMES\n");
            W->status = 1;
            return;
        }
        snprintf(W->drag_name, sizeof W->drag_name, "%.*s", (int)sizeof W->drag_name - 1, a);
        W->drag_from = from;
        W->drag_to = to;
        W->drag_frames = frames;
        W->drag_done = 0;
        W->drag_shade_ms = 0;
        W->hold = 1;
    } else if (strcmp(cmd, "waitfile") == 0) {
        snprintf(W->waitfile, sizeof W->waitfile, "%s", a);
        W->waitfile_t0 = pv_now_ms();
    } else if (strcmp(cmd, "poll") == 0) {
        int r = pv_app_reload(app, 0);
        if (r == 0)
            W->need_shade = 2;
        else if (r < 0)
            fprintf(stderr, "slpreview: reload failed, keeping the last good shader:\n%s\n", app->error);
    } else if (strcmp(cmd, "expect") == 0) {
        int want_error = strcmp(a, "error") == 0;
        if (want_error != (app->error[0] != '\0')) {
            fprintf(stderr, "slpreview: script: expected %s, the error is \"%s\"\n", a, app->error);
            W->status = 1;
        }
    } else if (strcmp(cmd, "wait") == 0) {
        W->wait = atoi(a);
    } else if (strcmp(cmd, "quit") == 0) {
        W->quit = 1;
    } else {
        fprintf(stderr, "slpreview: script: unknown command '%s'\n", cmd);
        W->status = 1;
    }
}

static void on_key(win *W, int key)
{
    pv_app *app = W->app;
    if (key == GLFW_KEY_ESCAPE) {
        W->quit = 1;
    } else if (key >= GLFW_KEY_1 && key < GLFW_KEY_1 + PV_OBJECT_COUNT) {
        app->object = key - GLFW_KEY_1;
        W->need_shade = 2;
    } else if (key == GLFW_KEY_EQUAL || key == GLFW_KEY_KP_ADD) {
        app->shading_rate = app->shading_rate * 0.5f > 0.25f ? app->shading_rate * 0.5f : 0.25f;
        W->need_shade = 2;
    } else if (key == GLFW_KEY_MINUS || key == GLFW_KEY_KP_SUBTRACT) {
        app->shading_rate = app->shading_rate * 2 < 64 ? app->shading_rate * 2 : 64;
        W->need_shade = 2;
    } else if (key == GLFW_KEY_R && worker_idle(&W->wk)) {
        if (pv_app_reload(app, 1) < 0)
            fprintf(stderr, "slpreview: %s\n", app->error);
        W->need_shade = 2;
    }
}

/* Mouse: orbit / zoom / pan while a button is held (coarse frames). */
static void mouse(win *W)
{
    pv_app *app = W->app;
    double x, y;
    glfwGetCursorPos(W->w, &x, &y);
    int held = -1;
    for (int b = 0; b < 3; b++)
        if (glfwGetMouseButton(W->w, b) == GLFW_PRESS)
            held = b;
#ifdef PV_HAVE_PANEL
    if (W->button < 0 && pv_panel_wants_mouse())
        held = -1;
#endif
    /* a --scene's camera is the scene's: no orbit (and no re-shade for one) */
    if (held >= 0 && W->button == held && (x != W->mx || y != W->my) && !app->scene) {
        float dx = (float)(x - W->mx), dy = (float)(y - W->my);
        if (held == GLFW_MOUSE_BUTTON_LEFT) {
            app->cam.azimuth -= dx * 0.4f;
            app->cam.elevation += dy * 0.4f;
            if (app->cam.elevation > 89)
                app->cam.elevation = 89;
            if (app->cam.elevation < -89)
                app->cam.elevation = -89;
        } else if (held == GLFW_MOUSE_BUTTON_RIGHT) {
            app->cam.dist *= 1 + dy * 0.005f;
            if (app->cam.dist < 1.2f)
                app->cam.dist = 1.2f;
        } else {
            app->cam.pan[0] -= dx * 0.005f * app->cam.dist / 3;
            app->cam.pan[1] += dy * 0.005f * app->cam.dist / 3;
        }
        pv_camera_update(&app->cam);
        W->need_shade = 1;
    }
    W->button = held;
    W->mx = x;
    W->my = y;
}

/* Any input or exposure: draw again (ImGui settles its hover state over a
   couple of frames).  Nothing else redraws an unchanged frame: on a software
   GL (llvmpipe) idle redraws would take the cores from the re-shade. */
static void touch(GLFWwindow *w)
{
    win *W = glfwGetWindowUserPointer(w);
    if (W)
        W->dirty = 3;
}
static void cursor_cb(GLFWwindow *w, double x, double y) { (void)x, (void)y; touch(w); }
static void button_cb(GLFWwindow *w, int b, int a, int m) { (void)b, (void)a, (void)m; touch(w); }
static void scroll_cb(GLFWwindow *w, double x, double y) { (void)x, (void)y; touch(w); }
static void char_cb(GLFWwindow *w, unsigned c) { (void)c; touch(w); }
static void size_cb(GLFWwindow *w, int x, int y) { (void)x, (void)y; touch(w); }

static void key_cb(GLFWwindow *w, int key, int scancode, int action, int mods)
{
    (void)scancode;
    (void)mods;
    touch(w);
    win *W = glfwGetWindowUserPointer(w);
#ifdef PV_HAVE_PANEL
    if (pv_panel_wants_keyboard())
        return;
#endif
    if (action == GLFW_PRESS && W)
        on_key(W, key);
}

int pv_window_run(pv_app *app, const char *script)
{
    const char *disp = getenv("DISPLAY"), *wl = getenv("WAYLAND_DISPLAY");
    if ((!disp || !*disp) && (!wl || !*wl)) {
        fprintf(stderr, "slpreview: no display (DISPLAY is not set): use --offscreen -o out.png "
                        "to render to an image\n");
        return 1;
    }
    static win W; /* large (the worker's buffers): not on the stack */
    memset(&W, 0, sizeof W);
    W.app = app;
    W.button = -1;
    W.need_shade = 2;
    if (script) {
        W.script = fopen(script, "r");
        if (!W.script) {
            fprintf(stderr, "slpreview: cannot open script %s\n", script);
            return 1;
        }
    }
    glfwSetErrorCallback(on_error);
    if (!glfwInit()) {
        fprintf(stderr, "slpreview: cannot open the display '%s'; use --offscreen -o out.png\n",
                disp ? disp : wl);
        if (W.script)
            fclose(W.script);
        return 1;
    }
    glfwWindowHint(GLFW_SAMPLES, 4);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 2);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 1);
    W.w = glfwCreateWindow(app->cam.width, app->cam.height, "slpreview", NULL, NULL);
    if (!W.w) {
        fprintf(stderr, "slpreview: cannot create an OpenGL window\n");
        glfwTerminate();
        if (W.script)
            fclose(W.script);
        return 1;
    }
    glfwMakeContextCurrent(W.w);
    glfwSwapInterval(script ? 0 : 1);
    char err[512];
    W.gl = pv_gl_create(glfwGetProcAddress, err, sizeof err);
    if (!W.gl) {
        fprintf(stderr, "slpreview: %s\n", err);
        glfwDestroyWindow(W.w);
        glfwTerminate();
        return 1;
    }
    if (app->verbose)
        fprintf(stderr, "slpreview: window renderer %s\n", pv_gl_renderer(W.gl));
    if (worker_start(&W.wk) < 0) {
        fprintf(stderr, "slpreview: cannot start the re-shade thread\n");
        pv_gl_destroy(W.gl);
        glfwDestroyWindow(W.w);
        glfwTerminate();
        if (W.script)
            fclose(W.script);
        return 1;
    }
    glfwSetWindowUserPointer(W.w, &W);
    glfwSetKeyCallback(W.w, key_cb);
    glfwSetCursorPosCallback(W.w, cursor_cb);
    glfwSetMouseButtonCallback(W.w, button_cb);
    glfwSetScrollCallback(W.w, scroll_cb);
    glfwSetCharCallback(W.w, char_cb);
    glfwSetFramebufferSizeCallback(W.w, size_cb);
    glfwSetWindowRefreshCallback(W.w, touch);
    W.dirty = 3;
#ifdef PV_HAVE_PANEL
    pv_panel_init(W.w); /* installs its callbacks, chaining to ours */
#endif

    double last_poll = pv_now_ms(), fps_t0 = pv_now_ms(), fps = 0;
    int frames = 0;
    while (!W.quit && !glfwWindowShouldClose(W.w)) {
        /* while the worker renders, wait for it (briefly, so its frame shows soon) */
        int refine = W.coarse_shown && !W.pending;
        if (script)
            glfwWaitEventsTimeout(W.pending ? 0.002 : 0.0);
        else
            glfwWaitEventsTimeout(W.dirty || W.need_shade || refine ? 0.0 : W.pending ? 0.004 : 0.25);
        mouse(&W);
        if (collect(&W))
            W.dirty = W.dirty > 1 ? W.dirty : 1;
        double now = pv_now_ms();
        if (now - last_poll > 500 && worker_idle(&W.wk)) {
            last_poll = now;
            int r = pv_app_reload(app, 0);
            if (r == 0)
                W.need_shade = 2;
            else if (r < 0)
                fprintf(stderr, "slpreview: reload failed, keeping the last good shader:\n%s\n",
                        app->error);
        }
        int fw, fh;
        glfwGetFramebufferSize(W.w, &fw, &fh);
        if (fw != app->cam.width || fh != app->cam.height) {
            app->cam.width = fw;
            app->cam.height = fh;
            W.need_shade = 2;
        }
        /* A value change shows when its re-shade arrives: queue it now and draw
           nothing meanwhile (a software GL's draw would slow the re-shade);
           scripts step on idle frames; otherwise draw only what changed. */
        int held0 = W.panel_held || W.button >= 0 || W.hold;
        if (W.dirty <= 0 && (W.need_shade || (W.coarse_shown && !held0 && !W.pending))) {
            reshade(&W, W.need_shade ? W.need_shade == 2 && !held0 : 1);
            W.need_shade = 0;
            continue;
        }
        if (!(W.dirty > 0 || (W.script && !W.pending && !(W.coarse_shown && !held0))))
            continue;
        if (W.dirty > 0)
            W.dirty--;
#ifdef PV_HAVE_PANEL
        pv_panel_state st = {0, 0, 0, 0, app->object, app->shading_rate};
        pv_panel_frame(app, &st, fps);
        if (st.reset)
            pv_shader_reset(app->shader);
        if (st.print_rib) {
            char rib[4096];
            pv_shader_rib(app->shader, rib, sizeof rib);
            printf("%s\n", rib);
            fflush(stdout);
        }
        if (st.object != app->object || st.shading_rate != app->shading_rate) {
            app->object = st.object;
            app->shading_rate = st.shading_rate;
            W.need_shade = st.dragging ? 1 : 2;
        }
        if (st.changed || st.reset)
            W.need_shade = st.dragging ? 1 : 2;
        int held = st.dragging || W.button >= 0 || W.hold;
        W.panel_held = st.dragging;
#else
        int held = W.button >= 0 || W.hold;
        char title[256];
        snprintf(title, sizeof title, "slpreview — %s — %.1f ms/re-shade, %.0f fps%s%.180s",
                 pv_shader_name(app->shader), app->shade_ms, fps, app->error[0] ? " — ERROR: " : "",
                 app->error);
        glfwSetWindowTitle(W.w, title);
#endif
        if (W.need_shade) {
            reshade(&W, W.need_shade == 2 && !held);
            W.need_shade = 0;
        } else if (W.coarse_shown && !held && !W.pending) {
            reshade(&W, 1);
        }
        pv_gl_draw(W.gl, &app->mesh, &app->view,
                   app->scene ? app->mesh.world_to_camera : app->cam.world_to_camera, fw, fh,
                   app->bg);
#ifdef PV_HAVE_PANEL
        pv_panel_render();
#endif
        /* a script line sees the frame it asked for, refined unless held */
        if (W.script && !W.need_shade && !W.pending && !(W.coarse_shown && !held))
            script_step(&W);
        glfwSwapBuffers(W.w);
        frames++;
        now = pv_now_ms();
        if (now - fps_t0 > 500) {
            fps = frames * 1000.0 / (now - fps_t0);
            frames = 0;
            fps_t0 = now;
        }
    }
    worker_stop(&W.wk);
#ifdef PV_HAVE_PANEL
    pv_panel_shutdown();
#endif
    pv_gl_destroy(W.gl);
    glfwDestroyWindow(W.w);
    glfwTerminate();
    if (W.script)
        fclose(W.script);
    return W.status;
}
