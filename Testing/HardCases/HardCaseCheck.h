// What every hard case must show, on one backend, by both traversal methods (HARD_CASES.md):
// no NaN or Inf pixel and zero NaN pixels in the stats; no more lost (and recovered) rays than
// the case allows; the image equal to the double-precision reference within the case's
// tolerance (plus each pixel's ambiguity); the same for the camera moved by 1e-6 of the scene
// against the moved reference; bit-identical images from two renders; the scene without the
// defect, where the case has one. Failures are GoogleTest failures; one table row per method
// goes to stdout.
#pragma once

#include <vector>

#include "Backend.h"
#include "HardCaseScenes.h"

namespace sqtest
{

/// The backends this build has: Embree, and Vulkan when built in.
std::vector<sq::BackendKind> backendsOfThisBuild();

void checkHardCase(const HardCase& hardCase, sq::BackendKind kind);

} // namespace sqtest
