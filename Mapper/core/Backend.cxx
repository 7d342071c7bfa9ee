#include "Backend.h"

#include <stdexcept>

#include "EmbreeBackend.h"

namespace sq
{

const char* backendKindName(BackendKind kind)
{
  switch (kind)
  {
    case BackendKind::Embree: return "embree";
  }
  return "unknown";
}

bool parseBackendKind(const std::string& text, BackendKind& kind)
{
  if (text == "embree")
  {
    kind = BackendKind::Embree;
    return true;
  }
  return false;
}

std::unique_ptr<Backend> createBackend(BackendKind kind)
{
  switch (kind)
  {
    case BackendKind::Embree: return std::make_unique<EmbreeBackend>();
  }
  throw std::runtime_error("unknown backend");
}

} // namespace sq
