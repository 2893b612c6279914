#pragma once
// In a sanitized build, keeps the OpenGL libraries a GLFW window loaded until the
// process exits; elsewhere does nothing.
//
// Why: LeakSanitizer looks for leaks at exit, after glfwTerminate() has unloaded what
// GLFW loaded (libGL, libglvnd's libGLX and, through it, Mesa's libGLX_mesa and its DRI
// driver). Blocks that only those libraries' globals pointed to then look lost: on Xvfb
// dofbox-view died with "Direct leak of 5323 byte(s) in 255 object(s) allocated from
// strdup", every frame "<unknown module>" (the module was gone, so no suppression could
// name it), though nothing was lost while the program ran. Kept loaded, the libraries'
// globals still reach those blocks at the check (issue 15).
namespace dofbox::detail {

/// Marks every loaded libGL*, libEGL*, libglapi and *_dri shared object RTLD_NODELETE
/// (a no-op unless built with -fsanitize=address). Call after the GL context exists.
void keep_gl_libraries_loaded_for_leak_check();

}  // namespace dofbox::detail
