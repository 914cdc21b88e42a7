# part io (src/LAYERS): the P-matrix exchange format of DE §3.1.2 (exchange.c), its text
# layer (scan.c: lines, tokens, numbers; print.c: exact %.17g without stdio), the correction
# grids and image conventions (grid.c), the camera-file importers and exporters (formats.c),
# lens models as correction grids and back (distortion_grid.c), COLMAP models (colmap_model.c),
# OpenCV calibration files (opencv_calib.c), Bundler files (bundler.c), long-line text (longtext.c)
io_sources = files('exchange.c', 'scan.c', 'grid.c', 'formats.c', 'print.c', 'distortion_grid.c',
  'colmap_model.c', 'opencv_calib.c', 'longtext.c', 'bundler.c')
