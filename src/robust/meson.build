# part robust (src/LAYERS): the robust engine (RANSAC/MSAC with local optimisation) over
# the model interface po_robust_model; it knows no model
robust_sources = files('rng.c', 'options.c', 'mestimator.c', 'robust.c')
