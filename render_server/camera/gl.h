// OpenGL for the camera: Mesa's libOSMesa exports the GL 4.5 core entry points itself,
// so the prototypes of <GL/glext.h> are used directly (no loader).
#pragma once

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>
