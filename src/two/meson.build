# part two (src/LAYERS): two images, EN §3 / DE §4: F from two P, 7- and 8-point F, E
# (two_images.c); relative orientation (relative.c)
two_sources = files('two_images.c', 'relative.c', 'homography.c', 'homography_decompose.c')
