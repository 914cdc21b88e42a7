# Fortran binding (issue 8): the module `porient` (ISO_C_BINDING interfaces for every
# public function) is generated from the public headers by tools/gen-fortran.py at build
# time, so it follows the headers; built only when a Fortran compiler is found.
if add_languages('fortran', required : false, native : false)
  gen_python = find_program('python3')
  porient_f90 = custom_target('porient-f90',
    input : meson.project_source_root() / 'tools/gen-fortran.py',
    output : 'porient.f90',
    command : [gen_python, '@INPUT@', meson.project_source_root() / 'include', '@OUTPUT@'],
    # the script rewrites porient.f90 only when the headers changed what it generates
    build_always_stale : true,
    # installed as source: a .mod file is specific to one compiler and version
    install : true, install_dir : get_option('includedir') / 'porient')
  porient_installed += porient_f90
  porient_fortran = static_library('porient_fortran', porient_f90,
    fortran_args : meson.get_compiler('fortran').get_supported_arguments('-std=f2018'))
  if get_option('tests')
    test_fortran = executable('test_fortran', 'test_porient.f90',
      link_with : porient_fortran, dependencies : porient_dep)
    test('fortran', test_fortran, suite : 'fortran',
      env : ['PORIENT_TEST_DATA=' + meson.project_source_root() / 'tests/data'])
  endif
endif
