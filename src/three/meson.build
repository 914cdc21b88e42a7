# part three (src/LAYERS): three images, EN §6 / DE §5: the tensor, transfer, residuals
# (trifocal.c), extraction (extraction.c), orientation (orientation.c), the linear estimate
# (three_images.c), the algebraic (algebraic.c) and the Euclidean one (euclidean.c), the
# maximum-likelihood estimate
# (three_images_optimal.c)
# the covariances of the transfer and the optimal tensor (trifocal_covariance.c)
three_sources = files('trifocal.c', 'extraction.c', 'orientation.c', 'three_images.c',
  'algebraic.c', 'euclidean.c',
  'three_images_optimal.c', 'trifocal_covariance.c', 'linear_vce.c')
