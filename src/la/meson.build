# part la (src/LAYERS): the dense kernels. linalg_common.c (Cholesky, least squares, null
# vectors over poi_svd), lm.c (the one Levenberg-Marquardt driver), small_tmpl.h (the fixed-
# size kernels, instantiated per size). poi_svd/poi_eig_sym come from LAPACKE (linalg.c) or
# from the built-in Jacobi kernels (linalg_builtin.c). With LAPACK nothing calls the kernels,
# so they are left out of the library (tools/check-reachable.sh fails on unreachable code);
# tests/embedded/test_kernels.c compiles them itself to compare them with LAPACK.
la_sources = files('linalg_common.c', 'lm.c', 'poly_roots.c')
linalg_builtin_src = files('linalg_builtin.c')
if use_lapack
  la_sources += files('linalg.c')
else
  la_sources += files('linalg_nolapack.c') + linalg_builtin_src
endif
