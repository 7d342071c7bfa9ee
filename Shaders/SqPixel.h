// What becomes of a pixel's colour once its ray is done: its 8-bit form, one definition for the
// host (RenderTypes.cxx quantizeImage, the Embree backend) and the GPU (FinishFrame.comp).
#ifndef SQ_PIXEL_H
#define SQ_PIXEL_H

#include "SqLanguage.h"

SQ_SHARED_BEGIN

/// A colour channel in 8 bits as a window shows it: 255 clamp(v, 0, 1) rounded, halves up.
SQ_FUNCTION int unorm8(float v)
{
  return int(floor(255.0f * clamp(v, 0.0f, 1.0f) + 0.5f));
}

SQ_SHARED_END

#endif // SQ_PIXEL_H
