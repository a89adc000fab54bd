# Textures, environments, shadow maps and Make* (suite librender-texture): texture.h
# called directly on images the test makes; a benchmark of the lookups (./gobo bench).
if oiio_dep.found() and is_variable('libslvm_dep') and is_variable('libri_dep')
  test('librender-texture',
    executable('test_render_texture', 'test_texture.c',
      include_directories: render_test_inc,
      dependencies: [librender_dep, libri_dep, libslvm_dep, test_common_dep, m_dep]),
    suite: ['librender', 'librender-texture'], timeout: 60)
  bench_programs += {'name': 'texture', 'sources': files('bench_texture.c'),
    'suite': 'librender-texture',
    'dep': declare_dependency(include_directories: render_test_inc,
      dependencies: [librender_dep, libri_dep, libslvm_dep, m_dep])}
endif

# Shadows end to end below the RIB front end (shadow_scene.c): depth pass through the hider
# and the zfile plug-in, MakeShadow, a beauty pass shaded by shadowspot through the
# material API; a golden image (looked at before it was committed).
if oiio_dep.found() and is_variable('libslvm_dep') and is_variable('slc_exe') and idiff.found() and is_variable('std_shader_slo')
  shadowspot_slo = custom_target('texture-shadowspot',
    input: 'shadowspot.sl', output: 'shadowspot.slo',
    command: [slc_exe, '-o', '@OUTPUT@', '@INPUT@'])
  shadow_scene = executable('shadow_scene', 'shadow_scene.c',
    include_directories: render_test_inc,
    dependencies: [librender_dep, libri_dep, libslvm_dep, m_dep])
  test('librender-texture-shadow-scene', python3,
    args: [golden_py, 'image', files('images/shadow-scene.tif'),
      meson.current_build_dir() / 'shadow-scene.tif', '--fail', '0.02', '--failpercent', '0.5',
      '--', shadow_scene, meson.current_build_dir() / 'shadow-scene.tif',
      meson.current_build_dir(), meson.project_build_root() / 'plugins' / 'display'],
    depends: [shadowspot_slo, std_shader_slo['matte'], std_shader_slo['ambientlight'],
      display_plugins['zfile']],
    suite: ['librender', 'librender-texture'], timeout: 60)
endif
