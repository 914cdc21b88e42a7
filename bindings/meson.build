# Python binding tests (pytest), registered as meson tests in the suite 'python'.
python = find_program(meson.project_source_root() / '.venv/bin/python3', 'python3',
  required : false)
if python.found() and get_option('tests')
  py_env = environment()
  py_env.set('PORIENT_LIBRARY', porient_lib.get_shared_lib().full_path())
  py_env.set('PYTHONPATH', meson.current_source_dir() / 'python')
  py_env.set('PORIENT_TEST_DATA', meson.project_source_root() / 'tests/data')
  py_env.set('PORIENT_TOOL', meson.project_build_root() / 'tools/porient')
  test('python', python,
    args : ['-m', 'pytest', '-q', '-p', 'no:cacheprovider', meson.project_source_root() / 'tests/python'],
    env : py_env, suite : 'python', timeout : 600,
    depends : [porient_lib.get_shared_lib()] + porient_tool_dep, is_parallel : false)
endif

# `python3 -c "import porient"` from the build tree: a link to the package in build/
run_command('ln', '-sfn', meson.current_source_dir() / 'python' / 'porient',
  meson.project_build_root() / 'porient', check : false)
subdir('fortran')
