cmocka_dep = dependency('cmocka')
test_env = environment()
test_env.set('CMOCKA_MESSAGE_OUTPUT', 'stdout')
test_env.set('PORIENT_TEST_DATA', meson.current_source_dir() / 'data')

# NAN and INFINITY are float constants: clang's -Wdouble-promotion flags every use in a
# double context. The library itself keeps the warning; the tests use the macros freely.
test_c_args = cc.get_supported_arguments(['-Wno-double-promotion'])

testutil = static_library('testutil', 'testutil.c',
  include_directories : inc, dependencies : [cmocka_dep, m_dep])

# One CMocka program per source file, in the folder of its part (src/LAYERS). Public-API tests link the shared library (what
# users get); tests of internals link the static one.
public_tests = {
  'three_images' : 'three/test_three_images.c',
  'resection' : 'one/test_resection.c',
  'status' : 'test_status.c',
  'geometry' : 'geom/test_geometry.c',
  'camera' : 'geom/test_camera.c',
  'two_images' : 'two/test_two_images.c',
  'relative' : 'two/test_relative.c',
  'robust' : 'robust/test_robust.c',
  'exchange' : 'io/test_exchange.c',
  'scan' : 'io/test_scan.c',
  'print' : 'io/test_print.c',
  'grid' : 'io/test_grid.c',
  'formats' : 'io/test_formats.c',
  'contracts' : 'test_contracts.c',
  'fuzz_findings' : 'test_fuzz_findings.c',
}
internal_tests = {
  'one_image' : 'one/test_one_image.c',
  'conditioning' : 'geom/test_conditioning.c',
  'linalg' : 'la/test_linalg.c',
  'lm' : 'la/test_lm.c',
  'la_small' : 'la/test_la_small.c',
  'kernels' : 'embedded/test_kernels.c',
}

foreach name, src : public_tests
  exe = executable('test_' + name, src,
    c_args : test_c_args + ['-DPORIENT_MESON_VERSION="' + meson.project_version() + '"'],
    link_with : testutil, dependencies : [porient_dep, cmocka_dep, m_dep])
  test(name, exe, env : test_env, suite : 'c', timeout : 120)
endforeach
# With LAPACK the library has no built-in kernels (src/meson.build): the test that compares
# them with LAPACK compiles them itself.
internal_extra = {'kernels' : use_lapack ? linalg_builtin_src : []}
foreach name, src : internal_tests
  exe = executable('test_' + name, [src, internal_extra.get(name, [])],
    include_directories : porient_internal_inc, c_args : test_c_args,
    link_with : testutil, dependencies : [porient_static_dep, cmocka_dep, m_dep])
  test(name, exe, env : test_env, suite : 'c', timeout : 120)
endforeach

# README's first example in C, built and run so it cannot rot (tests/python/test_readme.py
# runs the Python one)
test('example-first', executable('example_first', '../examples/first.c',
  dependencies : [porient_dep]), suite : 'c')

# The contract fuzzer of the public API without libFuzzer (any compiler): its seed corpus,
# then 500 inputs of a fixed PRNG (tests/fuzz/fuzz_api.c); the ASan + UBSan build of CI
# runs it sanitised.
test('fuzz-api-replay', executable('fuzz_api_replay', 'fuzz/fuzz_api.c',
    c_args : test_c_args + ['-DPO_FUZZ_DRIVER'], dependencies : [porient_dep, m_dep]),
  args : [meson.current_source_dir() / 'fuzz' / 'corpus_api'], suite : 'c', timeout : 120)

subdir('abi')
if get_option('fuzz') and cc.get_id() == 'clang'
  subdir('fuzz')
endif
subdir('embedded')
