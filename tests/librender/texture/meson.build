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
