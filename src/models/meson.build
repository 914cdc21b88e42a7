# part models (src/LAYERS): the built-in models of the robust engine (F, E, P, T) and the
# po_ransac_* / po_refine_* entry points
models_sources = files('robust_models.c', 'model_f.c', 'model_e.c', 'model_p.c', 'model_t.c',
  'homography_model.c')
