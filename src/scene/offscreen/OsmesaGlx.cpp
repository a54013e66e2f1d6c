// OSMesa context and GLX stand-ins (see seisview/scene/OsmesaContext.h).
//
// GLEW, which VTK uses, takes its function pointers from glXGetProcAddressARB and checks GLX's
// version and extensions for the current display. With these definitions in the executable
// (exported: ENABLE_EXPORTS) and libOSMesa linked before the VTK libraries (so that GL's entry
// points resolve to Mesa's offscreen library, not to the GLVND dispatcher), GLEW initialises on
// the OSMesa context and VTK renders with llvmpipe, without any X display.

#include "seisview/scene/OsmesaContext.h"

#include <GL/osmesa.h>

#include <cstring>
#include <stdexcept>
#include <string>

extern "C" {

// Same linkage names as GLX's (<GL/glx.h> is not included: its X types are not needed here).

// GLEW only compares the display with null and hands it back to the functions below.
static int fakeDisplay;

__attribute__((visibility("default"))) void* glXGetCurrentDisplay() {
    return &fakeDisplay;
}

__attribute__((visibility("default"))) int glXQueryVersion(void* /*display*/, int* major,
                                                           int* minor) {
    if (major != nullptr) {
        *major = 1;
    }
    if (minor != nullptr) {
        *minor = 4;
    }
    return 1;
}

__attribute__((visibility("default"))) const char* glXGetClientString(void* /*display*/, int name) {
    switch (name) {
        case 1:  // GLX_VENDOR
            return "seisview OSMesa stand-in";
        case 2:  // GLX_VERSION
            return "1.4";
        default:  // GLX_EXTENSIONS
            return "";
    }
}

__attribute__((visibility("default"))) const char* glXQueryExtensionsString(void* /*display*/,
                                                                            int /*screen*/) {
    return "";
}

// GLX's own functions are not Mesa's to give: OSMesaGetProcAddress returns a do-nothing dispatch
// entry for any unknown name that starts with "gl", so GLEW would get a glXGetCurrentDisplay that
// returns null and fail with GLEW_ERROR_NO_GLX_DISPLAY ("Unknown error" in VTK's log). The
// stand-ins above answer for GLX; other GLX names have no function.
static OSMESAproc procAddress(const GLubyte* name) {
    const char* n = reinterpret_cast<const char*>(name);
    if (std::strncmp(n, "glX", 3) != 0) {
        return OSMesaGetProcAddress(n);
    }
    if (std::strcmp(n, "glXGetCurrentDisplay") == 0) {
        return reinterpret_cast<OSMESAproc>(&glXGetCurrentDisplay);
    }
    if (std::strcmp(n, "glXQueryVersion") == 0) {
        return reinterpret_cast<OSMESAproc>(&glXQueryVersion);
    }
    if (std::strcmp(n, "glXGetClientString") == 0) {
        return reinterpret_cast<OSMESAproc>(&glXGetClientString);
    }
    if (std::strcmp(n, "glXQueryExtensionsString") == 0) {
        return reinterpret_cast<OSMESAproc>(&glXQueryExtensionsString);
    }
    return nullptr;
}

__attribute__((visibility("default"))) OSMESAproc glXGetProcAddressARB(const GLubyte* name) {
    return procAddress(name);
}

__attribute__((visibility("default"))) OSMESAproc glXGetProcAddress(const GLubyte* name) {
    return procAddress(name);
}

}  // extern "C"

namespace seisview::scene {

OsmesaContext::OsmesaContext(int width, int height)
    : width_(width),
      height_(height),
      buffer_(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4, 0) {
    OSMesaContext context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    if (context == nullptr) {
        throw std::runtime_error("OSMesaCreateContextExt failed");
    }
    context_ = context;
    makeCurrent();
}

OsmesaContext::~OsmesaContext() {
    OSMesaDestroyContext(static_cast<OSMesaContext>(context_));
}

void OsmesaContext::makeCurrent() {
    if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(context_), buffer_.data(), GL_UNSIGNED_BYTE,
                           width_, height_)) {
        throw std::runtime_error("OSMesaMakeCurrent failed for " + std::to_string(width_) + "x" +
                                 std::to_string(height_));
    }
}

void OsmesaContext::finish() {
    glFinish();
}

const char* OsmesaContext::version() {
    const GLubyte* s = glGetString(GL_VERSION);
    return s != nullptr ? reinterpret_cast<const char*>(s) : "(none)";
}

const char* OsmesaContext::renderer() {
    const GLubyte* s = glGetString(GL_RENDERER);
    return s != nullptr ? reinterpret_cast<const char*>(s) : "(none)";
}

}  // namespace seisview::scene
