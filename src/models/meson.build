# part models (src/LAYERS): the built-in models of the robust engine (F, E, P, T) and the
# po_ransac_* / po_refine_* entry points
models_sources = files('robust_models.c', 'homography_model.c')
