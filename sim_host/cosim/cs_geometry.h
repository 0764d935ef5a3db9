/* cs_geometry: the robot's looks for the log (channel GEOMETRY): the
 * convex shapes of every part and the connectors of each module type in
 * the robot, in part frames, and each module's type.  With the part poses
 * of POSES this is all a viewer needs. */
#ifndef CS_GEOMETRY_H
#define CS_GEOMETRY_H

#include "common/sh_err.h"
#include "cosim/cs_bus.h"
#include "robot/rb_model.h"

/* Publishes the GEOMETRY message of model m (once, at the start). */
int cs_geometry_log(cs_bus *b, const rb_model *m, sh_err *err);

#endif
