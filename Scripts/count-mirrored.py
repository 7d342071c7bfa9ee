#!/usr/bin/env python3
"""Counts the mirrored code lines of the traversal: C++ lines of functions that have a GLSL twin.

    python3 Scripts/count-mirrored.py [REPOSITORY]     (default: this checkout; --list: per pair)

The traversal written once (the shared headers of Shaders/, compiled as C++ and as GLSL) has no
twin. What stays mirrored is a GLSL function of Shaders/*.glsl, *.comp, *.rgen, *.rahit, *.rchit
whose work a C++ function of Mapper/core does too: the pairs are listed below, by name (both
sides' names as the code has had them; a pair whose two sides are not both in the tree counts
nothing). A line counts as in `grep -vcE '^\\s*(//.*)?$'`: neither blank nor a comment alone,
braces and signatures included. Documentation/ARCHITECTURE.md quotes the figure.
"""
import os
import re
import sys

# (GLSL function, C++ file under Mapper/core, C++ function): the GLSL function mirrors the C++ one.
TWINS = [
    # The query with the tie rule. Not counted: each core's raw query of its acceleration
    # structure (Embree's rtcIntersect1 with its filter, the ray query or traceRayEXT with its
    # any-hit shader), the API the cores do not share.
    ("closestFace", "EmbreeBackend.cxx", "EmbreeClosestHit::operator()"),
    ("closestFace", "EmbreeBackend.cxx", "EmbreeClosestHit::needsTieRule"),
    ("crossing", "MeshGeometry.h", "MeshGeometry::crossing"),
    # The mesh's accessors (the traversal's view of the mesh).
    ("meshPoint", "traversal/CpuScene.h", "meshPoint"),
    ("triangleVertices", "traversal/CpuScene.h", "triangleVertices"),
    ("triangleNormal", "traversal/CpuScene.h", "triangleNormal"),
    ("triangleFace", "traversal/CpuScene.h", "triangleFace"),
    ("faceCells", "traversal/CpuScene.h", "faceCells"),
    ("faceTriangles", "traversal/CpuScene.h", "faceTriangles"),
    ("faceFolded", "traversal/CpuScene.h", "faceFolded"),
    ("cellFaceEntries", "traversal/CpuScene.h", "cellFaceEntries"),
    ("cellFaceAt", "traversal/CpuScene.h", "cellFaceAt"),
    ("cellFaceOutward", "traversal/CpuScene.h", "cellFaceOutward"),
    ("cellForm", "traversal/CpuScene.h", "cellForm"),
    ("cellShape", "traversal/CpuScene.h", "cellShape"),
    ("cellVertex", "traversal/CpuScene.h", "cellVertex"),
    ("scalarAt", "traversal/CpuScene.h", "scalarAt"),
    ("boundsLower", "traversal/CpuScene.h", "boundsLower"),
    ("boundsUpper", "traversal/CpuScene.h", "boundsUpper"),
    # The scene's query, sampler and tables, as the shared code calls them (CpuScene.h's wrappers).
    ("closestFace", "traversal/CpuScene.h", "closestFace"),
    ("samplerPrepare", "traversal/CpuScene.h", "samplerPrepare"),
    ("samplerValue", "traversal/CpuScene.h", "samplerValue"),
    ("samplerGradient", "traversal/CpuScene.h", "samplerGradient"),
    ("stepTableEntry", "traversal/CpuScene.h", "stepTableEntry"),
    ("shadeColor", "traversal/CpuScene.h", "shadeColor"),
    ("integrateSegment", "traversal/CpuScene.h", "integrateSegment"),
    ("clipPlaneCount", "traversal/CpuScene.h", "clipPlaneCount"),
    ("clipPlaneNormal", "traversal/CpuScene.h", "clipPlaneNormal"),
    ("clipPlaneOffset", "traversal/CpuScene.h", "clipPlaneOffset"),
    ("macrocellLower", "traversal/CpuScene.h", "macrocellLower"),
    ("macrocellSize", "traversal/CpuScene.h", "macrocellSize"),
    ("macrocellDims", "traversal/CpuScene.h", "macrocellDims"),
    ("macrocellStride", "traversal/CpuScene.h", "macrocellStride"),
    ("cellFace", "FaceSet.h", "FaceSet::cellFace"),
    ("cellFace", "FaceSet.h", "FaceSet::cellFaceOutward"),
    ("cellConvex", "FaceSet.h", "FaceSet::convex"),
    ("cellWalkable", "FaceSet.h", "FaceSet::walkable"),
    # The sampler (float on the GPU, double on the CPU).
    ("prepareCell", "CellSampler.h", "CellSampler::prepare"),
    ("samplerPrepare", "CellSampler.h", "CellSampler::prepare"),
    ("setUpSampler", "CellSampler.h", "CellSampler::setUp"),
    ("samplerSetUp", "CellSampler.h", "CellSampler::setUp"),
    ("sampleValue", "CellSampler.h", "CellSampler::value"),
    ("samplerValue", "CellSampler.h", "CellSampler::value"),
    ("sampleGradientAt", "CellSampler.h", "CellSampler::gradient"),
    ("samplerGradient", "CellSampler.h", "CellSampler::gradient"),
    # The frame's tables and the light loop.
    ("pointQueryDirection", "RenderTypes.h", "pointQueryDirection"),
    ("stepTableEntry", "TransferFunction.h", "StepTable::lookup"),
    ("shadeSample", "RenderTypes.cxx", "Shading::apply"),
    ("shadeColor", "RenderTypes.cxx", "Shading::apply"),
    ("enterMacrocell", "RayTraversal.h", "enterMacrocell"),
    ("enterMacrocell", "traversal/CpuScene.h", "enterMacrocell"),
    ("integrateSegment", "PreIntegration.cxx", "PiecewiseLinearTransfer::integrate"),
    # The pixel's ray.
    ("clipRayToBox", "RayTraversal.h", "clipRayToMesh"),
    ("tracePixel", "RayTraversal.h", "traceRay"),
    ("tracePixel", "RayTraversal.h", "traceRayExact"),
    ("traceExact", "RayTraversal.h", "traceRayExact"),
    # The traversal as it was before it was written once.
    ("exitCell", "RayTraversal.h", "exitCell"),
    ("exitStarShapedCell", "RayTraversal.h", "exitStarShapedCell"),
    ("exitWalkableCell", "RayTraversal.h", "exitWalkableCell"),
    ("cellContains", "RayTraversal.h", "cellContains"),
    ("starShapedCellHolds", "RayTraversal.h", "starShapedCellHolds"),
    ("claimHolds", "RayTraversal.h", "claimHolds"),
    ("stepBackToPoint", "RayTraversal.h", "stepBackToPoint"),
    ("searchAround", "RayTraversal.h", "searchAround"),
    ("recoverCell", "RayTraversal.h", "recoverCell"),
    ("walkToDistance", "RayTraversal.h", "walkToDistance"),
    ("locateSegment", "RayTraversal.h", "locateSegment"),
    ("walkInto", "RayTraversal.h", "SegmentState::walkInto"),
    ("enterAfterQuery", "RayTraversal.h", "enterAfterQuery"),
    ("walkToSample", "RayTraversal.h", "walkToSample"),
    ("exitFaceValue", "RayTraversal.h", "exitFaceValue"),
]

GLSL_ENDINGS = (".glsl", ".comp", ".rgen", ".rahit", ".rchit", ".rmiss")
CODE = re.compile(r"^\s*(//.*)?$")


def code_lines(lines):
    return sum(1 for line in lines if not CODE.match(line))


def qualified(match, lines, i):
    """The function's name, with its class where it is a member defined in its class (the nearest
    class or struct above it, indented less)."""
    name = match.group(1) + match.group(2)
    indent = len(lines[i]) - len(lines[i].lstrip())
    if indent == 0 or match.group(1):
        return name
    for above in range(i - 1, -1, -1):
        owner = re.match(r"^(\s*)(?:struct|class)\s+(\w+)", lines[above])
        if owner and len(owner.group(1)) < indent:
            return owner.group(2) + "::" + name
    return name


def functions(path):
    """name -> list of (first, last) line spans of the definitions in a file (brace on its own
    line or at the end of the signature, as the project writes them)."""
    lines = open(path, encoding="utf-8").read().split("\n")
    found = {}
    header = re.compile(r"^\s*(?:\[\[[^\]]*\]\]\s*)?(?:template <class \w+>\s*)?(?:[\w:<>,&*\s]+?\s+)?((?:\w+::)*)(operator\(\)|~?\w+)\s*\(")
    i = 0
    while i < len(lines):
        match = header.match(lines[i])
        if not match or lines[i].lstrip().startswith(("//", "#", "return", "if", "for", "while", "else", "switch")):
            i += 1
            continue
        # A definition on one line ({ ... } closed on it), else the signature runs to the first
        # line with "{" or ";" at its end.
        if "{" in lines[i] and lines[i].count("{") == lines[i].count("}") and not lines[i].rstrip().endswith(";"):
            found.setdefault(qualified(match, lines, i), []).append((i, i))
            i += 1
            continue
        j = i
        while j < len(lines) and not re.search(r"[{;]\s*(//.*)?$", lines[j]) and j < i + 8:
            j += 1
        if j >= len(lines) or not lines[j].rstrip().endswith("{") and not (j + 1 < len(lines) and lines[j + 1].strip() == "{" and not lines[j].rstrip().endswith(";")):
            i += 1
            continue
        start = j if lines[j].rstrip().endswith("{") else j + 1
        depth, k = 0, start
        while k < len(lines):
            depth += lines[k].count("{") - lines[k].count("}")
            if depth == 0:
                break
            k += 1
        found.setdefault(qualified(match, lines, i), []).append((i, k))
        i = k + 1
    return found, lines


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    root = args[0] if args else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    shaders, core = os.path.join(root, "Shaders"), os.path.join(root, "Mapper", "core")
    glsl = set()
    for name in sorted(os.listdir(shaders)):
        if name.endswith(GLSL_ENDINGS):
            for function in functions(os.path.join(shaders, name))[0]:
                glsl.add(function)
                glsl.add(function + "@" + name)
    cpp_cache, counted, total = {}, set(), 0
    for twin, cpp_file, cpp_name in TWINS:
        path = os.path.join(core, cpp_file)
        if twin not in glsl or not os.path.exists(path):
            continue
        if path not in cpp_cache:
            cpp_cache[path] = functions(path)
        spans, lines = cpp_cache[path]
        for first, last in spans.get(cpp_name, []):
            key = (cpp_file, first)
            if key in counted:
                continue
            counted.add(key)
            n = code_lines(lines[first:last + 1])
            total += n
            if "--list" in sys.argv:
                print("%4d  %s %s (line %d)  <->  %s" % (n, cpp_file, cpp_name, first + 1, twin))
    print(total)


if __name__ == "__main__":
    main()
