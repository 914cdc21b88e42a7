# one file per command group; cmd.h is what they share, porient_tool.h what porient.c gives
porient_tool = executable('porient', 'porient.c', 'cmd_common.c', 'cameras.c',
  'cmd_robust.c', 'cmd_one.c', 'cmd_resect.c', 'cmd_resect_lines.c', 'cmd_convert.c',
  'cmd_two.c', 'cmd_three.c', 'svg.c', 'cmd_uncertainty.c', 'cmd_homography.c', 'cmd_import.c',
  'cmd_points.c',
  dependencies : [porient_dep, m_dep], install : true)

# The benchmark: built, never run by `meson test` (speed is not a unit test).
bench_sources = files('bench/bench.c', 'bench/bench_geometry.c', 'bench/bench_one_image.c',
  'bench/bench_two_images.c', 'bench/bench_relative.c', 'bench/bench_three_images.c',
  'bench/bench_robust.c', 'bench/bench_distortion.c', 'bench/bench_homography.c',
  'bench/bench_resection.c')
bench_deps = [porient_dep, m_dep]
bench_c_args = []
# OpenCV peers (C++), built when opencv4 is found: same-run ratios
opencv_dep = dependency('opencv4', required : false)
if opencv_dep.found() and add_languages('cpp', required : false, native : false)
  bench_sources += files('bench/bench_two_images_cv.cpp', 'bench/bench_relative_cv.cpp',
    'bench/bench_robust_cv.cpp', 'bench/bench_distortion_cv.cpp', 'bench/bench_homography_cv.cpp',
    'bench/bench_resection_cv.cpp')
  bench_deps += opencv_dep
  bench_c_args += ['-DPORIENT_BENCH_OPENCV']
endif
# OpenGV peer of the five-point solver (libopengv-dev, header-only Eigen), when found
opengv_lib = meson.get_compiler('c').find_library('opengv', required : false)
eigen_dep = dependency('eigen3', required : false)
if opengv_lib.found() and eigen_dep.found() and add_languages('cpp', required : false, native : false)
  bench_sources += files('bench/bench_relative_gv.cpp', 'bench/bench_resection_gv.cpp')
  bench_deps += [opengv_lib, eigen_dep]
  bench_c_args += ['-DPORIENT_BENCH_OPENGV']
endif
# one_image peers (OpenCV decomposeProjectionMatrix, an Eigen DLT) in one C++ file
eigen_one = dependency('eigen3', required : false)
if (opencv_dep.found() or eigen_one.found()) and add_languages('cpp', required : false, native : false)
  bench_sources += files('bench/bench_one_image_peer.cpp')
  if eigen_one.found()
    bench_deps += eigen_one
    bench_c_args += ['-DPORIENT_BENCH_EIGEN']
  endif
endif
executable('porient-bench', bench_sources,
  include_directories : include_directories('bench'),
  c_args : bench_c_args,
  cpp_args : bench_c_args,
  dependencies : bench_deps)
