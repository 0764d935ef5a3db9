/* What a controller asks of one actuator for the next communication step. */
#ifndef GL_ACTUATOR_H
#define GL_ACTUATOR_H

#include "gl_config.h"

typedef enum {
    GL_MODE_VELOCITY = 0, /* target in rad/s, the host clips to the motor */
    GL_MODE_POSITION = 1  /* target angle in rad; the host goes the shortest
                             way on an endless joint and holds with a brake */
} gl_actuator_mode;

typedef struct {
    gl_actuator_mode mode;
    gl_real target;
} gl_command;

#endif
