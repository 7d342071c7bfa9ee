// A plain binary file of one core Mesh and its ScalarField, so that the core's benchmark can
// run on machines without VTK (a GPU host): sq-render --export-core-mesh writes it,
// sq-core-bench reads it.
//
// Layout (little endian): "SQMESH01"; uint64 point count, cell count, connectivity length;
// double origin[3]; double points[3 * points]; uint8 shapes[cells]; int64 offsets[cells + 1];
// int32 connectivity[length]; uint8 centering (0 point, 1 cell); uint64 value count;
// float values[count].
#pragma once

#include <istream>
#include <string>

#include "Mesh.h"

namespace sq
{

/// Writes `mesh` and `field`; false and `error` on failure.
bool writeCoreMesh(const std::string& path, const Mesh& mesh, const ScalarField& field, std::string& error);

/// Reads a file written by writeCoreMesh; false and `error` naming what is wrong.
bool readCoreMesh(const std::string& path, Mesh& mesh, ScalarField& field, std::string& error);
/// The same from a seekable stream; `name` names it in messages. Counts are checked against the
/// stream's size before anything is allocated; Mesh::validate() is left to the caller.
bool readCoreMesh(std::istream& in, const std::string& name, Mesh& mesh, ScalarField& field, std::string& error);

} // namespace sq
