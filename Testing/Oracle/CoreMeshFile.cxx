#include "CoreMeshFile.h"

#include <cstdint>
#include <cstring>
#include <fstream>

namespace sq
{

namespace
{
constexpr char Magic[8] = { 'S', 'Q', 'M', 'E', 'S', 'H', '0', '1' };
// Far above any mesh this renderer holds in memory: a corrupt count is refused, not allocated.
constexpr std::uint64_t MaxCount = std::uint64_t(1) << 34;

template <class T>
void put(std::ofstream& out, const T* data, std::size_t n)
{
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(n * sizeof(T)));
}

template <class T>
bool get(std::istream& in, T* data, std::size_t n)
{
  in.read(reinterpret_cast<char*>(data), static_cast<std::streamsize>(n * sizeof(T)));
  return static_cast<bool>(in);
}
} // namespace

bool writeCoreMesh(const std::string& path, const Mesh& mesh, const ScalarField& field, std::string& error)
{
  std::ofstream out(path, std::ios::binary);
  if (!out)
  {
    error = "cannot open '" + path + "' for writing";
    return false;
  }
  const std::uint64_t counts[3] = { mesh.points.size(), mesh.cellShapes.size(), mesh.connectivity.size() };
  out.write(Magic, sizeof(Magic));
  put(out, counts, 3);
  put(out, &mesh.origin.x, 3);
  put(out, reinterpret_cast<const double*>(mesh.points.data()), 3 * mesh.points.size());
  put(out, mesh.cellShapes.data(), mesh.cellShapes.size());
  put(out, mesh.cellOffsets.data(), mesh.cellOffsets.size());
  put(out, mesh.connectivity.data(), mesh.connectivity.size());
  const std::uint8_t centering = field.centering == ScalarCentering::Cell ? 1 : 0;
  const std::uint64_t valueCount = field.values.size();
  put(out, &centering, 1);
  put(out, &valueCount, 1);
  put(out, field.values.data(), field.values.size());
  if (!out)
  {
    error = "could not write '" + path + "'";
    return false;
  }
  return true;
}

bool readCoreMesh(const std::string& path, Mesh& mesh, ScalarField& field, std::string& error)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    error = "cannot open '" + path + "'";
    return false;
  }
  return readCoreMesh(in, "'" + path + "'", mesh, field, error);
}

bool readCoreMesh(std::istream& in, const std::string& name, Mesh& mesh, ScalarField& field, std::string& error)
{
  // What is left to read bounds every count before anything is allocated.
  const std::istream::pos_type start = in.tellg();
  in.seekg(0, std::ios::end);
  const std::uint64_t bytes = in.tellg() >= start ? static_cast<std::uint64_t>(in.tellg() - start) : 0;
  in.seekg(start);
  char magic[8];
  std::uint64_t counts[3];
  if (!get(in, magic, 8) || std::memcmp(magic, Magic, 8) != 0 || !get(in, counts, 3))
  {
    error = name + " is not a core mesh file (sq-render --export-core-mesh writes them)";
    return false;
  }
  if (counts[0] > MaxCount || counts[1] > MaxCount || counts[2] > MaxCount ||
    24 * counts[0] + 9 * counts[1] + 4 * counts[2] > bytes)
  {
    error = name + " has counts that do not fit its size (a truncated or corrupt file)";
    return false;
  }
  mesh = Mesh{};
  mesh.points.resize(counts[0]);
  mesh.cellShapes.resize(counts[1]);
  mesh.cellOffsets.resize(counts[1] + 1);
  mesh.connectivity.resize(counts[2]);
  std::uint8_t centering = 0;
  std::uint64_t valueCount = 0;
  bool ok = get(in, &mesh.origin.x, 3) && get(in, reinterpret_cast<double*>(mesh.points.data()), 3 * counts[0]) &&
    get(in, mesh.cellShapes.data(), counts[1]) && get(in, mesh.cellOffsets.data(), counts[1] + 1) &&
    get(in, mesh.connectivity.data(), counts[2]) && get(in, &centering, 1) && get(in, &valueCount, 1);
  ok = ok && valueCount <= MaxCount && 4 * valueCount <= bytes;
  std::vector<float> values(ok ? valueCount : 0);
  ok = ok && get(in, values.data(), values.size());
  if (!ok)
  {
    error = name + " is truncated or corrupt";
    return false;
  }
  for (std::size_t c = 0; c < mesh.cellShapes.size(); ++c)
  {
    if (static_cast<int>(mesh.cellShapes[c]) >= CellShapeCount)
    {
      error = name + ": cell " + std::to_string(c) + " has an unknown shape code " +
        std::to_string(static_cast<int>(mesh.cellShapes[c]));
      return false;
    }
  }
  field.setValues(centering ? ScalarCentering::Cell : ScalarCentering::Point, std::move(values));
  return true;
}

} // namespace sq
