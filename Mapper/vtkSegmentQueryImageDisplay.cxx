#include "vtkSegmentQueryImageDisplay.h"

#include "vtkOpenGLError.h"
#include "vtkOpenGLHelper.h"
#include "vtkOpenGLRenderUtilities.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkOpenGLVertexArrayObject.h"
#include "vtkRenderer.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"

namespace
{
const char* VertexShader = R"(//VTK::System::Dec
in vec4 vertexMC;
in vec2 tcoordMC;
out vec2 tcoordVC;
void main()
{
  tcoordVC = tcoordMC;
  gl_Position = vertexMC;
}
)";

const char* FragmentShader = R"(//VTK::System::Dec
//VTK::Output::Dec
in vec2 tcoordVC;
uniform sampler2D source;
void main()
{
  gl_FragData[0] = texture2D(source, tcoordVC);
}
)";
} // namespace

vtkSegmentQueryImageDisplay::vtkSegmentQueryImageDisplay()
  : Texture(vtkSmartPointer<vtkTextureObject>::New())
{
}

vtkSegmentQueryImageDisplay::~vtkSegmentQueryImageDisplay()
{
  delete this->Quad;
}

bool vtkSegmentQueryImageDisplay::Draw(vtkRenderer* renderer, int width, int height, const unsigned char* rgba)
{
  auto* context = vtkOpenGLRenderWindow::SafeDownCast(renderer->GetRenderWindow());
  if (!context)
  {
    return false;
  }
  vtkOpenGLClearErrorMacro();
  this->Texture->SetContext(context);
  this->Texture->Create2DFromRaw(width, height, 4, VTK_UNSIGNED_CHAR, const_cast<unsigned char*>(rgba));
  this->Texture->SetMinificationFilter(vtkTextureObject::Linear);
  this->Texture->SetMagnificationFilter(vtkTextureObject::Linear);
  this->Texture->SetWrapS(vtkTextureObject::ClampToEdge);
  this->Texture->SetWrapT(vtkTextureObject::ClampToEdge);

  if (!this->Quad)
  {
    this->Quad = new vtkOpenGLHelper;
  }
  vtkShaderProgram* program = context->GetShaderCache()->ReadyShaderProgram(VertexShader, FragmentShader, "");
  if (program != this->Quad->Program)
  {
    this->Quad->Program = program;
    this->Quad->VAO->ShaderProgramChanged();
  }
  if (!program)
  {
    return false;
  }

  vtkOpenGLState* state = context->GetState();
  vtkOpenGLState::ScopedglEnableDisable depthTest(state, GL_DEPTH_TEST);
  vtkOpenGLState::ScopedglEnableDisable blend(state, GL_BLEND);
  vtkOpenGLState::ScopedglBlendFuncSeparate blendFunction(state);
  vtkOpenGLState::ScopedglDepthMask depthMask(state);
  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglEnable(GL_BLEND);
  state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  state->vtkglDepthMask(GL_FALSE);

  // Texel edges onto the viewport's edges (see the header).
  float vertices[12] = { -1.0f, -1.0f, 0.0f, 1.0f, -1.0f, 0.0f, 1.0f, 1.0f, 0.0f, -1.0f, 1.0f, 0.0f };
  float tcoords[8] = { 0.0f, 0.0f, 1.0f, 0.0f, 1.0f, 1.0f, 0.0f, 1.0f };
  this->Texture->Activate();
  program->SetUniformi("source", this->Texture->GetTextureUnit());
  vtkOpenGLRenderUtilities::RenderQuad(vertices, tcoords, program, this->Quad->VAO);
  this->Texture->Deactivate();
  vtkOpenGLCheckErrorMacro("failed after drawing the volume image");
  return true;
}

void vtkSegmentQueryImageDisplay::ReleaseGraphicsResources(vtkWindow* window)
{
  this->Texture->ReleaseGraphicsResources(window);
  if (this->Quad)
  {
    this->Quad->ReleaseGraphicsResources(window);
    delete this->Quad;
    this->Quad = nullptr;
  }
}
