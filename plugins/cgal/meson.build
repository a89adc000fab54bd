# The CGAL triangulation adapter (gobo_cgal.h): a module librender opens at run time, built
# only when CGAL is found (-Dcgal=auto|enabled|disabled).
if cgal_dep.found()
  gobo_cgal = shared_module('gobo_cgal', 'gobo_cgal.cpp',
    name_prefix: 'lib',
    dependencies: cgal_dep,
    override_options: ['cpp_std=c++17'],
    gnu_symbol_visibility: 'inlineshidden',
    install: true,
    install_dir: get_option('libdir'))
  gobo_cgal_path = meson.current_build_dir() / 'libgobo_cgal.so'
endif
