#!/usr/bin/env python3
"""slpreview behaviour checks (run by meson, suite 'preview').

  check.py param   SLPREVIEW OUTDIR    a parameter change changes the object, not the background
  check.py nodisplay SLPREVIEW         no DISPLAY: a clear message, non-zero exit, no hang
  check.py window  SLPREVIEW OUTDIR    Xvfb smoke test: open, screenshot, change Kd, screenshot
  check.py reload  SLPREVIEW OUTDIR    Xvfb: hot reload of a broken, then a fixed save
  check.py rendrib SLPREVIEW RENDRIB OUTDIR OBJECT [-p ... | --scene F ...]
                                       the GL hider's image matches rendrib's of the same scene
  check.py role    SLPREVIEW OUTDIR SHADER [-p ...]
                                       a shader in its role changes the plain plastic sphere
  check.py scene   SLPREVIEW OUTDIR SCENE.rib
                                       --scene: the scene's camera and lights, not the rig's
  check.py framebuffer RENDRIB PLUGINDIR OUTDIR FB.rib
                                       the framebuffer display: a message and the file without
                                       a display; under Xvfb the window shows the file's image
Images are read as binary PPM (slpreview writes .ppm without OpenImageIO too),
so nothing beyond the standard library is needed.
"""
import os
import shutil
import subprocess
import sys


def read_ppm(path):
    with open(path, "rb") as f:
        data = f.read()
    parts = data.split(maxsplit=4)
    assert parts[0] == b"P6", f"{path}: not a binary PPM"
    w, h, mx = int(parts[1]), int(parts[2]), int(parts[3])
    assert mx == 255
    px = parts[4]
    assert len(px) == w * h * 3, f"{path}: truncated"
    return w, h, px


def mean_box(img, x0, y0, x1, y1):
    w, h, px = img
    s, n = 0, 0
    for y in range(y0, y1):
        row = px[(y * w + x0) * 3:(y * w + x1) * 3]
        s += sum(row)
        n += len(row)
    return s / n / 255.0


def run(cmd, **kw):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=120, **kw)
    out, err = p.stdout.decode(errors="replace"), p.stderr.decode(errors="replace")
    return p.returncode, out, err


def rendrib_threads():
    """rendrib's -t as SLPREVIEW_THREADS says (tests/preview/meson.build: why)."""
    t = os.environ.get("SLPREVIEW_THREADS")
    return ["-t", t] if t else []


def fail(msg):
    print("FAIL:", msg)
    return 1


def param(exe, outdir):
    a, b = os.path.join(outdir, "param_a.ppm"), os.path.join(outdir, "param_b.ppm")
    base = [exe, "--offscreen", "--size", "128", "128"]
    for path, extra in ((a, []), (b, ["-p", "Kd=1"])):
        rc, out, err = run(base + ["-o", path] + extra)
        if rc != 0:
            return fail(f"slpreview exited {rc}: {err}")
    ia, ib = read_ppm(a), read_ppm(b)
    # the sphere's centre (lit by the key light) and a background corner
    ca, cb = mean_box(ia, 44, 44, 84, 84), mean_box(ib, 44, 44, 84, 84)
    ga, gb = mean_box(ia, 0, 0, 8, 8), mean_box(ib, 0, 0, 8, 8)
    print(f"centre mean: Kd=.5 {ca:.4f}  Kd=1 {cb:.4f}; corner {ga:.4f} / {gb:.4f}")
    if not cb > ca * 1.3:
        return fail("raising Kd from 0.5 to 1 must brighten the lit centre by more than 30%")
    if ga != gb:
        return fail("the background changed with a shader parameter")
    # an unknown parameter is an error, not silence
    rc, out, err = run(base + ["-o", a, "-p", "Kx=1"])
    if rc == 0 or "no parameter 'Kx'" not in err:
        return fail(f"-p Kx=1 must fail naming Kx (rc {rc}, stderr {err!r})")
    return 0


def nodisplay(exe):
    env = dict(os.environ)
    env.pop("DISPLAY", None)
    env.pop("WAYLAND_DISPLAY", None)
    try:
        rc, out, err = run([exe], env=env)
    except subprocess.TimeoutExpired:
        return fail("slpreview hung without a display")
    print(f"rc {rc}: {err.strip()}")
    if rc == 0:
        return fail("slpreview without a display must exit non-zero")
    if "no display" not in err or "--offscreen" not in err:
        return fail("the message must say there is no display and name --offscreen")
    # a display that does not answer: the same, through GLFW
    env["DISPLAY"] = ":12345"
    try:
        rc, out, err = run([exe], env=env)
    except subprocess.TimeoutExpired:
        return fail("slpreview hung on an unreachable display")
    print(f"rc {rc}: {err.strip()}")
    if rc == 0 or "cannot open the display" not in err or "--offscreen" not in err:
        return fail("an unreachable display must give a clear message and a non-zero exit")
    return 0


def window(exe, outdir):
    xvfb = shutil.which("xvfb-run")
    if not xvfb:
        print("SKIP: xvfb-run not installed (Debian package xvfb)")
        return 77
    s1, s2 = os.path.join(outdir, "win_a.ppm"), os.path.join(outdir, "win_b.ppm")
    script = os.path.join(outdir, "win_script.txt")
    with open(script, "w") as f:
        f.write(f"# wait a frame so the panel has its size\nwait 2\nshot {s1}\n"
                f"drag Kd 0.5 0.2 4\nset Kd 1\nshot {s2}\nrib\nquit\n")
    try:
        rc, out, err = run([xvfb, "-a", "-s", "-screen 0 640x480x24", exe,
                            "--script", script, "--size", "640", "480"])
    except subprocess.TimeoutExpired:
        return fail("the window test hung")
    print(out, err)
    if rc != 0:
        return fail(f"slpreview exited {rc}")
    ia, ib = read_ppm(s1), read_ppm(s2)
    if ia[0] != 640 or ia[1] != 480:
        return fail(f"screenshot is {ia[0]}x{ia[1]}, not 640x480")
    # the sphere (x 137..503) left of its centre, clear of the panel (top right,
    # 270 wide): where the key light falls
    ca, cb = mean_box(ia, 220, 200, 260, 240), mean_box(ib, 220, 200, 260, 240)
    pa = mean_box(ia, 400, 20, 600, 40)
    print(f"window sphere mean: {ca:.4f} -> {cb:.4f}; panel strip {pa:.4f}")
    if not (ca > 0.05 and cb > ca * 1.3):
        return fail("Kd 0.5 -> 1 must brighten the sphere on screen by more than 30%")
    if "drag Kd: 4 frames in" not in out:
        return fail("the script's drag must report its frames per second")
    if 'Surface "plastic" "float Kd" [1]' not in out:
        return fail("the script's rib command must print the changed Kd")
    return 0


def rendrib(exe, rendrib_exe, outdir, obj, extra):
    oiiotool, idiff = shutil.which("oiiotool"), shutil.which("idiff")
    if not oiiotool or not idiff:
        print("SKIP: oiiotool / idiff not installed (openimageio-tools)")
        return 77
    # one set of files per test (they run in parallel): named by object and options
    import hashlib
    tag = obj + ("_" + hashlib.md5(" ".join(extra).encode()).hexdigest()[:8] if extra else "")
    rib = os.path.join(outdir, f"scene_{tag}.rib")
    rend = os.path.join(outdir, f"rendrib_{tag}.tif")
    pv = os.path.join(outdir, f"gl_{tag}.png")
    common = ["--object", obj, "--size", "256", "256"] + extra
    steps = [
        [exe, "--emit-rib", rib, "-o", rend] + common,
        [rendrib_exe] + rendrib_threads() + [rib],
        # rendrib's background is black, alpha 0: its RGB is the object over black
        [exe, "--offscreen", "-o", pv, "--background", "0", "0", "0"] + common,
        [oiiotool, rend, "--ch", "R,G,B", "-o", rend + ".rgb.png"],
        [oiiotool, pv, "--ch", "R,G,B", "-o", pv + ".rgb.png"],
    ]
    for cmd in steps:
        rc, out, err = run(cmd)
        if rc != 0:
            return fail(f"{' '.join(cmd)} exited {rc}: {out}{err}")
    # Tolerance: the same shader, lights and dicing density on both sides, but
    # rendrib filters 4x4 jittered samples with a 2x2 gaussian and the GL hider
    # averages a 2x2 supersample, so silhouette pixels differ (up to a few
    # percent of the pixels, by up to ~0.3); inside the object both are the
    # same plastic at shading rate 1 (mean error ~0.001 measured).
    rc, out, err = run([idiff, "-fail", "0.02", "-failpercent", "3", "-hardfail", "0.4",
                        "-warn", "0.01", rend + ".rgb.png", pv + ".rgb.png"])
    print(out, err)
    mean = [l for l in out.splitlines() if "Mean error" in l]
    if rc not in (0, 1) or not mean or float(mean[0].split("=")[1]) > 0.004:
        return fail("the GL hider's image differs from rendrib's beyond the tolerance")
    return 0


def role(exe, outdir, shader, extra):
    """The shader in its role (volume: the object's atmosphere) must change the
    plain plastic sphere's image: more than 2% mean difference over the sphere."""
    name = os.path.splitext(os.path.basename(shader))[0]
    a, b = os.path.join(outdir, f"role_{name}.ppm"), os.path.join(outdir, f"role_{name}_plain.ppm")
    base = [exe, "--offscreen", "--size", "128", "128"]
    for path, args in ((a, [shader] + extra), (b, [])):
        rc, out, err = run(base + ["-o", path] + args)
        if rc != 0:
            return fail(f"slpreview exited {rc}: {err}")
    ia, ib = read_ppm(a), read_ppm(b)
    d = sum(abs(x - y) for x, y in zip(ia[2], ib[2])) / len(ia[2]) / 255.0
    print(f"{name}: mean difference from the plain sphere {d:.4f}")
    if d < 0.02:
        return fail(f"the {name} shader did not change the image")
    return 0


def scene(exe, outdir, rib):
    """--scene: the point light on the left lights the left of the sphere; the
    scene's camera is not the orbit camera (the image differs from the rig's)."""
    a, b = os.path.join(outdir, "scene_a.ppm"), os.path.join(outdir, "scene_rig.ppm")
    base = [exe, "--offscreen", "--size", "160", "120", "--background", "0", "0", "0"]
    for path, extra in ((a, ["--scene", rib]), (b, [])):
        rc, out, err = run(base + ["-o", path] + extra)
        if rc != 0:
            return fail(f"slpreview exited {rc}: {err}")
    ia, ib = read_ppm(a), read_ppm(b)
    left, right = mean_box(ia, 40, 40, 70, 80), mean_box(ia, 90, 40, 120, 80)
    print(f"scene: left {left:.4f} right {right:.4f}")
    if not left > 2 * right:
        return fail("the scene's point light on the left must light the left side")
    r, g, bl = (sum(ia[2][k::3]) for k in range(3))
    print(f"scene colour sums r {r} g {g} b {bl}")
    if not r > 1.2 * bl:
        return fail("the scene's warm light (1 0.8 0.6) must warm the image")
    if ia[2] == ib[2]:
        return fail("--scene must change the camera and lights")
    rc, out, err = run(base + ["-o", a, "--scene", os.path.join(outdir, "missing.rib")])
    if rc == 0 or "missing.rib" not in err:
        return fail(f"a missing scene must fail naming the file (rc {rc}, {err!r})")
    return 0


def framebuffer(rendrib_exe, plugdir, outdir, rib):
    rendrib_exe, rib = os.path.abspath(rendrib_exe), os.path.abspath(rib)  # run in outdir
    env = dict(os.environ)
    env["GOBO_DISPLAY_PATH"] = plugdir
    env.pop("DISPLAY", None)
    env.pop("WAYLAND_DISPLAY", None)
    tif = os.path.join(outdir, "fb.tif")
    if os.path.exists(tif):
        os.remove(tif)
    try:
        rc, out, err = run([rendrib_exe] + rendrib_threads() + [rib], env=env, cwd=outdir)
    except subprocess.TimeoutExpired:
        return fail("rendrib hung on the framebuffer display without a display")
    print(f"no display: rc {rc}: {err.strip()}")
    if rc != 0 or "framebuffer" not in err or "no display" not in err:
        return fail("without a display: a message naming the framebuffer, and the render goes on")
    if not os.path.exists(tif):
        return fail("without a display the file display must still be written")
    xvfb, oiiotool = shutil.which("xvfb-run"), shutil.which("oiiotool")
    if not xvfb or not oiiotool:
        print("SKIP: xvfb-run / oiiotool not installed: the window part is not checked")
        return 77
    os.remove(tif)
    shot = os.path.join(outdir, "fb_shot.ppm")
    env["GOBO_FRAMEBUFFER_SHOT"] = shot
    env["GOBO_FRAMEBUFFER_HOLD"] = "0"
    env["GOBO_FRAMEBUFFER_VERBOSE"] = "1"
    try:
        rc, out, err = run([xvfb, "-a", "-s", "-screen 0 640x480x24", rendrib_exe]
                           + rendrib_threads() + [rib], env=env, cwd=outdir)
    except subprocess.TimeoutExpired:
        return fail("rendrib hung on the framebuffer display under Xvfb")
    print(f"xvfb: rc {rc}: {err.strip()}")
    if rc != 0 or not os.path.exists(shot) or not os.path.exists(tif):
        return fail("under Xvfb: the render, the window's shot and the file")
    # 256x192 in 16x16 buckets: 16 x 12 of them, each shown as it came
    if "framebuffer: 192 buckets" not in err:
        return fail("every bucket must reach the window")
    ref = os.path.join(outdir, "fb_file.ppm")
    rc, o2, e2 = run([oiiotool, tif, "--ch", "R,G,B", "-d", "uint8", "-o", ref])
    if rc != 0:
        return fail(f"oiiotool: {e2}")
    ws, fs = read_ppm(shot), read_ppm(ref)
    if ws[:2] != fs[:2]:
        return fail(f"the window is {ws[0]}x{ws[1]}, the image {fs[0]}x{fs[1]}")
    # the same quantized pixels; each display dithers on its own: 1 level apart at most
    diffs = [abs(x - y) for x, y in zip(ws[2], fs[2])]
    print(f"window vs file: max {max(diffs)} mean {sum(diffs) / len(diffs):.3f} levels")
    if max(diffs) > 2 or sum(diffs) / len(diffs) > 0.6:
        return fail("the window must show the file's image")
    return 0


GOOD = """surface pvreload(float Kd = 0.8;)
{
    Oi = Os;
    Ci = Os * Cs * Kd * (0.5 + 0.5 * v);
}
"""
BROKEN = GOOD.replace("* (0.5", "* * (0.5")   # line 4: a syntax error
DARKER = GOOD.replace("Ci = Os", "Ci = 0.5 * Os")


def reload(exe, outdir):
    """Hot reload in the window: a broken save shows the error and keeps the
    last good shader's image; the fix shows the new shader."""
    xvfb = shutil.which("xvfb-run")
    if not xvfb:
        print("SKIP: xvfb-run not installed (Debian package xvfb)")
        return 77
    import time
    src = os.path.join(outdir, "pvreload.sl")
    shots = [os.path.join(outdir, f"reload_{k}.ppm") for k in "abc"]
    go1, go2 = os.path.join(outdir, "reload_go1"), os.path.join(outdir, "reload_go2")
    for p in shots + [go1, go2]:
        if os.path.exists(p):
            os.remove(p)
    with open(src, "w") as f:
        f.write(GOOD)
    script = os.path.join(outdir, "reload_script.txt")
    with open(script, "w") as f:
        f.write(f"wait 2\nshot {shots[0]}\nwaitfile {go1}\npoll\nexpect error\nwait 2\n"
                f"shot {shots[1]}\nwaitfile {go2}\npoll\nexpect ok\nwait 2\nshot {shots[2]}\nquit\n")
    p = subprocess.Popen([xvfb, "-a", "-s", "-screen 0 640x480x24", exe, src, "--script", script,
                          "--size", "640", "480"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)

    def edit(text, shot, go):
        t0 = time.time()
        while not os.path.exists(shot):
            if time.time() - t0 > 60 or p.poll() is not None:
                return False
            time.sleep(0.1)
        time.sleep(1.1)  # a new mtime even on 1-second file systems
        with open(src, "w") as f:
            f.write(text)
        open(go, "w").close()
        return True

    ok = edit(BROKEN, shots[0], go1) and edit(DARKER, shots[1], go2)
    try:
        out, err = p.communicate(timeout=90)
    except subprocess.TimeoutExpired:
        p.kill()
        return fail("the reload test hung")
    out, err = out.decode(errors="replace"), err.decode(errors="replace")
    print(out, err)
    if not ok or p.returncode != 0:
        return fail(f"slpreview exited {p.returncode}")
    if "pvreload.sl:4:" not in err or "keeping the last good shader" not in err:
        return fail("the broken save must be reported with its file:line")
    a, b, c = (read_ppm(s) for s in shots)
    box = (150, 150, 330, 400)   # the sphere, clear of the panel
    ma, mb, mc = (mean_box(i, *box) for i in (a, b, c))
    print(f"sphere mean: good {ma:.4f}, after the broken save {mb:.4f}, after the fix {mc:.4f}")
    if ma != mb:
        return fail("the last good shader must keep rendering after a broken save")
    if not mc < ma * 0.7:
        return fail("the fixed shader (half as bright) must show after its save")
    return 0


def main():
    what = sys.argv[1]
    if what == "param":
        return param(sys.argv[2], sys.argv[3])
    if what == "nodisplay":
        return nodisplay(sys.argv[2])
    if what == "window":
        return window(sys.argv[2], sys.argv[3])
    if what == "reload":
        return reload(sys.argv[2], sys.argv[3])
    if what == "role":
        return role(sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5:])
    if what == "scene":
        return scene(sys.argv[2], sys.argv[3], sys.argv[4])
    if what == "framebuffer":
        return framebuffer(sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5])
    if what == "rendrib":
        return rendrib(sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5], sys.argv[6:])
    print("unknown check", what)
    return 2


if __name__ == "__main__":
    sys.exit(main())
