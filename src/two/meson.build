# part two (src/LAYERS): two images, EN §5 / DE §4: F from two P, 7- and 8-point F, E
# (two_images.c: the 8-point F; epipolar.c, fundamental_7pt.c, focal.c, essential.c,
# essential_5pt.c); relative orientation and triangulation (relative.c); the homography (homography.c,
# homography_decompose.c)
two_sources = files('epipolar.c', 'two_images.c', 'fundamental_7pt.c', 'focal.c', 'essential.c',
  'essential_5pt.c', 'relative.c', 'fundamental_covariance.c', 'relative_covariance.c', 'homography.c',
  'homography_decompose.c')
