#include "vtkSegmentQueryConversion.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkPointData.h"
#include "vtkCellType.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkDataSetTriangleFilter.h"
#include "vtkGenericCell.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPoints.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include "Parallel.h"
#include "SqShared.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>

namespace vtkSegmentQueryConversion
{

namespace
{

bool nativeShape(int vtkType, sq::CellShape& shape)
{
  switch (vtkType)
  {
    case VTK_TETRA: shape = sq::CellShape::Tetrahedron; return true;
    case VTK_VOXEL:
    case VTK_HEXAHEDRON: shape = sq::CellShape::Hexahedron; return true;
    case VTK_WEDGE: shape = sq::CellShape::Wedge; return true;
    case VTK_PYRAMID: shape = sq::CellShape::Pyramid; return true;
    default: return false;
  }
}

std::string cellTypeName(int vtkType)
{
  vtkNew<vtkGenericCell> cell;
  cell->SetCellType(vtkType);
  const char* name = cell->GetRepresentativeCell() ? cell->GetRepresentativeCell()->GetClassName()
                                                   : nullptr;
  return name ? std::string(name) : "VTK cell type " + std::to_string(vtkType);
}

int cellDimension(int vtkType)
{
  vtkNew<vtkGenericCell> cell;
  cell->SetCellType(vtkType);
  return cell->GetCellDimension();
}

// The VTK cell types present in a grid and how each is taken: as a core shape (native), skipped
// (0D, 1D and 2D cells, which a volume mapper does not draw) or not at all (other 3D types:
// quadratic cells, polyhedra, prisms of more sides). VTK's type ids fit a byte.
struct CellTypes
{
  bool native[256] = {};
  sq::CellShape shape[256] = {};
  vtkIdType lowerDimensional = 0;
  std::map<int, vtkIdType> other3D; ///< type -> count
};

CellTypes classifyCellTypes(vtkUnstructuredGrid* grid)
{
  vtkIdType counts[256] = {};
  const vtkIdType cellCount = grid->GetNumberOfCells();
  vtkUnsignedCharArray* typeArray = grid->GetCellTypesArray();
  const unsigned char* raw = typeArray && typeArray->GetNumberOfValues() >= cellCount ? typeArray->GetPointer(0) : nullptr;
  for (vtkIdType c = 0; c < cellCount; ++c)
  {
    ++counts[raw ? raw[c] : static_cast<unsigned char>(grid->GetCellType(c))];
  }
  CellTypes types;
  for (int type = 0; type < 256; ++type)
  {
    if (counts[type] == 0)
    {
      continue;
    }
    types.native[type] = nativeShape(type, types.shape[type]);
    if (types.native[type])
    {
      continue;
    }
    if (cellDimension(type) < 3)
    {
      types.lowerDimensional += counts[type];
    }
    else
    {
      types.other3D[type] = counts[type];
    }
  }
  return types;
}

} // namespace

bool HasOnlyNativeCells(vtkUnstructuredGrid* grid, std::string* others)
{
  const CellTypes types = classifyCellTypes(grid);
  if (others && !types.other3D.empty())
  {
    std::ostringstream text;
    bool first = true;
    for (const auto& [type, count] : types.other3D)
    {
      text << (first ? "" : ", ") << count << " " << cellTypeName(type);
      first = false;
    }
    *others = text.str();
  }
  return types.other3D.empty();
}

vtkSmartPointer<vtkUnstructuredGrid> Tessellate(vtkUnstructuredGrid* grid, std::string& error)
{
  vtkNew<vtkDataSetTriangleFilter> tessellate;
  tessellate->SetInputData(grid);
  tessellate->TetrahedraOnlyOn();
  tessellate->Update();
  vtkSmartPointer<vtkUnstructuredGrid> result = tessellate->GetOutput();
  std::string others;
  if (!result || result->GetNumberOfCells() == 0)
  {
    error = "VTK's vtkDataSetTriangleFilter produced no tetrahedra from the grid's cells";
    return nullptr;
  }
  if (!HasOnlyNativeCells(result, &others))
  {
    error = "VTK's vtkDataSetTriangleFilter left cells it cannot tessellate: " + others;
    return nullptr;
  }
  return result;
}

// The grid's cells into out.mesh (voxels renumbered as hexahedra), remembering each one's
// source cell; lower-dimensional cells are skipped and counted. False with out.error set on
// a cell with the wrong point count, a point id out of range, or 3D cells of other types.
namespace
{
// Hashes bytes eight at a time through splitmix64's finalizer (a bijective mix with full
// avalanche: Steele, Lea and Flood, "Fast splittable pseudorandom number generators", 2014).
class ContentHash
{
public:
  void add(const void* data, std::size_t bytes)
  {
    const auto* p = static_cast<const unsigned char*>(data);
    std::size_t i = 0;
    for (; i + 8 <= bytes; i += 8)
    {
      std::uint64_t word;
      std::memcpy(&word, p + i, 8);
      hash_ = mix(hash_ ^ word);
    }
    std::uint64_t tail = 0;
    if (bytes > i)
    {
      std::memcpy(&tail, p + i, bytes - i);
    }
    hash_ = mix(hash_ ^ tail ^ (static_cast<std::uint64_t>(bytes) << 56));
  }
  void add(std::uint64_t value) { add(&value, sizeof value); }
  bool addArray(vtkDataArray* array)
  {
    if (!array)
    {
      add(0);
      return true;
    }
    if (!array->HasStandardMemoryLayout())
    {
      return false;
    }
    const std::uint64_t values =
      static_cast<std::uint64_t>(array->GetNumberOfTuples()) * array->GetNumberOfComponents();
    add(static_cast<std::uint64_t>(array->GetDataType()));
    add(values);
    add(array->GetVoidPointer(0), static_cast<std::size_t>(values) * array->GetDataTypeSize());
    return true;
  }
  std::uint64_t value() const { return hash_; }

private:
  static std::uint64_t mix(std::uint64_t x)
  {
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
  }
  std::uint64_t hash_ = 0x9e3779b97f4a7c15ull;
};

} // namespace

// The grid's raw cell arrays: types, offsets and connectivity in the cell array's own 32- or
// 64-bit storage, read in parallel chunks (sq::forEachChunk) without a per-cell call.
template <class Id>
struct RawCells
{
  const unsigned char* types;
  const Id* offsets;
  const Id* connectivity;
  std::size_t count;
};

constexpr std::size_t ConversionGrain = std::size_t(1) << 16;

// What a chunk of cells keeps, or the first problem in it.
struct CellChunk
{
  std::size_t cells = 0, ids = 0;
  std::string error;
};

// Pass 1: each native cell's point count and ids are checked, and counted.
template <class Id>
static std::vector<CellChunk> checkCells(const RawCells<Id>& raw, vtkIdType pointCount, const CellTypes& table)
{
  std::vector<CellChunk> chunks(sq::chunkCount(raw.count, ConversionGrain));
  sq::forEachChunk(raw.count, ConversionGrain, sq::BuildProgress(), [&](std::size_t chunk, std::size_t begin, std::size_t end) {
    CellChunk& c = chunks[chunk];
    for (std::size_t i = begin; i < end && c.error.empty(); ++i)
    {
      const unsigned char type = raw.types[i];
      if (!table.native[type])
      {
        continue;
      }
      const int n = sq::vertexCount(table.shape[type]);
      const vtkIdType size = static_cast<vtkIdType>(raw.offsets[i + 1] - raw.offsets[i]);
      if (size != n)
      {
        c.error = "cell " + std::to_string(i) + " (" + cellTypeName(type) + ") has " +
          std::to_string(size) + " points, expected " + std::to_string(n);
        break;
      }
      for (int k = 0; k < n && c.error.empty(); ++k)
      {
        const vtkIdType id = static_cast<vtkIdType>(raw.connectivity[raw.offsets[i] + k]);
        if (id < 0 || id >= pointCount)
        {
          c.error = "cell " + std::to_string(i) + " refers to point " + std::to_string(id) +
            ", but the grid has " + std::to_string(pointCount) + " points";
        }
      }
      c.cells += 1;
      c.ids += static_cast<std::size_t>(n);
    }
  });
  return chunks;
}

// Pass 2: each chunk's cells written at the place the counts before it give (voxels renumbered
// as hexahedra), with their source cells.
template <class Id>
static void writeCells(const RawCells<Id>& raw, const CellTypes& table,
  const std::vector<std::size_t>& firstCell, const std::vector<std::size_t>& firstId, GridConversion& out)
{
  sq::Mesh& mesh = out.mesh;
  mesh.cellShapes.resize(firstCell.back());
  mesh.cellOffsets.resize(firstCell.back() + 1);
  mesh.cellOffsets[0] = 0;
  mesh.connectivity.resize(firstId.back());
  out.sourceCells.resize(firstCell.back());
  sq::forEachChunk(raw.count, ConversionGrain, sq::BuildProgress(), [&](std::size_t chunk, std::size_t begin, std::size_t end) {
    std::size_t cell = firstCell[chunk], id = firstId[chunk];
    for (std::size_t i = begin; i < end; ++i)
    {
      if (!table.native[raw.types[i]])
      {
        continue;
      }
      const sq::CellShape shape = table.shape[raw.types[i]];
      const int n = sq::vertexCount(shape);
      std::int32_t* v = mesh.connectivity.data() + id;
      for (int k = 0; k < n; ++k)
      {
        v[k] = static_cast<std::int32_t>(raw.connectivity[raw.offsets[i] + k]);
      }
      if (raw.types[i] == VTK_VOXEL)
      {
        // A voxel numbers its points in x, y, z order; a hexahedron goes around each face.
        std::swap(v[2], v[3]);
        std::swap(v[6], v[7]);
      }
      mesh.cellShapes[cell] = shape;
      out.sourceCells[cell] = static_cast<vtkIdType>(i);
      id += static_cast<std::size_t>(n);
      mesh.cellOffsets[++cell] = static_cast<std::int64_t>(id);
    }
  });
}

// The native cells of the grid into out.mesh; false with out.error naming the first problem in
// cell order.
template <class Id>
static bool addCellsFrom(const RawCells<Id>& raw, vtkIdType pointCount, const CellTypes& table, GridConversion& out)
{
  const std::vector<CellChunk> chunks = checkCells(raw, pointCount, table);
  std::vector<std::size_t> firstCell(chunks.size() + 1, 0), firstId(chunks.size() + 1, 0);
  for (std::size_t i = 0; i < chunks.size(); ++i)
  {
    if (!chunks[i].error.empty())
    {
      out.error = chunks[i].error;
      return false;
    }
    firstCell[i + 1] = firstCell[i] + chunks[i].cells;
    firstId[i + 1] = firstId[i] + chunks[i].ids;
  }
  writeCells(raw, table, firstCell, firstId, out);
  return true;
}

static bool addCells(vtkUnstructuredGrid* grid, vtkIdType pointCount, GridConversion& out)
{
  const vtkIdType cellCount = grid->GetNumberOfCells();
  out.sourceCellCount = cellCount;
  vtkCellArray* cells = grid->GetCells();
  vtkUnsignedCharArray* types = grid->GetCellTypesArray();
  if (cellCount > 0 && (!cells || !types || types->GetNumberOfValues() < cellCount))
  {
    out.error = "the grid's cell array or cell types are missing";
    return false;
  }
  const CellTypes table = classifyCellTypes(grid);
  out.skippedLowerDimensionalCells = table.lowerDimensional;
  if (!table.other3D.empty())
  {
    std::ostringstream text;
    text << "the grid has 3D cells the renderer does not take directly:";
    for (const auto& [type, count] : table.other3D)
    {
      text << " " << count << " " << cellTypeName(type);
    }
    text << " (tessellate them into tetrahedra first)";
    out.error = text.str();
    return false;
  }
  const std::size_t count = static_cast<std::size_t>(cellCount);
  const bool read = cellCount == 0 ||
    (cells->IsStorage64Bit()
        ? addCellsFrom(RawCells<vtkTypeInt64>{ types->GetPointer(0), cells->GetOffsetsArray64()->GetPointer(0),
                         cells->GetConnectivityArray64()->GetPointer(0), count }, pointCount, table, out)
        : addCellsFrom(RawCells<vtkTypeInt32>{ types->GetPointer(0), cells->GetOffsetsArray32()->GetPointer(0),
                         cells->GetConnectivityArray32()->GetPointer(0), count }, pointCount, table, out));
  if (!read)
  {
    return false;
  }
  if (out.mesh.cellCount() == 0)
  {
    out.error = "the grid has no 3D cells (" + std::to_string(cellCount) +
      " cells, none of them tetrahedra, hexahedra, voxels, wedges or pyramids)";
    return false;
  }
  return true;
}

bool GeometryFingerprint(vtkUnstructuredGrid* grid, std::uint64_t& fingerprint)
{
  ContentHash hash;
  vtkCellArray* cells = grid->GetCells();
  if (!hash.addArray(grid->GetPoints() ? grid->GetPoints()->GetData() : nullptr) ||
    !hash.addArray(cells ? cells->GetOffsetsArray() : nullptr) ||
    !hash.addArray(cells ? cells->GetConnectivityArray() : nullptr) ||
    !hash.addArray(grid->GetCellTypesArray()))
  {
    return false;
  }
  fingerprint = hash.value();
  return true;
}

GridConversion ConvertGrid(vtkUnstructuredGrid* grid)
{
  GridConversion out;
  vtkPoints* points = grid->GetPoints();
  const vtkIdType pointCount = points ? points->GetNumberOfPoints() : 0;
  if (pointCount > std::numeric_limits<std::int32_t>::max())
  {
    out.error = "the grid has " + std::to_string(pointCount) +
      " points; the renderer supports up to 2^31 - 1";
    return out;
  }
  std::vector<glm::dvec3> world(static_cast<std::size_t>(pointCount));
  for (vtkIdType i = 0; i < pointCount; ++i)
  {
    double p[3];
    points->GetPoint(i, p);
    world[i] = glm::dvec3(p[0], p[1], p[2]);
  }
  out.mesh.setWorldPoints(world);
  if (addCells(grid, pointCount, out))
  {
    const std::string problem = out.mesh.validate();
    if (!problem.empty())
    {
      out.error = problem;
    }
  }
  return out;
}

bool ConvertScalars(vtkDataArray* array, bool cellData, const GridConversion& grid,
  int vectorMode, int vectorComponent, sq::ScalarField& field, std::string& error)
{
  return ConvertScalars(array, cellData, ScalarLayout{ &grid.sourceCells, grid.sourceCellCount, grid.mesh.pointCount() },
    vectorMode, vectorComponent, field, error);
}

namespace
{
// The value drawn for one tuple: the one component, the component VectorMode COMPONENT names,
// else the magnitude.
double TupleValue(vtkDataArray* array, vtkIdType tuple, int components, int vectorMode, int vectorComponent)
{
  if (components == 1)
  {
    return array->GetComponent(tuple, 0);
  }
  if (vectorMode == COMPONENT)
  {
    return array->GetComponent(tuple, vectorComponent);
  }
  double sum = 0.0;
  for (int k = 0; k < components; ++k)
  {
    const double x = array->GetComponent(tuple, k);
    sum += x * x;
  }
  return std::sqrt(sum);
}
} // namespace

bool ConvertScalars(vtkDataArray* array, bool cellData, const ScalarLayout& grid,
  int vectorMode, int vectorComponent, sq::ScalarField& field, std::string& error)
{
  if (!array)
  {
    error = "no scalar array";
    return false;
  }
  const int components = array->GetNumberOfComponents();
  const std::string name = array->GetName() ? array->GetName() : "(unnamed)";
  if (vectorMode == COMPONENT && (vectorComponent < 0 || vectorComponent >= components))
  {
    error = "component " + std::to_string(vectorComponent) + " of array '" + name +
      "' was asked for, but it has " + std::to_string(components) + " components";
    return false;
  }
  const vtkIdType tuples = array->GetNumberOfTuples();
  const vtkIdType expected =
    cellData ? grid.sourceCellCount : static_cast<vtkIdType>(grid.pointCount);
  if (tuples != expected)
  {
    error = std::string(cellData ? "cell" : "point") + " array '" + name + "' has " +
      std::to_string(tuples) + " values, the grid needs " + std::to_string(expected);
    return false;
  }
  auto scalarOf = [&](vtkIdType tuple) -> float {
    return static_cast<float>(TupleValue(array, tuple, components, vectorMode, vectorComponent));
  };
  std::vector<float> values;
  if (cellData)
  {
    values.resize(grid.sourceCells->size());
    for (std::size_t i = 0; i < values.size(); ++i)
    {
      values[i] = scalarOf((*grid.sourceCells)[i]);
    }
  }
  else
  {
    values.resize(grid.pointCount);
    for (std::size_t i = 0; i < values.size(); ++i)
    {
      values[i] = scalarOf(static_cast<vtkIdType>(i));
    }
  }
  field.setValues(cellData ? sq::ScalarCentering::Cell : sq::ScalarCentering::Point,
    std::move(values));
  return true;
}

std::string UnhonouredSettings(vtkVolumeProperty* property)
{
  std::vector<std::string> names;
  vtkPiecewiseFunction* gradient = property->GetStoredGradientOpacity(0); // never creates one
  if (gradient && !property->GetDisableGradientOpacity(0))
  {
    double node[4];
    bool constantOne = true;
    for (int i = 0; i < gradient->GetSize() && constantOne; ++i)
    {
      gradient->GetNodeValue(i, node);
      constantOne = node[1] == 1.0;
    }
    if (!constantOne)
    {
      names.emplace_back("gradient opacity");
    }
  }
  if (property->GetInterpolationType() == VTK_NEAREST_INTERPOLATION)
  {
    names.emplace_back("nearest interpolation (cells are interpolated linearly)");
  }
  if (property->GetTransferFunctionMode() == vtkVolumeProperty::TF_2D)
  {
    names.emplace_back("the 2D transfer function (the 1D color and opacity functions are used)");
  }
  std::string list;
  for (const std::string& name : names)
  {
    list += (list.empty() ? "" : ", ") + name;
  }
  return list.empty() ? list : "vtkVolumeProperty settings not honoured: " + list;
}

namespace
{
// Whether a function is the one vtkVolumeProperty makes for a component nobody set (VTK 9.1,
// vtkVolumeProperty::CreateDefault*: over the values 0 to 1024, gray 0 to 1, opacity 1 to 1,
// colour black to white).
bool IsDefaultRamp(vtkPiecewiseFunction* f, double first, double last)
{
  double a[4], b[4];
  return f && f->GetSize() == 2 && f->GetNodeValue(0, a) == 1 && f->GetNodeValue(1, b) == 1 && a[0] == 0.0 &&
    a[1] == first && b[0] == 1024.0 && b[1] == last;
}

bool IsDefaultRamp(vtkColorTransferFunction* f)
{
  double a[6], b[6];
  return f && f->GetSize() == 2 && f->GetNodeValue(0, a) == 1 && f->GetNodeValue(1, b) == 1 && a[0] == 0.0 &&
    a[1] == 0.0 && a[2] == 0.0 && a[3] == 0.0 && b[0] == 1024.0 && b[1] == 1.0 && b[2] == 1.0 && b[3] == 1.0;
}
} // namespace

std::string DescribeScalarComponents(int components, int vectorMode, int vectorComponent)
{
  if (components <= 1)
  {
    return "one component";
  }
  const std::string of = " of " + std::to_string(components) + " components";
  // ConvertScalars' choice: VectorMode COMPONENT takes VectorComponent, else the magnitude.
  return vectorMode == COMPONENT && vectorComponent < components
    ? "component " + std::to_string(vectorComponent) + of
    : "the magnitude" + of;
}

namespace
{
// Whether the property gives a component past the first a function or a weight of its own
// (VTK's ExerciseUnstructuredGridRayCastMapper does; a vector array volume-rendered by its
// magnitude, as ParaView does by default, does not). vtkVolume::GetMTime makes every
// component's functions, so "its own" is one other than the default vtkVolumeProperty makes.
bool HasPerComponentFunctions(vtkVolumeProperty* property, int components)
{
  bool perComponent = false;
  for (int c = 1; c < std::min(components, VTK_MAX_VRCOMP); ++c)
  {
    perComponent = perComponent || property->GetComponentWeight(c) != 1.0 ||
      !IsDefaultRamp(property->GetScalarOpacity(c), 1.0, 1.0) ||
      (property->GetColorChannels(c) == 1 ? !IsDefaultRamp(property->GetGrayTransferFunction(c), 0.0, 1.0)
                                          : !IsDefaultRamp(property->GetRGBTransferFunction(c)));
  }
  return perComponent;
}
} // namespace

sq::ComponentMix ChooseComponentMix(int components, int vectorMode, vtkVolumeProperty* property)
{
  if (components <= 1 || !property)
  {
    return sq::ComponentMix::One;
  }
  if (!property->GetIndependentComponents())
  {
    return components == 2 ? sq::ComponentMix::ValueOpacity
                           : (components == 4 ? sq::ComponentMix::RgbOpacity : sq::ComponentMix::One);
  }
  return vectorMode != COMPONENT && HasPerComponentFunctions(property, components) ? sq::ComponentMix::Independent
                                                                                   : sq::ComponentMix::One;
}

std::string DescribeComponentMix(sq::ComponentMix mix, int components, int vectorMode, int vectorComponent)
{
  switch (mix)
  {
    case sq::ComponentMix::Independent:
      return std::to_string(std::min(components, VTK_MAX_VRCOMP)) + " independent components, a function each";
    case sq::ComponentMix::ValueOpacity: return "2 dependent components: value and opacity";
    case sq::ComponentMix::RgbOpacity: return "4 dependent components: RGB and opacity";
    default: return DescribeScalarComponents(components, vectorMode, vectorComponent);
  }
}

std::string UnhonouredComponents(const std::string& arrayName, int components, int vectorMode,
  int vectorComponent, vtkVolumeProperty* property)
{
  if (components <= 1 || !property)
  {
    return std::string();
  }
  const sq::ComponentMix mix = ChooseComponentMix(components, vectorMode, property);
  const std::string array = "array '" + arrayName + "' has " + std::to_string(components) + " components";
  if (mix == sq::ComponentMix::One)
  {
    const bool independent = property->GetIndependentComponents();
    if (independent && !HasPerComponentFunctions(property, components))
    {
      return std::string();
    }
    const std::string drawn = array + " and is drawn as " +
      DescribeScalarComponents(components, vectorMode, vectorComponent) +
      " through the color and scalar opacity functions of component 0";
    return drawn + (independent
      ? " (VectorMode COMPONENT asks for one); the functions and weights of its other components are not used"
      : "; vtkVolumeProperty's dependent components (IndependentComponentsOff) need two components (value "
        "and opacity) or four (RGB and opacity)");
  }
  if (mix == sq::ComponentMix::Independent && components > VTK_MAX_VRCOMP)
  {
    return array + " (" + DescribeComponentMix(mix, components, vectorMode, vectorComponent) +
      "): components past the first " + std::to_string(VTK_MAX_VRCOMP) +
      " are not drawn (vtkVolumeProperty has functions for " + std::to_string(VTK_MAX_VRCOMP) + ")";
  }
  return std::string();
}

bool ConvertComponents(vtkDataArray* array, bool cellData, const ScalarLayout& grid, sq::ComponentMix mix,
  sq::ScalarField& field, std::string& error)
{
  const int components = std::min(array->GetNumberOfComponents(), VTK_MAX_VRCOMP);
  const std::string name = array->GetName() ? array->GetName() : "(unnamed)";
  const vtkIdType expected = cellData ? grid.sourceCellCount : static_cast<vtkIdType>(grid.pointCount);
  if (array->GetNumberOfTuples() != expected)
  {
    error = std::string(cellData ? "cell" : "point") + " array '" + name + "' has " +
      std::to_string(array->GetNumberOfTuples()) + " tuples, the grid needs " + std::to_string(expected);
    return false;
  }
  auto tupleOf = [&](vtkIdType tuple) {
    glm::vec4 t(0.0f);
    for (int k = 0; k < components; ++k)
    {
      t[k] = static_cast<float>(array->GetComponent(tuple, k));
    }
    return t;
  };
  std::vector<glm::vec4> tuples(cellData ? grid.sourceCells->size() : grid.pointCount);
  for (std::size_t i = 0; i < tuples.size(); ++i)
  {
    tuples[i] = tupleOf(cellData ? (*grid.sourceCells)[i] : static_cast<vtkIdType>(i));
  }
  field.setComponents(cellData ? sq::ScalarCentering::Cell : sq::ScalarCentering::Point, std::move(tuples),
    components, SQ_MIX_PRIMARY(static_cast<int>(mix)));
  return true;
}

bool SummarizeScalars(vtkDataArray* array, int vectorMode, int component, double range[2], double& mean)
{
  const int components = array ? array->GetNumberOfComponents() : 0;
  if (components == 0 || (vectorMode == COMPONENT && component >= components))
  {
    return false;
  }
  double sum = 0.0;
  std::size_t count = 0;
  range[0] = std::numeric_limits<double>::max();
  range[1] = -std::numeric_limits<double>::max();
  for (vtkIdType i = 0; i < array->GetNumberOfTuples(); ++i)
  {
    const double v = TupleValue(array, i, components, vectorMode, component);
    if (std::isfinite(v))
    {
      range[0] = std::min(range[0], v);
      range[1] = std::max(range[1], v);
      sum += v;
      ++count;
    }
  }
  mean = count > 0 ? sum / static_cast<double>(count) : 0.0;
  return count > 0;
}

namespace
{
// matplotlib's Inferno (Smith and van der Walt, 2015; CC0), entries 0, 16, ..., 240 and 255 of
// its 256: position in [0, 1], r, g, b.
constexpr double Inferno[17][4] = { { 0.0000, 0.001462, 0.000466, 0.013866 },
  { 0.0627, 0.042253, 0.028139, 0.141141 }, { 0.1255, 0.129285, 0.047293, 0.290788 },
  { 0.1882, 0.238273, 0.036621, 0.396353 }, { 0.2510, 0.341500, 0.062325, 0.429425 },
  { 0.3137, 0.441207, 0.099338, 0.431594 }, { 0.3765, 0.540920, 0.134729, 0.415123 },
  { 0.4392, 0.640135, 0.171438, 0.381065 }, { 0.5020, 0.735683, 0.215906, 0.330245 },
  { 0.5647, 0.822386, 0.275197, 0.266085 }, { 0.6275, 0.894305, 0.353399, 0.193584 },
  { 0.6902, 0.946965, 0.449191, 0.115272 }, { 0.7529, 0.978422, 0.557937, 0.034931 },
  { 0.8157, 0.987874, 0.675267, 0.065257 }, { 0.8784, 0.974638, 0.797692, 0.206332 },
  { 0.9412, 0.947594, 0.917399, 0.410665 }, { 1.0000, 0.988362, 0.998364, 0.644924 } };
} // namespace

double DefaultUnitDistance(const double range[2], double mean, const double bounds[6])
{
  const double dx = bounds[1] - bounds[0], dy = bounds[3] - bounds[2], dz = bounds[5] - bounds[4];
  double across = std::cbrt(std::max(0.0, dx) * std::max(0.0, dy) * std::max(0.0, dz));
  if (!(across > 0.0))
  {
    across = std::max({ dx, dy, dz, 1e-30 });
  }
  const double span = range[1] - range[0];
  const double share = span > 0.0 ? std::clamp((mean - range[0]) / span, 1.0 / 32.0, 1.0) : 1.0;
  // Optical depth across the box at the mean's opacity (the ramp's, up to an opacity of 1):
  // share * across / unit = 4.
  return std::max(share * across / 4.0, 1e-30);
}

void ApplyDefaultTransferFunction(
  vtkVolumeProperty* property, const double range[2], double mean, const double bounds[6], double maxOpacity)
{
  const double lo = range[0];
  const double hi = range[1] > range[0] ? range[1] : range[0] + 1.0;
  vtkNew<vtkColorTransferFunction> color;
  for (const auto& point : Inferno)
  {
    color->AddRGBPoint(lo + point[0] * (hi - lo), point[1], point[2], point[3]);
  }
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(lo, 0.0);
  opacity->AddPoint(hi, maxOpacity);
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(DefaultUnitDistance(range, mean, bounds));
  property->SetInterpolationTypeToLinear();
  property->ShadeOff();
}

sq::TransferFunction ConvertTransferFunction(
  vtkVolumeProperty* property, const double range[2], int tableSize, int component)
{
  const int c = component;
  sq::TransferFunction tf;
  tf.rangeMin = range[0];
  tf.rangeMax = range[1];
  tf.unitDistance = property->GetScalarOpacityUnitDistance(c);
  tf.table.resize(tableSize);
  // vtkColorTransferFunction::GetTable and vtkPiecewiseFunction::GetTable sample at
  // range[0] + i (range[1] - range[0]) / (size - 1), the same abscissae as StepTable's lookup.
  double hi = range[1] > range[0] ? range[1] : range[0] + 1.0;
  std::vector<float> rgb(3 * tableSize), opacity(tableSize);
  if (property->GetColorChannels(c) == 1)
  {
    std::vector<float> gray(tableSize);
    property->GetGrayTransferFunction(c)->GetTable(range[0], hi, tableSize, gray.data());
    for (int i = 0; i < tableSize; ++i)
    {
      rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = gray[i];
    }
  }
  else
  {
    property->GetRGBTransferFunction(c)->GetTable(range[0], hi, tableSize, rgb.data());
  }
  property->GetScalarOpacity(c)->GetTable(range[0], hi, tableSize, opacity.data());
  for (int i = 0; i < tableSize; ++i)
  {
    tf.table[i] = glm::vec4(rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2], opacity[i]);
  }
  return tf;
}

sq::TransferFunction ConvertComponentTransferFunction(
  vtkVolumeProperty* property, sq::ComponentMix mix, const sq::ScalarField& field, float colorScale, int tableSize)
{
  const int n = field.componentCount;
  // Each component's function over that component's finite range (VTK's integrators take
  // scalars->GetRange(component)).
  std::vector<std::array<double, 2>> ranges(n, { std::numeric_limits<double>::max(), -std::numeric_limits<double>::max() });
  for (const glm::vec4& t : field.components)
  {
    for (int k = 0; k < n; ++k)
    {
      if (std::isfinite(t[k]))
      {
        ranges[k][0] = std::min(ranges[k][0], static_cast<double>(t[k]));
        ranges[k][1] = std::max(ranges[k][1], static_cast<double>(t[k]));
      }
    }
  }
  for (std::array<double, 2>& r : ranges)
  {
    if (r[0] > r[1])
    {
      r = { 0.0, 1.0 };
    }
  }
  sq::TransferFunction tf = ConvertTransferFunction(property, ranges[0].data(), tableSize, 0);
  tf.mix = mix;
  tf.colorScale = colorScale;
  for (int k = 0; k < n; ++k)
  {
    tf.weights[k] = static_cast<float>(property->GetComponentWeight(k));
    if (mix == sq::ComponentMix::Independent)
    {
      tf.components.push_back(ConvertTransferFunction(property, ranges[k].data(), tableSize, k));
    }
    else if (mix == sq::ComponentMix::ValueOpacity)
    {
      // Component 0 through function 0's colours, component 1 through its opacities
      // (vtkVolumeProperty, IndependentComponentsOff).
      tf.components.push_back(ConvertTransferFunction(property, ranges[k].data(), tableSize, 0));
    }
    else if (k < 3)
    {
      // RGB and opacity: the colour is the components themselves, no function of theirs is read.
      tf.components.push_back(sq::TransferFunction::ramp(0.0, 1.0, glm::vec3(0.0f), glm::vec3(0.0f), 0.0f, 0.0f, 2));
      tf.components.back().unitDistance = tf.unitDistance;
    }
    else if (IsDefaultRamp(property->GetScalarOpacity(0), 1.0, 1.0))
    {
      // The opacity function is the one vtkVolumeProperty makes where none was set: component 3
      // is the opacity itself (times the colour scale), as VTK's unstructured-grid ray cast
      // mapper reads RGBA data (its linear and partial pre-integration integrators).
      tf.components.push_back(sq::TransferFunction::ramp(
        0.0, 1.0 / colorScale, glm::vec3(0.0f), glm::vec3(0.0f), 0.0f, 1.0f, tableSize));
      tf.components.back().unitDistance = tf.unitDistance;
    }
    else
    {
      tf.components.push_back(ConvertTransferFunction(property, ranges[k].data(), tableSize, 0));
    }
  }
  return tf;
}

glm::dmat4 ToGlm(vtkMatrix4x4* matrix)
{
  glm::dmat4 m(1.0);
  for (int row = 0; row < 4; ++row)
  {
    for (int col = 0; col < 4; ++col)
    {
      m[col][row] = matrix->GetElement(row, col);
    }
  }
  return m;
}

bool ConvertForCore(vtkUnstructuredGrid* grid, const std::string& arrayName, bool cellData,
  sq::Mesh& mesh, sq::ScalarField& field, std::string& error)
{
  vtkSmartPointer<vtkUnstructuredGrid> converted = grid;
  if (!HasOnlyNativeCells(grid))
  {
    converted = Tessellate(grid, error);
    if (!converted)
    {
      return false;
    }
  }
  GridConversion conversion = ConvertGrid(converted);
  if (!conversion.error.empty())
  {
    error = conversion.error;
    return false;
  }
  vtkDataArray* array = cellData ? converted->GetCellData()->GetArray(arrayName.c_str())
                                 : converted->GetPointData()->GetArray(arrayName.c_str());
  if (!array)
  {
    error = "no " + std::string(cellData ? "cell" : "point") + " array '" + arrayName + "'";
    return false;
  }
  if (!ConvertScalars(array, cellData, conversion, MAGNITUDE, 0, field, error))
  {
    return false;
  }
  mesh = std::move(conversion.mesh);
  return true;
}

} // namespace vtkSegmentQueryConversion
