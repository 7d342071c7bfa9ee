// Shared by sq-render and the tests: reading meshes from files, choosing the scalars, the
// default transfer function and VTK's own mappers for side-by-side comparison.
#pragma once

#include <string>

#include "vtkSmartPointer.h"

class vtkAbstractVolumeMapper;
class vtkRenderer;
class vtkUnstructuredGrid;
class vtkVolumeProperty;

namespace sqapp
{

/// Reads .vtu, legacy .vtk (any dataset, converted to an unstructured grid) or ExodusII
/// (.ex2/.exo/.e/.g, all element blocks and result arrays, blocks merged on shared points).
/// Returns nullptr and sets `error` when the file cannot be read or holds no cells.
vtkSmartPointer<vtkUnstructuredGrid> ReadUnstructuredGrid(const std::string& path, std::string& error);

/// The array to render: `name` (empty: the active point scalars, else the first point array,
/// else the active then the first cell array) in `association` ("point", "cell" or empty for
/// either). Sets name/association to the choice; false and `error` when there is none.
bool ChooseScalars(vtkUnstructuredGrid* grid, std::string& name, std::string& association,
  std::string& error);

/// Adds a point array "DistanceToCenter" (distance of each point from the centre of the grid's
/// bounding box) for grids that carry no data, so their geometry can still be volume rendered.
void AddDistanceToCenterArray(vtkUnstructuredGrid* grid);

/// Range of the chosen array (magnitude for vectors, as the mapper reads it).
void ScalarRange(vtkUnstructuredGrid* grid, const std::string& name,
  const std::string& association, double range[2]);

/// sq-render's volume property: the default look for the chosen array (vectors by magnitude)
/// over the grid's box (vtkSegmentQueryConversion::ApplyDefaultTransferFunction), with
/// `maxOpacity` at the top of the range and, where `unitDistance` > 0, that unit distance.
vtkSmartPointer<vtkVolumeProperty> DefaultLook(vtkUnstructuredGrid* grid, const std::string& name,
  const std::string& association, double maxOpacity, double unitDistance);

/// The tests' and benchmarks' fixed scene (their figures and images were measured with it), a
/// documented ramp over `range`:
/// color: ParaView's "Cool to Warm" map (blue (0.23, 0.30, 0.75) at range[0], gray (0.87, 0.87,
/// 0.87) at the middle, red (0.71, 0.02, 0.15) at range[1]);
/// opacity: linear from 0 at range[0] to `maxOpacity` at range[1];
/// unit distance: `unitDistance`.
vtkSmartPointer<vtkVolumeProperty> DefaultProperty(
  const double range[2], double maxOpacity, double unitDistance);

/// The tests' and benchmarks' opacity unit distance: an eighth of the bounding-box diagonal,
/// relative to the mesh's size so that a scaled mesh renders the same image.
double DefaultUnitDistance(vtkUnstructuredGrid* grid);

/// Mean cell size of a grid's 3D cells: cube root of (bounding box volume / 3D cell count).
/// (The mapper's own figure uses the cells' volume; this one needs no face structure.)
double BoundingBoxCellSize(vtkUnstructuredGrid* grid);

/// One of VTK's unstructured-grid volume mappers: "vtk-raycast"
/// (vtkUnstructuredGridVolumeRayCastMapper), "vtk-zsweep" (vtkUnstructuredGridVolumeZSweepMapper)
/// or "vtk-projected" (vtkProjectedTetrahedraMapper); nullptr for another name.
vtkSmartPointer<vtkAbstractVolumeMapper> CreateVtkMapper(const std::string& name);

/// sq-render's view: VTK's ResetCamera, then azimuth and elevation (degrees) about the focal
/// point, the view-up made orthogonal, `zoom`, and the clipping range reset.
void FrameCamera(vtkRenderer* renderer, double azimuth, double elevation, double zoom = 1.0);

/// The grid split into tetrahedra (vtkDataSetTriangleFilter), as ParaView does for VTK's mappers.
vtkSmartPointer<vtkUnstructuredGrid> Tetrahedralize(vtkUnstructuredGrid* grid);

} // namespace sqapp
