# Patch, PatchMesh, NuPatch, the teapot and SubdivisionMesh builders (suite librender-patch),
# tested through libri's real front end with a fake pipeline that records the pieces.
if is_variable('libri_dep')
  patch_geom_src = files(
    '../../../librender/src/geom_patch_mesh.c',
    '../../../librender/src/geom_patch_bez.c',
    '../../../librender/src/geom_patch_teapot.c',
    '../../../librender/src/geom_subdiv_cc.c',
  )
  patch_test_inc = include_directories('../../../librender/src', '../../../librender/include')
  foreach t : ['patch', 'subdiv']
    test('librender-patch-' + t,
      executable('test_geom_' + t, 'test_' + t + '.c', 'fake_build.c', patch_geom_src,
        include_directories: patch_test_inc,
        dependencies: [libri_dep, test_common_dep, m_dep]),
      suite: ['librender', 'librender-patch'], timeout: 60)
  endforeach
  bench_programs += [{
    'name': 'patch',
    'sources': files('bench_patch.c', 'fake_build.c') + patch_geom_src,
    'dep': declare_dependency(include_directories: patch_test_inc,
                              dependencies: [libri_dep, m_dep]),
  }]
endif
