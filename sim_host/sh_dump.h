/* sh_dump: the built world's geometry as JSON (every shape's faces in world
 * coordinates, every connector) for the robot pictures. */
#ifndef SH_DUMP_H
#define SH_DUMP_H

#include <stdio.h>

#include "ph_world.h"

void sh_dump_geometry(FILE *f, const ph_world *w);

#endif
