#pragma once
// Marker images: the pixels printed on a face, used both for printing real
// markers (tools/markers) and as the renderer's textures.
//
// Every image here is mono8, black 0 and white 255, and covers exactly the
// marker's outer black edge (markerSize()): no quiet zone. Pixels sample the
// cell under their centre, so any size is exact to within one pixel's rounding
// of the cell edges.

#include <opencv2/core.hpp>

#include "visform/markers/codebook.hpp"
#include "visform/markers/family.hpp"

namespace visform::markers {

// The code `bits` in `layout` (border included) drawn into `size` pixels.
cv::Mat codeImage(Bits bits, const CodeLayout& layout, cv::Size size);

// The visform code of (robot, face): layout.totalCols() * pxPerCell pixels
// wide and as tall as the geometry's aspect ratio says (cells taller than wide).
cv::Mat renderFace(int robot, int face, int pxPerCell = 16, const OctagonGeometry& g = {},
                   const Codebook& book = Codebook::standard());

// The marker of (robot, face) in any family, drawn into `size` pixels.
// Throws core::InputError when the family has no id for (robot, face).
cv::Mat renderMarker(Family family, int robot, int face, cv::Size size,
                     const Codebook& book = Codebook::standard());

// Pixel size of a family's marker at `pxPerMetre` (rounded).
cv::Size markerPixelSize(Family family, const OctagonGeometry& g, double pxPerMetre);

}  // namespace visform::markers
