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
  'trifocal' : 'three/test_trifocal.c',
  'three_images' : 'three/test_three_images.c',
  'extraction' : 'three/test_extraction.c',
  'orientation' : 'three/test_orientation.c',
  'three_images_optimal' : 'three/test_three_images_optimal.c',
  'trifocal_covariance' : 'three/test_trifocal_covariance.c',
  'segments_vce' : 'three/test_segments_vce.c',
  'linear_vce' : 'three/test_linear_vce.c',
  'segments_covariance' : 'three/test_segments_covariance.c',
  'resection' : 'one/test_resection.c',
  'resection_lines' : 'one/test_resection_lines.c',
  'status' : 'test_status.c',
  'geometry' : 'geom/test_geometry.c',
  'uncertain_tests' : 'geom/test_uncertain_tests.c',
  'camera' : 'geom/test_camera.c',
  'epipolar' : 'two/test_epipolar.c',
  'distortion' : 'geom/test_distortion.c',
  'two_images' : 'two/test_two_images.c',
  'fundamental_7pt' : 'two/test_fundamental_7pt.c',
  'focal' : 'two/test_focal.c',
  'essential' : 'two/test_essential.c',
  'essential_5pt' : 'two/test_essential_5pt.c',
  'relative' : 'two/test_relative.c',
  'dlt_covariance' : 'one/test_dlt_covariance.c',
  'dlt_vce' : 'one/test_dlt_vce.c',
  'fundamental_covariance' : 'two/test_fundamental_covariance.c',
  'homography' : 'two/test_homography.c',
  'robust' : 'robust/test_robust.c',
  'model_f' : 'models/test_model_f.c',
  'model_e' : 'models/test_model_e.c',
  'model_p' : 'models/test_model_p.c',
  'model_t' : 'models/test_model_t.c',
  'robust_models' : 'models/test_robust_models.c',
  'exchange' : 'io/test_exchange.c',
  'scan' : 'io/test_scan.c',
  'print' : 'io/test_print.c',
  'grid' : 'io/test_grid.c',
  'distortion_grid' : 'io/test_distortion_grid.c',
  'formats' : 'io/test_formats.c',
  'colmap' : 'io/test_colmap.c',
  'opencv_calib' : 'io/test_opencv_calib.c',
  'bundler' : 'io/test_bundler.c',
  'contracts' : 'test_contracts.c',
  'fuzz_findings' : 'test_fuzz_findings.c',
}
internal_tests = {
  'one_image' : 'one/test_one_image.c',
  'projection' : 'one/test_projection.c',
  'decompose' : 'one/test_decompose.c',
  'conditioning' : 'geom/test_conditioning.c',
  'linalg' : 'la/test_linalg.c',
  'lm' : 'la/test_lm.c',
  'la_small' : 'la/test_la_small.c',
  'kernels' : 'embedded/test_kernels.c',
}

two_fixtures = files('two/two_fixtures.c')
relative_fixtures = files('two/relative_fixtures.c')
public_extra = {'epipolar' : two_fixtures, 'two_images' : two_fixtures,
  'fundamental_7pt' : two_fixtures, 'focal' : two_fixtures, 'essential' : relative_fixtures,
  'essential_5pt' : relative_fixtures, 'relative' : relative_fixtures}
three_fixtures = files('three/three_fixtures.c')
foreach t : ['trifocal', 'three_images', 'extraction', 'orientation', 'three_images_optimal',
    'linear_vce', 'segments_vce']
  public_extra += {t : three_fixtures}
endforeach
covariance_fixtures = files('three/covariance_fixtures.c')
foreach t : ['trifocal_covariance', 'segments_covariance']
  public_extra += {t : covariance_fixtures}
endforeach
models_fixtures = files('models/models_fixtures.c')
foreach t : ['robust', 'model_f', 'model_e', 'model_p', 'model_t', 'robust_models']
  public_extra += {t : models_fixtures}
endforeach
foreach name, src : public_tests
  exe = executable('test_' + name, [src, public_extra.get(name, [])],
    c_args : test_c_args + ['-DPORIENT_MESON_VERSION="' + meson.project_version() + '"'],
    link_with : testutil, dependencies : [porient_dep, cmocka_dep, m_dep])
  test(name, exe, env : test_env, suite : 'c', timeout : 120)
endforeach
# With LAPACK the library has no built-in kernels (src/meson.build): the test that compares
# them with LAPACK compiles them itself.
# The scenes a part's tests share are compiled into each of them (tests/PART/PART_fixtures.c).
one_fixtures = files('one/one_fixtures.c')
internal_extra = {'kernels' : use_lapack ? linalg_builtin_src : [],
  'one_image' : one_fixtures, 'projection' : one_fixtures, 'decompose' : one_fixtures}
foreach name, src : internal_tests
  exe = executable('test_' + name, [src, internal_extra.get(name, [])],
    include_directories : porient_internal_inc, c_args : test_c_args,
    link_with : testutil, dependencies : [porient_static_dep, cmocka_dep, m_dep])
  test(name, exe, env : test_env, suite : 'c', timeout : 120)
endforeach

# the linear tensor's covariance: the same source, its own program (tests/three/...)
test('trifocal_linear_covariance', executable('test_trifocal_linear_covariance',
    ['three/test_trifocal_covariance.c', covariance_fixtures], c_args : test_c_args + ['-DPO_LINEAR_ONLY'],
    link_with : testutil, dependencies : [porient_dep, cmocka_dep, m_dep]),
  env : test_env, suite : 'c', timeout : 300)

# The long Monte Carlo runs, not in the default run:
#   meson test -C build --setup mc --suite mc
add_test_setup('default', exclude_suites : ['mc'], is_default : true)
add_test_setup('mc')
test('trifocal_covariance_mc', executable('test_trifocal_covariance_mc',
    ['three/test_trifocal_covariance.c', covariance_fixtures], c_args : test_c_args + ['-DPO_MC_TRIALS=5000'],
    link_with : testutil, dependencies : [porient_dep, cmocka_dep, m_dep]),
  env : test_env, suite : 'mc', timeout : 600)
test('trifocal_linear_covariance_mc', executable('test_trifocal_linear_covariance_mc',
    ['three/test_trifocal_covariance.c', covariance_fixtures],
    c_args : test_c_args + ['-DPO_MC_TRIALS=5000', '-DPO_LINEAR_ONLY'],
    link_with : testutil, dependencies : [porient_dep, cmocka_dep, m_dep]),
  env : test_env, suite : 'mc', timeout : 600)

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
