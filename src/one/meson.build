# part one (src/LAYERS): one image, EN §3–4 / DE §3: projection, DLT from points and lines,
# decomposition of P, the covariances, P3P and the resection with known K; one file per topic
one_sources = files('projection.c', 'decompose.c', 'one_image.c', 'covariance.c',
  'dlt_covariance.c', 'dlt_vce.c',
  'p3p.c', 'resection.c', 'resection_lines.c')
