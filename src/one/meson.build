# part one (src/LAYERS): one image, EN §3–4 / DE §3: projection, DLT from points and lines,
# decomposition of P; one file per topic
one_sources = files('projection.c', 'decompose.c', 'one_image.c')
