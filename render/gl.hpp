// The OpenGL declarations every GL-using file of render/ includes. libOSMesa exports every GL
// entry point itself, so the prototypes are declared and called directly (no loader, and never
// libGL next to OSMesa: the two dispatch tables would fight and frames would come out black).
#pragma once

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES
#endif
#include <GL/gl.h>
#include <GL/glext.h>
