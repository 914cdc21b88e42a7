%YAML:1.0
---
# written as cv::FileStorage writes a calibrateCamera result (tool import tests)
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 520., 0., 319.5, 0., 518., 239.5, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.12, 0.05, 1.e-03, -5.e-04, -0.01 ]
avg_reprojection_error: 0.21
