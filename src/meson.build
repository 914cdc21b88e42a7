# Embedded configurations, set for the whole project so that the tests see
# what the library lacks: -Dmalloc=disabled, -Dstdio=disabled (see src/internal.h).
if get_option('malloc').disabled()
  add_project_arguments('-DPORIENT_NO_MALLOC', language : 'c')
endif
if get_option('stdio').disabled()
  add_project_arguments('-DPORIENT_NO_STDIO', language : 'c')
endif

porient_sources = files('status.c')
# the part folders (src/LAYERS): each lists its sources in its own meson.build
foreach part : ['la', 'geom', 'one', 'two', 'three', 'robust', 'models', 'io']
  subdir(part)
endforeach
porient_sources += (la_sources + geom_sources + one_sources + two_sources + three_sources
  + robust_sources + models_sources + io_sources)

map_file = files('porient.map')[0]
map_path = meson.current_source_dir() / 'porient.map'

porient_c_args = ['-DPORIENT_BUILDING_DLL']
# functions on 64-byte boundaries, loops on 32: without it the speed of a small function
# depends on where the linker happens to put it (po_meet_line_plane +25 %, po_join_points3
# +10 % against 50d82c2 with instruction-for-instruction the same code, 1.00 with it;
# docs/bench-ab-issue13.md); ~5 % more text, the same instructions and results
porient_c_args += cc.get_supported_arguments(['-falign-functions=64', '-falign-loops=32'])
porient_link_args = cc.get_supported_link_arguments(['-Wl,--version-script=' + map_path])
# --no-undefined always, except under sanitizers: clang does not link its ASan runtime
# into shared libraries, the executable provides it.
if get_option('b_sanitize') == 'none'
  porient_link_args += cc.get_supported_link_arguments(['-Wl,--no-undefined'])
endif

# src/ and every part folder are on the include path, so that a file includes "internal.h"
# and the headers of the parts it may use (src/LAYERS) by name
porient_src_inc = include_directories('.', 'la', 'geom', 'one', 'two', 'three', 'robust',
  'models', 'io')
# -Dpython_package=true (pyproject.toml's wheel build): the shared library goes into the
# Python package itself, beside the module that loads it (a ctypes binding has no extension
# module whose RPATH meson-python could point at a relocated libdir)
porient_lib_dir = get_option('libdir')
if get_option('python_package')
  porient_lib_dir = import('python').find_installation().get_install_dir(pure : false) / 'porient'
endif
porient_lib = both_libraries('porient', porient_sources,
  include_directories : [inc, porient_src_inc],
  c_args : porient_c_args,
  gnu_symbol_visibility : 'hidden',
  link_args : porient_link_args,
  link_depends : map_file,
  dependencies : [lapack_deps, m_dep],
  version : meson.project_version(),
  soversion : abi_major,
  install : true,
  install_dir : porient_lib_dir)

porient_dep = declare_dependency(link_with : porient_lib.get_shared_lib(),
  include_directories : inc)
porient_static_dep = declare_dependency(link_with : porient_lib.get_static_lib(),
  include_directories : inc, dependencies : [lapack_deps, m_dep])
# tests of internals (linalg) link the static library and include src/
porient_internal_inc = porient_src_inc


pkg = import('pkgconfig')
# Libs.private in link order, so that `pkg-config --static --libs porient` alone links a
# fully static program: LAPACKE, LAPACK, BLAS (Debian's generic names, as linked above),
# the Fortran runtime that the static reference LAPACK and BLAS need (libgfortran with its
# libquadmath), and libm last, which all of them use. Requires.private lapacke listed -lm
# before LAPACK and no Fortran runtime (the static link failed on _gfortran_stop_string and
# logf).
porient_libs_private = []
if use_lapack
  porient_libs_private += ['-llapacke', '-llapack', '-lblas']
  foreach l : ['gfortran', 'quadmath']
    if cc.find_library(l, required : false).found()
      porient_libs_private += '-l' + l
    endif
  endforeach
endif
porient_libs_private += '-lm'
pkg.generate(porient_lib.get_shared_lib(),
  name : 'porient',
  description : 'Photogrammetric orientation: DLT, fundamental/essential matrix, trifocal tensor',
  libraries_private : porient_libs_private,
  filebase : 'porient')
