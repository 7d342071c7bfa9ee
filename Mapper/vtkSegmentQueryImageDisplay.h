// Draws the mapper's image into the renderer's viewport, pixel for pixel.
//
// vtkRayCastImageDisplayHelper (VTK's unstructured-grid ray cast mapper uses it) maps the
// texture's first and last texel centres onto the viewport's edges, so a W-pixel image is
// resampled onto W pixels at a scale of (W - 1) / W with linear filtering: up to half a pixel
// of shift and blur at the image's far edges (2.6e-3 RMSE on bluntfin_tet at 256x256, measured
// against the core's own image). Here texel edges map onto the viewport's edges: at the same
// size every pixel centre samples its own texel centre and the displayed image is the computed
// one to 8 bits; a smaller image (ImageSampleDistance > 1) is magnified bilinearly.
//
// The rays already stop at opaque geometry, so the image is drawn without the depth test,
// blended premultiplied (ONE, ONE_MINUS_SRC_ALPHA) over what is there.
#pragma once

#include "vtkNew.h"
#include "vtkSmartPointer.h"

class vtkOpenGLHelper;
class vtkRenderer;
class vtkTextureObject;
class vtkWindow;

class vtkSegmentQueryImageDisplay
{
public:
  vtkSegmentQueryImageDisplay();
  ~vtkSegmentQueryImageDisplay();
  vtkSegmentQueryImageDisplay(const vtkSegmentQueryImageDisplay&) = delete;
  vtkSegmentQueryImageDisplay& operator=(const vtkSegmentQueryImageDisplay&) = delete;

  /// Draws `rgba` (premultiplied, 8 bits per channel, width x height, bottom row first) over
  /// the whole viewport of `renderer`. False when the renderer has no OpenGL context.
  bool Draw(vtkRenderer* renderer, int width, int height, const unsigned char* rgba);

  void ReleaseGraphicsResources(vtkWindow* window);

private:
  vtkSmartPointer<vtkTextureObject> Texture;
  vtkOpenGLHelper* Quad = nullptr;
};
