# Display drivers as ndspy.h plug-ins (d_<type>.so), the same sources librender builds in:
# third-party-style loading is tested with these, and they show a driver's whole shape.
display_plugin_dir = get_option('libdir') / 'gobo' / 'display'
display_plugins = {}
display_plugins += {'null': shared_module('d_null', 'd_null.c',
  name_prefix: '',
  include_directories: [render_inc],
  install: true, install_dir: display_plugin_dir)}
if oiio_dep.found()
  display_plugins += {'file': shared_module('d_file', 'd_file.cpp',
    name_prefix: '',
    include_directories: [render_inc],
    dependencies: [oiio_dep],
    install: true, install_dir: display_plugin_dir)}
endif
if openexr_dep.found()
  display_plugins += {'openexr': shared_module('d_openexr', 'd_openexr.c',
    name_prefix: '',
    include_directories: [render_inc],
    dependencies: [openexr_dep, m_dep],
    install: true, install_dir: display_plugin_dir)}
endif
# Depth maps for shadows: "zfile" (Pixar zfile, MakeShadow's input) and "shadow" (the map).
display_plugins += {'zfile': shared_module('d_zfile', 'd_zfile.c',
  name_prefix: '',
  include_directories: [render_inc],
  install: true, install_dir: display_plugin_dir)}
if oiio_dep.found()
  display_plugins += {'shadow': shared_module('d_shadow', 'd_shadow.cpp',
    name_prefix: '',
    include_directories: [render_inc],
    dependencies: [oiio_dep],
    install: true, install_dir: display_plugin_dir)}
endif
# "framebuffer": the image in a window as the buckets finish (GLFW + OpenGL), when the
# preview's libraries are there; without a display it says so and the render goes on.
if glfw_dep.found() and gl_dep.found()
  display_plugins += {'framebuffer': shared_module('d_framebuffer', 'd_framebuffer.c',
    name_prefix: '',
    include_directories: [render_inc],
    dependencies: [glfw_dep, gl_dep, thread_dep],
    install: true, install_dir: display_plugin_dir)}
endif
