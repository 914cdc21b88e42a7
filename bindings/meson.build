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
  # mypy over the package with pyproject.toml's [tool.mypy] (skipped, 77, without mypy)
  test('python-types', python,
    args : [meson.project_source_root() / 'tools/check-types.py',
      meson.project_build_root() / 'mypy-cache'],
    suite : 'python', timeout : 300)
endif
# `ninja -C build api-docs`: the Python API reference (pdoc) as HTML in build/api
# (documenting the library of this build)
run_target('api-docs', command : [files('../tools/api-docs.sh'),
  meson.project_build_root() / 'api'], depends : porient_lib.get_shared_lib(),
  env : {'PORIENT_LIBRARY' : porient_lib.get_shared_lib().full_path()})

# `python3 -c "import porient"` from the build tree: a link to the package in build/
run_command('ln', '-sfn', meson.current_source_dir() / 'python' / 'porient',
  meson.project_build_root() / 'porient', check : false)
# The package's modules, installed by `meson install` as well: beside the library in the
# wheel (-Dpython_package=true, pyproject.toml: platform-specific), or into the Python's
# site-packages, where the package loads the library of libdir by its SONAME
porient_py_sources = files('python/porient/__init__.py', 'python/porient/_lib.py',
  'python/porient/camera.py', 'python/porient/exchange.py', 'python/porient/geometry.py',
  'python/porient/one_image.py', 'python/porient/relative.py', 'python/porient/resection.py',
  'python/porient/robust.py',
  'python/porient/three_images.py', 'python/porient/two_images.py',
  'python/porient/opencv.py', 'python/porient/plot.py', 'python/porient/distortion.py',
  'python/porient/colmap.py', 'python/porient/uncertainty.py', 'python/porient/residuals.py',
  'python/porient/batch.py', 'python/porient/uncertain3.py',
  'python/porient/homography.py',
  'python/porient/_checks.py', 'python/porient/_doc.py', # shared checks, docstring pieces
  # PEP 561: the package ships its type hints (a wheel and `meson install` alike)
  'python/porient/py.typed')
porient_py = import('python').find_installation(required : get_option('python_package'))
if porient_py.found()
  porient_py.install_sources(porient_py_sources, subdir : 'porient',
    pure : not get_option('python_package'))
endif
if not get_option('python_package')
  subdir('fortran')
endif
