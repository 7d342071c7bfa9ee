// sq-bench: what accuracy costs in time. Markdown tables on stdout, files into --out, progress
// on stderr.
//
//   sq-bench paper-table MESH... : the paper's Tables 1 and 2 (fps of segment and point query
//     with adaptive sampling at each minimum step, vertex- and cell-centred) and its Figure 3
//     images, per backend (PaperTable.h).
//
//   sq-bench effects MESH : each optional effect off and on (cell data, opaque geometry with and
//     without the depth read), showing that an effect the scene does not call for costs nothing.
//
//   sq-bench accuracy MESH... : every traversal method and step of ours, and VTK's three
//     unstructured-grid volume mappers, on one scene per mesh: render seconds and the error
//     against a double-precision reference (RMSE, largest absolute error, PSNR), as CSV,
//     markdown and a log-log PNG plot of error against time with the Pareto front marked.
//
// The reference is renderExactReference (ReferenceRenderer.h): every cell's segment found by
// clipping with the cell's face planes in double, integrated in closed form through the
// transfer function; no face set, ray-tracing structure or traversal of ours. Errors are
// measured on the window's 8-bit RGB over a black background, the only image all four mappers
// hand back alike; the alpha channel is in it through the compositing. Our mapper draws its
// image pixel for pixel (vtkSegmentQueryImageDisplay.h); VTK's ray cast mapper resamples its
// image by (W - 1) / W when drawing it (vtkRayCastImageDisplayHelper), which is part of what
#include <filesystem>

#include "BenchCommon.h"

int main(int argc, char** argv)
{
  const sqbench::Options o = sqbench::parse(argc, argv);
  std::filesystem::create_directories(o.out);
  if (o.command == "effects")
    return sqbench::effects(o);
  if (o.command == "paper-table")
    return sqbench::paperTable(o);
  return sqbench::accuracy(o);
}
