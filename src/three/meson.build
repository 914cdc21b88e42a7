# part three (src/LAYERS): three images, EN §4 / DE §5: the trifocal tensor, transfer,
# linear estimate (three_images.c); the algebraic, Euclidean and optimal estimates
# (three_images_optimal.c)
# the covariances of the transfer and the optimal tensor (trifocal_covariance.c)
three_sources = files('three_images.c', 'three_images_optimal.c', 'trifocal_covariance.c')
