# Example procedurals (geom-poly): a RunProgram helper and a DynamicLoad DSO.
gobo_grass = executable('gobo_grass', 'grass.c',
  dependencies: m_dep,
  install: true)
gobo_cloud = shared_module('cloud', 'cloud.c',
  name_prefix: '',
  dependencies: libri_dep,
  gnu_symbol_visibility: 'hidden',
  install: true,
  install_dir: get_option('libdir') / 'gobo' / 'procedurals')
gobo_procedural_dir = meson.current_build_dir()
