# render-shade: the material API of librender/src/shade.h on hand-made grids (suite
# librender-shade, also in librender), with small test shaders compiled here.
if is_variable('slc_exe') and is_variable('libslvm_dep') and is_variable('libri_dep') and is_variable('std_shader_slo')
  shade_test_slo = []
  foreach s : ['t_spaces', 't_query', 't_msglight', 't_msgsurf', 't_disp', 't_pv', 't_fail']
    shade_test_slo += custom_target('shade-test-' + s,
      input: s + '.sl',
      output: s + '.slo',
      command: [slc_exe, '-o', '@OUTPUT@', '@INPUT@'])
  endforeach
  foreach name, t : std_shader_slo
    shade_test_slo += t
  endforeach
  test('librender-shade',
    executable('test_render_shade', 'test_shade.c',
      include_directories: render_test_inc,
      c_args: ['-DSHADE_TEST_DIR="' + meson.current_build_dir() + '"'],
      dependencies: [librender_dep, libri_dep, libslvm_dep, test_common_dep, thread_dep, m_dep]),
    depends: shade_test_slo, suite: ['librender', 'librender-shade'], timeout: 60)
endif
