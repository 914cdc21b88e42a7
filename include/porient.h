/*
 * porient — photogrammetric orientation procedures for one, two and three images, from
 * points and straight lines, in projective terms (W. Förstner, "New Orientation
 * Procedures" / "Moderne Orientierungsverfahren"). This is the one public header: the
 * whole stable C ABI, grouped by the sections of the English paper (EN §n; DE §n cites the
 * German one; docs/spec-map.md). Every exported name starts with po_.
 */
#ifndef PORIENT_H
#define PORIENT_H

#include "porient/common.h"      /* status codes, version, conventions */
#include "porient/geometry.h"    /* EN §2: homogeneous geometry, Plücker lines */
#include "porient/camera.h"      /* EN §3: calibration K, rotations */
#include "porient/one_image.h"   /* EN §3-4: projection, DLT, K R X0 decomposition */
#include "porient/resection.h"   /* EN §4 calibrated: P3P, PnP, ML and robust resection */
#include "porient/two_images.h"  /* EN §5.1-5.2: fundamental matrix, 7/8-point, focal lengths */
#include "porient/relative.h"    /* EN §5.1-5.2: essential matrix, 5-point, relative orientation, triangulation */
#include "porient/homography.h"    /* the plane homography, pose from a plane, decomposition */
#include "porient/three_images.h" /* EN §6: trifocal tensor, transfer, estimation */
#include "porient/robust.h"      /* EN §7: robust estimation over every model */
#include "porient/exchange.h"    /* DE §3.1.2: P-matrix exchange format, camera files */
#include "porient/distortion.h"  /* lens distortion: OpenCV, COLMAP, photogrammetric models */
#include "porient/distortion_grid.h" /* lens models as DE §3.1.2 correction grids and back */
#include "porient/colmap.h"      /* COLMAP sparse models, text and binary, every camera model */
#include "porient/opencv_calib.h" /* OpenCV calibration files (FileStorage YAML/XML) */
#include "porient/bundler.h"     /* Bundler v0.3 bundle files, radial terms */

#endif /* PORIENT_H */
