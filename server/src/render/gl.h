// The one place that includes the GL headers: libOSMesa exports every gl*
// function, so prototypes are declared directly and libGL is never linked.
#pragma once
#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>
