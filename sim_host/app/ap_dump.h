/* ap_dump: the built world's geometry as JSON (every shape's faces in world
 * coordinates, every connector) for the robot pictures. */
#ifndef AP_DUMP_H
#define AP_DUMP_H

#include <stdio.h>

#include "physics/ph_world.h"

/* 0, or -1 if the JSON could not be made (a name or path that is not
 * UTF-8, no memory) or written. */
int ap_dump_geometry(FILE *f, const ph_world *w);

#endif
