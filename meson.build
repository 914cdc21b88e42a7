project('porient', 'c',
  version : '0.1.0',
  license : 'MIT',
  meson_version : '>= 1.0.0',
  default_options : ['c_std=c99', 'warning_level=3', 'default_library=both',
                     'buildtype=debugoptimized'])

# SONAME policy (ABI.md): the SONAME carries the ABI major, bumped only on an incompatible
# change; additions get a new node in src/porient.map and a minor version.
abi_major = '0'
cc = meson.get_compiler('c')

warn = ['-Wmissing-prototypes', '-Wstrict-prototypes', '-Wshadow', '-Wcast-qual',
        '-Wdouble-promotion', '-Werror=vla', '-Wno-long-long']
add_project_arguments(cc.get_supported_arguments(warn), language : 'c')

m_dep = cc.find_library('m', required : false)

# LAPACKE from Debian's liblapacke-dev; link the generic names only, so that OpenBLAS or
# reference LAPACK is chosen at run time by Debian's alternatives.
lapack_deps = []
use_lapack = false
if not get_option('lapack').disabled()
  lapacke_dep = dependency('lapacke', required : false)
  if not lapacke_dep.found()
    lapacke_lib = cc.find_library('lapacke', required : get_option('lapack'))
    if lapacke_lib.found()
      lapacke_dep = declare_dependency(dependencies : [lapacke_lib,
        cc.find_library('lapack', required : false), cc.find_library('blas', required : false)])
    endif
  endif
  if lapacke_dep.found()
    lapack_deps = [lapacke_dep]
    use_lapack = true
  endif
endif

inc = include_directories('include')
subdir('src')
install_headers('include/porient.h')
install_subdir('include/porient', install_dir : get_option('includedir'))
# Every installed target, so that the tests that install or run them declare them as
# `depends:` and `meson setup b && meson test -C b` works without a separate `ninja` first.
porient_installed = [porient_lib.get_shared_lib(), porient_lib.get_static_lib()]
porient_tool_dep = []
if get_option('tools')
  subdir('tools')
  porient_tool_dep = [porient_tool]
  porient_installed += porient_tool
endif
subdir('bindings')
# the man pages and the Doxygen reference (docs/meson.build); not in the wheel
if not get_option('python_package')
  subdir('docs')
endif
if get_option('tests')
  subdir('tests')
endif
