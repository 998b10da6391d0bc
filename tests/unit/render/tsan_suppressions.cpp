// Under ThreadSanitizer (VISFORM_SANITIZE=thread): Mesa's llvmpipe
// (swrast_dri.so) is not instrumented and synchronises its rasterizer
// threads with its own futex-based fences, which TSan cannot see; every
// glReadPixels after a draw is then reported as a race inside Mesa. Debian's
// OpenCV (its parallel_for pool, used by aruco and GaussianBlur) is not
// instrumented either. Silence reports that have a Mesa or OpenCV frame —
// our own code is still checked. Programs
// linking libs/render under TSan need the same, e.g.
// TSAN_OPTIONS=suppressions=libs/render/tsan.supp.
// A plain function when not built with TSan.

extern "C" const char* __tsan_default_suppressions();
extern "C" const char* __tsan_default_suppressions() {
  return "race:swrast_dri.so\n"
         "race:libgallium\n"
         "called_from_lib:swrast_dri.so\n"
         "race:libopencv_\n";
}
