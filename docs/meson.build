# Generated documentation, from one source each so that it cannot drift:
#  - the man pages, by tools/gen-man.py: section 3 from the doc comments of the public
#    headers (porient(3), porient_GROUP(3) per header, po_FUNCTION(3) per PO_API function),
#    section 1 from docs/porient-tool.md (porient(1)); built by default
#    (`meson compile man-pages`) and installed by `meson install` into mandir/man1 and
#    mandir/man3;
#  - the HTML reference manual, by Doxygen from the same headers through
#    tools/doxygen-filter.py (the reader gen-man.py uses): `ninja -C build docs-html`,
#    not part of the default build, into build/docs/html; any warning fails it.
docs_python = find_program('python3')
docs_gen_man = files('../tools/gen-man.py')[0]
docs_man_args = ['--version', meson.project_version(),
  meson.project_source_root() / 'include', meson.current_source_dir() / 'porient-tool.md',
  meson.current_build_dir()]
# the outputs are the directories man1/ and man3/ (one page per function: the list
# follows the headers, so it is not spelled out here); run on every build, as the Fortran
# module is, so that a new header is seen too: the script rewrites only the pages whose
# text changed and removes those no longer generated
porient_man = custom_target('man-pages',
  output : ['man1', 'man3'],
  command : [docs_python, docs_gen_man] + docs_man_args,
  build_always_stale : true,
  build_by_default : true,
  install : true, install_dir : get_option('mandir'), install_tag : 'man')
porient_installed += porient_man

if get_option('tests')
  # every PO_API function has its page, every page is what the sources give now, and
  # groff renders each without a warning
  test('man-pages', docs_python, args : [docs_gen_man, '--check', '--groff'] + docs_man_args,
    depends : porient_man, suite : 'docs')
endif

doxygen = find_program('doxygen', required : false)
if doxygen.found()
  doxyfile = configure_file(input : 'Doxyfile.in', output : 'Doxyfile',
    configuration : {
      'VERSION' : meson.project_version(),
      'OUTDIR' : meson.current_build_dir(),
      'TOP' : meson.project_source_root(),
      'PYTHON' : docs_python.full_path(),
    })
  run_target('docs-html', command : [doxygen, doxyfile])
endif

if get_option('tests')
  # debian/libporient0.symbols lists exactly the symbols and version nodes of
  # src/porient.map (tools/gen-debian-symbols.py; dh_makeshlibs -c4 then compares it with
  # the built library when the package is built)
  test('debian-symbols', docs_python,
    args : [files('../tools/gen-debian-symbols.py'), '--check', map_path, abi_major,
      meson.project_source_root() / 'debian' / 'libporient0.symbols'],
    suite : 'abi')
endif
