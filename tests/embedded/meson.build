# Embedded gates (issue 8): in the no-malloc and no-stdio builds the static library must
# reference neither (checked with nm on the archive, like libdeflate). The kernel test
# test_kernels.c is registered with the internal tests in tests/meson.build.
nm_prog = find_program('nm', required : false)
embedded_sh = find_program('sh')
porient_static_lib = porient_lib.get_static_lib()
foreach kind : ['malloc', 'stdio']
  if get_option(kind).disabled() and nm_prog.found()
    test('no-' + kind, embedded_sh,
      args : [files('check_symbols.sh'), nm_prog.full_path(), porient_static_lib, kind],
      suite : 'embedded', depends : porient_static_lib)
  endif
endforeach

# tools/compare-backends.sh runs this in a LAPACK and a no-LAPACK build and compares
backend_dump = executable('backend_dump', 'backend_dump.c',
  dependencies : [porient_dep, m_dep])
