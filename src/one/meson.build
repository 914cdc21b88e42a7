# part one (src/LAYERS): one image, EN §2 / DE §3: projection, DLT from points and lines,
# decomposition of P
one_sources = files('one_image.c', 'p3p.c', 'resection.c')
