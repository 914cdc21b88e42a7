sh = find_program('sh')
shared_lib = porient_lib.get_shared_lib()
test('abi-exports', sh,
  args : [files('check_exports.sh'), shared_lib, map_file, meson.project_source_root() / 'include'],
  suite : 'abi', depends : shared_lib)
test('abi-static', sh,
  args : [files('check_static.sh'), porient_lib.get_static_lib()],
  suite : 'abi', depends : porient_lib.get_static_lib())
cxx_cmd = ''
if add_languages('cpp', required : false, native : false)
  cxx_cmd = ' '.join(meson.get_compiler('cpp').cmd_array())
endif
test('abi-headers', sh,
  args : [files('check_headers.sh'), meson.project_source_root() / 'include',
          ' '.join(cc.cmd_array()), cxx_cmd],
  suite : 'abi')
test('abi-install', sh,
  args : [files('check_install.sh'), meson.project_build_root(), meson.project_source_root(),
          ' '.join(cc.cmd_array())],
  suite : 'abi', depends : porient_installed, is_parallel : false)
if get_option('b_sanitize') == 'none' and find_program('abidiff', required : false).found()
  test('abi-baseline', sh,
    args : [files('check_abidiff.sh'), shared_lib, meson.project_source_root()],
    suite : 'abi', depends : shared_lib)
endif
# the Python of the venv for the two checks below
venv_py = find_program(meson.project_source_root() / '.venv/bin/python3', 'python3',
  required : false)
# docs/spec-map.md against the papers' numbering and the citations in src/ and include/
if venv_py.found()
  test('spec-map', venv_py,
    args : [files('check_spec_map.py'), meson.project_source_root()], suite : 'docs')
endif
# the layering of src/LAYERS: nm over the objects of the static library (the same objects as
# the shared one) and the #include lines of src/
layers_nm = find_program('nm', required : false)
if venv_py.found() and layers_nm.found()
  test('abi-layers', venv_py,
    args : [files('check_layers.py'), layers_nm.full_path(), porient_lib.get_static_lib(),
            meson.project_source_root()],
    suite : 'abi', depends : porient_lib.get_static_lib())
endif
