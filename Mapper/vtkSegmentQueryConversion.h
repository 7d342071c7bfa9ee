/**
 * @file vtkSegmentQueryConversion.h
 * @brief From VTK data objects to the core's plain types (sq::Mesh, sq::ScalarField,
 * sq::TransferFunction, matrices).
 *
 * The only place where VTK's cell types, arrays and properties are read; the core never sees a
 * VTK type. Used by vtkSegmentQueryVolumeMapper, by sq-render and by the tests.
 */
#ifndef vtkSegmentQueryConversion_h
#define vtkSegmentQueryConversion_h

#include "sqSegmentQueryVolumeMapperModule.h" // for export macro

#include "vtkSmartPointer.h"
#include "vtkType.h"

#include <cstdint>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>

#include "Mesh.h"
#include "TransferFunction.h"

class vtkDataArray;
class vtkMatrix4x4;
class vtkUnstructuredGrid;
class vtkVolumeProperty;

namespace vtkSegmentQueryConversion
{

/// The result of converting a grid's cells.
struct GridConversion
{
  sq::Mesh mesh;
  /// sourceCells[i] is the id, in the converted grid, of mesh cell i (for cell data).
  std::vector<vtkIdType> sourceCells;
  /// Number of cells of the converted grid (the length cell data must have).
  vtkIdType sourceCellCount = 0;
  /// 0D, 1D and 2D cells among the grid's cells: a volume mapper skips them.
  vtkIdType skippedLowerDimensionalCells = 0;
  /// Non-empty when the grid cannot be rendered: names the problem.
  std::string error;
};

/// True when every 3D cell of `grid` is a linear tetrahedron, voxel, hexahedron, wedge or
/// pyramid. Otherwise `firstOther` receives the name and count of the other 3D cells (quadratic
/// cells, polyhedra, pentagonal and hexagonal prisms...).
SQSEGMENTQUERYVOLUMEMAPPER_EXPORT bool HasOnlyNativeCells(
  vtkUnstructuredGrid* grid, std::string* others = nullptr);

/// Splits every 3D cell into linear tetrahedra with VTK's vtkDataSetTriangleFilter (as
/// ParaView does before its unstructured volume mappers); point and cell data are carried over.
/// Returns nullptr and sets `error` when VTK cannot tessellate a cell type.
SQSEGMENTQUERYVOLUMEMAPPER_EXPORT vtkSmartPointer<vtkUnstructuredGrid> Tessellate(
  vtkUnstructuredGrid* grid, std::string& error);

/// Converts the grid's linear 3D cells (voxels reordered into hexahedra) and points. Other 3D
/// cells give an error naming their type; lower-dimensional cells are skipped and counted.
SQSEGMENTQUERYVOLUMEMAPPER_EXPORT GridConversion ConvertGrid(vtkUnstructuredGrid* grid);

/// A 64-bit fingerprint of what the face structure is built from: the points (their type and
/// bytes), the cells' offsets and connectivity, and the cell types. Two grids with the same
/// fingerprint have, but for a 2^-64 chance, the same geometry, whatever their objects and
/// MTimes (a time series read from files, a filter that re-executed). False when an array is
/// not in a plain contiguous layout (then the caller rebuilds).
SQSEGMENTQUERYVOLUMEMAPPER_EXPORT bool GeometryFingerprint(vtkUnstructuredGrid* grid, std::uint64_t& fingerprint);

/// How a multi-component array becomes one scalar (vtkSmartVolumeMapper's VectorMode values).
enum VectorMode
{
  MAGNITUDE = 0,
  COMPONENT = 1,
};

/// What the scalars' conversion needs of a converted grid (a view: no copy of its arrays).
struct ScalarLayout
{
  const std::vector<vtkIdType>* sourceCells = nullptr; ///< GridConversion::sourceCells
  vtkIdType sourceCellCount = 0;                        ///< GridConversion::sourceCellCount
  std::size_t pointCount = 0;                           ///< the mesh's points
};

/// Converts `array` (point data when cellData is false) for the converted grid. Returns false
/// and sets `error` when the array does not fit the grid.
SQSEGMENTQUERYVOLUMEMAPPER_EXPORT bool ConvertScalars(vtkDataArray* array, bool cellData,
  const ScalarLayout& grid, int vectorMode, int vectorComponent, sq::ScalarField& field,
  std::string& error);
SQSEGMENTQUERYVOLUMEMAPPER_EXPORT bool ConvertScalars(vtkDataArray* array, bool cellData,
  const GridConversion& grid, int vectorMode, int vectorComponent, sq::ScalarField& field,
  std::string& error);

/// The whole conversion as the mapper does it, for tools and tests: tessellates when the grid
/// has cells the core does not take, converts the cells and the named point or cell array
/// (vectors by magnitude). False and `error` naming the problem when it cannot.
SQSEGMENTQUERYVOLUMEMAPPER_EXPORT bool ConvertForCore(vtkUnstructuredGrid* grid,
  const std::string& arrayName, bool cellData, sq::Mesh& mesh, sq::ScalarField& field,
  std::string& error);

/// Samples the property's color (RGB or gray) and scalar-opacity functions over
/// [range[0], range[1]] into a table of `tableSize` entries, with its unit distance.
SQSEGMENTQUERYVOLUMEMAPPER_EXPORT sq::TransferFunction ConvertTransferFunction(
  vtkVolumeProperty* property, const double range[2], int tableSize = 1024, int component = 0);

/// How an array of `components` components is drawn under `property`: one value (one component,
/// VectorMode's magnitude or component: ComponentMix::One) where the property has one function
/// for it; independent components where IndependentComponents is on and a component past the
/// first has a function or a weight of its own (and VectorMode is not COMPONENT, which asks for
/// one); dependent ones where it is off and the array has 2 (value, opacity) or 4 (RGB, opacity)
/// components.
SQSEGMENTQUERYVOLUMEMAPPER_EXPORT sq::ComponentMix ChooseComponentMix(
  int components, int vectorMode, vtkVolumeProperty* property);

/// The statistics' words for what is drawn: DescribeScalarComponents for ComponentMix::One,
/// else "2 independent components, a function each", "2 dependent components: value and
/// opacity", "4 dependent components: RGB and opacity".
SQSEGMENTQUERYVOLUMEMAPPER_EXPORT std::string DescribeComponentMix(
  sq::ComponentMix mix, int components, int vectorMode, int vectorComponent);

/// The components of `array` (the first 4) as a multi-component field for `mix` (not One):
/// ScalarField::components, and the component whose gradient shades as its values.
SQSEGMENTQUERYVOLUMEMAPPER_EXPORT bool ConvertComponents(vtkDataArray* array, bool cellData,
  const ScalarLayout& grid, sq::ComponentMix mix, sq::ScalarField& field, std::string& error);

/// The property's functions for a multi-component field (TransferFunction::components), each
/// over its component's range: independent components each through their own colour and scalar
/// opacity functions, unit distance and weight; value and opacity through component 0's colours
/// and opacities; RGB and opacity through component 0's opacity function, or, where it is
/// vtkVolumeProperty's default (never set), with component 3 as the opacity itself. The colour
/// components of RGB and opacity are scaled by `colorScale` (1/255 for 8-bit arrays).
SQSEGMENTQUERYVOLUMEMAPPER_EXPORT sq::TransferFunction ConvertComponentTransferFunction(vtkVolumeProperty* property,
  sq::ComponentMix mix, const sq::ScalarField& field, float colorScale, int tableSize = 1024);

/// The range and mean of an array's finite values, read as the mapper reads them: one component
/// or the magnitude (VectorModes of vtkSegmentQueryVolumeMapper: MAGNITUDE 0, COMPONENT 1).
/// False where it has no finite value.
SQSEGMENTQUERYVOLUMEMAPPER_EXPORT bool SummarizeScalars(
  vtkDataArray* array, int vectorMode, int component, double range[2], double& mean);

/// The default look (README, "The default look"): matplotlib's Inferno over `range` (a
/// perceptually uniform sequential map from black to pale yellow: on VTK's black background the
/// low values fade into it and the high ones glow; 17 of its 256 colours), opacity rising
/// linearly from 0 at the low end of the range to `maxOpacity` at the high end (ParaView's
/// ramp), linear interpolation, no shading, and DefaultUnitDistance. For sq-render, the
/// quickstart and the examples; tests and benchmarks keep their own fixed scene.
SQSEGMENTQUERYVOLUMEMAPPER_EXPORT void ApplyDefaultTransferFunction(vtkVolumeProperty* property,
  const double range[2], double mean, const double bounds[6], double maxOpacity = 1.0);

/// The default look's scalar opacity unit distance: where a ray across the box `bounds` (the
/// cube root of its volume; its longest side where it is flat) through values whose opacity is
/// the mean's, on the ramp up to 1, gathers an optical depth of 4 (2% of the light behind
/// passes; a lower maximum opacity makes the look as much lighter). Structure, not a
/// haze, whatever the histogram: most of bluntfin_tet's values lie in the lowest fifth of its
/// range, and the diagonal / 8 of before left its shock a dim blue smear. The mean's share of the
/// range counts as at least 1/32, so that values nearly all at the low end do not make the rare
/// high ones a wall.
SQSEGMENTQUERYVOLUMEMAPPER_EXPORT double DefaultUnitDistance(
  const double range[2], double mean, const double bounds[6]);

/// The settings of `property` the mapper does not honour, named for one warning (empty when it
/// honours all that are set): gradient opacity (a gradient opacity function other than 1
/// everywhere, not disabled), nearest interpolation (cells are always interpolated linearly), a
/// 2D transfer function (multi-component modes: UnhonouredComponents). Shade and its coefficients,
/// the color (RGB or gray) and scalar opacity functions and the unit distance are honoured.
SQSEGMENTQUERYVOLUMEMAPPER_EXPORT std::string UnhonouredSettings(vtkVolumeProperty* property);

/// What value of a scalar array of `components` components the mapper draws, for the
/// statistics: "one component", "the magnitude of 3 components", "component 1 of 3"
/// (vtkSegmentQueryVolumeMapper::VectorMode and VectorComponent).
SQSEGMENTQUERYVOLUMEMAPPER_EXPORT std::string DescribeScalarComponents(
  int components, int vectorMode, int vectorComponent);

/// For an array of more than one component, what of vtkVolumeProperty's multi-component modes
/// the mapper does not honour (ChooseComponentMix), naming the array and what it draws instead:
/// per-component functions where VectorMode COMPONENT draws one component; dependent components
/// of an array with neither 2 nor 4 components; components past the fourth. Empty for one component, and for independent components without functions of
/// their own (a vector array rendered by its magnitude, as ParaView does).
SQSEGMENTQUERYVOLUMEMAPPER_EXPORT std::string UnhonouredComponents(const std::string& arrayName,
  int components, int vectorMode, int vectorComponent, vtkVolumeProperty* property);

/// vtkMatrix4x4 (row-major, column vectors) to GLM (column-major).
SQSEGMENTQUERYVOLUMEMAPPER_EXPORT glm::dmat4 ToGlm(vtkMatrix4x4* matrix);

} // namespace vtkSegmentQueryConversion

#endif
