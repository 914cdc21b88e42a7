/*
 * porient — photogrammetric orientation procedures for one, two and three images, from
 * points and straight lines, in projective terms (W. Förstner, "New Orientation
 * Procedures" / "Moderne Orientierungsverfahren"). This is the one public header: the
 * whole stable C ABI, grouped by the spec's sections. Every exported name starts with po_.
 */
#ifndef PORIENT_H
#define PORIENT_H

#include "porient/common.h"      /* status codes, version, conventions */
#include "porient/geometry.h"    /* spec §2: homogeneous geometry, Plücker lines */

#endif /* PORIENT_H */
