# Embedded configurations (issue 8), set for the whole project so that the tests see
# what the library lacks: -Dmalloc=disabled, -Dstdio=disabled (see src/internal.h).
if get_option('malloc').disabled()
  add_project_arguments('-DPORIENT_NO_MALLOC', language : 'c')
endif
if get_option('stdio').disabled()
  add_project_arguments('-DPORIENT_NO_STDIO', language : 'c')
endif

porient_sources = files(
  'status.c',
  'geometry.c',
  'camera.c',
  'geom/conditioning.c',
  'one_image.c',
  'two_images.c',
  'relative.c',
  'three_images.c',
  'three_images_optimal.c',
  'linalg_common.c',
  'robust.c',
  'robust_models.c',
  'exchange.c',
  'exchange_scan.c',
  'exchange_grid.c',
  'exchange_formats.c',
  'exchange_print.c',
)
# poi_svd/poi_eig_sym come from LAPACKE (linalg.c) or from the built-in Jacobi kernels
# (linalg_builtin.c). With LAPACK nothing calls the kernels, so they are left out of the
# library (tools/check-reachable.sh fails on unreachable code); tests/embedded/test_kernels.c
# compiles them itself to compare them with LAPACK.
linalg_builtin_src = files('linalg_builtin.c')
if use_lapack
  porient_sources += files('linalg.c')
else
  porient_sources += files('linalg_nolapack.c') + linalg_builtin_src
endif

map_file = files('porient.map')[0]
map_path = meson.current_source_dir() / 'porient.map'

porient_c_args = ['-DPORIENT_BUILDING_DLL']
porient_link_args = cc.get_supported_link_arguments(['-Wl,--version-script=' + map_path])
# --no-undefined always, except under sanitizers: clang does not link its ASan runtime
# into shared libraries, the executable provides it.
if get_option('b_sanitize') == 'none'
  porient_link_args += cc.get_supported_link_arguments(['-Wl,--no-undefined'])
endif

# src/geom holds the geometry part's headers: included by name, without a path
porient_src_inc = include_directories('geom')
porient_lib = both_libraries('porient', porient_sources,
  include_directories : [inc, porient_src_inc],
  c_args : porient_c_args,
  gnu_symbol_visibility : 'hidden',
  link_args : porient_link_args,
  link_depends : map_file,
  dependencies : [lapack_deps, m_dep],
  version : meson.project_version(),
  soversion : abi_major,
  install : true)

porient_dep = declare_dependency(link_with : porient_lib.get_shared_lib(),
  include_directories : inc)
porient_static_dep = declare_dependency(link_with : porient_lib.get_static_lib(),
  include_directories : inc, dependencies : [lapack_deps, m_dep])
# tests of internals (linalg) link the static library and include src/
porient_internal_inc = include_directories('.', 'geom')


pkg = import('pkgconfig')
pkg.generate(porient_lib.get_shared_lib(),
  name : 'porient',
  description : 'Photogrammetric orientation: DLT, fundamental/essential matrix, trifocal tensor',
  libraries_private : lapack_deps,
  filebase : 'porient')
