# part models (src/LAYERS): the built-in models of the robust engine (F, E, P, T, R: the
# resection, H: the homography), one file each, and the
# po_ransac_* / po_refine_* entry points
models_sources = files('robust_models.c', 'model_f.c', 'model_e.c', 'model_p.c', 'model_t.c',
  'model_r.c',
  'homography_model.c')
