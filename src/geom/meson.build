# part geom (src/LAYERS): projective geometry of points, lines and planes (geometry.c), the
# camera's calibration and rotation parameters (camera.c), the one conditioning (conditioning.c),
# the lens distortion models (distortion.c), the tests of uncertain relations
# (uncertain_tests.c)
geom_sources = files('geometry.c', 'camera.c', 'conditioning.c', 'distortion.c',
  'uncertain_tests.c')
