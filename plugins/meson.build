# Plug-ins: display drivers (ndspy.h), and the others' folders as they land.
subdir('display')
subdir('shadeops')  # example DSO shadeops (slvm-core); other plugin folders are added by their owners
subdir('cgal')  # the CGAL triangulation adapter (geom-poly)
subdir('procedurals')  # example RunProgram and DynamicLoad procedurals (geom-poly)
