# preview: slpreview, the interactive shader previewer (GLFW window, OSMesa
# offscreen, Dear ImGui panel).  Off, with a message, when the `preview`
# feature's libraries are missing.
preview_enabled = glfw_dep.found() and osmesa_dep.found() and gl_dep.found()

if not preview_enabled
  missing = []
  foreach d : [['glfw3', glfw_dep], ['osmesa', osmesa_dep], ['gl', gl_dep]]
    if not d[1].found()
      missing += d[0]
    endif
  endforeach
  message('preview: slpreview is not built: missing ' + ', '.join(missing))
elif not (is_variable('librender_dep') and is_variable('libri_dep') and
         is_variable('libslc_dep') and is_variable('libslvm_dep'))
  # One shading path: the previewer shades through librender (libri's
  # "render" backend) and compiles with libslc; without them there is no
  # previewer rather than a second renderer.
  message('preview: slpreview is not built: it needs libri, librender, libslc and libslvm')
else
  pv_args = [
    # the default plastic and the #include folder: the source tree's shaders/
    # unless GOBO_SHADER_DIR says otherwise (librender finds the compiled ones)
    '-DPV_SHADER_DIR="' + (meson.project_source_root() / 'shaders') + '"',
  ]
  pv_core_src = files('shader.c', 'scene.c', 'app.c', 'draw_gl.c', 'offscreen_osmesa.c',
                      'image.c')
  pv_core_deps = [osmesa_dep, m_dep, thread_dep, libri_dep, librender_dep, libslc_dep,
                  libslvm_dep]

  # PNG and friends through OpenImageIO (the one adapter file); PPM without.
  if oiio_dep.found()
    pv_core_src += files('image_oiio.cpp')
    pv_args += '-DPV_HAVE_OIIO'
    pv_core_deps += oiio_dep
  else
    message('preview: OpenImageIO not found: --offscreen writes PPM images')
  endif
  pv_vm = true

  pv_core = static_library('pv_core', pv_core_src,
    c_args: pv_args, cpp_args: pv_args,
    dependencies: pv_core_deps)
  pv_core_dep = declare_dependency(link_with: pv_core,
    include_directories: include_directories('.'),
    compile_args: pv_args,
    dependencies: pv_core_deps)

  # The panel: Debian's libimgui-dev ships imgui.pc and a static libimgui.a
  # that holds the GLFW and OpenGL2 backends (imgui_impl_glfw, _opengl2).
  imgui_dep = dependency('imgui', required: false)
  pv_win_src = files('main.c', 'window_glfw.c')
  pv_win_args = ['-DPV_HAVE_WINDOW']
  if imgui_dep.found() and have_cpp
    pv_win_src += files('panel.cpp')
    pv_win_args += '-DPV_HAVE_PANEL'
  else
    imgui_dep = dependency('', required: false)
    message('preview: Dear ImGui (libimgui-dev) not found: the window has no parameter panel')
  endif

  # gl_dep before OSMesa: ImGui's GL2 backend calls gl* directly and must
  # reach libGL (glvnd); our own GL calls go through pv_gl either way.
  slpreview_exe = executable('slpreview', pv_win_src,
    c_args: pv_win_args, cpp_args: pv_win_args,
    dependencies: [gl_dep, glfw_dep, imgui_dep, pv_core_dep],
    install: true)

  bench_programs += [{
    'name': 'preview',
    'sources': files('../tests/bench/bench_preview.c'),
    'dep': pv_core_dep,
    # one renderer thread: librender's two-thread pipeline has a use-after-free
    # (tests/preview/meson.build); the full bench keeps one thread per core
    'small': ['--small', '--threads', '1'],
    'suite': 'preview',
  }]
endif
